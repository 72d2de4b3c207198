"""The closed-form tuning (docs/tuning.md): its rules, checked from the math and in closed loop."""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mecanum_adrc
from mecanum_adrc import _core


def test_signature_defaults_are_the_core_constants() -> None:
    for f in (_core.Gains.tune, _core.tuning_report):
        p = inspect.signature(f).parameters
        assert p["dt"].default == _core.DEFAULT_DT
        assert p["torque_limit"].default == _core.DEFAULT_TORQUE_LIMIT
        assert p["ratio"].default == _core.DEFAULT_TUNE_RATIO
        assert p["zeta"].default == _core.DEFAULT_TUNE_ZETA
        assert p["noise_fraction"].default == _core.DEFAULT_NOISE_FRACTION


def test_hand_computed_case() -> None:
    """No noise, no latency, dt = 1 ms: wo dt = 0.2 gives wo = 200, wn = 40 rad/s; the force
    limit 4 T / r = 200 N (x, y), 200 d = 68 N m (theta), C3 = F / M."""
    robot = _core.Robot()
    g = _core.Gains.tune(robot, 1e-3)
    m = robot.inertia
    np.testing.assert_allclose(g.k1, 1600.0)
    np.testing.assert_allclose(g.k2, 80.0)
    np.testing.assert_allclose(g.c1, 400.0)
    np.testing.assert_allclose(g.c2, 40000.0)
    np.testing.assert_allclose(g.cutoff, 200.0)
    np.testing.assert_allclose(g.c3, [200.0 / m[0], 200.0 / m[1], 200.0 * robot.d / m[2]])
    r = _core.tuning_report(robot, 1e-3)
    assert r["gains"] == g
    assert r["limit"] == ["discrete"] * 3
    np.testing.assert_allclose(r["linear"]["observer_bandwidth"], 200.0)
    np.testing.assert_allclose(r["linear"]["controller_bandwidth"], 40.0)
    np.testing.assert_allclose(r["pid"]["bandwidth"], 40.0)
    # the baselines accept them as they are
    _core.LinearAdrc(robot, **r["linear"], dt=1e-3)
    _core.Pid(robot, **r["pid"], dt=1e-3)


def test_latency_rule() -> None:
    """wo latency = 0.35 rad: 2 ms at ratio 5 gives wn = 0.35 / (5 x 0.002) = 35 rad/s."""
    r = _core.tuning_report(latency=2e-3)
    np.testing.assert_allclose(r["wn"], 35.0, rtol=1e-12)
    assert r["limit"] == ["latency"] * 3


def test_predicted_force_noise_is_measured_in_closed_loop() -> None:
    """The noise rule's force std (exact H2 norm of the sliding-regime map) against the std of
    tau regulating the paper plant at the origin with white measurement noise of the declared
    std: within 5 %."""
    sigma = np.array([5e-5, 5e-5, 5e-4])
    r = _core.tuning_report(noise=sigma)
    assert r["limit"] == ["noise"] * 3
    np.testing.assert_allclose(r["tau_noise"], 0.05 * r["force_limit"], rtol=1e-9)
    c = _core.Controller(_core.Robot(), r["gains"], 1e-3)
    p = _core.PaperPlant(dt=1e-3)
    rng = np.random.default_rng(7)
    taus = []
    for _ in range(6000):
        t = c.step(p.measure() + sigma * rng.standard_normal(3), (0.0, 0.0, 0.0))
        taus.append(t)
        p.advance(t)
    measured = np.std(np.array(taus[1000:]), axis=0)
    np.testing.assert_allclose(measured, r["tau_noise"], rtol=0.05)


@given(
    dt=st.floats(2e-4, 5e-3),
    noise=st.floats(0.0, 2e-4),
    latency=st.floats(0.0, 0.02),
    torque=st.floats(0.5, 5.0),
    ratio=st.floats(3.0, 10.0),
    grow=st.floats(1.05, 3.0),
)
def test_stable_and_monotone(dt, noise, latency, torque, ratio, grow) -> None:
    """Every returned gain set builds a controller (which refuses gains outside the discrete
    stability region) in both observer forms; more noise or more latency never raises wn."""
    kw = dict(latency=latency, torque_limit=torque, ratio=ratio)
    sig = (noise, noise, 5.0 * noise)
    base = _core.tuning_report(dt=dt, noise=sig, **kw)
    for observer in ("implicit", "explicit"):
        _core.Controller(_core.Robot(), base["gains"], dt, observer=observer)
    noisier = _core.tuning_report(dt=dt, noise=tuple(x * grow + 1e-7 for x in sig), **kw)
    later = _core.tuning_report(dt=dt, noise=sig, **{**kw, "latency": latency * grow + 1e-4})
    assert np.all(noisier["wn"] <= base["wn"] * (1 + 1e-12))
    assert np.all(later["wn"] <= base["wn"] * (1 + 1e-12))
    for i in range(3):
        if noisier["limit"][i] == "noise":
            assert noisier["wn"][i] < base["wn"][i]
        if later["limit"][i] == "latency":
            assert later["wn"][i] < base["wn"][i]


@pytest.mark.parametrize(
    ("kw", "name"),
    [
        ({"dt": 0.0}, "dt"),
        ({"noise": -1e-3}, "noise"),
        ({"noise": (0.0, math.nan, 0.0)}, "noise"),
        ({"latency": -1.0}, "latency"),
        ({"torque_limit": 0.0}, "torque_limit"),
        ({"torque_limit": math.inf}, "torque_limit"),
        ({"ratio": 0.5}, "ratio"),
        ({"zeta": 0.0}, "zeta"),
        ({"noise_fraction": 1.5}, "noise_fraction"),
        ({"noise": 1.0, "torque_limit": 1e-3}, "noise"),
    ],
)
def test_bad_inputs_are_named(kw, name) -> None:
    with pytest.raises(mecanum_adrc.InvalidParameterError, match=rf"^{name}\b") as e:
        _core.Gains.tune(**kw)
    assert "\n" not in str(e.value)
    with pytest.raises(mecanum_adrc.InvalidParameterError, match=rf"^{name}\b"):
        _core.tuning_report(**kw)


def test_types_are_checked() -> None:
    with pytest.raises(mecanum_adrc.InvalidTypeError, match="torque_limit"):
        _core.Gains.tune(torque_limit="1")
    with pytest.raises(mecanum_adrc.InvalidTypeError, match="robot"):
        _core.Gains.tune(robot=1.0)
