"""Seven-segment jerk-limited rest-to-rest motion: closed-form segment times and the table.

The solver (:func:`segment_times`) and the segment table (:func:`segment_pieces`) serve both the
time scaling :class:`~mecanum_adrc.profiles.JerkLimitedScaling` (distance 1) and the
one-dimensional trajectories of :func:`jerk_limited_trajectory` (any distances, broadcast).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._validate import non_negative_array, positive_array
from ._pieces import Pieces, pieces_eval
from ._samples import ProfileSample, times


class JerkLimitedTimes(NamedTuple):
    """Segment times of a rest-to-rest seven-segment jerk-limited profile.

    Segments: jerk ``+j`` for ``T_j``, constant acceleration for ``T_c``, jerk ``-j`` for
    ``T_j`` (together the acceleration phase ``T_a = 2 T_j + T_c``), cruise for ``T_v``, then the
    mirror image of the acceleration phase. Entries are arrays (0-d for scalar inputs).

    Attributes
    ----------
    jerk_time : numpy.ndarray
        ``T_j`` (s).
    const_accel_time : numpy.ndarray
        ``T_c`` (s), 0 if the acceleration limit is not reached.
    cruise_time : numpy.ndarray
        ``T_v`` (s), 0 if the velocity limit is not reached.
    duration : numpy.ndarray
        ``T = 4 T_j + 2 T_c + T_v`` (s).
    peak_velocity : numpy.ndarray
        ``v_p = a_p (T_j + T_c) <= v_max`` (distance units/s).
    peak_acceleration : numpy.ndarray
        ``a_p = j T_j <= a_max`` (distance units/s^2).
    """

    jerk_time: np.ndarray
    const_accel_time: np.ndarray
    cruise_time: np.ndarray
    duration: np.ndarray
    peak_velocity: np.ndarray
    peak_acceleration: np.ndarray


def segment_times(D: Any, v: Any, a: Any, j: Any) -> JerkLimitedTimes:
    """Closed-form segment times, broadcasting over arrays (inputs validated: D >= 0, rest > 0).

    Derivation. An acceleration phase from rest to a velocity ``w`` with jerk ``j`` and peak
    acceleration ``a_p <= a`` is jerk-up ``T_j``, constant ``T_c``, jerk-down ``T_j``:

    * if ``w >= a^2/j`` the limit is reached: ``T_j = a/j``, ``T_c = w/a - a/j``;
    * otherwise ``T_c = 0``, ``T_j = sqrt(w/j)``, ``a_p = sqrt(w j) < a``.

    Its velocity is point-symmetric about the phase midpoint, so it covers ``w T_a / 2`` with
    ``T_a = 2 T_j + T_c``; accelerating and decelerating (mirror image) cover ``w T_a``.

    1. Velocity limit reached iff ``D >= D_v = v T_a(v)``, i.e.
       ``D >= v^2/a + v a/j`` (if ``v >= a^2/j``) or ``D >= 2 v sqrt(v/j)`` (if ``v < a^2/j``).
       Then ``T_v = D/v - T_a(v)``; in the first sub-case ``T = D/v + v/a + a/j``.
    2. Otherwise ``T_v = 0`` and the peak ``v_p < v`` solves ``D = v_p T_a(v_p)``:

       a. acceleration limit reached (``v_p >= a^2/j``, equivalently ``D >= 2 a^3/j^2``):
          ``v_p^2 + v_p a^2/j - a D = 0``, ``v_p = 2 a D / (a^2/j + sqrt(a^4/j^2 + 4 a D))``
          (the root without cancellation), ``T_j = a/j``, ``T_c = v_p/a - a/j``;
          ``T = a/j + sqrt(a^2/j^2 + 4 D/a)``.
       b. neither limit reached: ``D = 2 v_p^(3/2) / sqrt(j)``, ``T_j = (D / (2 j))^(1/3)``,
          ``T_c = 0``, ``T = 4 T_j``.

    The cases are consistent: when ``v < a^2/j``, ``D < D_v`` implies ``D < 2 a^3/j^2``; and
    every quantity is continuous across the boundaries ``D = D_v``, ``D = 2 a^3/j^2``,
    ``v = a^2/j``, so a boundary case decided either way by rounding gives the same profile to
    within rounding. To keep limits and signs exact near boundaries: negative ``T_c``, ``T_v``
    from rounding are clamped to 0, ``T_j <= a/j`` and ``T_j <= sqrt(v/j)`` are enforced,
    ``v_p <= v`` and ``a_p <= a`` (``a_p = a`` exactly when ``T_j = a/j``).
    """
    D, v, a, j = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (D, v, a, j)))
    aj = a / j  # time to ramp the acceleration from 0 to a (s)
    v_lim = a * aj  # a^2/j: velocity gained by a jerk-up/jerk-down pair peaking at a
    # Case 1 quantities: accelerate to exactly v.
    a_full = v >= v_lim
    tj_v = np.where(a_full, aj, np.minimum(np.sqrt(v / j), aj))
    tc_v = np.where(a_full, np.maximum(v / a - aj, 0.0), 0.0)
    ta_v = 2.0 * tj_v + tc_v
    reach_v = D >= v * ta_v
    tv = np.where(reach_v, np.maximum(D / v - ta_v, 0.0), 0.0)
    # Case 2a: acceleration limit reached, velocity limit not.
    reach_a = D >= 2.0 * v_lim * aj  # D >= 2 a^3/j^2
    vp_a = np.minimum(2.0 * a * D / (v_lim + np.hypot(v_lim, 2.0 * np.sqrt(a * D))), v)
    tc_a = np.maximum(vp_a / a - aj, 0.0)
    # Case 2b: neither limit reached.
    tj_n = np.minimum(np.cbrt(D / (2.0 * j)), tj_v)
    tj = np.where(reach_v, tj_v, np.where(reach_a, aj, tj_n))
    tc = np.where(reach_v, tc_v, np.where(reach_a, tc_a, 0.0))
    ap = np.where(tj >= aj, a, np.minimum(j * tj, a))
    vp = np.where(reach_v, v, np.minimum(ap * (tj + tc), v))
    T = 4.0 * tj + 2.0 * tc + tv
    return JerkLimitedTimes(tj, tc, tv, T, vp, ap)


def segment_pieces(D: Any, jt: JerkLimitedTimes, j: Any) -> Pieces:
    """Seven-segment table (broadcasting). Segment boundaries ``t0 = 0 <= t1 <= ... <= t7 = T``.

    The states at the anchors are the closed forms, not an integration: after jerk-up
    ``p1 = j T_j^3/6``, ``v1 = a_p T_j/2``; at the end of the acceleration phase
    ``p_a = v_p T_a/2`` (the velocity is point-symmetric about ``T_a/2``), ``v_p``; the second
    half is the mirror image, ``p(t) = D - p(T - t)``.
    """
    tj, tc, tv, T, vp, ap = (np.asarray(x, dtype=np.float64) for x in jt)
    D = np.asarray(D, dtype=np.float64)
    j = np.asarray(j, dtype=np.float64)
    D, j, tj, tc, tv, T, vp, ap = np.broadcast_arrays(D, j, tj, tc, tv, T, vp, ap)
    t1 = tj
    t2 = tj + tc
    t3 = t2 + tj  # = T_a
    t4 = t3 + tv
    t5 = t4 + tj
    t6 = t5 + tc
    p1 = j * tj * tj * tj / 6.0
    v1 = 0.5 * ap * tj
    pa = 0.5 * vp * t3
    zero = np.zeros_like(D)

    def st(*xs: Any) -> np.ndarray:
        return np.stack(np.broadcast_arrays(*xs), axis=-1)

    return Pieces(
        breaks=st(t1, t2, t3, t4, t5, t6),
        #       jerk+  const  jerk-  cruise jerk-  const  jerk+
        anchor=st(zero, t1, t3, t3, t4, t6, T),
        c0=st(zero, p1, pa, pa, D - pa, D - p1, D),
        c1=st(zero, v1, vp, vp, vp, v1, zero),
        c2=st(zero, ap, zero, zero, zero, -ap, zero),
        c3=st(j, zero, -j, zero, -j, zero, j),
    )


def jerk_limited_times(distance: Any, v_max: Any, a_max: Any, j_max: Any) -> JerkLimitedTimes:
    """Segment times of the minimum-time seven-segment jerk-limited rest-to-rest profile.

    All arguments broadcast against each other (vectorized over many moves). Closed form, no
    iteration; see the module documentation (``docs/profiles.md``) for the case analysis.

    Parameters
    ----------
    distance : float or array_like
        Distance ``D >= 0`` (m or rad, or 1 for a time scaling).
    v_max, a_max, j_max : float or array_like
        Limits ``v > 0``, ``a > 0``, ``j > 0`` (distance units per s, s^2, s^3).

    Returns
    -------
    JerkLimitedTimes
        ``T_j, T_c, T_v, T``, peak velocity and acceleration (arrays).

    Raises
    ------
    InvalidParameterError
        If a value is NaN or infinite, ``distance < 0``, or a limit is not > 0.

    Examples
    --------
    >>> jt = jerk_limited_times(1.0, 0.5, 1.0, 4.0)   # full case: T = D/v + v/a + a/j
    >>> float(jt.duration)
    2.75
    """
    D = non_negative_array(distance, "distance")
    v = positive_array(v_max, "v_max", "distance/s")
    a = positive_array(a_max, "a_max", "distance/s^2")
    j = positive_array(j_max, "j_max", "distance/s^3")
    return segment_times(D, v, a, j)


def jerk_limited_trajectory(
    t: Any, distance: Any, v_max: Any, a_max: Any, j_max: Any
) -> ProfileSample:
    """Sample the jerk-limited rest-to-rest motion along a line (one dimension).

    Vectorized: ``t`` and the parameters broadcast, so ``t`` of shape ``(N, K)`` and parameters of
    shape ``(N, 1)`` evaluate ``N`` moves at ``K`` times each. For ``t > T`` the motion holds
    ``distance`` with zero velocity, acceleration and jerk.

    Parameters
    ----------
    t : float or array_like
        Times (s), ``>= 0``, not NaN.
    distance : float or array_like
        ``D >= 0`` (m or rad).
    v_max, a_max, j_max : float or array_like
        Limits (> 0).

    Returns
    -------
    ProfileSample
        ``time`` and the position (0 to ``D``), velocity, acceleration, jerk arrays of the
        broadcast shape.

    Raises
    ------
    InvalidParameterError
        As :func:`jerk_limited_times`, or if ``t`` is NaN or negative.
    """
    tt = times(t)
    jt = jerk_limited_times(distance, v_max, a_max, j_max)
    D = np.asarray(distance, dtype=np.float64)
    pc = segment_pieces(D, jt, np.asarray(j_max, dtype=np.float64))
    if pc.breaks.ndim == 1:  # scalar parameters: use the fast 1-D path
        T = float(jt.duration)
        Dmax = float(D)
    else:
        T, Dmax = pc.anchor[..., -1], pc.c0[..., -1]
    inside = tt <= T
    p, v, a, jk = pieces_eval(np.minimum(tt, T), pc, Dmax)
    p = np.where(inside, p, Dmax)
    v, a, jk = (np.where(inside, x, 0.0) for x in (v, a, jk))
    return ProfileSample(float(tt) if tt.ndim == 0 else tt, p, v, a, jk)
