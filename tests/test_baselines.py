"""The baseline controllers (linear ADRC, PID) from Python: the same loop as the paper's ADRC,
judged from the math (docs/model.md section 11)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from mecanum_adrc import (
    Controller,
    Disturbance,
    InvalidParameterError,
    LinearAdrc,
    PaperPlant,
    Pid,
    Robot,
    simulate,
)


def _regulate(ctrl, d, n=6000):
    plant = PaperPlant(disturbance=Disturbance.constant(d))
    z = np.zeros((n, 3))
    return simulate(ctrl, plant, z, z, z, q0=[0.0, 0.0, 0.0])


@pytest.mark.parametrize(
    "ctrl",
    [
        LinearAdrc(observer_bandwidth=100.0, controller_bandwidth=10.0),
        Pid(bandwidth=10.0),
        Controller(),
    ],
    ids=["ladrc", "pid", "adrc"],
)
def test_every_controller_removes_a_constant_disturbance(ctrl) -> None:
    """Each has an integrating (or estimating) channel: no steady-state error under a constant
    force, and its disturbance estimate is that force."""
    d = np.array([2.0, -1.5, 0.05])
    res = _regulate(ctrl, d)
    assert np.abs(res.pose[-1]).max() < 1e-5
    np.testing.assert_allclose(res.gamma_hat[-1], d, rtol=1e-3, atol=1e-6)


def test_linear_adrc_estimates_the_friction_at_constant_speed() -> None:
    """At constant speed v the total disturbance of the linear ESO is the friction -mu v."""
    n, dt, v = 4000, 1e-3, 0.05
    t = np.arange(n) * dt
    pos = np.zeros((n, 3))
    pos[:, 0] = v * t
    vel = np.zeros((n, 3))
    vel[:, 0] = v
    ctrl = LinearAdrc(observer_bandwidth=200.0, controller_bandwidth=20.0)
    res = simulate(ctrl, PaperPlant(), pos, vel, np.zeros((n, 3)), q0=[0.0, 0.0, 0.0])
    mu = Robot().friction[0]
    assert res.gamma_hat[-1, 0] == pytest.approx(-mu * v, abs=1e-4)
    assert abs(res.pose[-1, 0] - pos[-1, 0]) < 1e-6


def test_pid_gains_place_a_triple_pole() -> None:
    g = Pid(bandwidth=[2.0, 5.0, 10.0], filter_ratio=8.0).gains
    w = np.array([2.0, 5.0, 10.0])
    np.testing.assert_array_equal(g["kd"], 3 * w)
    np.testing.assert_array_equal(g["kp"], 3 * w * w)
    np.testing.assert_array_equal(g["ki"], w**3)
    np.testing.assert_array_equal(g["derivative_filter"], 1 / (8.0 * w))


@pytest.mark.parametrize("cls", ["ladrc", "pid"])
def test_bad_measurements_are_refused_and_copies_are_independent(cls) -> None:
    c = (
        LinearAdrc(observer_bandwidth=100.0, controller_bandwidth=10.0)
        if cls == "ladrc"
        else Pid(bandwidth=10.0)
    )
    c.reset([0.0, 0.0, 0.0])
    with pytest.raises(InvalidParameterError, match="y"):
        c.step([np.nan, 0.0, 0.0], [0.1, 0.0, 0.0])
    d = copy.copy(c)
    a = c.step([0.0, 0.0, 0.0], [0.1, 0.0, 0.0])
    b = d.step([0.0, 0.0, 0.0], [0.1, 0.0, 0.0])
    np.testing.assert_array_equal(a, b)
    assert np.all(np.isfinite(a))
    assert type(c).__name__ in repr(c)
