"""The extended state observer (eq. 13) and the disturbance estimate M C3 LPF(s)."""

from __future__ import annotations

import numpy as np
import pytest

from mecanum_adrc import Controller, Disturbance, Gains, PaperPlant, Robot, simulate

ROBOT = Robot()
M = ROBOT.inertia
C3 = Gains().c3


def hold_origin(disturbance, *, observer="implicit", rejection=False, seconds=20.0, dt=1e-3):
    """Regulate the robot at the origin under a disturbance; return the run."""
    n = int(round(seconds / dt))
    ctrl = Controller(dt=dt, observer=observer, rejection=rejection)
    plant = PaperPlant(dt=dt, disturbance=disturbance)
    return simulate(ctrl, plant, np.zeros((n, 3)))


@pytest.mark.parametrize("observer", ["implicit", "explicit"])
@pytest.mark.parametrize("force", [[5.0, -3.0, 0.2], [-10.0, 8.0, -0.3]])
def test_estimate_converges_inside_the_c3_bound(observer, force):
    force = np.array(force)
    assert np.all(np.abs(force / M) < C3)  # inside the bound
    res = hold_origin(Disturbance.constant(force), observer=observer)
    settled = res.gamma_hat[-2000:].mean(axis=0)
    np.testing.assert_allclose(settled, force, rtol=0.02)
    np.testing.assert_allclose(res.gamma[-1], force, rtol=1e-9)  # no model error: Gamma = delta


def test_implicit_sign_term_equals_the_equivalent_control():
    """In the sliding regime C3 s = M^-1 Gamma exactly (docs/model.md, section 4)."""
    force = np.array([5.0, -3.0, 0.2])
    res = hold_origin(Disturbance.constant(force))
    np.testing.assert_allclose(res.observer_input[-1], force / M / C3, rtol=1e-9)
    np.testing.assert_allclose(res.x1_hat[-1], res.pose[-1], atol=1e-15)


@pytest.mark.parametrize("observer", ["implicit", "explicit"])
def test_estimate_saturates_beyond_the_c3_bound(observer):
    """|M^-1 Gamma| = 1.6 C3 > C3: the sign term sits at +1 and the estimate at M C3."""
    force = np.array([1.6 * M[0] * C3[0], 0.0, 0.0])
    res = hold_origin(Disturbance.constant(force), observer=observer)
    assert np.all(res.observer_input[-2000:, 0] == 1.0)
    assert res.gamma_hat[-1, 0] == pytest.approx(M[0] * C3[0], rel=1e-6)
    # The observer has lost the measured position: a visible, persistent innovation.
    assert np.all(res.pose[-2000:, 0] - res.x1_hat[-2000:, 0] > 1e-4)


def test_velocity_estimate_tracks_a_moving_robot():
    """Sinusoidal motion under a sinusoidal disturbance inside the bound: xh2 follows qd."""
    dt = 1e-3
    t = np.arange(8000) * dt
    w = 2.0
    pos = np.stack([0.1 * np.sin(w * t), 0.05 * np.cos(w * t), 0.0 * t], axis=1)
    vel = np.stack([0.1 * w * np.cos(w * t), -0.05 * w * np.sin(w * t), 0.0 * t], axis=1)
    acc = np.stack([-0.1 * w * w * np.sin(w * t), -0.05 * w * w * np.cos(w * t), 0.0 * t], axis=1)
    plant = PaperPlant(dt=dt, disturbance=Disturbance.sine([3.0, 2.0, 0.0], [1.0, 1.5, 1.0]))
    res = simulate(Controller(dt=dt), plant, pos, vel, acc)
    late = slice(4000, None)
    assert np.max(np.abs(res.x2_hat[late] - res.velocity[late])) < 0.02 * 0.1 * w
    assert np.max(np.abs(res.x1_hat[late] - res.pose[late])) < 1e-4


def test_reset_puts_the_observer_at_the_given_state():
    ctrl = Controller()
    ctrl.reset([1.0, 2.0, 0.5], [0.1, 0.0, 0.0])
    np.testing.assert_array_equal(ctrl.x1_hat, [1.0, 2.0, 0.5])
    np.testing.assert_array_equal(ctrl.x2_hat, [0.1, 0.0, 0.0])
    np.testing.assert_array_equal(ctrl.disturbance, [0.0, 0.0, 0.0])
