"""Step-response metrics: overshoot, peak, settling and rise times, steady-state error.

Conventions as in :mod:`mecanum_adrc.metrics`; an axis is *held* when ``|goal - start| <= atol``,
and relative metrics of a held axis are normalised by ``scale`` (:func:`held_axis_scale`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validate import fraction, non_negative, positive, timed_signal
from .._validate import per_axis as _per_axis
from ..exceptions import InvalidParameterError
from ..labels import AXES
from ._docs import documented

FloatArray = NDArray[np.float64]
PerAxis = Any  # float for a 1-D signal, FloatArray of shape (m,) for a 2-D one

#: Displacement ``|goal - start|`` (m or rad) at or below which an axis counts as held.
HELD_ATOL: float = 1e-9


def _axis_label(j: int, m: int) -> str:
    return f"axis {j} ({AXES[j]})" if m == 3 else f"axis {j}"


def _out(r: FloatArray, one_d: bool) -> PerAxis:
    return float(r[0]) if one_d else r


def _move(
    start: ArrayLike, goal: ArrayLike, m: int, atol: float
) -> tuple[FloatArray, FloatArray, FloatArray, NDArray[np.bool_]]:
    s = _per_axis(start, "start", m)
    g = _per_axis(goal, "goal", m)
    atol = non_negative(atol, "atol")
    disp = g - s
    return s, g, disp, np.abs(disp) > atol


def _normaliser(
    disp: FloatArray, moving: NDArray[np.bool_], scale: ArrayLike | None, func: str
) -> FloatArray:
    """``|goal - start|`` for moving axes, ``scale`` for held axes (required there)."""
    m = disp.size
    den = np.abs(disp)
    held = ~moving
    if not held.any():
        return den
    labels = ", ".join(_axis_label(int(j), m) for j in np.flatnonzero(held))
    if scale is None:
        raise InvalidParameterError(
            f"{func}: {labels} has zero displacement (|goal - start| <= atol), so there is no "
            "natural denominator; pass scale= (m or rad per axis, e.g. from held_axis_scale())"
        )
    sc = _per_axis(scale, "scale", m, finite=False)
    used = sc[held]
    if not np.all(np.isfinite(used) & (used > 0)):
        raise InvalidParameterError(
            f"scale must be finite and > 0 for the held axes ({labels}), got {sc.tolist()}"
        )
    den[held] = used
    return den


# --------------------------------------------------------------------------------------------------
# step-response metrics
# --------------------------------------------------------------------------------------------------


def held_axis_scale(start: ArrayLike, goal: ArrayLike, lever_arm: float) -> FloatArray:
    """Normalising scale for the held axes of a planar move ``(x, y, theta)``.

    With ``D = hypot(x_goal - x_start, y_goal - y_start)`` the translational displacement (m) and
    ``d`` the lever arm (m), returns ``[L, L, L / d]`` with ``L = max(D, d |theta_goal -
    theta_start|)``. For the paper's diagonal move (theta held) this is ``[D, D, D / d]``: a held
    x or y axis is compared with the translation, and theta with the rotation ``D / d`` (rad) that
    moves a wheel as far as the translation moves the robot. For a pure rotation it gives
    ``[d |dtheta|, d |dtheta|, |dtheta|]``. Entries for moving axes are ignored by the metrics.

    Parameters
    ----------
    start, goal : array_like, shape (3,)
        Initial and final pose ``(x, y, theta)`` in (m, m, rad).
    lever_arm : float
        ``d = d1 + d2`` in m (0.340 m for the paper's robot), > 0.

    Returns
    -------
    ndarray, shape (3,)
        ``(L, L, L / d)`` in (m, m, rad).

    Raises
    ------
    InvalidParameterError
        If ``lever_arm`` is not finite and positive, or the move has no displacement at all.

    Examples
    --------
    >>> held_axis_scale([0.0, 0.0, 0.0], [-0.3, 0.4, 0.0], 0.34).round(4).tolist()
    [0.5, 0.5, 1.4706]
    """
    d = positive(lever_arm, "lever_arm", "m")
    s = _per_axis(start, "start")
    g = _per_axis(goal, "goal")
    disp = g - s
    length = max(float(np.hypot(disp[0], disp[1])), d * abs(float(disp[2])))
    if length == 0.0:
        raise InvalidParameterError(
            "held_axis_scale: start and goal are equal, the move has no size"
        )
    return np.array([length, length, length / d])


@documented
def overshoot(
    t: ArrayLike,
    y: ArrayLike,
    start: ArrayLike,
    goal: ArrayLike,
    *,
    scale: ArrayLike | None = None,
    atol: float = HELD_ATOL,
) -> PerAxis:
    """Maximum overshoot ``Mp`` in percent, per axis.

    Moving axis (``|goal - start| > atol``)::

        Mp = 100 * max(0, max_k (y_k - goal) * sign(goal - start)) / |goal - start|

    i.e. only excursions *beyond* the goal in the direction of motion count (a negative move
    overshoots below its goal). Held axis (``|goal - start| <= atol``, e.g. theta kept at 0 in the
    paper's diagonal move) has no natural denominator; any excursion counts, relative to a given
    ``scale``::

        Mp = 100 * max_k |y_k - goal| / scale

    The experiment passes the move's translational displacement ``D`` (m) for a held x or y axis and
    ``D / d`` (rad) for theta, ``d = d1 + d2`` the lever arm: the rotation that moves a wheel as far
    as the translation moves the robot (:func:`held_axis_scale` computes it).

    The maximum is taken over the samples; for a smooth peak the sampled value underestimates the
    true one by at most ``|y''(t_p)| dt^2 / 8`` (relative to the denominator).

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing (checked, otherwise unused).
    y : array_like, shape (N,) or (N, m)
        Actual response per axis (m or rad).
    {start_goal}
    scale : float or array_like, shape (m,), optional
        Denominator for held axes (m or rad), finite and > 0 there; entries for moving axes are
        ignored (may be NaN). Required when an axis is held.
    atol : float, optional
        Displacement (m or rad) at or below which an axis counts as held. Default :data:`HELD_ATOL`.

    Returns
    -------
    {result}
        ``Mp`` in %, >= 0.

    Raises
    ------
    InvalidParameterError
        If an axis is held and ``scale`` is missing or not positive there (a held axis never
        silently returns NaN), or if an input is not finite.
    ShapeError
        If shapes do not match.

    Examples
    --------
    >>> t = [0.0, 1.0, 2.0, 3.0]
    >>> round(overshoot(t, [0.0, 1.1, 0.98, 1.0], 0.0, 1.0), 9)  # 10 % past a unit step
    10.0
    >>> overshoot(t, [0.0, -0.02, 0.01, 0.0], 0.0, 0.0, scale=0.5)  # held axis, 0.02 / 0.5
    4.0
    """
    tt, Y, one = timed_signal(t, y, "y", min_len=1)
    _, g, disp, moving = _move(start, goal, Y.shape[1], atol)
    den = _normaliser(disp, moving, scale, "overshoot")
    dev = Y - g
    excursion = np.where(moving, dev * np.sign(disp), np.abs(dev))
    mp = 100.0 * np.maximum(np.max(excursion, axis=0), 0.0) / den
    return _out(mp, one)


@documented
def peak_time(
    t: ArrayLike, y: ArrayLike, start: ArrayLike, goal: ArrayLike, *, atol: float = HELD_ATOL
) -> PerAxis:
    """Time of the peak excursion, per axis, in s from ``t[0]``.

    For a moving axis, the first sample where ``(y - goal) * sign(goal - start)`` is largest (the
    overshoot peak; for a response that never overshoots, its closest approach, usually the last
    sample). For a held axis, the first sample where ``|y - goal|`` is largest. Sample-based: the
    result is within one sample step of the true peak time (analytically ``pi / wd`` for an
    underdamped second-order step).

    Parameters
    ----------
    {t}
    {y}
    {start_goal}
    {atol}

    Returns
    -------
    {result}
        Peak time in s, measured from ``t[0]``.

    Examples
    --------
    >>> peak_time([0.0, 0.5, 1.0, 1.5], [0.0, 1.2, 1.05, 1.0], 0.0, 1.0)
    0.5
    """
    tt, Y, one = timed_signal(t, y, "y", min_len=1)
    _, g, disp, moving = _move(start, goal, Y.shape[1], atol)
    dev = Y - g
    excursion = np.where(moving, dev * np.sign(disp), np.abs(dev))
    return _out(tt[np.argmax(excursion, axis=0)] - tt[0], one)


@documented
def settling_time(
    t: ArrayLike,
    y: ArrayLike,
    start: ArrayLike,
    goal: ArrayLike,
    band: float = 0.02,
    *,
    scale: ArrayLike | None = None,
    atol: float = HELD_ATOL,
) -> PerAxis:
    """Settling time: the last time the response is outside the band around the goal, per axis.

    The band is ``|y - goal| <= band * |goal - start|`` for a moving axis (2 % of the displacement
    by default) and ``|y - goal| <= band * scale`` for a held axis (``scale`` as in
    :func:`overshoot`). The result is the instant the response last enters the band, linearly
    interpolated between the last sample outside and the next one (error ``O(dt^2)``), in s from
    ``t[0]``. It is ``0.0`` if the response is inside the band at every sample, and NaN if it is
    still outside at the last sample (not settled within the record). Excursions between samples
    are not seen.

    Parameters
    ----------
    {t}
    {y}
    {start_goal}
    band : float, optional
        Half-width of the band as a fraction of the displacement (or of ``scale``),
        ``0 < band < 1``.
    scale : float or array_like, shape (m,), optional
        Band reference for held axes (m or rad); required when an axis is held.
    {atol}

    Returns
    -------
    {result}
        Settling time in s from ``t[0]`` (NaN: not settled).

    Raises
    ------
    InvalidParameterError
        If ``band`` is not in (0, 1), or an axis is held and ``scale`` is missing.

    Examples
    --------
    >>> settling_time([0.0, 1.0, 2.0, 3.0], [0.0, 1.5, 1.0, 1.0], 0.0, 1.0, band=0.25)
    1.5
    """
    tt, Y, one = timed_signal(t, y, "y")
    band = fraction(band, "band")
    _, g, disp, moving = _move(start, goal, Y.shape[1], atol)
    width = band * _normaliser(disp, moving, scale, "settling_time")
    dev = Y - g
    out = np.empty(Y.shape[1])
    for j in range(Y.shape[1]):
        outside = np.flatnonzero(np.abs(dev[:, j]) > width[j])
        if outside.size == 0:
            out[j] = 0.0
            continue
        i = int(outside[-1])
        if i == tt.size - 1:
            out[j] = np.nan
            continue
        e0, e1 = dev[i, j], dev[i + 1, j]
        level = width[j] * np.sign(e0)
        frac = (e0 - level) / (e0 - e1)
        out[j] = tt[i] + frac * (tt[i + 1] - tt[i]) - tt[0]
    return _out(out, one)


def _first_crossing(t: FloatArray, f: FloatArray, level: float) -> float:
    """First time ``f`` reaches ``level`` from below, linearly interpolated; NaN if never."""
    hit = np.flatnonzero(f >= level)
    if hit.size == 0:
        return float("nan")
    i = int(hit[0])
    if i == 0:
        return float(t[0])
    f0, f1 = f[i - 1], f[i]
    return float(t[i - 1] + (level - f0) / (f1 - f0) * (t[i] - t[i - 1]))


@documented
def rise_time(
    t: ArrayLike,
    y: ArrayLike,
    start: ArrayLike,
    goal: ArrayLike,
    low: float = 0.1,
    high: float = 0.9,
    *,
    atol: float = HELD_ATOL,
) -> PerAxis:
    """Rise time from ``low`` to ``high`` of the displacement (10-90 % by default), per axis.

    With the normalised response ``s = (y - start) / (goal - start)`` (which increases for negative
    moves too), the rise time is ``t_high - t_low``, where ``t_level`` is the first time ``s``
    reaches ``level``, linearly interpolated between the two samples around the crossing
    (error ``O(dt^2)``). NaN for a held axis (undefined) or when ``high`` is never reached.

    Parameters
    ----------
    {t}
    {y}
    {start_goal}
    low, high : float, optional
        Fractions of the displacement, ``0 < low < high < 1``.
    {atol}

    Returns
    -------
    {result}
        Rise time in s.

    Examples
    --------
    >>> rise_time([0.0, 1.0, 2.0], [0.0, 0.5, 1.0], 0.0, 1.0)  # a ramp: 0.1 -> 0.9 in 1.6 s
    1.6
    """
    tt, Y, one = timed_signal(t, y, "y")
    low = fraction(low, "low")
    high = fraction(high, "high")
    if not low < high:
        raise InvalidParameterError(f"low must be < high, got low={low!r}, high={high!r}")
    s, _, disp, moving = _move(start, goal, Y.shape[1], atol)
    out = np.full(Y.shape[1], np.nan)
    for j in np.flatnonzero(moving):
        f = (Y[:, j] - s[j]) / disp[j]
        out[j] = _first_crossing(tt, f, high) - _first_crossing(tt, f, low)
    return _out(out, one)


@documented
def steady_state_error(
    t: ArrayLike, y: ArrayLike, goal: ArrayLike, *, window: float | None = None
) -> PerAxis:
    """Steady-state error: mean of ``y - goal`` over the final ``window`` seconds, per axis.

    The mean is over the samples with ``t >= t[-1] - window`` (a plain sample mean; the last sample
    is always included). The sign is kept: actual minus goal, so for a positive move a negative
    value means the response stopped short. Averaging over a window rather than taking the last
    sample suppresses sensor noise and a residual limit cycle (e.g. the sliding-mode chattering of
    the observer).

    Parameters
    ----------
    {t}
    {y}
    goal : float or array_like, shape (m,)
        Final set point per axis (m or rad).
    window : float, optional
        Length of the final window in s, ``0 < window <= t[-1] - t[0]``. Default: the last 10 % of
        the record, ``0.1 * (t[-1] - t[0])``.

    Returns
    -------
    {result}
        Mean final error (m or rad).

    Examples
    --------
    >>> steady_state_error([0.0, 1.0, 2.0, 3.0], [0.0, 0.5, 0.75, 1.0], 1.0, window=1.0)
    -0.125
    """
    tt, Y, one = timed_signal(t, y, "y")
    g = _per_axis(goal, "goal", Y.shape[1])
    duration = tt[-1] - tt[0]
    w = 0.1 * duration if window is None else positive(window, "window", "s")
    if w > duration:
        raise InvalidParameterError(
            f"window = {window!r} s is longer than the record (t[-1] - t[0] = {duration!r} s)"
        )
    sel = tt >= tt[-1] - w
    return _out(np.mean(Y[sel] - g, axis=0), one)
