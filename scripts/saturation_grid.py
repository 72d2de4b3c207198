"""Saturated steps under the voltage limit at the default gains (issue 13 item 4).

The grid: plant (the wheeled plant, whose driver clips each armature voltage at the battery;
the MuJoCo plant, whose hubs follow the torque-speed line of a DC motor at that voltage) x
battery voltage x move (diagonal (L, L), x alone (L, 0), rotation (0, 0, L rad)) x step length
x sensors (exact pose; on the wheeled plant also the default odometry + IMU) x actuator (the
voltage limit alone; on the wheeled plant also with every wheel torque clipped at 1.5 N m) x
controller (plain clipping with the applied force fed back; the per-wheel limit and the braking
deceleration declared as scripts/acceptance.py declares them: ``torque_limit`` = the drive's
peak torque, its stall torque at the battery voltage or the 1.5 N m clip if lower, and
``braking`` = half the traction along an axis on x and y). Every run feeds the applied force
back (``simulate(..., anti_windup=True)``) and is judged on the TRUE pose: Mp (%) on the moved
axes and the final error (m on x, y; rad on theta) at the end of a horizon of 3 s plus twice
the time the move takes at the top speed.

The rotation is also run with the theta observer's C3 lowered from the default 5 to the
paper's 2.5 ("rotation, C3 theta 2.5"): at 2.5 a pure rotation on the wheeled plant fails with
or without saturation (the theta disturbance bound M C3 is below the plant's yaw resistance near
rest; docs/model.md section 6.2), which is why the default takes 5. A second, small run:
the 1 m step along x with the odometry, ``torque_limit`` at the drive's peak against at the
traction (the odometry's drift under wheel slip).

Prints every run and the two tables; ``--write`` puts them into docs/model.md between
``<!-- BEGIN GENERATED saturation -->`` / ``<!-- END GENERATED saturation -->`` and the
``saturation-odometry`` markers, ``--check`` compares (exit status 1 when one differs);
``--from-json`` makes the tables from the ``--json`` file of an earlier run (a full run takes
about 8 min on one core, most of it the MuJoCo plant; without MuJoCo installed, its rows are
left out).

Run: ``PYTHONPATH=python python scripts/saturation_grid.py [--json PATH] [--write | --check]``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

import mecanum_adrc as ma
from mecanum_adrc.config import load_config
from mecanum_adrc.simulation import ClippedWheelTorques

# The number formatting and the marker handling of the other generated tables; the braking
# deceleration declared as the acceptance runs declare it.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from acceptance import braking_of, mujoco_available  # noqa: E402
from experiment_tables import committed_table, fmt, replace_table  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "model.md"
NAME = "saturation"
ODOMETRY = "saturation-odometry"
CONFIG = ROOT / "examples" / "tuned.toml"
TORQUE_CLIP = 1.5
VOLTAGES = (6.0, 12.0, 24.0, 48.0)
LENGTHS = (0.5, 1.0, 2.0, 3.0)
MOVES = ("diagonal", "x", "rotation", "rotation, C3 theta 2.5")
CONTROLLERS = ("plain", "declared")
#: (sensors, actuator) per plant.
SETUPS = {
    "wheeled": (
        ("exact", "voltage"),
        ("exact", "voltage+clip"),
        ("odometry", "voltage"),
        ("odometry", "voltage+clip"),
    ),
    "mujoco": (("exact", "voltage"),),
}
#: The issue's bounds: Mp (%) and the final error on x, y (m); theta's: 0.1 mm at the lever d.
MP_BOUND = 1.0
FINAL_BOUND = 1e-4


def goal_of(move: str, length: float) -> np.ndarray:
    """The goal of ``move`` of ``length`` (m or rad) from the origin."""
    return {
        "diagonal": np.array([length, length, 0.0]),
        "x": np.array([length, 0.0, 0.0]),
        "rotation": np.array([0.0, 0.0, length]),
    }[move.split(",")[0]]


def plant_of(kind: str, cfg: Any, vb: float, sensors: str, actuator: str) -> tuple[Any, Any]:
    """(the plant simulated, the plant inside any wrapper)."""
    s = ma.Sensors.ideal() if sensors == "exact" else ma.Sensors()
    dt = cfg.controller.dt
    if kind == "mujoco":
        from mecanum_adrc.mujoco_plant import MujocoPlant

        m = ma.Motor()
        inner = MujocoPlant(
            cfg.robot, dt=dt, sensors=s, torque_limit=m.stall_wheel_torque(vb),
            no_load_rate=m.no_load_wheel_rate(vb),
        )  # fmt: skip
    else:
        inner = ma.WheeledPlant(cfg.robot, dt=dt, sensors=s, battery_voltage=vb)
    plant = ClippedWheelTorques(inner, TORQUE_CLIP) if actuator == "voltage+clip" else inner
    return plant, inner


def top_speed(kind: str, inner: Any) -> float:
    """Top speed along x (m/s)."""
    if kind == "mujoco":
        return float(inner.no_load_rate * inner.robot.wheel_radius)
    return float(inner.top_speed)


def horizon(kind: str, inner: Any, move: str, length: float) -> float:
    """3 s plus twice the time to cover the move at the top speed (s): along the diagonal two
    wheels carry the motion at sqrt 2 times the speed; a rotation turns all four at d / r."""
    top = top_speed(kind, inner)
    d = inner.robot.d
    t = {"diagonal": 2.0 * length / top, "x": length / top, "rotation": length * d / top}
    return 3.0 + 2.0 * t[move.split(",")[0]]


def declared(kind: str, inner: Any, vb: float, actuator: str) -> dict[str, Any]:
    """The options of the declared controller."""
    peak = ma.Motor().stall_wheel_torque(vb)
    if actuator == "voltage+clip":
        peak = min(peak, TORQUE_CLIP)
    return {"torque_limit": peak, "braking": braking_of(kind, inner)}


def controller_of(cfg: Any, inner: Any, move: str, opts: dict[str, Any]) -> ma.Controller:
    gains = cfg.gains
    if move.endswith("C3 theta 2.5"):  # diagnostic: the theta observer's bound the paper's
        g = gains
        gains = ma.Gains(c1=g.c1, c2=g.c2, c3=(g.c3[0], g.c3[1], 2.5), cutoff=g.cutoff,
                         k1=g.k1, k2=g.k2)  # fmt: skip
    c = cfg.controller
    return ma.Controller(cfg.controller_robot(inner), gains, c.dt, observer=c.observer, **opts)


def run(cfg: Any, kind: str, vb: float, move: str, length: float, sensors: str, actuator: str,
        ctrl_kind: str) -> dict[str, Any]:  # fmt: skip
    """One saturated step; its numbers on the true pose."""
    plant, inner = plant_of(kind, cfg, vb, sensors, actuator)
    opts = declared(kind, inner, vb, actuator) if ctrl_kind == "declared" else {}
    ctrl = controller_of(cfg, inner, move, opts)
    goal = goal_of(move, length)
    dt = cfg.controller.dt
    n = int(round(horizon(kind, inner, move, length) / dt))
    res = ma.simulate(ctrl, plant, np.tile(goal, (n, 1)), q0=[0.0, 0.0, 0.0], anti_windup=True)
    axes = [i for i in range(3) if goal[i] != 0.0]
    mp = max(100.0 * (res.pose[:, i].max() - goal[i]) / goal[i] for i in axes)
    err = res.pose[-1] - goal
    out = np.any(np.abs(res.pose - goal) > 1e-3, axis=1)  # 1 mm, 1 mrad
    settle = float(res.time[np.nonzero(out)[0][-1]] + dt) if out.any() else 0.0
    return {
        "plant": kind, "battery": vb, "move": move, "length": length, "sensors": sensors,
        "actuator": actuator, "controller": ctrl_kind, "mp_pct": float(mp),
        "final_xy": float(np.abs(err[:2]).max()), "final_theta": float(abs(err[2])),
        "final_measured_xy": float(np.abs(res.measured[-1, :2] - goal[:2]).max()),
        "settle_1mm": settle, "horizon": n * dt,
        "peak_speed": float(np.abs(res.velocity[:, axes]).max()),
        "torque_limit": opts.get("torque_limit", math.inf),
    }  # fmt: skip


def passes(r: dict[str, Any], lever: float) -> bool:
    """Mp <= 1 % and the final error <= 0.1 mm (theta: 0.1 mm at the lever ``lever``)."""
    return (
        r["mp_pct"] <= MP_BOUND
        and r["final_xy"] <= FINAL_BOUND
        and r["final_theta"] * lever <= FINAL_BOUND
    )


_SETUP_TITLE = {
    ("wheeled", "exact", "voltage"): "wheeled, exact pose, battery limit",
    ("wheeled", "exact", "voltage+clip"): "wheeled, exact pose, battery + 1.5 N m clip",
    ("wheeled", "odometry", "voltage"): "wheeled, odometry + IMU, battery limit",
    ("wheeled", "odometry", "voltage+clip"): "wheeled, odometry + IMU, battery + 1.5 N m clip",
    ("mujoco", "exact", "voltage"): "MuJoCo, exact pose, torque-speed line",
}


def table(rows: list[dict[str, Any]]) -> str:
    """The summary: per plant set-up and battery voltage, Mp (%) of the four step lengths
    (0.5 / 1 / 2 / 3 m, or rad) per move and controller; the worst final errors of the
    declared controller on the true pose (and of the measurement, in brackets); and the
    rotation's final error at the paper's theta C3 = 2.5."""
    by = {(r["plant"], r["sensors"], r["actuator"], r["battery"], r["move"], r["controller"],
           r["length"]): r for r in rows}  # fmt: skip
    head = [
        "plant, sensors, actuator", "V_b", "diagonal: plain", "declared", "x: plain",
        "declared", "rotation: plain", "declared",
        "final error, declared, worst: x, y moves, m (measured); rotation, rad",
        "rotation, C3 theta 2.5: final error, rad",
    ]  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    setups = [(k, s, a) for k, v in SETUPS.items() for s, a in v]
    for key in setups:
        for vb in VOLTAGES:
            if (*key, vb, "x", "plain", LENGTHS[0]) not in by:
                continue
            cells = [_SETUP_TITLE[key], f"{vb:g} V"]
            for move in ("diagonal", "x", "rotation"):
                for ck in CONTROLLERS:
                    mps = [max(0.0, by[(*key, vb, move, ck, L)]["mp_pct"]) for L in LENGTHS]
                    cell = " / ".join(f"{m:.2f}" for m in mps)
                    cells.append(f"**{cell}**" if max(mps) > MP_BOUND else cell)
            dec = [by[(*key, vb, m, "declared", L)] for m in ("diagonal", "x") for L in LENGTHS]
            rot = [by[(*key, vb, "rotation", "declared", L)] for L in LENGTHS]
            true_xy = max(r["final_xy"] for r in dec)
            measured = max(r["final_measured_xy"] for r in dec)
            cells.append(
                f"{fmt(true_xy)} ({fmt(measured)}); {fmt(max(r['final_theta'] for r in rot))}"
            )
            paper = "rotation, C3 theta 2.5"
            bad = [by[(*key, vb, paper, ck, L)] for ck in CONTROLLERS for L in LENGTHS]
            cells.append(fmt(max(r["final_theta"] for r in bad)))
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def odometry_traction(voltages: tuple[float, ...] = VOLTAGES) -> list[dict[str, Any]]:
    """The 1 m step along x on the wheeled plant with its odometry + IMU, the battery limit
    alone, declared with ``torque_limit`` at the drive's peak (the grid's) and at the traction
    (``traction_limit`` times the wheel radius): the true pose's final error, the
    measurement's, and the largest slip speed (m/s)."""
    cfg = load_config(CONFIG)
    out = []
    for vb, which in itertools.product(voltages, ("peak", "traction")):
        plant, inner = plant_of("wheeled", cfg, vb, "odometry", "voltage")
        opts = declared("wheeled", inner, vb, "voltage")
        if which == "traction":
            opts["torque_limit"] = inner.traction_limit * inner.robot.wheel_radius
        ctrl = controller_of(cfg, inner, "x", opts)
        goal = goal_of("x", 1.0)
        n = int(round(horizon("wheeled", inner, "x", 1.0) / cfg.controller.dt))
        res = ma.simulate(ctrl, plant, np.tile(goal, (n, 1)), q0=[0.0, 0.0, 0.0])
        out.append({
            "battery": vb, "torque_limit": which, "limit": opts["torque_limit"],
            "final_xy": float(np.abs(res.pose[-1, :2] - goal[:2]).max()),
            "final_measured_xy": float(np.abs(res.measured[-1, :2] - goal[:2]).max()),
            "slip": float(np.abs(res.wheel_slip).max()),
        })  # fmt: skip
    return out


def odometry_table(rows: list[dict[str, Any]]) -> str:
    """The markdown table of :func:`odometry_traction`."""
    head = (
        "| V_b | torque_limit (N m) | final error, true pose (m) | measured (m) | peak slip (m/s) |"
    )
    lines = [head, "|---|---|---|---|---|"]
    for r in rows:
        which = "the drive" if r["torque_limit"] == "peak" else "the traction"
        lines.append(
            f"| {r['battery']:g} V | {fmt(r['limit'])} ({which}) | {fmt(r['final_xy'])} "
            f"| {fmt(r['final_measured_xy'])} | {fmt(r['slip'])} |"
        )
    return "\n".join(lines)


def run_all(plants: tuple[str, ...], *, verbose: bool = True) -> list[dict[str, Any]]:
    """Every run of the grid on ``plants``."""
    cfg = load_config(CONFIG)
    lever = cfg.robot.d
    rows = []
    for kind in plants:
        for (s, act), vb, move, length, ck in itertools.product(
            SETUPS[kind], VOLTAGES, MOVES, LENGTHS, CONTROLLERS
        ):
            r = run(cfg, kind, vb, move, length, s, act, ck)
            r["pass"] = passes(r, lever)
            rows.append(r)
            if not verbose:
                continue
            print(
                f"{kind:7s} {vb:4.0f} V {move:20s} {length:3.1f} {s:8s} {act:12s} {ck:8s} "
                f"Mp {r['mp_pct']:8.3f} %  final {r['final_xy']:.1e} m {r['final_theta']:.1e} "
                f"rad (measured {r['final_measured_xy']:.1e} m)  settle {r['settle_1mm']:5.2f}"
                f"/{r['horizon']:4.1f} s  vmax {r['peak_speed']:.2f} "
                f"{'' if r['pass'] else 'FAIL'}",
                flush=True,
            )
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path, help="write every run as JSON here")
    ap.add_argument("--from-json", type=Path, help="make the table from this JSON, run nothing")
    ap.add_argument("--plants", nargs="+", default=None, choices=list(SETUPS))
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--write", action="store_true", help="put the table into docs/model.md")
    g.add_argument("--check", action="store_true", help="exit 1 if the committed table differs")
    args = ap.parse_args(argv)
    if args.from_json is not None:
        doc = json.loads(args.from_json.read_text())
    else:
        plants = args.plants or [p for p in SETUPS if p != "mujoco" or mujoco_available()]
        doc = {"grid": run_all(tuple(plants)), "odometry": odometry_traction()}
    if args.json:
        args.json.write_text(json.dumps(doc, indent=1) + "\n")
    tables = {NAME: table(doc["grid"]), ODOMETRY: odometry_table(doc["odometry"])}
    status = 0
    for name, text in tables.items():
        print(text)
        if args.write:
            DOC.write_text(replace_table(DOC.read_text(), name, text))
        if args.check:
            old = committed_table(DOC.read_text(), name)
            if old != text:
                print(f"--- committed\n{old}\n--- generated\n{text}")
                status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
