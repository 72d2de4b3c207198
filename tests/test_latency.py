"""Measurement-latency compensation (docs/model.md, section 6.1).

The controller runs its observer on the delayed measurement with the force held over its
sample interval and predicts over the delay with the nominal model and the forces sent since.
The latency is declared in periods (``latency=d``) or in seconds (``latency_time=L``, also a
fractional ``(d + f) dt``). Judged on the true pose, on the paper plant (a delay line around it,
written here), on the wheeled plant (its sensors' own delay), with a fractional delay on both
(run at dt / 4 and sampled late by whole sub-periods: exact at the fractional times), and on
the nominal plant integrated analytically here (NumPy, from the equations). The analytic
property (the compensated loop is the undelayed one on the nominal plant) is also
crates/adrc-core/tests/latency.rs; the O(1) predictor against the direct O(d) sum is
crates/adrc-core/src/control/latency.rs and, through the reference, the last test here.
"""

from __future__ import annotations

import collections
import math

import numpy as np
import pytest
import reference as ref
from hypothesis import given
from hypothesis import strategies as st
from strategies import finite, robots
from test_agreement import (
    MANY,
    assert_agree,
    comparison_horizon,
    gain_sets,
    rust_gains,
    rust_robot,
    streams,
    trajectories,
    triple,
)

import mecanum_adrc as ma
from mecanum_adrc import profiles
from mecanum_adrc.simulation import PlantWrapper

GAINS = ma.Gains.from_bandwidth(20.0, 1.0, cutoff=200.0)


class Delayed(PlantWrapper):
    """A core PaperPlant whose measurement is the pose of ``d`` periods earlier."""

    def __init__(self, d: int, **kw: object) -> None:
        super().__init__(ma.PaperPlant(**kw))
        self.d = d

    def reset(self, q0, v0):
        super().reset(q0, v0)
        self.line = [np.array(self.inner.pose)] * (self.d + 1)

    def advance(self, tau):
        applied = super().advance(tau)
        self.line = [np.array(self.inner.pose), *self.line[:-1]]
        return applied

    def measure(self):
        return self.line[-1]


class SubSampled(PlantWrapper):
    """``inner`` (built at the period dt / n) driven with the force held over n of its periods,
    its true pose measured ``lag`` of them late: a delay of ``lag / n`` control periods, the
    pose sampled exactly at the fractional times (no interpolation)."""

    def __init__(self, inner, n: int, lag: int) -> None:
        super().__init__(inner)
        self.n, self.lag = n, lag

    dt = property(lambda self: self.inner.dt * self.n, doc="Control period (s).")

    def reset(self, q0, v0):
        super().reset(q0, v0)
        pose = np.array(self.inner.pose)
        self.line = collections.deque([pose] * (self.lag + 1), maxlen=self.lag + 1)

    def advance(self, tau):
        applied = np.zeros(3)
        for _ in range(self.n):
            out = self.inner.advance(tau)
            applied += np.asarray(tau if out is None else out, dtype=float)
            self.line.append(np.array(self.inner.pose))
        return applied / self.n  # the mean force delivered over the period

    def measure(self):
        return self.line[0]


def rmse(plant, latency: int | None = None, **kw) -> float:
    """RMS of the true x-y tracking error over the diagonal S-curve (0.5 m in 3 s, 1 s after)."""
    prof = profiles.make("cubic", [0.0, 0.0, 0.0], [0.5, 0.5, 0.0], duration=3.0)
    ctrl = ma.Controller(gains=GAINS, latency=latency, **kw)
    r = ma.simulate(ctrl, plant, prof, t_end=4.0)
    return float(np.sqrt(np.mean(np.sum((r.pose - r.pos_ref)[:, :2] ** 2, axis=1))))


def test_option_is_checked_and_kept():
    c = ma.Controller(latency=5)
    assert c.latency == 5 and ma.Controller().latency == 0
    assert c.latency_time == pytest.approx(5e-3) and ma.Controller().latency_time == 0.0
    with pytest.raises(ValueError, match="latency"):
        ma.Controller(latency=65)
    with pytest.raises(TypeError, match="latency"):
        ma.Controller(latency=1.5)


def test_latency_time_is_kept_and_split_into_periods():
    """Seconds: a whole number of periods (within 1e-9 relative) is the case in periods; a
    fractional one keeps its whole periods in ``latency`` and the seconds as given."""
    c = ma.Controller(latency_time=2.5e-3)
    assert (c.latency, c.latency_time) == (2, 2.5e-3)
    c = ma.Controller(dt=2e-3, latency_time=0.006)  # 0.006 / 0.002 = 2.9999999999999996
    assert (c.latency, c.latency_time) == (3, 0.006)
    c = ma.Controller(latency_time=0.4e-3)
    assert (c.latency, c.latency_time) == (0, 0.4e-3)
    assert ma.Controller(latency_time=0.064).latency == 64
    assert ma.Controller.from_state(c.snapshot()).latency_time == 0.4e-3


@pytest.mark.parametrize(
    ("kw", "words"),
    [
        ({"latency_time": math.nan}, "must be finite"),
        ({"latency_time": math.inf}, "must be finite"),
        ({"latency_time": -1e-4}, "must be >= 0"),
        ({"latency_time": 0.0641}, "at most 64 control periods"),
        ({"latency_time": 0.2, "dt": 2e-3}, "at most 64 control periods"),
        ({"latency": 2, "latency_time": 2e-3}, "left out when latency"),
        ({"latency": 0, "latency_time": 2e-3}, "left out when latency"),
    ],
)
def test_latency_time_is_validated_by_name(kw, words):
    """NaN, infinite, negative, beyond 64 periods, or given together with ``latency``: a
    ValueError whose one-line message names ``latency_time``."""
    with pytest.raises(ValueError, match="latency_time") as e:
        ma.Controller(**kw)
    message = str(e.value)
    assert words in message and message.startswith("latency_time") and "\n" not in message


def test_config_and_cli_declare_the_latency_in_seconds(tmp_path):
    """``[controller] latency_time`` (s) and the CLI's ``--latency-time SECONDS``: kept, dumped,
    refused together with ``latency`` (by name); on the CLI either option replaces the config
    file's declaration, and both at once are refused."""
    import json
    import subprocess
    import sys

    from mecanum_adrc import config

    cfg = config.from_dict({"controller": {"latency_time": 2.5e-3}})
    c = cfg.make_controller()
    assert (c.latency, c.latency_time) == (2, 2.5e-3)
    assert cfg.to_dict()["controller"]["latency_time"] == 2.5e-3
    assert config.from_dict(cfg.to_dict()) == cfg
    assert "latency_time" not in config.default_config().to_dict()["controller"]
    with pytest.raises(ValueError, match="latency_time"):
        config.from_dict({"controller": {"latency": 2, "latency_time": 2e-3}})
    with pytest.raises(ValueError, match="latency_time"):
        config.from_dict({"controller": {"latency_time": -1.0}})
    toml = tmp_path / "c.toml"
    toml.write_text("[controller]\nlatency = 2\n")
    js = tmp_path / "out.json"
    args = ["compare", "--config", str(toml), "--profiles", "cubic", "--duration", "1",
            "--settle", "0.2", "--latency-time", "0.0025", "--json", str(js),
            "--quiet"]  # fmt: skip
    subprocess.run([sys.executable, "-m", "mecanum_adrc", *args], check=True)
    got = json.loads(js.read_text())["config"]["controller"]
    assert got["latency_time"] == 0.0025 and "latency" not in got
    both = [sys.executable, "-m", "mecanum_adrc", "compare", "--latency", "2",
            "--latency-time", "0.002", "--quiet"]  # fmt: skip
    r = subprocess.run(both, capture_output=True, text=True)
    assert r.returncode == 2 and "not allowed with argument" in r.stderr


def exact_flow(m, mu, q, v, f, h):
    """Pose and velocity after h (s) of ``m qdd + mu qd = f`` from (q, v) under the held force
    f, per axis (NumPy arrays of 3), from the equations: ``a = mu / m``,
    ``v(h) = v e^(-a h) + f / mu (1 - e^(-a h))``,
    ``q(h) = q + v (1 - e^(-a h)) / a + f / mu (h - (1 - e^(-a h)) / a)``; without friction
    ``q + v h + f h^2 / (2 m)``, ``v + f h / m``."""
    q1, v1 = q + v * h + f * h * h / (2.0 * m), v + f * h / m
    fr = mu > 0.0
    a = np.where(fr, mu / m, 1.0)
    one = -np.expm1(-a * h)  # 1 - e^(-a h)
    muf = np.where(fr, mu, 1.0)
    q2 = q + v * one / a + f / muf * (h - one / a)
    v2 = v * (1.0 - one) + f / muf * one
    return np.where(fr, q2, q1), np.where(fr, v2, v1)


@pytest.mark.parametrize("friction", [(0.0, 0.0, 0.0), None, (30.0, 20.0, 2.0)])
@pytest.mark.parametrize("periods", [0.3, 2.5, 7.25, 40.6])
def test_fractional_delay_predicts_the_true_pose_on_the_nominal_plant(friction, periods):
    """The nominal plant integrated analytically, its pose measured at ``t_k - L`` with
    ``L = (d + f) dt`` (at rest at the start before 0): the sample falls f dt before a period
    boundary; with L declared in seconds, the pose the controller predicts for now is the true
    pose to 1e-10 relative, and the loop is the undelayed one (rejection off, section 6.1)."""
    dt = 1e-3
    robot = ma.Robot() if friction is None else ma.Robot(friction=friction)
    m, mu = np.array(robot.inertia), np.array(robot.friction)
    prof = profiles.make("cubic", [0.0, 0.0, 0.0], [0.5, 0.5, 0.1], duration=2.0)
    n = 2500
    t = np.arange(n) * dt
    sample = prof.sample(t)
    ref_p, ref_v, ref_a = sample.position, sample.velocity, sample.acceleration

    def run(lag):
        ctrl = ma.Controller(robot, GAINS, dt, rejection=False, latency_time=lag or None)
        ctrl.reset([0.0] * 3, full=True)
        qs, vs, taus = [np.zeros(3)], [np.zeros(3)], []  # state at every period boundary

        def pose_at(s):
            if s <= 0.0:
                return np.zeros(3)
            j = min(int(math.floor(s / dt)), len(taus) - 1)
            return exact_flow(m, mu, qs[j], vs[j], taus[j], s - j * dt)[0]

        truth, predicted = [], []
        for k in range(n):
            tau = np.array(ctrl.step(pose_at(t[k] - lag), ref_p[k], ref_v[k], ref_a[k]))
            truth.append(qs[k])
            predicted.append(np.array(ctrl.predicted_pose))
            taus.append(tau)
            q1, v1 = exact_flow(m, mu, qs[k], vs[k], tau, dt)
            qs.append(q1)
            vs.append(v1)
        return np.array(truth), np.array(predicted)

    truth, predicted = run(periods * dt)
    scale = 1.0 + np.max(np.abs(truth), axis=1, keepdims=True)
    assert np.max(np.abs(predicted - truth) / scale) < 1e-10
    undelayed, _ = run(0.0)
    assert np.max(np.abs(undelayed - truth) / scale) < 1e-10


def test_predicted_pose_is_the_true_pose_on_the_nominal_plant():
    """No disturbance, no model error, noiseless: the prediction over d = 7 periods is the true
    current pose, and the compensated loop is the undelayed one (rejection off: the estimate
    of the discretization's own mismatch is not fed forward)."""
    d = 7
    prof = profiles.make("cubic", [0.0, 0.0, 0.0], [0.5, 0.5, 0.1], duration=2.0)
    ctrl = ma.Controller(gains=GAINS, latency=d, rejection=False)
    undelayed = ma.simulate(ma.Controller(gains=GAINS, rejection=False), ma.PaperPlant(), prof)
    plant = Delayed(d)
    plant.reset(prof.start, [0.0] * 3)
    ctrl.reset(prof.start, full=True)
    u = undelayed
    for k in range(len(u.time)):
        ctrl.step(plant.measure(), u.pos_ref[k], u.vel_ref[k], u.acc_ref[k])
        np.testing.assert_allclose(ctrl.predicted_pose, plant.pose, rtol=0, atol=1e-12)
        np.testing.assert_allclose(plant.pose, undelayed.pose[k], rtol=0, atol=1e-12)
        plant.advance(ctrl.last_force)


@pytest.mark.parametrize("d", [2, 5, 10])
def test_paper_plant_with_model_error(d):
    """A 20 % mass error (the model's prediction is wrong, the delay pure): declared, within
    20 % of the undelayed RMSE; undeclared, more than 10 times it."""
    kw = {"mass_error": (1.0, 1.0, 0.02)}
    base = rmse(Delayed(0, **kw), 0)
    assert rmse(Delayed(d, **kw), d) <= 1.2 * base
    assert rmse(Delayed(d, **kw), 0) >= 10.0 * base


@pytest.mark.parametrize("d", [1, 2, 5])
def test_wheeled_plant_with_its_sensor_delay(d):
    """The wheeled plant's tracker delayed by d periods (noise-free sensors). Its contact
    resistance jumps at start and stop, which the delayed observer sees d periods late: the
    compensated RMSE grows with d (docs/model.md 6.1), but stays a fifth or less of the
    uncompensated one, and at one period within 20 % of the undelayed run."""

    def plant(delay):
        s = ma.Sensors(
            source="tracker", tracker_noise=0.0, imu_noise=0.0, imu_bias=0.0, encoder_counts=2**30,
            speed_window=1, delay=delay,
        )  # fmt: skip
        return ma.WheeledPlant(sensors=s)

    base = rmse(plant(0), 0)
    declared, undeclared = rmse(plant(d), d), rmse(plant(d), 0)
    assert declared <= 0.2 * undeclared
    if d == 1:
        assert declared <= 1.2 * base
    assert undeclared >= 5.0 * base


#: RMSE relative to the undelayed run, measured with the tests below (docs/model.md 6.1).
FRACTIONAL_PAPER = (0.25, 2.5, 5.25)
FRACTIONAL_WHEELED = (0.5, 1.5, 2.5)


def rounded_rmse(plant, periods: float) -> float:
    """The better of the two whole-period declarations around a fractional delay."""
    return min(
        rmse(plant(), math.floor(periods)) if periods >= 1.0 else math.inf,
        rmse(plant(), math.ceil(periods)),
    )


@pytest.mark.parametrize("periods", FRACTIONAL_PAPER)
def test_fractional_delay_on_the_paper_plant_with_model_error(periods):
    """A 20 % mass error, the pose measured (d + f) dt late (f = 1/4, 1/2): with the latency
    declared in seconds the RMSE is within 20 % of the undelayed run's (measured 1.002, 1.028,
    1.072 at 0.25, 2.5, 5.25 periods); undeclared 5 to 100 times it, and declared rounded to
    whole periods 4 times or more the fractional declaration (measured 5-14 times the
    undelayed run)."""
    kw = {"mass_error": (1.0, 1.0, 0.02)}
    lag = round(4 * periods)

    def plant(lag=lag):
        return SubSampled(ma.PaperPlant(dt=1e-3 / 4, **kw), 4, lag)

    base = rmse(plant(0))
    declared = rmse(plant(), latency_time=periods * 1e-3)
    assert declared <= 1.2 * base
    assert rmse(plant()) >= 4.0 * base
    assert rounded_rmse(plant, periods) >= 4.0 * declared


@pytest.mark.parametrize("periods", FRACTIONAL_WHEELED)
def test_fractional_delay_on_the_wheeled_plant(periods):
    """The wheeled plant's true pose measured (d + 1/2) dt late. Its contact resistance jumps
    at start and stop, which the delayed observer sees late, so the declared RMSE grows with
    the delay as with whole periods (measured 1.07, 1.23, 1.39 times the undelayed run at 0.5,
    1.5, 2.5 periods); it stays within 20 % at half a period, a third or less of the undeclared
    run (3.6-17 times) and at most 0.4 of the better whole-period declaration (3.5-3.7
    times)."""
    sensors = ma.Sensors(
        source="tracker", tracker_noise=0.0, imu_noise=0.0, imu_bias=0.0, encoder_counts=2**30,
        speed_window=1,
    )  # fmt: skip
    lag = round(4 * periods)

    def plant(lag=lag):
        return SubSampled(ma.WheeledPlant(dt=1e-3 / 4, sensors=sensors), 4, lag)

    base = rmse(plant(0))
    declared = rmse(plant(), latency_time=periods * 1e-3)
    if periods < 1.0:
        assert declared <= 1.2 * base
    assert declared <= 0.35 * rmse(plant())
    assert declared <= 0.4 * rounded_rmse(plant, periods)


def test_snapshot_reset_and_rebase_keep_the_sent_forces():
    """The ring of sent forces is state: a restored controller continues bit-identically; a
    full reset forgets it (as if at rest before), a bumpless one keeps it."""
    rng = np.random.default_rng(3)
    a = ma.Controller(gains=GAINS, latency=4, observer="boundary", noise=1e-5)
    for _ in range(30):
        a.step(rng.normal(0.0, 1e-4, 3), [0.01, 0.0, 0.0])
    b = ma.Controller.from_state(a.snapshot())
    c = ma.Controller.from_state(a.snapshot())
    c.reset(a.x1_hat)  # bumpless: keeps the forces
    d = ma.Controller.from_state(a.snapshot())
    for _ in range(20):
        y = rng.normal(0.0, 1e-4, 3)
        np.testing.assert_array_equal(a.step(y, [0.01, 0.0, 0.0]), b.step(y, [0.01, 0.0, 0.0]))
    np.testing.assert_array_equal(a.predicted_pose, b.predicted_pose)
    d.reset([0.0] * 3, full=True)
    fresh = ma.Controller(gains=GAINS, latency=4, observer="boundary", noise=1e-5)
    y = [1e-4, 0.0, 0.0]
    np.testing.assert_array_equal(d.step(y, [0.01, 0.0, 0.0]), fresh.step(y, [0.01, 0.0, 0.0]))
    assert c.latency == 4


@st.composite
def delayed_cases(draw: st.DrawFn) -> dict:
    """A random robot, gains and period, either implicit form, a latency in periods (0-64) or
    in seconds (whole or fractional periods, 0-64; not both), a torque limit (or none) and a
    declared braking deceleration (or none), a measurement stream."""
    dt = draw(finite(2e-4, 5e-3))
    observer = draw(st.sampled_from(["implicit", "boundary"]))
    return {
        "robot": draw(robots),
        "gains": draw(gain_sets(dt, "implicit")),
        "dt": dt,
        "observer": observer,
        "declared": draw(triple(1e-6, 1e-3)) if observer == "boundary" else None,
        "rejection": draw(st.booleans()),
        # In periods (0-64), or in seconds: whole or fractional periods, up to 64.
        "latency": draw(st.none() | st.integers(0, 64)),
        "latency_time": draw(st.none() | st.integers(0, 64).map(float) | finite(0.0, 64.0)),
        "torque_limit": draw(st.sampled_from([math.inf, 0.5, 5.0])),
        "braking": draw(st.none() | triple(0.1, 20.0)),
        "n_steps": draw(st.integers(50, 300)),
        "reference": draw(trajectories()),
        "measurement": draw(trajectories()),
        # The implicit form with noise far above its band C3 dt^2 re-enters the sliding band
        # on most steps; together with a heavily saturated force its rounding differences grew
        # past the horizon heuristic of test_agreement.py (1.3e-9 relative, 1e-4 m noise), so
        # its noise stays near the band; the boundary form (its purpose) takes the larger one.
        "noise": draw(st.sampled_from([0.0, 1e-6] + ([1e-4] if observer == "boundary" else []))),
        "seed": draw(st.integers(0, 2**32 - 1)),
    }


@MANY
@given(delayed_cases())
def test_latency_and_torque_limit_agree_with_the_reference(case: dict) -> None:
    """Per step, Rust (the O(1) predictor of window sums) and the NumPy reference
    (tests/reference.py, the direct O(d) prediction sub-interval by sub-interval, from
    docs/model.md 6.1 and 6.2) give the same force, estimates and predicted pose (tolerance of
    test_agreement.py;
    the implicit form compared up to its sensitivity horizon, as there; with a torque limit the
    scaling couples the axes, so up to the shortest horizon of the three)."""
    dt, n = case["dt"], case["n_steps"]
    pos, vel, acc, y = streams(case)
    options = {
        "observer": case["observer"], "rejection": case["rejection"],
        "noise": case["declared"], "torque_limit": case["torque_limit"],
        "braking": case["braking"],
    }  # fmt: skip
    if case["latency_time"] is not None:
        options["latency_time"] = case["latency_time"] * dt
    elif case["latency"] is not None:
        options["latency"] = case["latency"]
    rust = ma.Controller(rust_robot(case["robot"]), rust_gains(case["gains"]), dt, **options)
    expected = ref.ReferenceController(case["robot"], case["gains"], dt, **options)
    rust.reset(y[0], None, full=True)
    expected.reset(y[0], None)
    keys = ("tau", "x1_hat", "x2_hat", "disturbance", "predicted_pose")
    got: dict[str, list] = {k: [] for k in (*keys, "s")}
    want: dict[str, list] = {k: [] for k in (*keys, "s")}
    for k in range(n):
        got["tau"].append(np.array(rust.step(y[k], pos[k], vel[k], acc[k])))
        want["tau"].append(expected.step(y[k], pos[k], vel[k], acc[k]))
        for key in keys[1:]:
            got[key].append(np.array(getattr(rust, key)))
            want[key].append(np.array(getattr(expected, key)))
        got["s"].append(np.array(rust.observer_input))
        want["s"].append(np.array(expected.observer_input))
    horizon = comparison_horizon(np.array(want["s"]), case["gains"]["c1"], dt, case["observer"])
    if math.isfinite(case["torque_limit"]):
        horizon[:] = horizon.min()  # the scaling couples the axes: one horizon for all
    for key in keys:
        assert_agree(key, np.array(got[key]), np.array(want[key]), horizon=horizon)
