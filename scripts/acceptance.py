"""Acceptance runs of issue 13 item 6 for a configuration (default: examples/tuned.toml).

The four rows of the issue's acceptance table, each on the plants where it applies, judged on
the TRUE pose of the plant (never on the measurement):

- ``ideal``: the paper's diagonal S-curve (cubic, 0.5 m on x and y in 4 s, 3 s settling) with
  the exact pose: Mp <= 0.1 % on x and y, max |theta error| <= 3e-4 rad, RMSE <= 5e-5 m on x
  and y (each axis; the table shows the larger);
- ``noisy``: the same move with 50 um (x, y) / 0.5 mrad (theta) Gaussian pose noise and a 2 ms
  (2 periods) measurement delay, both declared to the controller (``observer="boundary"``,
  ``noise=``, ``latency=2``): Mp <= 0.1 %, |theta| <= 5e-4 rad, RMSE <= 5e-5 m. The wheeled
  and MuJoCo plants use their own ``Sensors`` (tracker source, no IMU bias, fine encoders,
  ``delay=2``); the paper plant gets a wrapper adding the noise and the delay line;
- ``saturated``: a step to the goal with every wheel torque clipped one by one at 1.5 N m and
  the applied force fed back (``simulate(..., anti_windup=True)``), the limit declared
  (``torque_limit=1.5``) and, where the plant has a traction limit, the braking deceleration
  (section 6.2 of docs/model.md: half the plant's traction per axis on the diagonal): Mp <= 1 %
  on x and y, final |error| <= 0.1 mm after 7 s;
- ``montecarlo``: the default Monte-Carlo ranges plus a payload (mass and yaw inertia +-50 %
  instead of +-20 %) and a floor-friction variation (viscous friction and rolling resistance
  +-70 % instead of +-50 %) on the wheeled plant, with its default sensors (encoders + IMU),
  with row (b)'s sensors declared as in row (b), and with the exact pose: no trial loses the
  heading (the core's failure count), p95 RMSE <= 2e-3 m on x and y.

Prints a markdown table and writes JSON (``--json``); ``--write`` puts the table into
docs/experiment.md between ``<!-- BEGIN GENERATED acceptance -->`` and ``<!-- END GENERATED
acceptance -->``, ``--check`` compares (exit status 1 when it differs).

Run: ``PYTHONPATH=python python scripts/acceptance.py [--config PATH] [--trials N] [--write]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

import mecanum_adrc as ma
from mecanum_adrc import metrics
from mecanum_adrc._build import make_plant, make_reference
from mecanum_adrc.config import Config, load_config
from mecanum_adrc.montecarlo import Randomization, monte_carlo
from mecanum_adrc.simulation import ClippedWheelTorques, PlantWrapper

# The number formatting and the marker handling of the other generated tables of the page.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from experiment_tables import committed_table, fmt, replace_table  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "experiment.md"
CANDIDATE = ROOT / "examples" / "tuned.toml"
NAME = "acceptance"
PLANTS = ("wheeled", "paper", "mujoco")

#: Pose noise of the noisy row (m, m, rad) and its delay (periods of 1 ms).
NOISE = (50e-6, 50e-6, 0.5e-3)
DELAY = 2
#: Per-wheel torque limit of the saturated row (N m).
TORQUE_LIMIT = 1.5
#: The MuJoCo plant's roller friction coefficient (mujoco_plant.MujocoPlant default).
MUJOCO_MU = 0.7
#: Monte-Carlo: default ranges plus payload and floor friction.
RANDOMIZATION = Randomization(mass=0.5, inertia=0.5, friction=0.7, rolling=0.7)

#: The issue's targets: (quantity, unit, bound); every measured value must be <= its bound.
TARGETS: dict[str, tuple[tuple[str, str, float], ...]] = {
    "ideal": (("Mp x, y", "%", 0.1), ("max abs theta", "rad", 3e-4), ("RMSE x, y", "m", 5e-5)),
    "noisy": (("Mp x, y", "%", 0.1), ("max abs theta", "rad", 5e-4), ("RMSE x, y", "m", 5e-5)),
    "saturated": (("Mp x, y", "%", 1.0), ("final error x, y", "m", 1e-4)),
    "montecarlo": (("heading lost", "trials", 0.0), ("p95 RMSE x, y", "m", 2e-3)),
}
ROW_PLANTS = {
    "ideal": PLANTS,
    "noisy": PLANTS,
    "saturated": PLANTS,
    "montecarlo": ("wheeled", "wheeled, tracker of (b)", "wheeled, exact pose"),
}
ROW_TITLE = {
    "ideal": "(a) ideal pose, S-curve",
    "noisy": "(b) 50 um / 0.5 mrad noise, 2 ms delay, declared",
    "saturated": "(c) saturated step, 1.5 N m per wheel",
    "montecarlo": "(d) Monte-Carlo + payload + floor friction",
}


class NoisyDelayed(PlantWrapper):
    """A plant whose measurement is its true pose ``delay`` periods earlier plus Gaussian noise
    of standard deviation ``sigma`` (m, m, rad), seeded: for the paper plant, which has no
    sensor model."""

    def __init__(self, inner: Any, sigma: Any, delay: int, seed: int = 1) -> None:
        super().__init__(inner)
        self.sigma = np.asarray(sigma, dtype=float)
        self.delay = delay
        self.seed = seed

    def reset(self, q0: Any, v0: Any) -> None:
        super().reset(q0, v0)
        self.rng = np.random.default_rng(self.seed)
        self.line = [np.array(self.inner.pose, dtype=float)] * (self.delay + 1)

    def advance(self, tau: Any) -> np.ndarray:
        applied = super().advance(tau)
        self.line = [np.array(self.inner.pose, dtype=float), *self.line[:-1]]
        return applied

    def measure(self) -> np.ndarray:
        return self.line[-1] + self.sigma * self.rng.normal(size=3)


def noisy_sensors() -> ma.Sensors:
    """The noisy row's sensor set of the wheeled and MuJoCo plants: an external tracker with
    50 um noise, an IMU with 0.5 mrad noise and no bias, fine encoders, a 2-period delay."""
    return ma.Sensors(
        source="tracker", tracker_noise=NOISE[0], imu_noise=NOISE[2], imu_bias=0.0,
        encoder_counts=2**30, speed_window=1, delay=DELAY,
    )  # fmt: skip


def _plant(kind: str, cfg: Config, row: str) -> Any:
    """The plant of ``row`` (its sensors and actuators)."""
    if row == "saturated":
        if kind == "mujoco":  # its own per-hub torque clip, the torque-speed line off
            return make_plant(kind, cfg, sensors=ma.Sensors.ideal(), no_load_rate=1e3)
        inner = make_plant(
            kind, cfg, **({} if kind == "paper" else {"sensors": ma.Sensors.ideal()})
        )
        return ClippedWheelTorques(inner, TORQUE_LIMIT)
    if kind == "paper":
        plant = make_plant(kind, cfg)
        return NoisyDelayed(plant, NOISE, DELAY) if row == "noisy" else plant
    sensors = noisy_sensors() if row == "noisy" else ma.Sensors.ideal()
    return make_plant(kind, cfg, sensors=sensors)


def braking_of(kind: str, plant: Any) -> tuple[float, float, float] | None:
    """The braking deceleration the saturated row declares (m/s^2, m/s^2, rad/s^2): half the
    plant's traction along an axis (two wheels carry a diagonal move), none on the paper plant
    (no traction limit)."""
    if kind == "paper":
        return None
    inner = getattr(plant, "inner", plant)
    traction = inner.slip_acceleration if kind == "wheeled" else MUJOCO_MU * 9.81 / math.sqrt(2.0)
    a = traction / 2.0
    return (a, a, 1e3)


def controller(cfg: Config, kind: str, row: str, plant: Any) -> ma.Controller:
    """The configuration's controller with the options ``row`` declares."""
    c = cfg.controller
    opts: dict[str, Any] = {
        "observer": c.observer, "rejection": c.rejection, "noise": c.noise,
        "latency": c.latency, "latency_time": c.latency_time, "torque_limit": c.torque_limit,
    }  # fmt: skip
    if row == "noisy":
        opts.update(observer="boundary", noise=NOISE, latency=DELAY, latency_time=None)
    if row == "saturated":
        opts.update(torque_limit=TORQUE_LIMIT, braking=braking_of(kind, plant))
    inner = getattr(plant, "inner", plant)
    return ma.Controller(cfg.controller_robot(inner), cfg.gains, c.dt, **opts)


def run_row(cfg: Config, row: str, kind: str, *, settle: float | None = None) -> dict[str, float]:
    """The measured quantities of ``row`` on plant ``kind`` (the TRUE pose)."""
    exp = cfg.experiment
    if settle is not None:
        cfg = dataclasses.replace(cfg, experiment=dataclasses.replace(exp, settle=settle))
        exp = cfg.experiment
    plant = _plant(kind, cfg, row)
    ctrl = controller(cfg, kind, row, plant)
    _, ref = make_reference("step" if row == "saturated" else "cubic", cfg)
    if row == "saturated":
        pos = np.tile(np.asarray(exp.goal, dtype=float), (len(ref.position), 1))
        res = ma.simulate(ctrl, plant, pos, q0=exp.start, anti_windup=True)
    else:
        res = ma.simulate(
            ctrl, plant, ref.position, ref.velocity, ref.acceleration, q0=exp.start,
            anti_windup=True,
        )  # fmt: skip
    scale = metrics.held_axis_scale(exp.start, exp.goal, cfg.robot.d)
    s = metrics.summary(res.time, res.pose, res.pos_ref, exp.start, exp.goal, scale=scale)
    mp = float(np.nanmax(s["overshoot_pct"][:2]))
    if row == "saturated":
        final = float(np.abs(res.pose[-1, :2] - np.asarray(exp.goal[:2])).max())
        return {"Mp x, y": mp, "final error x, y": final}
    return {
        "Mp x, y": mp,
        "max abs theta": float(s["max_abs_error"][2]),
        "RMSE x, y": float(np.max(s["rmse"][:2])),
    }


def run_montecarlo(
    cfg: Config, trials: int, seed: int = 0, sensors: str | None = None
) -> dict[str, float]:
    """The Monte-Carlo row on the wheeled plant with the configuration's sensors (or
    ``sensors``, one of :data:`mecanum_adrc.config.SENSORS`)."""
    exp = dataclasses.replace(cfg.experiment, plant="wheeled")
    if sensors is not None:
        exp = dataclasses.replace(exp, sensors=sensors)
    mc = monte_carlo(
        dataclasses.replace(cfg, experiment=exp), profile="cubic", trials=trials, seed=seed,
        randomization=RANDOMIZATION,
    )  # fmt: skip
    s = mc.summary()
    return {
        "heading lost": float(mc.failures),
        "p95 RMSE x, y": max(s["rmse_x"]["p95"], s["rmse_y"]["p95"]),
        "trials": float(mc.trials),
    }


def tracker_config(cfg: Config) -> Config:
    """``cfg`` measuring with row (b)'s sensors on the wheeled plant (``[sensors]``: tracker,
    50 um / 0.5 mrad, no IMU bias, fine encoders, a 2-period delay) and declaring them as row
    (b) does (``[controller]``: boundary observer, the noise, ``latency = 2``)."""
    cfg = cfg.with_sensors(noisy_sensors())
    return dataclasses.replace(
        cfg,
        experiment=dataclasses.replace(cfg.experiment, plant="wheeled"),
        controller=dataclasses.replace(
            cfg.controller, observer="boundary", noise=NOISE, latency=DELAY
        ),
    )


def run_montecarlo_declared(cfg: Config, trials: int, seed: int = 0) -> dict[str, float]:
    """The Monte-Carlo row on the wheeled plant measuring with row (b)'s sensors, declared to
    the controller as in row (b) (:func:`tracker_config`)."""
    return run_montecarlo(tracker_config(cfg), trials, seed)


def mujoco_available() -> bool:
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return False
    return True


def run_all(
    cfg: Config, *, trials: int = 500, plants: tuple[str, ...] = PLANTS
) -> dict[str, dict[str, dict[str, float]]]:
    """Every row on every plant it applies to (of ``plants``): ``out[row][plant][quantity]``."""
    out: dict[str, dict[str, dict[str, float]]] = {}
    for row in TARGETS:
        out[row] = {}
        for kind in ROW_PLANTS[row]:
            if kind.split(",")[0] not in plants or (kind == "mujoco" and not mujoco_available()):
                continue
            if row == "montecarlo":
                if kind.endswith("tracker of (b)"):
                    out[row][kind] = run_montecarlo_declared(cfg, trials)
                    continue
                sensors = "ideal" if kind.endswith("exact pose") else None
                out[row][kind] = run_montecarlo(cfg, trials, sensors=sensors)
            else:
                out[row][kind] = run_row(cfg, row, kind)
    return out


def verdicts(results: Mapping[str, Mapping[str, Mapping[str, float]]]) -> list[dict[str, Any]]:
    """One line per (row, plant, quantity): measured value, target, pass."""
    lines = []
    for row, per_plant in results.items():
        for kind, values in per_plant.items():
            for quantity, unit, bound in TARGETS[row]:
                v = values[quantity]
                lines.append({
                    "row": row, "plant": kind, "quantity": quantity, "unit": unit,
                    "value": v, "target": bound, "pass": bool(v <= bound),
                })  # fmt: skip
    return lines


def table(results: Mapping[str, Mapping[str, Mapping[str, float]]]) -> str:
    """The markdown table of :func:`verdicts`."""
    head = "| row | plant | quantity | measured | target | pass |\n|---|---|---|---|---|---|"
    rows = [
        f"| {ROW_TITLE[v['row']]} | {v['plant']} | {v['quantity']} ({v['unit']}) | "
        f"{fmt(v['value'])} | <= {fmt(v['target'])} | {'yes' if v['pass'] else '**no**'} |"
        for v in verdicts(results)
    ]
    return "\n".join([head, *rows])


def committed(text: str) -> str:
    """The table between the markers of the page ``text``."""
    return committed_table(text, NAME)


def replace(text: str, new: str) -> str:
    """``text`` with the table between its markers replaced by ``new``."""
    return replace_table(text, NAME, new)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--config", type=Path, default=CANDIDATE, help="TOML configuration")
    p.add_argument("--trials", type=int, default=500, help="Monte-Carlo trials (default 500)")
    p.add_argument("--json", type=Path, help="write the results as JSON here")
    p.add_argument("--from-json", type=Path, help="make the table from this JSON, run nothing")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--write", action="store_true", help="put the table into docs/experiment.md")
    g.add_argument("--check", action="store_true", help="exit 1 if the committed table differs")
    args = p.parse_args(argv)
    if args.from_json is not None:
        results = json.loads(args.from_json.read_text())["results"]
    else:
        results = run_all(load_config(args.config), trials=args.trials)
    text = table(results)
    print(text)
    if args.json is not None:
        doc = {
            "schema": "mecanum-adrc/acceptance/1",
            "config": str(args.config),
            "trials": args.trials,
            "results": results,
            "verdicts": verdicts(results),
        }
        args.json.write_text(json.dumps(doc, indent=2) + "\n")
    if args.write:
        DOC.write_text(replace(DOC.read_text(), text))
    if args.check:
        old = committed(DOC.read_text())
        if old != text:
            print(f"--- committed\n{old}\n--- generated\n{text}")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
