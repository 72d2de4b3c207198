"""The paper's experiment on the ideal plant, checked against the closed-loop math."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from mecanum_adrc import Robot
from mecanum_adrc.config import default_config
from mecanum_adrc.experiments import (
    JSON_SCHEMA,
    PAPER_TABLES,
    make_profile,
    run_comparison,
)


def paper_config():
    cfg = default_config()
    return dataclasses.replace(cfg, experiment=dataclasses.replace(cfg.experiment, plant="paper"))


@pytest.fixture(scope="module")
def result():
    """The comparison on the paper's ideal plant (eq. 9)."""
    return run_comparison(paper_config())


def test_every_profile_ran_on_the_same_window(result):
    exp = default_config().experiment
    assert list(result.runs) == list(exp.profiles)
    lengths = {len(run.result.time) for run in result.runs.values()}
    assert lengths == {int(round((exp.duration + exp.settle) / 1e-3)) + 1}


def test_timed_profiles_share_duration_and_peak_velocity():
    """Trapezoid (accel fraction 1/3) and jerk-limited (v = 1.5 D/T, a = 6 D/T^2, j = 72 D/T^3)
    reach the cubic's peak velocity 1.5 D/T and last T."""
    exp = default_config().experiment
    d = np.abs(np.subtract(exp.goal, exp.start))
    t = np.linspace(0, exp.duration, 40001)
    for kind in ("trapezoid", "cubic", "jerk_limited"):
        prof = make_profile(kind, exp)
        assert prof.duration == pytest.approx(exp.duration, rel=1e-12)
        peak = np.abs(prof.sample(t).velocity).max(axis=0)
        np.testing.assert_allclose(peak, 1.5 * d / exp.duration, rtol=1e-6, atol=1e-15)


def test_step_follows_the_critically_damped_response(result):
    """Exact model, no disturbance: e'' = -K1 e - K2 e', wn = 5 rad/s, zeta = 1, so
    e(t) = e0 (1 + wn t) exp(-wn t), without overshoot."""
    run = result.runs["step"].result
    wn = np.sqrt(default_config().gains.k1[0])
    e0 = np.subtract(default_config().experiment.start, default_config().experiment.goal)
    analytic = np.outer((1 + wn * run.time) * np.exp(-wn * run.time), e0)
    np.testing.assert_allclose(run.error, analytic, atol=2e-3 * np.abs(e0).max())
    m = result.runs["step"].metrics
    np.testing.assert_allclose(m["overshoot_pct"], 0.0, atol=1e-6)
    rmse = np.sqrt(np.mean(analytic**2, axis=0))
    np.testing.assert_allclose(m["rmse"][:2], rmse[:2], rtol=0.02)


def test_smooth_profiles_track_with_no_overshoot_on_the_ideal_plant(result):
    exp = default_config().experiment
    d = np.abs(np.subtract(exp.goal, exp.start)).max()
    for kind in ("trapezoid", "cubic", "quintic", "jerk_limited"):
        m = result.runs[kind].metrics
        assert np.all(m["overshoot_pct"] < 0.01)
        assert np.all(m["max_abs_error"] < 1e-3 * d)
        np.testing.assert_array_equal(m["rmse"][2], 0.0)  # theta untouched: exact zero


def test_profiles_with_acceleration_jumps_show_larger_jerk(result):
    """Cubic and trapezoid jump in acceleration (jerk ~ jump / dt); quintic and jerk-limited
    have bounded jerk (peak 60 D/T^3 ... 72 D/T^3 of the reference, plus the loop's response)."""
    jerk = {k: r.metrics["peak_jerk"][0] for k, r in result.runs.items()}
    exp = default_config().experiment
    d = abs(exp.goal[0] - exp.start[0])
    bounded = 72 * d / exp.duration**3 * 2
    assert jerk["quintic"] < bounded and jerk["jerk_limited"] < bounded
    assert min(jerk["cubic"], jerk["trapezoid"]) > 20 * max(jerk["quintic"], jerk["jerk_limited"])


def test_json_schema(result):
    data = json.loads(result.dumps())
    assert data["schema"] == JSON_SCHEMA
    assert set(data["profiles"]) == set(result.runs)
    for kind, entry in data["profiles"].items():
        assert set(entry["metrics"]) >= {"overshoot_pct", "rmse", "settling_time", "peak_jerk"}
        for values in entry["metrics"].values():
            assert set(values) == {"x", "y", "theta"}
        assert entry["duration"] == result.runs[kind].duration
    assert data["paper"] == json.loads(json.dumps(PAPER_TABLES))
    assert data["config"]["robot"]["mass"] == Robot().mass


def test_a_disturbance_and_model_error_are_rejected():
    """5 N on y with 20 % mass error: the implicit loop still ends on the goal."""
    from mecanum_adrc import Disturbance

    cfg = paper_config()
    cfg = dataclasses.replace(
        cfg, experiment=dataclasses.replace(cfg.experiment, profiles=("cubic",))
    )
    res = run_comparison(
        cfg,
        disturbance=Disturbance.constant([0.0, 5.0, 0.0]),
        mass_error=0.2 * Robot().inertia,
    )
    run = res.runs["cubic"].result
    np.testing.assert_allclose(run.pose[-1], cfg.experiment.goal, atol=1e-6)


@pytest.fixture(scope="module")
def wheeled():
    """The default comparison: the wheeled plant with encoders and IMU, plus shaped runs."""
    cfg = default_config()
    assert cfg.experiment.plant == "wheeled" and cfg.experiment.sensors == "odometry_imu"
    exp = dataclasses.replace(cfg.experiment, shaping_rate=100.0, shaping_jerk=5000.0)
    return run_comparison(dataclasses.replace(cfg, experiment=exp))


def test_wheeled_step_saturates_the_battery_and_slips(wheeled):
    """A 0.5 m step asks for 62.5 N; four 1.5 N m stall-torque motors behind a 12 V battery
    cannot give it: the voltage sits at the limit and the wheels slip."""
    step = wheeled.runs["step"]
    assert step.extra["peak_voltage"] == pytest.approx(12.0, rel=1e-12)
    assert np.max(np.abs(step.result.applied - step.result.tau)) > 1.0  # saturated
    smooth = wheeled.runs["cubic"]
    assert smooth.extra["peak_voltage"] < 12.0
    assert step.extra["peak_wheel_slip"] > 10 * smooth.extra["peak_wheel_slip"]
    assert step.extra["peak_current"] > 2 * smooth.extra["peak_current"]


def test_shaped_runs_respect_the_limits(wheeled):
    dt = wheeled.config.controller.dt
    for kind in ("step", "cubic", "quintic"):
        tau = wheeled.runs[f"{kind}_shaped"].result.tau
        rate = np.diff(tau, axis=0) / dt
        assert np.max(np.abs(rate)) <= 100.0 * (1 + 1e-9)
        assert np.max(np.abs(np.diff(rate, axis=0) / dt)) <= 5000.0 * (1 + 1e-6)
    # Shaping the step's force lowers its peak current and power.
    plain, shaped = wheeled.runs["step"].extra, wheeled.runs["step_shaped"].extra
    assert shaped["peak_current"] < plain["peak_current"]
    assert shaped["peak_power"] < plain["peak_power"]


def test_wheeled_json_is_strict(wheeled):
    data = json.loads(wheeled.dumps())
    assert data["config"]["experiment"]["plant"] == "wheeled"
    assert "step_shaped" in data["profiles"]
    assert set(data["profiles"]["step"]["extra"]) >= {"peak_current", "peak_power"}
