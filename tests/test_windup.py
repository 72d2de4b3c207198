"""Anti-windup for a known per-wheel torque limit (docs/model.md, section 6.2).

The controller scales its force as a whole so that no wheel torque exceeds the limit (the
direction of the generalized force kept), takes the scaled force as applied, and conditions the
law's position term on a braking curve. Judged on the true pose of a saturated 0.5 m diagonal
step at Gains.from_bandwidth(20, 1) with 200 rad/s cut-offs, on the wheeled plant (its wheel
torques clipped one by one at the motors' 1.5 N m stall torque, and its own battery limit) and
on the paper plant with the same clipping, against plain clipping with the applied force fed
back (``simulate(..., anti_windup=True)``, the documented practice).
"""

from __future__ import annotations

import numpy as np
import pytest

import mecanum_adrc as ma
from mecanum_adrc.simulation import ClippedWheelTorques

GAINS = ma.Gains.from_bandwidth(20.0, 1.0, cutoff=200.0)
#: The wheeled plant's motor at its 12 V battery: stall torque 1.5 N m (MotorDatasheet).
LIMIT = ma.Motor().stall_wheel_torque(12.0)
KIN = ma.Kinematics()
M = ma.Robot().inertia
GOAL = np.array([0.5, 0.5, 0.0])


def saturated_step(plant, **kw) -> tuple[float, float]:
    """Overshoot along the diagonal (fraction of the 0.707 m move) and the final x-y error (m)
    of the true pose after 4 s."""
    pos = np.tile(GOAL, (4000, 1))
    r = ma.simulate(ma.Controller(gains=GAINS, **kw), plant, pos, q0=[0.0, 0.0, 0.0])
    length = float(np.linalg.norm(GOAL[:2]))
    along = r.pose[:, :2] @ (GOAL[:2] / length)
    return float((along.max() - length) / length), float(np.abs(r.pose[-1, :2] - GOAL[:2]).max())


def test_limit_name_and_options_are_checked():
    assert LIMIT == pytest.approx(1.5, rel=1e-12)
    c = ma.Controller(torque_limit=1.5)
    assert c.torque_limit == 1.5 and ma.Controller().torque_limit == np.inf
    with pytest.raises(ValueError, match="torque_limit"):
        ma.Controller(torque_limit=0.0)
    with pytest.raises(ValueError, match="torque_limit"):
        ma.Controller(torque_limit=float("nan"))
    with pytest.raises(ValueError, match="braking"):
        ma.Controller(torque_limit=1.5, braking=-1.0)


def test_braking_deceleration_follows_from_the_limit():
    """Section 6.2: at any heading, sqrt 2 (|Fx| + |Fy|) + |Fm| / d <= 4 limit / r keeps every
    wheel torque within the limit; half of the per-axis force it guarantees, over M."""
    r = ma.Robot()
    f = 4.0 * 1.5 / r.wheel_radius / (2.0 * np.sqrt(2.0) + 1.0)
    want = 0.5 * np.array([f, f, f * r.d]) / M
    np.testing.assert_allclose(ma.Controller(torque_limit=1.5).braking_deceleration, want)
    # The guarantee: those forces at once, at any heading and any signs, respect the limit.
    for theta in np.linspace(-np.pi, np.pi, 13):
        for signs in [(1, 1, 1), (1, -1, 1), (-1, 1, -1), (1, 1, -1)]:
            force = np.array(signs) * np.array([f, f, f * r.d])
            assert np.abs(KIN.wheel_torques(force, theta)).max() <= 1.5 * (1 + 1e-12)
    # A declared lower deceleration (traction) takes over where it is lower.
    c = ma.Controller(torque_limit=1.5, braking=(1.0, 1.0, 1e3))
    np.testing.assert_allclose(c.braking_deceleration, [0.5, 0.5, want[2]])


def test_scaling_keeps_the_direction_and_is_what_the_observer_takes():
    """No position error (no conditioning), a large velocity error: the force is the linear
    law's scaled so that the largest wheel torque is the limit, at the measured heading."""
    theta = 0.3
    y, p, v = [0.1, -0.2, theta], [0.1, -0.2, theta], [3.0, -1.0, 2.0]
    free = ma.Controller(gains=GAINS)
    lim = ma.Controller(gains=GAINS, torque_limit=1.5)
    for c in (free, lim):
        c.reset(y, full=True)
    t0, t1 = free.step(y, p, v), lim.step(y, p, v)
    peak = np.abs(KIN.wheel_torques(t0, theta)).max()
    assert peak > 1.5
    np.testing.assert_allclose(t1, t0 * 1.5 / peak, rtol=1e-12)
    assert np.abs(KIN.wheel_torques(t1, theta)).max() == pytest.approx(1.5, rel=1e-12)
    np.testing.assert_array_equal(lim.last_force, t1)


@pytest.mark.parametrize("e", [0.01, 0.05, 0.3])
def test_braking_curve_replaces_the_linear_position_term_beyond_it(e):
    """From rest at the pose (estimates at rest), target at distance e on x: the linear law is
    -M K1 e; beyond |e| = 2 a_b K2^2 / K1^2 the velocity command is the braking curve
    sqrt(2 a_b |e|), the force -M K2 sqrt(2 a_b e) (no scaling: a large limit)."""
    a_b = 2.0
    c = ma.Controller(gains=GAINS, torque_limit=1e6, braking=2.0 * a_b)
    assert c.braking_deceleration[0] == pytest.approx(a_b)
    k1, k2 = GAINS.k1[0], GAINS.k2[0]
    y = [0.0, 0.0, 0.0]
    c.reset(y, full=True)
    tau = c.step(y, [-e, 0.0, 0.0])
    linear = M[0] * k1 * e
    curve = M[0] * k2 * np.sqrt(2.0 * a_b * e)
    expected = linear if e <= 2.0 * a_b * k2**2 / k1**2 else curve
    assert tau[0] == pytest.approx(-expected, rel=1e-12)  # towards the target at -e
    assert tau[1] == 0.0 and tau[2] == 0.0


def wheeled(vb: float):
    return ma.WheeledPlant(sensors=ma.Sensors.ideal(), battery_voltage=vb)


@pytest.mark.parametrize("vb", [12.0, 24.0, 48.0])
def test_saturated_step_on_the_wheeled_plant(vb):
    """Torque limit 1.5 N m known, and the traction: the plant's slip_acceleration is that of
    a move along x or y (four wheels); along the diagonal two wheels carry it and each axis gets
    half (section 6.2). Overshoot <= 1 %, final error <= 0.1 mm. Plain clipping: at 48 V (the
    torque clip binding rather than the battery) it overshoots by more than 10 %."""
    a = wheeled(vb).slip_acceleration / 2.0
    kw = {"torque_limit": LIMIT, "braking": (a, a, 1e3)}
    over, final = saturated_step(ClippedWheelTorques(wheeled(vb), LIMIT), **kw)
    assert over <= 0.01 and final <= 1e-4, (over, final)
    plain_over, plain_final = saturated_step(ClippedWheelTorques(wheeled(vb), LIMIT))
    assert plain_final <= 1e-4  # it settles, eventually
    if vb == 48.0:
        assert plain_over > 0.10, plain_over


@pytest.mark.parametrize(
    "kw",
    [
        {},
        {"disturbance": ma.Disturbance.constant((5.0, -5.0, 0.1)), "mass_error": (1.0, 1.0, 0.02)},
    ],
)
def test_saturated_step_on_the_paper_plant(kw):
    """The paper plant (no traction limit) with clipped wheel torques: the torque limit alone,
    overshoot <= 1 % and final error <= 0.1 mm."""
    over, final = saturated_step(
        ClippedWheelTorques(ma.PaperPlant(**kw), LIMIT), torque_limit=LIMIT
    )
    assert over <= 0.01 and final <= 1e-4, (over, final)


def test_snapshot_carries_the_limit():
    c = ma.Controller(gains=GAINS, torque_limit=1.5, braking=(2.0, 2.0, 20.0))
    for _ in range(10):
        c.step([0.0, 0.0, 0.0], [0.5, 0.5, 0.0])
    d = ma.Controller.from_state(c.snapshot())
    assert d.torque_limit == 1.5
    np.testing.assert_array_equal(d.braking_deceleration, c.braking_deceleration)
    for _ in range(10):
        y = [1e-3, 1e-3, 0.0]
        np.testing.assert_array_equal(c.step(y, [0.5, 0.5, 0.0]), d.step(y, [0.5, 0.5, 0.0]))


def test_saturated_step_on_the_mujoco_plant():
    """The MuJoCo plant with a pure 1.5 N m torque clip per hub (no torque-speed line) and its
    0.7 roller friction: traction mu g / sqrt 2 along an axis, half per axis on the diagonal.
    Plain clipping overshoots by more than 10 %; with the limit and the traction declared,
    <= 1 % and final error <= 0.1 mm."""
    pytest.importorskip("mujoco")
    from mecanum_adrc.mujoco_plant import MujocoPlant

    a = 0.7 * 9.81 / np.sqrt(2.0) / 2.0
    kw = {"torque_limit": LIMIT, "braking": (a, a, 1e3)}
    over, final = saturated_step(MujocoPlant(no_load_rate=1e3), **kw)
    assert over <= 0.01 and final <= 1e-4, (over, final)
    plain_over, _ = saturated_step(MujocoPlant(no_load_rate=1e3))
    assert plain_over > 0.10, plain_over
