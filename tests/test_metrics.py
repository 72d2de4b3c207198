"""Tests of ``mecanum_adrc.metrics`` against analytic solutions.

Every expected value is computed here from a closed form or by root finding on the analytic
signal (scipy.optimize.brentq), never copied from the module's output. Tolerances are the
discretisation bounds of the sampled signals, derived next to each test.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from mecanum_adrc import exceptions, metrics

ShapeError = exceptions.ShapeError
InvalidParameterError = exceptions.InvalidParameterError
InvalidTypeError = exceptions.InvalidTypeError

EPS = np.finfo(float).eps
D_LEVER = 0.340  # d = d1 + d2 of the paper's robot, m


# --------------------------------------------------------------------------------------------------
# analytic signals
# --------------------------------------------------------------------------------------------------


def step2(t, zeta, wn):
    """Unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2), 0 < zeta < 1."""
    c = math.sqrt(1.0 - zeta**2)
    wd = wn * c
    return 1.0 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / c * np.sin(wd * t))


def step2_dot(t, zeta, wn):
    """Its derivative, (wn / sqrt(1 - zeta^2)) exp(-zeta wn t) sin(wd t)."""
    c = math.sqrt(1.0 - zeta**2)
    return wn / c * np.exp(-zeta * wn * t) * np.sin(wn * c * t)


def step2_ddot_bound(zeta, wn, t_from=0.0):
    """Bound of |y''| on [t_from, inf): (wn^2 / sqrt(1 - zeta^2)) exp(-zeta wn t_from).

    y'' = (wn / c) e^{-zeta wn t} (wd cos(wd t) - zeta wn sin(wd t)) and
    |wd cos - zeta wn sin| <= sqrt(wd^2 + zeta^2 wn^2) = wn.
    """
    return wn**2 / math.sqrt(1.0 - zeta**2) * math.exp(-zeta * wn * t_from)


def mp_exact(zeta):
    """Overshoot of the underdamped second-order step, %."""
    return 100.0 * math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta**2))


def crit(t, wn):
    """Critically damped unit step response 1 - (1 + wn t) exp(-wn t)."""
    return 1.0 - (1.0 + wn * t) * np.exp(-wn * t)


def interp_time_tol(dt, ddot_max, slope):
    """Error bound of a linearly interpolated crossing time.

    The chord through two samples dt apart deviates from the function by at most
    dt^2/8 max|f''|; at a crossing with slope |f'| this moves the crossing by that over |f'|.
    A factor 2 covers the variation of f' across the sample interval.
    """
    return 2.0 * dt**2 / 8.0 * ddot_max / abs(slope) + 1e-12


# --------------------------------------------------------------------------------------------------
# overshoot and peak time
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9])
def test_overshoot_underdamped_step(zeta):
    wn, dt = 2.0, 1e-3
    tp = math.pi / (wn * math.sqrt(1.0 - zeta**2))
    t = np.arange(0.0, 3.0 * tp, dt)
    got = metrics.overshoot(t, step2(t, zeta, wn), 0.0, 1.0)
    # The sampled maximum is never above the true one (the first peak is the global maximum) and at
    # most 0.5 |y''(tp)| (dt/2)^2 below it, |y''(tp)| = wn^2 Mp/100 <= wn^2.
    tol = 100.0 * wn**2 * dt**2 / 8.0
    assert mp_exact(zeta) - tol - 1e-10 <= got <= mp_exact(zeta) + 1e-10


@settings(deadline=None)
@given(
    zeta=st.floats(0.05, 0.95),
    wn=st.floats(0.5, 20.0),
    start=st.floats(-10.0, 10.0),
    disp=st.floats(0.01, 10.0),
    negative=st.booleans(),
)
def test_overshoot_underdamped_any_move(zeta, wn, start, disp, negative):
    goal = start - disp if negative else start + disp
    tp = math.pi / (wn * math.sqrt(1.0 - zeta**2))
    dt = tp / 2000.0
    t = np.arange(0.0, 2.5 * tp, dt)
    y = start + (goal - start) * step2(t, zeta, wn)
    got = metrics.overshoot(t, y, start, goal)
    tol = 100.0 * wn**2 * dt**2 / 8.0  # sampling bound, as above
    fp = 100.0 * 64 * EPS * (abs(start) + abs(goal)) / disp  # rounding of y - goal
    assert mp_exact(zeta) - tol - fp <= got <= mp_exact(zeta) + fp


@pytest.mark.parametrize("zeta", [0.1, 0.4, 0.8])
def test_peak_time_is_pi_over_wd(zeta):
    wn, dt = 3.0, 1e-3
    wd = wn * math.sqrt(1.0 - zeta**2)
    t = np.arange(0.0, 4.0 * math.pi / wd, dt)
    # the sample with the largest value is within one step of the true peak
    assert abs(metrics.peak_time(t, step2(t, zeta, wn), 0.0, 1.0) - math.pi / wd) <= dt


def test_peak_time_measured_from_record_start():
    zeta, wn, dt, t0 = 0.3, 3.0, 1e-3, 5.0
    wd = wn * math.sqrt(1.0 - zeta**2)
    s = np.arange(0.0, 4.0 * math.pi / wd, dt)
    got = metrics.peak_time(t0 + s, step2(s, zeta, wn), 0.0, 1.0)
    assert abs(got - math.pi / wd) <= dt


@pytest.mark.parametrize("wn", [0.5, 2.0, 10.0])
def test_critically_damped_has_zero_overshoot(wn):
    t = np.linspace(0.0, 20.0 / wn, 20001)
    y = crit(t, wn)
    assert metrics.overshoot(t, y, 0.0, 1.0) == 0.0
    # mirrored (negative move) and shifted: still no overshoot
    assert metrics.overshoot(t, 2.0 - 3.0 * y, 2.0, -1.0) == 0.0


def test_negative_move_overshoots_below_goal():
    # The paper's upper-left diagonal: x moves negative, y positive, theta held.
    zeta, wn, dist = 0.3, 4.0, 0.5
    tp = math.pi / (wn * math.sqrt(1.0 - zeta**2))
    dt = 1e-3
    t = np.arange(0.0, 3.0 * tp, dt)
    s = step2(t, zeta, wn)
    start = np.array([0.0, 0.0, 0.0])
    goal = np.array([-dist / math.sqrt(2.0), dist / math.sqrt(2.0), 0.0])
    q = start + np.outer(s, goal - start)
    got = metrics.overshoot(t, q, start, goal, scale=[np.nan, np.nan, 1.0])
    tol = 100.0 * wn**2 * dt**2 / 8.0 + 1e-10
    np.testing.assert_allclose(got, [mp_exact(zeta), mp_exact(zeta), 0.0], atol=tol)
    assert got[0] <= mp_exact(zeta) + 1e-10


def test_motion_against_the_direction_is_not_overshoot():
    t = np.linspace(0.0, 1.0, 5)
    # negative move 0 -> -1 that first backs up to +0.3 and never passes -1
    y = np.array([0.0, 0.3, -0.5, -0.9, -1.0])
    assert metrics.overshoot(t, y, 0.0, -1.0) == 0.0
    # going to -1.25 on the way to -1 is 25 % overshoot
    y2 = np.array([0.0, -0.6, -1.25, -1.1, -1.0])
    assert metrics.overshoot(t, y2, 0.0, -1.0) == pytest.approx(25.0, abs=1e-12)


@settings(deadline=None)
@given(
    zeta=st.floats(0.1, 0.9),
    a=st.floats(0.01, 100.0),
    flip=st.booleans(),
    b=st.floats(-100.0, 100.0),
)
def test_time_metrics_invariant_under_affine_map(zeta, a, flip, b):
    """Overshoot, rise and settling times are unchanged by y -> a y + b (any sign of a)."""
    a = -a if flip else a
    wn, dt = 2.0, 2e-3
    t = np.arange(0.0, 12.0 / (zeta * wn), dt)
    y = step2(t, zeta, wn)
    ya, sa, ga = a * y + b, b, a + b
    mp = metrics.overshoot(t, y, 0.0, 1.0)
    rel = 1e-9 * (1.0 + abs(b) / abs(a))  # rounding of a y + b relative to the move a
    assert metrics.overshoot(t, ya, sa, ga) == pytest.approx(mp, rel=1e-6, abs=100 * rel)
    tr = metrics.rise_time(t, y, 0.0, 1.0)
    assert metrics.rise_time(t, ya, sa, ga) == pytest.approx(tr, rel=1e-6, abs=1e-6)
    ts = metrics.settling_time(t, y, 0.0, 1.0)
    ts_a = metrics.settling_time(t, ya, sa, ga)
    # a rounding-level change may move the last exit only if it is within rounding of the band
    # (interpolated crossings move continuously with rounding; only an extremum tangent to the band
    # within rounding could jump, which has probability ~1e-9)
    assert ts_a == pytest.approx(ts, rel=1e-6, abs=1e-6)


# --------------------------------------------------------------------------------------------------
# held axis
# --------------------------------------------------------------------------------------------------


def test_held_axis_scale_for_the_diagonal_move():
    dist = 0.5
    goal = [-dist / math.sqrt(2.0), dist / math.sqrt(2.0), 0.0]
    np.testing.assert_allclose(
        metrics.held_axis_scale([0.0, 0.0, 0.0], goal, D_LEVER),
        [dist, dist, dist / D_LEVER],
        rtol=1e-15,
    )
    # pure rotation: the distance a wheel travels, d |dtheta|
    np.testing.assert_allclose(
        metrics.held_axis_scale([1.0, 2.0, 0.5], [1.0, 2.0, -0.5], D_LEVER),
        [D_LEVER, D_LEVER, 1.0],
        rtol=1e-15,
    )
    with pytest.raises(InvalidParameterError, match="lever_arm"):
        metrics.held_axis_scale([0, 0, 0], goal, 0.0)
    with pytest.raises(InvalidParameterError, match="no size"):
        metrics.held_axis_scale([0, 0, 0], [0, 0, 0], D_LEVER)


def test_held_axis_overshoot_with_scale():
    # theta should stay at 0 and wobbles as -A sin^2(pi t / T): max |theta - 0| = A at t = T/2
    dist, amp, big_t = 0.5, 0.01, 2.0
    t = np.linspace(0.0, big_t, 2001)  # t[1000] = T/2 exactly
    theta = -amp * np.sin(np.pi * t / big_t) ** 2
    start = np.zeros(3)
    goal = np.array([-dist / math.sqrt(2.0), dist / math.sqrt(2.0), 0.0])
    s = t / big_t
    q = np.column_stack([goal[0] * s, goal[1] * s, theta])  # ramps: no x, y overshoot
    scale = metrics.held_axis_scale(start, goal, D_LEVER)
    got = metrics.overshoot(t, q, start, goal, scale=scale)
    np.testing.assert_allclose(got, [0.0, 0.0, 100.0 * amp * D_LEVER / dist], rtol=1e-12, atol=0)
    # 1-D held axis with a scalar scale
    assert metrics.overshoot(t, theta, 0.0, 0.0, scale=0.2) == pytest.approx(100 * amp / 0.2)
    # a held axis counts excursions of either sign
    assert metrics.overshoot(t, -theta, 0.0, 0.0, scale=0.2) == pytest.approx(100 * amp / 0.2)
    # held at a non-zero angle
    assert metrics.overshoot(t, 1.0 + theta, 1.0, 1.0, scale=0.2) == pytest.approx(100 * amp / 0.2)


def test_held_axis_without_scale_raises():
    t = np.linspace(0.0, 1.0, 11)
    q = np.column_stack([-t, t, 0.01 * np.sin(np.pi * t)])
    with pytest.raises(InvalidParameterError, match=r"axis 2 \(theta\).*scale"):
        metrics.overshoot(t, q, [0, 0, 0], [-1, 1, 0])
    with pytest.raises(InvalidParameterError, match="scale"):
        metrics.settling_time(t, q, [0, 0, 0], [-1, 1, 0])
    with pytest.raises(InvalidParameterError, match="scale"):
        metrics.summary(t, q, q, [0, 0, 0], [-1, 1, 0])
    for bad in (0.0, -1.0, np.nan, np.inf, [1.0, 1.0, np.nan]):
        with pytest.raises(InvalidParameterError, match="scale"):
            metrics.overshoot(t, q, [0, 0, 0], [-1, 1, 0], scale=bad)
    with pytest.raises(ShapeError, match="scale"):
        metrics.overshoot(t, q, [0, 0, 0], [-1, 1, 0], scale=[1.0, 1.0])


def test_held_axis_threshold_atol():
    t = np.linspace(0.0, 1.0, 3)
    y = np.array([0.0, 2e-6, 1e-6])
    # a 1 um move is a move for the default atol = 1e-9: 1 um past the goal is 100 %
    assert metrics.overshoot(t, y, 0.0, 1e-6) == pytest.approx(100.0)
    # with atol = 10 um the axis is held: max |y - goal| = 1 um of a 1 mm scale is 0.1 %
    assert metrics.overshoot(t, y, 0.0, 1e-6, atol=1e-5, scale=1e-3) == pytest.approx(0.1)
    with pytest.raises(InvalidParameterError, match="atol"):
        metrics.overshoot(t, y, 0.0, 1.0, atol=-1.0)


# --------------------------------------------------------------------------------------------------
# settling and rise time
# --------------------------------------------------------------------------------------------------


def exact_settling_time(zeta, wn, band=0.02):
    """Last time |y - 1| = band for the underdamped step, by brentq between extrema.

    The error e = y - 1 has its extrema at t_k = k pi / wd with |e(t_k)| = exp(-zeta wn t_k) and is
    monotone between them. The last extremum outside the band is t_K; the last crossing of the band
    lies in (t_K, t_{K+1}) where e - sign(e(t_K)) band changes sign exactly once.
    """
    wd = wn * math.sqrt(1.0 - zeta**2)
    k = 0
    while math.exp(-zeta * wn * (k + 1) * math.pi / wd) > band:
        k += 1
    t_k, t_k1 = k * math.pi / wd, (k + 1) * math.pi / wd
    sign = -1.0 if k % 2 == 0 else 1.0  # e(0) = -1, then alternates

    def f(s):
        return step2(s, zeta, wn) - 1.0 - sign * band

    # precondition of the test: the last excursion beyond the band is far above the sampling error
    assert math.exp(-zeta * wn * t_k) - band > 1e-4
    return brentq(f, t_k, t_k1, xtol=1e-15, rtol=4 * EPS), t_k


@pytest.mark.parametrize("zeta", [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9])
def test_settling_time_underdamped_exact_last_crossing(zeta):
    wn, dt = 3.0, 1e-3
    ts, t_k = exact_settling_time(zeta, wn)
    t = np.arange(0.0, ts + 5.0, dt)
    got = metrics.settling_time(t, step2(t, zeta, wn), 0.0, 1.0)
    tol = interp_time_tol(dt, step2_ddot_bound(zeta, wn, t_k), step2_dot(ts, zeta, wn))
    assert tol < dt  # the interpolation is meaningfully better than one sample
    assert got == pytest.approx(ts, abs=tol)
    # negative move, shifted clock: same settling time measured from t[0]
    got2 = metrics.settling_time(t + 7.0, 1.0 - 2.0 * step2(t, zeta, wn), 1.0, -1.0)
    assert got2 == pytest.approx(ts, abs=tol)


def test_settling_time_is_not_the_rule_of_thumb():
    zeta, wn = 0.3, 3.0
    ts, _ = exact_settling_time(zeta, wn)
    t = np.arange(0.0, ts + 5.0, 1e-3)
    got = metrics.settling_time(t, step2(t, zeta, wn), 0.0, 1.0)
    assert abs(got - 4.0 / (zeta * wn)) > 0.1  # exact 3.74 s vs rule 4.44 s


@pytest.mark.parametrize("band", [0.01, 0.02, 0.05])
def test_settling_time_critically_damped(band):
    wn, dt = 2.0, 1e-3
    # (1 + wn t) e^{-wn t} = band has one root for t > 0; the error is monotone
    ts = brentq(lambda s: (1.0 + wn * s) * math.exp(-wn * s) - band, 1e-9, 100.0, xtol=1e-15)
    t = np.arange(0.0, ts + 3.0, dt)
    got = metrics.settling_time(t, crit(t, wn), 0.0, 1.0, band)
    slope = wn**2 * ts * math.exp(-wn * ts)  # y'(t) = wn^2 t e^{-wn t}
    assert got == pytest.approx(ts, abs=interp_time_tol(dt, wn**2, slope))


def test_settling_time_edge_cases():
    t = np.linspace(0.0, 2.0, 201)
    # still 13.5 % away at the end: not settled
    assert math.isnan(metrics.settling_time(t, 1.0 - np.exp(-t), 0.0, 1.0))
    # held axis always inside its band: settled from the start
    y = np.column_stack([t / 2.0, 1e-4 * np.sin(t)])
    got = metrics.settling_time(t, y, [0.0, 0.0], [1.0, 0.0], scale=[np.nan, 0.5])
    assert got[1] == 0.0
    # held axis leaving the band: 0.02 * 0.01 = 2e-4, |0.001 sin(pi t)| > 2e-4 until near t = 2
    y3 = 1e-3 * np.sin(np.pi * t)
    got3 = metrics.settling_time(t, y3, 0.0, 0.0, scale=0.01)
    exact = brentq(lambda s: 1e-3 * math.sin(math.pi * s) + 2e-4, 1.5, 2.0)
    assert got3 == pytest.approx(exact, abs=interp_time_tol(0.01, 1e-3 * np.pi**2, 1e-3 * np.pi))


@pytest.mark.parametrize("zeta", [0.1, 0.3, 0.5, 0.7, 0.95])
def test_rise_time_underdamped_brentq(zeta):
    wn, dt = 3.0, 1e-3
    tp = math.pi / (wn * math.sqrt(1.0 - zeta**2))
    # y rises monotonically on (0, tp) from 0 to 1 + Mp: one crossing of each level
    t10 = brentq(lambda s: step2(s, zeta, wn) - 0.1, 0.0, tp, xtol=1e-15)
    t90 = brentq(lambda s: step2(s, zeta, wn) - 0.9, 0.0, tp, xtol=1e-15)
    t = np.arange(0.0, 3.0 * tp, dt)
    got = metrics.rise_time(t, step2(t, zeta, wn), 0.0, 1.0)
    ddot = step2_ddot_bound(zeta, wn)
    tol = interp_time_tol(dt, ddot, step2_dot(t10, zeta, wn)) + interp_time_tol(
        dt, ddot, step2_dot(t90, zeta, wn)
    )
    assert got == pytest.approx(t90 - t10, abs=tol)
    # other thresholds
    t05 = brentq(lambda s: step2(s, zeta, wn) - 0.05, 0.0, tp, xtol=1e-15)
    t95 = brentq(lambda s: step2(s, zeta, wn) - 0.95, 0.0, tp, xtol=1e-15)
    got2 = metrics.rise_time(t, step2(t, zeta, wn), 0.0, 1.0, low=0.05, high=0.95)
    assert got2 == pytest.approx(t95 - t05, abs=4 * tol)


@pytest.mark.parametrize("wn", [1.0, 4.0])
def test_rise_time_critically_damped(wn):
    dt = 1e-3

    def cross(level):
        return brentq(lambda s: crit(s, wn) - level, 0.0, 50.0 / wn, xtol=1e-15)

    t10, t90 = cross(0.1), cross(0.9)
    t = np.arange(0.0, 20.0 / wn, dt)

    def slope(s):
        return wn**2 * s * math.exp(-wn * s)

    tol = interp_time_tol(dt, wn**2, slope(t10)) + interp_time_tol(dt, wn**2, slope(t90))
    assert metrics.rise_time(t, crit(t, wn), 0.0, 1.0) == pytest.approx(t90 - t10, abs=tol)
    # the mirrored negative move has the same rise time
    assert metrics.rise_time(t, -crit(t, wn), 0.0, -1.0) == pytest.approx(t90 - t10, abs=tol)


def test_rise_time_nan_cases():
    t = np.linspace(0.0, 1.0, 101)
    assert math.isnan(metrics.rise_time(t, 0.5 * t, 0.0, 1.0))  # never reaches 90 %
    got = metrics.rise_time(t, np.column_stack([t, 0 * t]), [0.0, 0.0], [1.0, 0.0])
    assert got[0] == pytest.approx(0.8, abs=1e-12)  # ramp: 0.1 s -> 0.9 s
    assert math.isnan(got[1])  # held axis: undefined


# --------------------------------------------------------------------------------------------------
# error metrics
# --------------------------------------------------------------------------------------------------


@settings(deadline=None)
@given(
    amp=st.floats(1e-6, 1e3),
    period=st.floats(1e-2, 1e2),
    phase=st.floats(0.0, 2 * math.pi),
    periods=st.integers(1, 20),
    per_period=st.integers(3, 200),
)
def test_rmse_of_sinusoid_over_whole_periods(amp, period, phase, periods, per_period):
    # n >= 3 equally spaced samples per period: sum sin^2 = n / 2 exactly (the cos(2x) terms cancel)
    n = periods * per_period
    t = np.arange(n) * (period / per_period)
    ref = 0.3 * t - 2.0  # any reference; only the error matters
    y = ref + amp * np.sin(2 * np.pi * t / period + phase)
    assert metrics.rmse(y, ref) == pytest.approx(amp / math.sqrt(2.0), rel=1e-9)
    # time-weighted form: trapezoid over whole periods of a periodic function is exact
    t_full = np.linspace(0.0, periods * period, n + 1)
    ref_f = 0.3 * t_full - 2.0
    y_f = ref_f + amp * np.sin(2 * np.pi * t_full / period + phase)
    assert metrics.rmse(y_f, ref_f, t=t_full) == pytest.approx(amp / math.sqrt(2.0), rel=1e-9)


def test_rmse_and_max_abs_error_per_axis():
    n = 400
    t = np.arange(n) * (1.0 / n)  # one period, no endpoint
    amps = np.array([1e-3, 2e-3, 5e-2])
    err = np.sin(2 * np.pi * t)[:, None] * amps
    ref = np.zeros((n, 3))
    np.testing.assert_allclose(metrics.rmse(ref + err, ref), amps / math.sqrt(2.0), rtol=1e-12)
    # t[100] = 1/4: the sample at the crest
    np.testing.assert_allclose(metrics.max_abs_error(ref - err, ref), amps, rtol=1e-15)
    assert metrics.rmse(ref, ref).tolist() == [0.0, 0.0, 0.0]


def _exp_case(e0, tc, tf, per_tc=400):
    t = np.linspace(0.0, tf, int(round(tf / tc * per_tc)) + 1)
    return t, e0 * np.exp(-t / tc), t[1] - t[0]


@settings(deadline=None)
@given(
    e0=st.floats(1e-3, 1e3) | st.floats(-1e3, -1e-3),
    tc=st.floats(1e-2, 1e2),
    ratio=st.floats(0.5, 10.0),
)
def test_iae_ise_itae_of_exponential(e0, tc, ratio):
    tf = ratio * tc
    t, e, dt = _exp_case(e0, tc, tf)
    a, x = abs(e0), math.exp(-tf / tc)
    exact_iae = a * tc * (1.0 - x)
    exact_ise = e0**2 * tc / 2.0 * (1.0 - x**2)
    exact_itae = a * tc**2 * (1.0 - x * (1.0 + tf / tc))
    # Euler-Maclaurin: trapezoid - integral = dt^2/12 (f'(tf) - f'(0)) + O(dt^4); allow 10 % more
    lead_iae = dt**2 / 12.0 * (a / tc) * (1.0 - x)
    lead_ise = dt**2 / 12.0 * (2.0 * e0**2 / tc) * (1.0 - x**2)
    lead_itae = dt**2 / 12.0 * a * abs((1.0 - tf / tc) * x - 1.0)
    fp = 1e-12
    assert abs(metrics.iae(t, e) - exact_iae) <= 1.1 * lead_iae + fp * exact_iae
    assert abs(metrics.ise(t, e) - exact_ise) <= 1.1 * lead_ise + fp * exact_ise
    assert abs(metrics.itae(t, e) - exact_itae) <= 1.1 * lead_itae + fp * a * tc**2


def test_itae_weight_is_time_since_record_start():
    e0, tc, tf = 0.2, 0.5, 3.0
    t, e, dt = _exp_case(e0, tc, tf)
    shifted = metrics.itae(t + 100.0, e)
    assert shifted == pytest.approx(metrics.itae(t, e), rel=1e-9)
    # per-axis: three errors with different time constants
    tcs = np.array([0.2, 0.5, 1.0])
    t3 = np.linspace(0.0, 4.0, 8001)
    e3 = e0 * np.exp(-t3[:, None] / tcs)
    x = np.exp(-4.0 / tcs)
    exact = e0 * tcs**2 * (1.0 - x * (1.0 + 4.0 / tcs))
    np.testing.assert_allclose(metrics.itae(t3, -e3), exact, rtol=1e-6)
    np.testing.assert_allclose(metrics.iae(t3, -e3), e0 * tcs * (1.0 - x), rtol=1e-6)


def test_steady_state_error_window():
    t = np.linspace(0.0, 10.0, 1001)
    goal = np.array([-0.3, 0.4, 0.0])
    offset = np.array([1e-3, -2e-3, 5e-4])
    # large error until 8.95 s, then a constant offset: the default window (last 1 s) sees only it
    y = np.where((t < 8.95)[:, None], goal + 0.1, goal + offset)
    np.testing.assert_allclose(metrics.steady_state_error(t, y, goal), offset, rtol=1e-9)
    np.testing.assert_allclose(
        metrics.steady_state_error(t, y, goal, window=0.5), offset, rtol=1e-9
    )
    # a window reaching back before 8.95 s averages in the large error
    assert np.all(np.abs(metrics.steady_state_error(t, y, goal, window=5.0)) > np.abs(offset))
    # sign: actual minus goal; a zero-mean oscillation over the window averages out
    tt = np.arange(0, 1000) * 0.01  # 10 s, last sample 9.99
    yy = 1.0 + 0.01 * np.sin(2 * np.pi * tt)  # whole periods in [4.995, 9.99]: 500 samples
    assert metrics.steady_state_error(tt, yy, 1.0, window=4.995) == pytest.approx(0.0, abs=1e-12)
    for bad in (0.0, -1.0, np.nan, 10.5):
        with pytest.raises(InvalidParameterError, match="window"):
            metrics.steady_state_error(t, y, goal, window=bad)


# --------------------------------------------------------------------------------------------------
# effort
# --------------------------------------------------------------------------------------------------


def test_energy_and_peak_of_constant_force():
    # 3 N, -2 N, 0.5 N m for 4 s on a non-uniform grid: the trapezoid is exact for constants
    rng = np.random.default_rng(1)
    t = np.concatenate([[0.0], np.sort(rng.uniform(0.0, 4.0, 500)), [4.0]])
    tau = np.tile([3.0, -2.0, 0.5], (t.size, 1))
    np.testing.assert_allclose(metrics.control_energy(t, tau), [36.0, 16.0, 1.0], rtol=1e-12)
    np.testing.assert_allclose(metrics.peak_abs(tau), [3.0, 2.0, 0.5], rtol=0)
    # mechanical work at constant velocity: |F v| T per axis
    qdot = np.tile([0.1, 0.1, -2.0], (t.size, 1))
    np.testing.assert_allclose(metrics.mechanical_work(t, tau, qdot), [1.2, 0.8, 4.0], rtol=1e-12)
    # total power 0.3 - 0.2 - 1.0 = -0.9 W: |.| over 4 s is 3.6 J
    assert metrics.mechanical_work(t, tau, qdot, per_axis=False) == pytest.approx(3.6, rel=1e-12)


def test_energy_of_sinusoidal_force():
    # int_0^T (F sin(2 pi t / T))^2 dt = F^2 T / 2; trapezoid over a whole period is exact
    f, big_t = 7.0, 2.0
    t = np.linspace(0.0, big_t, 101)
    tau = f * np.sin(2 * np.pi * t / big_t)
    assert metrics.control_energy(t, tau) == pytest.approx(f**2 * big_t / 2.0, rel=1e-12)
    # peak at the sample t = T/4 (index 25) and T*3/4: |tau| = F
    assert metrics.peak_abs(tau) == pytest.approx(f, rel=1e-15)
    assert metrics.peak_abs(-tau) == pytest.approx(f, rel=1e-15)


# --------------------------------------------------------------------------------------------------
# jerk
# --------------------------------------------------------------------------------------------------


@settings(deadline=None)
@given(
    coeffs=st.lists(st.floats(-10.0, 10.0), min_size=4, max_size=4),
    steps=st.lists(st.floats(0.5, 1.5), min_size=10, max_size=60),
    h=st.floats(0.01, 0.2),
)
def test_peak_jerk_of_cubic_is_its_third_derivative(coeffs, steps, h):
    a0, a1, a2, a3 = coeffs
    t = np.concatenate([[0.0], np.cumsum(np.array(steps) * h)])  # non-uniform grid
    q = a0 + a1 * t + a2 * t**2 + a3 * t**3
    # the third divided difference of a cubic is exactly a3; rounding of q (size max|q| eps) is
    # amplified by at most ~8 / hmin^3 through three differences
    hmin = np.min(np.diff(t))
    tol = 64.0 * EPS * np.max(np.abs(q)) / hmin**3
    assume(tol < 1e-3 * max(abs(6.0 * a3), 1.0))
    assert abs(metrics.peak_jerk(t, q) - 6.0 * abs(a3)) <= tol
    tm, j = metrics.jerk(t, q)
    assert j.shape == (t.size - 3,) and tm.shape == (t.size - 3,)
    assert np.all(np.abs(j - 6.0 * a3) <= tol)


def test_peak_jerk_of_quartic_is_at_the_end():
    # q = t^4, q''' = 24 t is largest at t = T. The last four-sample window of a uniform grid
    # gives 6 q[t..] = 6 (sum of its four times) = 24 (T - 1.5 dt), within 36 dt of 24 T.
    big_t, dt = 2.0, 0.01
    t = np.arange(0, 201) * dt
    q = t**4
    got = metrics.peak_jerk(t, q)
    tol = 64.0 * EPS * big_t**4 / dt**3
    assert got == pytest.approx(24.0 * (big_t - 1.5 * dt), abs=tol)
    assert abs(got - 24.0 * big_t) <= 36.0 * dt + tol
    # per axis (x, y, theta) = (t^3, -t^4, 2 t^3)
    q3 = np.column_stack([t**3, -(t**4), 2.0 * t**3])
    np.testing.assert_allclose(
        metrics.peak_jerk(t, q3), [6.0, 24.0 * (big_t - 1.5 * dt), 12.0], rtol=0, atol=tol
    )


@settings(deadline=None)
@given(u=st.floats(0.0, 1.0), dt=st.floats(1e-3, 1e-1), da=st.floats(-10.0, 10.0))
def test_peak_jerk_of_acceleration_jump_scales_as_one_over_dt(u, dt, da):
    # q = da/2 (t - t0)^2 for t > t0 (an acceleration step, infinite jerk) with t0 at the fraction u
    # of a step: the windows through the jump give da/dt * {(1-u)^2/2, 1/2 + u(1-u), u^2/2}.
    assume(abs(da) > 1e-3)
    t = np.arange(0, 40) * dt
    t0 = (20 + u) * dt
    q = 0.5 * da * np.where(t > t0, (t - t0) ** 2, 0.0)
    expected = (0.5 + u * (1.0 - u)) * abs(da) / dt
    assert metrics.peak_jerk(t, q) == pytest.approx(expected, rel=1e-6)


# --------------------------------------------------------------------------------------------------
# summary
# --------------------------------------------------------------------------------------------------


def _diagonal_case(zeta=0.3, wn=4.0, dist=0.5, dt=1e-3, theta_amp=2e-3):
    """The paper's diagonal move with a step reference and second-order x, y responses."""
    tp = math.pi / (wn * math.sqrt(1.0 - zeta**2))
    t = np.arange(0.0, 3.0 * tp, dt)
    s = step2(t, zeta, wn)
    start = np.zeros(3)
    goal = np.array([-dist / math.sqrt(2.0), dist / math.sqrt(2.0), 0.0])
    q = start + np.outer(s, goal - start)
    q[:, 2] = theta_amp * np.sin(np.pi * t / t[-1]) ** 2
    ref = np.tile(goal, (t.size, 1))
    return t, q, ref, start, goal, tp


def test_summary_keys_units_and_values():
    zeta, wn, dt, dist, theta_amp = 0.3, 4.0, 1e-3, 0.5, 2e-3
    t, q, ref, start, goal, _ = _diagonal_case(zeta, wn, dist, dt, theta_amp)
    scale = metrics.held_axis_scale(start, goal, D_LEVER)
    out = metrics.summary(t, q, ref, start, goal, scale=scale)
    assert tuple(out) == metrics.SUMMARY_KEYS
    assert set(metrics.SUMMARY_UNITS) == set(metrics.SUMMARY_KEYS)
    assert all(isinstance(v, np.ndarray) and v.shape == (3,) for v in out.values())
    tol = 100.0 * wn**2 * dt**2 / 8.0 + 1e-9
    theta_peak = np.max(np.abs(q[:, 2]))  # analytic peak theta_amp, sampled
    assert theta_peak == pytest.approx(theta_amp, rel=1e-5)
    np.testing.assert_allclose(out["overshoot_pct"][:2], [mp_exact(zeta), mp_exact(zeta)], atol=tol)
    assert out["overshoot_pct"][2] == pytest.approx(100 * theta_amp * D_LEVER / dist, rel=1e-5)
    assert math.isnan(out["rise_time"][2])
    for key in ("peak_abs_tau", "control_energy", "mechanical_work"):
        assert np.all(np.isnan(out[key]))  # no force given
    # each entry is the corresponding metric
    e = q - ref
    np.testing.assert_array_equal(out["rmse"], metrics.rmse(q, ref))
    np.testing.assert_array_equal(out["iae"], metrics.iae(t, e))
    np.testing.assert_array_equal(out["ise"], metrics.ise(t, e))
    np.testing.assert_array_equal(out["itae"], metrics.itae(t, e))
    np.testing.assert_array_equal(out["max_abs_error"], metrics.max_abs_error(q, ref))
    np.testing.assert_array_equal(out["peak_jerk"], metrics.peak_jerk(t, q))
    np.testing.assert_array_equal(
        out["settling_time"], metrics.settling_time(t, q, start, goal, scale=scale)
    )
    np.testing.assert_array_equal(out["steady_state_error"], metrics.steady_state_error(t, q, goal))
    # JSON-ready
    json.dumps({k: v.tolist() for k, v in out.items()})


def test_summary_with_force_and_one_axis():
    t = np.linspace(0.0, 2.0, 201)
    q = 1.0 - np.exp(-3.0 * t)
    tau = np.full(t.size, 4.0)
    qdot = np.full(t.size, 0.25)
    out = metrics.summary(t, q, np.ones_like(t), 0.0, 1.0, tau=tau, qdot=qdot)
    assert all(v.shape == (1,) for v in out.values())
    assert out["overshoot_pct"][0] == 0.0
    assert out["control_energy"][0] == pytest.approx(32.0, rel=1e-12)
    assert out["peak_abs_tau"][0] == 4.0
    assert out["mechanical_work"][0] == pytest.approx(2.0, rel=1e-12)
    with pytest.raises(ShapeError, match="tau"):
        metrics.summary(t, q, np.ones_like(t), 0.0, 1.0, tau=np.zeros((t.size, 3)))


# --------------------------------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------------------------------

_T = np.linspace(0.0, 1.0, 11)
_Y3 = np.column_stack([_T, _T, _T])


@pytest.mark.parametrize(
    ("call", "exc", "name"),
    [
        (lambda: metrics.overshoot(_T[:, None], _T, 0, 1), ShapeError, "t"),
        (lambda: metrics.overshoot(_T, _T[:-1], 0, 1), ShapeError, "y"),
        (lambda: metrics.overshoot(_T, np.ones((11, 3, 1)), 0, 1), ShapeError, "y"),
        (lambda: metrics.overshoot(_T, _Y3, [0, 0], [1, 1, 1]), ShapeError, "start"),
        (lambda: metrics.overshoot(_T, _Y3, 0, [1, 1]), ShapeError, "goal"),
        (lambda: metrics.rmse(_Y3, _Y3[:, :2]), ShapeError, "ref"),
        (lambda: metrics.rmse(_T, _T[:, None]), ShapeError, "ref"),
        (lambda: metrics.rmse(_T, _T, t=_T[:5]), ShapeError, "t"),
        (lambda: metrics.max_abs_error(_Y3, _Y3[:5]), ShapeError, "ref"),
        (lambda: metrics.iae(_T, _Y3[:5]), ShapeError, "e"),
        (lambda: metrics.control_energy(_T, _Y3[1:]), ShapeError, "tau"),
        (lambda: metrics.mechanical_work(_T, _Y3, _Y3[:, :2]), ShapeError, "qdot"),
        (lambda: metrics.peak_jerk(_T[:3], _T[:3]), ShapeError, "t"),
        (lambda: metrics.summary(_T, _Y3, _Y3[:, :2], 0, 1), ShapeError, "ref"),
        (lambda: metrics.rmse([[1.0, 2.0], [3.0]], [0.0, 0.0]), ShapeError, "y"),
        (lambda: metrics.overshoot(_T[::-1], _T, 0, 1), InvalidParameterError, "t"),
        (lambda: metrics.iae(np.zeros(11), _T), InvalidParameterError, "t"),
        (lambda: metrics.ise([0.0, np.nan, 1.0], [1, 2, 3]), InvalidParameterError, "t"),
        (lambda: metrics.overshoot(_T, _T * np.nan, 0, 1), InvalidParameterError, "y"),
        (lambda: metrics.rmse(_T, _T + np.inf), InvalidParameterError, "ref"),
        (lambda: metrics.overshoot(_T, _T, np.nan, 1), InvalidParameterError, "start"),
        (lambda: metrics.overshoot(_T, _T, 0, np.inf), InvalidParameterError, "goal"),
        (lambda: metrics.peak_abs([1.0, np.nan]), InvalidParameterError, "tau"),
        (lambda: metrics.settling_time(_T, _T, 0, 1, band=0.0), InvalidParameterError, "band"),
        (lambda: metrics.settling_time(_T, _T, 0, 1, band=1.0), InvalidParameterError, "band"),
        (lambda: metrics.settling_time(_T, _T, 0, 1, band=np.nan), InvalidParameterError, "band"),
        (lambda: metrics.rise_time(_T, _T, 0, 1, low=0.9, high=0.1), InvalidParameterError, "low"),
        (lambda: metrics.rise_time(_T, _T, 0, 1, high=1.5), InvalidParameterError, "high"),
        (lambda: metrics.rmse("abc", "abc"), InvalidTypeError, "y"),
        (lambda: metrics.iae(_T, np.array(["a"] * 11)), InvalidTypeError, "e"),
        (lambda: metrics.peak_abs(np.ones(3) * 1j), InvalidTypeError, "tau"),
        (lambda: metrics.settling_time(_T, _T, 0, 1, band="x"), InvalidTypeError, "band"),
    ],
)
def test_validation_errors_name_the_argument(call, exc, name):
    with pytest.raises(exc) as info:
        call()
    assert re.search(rf"(^|\W){name}(\W|$)", str(info.value)), str(info.value)
    assert isinstance(info.value, (ValueError, TypeError))


def test_exceptions_are_builtin_subclasses():
    with pytest.raises(ValueError):
        metrics.overshoot(_T, _T[:-1], 0, 1)
    with pytest.raises(ValueError):
        metrics.overshoot(_T[::-1], _T, 0, 1)
