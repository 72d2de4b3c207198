"""The Python plant protocol of ``simulate`` and the start pose of a reference (issue 15).

A plant written in Python runs through the Python loop of ``simulate``. The check: a
double integrator with viscous friction, ``M q'' + mu q' = tau`` per axis, advanced by its exact
zero-order-hold solution, is the same system as ``PaperPlant`` (which integrates it by RK4 with
10 sub-steps, local error O((mu h / M)^5) ~ 1e-21 here); the two closed loops agree to rounding.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from paths import PACKAGE_ROOT

import mecanum_adrc as ma
from mecanum_adrc import Controller, PaperPlant, PlantProtocol, Robot, profiles, simulate
from mecanum_adrc.exceptions import InvalidParameterError, InvalidTypeError


class DoubleIntegrator:
    """``M q'' + mu q' = tau`` per axis (world frame), tau held over each period.

    Exact discrete solution over one period h, a = mu / M, v_inf = tau / mu:

        v(h) = v_inf + (v0 - v_inf) e^{-a h}
        q(h) = q0 + v_inf h + (v0 - v_inf) (1 - e^{-a h}) / a

    and for mu = 0: v(h) = v0 + tau h / M, q(h) = q0 + v0 h + tau h^2 / (2 M).
    """

    def __init__(self, mass, friction, dt=1e-3, nominal_friction=None):
        self.m = np.asarray(mass, dtype=float)
        self.mu = np.asarray(friction, dtype=float)
        self.mu_nom = self.mu if nominal_friction is None else np.asarray(nominal_friction)
        self._dt = dt
        self.reset(np.zeros(3), np.zeros(3))

    @property
    def dt(self):
        return self._dt

    @property
    def time(self):
        return self.k * self._dt

    @property
    def pose(self):
        return self.q.copy()

    @property
    def velocity(self):
        return self.v.copy()

    def reset(self, q0, v0):
        self.q = np.array(q0, dtype=float)
        self.v = np.array(v0, dtype=float)
        self.k = 0

    def measure(self):
        return self.q.copy()

    def lumped_disturbance(self, tau):
        # Gamma = M q'' + mu_nom q' - tau with the true q'' = (tau - mu q') / M
        return (self.mu_nom - self.mu) * self.v

    def advance(self, tau):
        tau = np.asarray(tau, dtype=float)
        h = self._dt
        for i in range(3):
            m, mu, v0 = self.m[i], self.mu[i], self.v[i]
            if mu == 0.0:
                self.q[i] += v0 * h + tau[i] * h * h / (2 * m)
                self.v[i] = v0 + tau[i] * h / m
            else:
                a, vinf = mu / m, tau[i] / mu
                e = np.exp(-a * h)
                self.q[i] += vinf * h + (v0 - vinf) * (1 - e) / a
                self.v[i] = vinf + (v0 - vinf) * e
        self.k += 1
        return tau


MOVE = profiles.cubic([0.0, 0.0, 0.0], [-0.3, 0.3, 0.2], 2.0)
SIGNALS = ("pose", "velocity", "tau", "gamma", "gamma_hat", "x1_hat", "x2_hat", "measured")


def _close(a, b, what):
    for name in SIGNALS + ("observer_input", "applied", "time"):
        x, y = getattr(a, name), getattr(b, name)
        scale = max(1.0, float(np.max(np.abs(y))))
        assert np.max(np.abs(x - y)) <= 1e-9 * scale, (what, name, np.max(np.abs(x - y)))


def test_python_double_integrator_matches_the_paper_plant():
    robot = Robot()
    plant = DoubleIntegrator(robot.inertia, robot.friction)
    assert isinstance(plant, PlantProtocol)
    py = simulate(Controller(), plant, MOVE, t_end=3.0)
    rust = simulate(Controller(), PaperPlant(), MOVE, t_end=3.0)
    assert py.pose.shape == rust.pose.shape == (3001, 3)
    _close(py, rust, "friction")
    assert np.all(py.gamma == 0.0)
    assert py.wheel_slip is None and py.wheel_voltage is None
    # the plant was driven in place: it holds the final state
    np.testing.assert_allclose(plant.time, 3.001, rtol=1e-12)


def test_python_plant_without_friction_matches_the_paper_plant_with_friction_removed():
    robot = Robot()
    mu = robot.friction
    plant = DoubleIntegrator(robot.inertia, [0.0, 0.0, 0.0], nominal_friction=mu)
    rust_plant = PaperPlant(friction_error=-mu)
    py = simulate(Controller(), plant, MOVE, t_end=3.0)
    rust = simulate(Controller(), rust_plant, MOVE, t_end=3.0)
    _close(py, rust, "no friction")
    assert np.max(np.abs(py.gamma)) > 0.0  # Gamma = mu_nom q' is not zero while moving


def test_a_plant_without_lumped_disturbance_gives_nan_gamma_and_partial_wheels_nan():
    class Bare(DoubleIntegrator):
        lumped_disturbance = None  # type: ignore[assignment]

        @property
        def wheel_slip(self):
            return np.full(4, 0.5)

    robot = Robot()
    res = simulate(Controller(), Bare(robot.inertia, robot.friction), np.zeros((20, 3)))
    assert res.gamma.shape == (20, 3) and np.isnan(res.gamma).all()
    assert np.all(res.wheel_slip == 0.5)
    assert np.isnan(res.wheel_voltage).all() and np.isnan(res.wheel_current).all()


def test_a_saturating_python_plant_tells_the_controller():
    class Saturating(DoubleIntegrator):
        def advance(self, tau):
            return super().advance(np.clip(tau, -1.0, 1.0))

    robot = Robot()
    ref = np.tile([0.2, 0.0, 0.0], (50, 1))
    res = simulate(Controller(), Saturating(robot.inertia, robot.friction), ref, q0=[0, 0, 0])
    assert np.max(np.abs(res.applied)) <= 1.0 < np.max(np.abs(res.tau))


def test_the_period_must_match_and_the_message_names_plant_dt():
    robot = Robot()
    with pytest.raises(InvalidParameterError, match="plant.dt"):
        plant = DoubleIntegrator(robot.inertia, robot.friction, dt=2e-3)
        simulate(Controller(dt=1e-3), plant, MOVE)


def test_an_object_without_the_protocol_is_a_type_error_naming_what_is_missing():
    class NoMeasure:
        dt = 1e-3
        time = 0.0
        pose = velocity = np.zeros(3)

        def reset(self, q0, v0):
            pass

        def advance(self, tau):
            return tau

    assert not isinstance(NoMeasure(), PlantProtocol)
    with pytest.raises(InvalidTypeError, match="measure"):
        simulate(Controller(), NoMeasure(), np.zeros((5, 3)))


def test_plant_protocol_is_exported():
    assert ma.PlantProtocol is PlantProtocol
    assert "PlantProtocol" in ma.__all__
    assert isinstance(ma.WheeledPlant(), PlantProtocol)


# --- issue 15: where a run starts ------------------------------------------------------------


def test_a_step_profile_starts_at_its_start_and_reaches_the_goal():
    step = profiles.step([0.0, 0.0, 0.0], [-0.1, 0.1, 0.05])
    for plant in (PaperPlant(), DoubleIntegrator(Robot().inertia, Robot().friction)):
        res = simulate(Controller(), plant, step, t_end=3.0)
        np.testing.assert_array_equal(res.pose[0], step.start)
        np.testing.assert_array_equal(res.pos_ref[0], step.goal)  # s = 1 at t = 0
        assert np.all(np.abs(res.pose[-1] - step.goal) < 1e-3)
        assert res.time.size == 3001


def test_a_profile_runs_to_its_duration_by_default_and_q0_overrides_the_start():
    res = simulate(Controller(), PaperPlant(), MOVE)
    assert res.time.size == 2001 and res.time[-1] == pytest.approx(2.0)
    np.testing.assert_allclose(res.vel_ref, profiles.grid(MOVE, 1e-3).velocity)
    res = simulate(Controller(), PaperPlant(), MOVE, q0=[0.01, 0.0, 0.0])
    np.testing.assert_array_equal(res.pose[0], [0.01, 0.0, 0.0])


def test_a_step_profile_needs_t_end_and_a_profile_sample_needs_q0():
    step = profiles.step([0.0, 0.0, 0.0], [-0.1, 0.1, 0.0])
    with pytest.raises(InvalidParameterError, match="t_end"):
        simulate(Controller(), PaperPlant(), step)
    sample = profiles.grid(step, 1e-3, t_end=0.5)
    with pytest.raises(InvalidParameterError, match="q0"):
        simulate(Controller(), PaperPlant(), sample)
    res = simulate(Controller(), PaperPlant(), sample, q0=step.start)
    np.testing.assert_array_equal(res.pose[0], step.start)
    with pytest.raises(InvalidParameterError, match="vel and acc"):
        simulate(Controller(), PaperPlant(), MOVE, np.zeros((2001, 3)))
    with pytest.raises(InvalidParameterError, match="t_end"):
        simulate(Controller(), PaperPlant(), np.zeros((5, 3)), t_end=1.0)


def test_arrays_still_start_at_their_first_row():
    pos = np.tile([0.1, -0.1, 0.0], (10, 1))
    res = simulate(Controller(), PaperPlant(), pos)
    np.testing.assert_array_equal(res.pose[0], pos[0])


def test_the_package_imports_without_mujoco_and_the_plant_says_what_to_install():
    code = (
        "import sys; sys.modules['mujoco'] = None\n"  # an import of mujoco now fails
        "import mecanum_adrc, mecanum_adrc.experiments, mecanum_adrc.montecarlo\n"
        "from mecanum_adrc.mujoco_plant import MujocoPlant, mjcf\n"
        "assert '<mujoco' in mjcf()\n"
        "try:\n"
        "    MujocoPlant()\n"
        "except ImportError as exc:\n"
        "    assert 'mecanum-adrc[mujoco]' in str(exc), exc\n"
        "else:\n"
        "    raise AssertionError('no ImportError')\n"
    )
    env = {**os.environ, "PYTHONPATH": PACKAGE_ROOT}
    subprocess.run([sys.executable, "-c", code], check=True, env=env)


def test_clipped_wheel_torques_deliver_the_clipped_force() -> None:
    """Below the limit the force passes unchanged; above it every wheel torque is clipped at
    +-limit and the delivered force is the one those clipped torques make (eqs. 1-2 through
    Kinematics; not the force whose minimum-norm allocation is clipped: four wheels, three
    axes); a limit that is not finite and positive is refused."""
    from mecanum_adrc import InvalidParameterError, Kinematics, PaperPlant
    from mecanum_adrc.simulation import ClippedWheelTorques, PlantWrapper

    kin = Kinematics()
    plant = ClippedWheelTorques(PaperPlant(), 0.1)
    assert isinstance(plant, PlantWrapper) and isinstance(plant, PlantProtocol)
    plant.reset([0.0, 0.0, 0.3], [0.0, 0.0, 0.0])
    small = kin.generalized_force([0.05, -0.02, 0.01, 0.03], 0.3)
    np.testing.assert_allclose(plant.advance(small), small, rtol=1e-12, atol=1e-15)
    theta = plant.pose[2]
    big = np.array([40.0, -10.0, 1.0])
    delivered = plant.advance(big)
    wheels = np.clip(kin.wheel_torques(big, theta), -0.1, 0.1)
    np.testing.assert_allclose(delivered, kin.generalized_force(wheels, theta), rtol=1e-12)
    assert np.abs(wheels).max() == 0.1 and not np.allclose(delivered, big)  # it clipped
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(InvalidParameterError, match="limit"):
            ClippedWheelTorques(PaperPlant(), bad)
