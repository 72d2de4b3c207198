"""The MuJoCo plant (real MuJoCo, no mocks): geometry against J, open-loop kinematics, slip,
sensors, the paper's experiment, Monte-Carlo in worker processes.

Physics behind the checks (docs/plant.md, section 3): with rolling without slip the wheel rates
are ``(1/r) J nu``, so the body twist equals ``Kinematics.body_twist`` of the measured wheel
rates; the traction acts along the 45-degree roller axes only, so along x the floor can
accelerate the robot by at most ``a* = mu g / sqrt 2``; beyond that the wheel surface runs ahead
of the ground.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from paths import PACKAGE_ROOT

pytest.importorskip("mujoco")

from mecanum_adrc import Controller, Kinematics, PlantProtocol, Robot, Sensors, profiles, simulate
from mecanum_adrc.config import Config, ExperimentConfig
from mecanum_adrc.montecarlo import monte_carlo
from mecanum_adrc.mujoco_plant import ROLLER_SIGNS, WHEELS, MujocoPlant, roller_shape

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def plant():
    return MujocoPlant()


def _push(p, tau, periods):
    p.reset()
    for _ in range(periods):
        p.advance(tau)


def test_it_implements_the_protocol_and_the_timestep_divides_dt(plant):
    assert isinstance(plant, PlantProtocol)
    assert plant.substeps * plant.timestep == pytest.approx(plant.dt, rel=1e-12)
    with pytest.raises(ValueError, match="timestep"):
        MujocoPlant(timestep=3e-4)


def test_the_roller_pattern_is_the_one_of_the_kinematics(plant):
    """Row i of J is (1, s_i, s_i px_i - py_i) for a wheel at (px_i, py_i) whose contact roller
    lies along (1, s_i) / sqrt 2 (pure rolling: the contact velocity has no component along the
    roller axis). Read p_i and s_i from the compiled model."""
    m, d = plant.model, plant.data
    plant.reset()
    jac = Kinematics(Robot()).jacobian
    for i, name in enumerate(WHEELS):
        hub = m.body(name).id
        px, py = m.body_pos[hub][:2]
        bottom = m.body(f"r{i}_0").id  # the roller at the bottom at wheel angle 0
        axis = d.xmat[bottom].reshape(3, 3)[:, 2]  # its z axis: the roller axis (world = body)
        axis = axis * np.sign(axis[0])
        assert axis[2] == pytest.approx(0.0, abs=2e-2)  # on the ground plane (small tilt)
        s = axis[1] / axis[0]
        assert s == pytest.approx(ROLLER_SIGNS[i], abs=2e-2)
        np.testing.assert_allclose(jac[i], [1.0, round(s), round(s) * px - py], atol=1e-12)


def test_the_roller_envelope_is_the_wheel_circle_to_second_order():
    a, b, rho = roller_shape(0.03, 0.012)
    beta = np.linspace(-math.pi / 12, math.pi / 12, 101)
    height = rho * np.cos(beta) + np.sqrt(
        a * a * np.sin(beta) ** 2 / 2 + b * b * np.cos(beta) ** 2 + b * b * np.sin(beta) ** 2 / 2
    )
    assert np.max(np.abs(height - 0.03)) < 3e-5  # m: 30 um over the 15-degree arc


@pytest.mark.parametrize(
    ("axis", "tau", "tol"),
    [(0, [1.0, 0.0, 0.0], 0.01), (1, [0.0, 1.0, 0.0], 0.04), (2, [0.0, 0.0, 0.05], 0.02)],
    ids=["forward", "lateral", "yaw"],
)
def test_open_loop_twist_at_low_torque_matches_the_kinematics(plant, axis, tau, tol):
    _push(plant, tau, 300)
    nu = plant.body_twist
    kin = plant.kin.body_twist(plant.wheel_rate)
    assert nu[axis] > 0.02  # it moved, in the pushed direction
    assert nu[axis] == pytest.approx(kin[axis], rel=tol)
    others = [j for j in range(3) if j != axis]
    assert np.all(np.abs(nu[others]) < 1e-3 * abs(nu[axis]))  # and only there
    assert np.max(np.abs(plant.wheel_slip)) < 0.05 * abs(nu[axis])


def _accelerate(p, force):
    """Mean x acceleration (m/s^2) over periods 20..80 under a constant world force from rest."""
    p.reset()
    for _ in range(20):
        p.advance(force)
    v0, t0 = p.velocity[0], p.time
    for _ in range(60):
        p.advance(force)
    return (p.velocity[0] - v0) / (p.time - t0)


def test_slip_appears_beyond_the_traction_limit(plant):
    """Along x the floor can give at most a* = mu g / sqrt 2 (traction along the 45-degree
    roller axes). Below it the robot accelerates as demanded, tau / M_eq with M_eq = m + 4 Iw /
    r^2, and the wheels roll; at three times a* it accelerates at about a* and the wheel surface
    runs ahead of the ground."""
    robot = plant.robot
    m_eq = robot.mass + 4 * robot.wheel_inertia / robot.wheel_radius**2
    a_star = plant.friction * 9.80665 / math.sqrt(2)
    accel = _accelerate(plant, [0.5 * a_star * m_eq, 0.0, 0.0])
    assert accel == pytest.approx(0.5 * a_star, rel=0.03)
    assert np.max(np.abs(plant.wheel_slip)) < 0.005  # m/s: creep of the soft contact
    accel = _accelerate(plant, [3.0 * a_star * m_eq, 0.0, 0.0])
    assert 0.85 * a_star < accel < 1.1 * a_star
    surface = robot.wheel_radius * plant.wheel_rate
    assert np.all(surface - plant.body_twist[0] > 0.05)  # m/s
    assert np.all(plant.wheel_slip < -0.05)  # negative: the wheels run ahead


def test_reset_puts_the_pose_and_a_body_push_follows_the_heading(plant):
    plant.reset([0.1, -0.2, 0.5])
    np.testing.assert_allclose(plant.pose, [0.1, -0.2, 0.5], atol=1e-12)
    assert plant.time == 0.0
    push = Kinematics.body_to_world([1.0, 0.0, 0.0], 0.5)
    for _ in range(200):
        plant.advance(push)
    v = plant.velocity
    assert math.atan2(v[1], v[0]) == pytest.approx(0.5, abs=0.01)
    assert plant.time == pytest.approx(0.2)


def test_tracker_noise_and_its_seed():
    p = MujocoPlant(sensors=Sensors(source="tracker", tracker_noise=1e-3, imu_bias=0.0), seed=3)
    rows = []
    for _ in range(400):
        p.advance([0.0, 0.0, 0.0])
        rows.append(p.measure() - p.pose)
    err = np.array(rows)
    std = err[:, :2].std(axis=0)
    assert np.all(np.abs(std - 1e-3) < 5 * 1e-3 / math.sqrt(2 * 400))  # 5 sigma
    p.reset()
    p.advance([0.0, 0.0, 0.0])
    np.testing.assert_array_equal(p.measure() - p.pose, err[0])  # same seed, same stream
    ideal = MujocoPlant()
    ideal.advance([1.0, 0.0, 0.0])
    np.testing.assert_array_equal(ideal.measure(), ideal.pose)


def test_a_closed_loop_move_tracks_on_the_mujoco_plant(plant):
    move = profiles.cubic([0.0, 0.0, 0.0], [-0.1, 0.1, 0.0], 1.0)
    res = simulate(Controller(), plant, move, t_end=1.5)
    assert np.all(np.abs(res.error) < 0.01)
    assert np.all(np.isfinite(res.gamma)) and res.wheel_slip.shape == (1501, 4)
    assert np.isnan(res.wheel_voltage).all()


def test_compare_cli_runs_on_mujoco(tmp_path):
    out = tmp_path / "m.json"
    cmd = [sys.executable, "-m", "mecanum_adrc", "compare", "--plant", "mujoco", "--quiet"]
    cmd += ["--profiles", "cubic", "--duration", "1.0", "--settle", "0.3", "--sensors", "tracker"]
    cmd += ["--json", str(out)]
    subprocess.run(cmd, check=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": PACKAGE_ROOT})
    data = json.loads(out.read_text())
    m = data["profiles"]["cubic"]["metrics"]
    for key in ("rmse", "max_abs_error", "peak_abs_tau"):
        assert all(math.isfinite(v) for v in m[key].values()), key
    assert data["config"]["experiment"]["plant"] == "mujoco"


def test_monte_carlo_in_worker_processes_is_bit_identical_whatever_the_worker_count():
    exp = ExperimentConfig(
        plant="mujoco", sensors="tracker", goal=(-0.1, 0.1, 0.0), duration=0.5, settle=0.1
    )
    cfg = Config(experiment=exp)
    one = monte_carlo(cfg, profile="cubic", trials=3, seed=7, threads=1)
    two = monte_carlo(cfg, profile="cubic", trials=3, seed=7, threads=2)
    assert one.trials == 3
    for key, value in one.metrics.items():
        np.testing.assert_array_equal(value, two.metrics[key], err_msg=key)
    assert np.all(np.isfinite(one.metrics["rmse"]))
    assert len({float(x) for x in one.metrics["rmse"][:, 0]}) == 3  # the trials differ
