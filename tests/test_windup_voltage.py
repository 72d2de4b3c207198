"""Saturated steps under the battery's voltage limit at the default gains (issue 13 item 4;
docs/model.md section 6.2, "Voltage saturation").

The grid of scripts/saturation_grid.py, as a regression test. Every run is judged on the true
pose against the issue's bounds: Mp <= 1 % and a final error <= 0.1 mm. The runs:
- the wheeled plant, whose driver clips each armature voltage at the battery, at 6-48 V;
- the wheeled plant with the 1.5 N m clip on top (where it binds: 24 and 48 V);
- the MuJoCo plant on the motor's torque-speed line, when MuJoCo is installed;
- the diagonal, x alone and a rotation, 0.5-3 m (rad).

The controller declares the drive's peak torque and half the traction
(``torque_limit`` + ``braking``, as today). No voltage-aware limit is needed: the braking torque
available at the battery limit is never below the stall torque (the first test), and plain
clipping overshoots only where the battery's top speed exceeds ``2 a K2 / K1``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from paths import load_script

import mecanum_adrc as ma
from mecanum_adrc.config import load_config

grid = load_script("saturation_grid")

CFG = load_config(grid.CONFIG)
LEVER = CFG.robot.d
LENGTHS = grid.LENGTHS
MOVES = ("diagonal", "x", "rotation")


def _run(plant, vb, move, length, sensors="exact", actuator="voltage", controller="declared"):
    return grid.run(CFG, plant, vb, move, length, sensors, actuator, controller)


def test_the_grid_uses_the_default_gains_and_the_issues_bounds():
    g = CFG.gains
    assert tuple(g.k1) == (400.0,) * 3 and tuple(g.k2) == (40.0,) * 3
    assert g == ma.Gains() and tuple(g.c3) == (5.0,) * 3 and tuple(g.cutoff) == (200.0,) * 3
    assert CFG.controller.dt == 1e-3
    assert (grid.MP_BOUND, grid.FINAL_BOUND) == (1.0, 1e-4)


@given(
    vb=st.floats(3.0, 60.0),
    fraction=st.floats(0.0, 1.0),
    compensation=st.sampled_from([0.0, 0.5, 1.0]),
)
def test_braking_torque_at_the_battery_limit_is_at_least_the_stall_torque(
    vb, fraction, compensation
):
    """Section 6.2: at wheel rate w >= 0, -V_b brakes with eta G (Kt (V_b + Ke G w) / R + f)
    >= the stall torque at V_b, while +V_b accelerates with less than it. The forward model
    (the plant's truth), over the whole speed range up to the no-load rate."""
    m = ma.Motor()
    stall = m.stall_wheel_torque(vb)
    w = fraction * m.no_load_wheel_rate(vb)
    braking, _ = m.wheel_torque(-vb, w)
    assert -braking >= stall * (1 - 1e-12)
    accelerating, _ = m.wheel_torque(vb, w)
    if w * m.gear_ratio > 20.0 * m.friction_smoothing:  # tanh(G w / w_eps) = 1: full friction
        assert accelerating <= stall * (1 + 1e-12)


@pytest.mark.parametrize("length", LENGTHS)
@pytest.mark.parametrize("move", MOVES)
@pytest.mark.parametrize("vb", grid.VOLTAGES)
def test_declared_step_under_the_battery_limit(vb, move, length):
    r = _run("wheeled", vb, move, length)
    assert grid.passes(r, LEVER), r


@pytest.mark.parametrize("length", LENGTHS)
@pytest.mark.parametrize("move", ("diagonal", "x"))
@pytest.mark.parametrize("vb", (24.0, 48.0))
def test_declared_step_under_the_battery_and_the_torque_clip(vb, move, length):
    """At 6 and 12 V the battery binds before the 1.5 N m clip (the runs are those above)."""
    r = _run("wheeled", vb, move, length, actuator="voltage+clip")
    assert grid.passes(r, LEVER), r


@pytest.mark.parametrize("move", ("diagonal", "x"))
@pytest.mark.parametrize("vb", grid.VOLTAGES)
def test_plain_clipping_overshoots_where_the_top_speed_exceeds_the_braking_bound(vb, move):
    """Section 6.2: the linear law brakes from |e| = (K2 / K1) v; stopping takes v^2 / (2 a).
    The battery's top speed per axis against 2 a K2 / K1, a the traction per axis (half on the
    diagonal): below it (6, 12 V) plain clipping meets the bound at every length, above it
    (24, 48 V) the 0.5 m step overshoots by more than 1 %."""
    plant = ma.WheeledPlant(CFG.robot, battery_voltage=vb, sensors=ma.Sensors.ideal())
    share = 0.5 if move == "diagonal" else 1.0
    v_top = share * plant.top_speed
    bound = 2.0 * share * plant.slip_acceleration * CFG.gains.k2[0] / CFG.gains.k1[0]
    over = v_top > bound
    assert over == (vb >= 24.0)
    lengths = LENGTHS[:1] if over else LENGTHS
    for length in lengths:
        r = _run("wheeled", vb, move, length, controller="plain")
        assert (r["mp_pct"] > grid.MP_BOUND) == over, r
        assert r["final_xy"] <= grid.FINAL_BOUND, r  # it settles, eventually


@pytest.mark.parametrize("length", (0.5, 3.0))
@pytest.mark.parametrize("move", ("diagonal", "x"))
@pytest.mark.parametrize("vb", grid.VOLTAGES)
def test_odometry_settles_on_its_measurement_without_overshoot(vb, move, length):
    """With the default odometry + IMU: no overshoot of the true pose, and the loop settles
    on what it measures. The true pose misses by the odometry's drift under wheel slip (cm),
    which no controller sees (section 6.2); not asserted."""
    r = _run("wheeled", vb, move, length, sensors="odometry")
    assert r["mp_pct"] <= grid.MP_BOUND, r
    assert r["final_measured_xy"] <= grid.FINAL_BOUND, r


@pytest.mark.parametrize("length", (0.01, 0.5))
def test_rotation_at_the_default_theta_c3(length):
    """C3 = 5 on theta: M_theta C3 = 2.24 N m is above the wheeled plant's yaw resistance near
    rest, so a rotation, small or saturated, reaches its goal."""
    r = _run("wheeled", 12.0, "rotation", length)
    assert grid.passes(r, LEVER), r


@pytest.mark.xfail(
    strict=True,
    reason="theta C3 = 2.5 (the paper's): M_theta C3 = 1.12 N m is below the wheeled plant's "
    "yaw resistance near rest; the rotation stalls short with or without saturation "
    "(docs/model.md 6.2)",
)
@pytest.mark.parametrize("length", (0.01, 0.5))
def test_rotation_at_the_papers_theta_c3(length):
    r = _run("wheeled", 12.0, "rotation, C3 theta 2.5", length)
    assert grid.passes(r, LEVER), r


def test_rotation_stalls_without_saturation_too():
    """The rotation's failure is the observer's bound, not windup: a 0.01 rad step that never
    saturates (peak force well inside the battery's) stalls with the filter pinned at
    -M C3."""
    plant = ma.WheeledPlant(CFG.robot, sensors=ma.Sensors.ideal())
    robot = CFG.controller_robot(plant)
    g = CFG.gains
    gains = ma.Gains(c1=g.c1, c2=g.c2, c3=(5.0, 5.0, 2.5), cutoff=g.cutoff, k1=g.k1, k2=g.k2)
    ctrl = ma.Controller(robot, gains, CFG.controller.dt)
    res = ma.simulate(ctrl, plant, np.tile([0.0, 0.0, 0.01], (4000, 1)), q0=[0.0, 0.0, 0.0])
    assert np.array_equal(res.applied[:, 2], res.tau[:, 2])  # never saturated
    assert abs(res.pose[-1, 2] - 0.01) > 1e-3
    bound = robot.inertia[2] * gains.c3[2]
    assert res.gamma_hat[-1, 2] == pytest.approx(-bound, rel=1e-6)


@pytest.mark.parametrize(
    ("vb", "move"), [(24.0, "x"), (48.0, "x"), (48.0, "diagonal"), (12.0, "rotation")]
)
def test_mujoco_plant_on_the_torque_speed_line(vb, move):
    """A second plant: the MuJoCo hubs on the motor's torque-speed line at V_b. Declared: the
    bounds; plain clipping overshoots at 24 and 48 V (the rotation too)."""
    if not grid.mujoco_available():
        pytest.skip("needs the mujoco package")
    r = _run("mujoco", vb, move, 0.5)
    assert grid.passes(r, LEVER), r
    if vb >= 24.0:
        plain = _run("mujoco", vb, move, 0.5, controller="plain")
        assert plain["mp_pct"] > grid.MP_BOUND, plain


def test_the_committed_tables_are_the_scripts():
    """The tables in docs/model.md have the script's format and its number of rows; their
    numbers come from a full run (``--write``; ``--check`` compares)."""
    text = grid.DOC.read_text()
    sat = grid.committed_table(text, grid.NAME).splitlines()
    assert len(sat) == 2 + 5 * len(grid.VOLTAGES)
    assert sat[0].startswith("| plant, sensors, actuator | V_b |")
    odo = grid.committed_table(text, grid.ODOMETRY).splitlines()
    assert len(odo) == 2 + 2 * len(grid.VOLTAGES)


def test_small_rotation_reaches_its_goal_at_the_default_gains():
    """The same 0.01 rad step at the default theta C3 = 5: the bound M C3 exceeds the yaw
    resistance, the observer leaves it, and the heading settles on the goal."""
    plant = ma.WheeledPlant(CFG.robot, sensors=ma.Sensors.ideal())
    ctrl = ma.Controller(CFG.controller_robot(plant), ma.Gains(), CFG.controller.dt)
    res = ma.simulate(ctrl, plant, np.tile([0.0, 0.0, 0.01], (4000, 1)), q0=[0.0, 0.0, 0.0])
    assert abs(res.pose[-1, 2] - 0.01) < 1e-5
