"""Tests of ``mecanum_adrc.profiles`` (reference generator).

Expected values come from the closed forms of the time scalings (written out next to each test),
never from the module's output. Numerical consistency (velocity = d position/dt, ...) is checked
with central differences away from the segment switches and with a cumulative trapezoid integral.
The jerk-limited profile is swept over 100,000+ seeded random cases, many of them placed within a
relative 1e-16..1e-10 (or a few ulps) of the case boundaries.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mecanum_adrc import exceptions
from mecanum_adrc import profiles as P

InvalidParameterError = exceptions.InvalidParameterError
InvalidTypeError = exceptions.InvalidTypeError
ShapeError = exceptions.ShapeError

EPS = np.finfo(float).eps
REL = 1e-12  # allowed relative excess over a limit
ORIGIN = [0.0, 0.0, 0.0]


def x_move(distance: float) -> tuple[list[float], list[float]]:
    """A move of ``distance`` metres along x from a non-trivial start pose."""
    start = [0.3, -0.2, 0.1]
    return start, [0.3 + distance, -0.2, 0.1]


# --------------------------------------------------------------------------------------------
# Independent closed forms (written from the math, used as expected values)
# --------------------------------------------------------------------------------------------


def jl_duration(D, v, a, j):
    """Minimum duration of the symmetric rest-to-rest jerk-limited motion (vectorized).

    v reached:  T = D/v + v/a + a/j      (if v >= a^2/j)
                T = D/v + 2 sqrt(v/j)    (if v <  a^2/j)
    otherwise:  T = a/j + sqrt(a^2/j^2 + 4 D/a)   (a reached: D >= 2 a^3/j^2)
                T = 4 (D/(2j))^(1/3)              (neither)
    """
    D, v, a, j = np.broadcast_arrays(*(np.asarray(x, float) for x in (D, v, a, j)))
    big_v = v * j >= a * a
    acc_time = np.where(big_v, v / a + a / j, 2.0 * np.sqrt(v / j))  # 0 -> v and back, sum/2
    reach_v = D >= v * acc_time
    T_v = D / v + acc_time
    T_a = a / j + np.sqrt((a / j) ** 2 + 4.0 * D / a)
    T_n = 4.0 * np.cbrt(D / (2.0 * j))
    return np.where(reach_v, T_v, np.where(D >= 2.0 * a**3 / j**2, T_a, T_n))


def central_difference_check(t, x, xdot, switches, rel_tol):
    """Compare (x[k+1] - x[k-1]) / 2h with xdot[k] at points at least 2h from any switch."""
    h = t[1] - t[0]
    fd = (x[2:] - x[:-2]) / (2.0 * h)
    tm = t[1:-1]
    ok = np.ones(tm.shape, bool)
    for s in np.atleast_1d(switches):
        ok &= np.abs(tm - s) > 2.0 * h
    assert ok.sum() > 0.9 * ok.size
    scale = max(np.abs(xdot).max(), 1e-300)
    err = np.abs(fd - xdot[1:-1])[ok].max()
    assert err <= rel_tol * scale, (err, scale)


def cumtrapz(f, h):
    return np.concatenate([np.zeros((1,) + f.shape[1:]), np.cumsum(0.5 * (f[1:] + f[:-1]) * h, 0)])


# --------------------------------------------------------------------------------------------
# Step
# --------------------------------------------------------------------------------------------


def test_step_is_goal_from_zero_and_derivatives_zero():
    start, goal = [1.0, 2.0, 0.5], [-1.0, 3.0, -0.25]
    p = P.step(start, goal)
    assert p.duration == 0.0
    r = p.sample([0.0, 1e-9, 1.0, 100.0])
    np.testing.assert_array_equal(r.position, np.tile(goal, (4, 1)))
    for x in (r.velocity, r.acceleration, r.jerk):
        np.testing.assert_array_equal(x, 0.0)
    sc = P.StepScaling()
    out = sc(np.array([0.0, 2.0]))
    np.testing.assert_array_equal(out.s, 1.0)
    np.testing.assert_array_equal(out.ds, 0.0)


# --------------------------------------------------------------------------------------------
# Cubic (the paper's eqs. 10-11) and quintic
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("T", [0.37, 1.0, 2.5, 40.0])
def test_cubic_boundary_values_and_peaks(T):
    sc = P.CubicScaling(T)
    out = sc(np.array([0.0, T / 2, T]))
    np.testing.assert_allclose(out.s, [0.0, 0.5, 1.0], rtol=0, atol=4 * EPS)
    np.testing.assert_allclose(out.ds, [0.0, 1.5 / T, 0.0], rtol=4 * EPS, atol=4 * EPS / T)
    # s'' = (6 - 12 u)/T^2: two acceleration jumps, at t = 0 (from rest) and t = T (to rest)
    np.testing.assert_allclose(
        out.d2s, [6.0 / T**2, 0.0, -6.0 / T**2], rtol=4 * EPS, atol=4 * EPS / T**2
    )
    np.testing.assert_allclose(out.d3s, -12.0 / T**3, rtol=4 * EPS)
    # just past T the goal is held: acceleration jumps from -6/T^2 to 0
    after = sc(T * (1 + 1e-12))
    assert float(after.s) == 1.0 and float(after.d2s) == 0.0 and float(after.ds) == 0.0


@pytest.mark.parametrize("T", [0.5, 1.0, 3.0])
def test_quintic_boundary_values_and_peak_acceleration(T):
    sc = P.QuinticScaling(T)
    ends = sc(np.array([0.0, T]))
    np.testing.assert_allclose(ends.s, [0.0, 1.0], atol=4 * EPS)
    np.testing.assert_allclose(ends.ds, 0.0, atol=4 * EPS / T)
    np.testing.assert_allclose(ends.d2s, 0.0, atol=8 * EPS / T**2)  # zero boundary acceleration
    np.testing.assert_allclose(ends.d3s, 60.0 / T**3, rtol=8 * EPS)  # jerk jumps 0 -> 60/T^3
    # peak |s''| = 10/sqrt(3)/T^2 at u = (1 -+ 1/sqrt(3))/2
    u_star = np.array([(1 - 1 / math.sqrt(3)) / 2, (1 + 1 / math.sqrt(3)) / 2])
    peak = sc(T * u_star).d2s
    np.testing.assert_allclose(
        peak, [10 / math.sqrt(3) / T**2, -10 / math.sqrt(3) / T**2], rtol=1e-14
    )
    assert abs(10 / math.sqrt(3) - 5.7735) < 1e-4
    dense = sc(np.linspace(0.0, T, 100_001)).d2s
    assert np.abs(dense).max() <= 10 / math.sqrt(3) / T**2 * (1 + 1e-14)
    np.testing.assert_allclose(float(sc(T / 2).ds), 1.875 / T, rtol=4 * EPS)


def test_cubic_and_quintic_profiles_scale_the_delta():
    start, goal, T = [1.0, -1.0, 0.2], [2.0, 1.0, -0.3], 2.0
    delta = np.subtract(goal, start)
    r = P.cubic(start, goal, T).sample(0.0)
    np.testing.assert_allclose(r.acceleration, 6.0 * delta / T**2, rtol=4 * EPS)
    r = P.cubic(start, goal, T).sample(T)
    np.testing.assert_allclose(r.acceleration, -6.0 * delta / T**2, rtol=4 * EPS)
    np.testing.assert_array_equal(r.position, goal)
    r = P.quintic(start, goal, T).sample(T / 2)
    np.testing.assert_allclose(r.position, np.add(start, goal) / 2, rtol=4 * EPS)
    np.testing.assert_allclose(r.velocity, 1.875 * delta / T, rtol=4 * EPS)


# --------------------------------------------------------------------------------------------
# Trapezoid
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("D", "v", "a"), [(2.0, 1.0, 2.0), (1.0, 0.5, 0.5), (0.25, 0.5, 1.0)])
def test_trapezoid_duration_with_cruise(D, v, a):
    assert v * v / a <= D  # the cruise velocity is reached
    start, goal = x_move(D)
    p = P.trapezoid(start, goal, v_max=v, a_max=a)
    assert p.duration == pytest.approx(D / v + v / a, rel=4 * EPS)
    r = p.sample(np.linspace(0, p.duration, 20_001))
    assert np.abs(r.velocity[:, 0]).max() == pytest.approx(v, rel=1e-12)
    assert np.abs(r.acceleration[:, 0]).max() == pytest.approx(a, rel=1e-12)
    np.testing.assert_array_equal(r.jerk, 0.0)  # Dirac impulses not represented
    np.testing.assert_array_equal(r.position[-1], goal)


@pytest.mark.parametrize(
    ("D", "v", "a"), [(1.0, 2.0, 1.0), (0.1, 1.0, 4.0), (1.0, 1.0 + 1e-9, 1.0)]
)
def test_trapezoid_triangular_duration(D, v, a):
    assert v * v / a > D  # too short to reach v
    start, goal = x_move(D)
    p = P.trapezoid(start, goal, v_max=v, a_max=a)
    assert p.duration == pytest.approx(2.0 * math.sqrt(D / a), rel=4 * EPS)
    r = p.sample(np.array([p.duration / 2]))
    assert r.velocity[0, 0] == pytest.approx(math.sqrt(a * D), rel=1e-14)  # peak sqrt(a D) < v


def test_trapezoid_from_duration_variants():
    D, T = 2.0, 3.0
    start, goal = x_move(D)
    # a given: cruise v = (a T - sqrt(a^2 T^2 - 4 a D)) / 2
    a = 2.0
    p = P.trapezoid(start, goal, duration=T, a_max=a)
    assert p.duration == T
    v = (a * T - math.sqrt(a * a * T * T - 4 * a * D)) / 2
    r = p.sample(np.linspace(0, T, 30_001))
    assert r.velocity[:, 0].max() == pytest.approx(v, rel=1e-12)
    assert r.acceleration[:, 0].max() == pytest.approx(a, rel=1e-12)
    np.testing.assert_array_equal(r.position[-1], goal)
    # accel_fraction f: v = D / (T (1 - f)), a = v / (f T)
    f = 0.25
    p = P.trapezoid(start, goal, duration=T, accel_fraction=f)
    r = p.sample(np.linspace(0, T, 30_001))
    v = D / (T * (1 - f))
    assert r.velocity[:, 0].max() == pytest.approx(v, rel=1e-12)
    assert r.acceleration[:, 0].max() == pytest.approx(v / (f * T), rel=1e-12)
    # v given: T_a = T - D/v, a = v / T_a
    v = 0.9
    p = P.trapezoid(start, goal, duration=T, v_max=v)
    r = p.sample(np.linspace(0, T, 30_001))
    assert r.velocity[:, 0].max() == pytest.approx(v, rel=1e-12)
    assert r.acceleration[:, 0].max() == pytest.approx(v / (T - D / v), rel=1e-12)
    # the triangular limit T = 2 sqrt(D/a) is feasible
    a = 1.0
    T_min = 2 * math.sqrt(D / a)
    p = P.trapezoid(start, goal, duration=T_min, a_max=a)
    assert p.duration == T_min
    assert float(p.sample(T_min / 2).velocity[0]) == pytest.approx(math.sqrt(a * D), rel=1e-6)
    with pytest.raises(InvalidParameterError, match="duration"):
        P.trapezoid(start, goal, duration=0.99 * T_min, a_max=a)
    with pytest.raises(InvalidParameterError, match="v_max"):
        P.trapezoid(start, goal, duration=T, v_max=D / T)  # cannot cover D
    with pytest.raises(InvalidParameterError, match="v_max"):
        P.trapezoid(start, goal, duration=T, v_max=2.01 * D / T)
    with pytest.raises(InvalidParameterError, match="accel_fraction"):
        P.trapezoid(start, goal, duration=T, accel_fraction=0.6)


def test_trapezoid_scaling_constructors_match_closed_forms():
    sc = P.TrapezoidalScaling(0.5, 1.0)
    assert sc.duration == pytest.approx(1 / 0.5 + 0.5 / 1.0, rel=4 * EPS)
    assert P.TrapezoidalScaling(4.0, 1.0).duration == pytest.approx(2.0, rel=4 * EPS)
    sc = P.TrapezoidalScaling.from_duration(4.0, accel_fraction=0.5)  # triangular
    assert sc.peak_velocity == pytest.approx(2 / 4.0, rel=4 * EPS)


# --------------------------------------------------------------------------------------------
# Jerk-limited: closed-form durations per case
# --------------------------------------------------------------------------------------------

JL_CASES = [
    # (D, v, a, j, expected T, v reached, a reached)
    (1.0, 0.5, 1.0, 4.0, 1 / 0.5 + 0.5 / 1.0 + 1.0 / 4.0, True, True),  # full: D/v + v/a + a/j
    (1.0, 0.25, 1.0, 1.0, 1 / 0.25 + 2 * math.sqrt(0.25 / 1.0), True, False),  # v < a^2/j
    (1.0, 10.0, 1.0, 10.0, 0.1 + math.sqrt(0.01 + 4.0), False, True),  # D < v^2/a + va/j
    (1.0, 10.0, 10.0, 1.0, 4 * (1.0 / 2.0) ** (1 / 3), False, False),  # D < 2 a^3/j^2
]


@pytest.mark.parametrize(("D", "v", "a", "j", "T", "reach_v", "reach_a"), JL_CASES)
def test_jerk_limited_closed_form_durations(D, v, a, j, T, reach_v, reach_a):
    jt = P.jerk_limited_times(D, v, a, j)
    assert float(jt.duration) == pytest.approx(T, rel=1e-14)
    assert (float(jt.cruise_time) > 0) == reach_v
    assert (float(jt.const_accel_time) > 0) == reach_a
    assert float(jt.peak_velocity) <= v
    assert float(jt.peak_acceleration) <= a
    if reach_v:
        assert float(jt.peak_velocity) == v
    if reach_a:
        assert float(jt.peak_acceleration) == a
    # the same through the pose API, on a move of length D along a diagonal (x and y together)
    start = [0.1, 0.2, 0.0]
    goal = [0.1 - D / math.sqrt(2), 0.2 + D / math.sqrt(2), 0.0]
    lim = np.array([v, v, 1.0]) / math.sqrt(2), np.array([a, a, 1.0]) / math.sqrt(2)
    p = P.jerk_limited(
        start, goal, v_max=lim[0], a_max=lim[1], j_max=np.array([j, j, 1.0]) / math.sqrt(2)
    )
    assert p.duration == pytest.approx(T, rel=1e-12)
    r = p.sample(np.linspace(0.0, p.duration, 40_001))
    speed = np.hypot(r.velocity[:, 0], r.velocity[:, 1])
    assert speed.max() <= v * (1 + REL)
    assert np.hypot(r.acceleration[:, 0], r.acceleration[:, 1]).max() <= a * (1 + REL)
    np.testing.assert_allclose(np.abs(r.jerk[:, :2]).max(), j / math.sqrt(2), rtol=1e-14)
    if reach_v:
        assert speed.max() == pytest.approx(v, rel=1e-12)
    np.testing.assert_allclose(r.position[-1], goal, rtol=0, atol=1e-15)


def test_jerk_limited_full_case_profile_shape():
    D, v, a, j = 1.0, 0.5, 1.0, 4.0
    start, goal = x_move(D)
    p = P.jerk_limited(start, goal, v_max=v, a_max=a, j_max=j)
    jt = p.scaling.times
    assert jt.jerk_time == pytest.approx(a / j, rel=1e-15)
    assert jt.const_accel_time == pytest.approx(v / a - a / j, rel=1e-14)
    assert jt.cruise_time == pytest.approx(D / v - v / a - a / j, rel=1e-14)
    # jerk sign pattern of the seven segments: + 0 - 0 - 0 +
    tj, tc, tv = jt.jerk_time, jt.const_accel_time, jt.cruise_time
    b = np.cumsum([0, tj, tc, tj, tv, tj, tc, tj])
    mids = (b[1:] + b[:-1]) / 2
    np.testing.assert_array_equal(p.sample(mids).jerk[:, 0], [j, 0, -j, 0, -j, 0, j])
    acc = p.sample(mids).acceleration[:, 0]
    np.testing.assert_allclose(
        acc, [a / 2, a, a / 2, 0, -a / 2, -a, -a / 2], rtol=1e-13, atol=1e-15
    )


# --------------------------------------------------------------------------------------------
# Numerical consistency: derivatives
# --------------------------------------------------------------------------------------------


def _switch_times(profile):
    sc = profile.scaling
    if isinstance(sc, P.JerkLimitedScaling):
        jt = sc.times
        tj, tc, tv = jt.jerk_time, jt.const_accel_time, jt.cruise_time
        return np.cumsum([0, tj, tc, tj, tv, tj, tc, tj])
    if isinstance(sc, P.TrapezoidalScaling):
        return np.array([0.0, sc.accel_time, sc.duration - sc.accel_time, sc.duration])
    return np.array([0.0, profile.duration])


CONSISTENCY_PROFILES = [
    ("trapezoid", dict(v_max=0.5, a_max=1.0)),
    ("trapezoid", dict(v_max=5.0, a_max=1.0)),  # triangular
    ("cubic", dict(duration=2.0)),
    ("quintic", dict(duration=2.0)),
    ("jerk_limited", dict(v_max=0.5, a_max=1.0, j_max=4.0)),
    ("jerk_limited", dict(v_max=0.25, a_max=1.0, j_max=1.0)),
    ("jerk_limited", dict(v_max=10.0, a_max=1.0, j_max=10.0)),
    ("jerk_limited", dict(v_max=10.0, a_max=10.0, j_max=1.0)),
]


@pytest.mark.parametrize(("kind", "opts"), CONSISTENCY_PROFILES)
def test_derivatives_are_consistent(kind, opts):
    start, goal = [0.2, -0.1, 0.3], [1.2, 0.4, -0.2]
    p = P.make(kind, start, goal, **opts)
    n = 40_001
    t = np.linspace(0.0, p.duration, n)
    h = t[1] - t[0]
    r = p.sample(t)
    sw = _switch_times(p)
    # central differences: error h^2/6 max|x'''| away from switches; relative 1e-6 is ample
    for axis in range(3):
        central_difference_check(t, r.position[:, axis], r.velocity[:, axis], sw, 1e-6)
        central_difference_check(t, r.velocity[:, axis], r.acceleration[:, axis], sw, 1e-6)
        if kind != "trapezoid":  # trapezoid jerk is zero between the impulses
            central_difference_check(t, r.acceleration[:, axis], r.jerk[:, axis], sw, 1e-6)
    # cumulative trapezoid over the whole motion, switches included: the integrand jumps at
    # most at 8 switches, each costing at most h |jump|, plus the h^2 smooth-part error
    pairs = [(r.position, r.velocity), (r.velocity, r.acceleration)]
    if kind != "trapezoid":
        pairs.append((r.acceleration, r.jerk))
    for x, xdot in pairs:
        integ = x[0] + cumtrapz(xdot, h)
        bound = 8 * h * 2 * np.abs(xdot).max(axis=0)  # 8 jumps of at most 2 max|xdot|
        np.testing.assert_array_less(np.abs(integ - x).max(axis=0), bound + 1e-12)


def test_trapezoid_jerk_is_zero_and_cubic_jerk_constant():
    p = P.trapezoid(ORIGIN, [1.0, 0.0, 0.0], v_max=0.5, a_max=1.0)
    np.testing.assert_array_equal(p.sample(np.linspace(0, p.duration, 101)).jerk, 0.0)
    T = 2.0
    r = P.cubic(ORIGIN, [1.0, 0.0, 0.0], T).sample(np.linspace(0, T, 101))
    np.testing.assert_allclose(r.jerk[:, 0], -12.0 / T**3, rtol=4 * EPS)


# --------------------------------------------------------------------------------------------
# Evaluation paths: sorted grids (segments as runs), any order (gathered by segment), scalars
# --------------------------------------------------------------------------------------------


def direct_piecewise(t, durations, jerks, accel0=None):
    """Direct per-segment evaluation of a rest-to-rest piecewise polynomial.

    Segment k lasts ``durations[k]``; on it the jerk is ``jerks[k]`` (or, with ``accel0``, the
    acceleration is the constant ``accel0[k]`` and the jerk zero). The state at each segment
    start is propagated forward by exact integration of the polynomial; a sample belongs to the
    last segment whose start is ``<= t`` (right-continuous), ``t = T`` to the last segment.
    """
    starts = np.concatenate([[0.0], np.cumsum(durations)[:-1]])
    n = len(durations)
    k = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, n - 1)
    p0, v0, a0 = np.zeros(n), np.zeros(n), np.zeros(n)
    J = np.asarray(jerks, float) if accel0 is None else np.zeros(n)
    A = np.zeros(n) if accel0 is None else np.asarray(accel0, float)
    for i in range(1, n):
        d, a_in = durations[i - 1], a0[i - 1] + A[i - 1]
        p0[i] = p0[i - 1] + v0[i - 1] * d + a_in * d * d / 2 + J[i - 1] * d**3 / 6
        v0[i] = v0[i - 1] + a_in * d + J[i - 1] * d * d / 2
        a0[i] = a0[i - 1] + J[i - 1] * d if accel0 is None else 0.0
    tau = t - starts[k]
    a_k = a0[k] + A[k]
    pos = p0[k] + v0[k] * tau + a_k * tau**2 / 2 + J[k] * tau**3 / 6
    vel = v0[k] + a_k * tau + J[k] * tau**2 / 2
    acc = a_k + J[k] * tau
    return pos, vel, acc, J[k]


PIECEWISE_SCALINGS = [
    P.TrapezoidalScaling(0.5, 1.0),  # cruise
    P.TrapezoidalScaling(4.0, 1.0),  # triangular
    P.TrapezoidalScaling.from_duration(3.0, accel_fraction=0.2),
    P.JerkLimitedScaling(0.5, 1.0, 4.0),  # every segment
    P.JerkLimitedScaling(0.25, 1.0, 1.0),  # no constant acceleration
    P.JerkLimitedScaling(10.0, 1.0, 10.0),  # no cruise
    P.JerkLimitedScaling(10.0, 10.0, 1.0),  # neither
]


def _times_with_switches(sc, n, seed):
    """Sorted random times on [0, 1.3 T], plus 0, every switch time and T itself."""
    rng = np.random.default_rng(seed)
    if isinstance(sc, P.JerkLimitedScaling):
        tj, tc, tv = sc.times.jerk_time, sc.times.const_accel_time, sc.times.cruise_time
        switches = np.cumsum([tj, tc, tj, tv, tj, tc])
    elif isinstance(sc, P.TrapezoidalScaling):
        switches = np.array([sc.accel_time, sc.duration - sc.accel_time])
    else:
        switches = np.array([])
    T = sc.duration
    return np.sort(np.concatenate([rng.uniform(0, 1.3 * T, n), switches, [0.0, T]]))


@pytest.mark.parametrize("sc", PIECEWISE_SCALINGS, ids=repr)
def test_piecewise_scaling_matches_direct_segment_evaluation(sc):
    t = _times_with_switches(sc, 5000, 3)
    T = sc.duration
    if isinstance(sc, P.JerkLimitedScaling):
        jt = sc.times
        tj, tc, tv, j = jt.jerk_time, jt.const_accel_time, jt.cruise_time, sc._j
        expected = direct_piecewise(
            np.minimum(t, T), [tj, tc, tj, tv, tj, tc, tj], [j, 0, -j, 0, -j, 0, j]
        )
        scale = (1.0, jt.peak_velocity, jt.peak_acceleration, j)
    else:
        ta, a = sc.accel_time, sc.acceleration
        expected = direct_piecewise(
            np.minimum(t, T), [ta, T - 2 * ta, ta], None, accel0=[a, 0.0, -a]
        )
        scale = (1.0, sc.peak_velocity, a, 1.0)
    inside = t <= T
    held = (1.0, 0.0, 0.0, 0.0)
    for got, want, x_scale, x_held in zip(sc(t), expected, scale, held, strict=True):
        np.testing.assert_allclose(
            got[inside], np.broadcast_to(want, t.shape)[inside], rtol=0, atol=1e-12 * x_scale
        )
        np.testing.assert_array_equal(got[~inside], x_held)


@pytest.mark.parametrize(
    "sc",
    PIECEWISE_SCALINGS + [P.CubicScaling(1.7), P.QuinticScaling(0.6), P.StepScaling()],
    ids=repr,
)
def test_scaling_same_values_sorted_shuffled_scalar_and_2d(sc):
    t = _times_with_switches(sc, 400, 5) if sc.duration > 0 else np.linspace(0, 1, 50)
    ref = sc(t)  # sorted: segments as runs, held tail filled
    perm = np.random.default_rng(1).permutation(t.size)
    shuffled = sc(t[perm])  # any order: coefficients gathered by segment index
    square = sc(t[: 20 * (t.size // 20)].reshape(20, -1))
    for k in range(4):
        np.testing.assert_array_equal(shuffled[k], ref[k][perm])
        np.testing.assert_array_equal(square[k].ravel(), ref[k][: square[k].size])
        np.testing.assert_array_equal([float(sc(x)[k]) for x in t[::17]], ref[k][::17])
    # evaluate (the raw formulas) agrees on the motion interval
    inside = t <= sc.duration
    for raw, x in zip(sc.evaluate(t[inside]), ref, strict=True):
        np.testing.assert_array_equal(np.broadcast_to(raw, x[inside].shape), x[inside])
    assert (ref.s >= 0).all() and (ref.s <= 1).all()


@pytest.mark.parametrize(
    ("kind", "opts"),
    [
        ("step", {}),
        ("trapezoid", dict(v_max=0.7, a_max=1.3)),
        ("cubic", dict(duration=1.1)),
        ("quintic", dict(duration=1.1)),
        ("jerk_limited", dict(v_max=0.7, a_max=1.3, j_max=5.0)),
    ],
)
def test_profile_goal_exact_on_inexact_axes_and_same_values_on_every_path(kind, opts):
    # 0.7 + (0.1 - 0.7) = 0.09999999999999998 and -0.0: start + delta is not the goal
    start, goal = [0.7, 0.3, 0.0], [0.1, -0.3, -0.0]
    assert 0.7 + (0.1 - 0.7) != 0.1
    p = P.make(kind, start, goal, **opts)
    T = p.duration
    t = np.concatenate([np.linspace(0.0, T, 301), T + np.array([1e-9, 0.5, np.inf])])
    r = p.sample(t)
    held = t >= T
    assert held.sum() >= 4
    for x in r.position[held]:
        assert x.tolist() == goal and np.signbit(x[2])
    np.testing.assert_array_equal(r.position[0], goal if kind == "step" else start)
    for x in r[2:]:
        np.testing.assert_array_equal(x[t > T], 0.0)
    perm = np.random.default_rng(2).permutation(t.size)
    shuffled = p.sample(t[perm])
    for k in range(1, 5):
        np.testing.assert_array_equal(shuffled[k], r[k][perm])
        np.testing.assert_array_equal(np.array([p.sample(x)[k] for x in t[::29]]), r[k][::29])
        assert r[k].flags.c_contiguous and shuffled[k].flags.c_contiguous


def test_subclass_overriding_evaluate_and_custom_overshoot():
    class Faster(P.CubicScaling):
        """The cubic, time-compressed by 2 (a user override of the raw formulas)."""

        def evaluate(self, t):
            s = P.CubicScaling(self.duration / 2)(t)
            return s.s, s.ds, s.d2s, s.d3s

    p = P.from_scaling(ORIGIN, [2.0, 0.0, 0.0], Faster(2.0))
    t = np.linspace(0, 2.0, 9)
    np.testing.assert_allclose(
        p.sample(t).position[:, 0], 2 * P.CubicScaling(1.0)(t).s, rtol=0, atol=1e-15
    )
    # a custom s that exceeds 1 holds the goal exactly where s >= 1
    p = P.from_scaling(ORIGIN, [0.7, 0.0, 0.0], lambda t: (1.25 * t, 1.25, 0.0, 0.0), duration=0.8)
    r = p.sample(np.array([0.4, 0.8, 0.9]))
    assert r.position[:, 0].tolist() == [0.7 * 0.5, 0.7, 0.7]


# --------------------------------------------------------------------------------------------
# Straight line, synchronization, limits (hypothesis)
# --------------------------------------------------------------------------------------------

# coordinates on a 1e-6 grid: deltas are 0 or >= ~1e-7, so limit/|delta| stays moderate
pose = st.lists(st.floats(-5.0, 5.0).map(lambda x: round(x, 6)), min_size=3, max_size=3)
limit = st.floats(1e-2, 1e2)
limit3 = st.one_of(limit, st.lists(limit, min_size=3, max_size=3))


def _assert_on_segment(r, start, goal):
    start, goal = np.asarray(start), np.asarray(goal)
    d = goal - start
    rel = r.position - start
    lam = rel @ d / (d @ d)
    scale = np.abs(start).max() + np.abs(goal).max() + 1.0
    np.testing.assert_array_less(np.abs(rel - lam[:, None] * d), 1e-13 * scale)
    assert lam.min() >= -1e-13 and lam.max() <= 1 + 1e-13
    # derivatives are parallel to delta: x_i^(k) / delta_i is the same on every moving axis
    for x in (r.velocity, r.acceleration, r.jerk):
        k = np.argmax(np.abs(d))
        ratio = x[:, k] / d[k]
        np.testing.assert_allclose(
            x, ratio[:, None] * d, rtol=0, atol=1e-12 * (np.abs(x).max() + 1e-300)
        )


def _assert_within(x, lim):
    lim = np.broadcast_to(np.asarray(lim, float), (3,))
    np.testing.assert_array_less(np.abs(x).max(axis=0), lim * (1 + REL) + 1e-300)


@given(start=pose, goal=pose, v=limit3, a=limit3, j=limit3)
@settings(deadline=None)
def test_jerk_limited_line_limits_and_goal(start, goal, v, a, j):
    p = P.jerk_limited(start, goal, v_max=v, a_max=a, j_max=j)
    t = np.linspace(0.0, p.duration, 2001)
    r = p.sample(t)
    assert np.isfinite(r.position).all() and np.isfinite(r.jerk).all()
    np.testing.assert_array_equal(r.position[0], start)
    np.testing.assert_allclose(r.position[-1], goal, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(p.sample(p.duration * 1.5 + 1.0).position, goal)
    if p.duration == 0:
        return
    _assert_on_segment(r, start, goal)
    _assert_within(r.velocity, v)
    _assert_within(r.acceleration, a)
    _assert_within(r.jerk, j)
    # duration: the s-limits are min_i limit_i/|delta_i| over moving axes
    d = np.abs(np.subtract(goal, start))
    mv = d > 0
    s_lim = [np.min(np.broadcast_to(x, (3,))[mv] / d[mv]) for x in (v, a, j)]
    assert p.duration == pytest.approx(float(jl_duration(1.0, *s_lim)), rel=1e-12)
    # the synchronized motion cannot be faster than the slowest single axis
    t_axes = jl_duration(
        d[mv],
        np.broadcast_to(v, (3,))[mv],
        np.broadcast_to(a, (3,))[mv],
        np.broadcast_to(j, (3,))[mv],
    )
    assert p.duration >= t_axes.max() * (1 - 1e-12)
    if np.ndim(v) == np.ndim(a) == np.ndim(j) == 0:  # same limits: the longest axis sets T
        assert p.duration == pytest.approx(t_axes.max(), rel=1e-12)


@given(start=pose, goal=pose, v=limit3, a=limit3)
@settings(deadline=None)
def test_trapezoid_line_limits_and_goal(start, goal, v, a):
    p = P.trapezoid(start, goal, v_max=v, a_max=a)
    r = p.sample(np.linspace(0.0, p.duration, 2001))
    np.testing.assert_allclose(r.position[-1], goal, rtol=0, atol=1e-9)
    if p.duration == 0:
        return
    _assert_on_segment(r, start, goal)
    _assert_within(r.velocity, v)
    _assert_within(r.acceleration, a)
    d = np.abs(np.subtract(goal, start))
    mv = d > 0
    vs = np.min(np.broadcast_to(v, (3,))[mv] / d[mv])
    as_ = np.min(np.broadcast_to(a, (3,))[mv] / d[mv])
    T = 1 / vs + vs / as_ if vs * vs <= as_ else 2 / math.sqrt(as_)
    assert p.duration == pytest.approx(T, rel=1e-12)


@given(start=pose, goal=pose, T=st.floats(1e-2, 1e2), kind=st.sampled_from(["cubic", "quintic"]))
@settings(deadline=None)
def test_polynomial_line_and_endpoints(start, goal, T, kind):
    p = P.make(kind, start, goal, duration=T)
    r = p.sample(np.linspace(0.0, T, 501))
    np.testing.assert_array_equal(r.position[0], start)
    np.testing.assert_array_equal(r.position[-1], goal)
    if np.any(np.subtract(goal, start) != 0):
        _assert_on_segment(r, start, goal)


# --------------------------------------------------------------------------------------------
# 100,000+ random jerk-limited cases, many on the case boundaries
# --------------------------------------------------------------------------------------------


def _nudge(rng, n):
    """Relative nudges: +-10^U(-16,-10), and 10 % exact zeros."""
    e = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-16, -10, n)
    e[rng.random(n) < 0.1] = 0.0
    return e


def _ulp_shift(rng, x):
    """Move each entry by -3..3 ulps."""
    k = rng.integers(-3, 4, x.shape)
    out = x.copy()
    for _ in range(3):
        out = np.where(
            k > 0, np.nextafter(out, np.inf), np.where(k < 0, np.nextafter(out, -np.inf), out)
        )
        k = k - np.sign(k)
    return out


def _sweep_cases(seed, n_per_family):
    rng = np.random.default_rng(seed)
    m = n_per_family

    def lu(lo, hi, size=m):
        return 10.0 ** rng.uniform(lo, hi, size)

    fams = []
    # generic: wide log-uniform ranges
    fams.append((lu(-3, 3), lu(-2, 2), lu(-2, 2), lu(-2, 3)))
    a, j = lu(-2, 2), lu(-2, 3)
    vlim = a * a / j  # v = a^2/j: the velocity at which a is just reached
    # D = 2 a^3/j^2 (a just reached, v not), with v above a^2/j
    v = vlim * lu(0, 2)
    fams.append((2 * a**3 / j**2 * (1 + _nudge(rng, m)), v, a, j))
    # D = v^2/a + v a/j (v just reached, a reached)
    a, j = lu(-2, 2), lu(-2, 3)
    v = a * a / j * lu(0, 2)
    fams.append(((v * v / a + v * a / j) * (1 + _nudge(rng, m)), v, a, j))
    # D = 2 v sqrt(v/j) (v just reached, a not)
    a, j = lu(-2, 2), lu(-2, 3)
    v = a * a / j * lu(-2, 0)
    fams.append((2 * v * np.sqrt(v / j) * (1 + _nudge(rng, m)), v, a, j))
    # v = a^2/j, D on both sides of D_v = 2 a^3/j^2
    a, j = lu(-2, 2), lu(-2, 3)
    v = a * a / j * (1 + _nudge(rng, m))
    fams.append((2 * a**3 / j**2 * lu(-1, 1), v, a, j))
    # triple point: v = a^2/j and D = 2 a^3/j^2 together
    a, j = lu(-2, 2), lu(-2, 3)
    fams.append((2 * a**3 / j**2 * (1 + _nudge(rng, m)), a * a / j * (1 + _nudge(rng, m)), a, j))
    D, v, a, j = (np.concatenate([f[i] for f in fams]) for i in range(4))
    # ulp-level shifts of a third of each family's distances and velocities
    sel = rng.random(D.size) < 1 / 3
    D = np.where(sel, _ulp_shift(rng, D), D)
    v = np.where(sel, _ulp_shift(rng, v), v)
    return D, v, a, j


def _check_sweep_chunk(D, v, a, j):
    jt = P.jerk_limited_times(D, v, a, j)
    tj, tc, tv, T, vp, ap = jt
    for x in jt:
        assert np.isfinite(x).all()
    assert (tj >= 0).all() and (tc >= 0).all() and (tv >= 0).all() and (T > 0).all()
    assert (vp <= v).all() and (ap <= a).all()  # reported peaks: exactly within the limits
    # duration: independent closed form and lower bounds of any motion obeying the limits
    np.testing.assert_allclose(T, jl_duration(D, v, a, j), rtol=1e-9)
    lb = np.maximum.reduce([D / v, 2 * np.sqrt(D / a), 4 * np.cbrt(D / (2 * j))])
    assert (T >= lb * (1 - 1e-12)).all()
    # distance covered by the segment times: v_p (T_a + T_v) = D
    np.testing.assert_allclose(vp * (2 * tj + tc + tv), D, rtol=1e-9)

    # uniform grid, plus each switch time -+ delta
    K = 64
    tg = T[:, None] * np.linspace(0.0, 1.0, K)
    tg[:, -1] = T
    sw = np.cumsum(np.stack([tj, tc, tj, tv, tj, tc], axis=1), axis=1)
    dlt = (1e-9 * T)[:, None]
    left, right = np.clip(sw - dlt, 0, None), np.minimum(sw + dlt, T[:, None])
    tt = np.concatenate([tg, left, right], axis=1)
    r = P.jerk_limited_trajectory(tt, D[:, None], v[:, None], a[:, None], j[:, None])
    pos, vel, acc, jerk = r.position, r.velocity, r.acceleration, r.jerk
    for x in (pos, vel, acc, jerk):
        assert not np.isnan(x).any()
    assert (np.abs(vel) <= v[:, None] * (1 + REL)).all()
    assert (vel >= -REL * v[:, None]).all()
    assert (np.abs(acc) <= a[:, None] * (1 + REL)).all()
    assert (np.abs(jerk) <= j[:, None] * (1 + REL)).all()
    g = pos[:, :K]
    assert (np.diff(g, axis=1) >= 0).all()  # s monotone non-decreasing
    assert (g[:, 0] == 0).all() and (vel[:, 0] == 0).all() and (acc[:, 0] == 0).all()
    assert (np.abs(g[:, -1] - D) <= 1e-9 * np.maximum(D, 1.0)).all()
    assert (np.abs(vel[:, K - 1]) <= 1e-12 * v).all() and (np.abs(acc[:, K - 1]) <= 1e-12 * a).all()
    # continuity across every switch: Lipschitz bounds with the limits, plus rounding
    L, R = slice(K, K + 6), slice(K + 6, K + 12)
    span = right - left
    assert (
        np.abs(pos[:, R] - pos[:, L]) <= span * vp[:, None] * (1 + 1e-6) + 1e-12 * D[:, None]
    ).all()
    assert (
        np.abs(vel[:, R] - vel[:, L]) <= span * ap[:, None] * (1 + 1e-6) + 1e-12 * vp[:, None]
    ).all()
    assert (
        np.abs(acc[:, R] - acc[:, L]) <= span * j[:, None] * (1 + 1e-6) + 1e-12 * ap[:, None]
    ).all()
    return D.size


def test_jerk_limited_random_sweep_100k():
    D, v, a, j = _sweep_cases(20240611, 17_000)
    n = 0
    for k in range(0, D.size, 25_000):
        sl = slice(k, k + 25_000)
        n += _check_sweep_chunk(D[sl], v[sl], a[sl], j[sl])
    assert n >= 100_000


def test_jerk_limited_exact_boundaries():
    # exactly on each boundary, and one ulp either side
    a, j = 1.5, 3.0
    vlim = a * a / j
    cases = [
        (2 * a**3 / j**2, 4 * vlim),  # D = 2 a^3/j^2
        (vlim**2 / a + vlim * a / j, vlim),  # triple point
        ((2 * vlim) ** 2 / a + 2 * vlim * a / j, 2 * vlim),  # D = D_v, a reached
        (2 * (vlim / 4) * math.sqrt(vlim / 4 / j), vlim / 4),  # D = D_v, a not reached
    ]
    for D0, v0 in cases:
        for D in (np.nextafter(D0, 0), D0, np.nextafter(D0, np.inf)):
            for v in (np.nextafter(v0, 0), v0, np.nextafter(v0, np.inf)):
                _check_sweep_chunk(np.array([D]), np.array([v]), np.array([a]), np.array([j]))


def test_jerk_limited_pose_api_random_cases():
    # 2,000 random 3-D moves through the public pose API: per-axis limits and the goal
    rng = np.random.default_rng(7)
    for _ in range(2000):
        start = rng.uniform(-3, 3, 3)
        goal = np.where(rng.random(3) < 0.2, start, rng.uniform(-3, 3, 3))
        v, a, j = (10.0 ** rng.uniform(-2, 2, 3) for _ in range(3))
        p = P.jerk_limited(start, goal, v_max=v, a_max=a, j_max=j)
        r = p.sample(np.linspace(0, p.duration, 33))
        assert np.isfinite(r.position).all()
        _assert_within(r.velocity, v)
        _assert_within(r.acceleration, a)
        _assert_within(r.jerk, j)
        assert np.abs(r.position[-1] - goal).max() <= 1e-9


@pytest.mark.parametrize("tiny", [1e-300, 5e-324])
def test_tiny_moves_are_finite(tiny):
    goal = [tiny, 0.0, 0.0]
    for p in (
        P.jerk_limited(ORIGIN, goal, v_max=1.0, a_max=1.0, j_max=1.0),
        P.trapezoid(ORIGIN, goal, v_max=1.0, a_max=1.0),
    ):
        r = p.sample(np.linspace(0.0, 2 * p.duration + 1e-3, 11))
        assert all(np.isfinite(x).all() for x in r[1:])
        np.testing.assert_array_equal(r.position[-1], goal)
    # a jerk-only-limited tiny move: T = 4 (D / (2 j))^(1/3)
    p = P.jerk_limited(ORIGIN, [1e-300, 0, 0], v_max=1.0, a_max=1.0, j_max=1.0)
    assert p.duration == pytest.approx(4 * (1e-300 / 2) ** (1 / 3), rel=1e-12)


# --------------------------------------------------------------------------------------------
# End of motion, shapes, zero-length moves
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kind", "opts"),
    [
        ("step", {}),
        ("trapezoid", dict(v_max=1.0, a_max=1.0)),
        ("cubic", dict(duration=1.5)),
        ("quintic", dict(duration=1.5)),
        ("jerk_limited", dict(v_max=1.0, a_max=1.0, j_max=2.0)),
    ],
)
def test_after_duration_goal_is_held(kind, opts):
    start, goal = [0.0, 1.0, -0.5], [1.0, 0.5, 0.25]
    p = P.make(kind, start, goal, **opts)
    t = p.duration + np.array([1e-12, 0.5, 10.0, np.inf])
    r = p.sample(t)
    np.testing.assert_array_equal(r.position, np.tile(goal, (4, 1)))
    for x in (r.velocity, r.acceleration, r.jerk):
        np.testing.assert_array_equal(x, 0.0)
    # shapes: scalar -> (3,), (N,) -> (N, 3), (2, 5) -> (2, 5, 3); time as given
    s = p.sample(0.25)
    assert s.position.shape == (3,) and s.jerk.shape == (3,) and s.time == 0.25
    assert p.sample(np.zeros(7)).velocity.shape == (7, 3)
    assert p.sample(np.full((2, 5), 0.3)).acceleration.shape == (2, 5, 3)
    # unsorted times give the same values
    t = np.linspace(0, p.duration + 1, 50)
    perm = np.random.default_rng(0).permutation(50)
    np.testing.assert_array_equal(p.sample(t[perm]).position, p.sample(t).position[perm])
    assert p.start.tolist() == start and p.goal.tolist() == goal and p.kind == kind


@pytest.mark.parametrize(
    ("kind", "opts"),
    [
        ("step", {}),
        ("trapezoid", dict(v_max=1.0, a_max=1.0)),
        ("trapezoid", dict(duration=2.0, accel_fraction=0.25)),
        ("cubic", dict(duration=1.5)),
        ("quintic", dict(duration=1.5)),
        ("jerk_limited", dict(v_max=1.0, a_max=1.0, j_max=2.0)),
    ],
)
def test_zero_length_move_holds_start(kind, opts):
    start = [0.4, -0.3, 1.2]
    p = P.make(kind, start, list(start), **opts)
    assert p.duration == 0.0
    r = p.sample(np.array([0.0, 1.0, 5.0]))
    np.testing.assert_array_equal(r.position, np.tile(start, (3, 1)))
    np.testing.assert_array_equal(r.velocity, 0.0)


def test_grid():
    p = P.cubic(ORIGIN, [1.0, 0.0, 0.0], 0.3)
    g = P.grid(p, 0.1)  # 0.3 / 0.1 = 2.9999999999999996 in floating point: t_end still included
    np.testing.assert_array_equal(g.time, np.arange(4) * 0.1)
    assert g.position.shape == (4, 3)
    np.testing.assert_array_equal(g.position[-1], [1.0, 0.0, 0.0])
    g = P.grid(p, 0.001, t_end=1.0)
    assert g.time.shape == (1001,) and g.time[-1] == 1000 * 0.001
    after = g.time > 0.3
    assert after.sum() >= 700
    np.testing.assert_array_equal(g.position[after], np.tile([1.0, 0, 0], (after.sum(), 1)))
    assert P.grid(P.step(ORIGIN, [1, 0, 0]), 0.01).time.tolist() == [0.0]


# --------------------------------------------------------------------------------------------
# Custom scalings, registry
# --------------------------------------------------------------------------------------------


def test_custom_scaling_subclass_and_callable():
    class Linear(P.TimeScaling):
        @property
        def duration(self):
            return 2.0

        def evaluate(self, t):
            return t / 2.0, 0.5, 0.0, 0.0

    p = P.from_scaling(ORIGIN, [2.0, 4.0, 0.0], Linear())
    r = p.sample(np.array([1.0, 3.0]))
    np.testing.assert_allclose(r.position, [[1.0, 2.0, 0.0], [2.0, 4.0, 0.0]])
    np.testing.assert_allclose(r.velocity, [[1.0, 2.0, 0.0], [0.0, 0.0, 0.0]])

    def f(t):
        return t**2, 2 * t, 2.0, 0.0

    p = P.from_scaling(ORIGIN, [1.0, 0.0, 0.0], f, duration=1.0)
    assert p.duration == 1.0 and p.kind == "custom"
    np.testing.assert_allclose(p.sample(0.5).acceleration, [2.0, 0.0, 0.0])
    with pytest.raises(InvalidParameterError, match="s\\(0\\) = 0"):
        P.from_scaling(ORIGIN, [1.0, 0.0, 0.0], lambda t: (t, 1.0, 0.0, 0.0), duration=2.0)
    with pytest.raises(InvalidParameterError, match="duration"):
        P.from_scaling(ORIGIN, [1.0, 0.0, 0.0], f)
    with pytest.raises(InvalidTypeError, match="func"):
        P.CallableScaling(3.0, 1.0)


def test_registry_and_make():
    assert set(P.PROFILES) == {"step", "trapezoid", "cubic", "quintic", "jerk_limited"}
    start, goal = ORIGIN, [1.0, 1.0, 0.0]
    p = P.make("jerk_limited", start, goal, v_max=1.0, a_max=2.0, j_max=5.0)
    q = P.jerk_limited(start, goal, v_max=1.0, a_max=2.0, j_max=5.0)
    assert p.duration == q.duration
    with pytest.raises(InvalidParameterError, match="kind"):
        P.make("sigmoid", start, goal)  # unknown ("s_curve" is the paper's name of the cubic)
    with pytest.raises(InvalidParameterError, match="duration"):
        P.make("step", start, goal, duration=1.0)
    with pytest.raises(InvalidParameterError, match="j_max"):
        P.make("jerk_limited", start, goal, v_max=1.0, a_max=1.0)


# --------------------------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------------------------

BAD_POSITIVE = [0.0, -1.0, float("nan"), float("inf"), -float("inf")]


@pytest.mark.parametrize("bad", BAD_POSITIVE)
def test_bad_limits_raise(bad):
    g = [1.0, 0.0, 0.0]
    for name in ("v_max", "a_max", "j_max"):
        lim = dict(v_max=1.0, a_max=1.0, j_max=1.0)
        lim[name] = bad
        with pytest.raises(InvalidParameterError, match=name):
            P.jerk_limited(ORIGIN, g, **lim)
        lim[name] = [1.0, bad, 1.0]  # one bad axis, even one that does not move
        with pytest.raises(InvalidParameterError, match=name):
            P.jerk_limited(ORIGIN, g, **lim)
    with pytest.raises(InvalidParameterError, match="v_max"):
        P.trapezoid(ORIGIN, g, v_max=bad, a_max=1.0)
    with pytest.raises(InvalidParameterError, match="a_max"):
        P.trapezoid(ORIGIN, g, v_max=1.0, a_max=bad)
    with pytest.raises(InvalidParameterError, match="v_max"):
        P.jerk_limited_times(1.0, bad, 1.0, 1.0)
    with pytest.raises(InvalidParameterError, match="v_max"):
        P.JerkLimitedScaling(bad, 1.0, 1.0)


@pytest.mark.parametrize("bad", BAD_POSITIVE)
def test_bad_duration_raises(bad):
    g = [1.0, 0.0, 0.0]
    for fn in (P.cubic, P.quintic):
        with pytest.raises(InvalidParameterError, match="duration"):
            fn(ORIGIN, g, bad)
    with pytest.raises(InvalidParameterError, match="duration"):
        P.trapezoid(ORIGIN, g, duration=bad, a_max=1.0)
    with pytest.raises(InvalidParameterError, match="dt"):
        P.grid(P.cubic(ORIGIN, g, 1.0), bad)


def test_trapezoid_option_combinations():
    g = [1.0, 0.0, 0.0]
    with pytest.raises(InvalidParameterError, match="v_max and a_max"):
        P.trapezoid(ORIGIN, g, v_max=1.0)
    with pytest.raises(InvalidParameterError, match="exactly one"):
        P.trapezoid(ORIGIN, g, duration=2.0)
    with pytest.raises(InvalidParameterError, match="exactly one"):
        P.trapezoid(ORIGIN, g, duration=2.0, v_max=1.0, a_max=1.0)
    with pytest.raises(InvalidParameterError, match="accel_fraction"):
        P.trapezoid(ORIGIN, g, duration=2.0, accel_fraction=0.0)


@pytest.mark.parametrize("bad", [[float("nan"), 0.0, 0.0], [0.0, float("inf"), 0.0]])
def test_non_finite_pose_raises(bad):
    with pytest.raises(InvalidParameterError, match="start"):
        P.cubic(bad, ORIGIN, 1.0)
    with pytest.raises(InvalidParameterError, match="goal"):
        P.jerk_limited(ORIGIN, bad, v_max=1.0, a_max=1.0, j_max=1.0)
    with pytest.raises(InvalidParameterError, match="goal"):
        P.step(ORIGIN, bad)


@pytest.mark.parametrize("bad", [[0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [[0.0, 0.0, 0.0]], 1.0])
def test_pose_shape_raises(bad):
    with pytest.raises(ShapeError, match="start"):
        P.quintic(bad, ORIGIN, 1.0)
    with pytest.raises(ShapeError, match="goal"):
        P.trapezoid(ORIGIN, bad, v_max=1.0, a_max=1.0)
    with pytest.raises(ShapeError, match="length 3"):
        P.step(ORIGIN, bad)


def test_limit_shape_raises():
    with pytest.raises(ShapeError, match="a_max"):
        P.jerk_limited(ORIGIN, [1, 0, 0], v_max=1.0, a_max=[1.0, 1.0], j_max=1.0)
    with pytest.raises(InvalidTypeError, match="pose|start"):
        P.cubic("abc", ORIGIN, 1.0)


@pytest.mark.parametrize("bad", [float("nan"), -1e-300, -1.0, [0.0, float("nan")], [0.5, -0.1]])
def test_bad_time_raises(bad):
    p = P.jerk_limited(ORIGIN, [1.0, 0.0, 0.0], v_max=1.0, a_max=1.0, j_max=1.0)
    with pytest.raises(InvalidParameterError, match="t must"):
        p.sample(bad)
    with pytest.raises(InvalidParameterError, match="t must"):
        P.CubicScaling(1.0)(bad)
    with pytest.raises(InvalidParameterError, match="t must"):
        P.jerk_limited_trajectory(bad, 1.0, 1.0, 1.0, 1.0)


def test_error_classes_are_value_errors():
    assert issubclass(InvalidParameterError, ValueError)
    assert issubclass(ShapeError, ValueError)
    with pytest.raises(ValueError):
        P.cubic(ORIGIN, [1, 0, 0], -1.0)
    with pytest.raises(InvalidParameterError, match="t_end"):
        P.grid(P.step(ORIGIN, [1, 0, 0]), 0.1, t_end=-1.0)
    with pytest.raises(InvalidParameterError, match="distance"):
        P.jerk_limited_times(-1.0, 1.0, 1.0, 1.0)


# --------------------------------------------------------------------------------------------
# The package's public names (the former single module's, all still importable from here)
# --------------------------------------------------------------------------------------------

#: ``__all__`` of ``mecanum_adrc.profiles`` before it became a package, in its order.
PUBLIC_NAMES = """
    ScalingSample ProfileSample TimeScaling StepScaling TrapezoidalScaling CubicScaling
    QuinticScaling JerkLimitedScaling CallableScaling JerkLimitedTimes jerk_limited_times
    jerk_limited_trajectory Profile step trapezoid cubic quintic jerk_limited from_scaling make
    grid PROFILES
""".split()
#: Other names of the former module's ``dir()`` that users could import (its exceptions).
OTHER_NAMES = ["InvalidParameterError", "InvalidTypeError", "ShapeError"]


def test_public_names_are_importable_from_the_package():
    assert P.__all__ == PUBLIC_NAMES
    assert set(PUBLIC_NAMES + OTHER_NAMES) <= set(dir(P))
    for name in OTHER_NAMES:
        assert getattr(P, name) is getattr(exceptions, name)
    namespace: dict[str, object] = {}
    exec(f"from mecanum_adrc.profiles import {', '.join(PUBLIC_NAMES)}", namespace)
    assert all(namespace[n] is getattr(P, n) for n in PUBLIC_NAMES)


def test_the_paper_s_name_of_the_s_curve_is_accepted() -> None:
    """Issue 15: ``make('s_curve')`` is the cubic (the paper calls the cubic scaling its
    S-curve, docs/profiles.md)."""
    a = P.make("s_curve", [0, 0, 0], [1, -1, 0], duration=2.0)
    b = P.make("cubic", [0, 0, 0], [1, -1, 0], duration=2.0)
    t = np.linspace(0.0, 2.0, 41)
    np.testing.assert_array_equal(a.sample(t).position, b.sample(t).position)
