"""Measurement-latency compensation (docs/model.md, section 6.1).

The controller runs its observer on the delayed measurement with the force it sent that many
periods earlier and predicts over the delay with the nominal model and the forces sent since.
Judged on the true pose, on the paper plant (a delay line around it, written here) and on the
wheeled plant (its sensors' own delay). The analytic property (the compensated loop is the
undelayed one on the nominal plant) is crates/adrc-core/tests/latency.rs; here its Python face.
"""

from __future__ import annotations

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


def rmse(plant, latency: int, **kw) -> float:
    """RMS of the true x-y tracking error over the diagonal S-curve (0.5 m in 3 s, 1 s after)."""
    prof = profiles.make("cubic", [0.0, 0.0, 0.0], [0.5, 0.5, 0.0], duration=3.0)
    ctrl = ma.Controller(gains=GAINS, latency=latency, **kw)
    r = ma.simulate(ctrl, plant, prof, t_end=4.0)
    return float(np.sqrt(np.mean(np.sum((r.pose - r.pos_ref)[:, :2] ** 2, axis=1))))


def test_option_is_checked_and_kept():
    c = ma.Controller(latency=5)
    assert c.latency == 5 and ma.Controller().latency == 0
    with pytest.raises(ValueError, match="latency"):
        ma.Controller(latency=65)
    with pytest.raises(TypeError, match="latency"):
        ma.Controller(latency=1.5)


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
    """A random robot, gains and period, either implicit form, a latency 0-10, a torque limit
    (or none) and a declared braking deceleration (or none), a measurement stream."""
    dt = draw(finite(2e-4, 5e-3))
    observer = draw(st.sampled_from(["implicit", "boundary"]))
    return {
        "robot": draw(robots),
        "gains": draw(gain_sets(dt, "implicit")),
        "dt": dt,
        "observer": observer,
        "declared": draw(triple(1e-6, 1e-3)) if observer == "boundary" else None,
        "rejection": draw(st.booleans()),
        "latency": draw(st.integers(0, 10)),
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
    """Per step, Rust and the NumPy reference (tests/reference.py, from docs/model.md 6.1 and
    6.2) give the same force, estimates and predicted pose (tolerance of test_agreement.py;
    the implicit form compared up to its sensitivity horizon, as there; with a torque limit the
    scaling couples the axes, so up to the shortest horizon of the three)."""
    dt, n = case["dt"], case["n_steps"]
    pos, vel, acc, y = streams(case)
    options = {
        "observer": case["observer"], "rejection": case["rejection"],
        "noise": case["declared"], "latency": case["latency"],
        "torque_limit": case["torque_limit"], "braking": case["braking"],
    }  # fmt: skip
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
