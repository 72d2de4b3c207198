"""Closed loop (eq. 17, corrected; eq. 19): disturbance rejection with model error."""

from __future__ import annotations

import numpy as np
import pytest

from mecanum_adrc import Controller, Disturbance, Gains, PaperPlant, Robot, simulate

ROBOT = Robot()
M = ROBOT.inertia
PAPER = Gains.paper()  # the paper's gains: eq. 17 at the paper's numbers
K1 = PAPER.k1
GAMMA = 5.0  # N on x, inside the C3 bound (|Gamma / M| = 1 < 2.5)


def regulate(observer, rejection, dt=1e-3, seconds=20.0):
    n = int(round(seconds / dt))
    plant = PaperPlant(
        dt=dt,
        mass_error=0.2 * M,  # the true plant is 20 % heavier than the model
        disturbance=Disturbance.constant([GAMMA, 0.0, 0.0]),
    )
    res = simulate(
        Controller(gains=PAPER, dt=dt, observer=observer, rejection=rejection),
        plant,
        np.zeros((n, 3)),
    )
    tail = slice(3 * n // 4, None)
    return res, res.pose[tail, 0].mean(), res.gamma_hat[tail, 0].mean()


@pytest.mark.parametrize("observer", ["implicit", "explicit"])
def test_without_rejection_the_error_is_gamma_over_m_k1(observer):
    """At rest qdd = 0, so Gamma = delta, and tau = -M K1 e1 must balance it."""
    _, err, _ = regulate(observer, rejection=False)
    expected = GAMMA / (M[0] * K1[0])  # 0.04 m
    assert err == pytest.approx(expected, rel=0.02)


def test_implicit_rejection_removes_the_error():
    res, err, est = regulate("implicit", rejection=True)
    assert abs(err) < 1e-6
    assert np.max(np.abs(res.pose[-5000:, 0])) < 1e-6
    assert est == pytest.approx(GAMMA, rel=1e-3)


def test_explicit_rejection_is_at_least_20x_better_than_none():
    _, err_off, _ = regulate("explicit", rejection=False)
    _, err_on, est = regulate("explicit", rejection=True)
    assert abs(err_on) * 20 < abs(err_off)
    assert est == pytest.approx(GAMMA, rel=1e-2)


def test_explicit_residual_is_first_order_in_dt():
    """Forward Euler with a discontinuous sign term leaves an O(dt) offset (chattering)."""
    dts = np.array([2e-3, 1e-3, 5e-4, 2.5e-4])
    residual = np.array([abs(regulate("explicit", True, dt=dt)[1]) for dt in dts])
    slope = np.polyfit(np.log(dts), np.log(residual), 1)[0]
    assert 0.7 < slope < 1.3


def test_tracks_a_move_with_feedforward_and_no_disturbance():
    """Ideal plant, exact model: the quintic move is tracked with a tiny error."""
    dt = 1e-3
    t_move = 2.0
    n = 3000
    t = np.arange(n) * dt
    u = np.clip(t / t_move, 0, 1)
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    sd = np.where(t < t_move, (30 * u**2 - 60 * u**3 + 30 * u**4) / t_move, 0.0)
    sdd = np.where(t < t_move, (60 * u - 180 * u**2 + 120 * u**3) / t_move**2, 0.0)
    goal = np.array([-0.5, 0.5, 0.0])
    res = simulate(
        Controller(dt=dt),
        PaperPlant(dt=dt),
        np.outer(s, goal),
        np.outer(sd, goal),
        np.outer(sdd, goal),
    )
    assert np.max(np.abs(res.error)) < 1e-3
    np.testing.assert_allclose(res.pose[-1], goal, atol=1e-5)
