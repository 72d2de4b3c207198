"""Faults in the loop: measurement channel, actuator, timing (docs/reliability.md)."""

from __future__ import annotations

import numpy as np
import pytest

from mecanum_adrc import (
    Controller,
    Disturbance,
    Gains,
    InvalidParameterError,
    PaperPlant,
    Robot,
    Status,
)

DT = 1e-3
GAMMA = 5.0  # N on x, inside the C3 bound
# The fault policy's documented numbers are for the paper's gains (docs/reliability.md).
PAPER = Gains.paper()
# Recovery bound: five time constants of the slowest Butterworth (zeta = 1/sqrt(2),
# wc = 17.5 rad/s): 5 / (zeta wc) = 0.40 s = 400 samples (docs/reliability.md).
RECOVERY = int(np.ceil(5 / (np.sqrt(0.5) * min(PAPER.cutoff)) / DT))


def ramp(k):
    """x moves at 0.05 m/s for 2 s, then holds -0.1 m: position, velocity."""
    moving = k * DT < 2.0
    return np.array([-0.05 * min(k * DT, 2.0), 0.0, 0.0]), np.array([-0.05 * moving, 0.0, 0.0])


def run(fault=lambda k, y: y, n=6000, ctrl=None, times=None, tau_limit=None):
    """Closed loop on the paper's plant with a constant disturbance; `fault(k, y)` corrupts the
    measurement. Returns per-step arrays."""
    c = Controller(gains=PAPER, dt=DT) if ctrl is None else ctrl
    p = PaperPlant(dt=DT, disturbance=Disturbance.constant([GAMMA, 0.0, 0.0]))
    p.reset([0.0, 0.0, 0.0])
    c.reset([0.0, 0.0, 0.0], full=True)
    out = {k: [] for k in ("err", "x1", "y", "gh", "status", "tau")}
    for k in range(n):
        q = p.pose.copy()
        y = fault(k, q.copy())
        t = None if times is None else times[k]
        pos, vel = ramp(k)
        tau = c.step(y, pos, vel, t=t)
        applied = tau if tau_limit is None else np.clip(tau, -tau_limit, tau_limit)
        p.advance(applied)
        out["err"].append(p.pose[0] - pos[0])
        out["x1"].append(c.x1_hat[0])
        out["y"].append(q[0])
        out["gh"].append(c.disturbance[0])
        out["status"].append(c.status)
        out["tau"].append(tau.copy())
    return {k: np.array(v) for k, v in out.items()}


@pytest.fixture(scope="module")
def nominal():
    return run()


@pytest.mark.parametrize("bad", [None, [np.nan, 0.0, 0.0], [0.0, np.inf, 0.0]])
def test_off_measurement_holds_output_and_state(bad):
    c = Controller(gains=PAPER, dt=DT)
    c.step([0.001, 0.0, 0.0], [0.0, 0.0, 0.0])
    before = (c.x1_hat, c.x2_hat, c.disturbance, c.last_force)
    tau = c.step(bad, [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(tau, before[3])
    for a, b in zip((c.x1_hat, c.x2_hat, c.disturbance), before[:3], strict=True):
        np.testing.assert_array_equal(a, b)
    assert Status(c.status) == Status.MEASUREMENT_INVALID
    assert c.held_steps == 1 and c.fault_count == 1
    c.step([0.001, 0.0, 0.0], [0.0, 0.0, 0.0])
    assert Status(c.status) & Status.RECOVERING and c.held_steps == 0


def test_strict_mode_raises_and_leaves_state(nominal):
    c = Controller(gains=PAPER, dt=DT, strict=True)
    c.step([0.001, 0.0, 0.0], [0.0, 0.0, 0.0])
    snap = c.snapshot()
    with pytest.raises(InvalidParameterError, match="y"):
        c.step([np.nan, 0.0, 0.0], [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(c.snapshot(), snap)


def test_dropout_while_moving_recovers_within_the_documented_bound(nominal):
    lost = range(1000, 1100)  # 0.1 s without measurements, mid-ramp
    r = run(lambda k, y: None if k in lost else y)
    assert np.all(r["status"][1000:1100] == Status.MEASUREMENT_INVALID)
    assert r["status"][1100] & Status.RECOVERING
    after = slice(1100 + RECOVERY, None)
    np.testing.assert_allclose(r["x1"][after], r["y"][after], atol=1e-6)
    np.testing.assert_allclose(r["gh"][after], GAMMA, rtol=0.02)
    assert np.max(np.abs(r["err"][after])) < 1.5 * np.max(np.abs(nominal["err"]))
    assert abs(r["err"][-1]) < 1e-6


def test_intermittent_dropouts(nominal):
    rng = np.random.default_rng(0)
    r = run(lambda k, y: None if rng.random() < 0.1 else y)
    assert 0.05 < np.mean(r["status"] & Status.MEASUREMENT_INVALID > 0) < 0.15
    assert np.max(np.abs(r["err"])) < 3 * np.max(np.abs(nominal["err"]))
    assert np.max(np.abs(r["err"][-1000:])) < 1e-3  # 1 % of the 0.1 m move
    assert abs(r["gh"][-1000:].mean() - GAMMA) < 0.02 * GAMMA


def test_garbage_is_gated_when_a_gate_is_set(nominal):
    def spike(k, y):
        return y + np.array([1e3, 0.0, 0.0]) if k == 3000 else y

    ungated = run(spike)
    gated = run(spike, ctrl=Controller(gains=PAPER, dt=DT, innovation_gate=0.01))
    assert gated["status"][3000] == Status.INNOVATION_GATED
    assert np.max(np.abs(ungated["err"][3000:])) > 0.1  # one 1 km spike throws it off
    assert np.max(np.abs(gated["err"][3000:])) < 1e-3  # held over: no visible effect


def test_wrong_offset_is_tracked_as_truth():
    """An offset sensor cannot be detected: the loop regulates the measured pose, so the true
    pose ends at reference - offset."""
    r = run(lambda k, y: y + np.array([0.01, 0.0, 0.0]))
    assert r["err"][-1] == pytest.approx(-0.01, abs=1e-6)


def test_slow_sensor_sample_and_hold_stays_bounded(nominal):
    held = {}

    def slow(k, y):
        if k % 10 == 0:
            held["y"] = y
        return held["y"]

    r = run(slow)
    assert np.max(np.abs(r["err"])) < 3 * np.max(np.abs(nominal["err"]))
    assert abs(r["err"][-1]) < 1e-6


def _delayed(delay):
    buf = []

    def delayed(k, y):
        buf.append(y)
        return buf[max(0, len(buf) - 1 - delay)]

    return delayed


@pytest.mark.parametrize("delay", [1, 5, 20])
def test_delayed_measurement_stays_stable(delay):
    r = run(_delayed(delay))
    assert np.max(np.abs(r["err"][3000:])) < 1e-3
    assert abs(r["err"][-1]) < 1e-6


@pytest.mark.parametrize(("delay", "declared"), [(1, 0), (5, 0), (1, 1), (5, 5), (20, 20)])
def test_delayed_measurement_with_the_default_gains(delay, declared):
    """The default gains (faster than the paper's) take a few undeclared samples of delay; a
    longer one must be declared (``latency=``), which the predictor then removes."""
    r = run(_delayed(delay), ctrl=Controller(dt=DT, latency=declared))
    assert np.max(np.abs(r["err"][3000:])) < 1e-3
    assert abs(r["err"][-1]) < 1e-6


def test_stuck_sensor_while_moving_is_not_detected():
    """A frozen sensor reads as a robot that does not move: the controller pushes on, the
    status stays 0. Documented as a limit: a watchdog on the measurement belongs to the user."""
    r = run(lambda k, y: np.zeros(3) if k >= 500 else y, n=1500)
    assert np.all(r["status"][500:] == 0)
    assert abs(r["err"][-1]) > 0.01


def test_noise_is_filtered_but_visible():
    rng = np.random.default_rng(1)
    r = run(lambda k, y: y + rng.normal(0.0, 1e-5, 3))
    assert np.max(np.abs(r["err"][3000:])) < 1e-3
    assert abs(r["gh"][-2000:].mean() - GAMMA) < 0.05 * GAMMA


def test_actuator_saturation_with_applied_force_feedback_does_not_wind_up():
    """tau clipped at 6 N: the disturbance (5 N) is still balanced. Told the applied force,
    the observer estimates 5 N; not told, it sees a force it never got and is wrong."""
    limit = 6.0

    def loop(feedback):
        c = Controller(gains=PAPER, dt=DT)
        p = PaperPlant(dt=DT, disturbance=Disturbance.constant([GAMMA, 0.0, 0.0]))
        p.reset([0.0, 0.0, 0.0])
        c.reset([0.0, 0.0, 0.0], full=True)
        gh = []
        for k in range(8000):
            tau = c.step(p.pose, [-0.3 if k < 4000 else -0.3, 0.0, 0.0])
            applied = np.clip(tau, -limit, limit)
            if feedback:
                c.set_applied_force(applied)
            p.advance(applied)
            gh.append(c.disturbance[0])
        return np.array(gh), p.pose

    with_fb, pose = loop(True)
    assert abs(with_fb[-1] - GAMMA) < 0.02 * GAMMA
    assert pose[0] == pytest.approx(-0.3, abs=1e-4)


def test_timestamps_on_the_nominal_grid_match_untimed_steps(nominal):
    times = np.arange(6000) * DT
    r = run(times=times)
    np.testing.assert_allclose(r["tau"], nominal["tau"], rtol=1e-9, atol=1e-9)
    assert np.all(r["status"] == 0)


def test_jitter_within_range_uses_the_real_interval():
    """A robot coasting at v with jittered sample times (+-20 %), reference on it: with the
    timestamps the observer predicts y exactly (x1 + dt_k v) and sees no disturbance; fed the
    same samples without timestamps it assumes dt and sees the jitter as one."""
    rng = np.random.default_rng(2)
    times = np.cumsum(DT * (1 + rng.uniform(-0.2, 0.2, 4000)))
    v = np.array([0.1, -0.05, 0.02])

    def drive(timed):
        c = Controller(gains=PAPER, dt=DT)
        c.reset(v * (times[0] - DT), v, full=True)
        worst = 0.0
        for k, t in enumerate(times):
            y = v * t
            c.step(y, y, v, t=t if timed else None)
            assert c.status == 0
            if k > 1000:
                worst = max(worst, float(np.max(np.abs(c.disturbance))))
        return worst

    with_t, without_t = drive(True), drive(False)
    assert with_t < 0.01  # N: what is left of the start-up transient
    assert without_t > 50 * with_t


@pytest.mark.parametrize(
    ("t1", "needle"), [(0.0, "previous"), (-0.001, "previous"), (np.nan, "t"), (np.inf, "t")]
)
def test_bad_timestamps_raise(t1, needle):
    c = Controller(gains=PAPER, dt=DT)
    c.step([0, 0, 0], [0, 0, 0], t=0.0)
    snap = c.snapshot()
    with pytest.raises(InvalidParameterError, match=needle):
        c.step([0, 0, 0], [0, 0, 0], t=t1)
    np.testing.assert_array_equal(c.snapshot(), snap)


def test_late_timestamp_is_clamped_and_flagged():
    c = Controller(gains=PAPER, dt=DT)
    c.step([0, 0, 0], [0, 0, 0], t=0.0)
    c.step([0, 0, 0], [0, 0, 0], t=0.5)  # 500 periods late
    assert Status(c.status) == Status.DT_CLAMPED
    c.step([0, 0, 0], [0, 0, 0], t=0.5 + 0.1 * DT)  # far too early
    assert Status(c.status) == Status.DT_CLAMPED
    c.step([0, 0, 0], [0, 0, 0], t=0.5 + 1.1 * DT)
    assert c.status == 0


def test_policy_validation():
    with pytest.raises(InvalidParameterError, match="dt_max"):
        Controller(gains=PAPER, dt=DT, dt_max=0.5 * DT)
    with pytest.raises(InvalidParameterError, match="dt_max"):
        Controller(gains=PAPER, dt=DT, dt_max=1.0)  # 25 rad/s cut-off above Nyquist at 1 s
    with pytest.raises(InvalidParameterError, match="dt_min"):
        Controller(gains=PAPER, dt=DT, dt_min=2 * DT)
    with pytest.raises(InvalidParameterError, match="innovation_gate"):
        Controller(gains=PAPER, dt=DT, innovation_gate=0.0)
    c = Controller(gains=PAPER, dt=DT)
    c.set_policy(strict=True, innovation_gate=0.5)
    assert c.strict and c.innovation_gate == 0.5 and c.dt_max == 2 * DT


def test_robot_model_is_unchanged_by_faults():
    c = Controller(Robot(mass=7.0), dt=DT)
    for _ in range(10):
        c.step(None, [0, 0, 0])
    assert c.robot == Robot(mass=7.0)
