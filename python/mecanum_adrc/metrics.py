"""Performance metrics of a motion: overshoot, tracking errors, timing, effort and jerk.

Pure NumPy; works on simulation results or on any sampled arrays (hardware logs, analytic signals).

Conventions shared by every function (see also ``docs/metrics.md``):

* ``t`` is the sample time in s, shape ``(N,)``, finite and strictly increasing (not necessarily
  uniform). Times returned (peak, settling) are measured from ``t[0]``, the start of the record,
  which is taken to be the start of the move.
* Signals (``y``, ``q``, ``ref``, ``e``, ``tau``, ``qdot``) have shape ``(N,)`` for one axis or
  ``(N, m)`` for ``m`` axes, one column per axis; the package's axes are ``(x, y, theta)`` in
  (m, m, rad), forces ``(F_x, F_y, tau_theta)`` in (N, N, N m).
* Results are per axis: a ``float`` for a 1-D signal, an array of shape ``(m,)`` for a 2-D one.
* ``start`` and ``goal`` are the initial and final set points of the move: a scalar (same for every
  axis) or one value per axis.
* Errors are *actual minus reference*: ``e = y - ref`` (the sign convention of the controller's
  ``e1 = y - x_d``).
* An axis *moves* when ``|goal - start| > atol`` (default :data:`HELD_ATOL`); otherwise it is *held*
  (theta in the paper's diagonal move). Relative metrics of a held axis are normalised by a
  user-supplied ``scale``, see :func:`overshoot` and :func:`held_axis_scale`.

Integrals use the trapezoidal rule on the given samples. Invalid input raises
:class:`~mecanum_adrc.exceptions.ShapeError` (shapes),
:class:`~mecanum_adrc.exceptions.InvalidParameterError` (NaN/inf values, non-increasing ``t``,
out-of-range options, missing ``scale`` for a held axis) or
:class:`~mecanum_adrc.exceptions.InvalidTypeError` (non-numeric input); messages name the argument.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .exceptions import InvalidParameterError, InvalidTypeError, ShapeError

__all__ = [
    "HELD_ATOL",
    "SUMMARY_KEYS",
    "SUMMARY_UNITS",
    "control_energy",
    "held_axis_scale",
    "iae",
    "ise",
    "itae",
    "jerk",
    "max_abs_error",
    "mechanical_work",
    "overshoot",
    "peak_abs",
    "peak_jerk",
    "peak_time",
    "rise_time",
    "rmse",
    "settling_time",
    "steady_state_error",
    "summary",
]

FloatArray = NDArray[np.float64]
PerAxis = Any  # float for a 1-D signal, FloatArray of shape (m,) for a 2-D one

#: Displacement ``|goal - start|`` (m or rad) at or below which an axis counts as held.
HELD_ATOL: float = 1e-9

#: Keys of the dictionary returned by :func:`summary`, in table order.
SUMMARY_KEYS: tuple[str, ...] = (
    "overshoot_pct",
    "peak_time",
    "rise_time",
    "settling_time",
    "steady_state_error",
    "rmse",
    "max_abs_error",
    "iae",
    "ise",
    "itae",
    "peak_jerk",
    "peak_abs_tau",
    "control_energy",
    "mechanical_work",
)

#: Unit of each :func:`summary` entry for the package's axes ``(x, y, theta)``.
SUMMARY_UNITS: dict[str, tuple[str, str, str]] = {
    "overshoot_pct": ("%", "%", "%"),
    "peak_time": ("s", "s", "s"),
    "rise_time": ("s", "s", "s"),
    "settling_time": ("s", "s", "s"),
    "steady_state_error": ("m", "m", "rad"),
    "rmse": ("m", "m", "rad"),
    "max_abs_error": ("m", "m", "rad"),
    "iae": ("m s", "m s", "rad s"),
    "ise": ("m^2 s", "m^2 s", "rad^2 s"),
    "itae": ("m s^2", "m s^2", "rad s^2"),
    "peak_jerk": ("m/s^3", "m/s^3", "rad/s^3"),
    "peak_abs_tau": ("N", "N", "N m"),
    "control_energy": ("N^2 s", "N^2 s", "N^2 m^2 s"),
    "mechanical_work": ("J", "J", "J"),
}

_AXIS_NAMES = ("x", "y", "theta")


# --------------------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------------------


def _as_float(x: ArrayLike, name: str) -> FloatArray:
    """The shared type check: convert to a float64 array of real numbers.

    Ints and NumPy integer/float scalars and arrays are accepted. ``None``, strings (also
    numeric ones such as ``"1.0"``), bytes, bools (Python, NumPy, or arrays of them), complex
    numbers, dicts and other objects raise :class:`InvalidTypeError`; ragged nested sequences
    raise :class:`ShapeError`. Messages name ``name``.
    """
    if isinstance(x, (bool, np.bool_)) or x is None or isinstance(x, (str, bytes, dict)):
        raise InvalidTypeError(f"{name} must be numeric, got {type(x).__name__} {x!r}")
    if isinstance(x, int):  # also ints beyond the int64 range
        try:
            return np.array(float(x))
        except OverflowError:
            raise InvalidParameterError(f"{name} must be finite, got {x!r}") from None
    try:
        a = np.asarray(x)
    except ValueError as exc:  # ragged nested sequences
        raise ShapeError(f"{name} is not a rectangular array: {exc}") from None
    except TypeError as exc:  # a failing __array__
        raise InvalidTypeError(f"{name} must be numeric: {exc}") from None
    if a.dtype.kind not in "iuf":
        kind = "bools, not numbers" if a.dtype.kind == "b" else f"dtype {a.dtype}"
        raise InvalidTypeError(f"{name} must contain real numbers, got {kind}")
    return a.astype(np.float64, copy=False)


def _real(v: Any, name: str) -> float:
    """A real scalar as a Python float (type checked by :func:`_as_float`, value not)."""
    a = _as_float(v, name)
    if a.ndim != 0:
        raise InvalidTypeError(f"{name} must be a real number, got an array of shape {a.shape}")
    return float(a)


def _check_finite(a: FloatArray, name: str) -> None:
    bad = ~np.isfinite(a)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        where = idx[0] if len(idx) == 1 else idx
        raise InvalidParameterError(
            f"{name} contains NaN or infinite values (first at index {where})"
        )


def _axis_label(j: int, m: int) -> str:
    return f"axis {j} ({_AXIS_NAMES[j]})" if m == 3 else f"axis {j}"


def _time(t: ArrayLike, min_len: int = 2) -> FloatArray:
    tt = _as_float(t, "t")
    if tt.ndim != 1:
        raise ShapeError(f"t must be 1-D of shape (N,), got shape {tt.shape}")
    if tt.size < min_len:
        raise ShapeError(f"t needs at least {min_len} samples, got {tt.size}")
    _check_finite(tt, "t")
    steps = np.diff(tt)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0])
        raise InvalidParameterError(
            f"t must be strictly increasing; t[{i + 1}] = {tt[i + 1]!r} <= t[{i}] = {tt[i]!r}"
        )
    return tt


def _signal(
    y: ArrayLike, name: str, n: int | None = None, min_len: int = 1
) -> tuple[FloatArray, bool]:
    """Return ``(Y, one_d)`` with ``Y`` of shape (N, m); check the length against ``n``."""
    a = _as_float(y, name)
    if a.ndim == 1:
        one_d = True
        a = a[:, None]
    elif a.ndim == 2:
        one_d = False
        if a.shape[1] < 1:
            raise ShapeError(f"{name} must have at least one column, got shape {a.shape}")
    else:
        raise ShapeError(f"{name} must have shape (N,) or (N, m), got shape {a.shape}")
    if n is not None and a.shape[0] != n:
        raise ShapeError(f"{name} has {a.shape[0]} samples but t has {n}")
    if a.shape[0] < min_len:
        raise ShapeError(f"{name} needs at least {min_len} samples, got {a.shape[0]}")
    _check_finite(a, name)
    return a, one_d


def _same_shape(
    a: FloatArray, b: FloatArray, name_a: str, name_b: str, one_a: bool, one_b: bool
) -> None:
    if a.shape != b.shape or one_a != one_b:
        sa = (a.shape[0],) if one_a else a.shape
        sb = (b.shape[0],) if one_b else b.shape
        raise ShapeError(f"{name_b} has shape {sb} but {name_a} has shape {sa}; they must match")


def _per_axis(v: ArrayLike, m: int, name: str, *, finite: bool = True) -> FloatArray:
    """Broadcast a scalar or a length-``m`` vector to shape (m,)."""
    a = _as_float(v, name)
    if a.ndim == 0:
        a = np.full(m, float(a))
    elif a.shape != (m,):
        raise ShapeError(f"{name} must be a scalar or have shape ({m},), got shape {a.shape}")
    if finite:
        _check_finite(a, name)
    return a


def _positive(v: float, name: str, *, allow_zero: bool = False) -> float:
    x = _real(v, name)
    if not np.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise InvalidParameterError(f"{name} must be finite and {bound}, got {v!r}")
    return x


def _out(r: FloatArray, one_d: bool) -> PerAxis:
    return float(r[0]) if one_d else r


def _trapz(t: FloatArray, f: FloatArray) -> FloatArray:
    """Trapezoidal integral over ``t`` of each column of ``f`` (N, m) -> (m,)."""
    dt = np.diff(t)[:, None]
    return np.sum(0.5 * (f[1:] + f[:-1]) * dt, axis=0)


def _move(
    start: ArrayLike, goal: ArrayLike, m: int, atol: float
) -> tuple[FloatArray, FloatArray, FloatArray, NDArray[np.bool_]]:
    s = _per_axis(start, m, "start")
    g = _per_axis(goal, m, "goal")
    atol = _positive(atol, "atol", allow_zero=True)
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
    sc = _per_axis(scale, m, "scale", finite=False)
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
    d = _positive(lever_arm, "lever_arm")
    s = _per_axis(start, 3, "start")
    g = _per_axis(goal, 3, "goal")
    disp = g - s
    length = max(float(np.hypot(disp[0], disp[1])), d * abs(float(disp[2])))
    if length == 0.0:
        raise InvalidParameterError(
            "held_axis_scale: start and goal are equal, the move has no size"
        )
    return np.array([length, length, length / d])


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
    start, goal : float or array_like, shape (m,)
        Initial and final set point per axis (m or rad).
    scale : float or array_like, shape (m,), optional
        Denominator for held axes (m or rad), finite and > 0 there; entries for moving axes are
        ignored (may be NaN). Required when an axis is held.
    atol : float, optional
        Displacement (m or rad) at or below which an axis counts as held. Default :data:`HELD_ATOL`.

    Returns
    -------
    float or ndarray, shape (m,)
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
    tt = _time(t, min_len=1)
    Y, one = _signal(y, "y", tt.size)
    _, g, disp, moving = _move(start, goal, Y.shape[1], atol)
    den = _normaliser(disp, moving, scale, "overshoot")
    dev = Y - g
    excursion = np.where(moving, dev * np.sign(disp), np.abs(dev))
    mp = 100.0 * np.maximum(np.max(excursion, axis=0), 0.0) / den
    return _out(mp, one)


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
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    y : array_like, shape (N,) or (N, m)
        Actual response (m or rad).
    start, goal : float or array_like, shape (m,)
        Initial and final set point per axis (m or rad).
    atol : float, optional
        Held-axis threshold (m or rad), see :func:`overshoot`.

    Returns
    -------
    float or ndarray, shape (m,)
        Peak time in s, measured from ``t[0]``.

    Examples
    --------
    >>> peak_time([0.0, 0.5, 1.0, 1.5], [0.0, 1.2, 1.05, 1.0], 0.0, 1.0)
    0.5
    """
    tt = _time(t, min_len=1)
    Y, one = _signal(y, "y", tt.size)
    _, g, disp, moving = _move(start, goal, Y.shape[1], atol)
    dev = Y - g
    excursion = np.where(moving, dev * np.sign(disp), np.abs(dev))
    return _out(tt[np.argmax(excursion, axis=0)] - tt[0], one)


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
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    y : array_like, shape (N,) or (N, m)
        Actual response (m or rad).
    start, goal : float or array_like, shape (m,)
        Initial and final set point per axis (m or rad).
    band : float, optional
        Half-width of the band as a fraction of the displacement (or of ``scale``),
        ``0 < band < 1``.
    scale : float or array_like, shape (m,), optional
        Band reference for held axes (m or rad); required when an axis is held.
    atol : float, optional
        Held-axis threshold (m or rad), see :func:`overshoot`.

    Returns
    -------
    float or ndarray, shape (m,)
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
    tt = _time(t)
    Y, one = _signal(y, "y", tt.size)
    band = _fraction(band, "band")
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


def _fraction(v: float, name: str) -> float:
    x = _real(v, name)
    if not (np.isfinite(x) and 0.0 < x < 1.0):
        raise InvalidParameterError(f"{name} must be in the open interval (0, 1), got {v!r}")
    return x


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
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    y : array_like, shape (N,) or (N, m)
        Actual response (m or rad).
    start, goal : float or array_like, shape (m,)
        Initial and final set point per axis (m or rad).
    low, high : float, optional
        Fractions of the displacement, ``0 < low < high < 1``.
    atol : float, optional
        Held-axis threshold (m or rad), see :func:`overshoot`.

    Returns
    -------
    float or ndarray, shape (m,)
        Rise time in s.

    Examples
    --------
    >>> rise_time([0.0, 1.0, 2.0], [0.0, 0.5, 1.0], 0.0, 1.0)  # a ramp: 0.1 -> 0.9 in 1.6 s
    1.6
    """
    tt = _time(t)
    Y, one = _signal(y, "y", tt.size)
    low = _fraction(low, "low")
    high = _fraction(high, "high")
    if not low < high:
        raise InvalidParameterError(f"low must be < high, got low={low!r}, high={high!r}")
    s, _, disp, moving = _move(start, goal, Y.shape[1], atol)
    out = np.full(Y.shape[1], np.nan)
    for j in np.flatnonzero(moving):
        f = (Y[:, j] - s[j]) / disp[j]
        out[j] = _first_crossing(tt, f, high) - _first_crossing(tt, f, low)
    return _out(out, one)


# --------------------------------------------------------------------------------------------------
# error metrics
# --------------------------------------------------------------------------------------------------


def rmse(y: ArrayLike, ref: ArrayLike, *, t: ArrayLike | None = None) -> PerAxis:
    """Root-mean-square tracking error, per axis, in the axis unit (m or rad).

    Without ``t`` it is the sample RMSE ``sqrt(mean_k (y_k - ref_k)^2)`` (the usual definition, as
    in the paper's Table 3; appropriate for uniform sampling). With ``t`` it is the time-weighted
    RMS ``sqrt(int (y - ref)^2 dt / (t[-1] - t[0]))`` (trapezoidal), for non-uniform sampling.

    Parameters
    ----------
    y : array_like, shape (N,) or (N, m)
        Actual response (m or rad).
    ref : array_like, same shape as ``y``
        Reference (m or rad).
    t : array_like, shape (N,), optional
        Sample times in s, strictly increasing; selects the time-weighted form.

    Returns
    -------
    float or ndarray, shape (m,)
        RMSE (m or rad), >= 0.

    Examples
    --------
    >>> rmse([1.0, -1.0, 1.0, -1.0], [0.0, 0.0, 0.0, 0.0])
    1.0
    """
    Y, one_y = _signal(y, "y")
    R, one_r = _signal(ref, "ref")
    _same_shape(Y, R, "y", "ref", one_y, one_r)
    e2 = (Y - R) ** 2
    if t is None:
        return _out(np.sqrt(np.mean(e2, axis=0)), one_y)
    tt = _time(t)
    if tt.size != Y.shape[0]:
        raise ShapeError(f"y has {Y.shape[0]} samples but t has {tt.size}")
    return _out(np.sqrt(_trapz(tt, e2) / (tt[-1] - tt[0])), one_y)


def max_abs_error(y: ArrayLike, ref: ArrayLike) -> PerAxis:
    """Largest absolute tracking error ``max_k |y_k - ref_k|``, per axis (m or rad).

    Parameters
    ----------
    y : array_like, shape (N,) or (N, m)
        Actual response (m or rad).
    ref : array_like, same shape as ``y``
        Reference (m or rad).

    Returns
    -------
    float or ndarray, shape (m,)
        Maximum absolute error (m or rad).

    Examples
    --------
    >>> max_abs_error([0.0, 0.2, -0.5], [0.0, 0.0, 0.0])
    0.5
    """
    Y, one_y = _signal(y, "y")
    R, one_r = _signal(ref, "ref")
    _same_shape(Y, R, "y", "ref", one_y, one_r)
    return _out(np.max(np.abs(Y - R), axis=0), one_y)


def _time_and_error(t: ArrayLike, e: ArrayLike) -> tuple[FloatArray, FloatArray, bool]:
    tt = _time(t)
    E, one = _signal(e, "e", tt.size)
    return tt, E, one


def iae(t: ArrayLike, e: ArrayLike) -> PerAxis:
    """Integral of the absolute error ``int |e| dt`` (trapezoidal), per axis.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    e : array_like, shape (N,) or (N, m)
        Error ``y - ref`` (m or rad).

    Returns
    -------
    float or ndarray, shape (m,)
        IAE in m s or rad s.

    Examples
    --------
    >>> iae([0.0, 1.0, 2.0], [1.0, -1.0, -1.0])
    2.0
    """
    tt, E, one = _time_and_error(t, e)
    return _out(_trapz(tt, np.abs(E)), one)


def ise(t: ArrayLike, e: ArrayLike) -> PerAxis:
    """Integral of the squared error ``int e^2 dt`` (trapezoidal), per axis.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    e : array_like, shape (N,) or (N, m)
        Error ``y - ref`` (m or rad).

    Returns
    -------
    float or ndarray, shape (m,)
        ISE in m^2 s or rad^2 s.

    Examples
    --------
    >>> ise([0.0, 1.0, 2.0], [2.0, 2.0, 2.0])
    8.0
    """
    tt, E, one = _time_and_error(t, e)
    return _out(_trapz(tt, E**2), one)


def itae(t: ArrayLike, e: ArrayLike) -> PerAxis:
    """Integral of time-weighted absolute error ``int (t - t[0]) |e| dt`` (trapezoidal), per axis.

    The weight is the time since the start of the record, ``t - t[0]``, so the result does not
    depend on the clock's origin.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    e : array_like, shape (N,) or (N, m)
        Error ``y - ref`` (m or rad).

    Returns
    -------
    float or ndarray, shape (m,)
        ITAE in m s^2 or rad s^2.

    Examples
    --------
    >>> itae([10.0, 11.0, 12.0], [1.0, 1.0, 1.0])  # int_0^2 t dt
    2.0
    """
    tt, E, one = _time_and_error(t, e)
    return _out(_trapz(tt, (tt - tt[0])[:, None] * np.abs(E)), one)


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
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    y : array_like, shape (N,) or (N, m)
        Actual response (m or rad).
    goal : float or array_like, shape (m,)
        Final set point per axis (m or rad).
    window : float, optional
        Length of the final window in s, ``0 < window <= t[-1] - t[0]``. Default: the last 10 % of
        the record, ``0.1 * (t[-1] - t[0])``.

    Returns
    -------
    float or ndarray, shape (m,)
        Mean final error (m or rad).

    Examples
    --------
    >>> steady_state_error([0.0, 1.0, 2.0, 3.0], [0.0, 0.5, 0.75, 1.0], 1.0, window=1.0)
    -0.125
    """
    tt = _time(t)
    Y, one = _signal(y, "y", tt.size)
    g = _per_axis(goal, Y.shape[1], "goal")
    duration = tt[-1] - tt[0]
    w = 0.1 * duration if window is None else _positive(window, "window")
    if w > duration:
        raise InvalidParameterError(
            f"window = {window!r} s is longer than the record (t[-1] - t[0] = {duration!r} s)"
        )
    sel = tt >= tt[-1] - w
    return _out(np.mean(Y[sel] - g, axis=0), one)


# --------------------------------------------------------------------------------------------------
# effort and smoothness
# --------------------------------------------------------------------------------------------------


def peak_abs(tau: ArrayLike) -> PerAxis:
    """Peak absolute value ``max_k |tau_k|``, per axis.

    Parameters
    ----------
    tau : array_like, shape (N,) or (N, m)
        Generalized force (N for x, y; N m for theta), or any signal.

    Returns
    -------
    float or ndarray, shape (m,)
        Peak ``|tau|`` in the unit of ``tau``.

    Examples
    --------
    >>> peak_abs([[1.0, -3.0, 0.1], [-2.0, 1.0, 0.0]]).tolist()
    [2.0, 3.0, 0.1]
    """
    T, one = _signal(tau, "tau")
    return _out(np.max(np.abs(T), axis=0), one)


def control_energy(t: ArrayLike, tau: ArrayLike) -> PerAxis:
    """Control effort ``int tau^2 dt`` (trapezoidal), per axis.

    This is the quadratic effort of optimal control, not a physical energy: its unit is N^2 s for a
    force (x, y) and (N m)^2 s for the torque (theta). For the mechanical work the actuators do, see
    :func:`mechanical_work` (needs the velocity).

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    tau : array_like, shape (N,) or (N, m)
        Generalized force (N, N, N m).

    Returns
    -------
    float or ndarray, shape (m,)
        Effort in N^2 s (x, y) or N^2 m^2 s (theta).

    Examples
    --------
    >>> control_energy([0.0, 1.0, 2.0], [3.0, 3.0, 3.0])  # 3 N for 2 s
    18.0
    """
    tt = _time(t)
    T, one = _signal(tau, "tau", tt.size)
    return _out(_trapz(tt, T**2), one)


def mechanical_work(
    t: ArrayLike, tau: ArrayLike, qdot: ArrayLike, *, per_axis: bool = True
) -> PerAxis:
    """Absolute mechanical work of the generalized force, in J.

    ``per_axis=True``: ``int |tau_i qdot_i| dt`` for each axis ``i`` (work done and work absorbed
    both count). ``per_axis=False``: ``int |tau . qdot| dt``, the absolute net power of all axes
    integrated (a float). Trapezoidal rule.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing.
    tau : array_like, shape (N,) or (N, m)
        Generalized force (N, N, N m).
    qdot : array_like, same shape as ``tau``
        Velocity (m/s, m/s, rad/s), in the same frame as ``tau``.
    per_axis : bool, optional
        Per-axis absolute work (default) or absolute total power.

    Returns
    -------
    float or ndarray, shape (m,)
        Work in J (N m = N m/s s; N m rad/s s = J).

    Examples
    --------
    >>> mechanical_work([0.0, 1.0, 2.0], [2.0, 2.0, 2.0], [0.5, 0.5, 0.5])  # 2 N at 0.5 m/s, 2 s
    2.0
    """
    tt = _time(t)
    T, one_t = _signal(tau, "tau", tt.size)
    V, one_v = _signal(qdot, "qdot", tt.size)
    _same_shape(T, V, "tau", "qdot", one_t, one_v)
    if not isinstance(per_axis, (bool, np.bool_)):
        raise InvalidTypeError(f"per_axis must be a bool, got {type(per_axis).__name__}")
    if per_axis:
        return _out(_trapz(tt, np.abs(T * V)), one_t)
    return float(_trapz(tt, np.abs(np.sum(T * V, axis=1))[:, None])[0])


def _third_derivative(t: FloatArray, Q: FloatArray) -> FloatArray:
    """``6 * q[t_k, ..., t_{k+3}]`` (third divided difference), shape (N - 3, m)."""
    d = Q
    for order in (1, 2, 3):
        d = (d[1:] - d[:-1]) / (t[order:] - t[:-order])[:, None]
    return 6.0 * d


def jerk(t: ArrayLike, q: ArrayLike) -> tuple[FloatArray, PerAxis]:
    """Finite-difference jerk (third derivative) of the actual motion, without smoothing.

    Each value is ``6 q[t_k, t_{k+1}, t_{k+2}, t_{k+3}]``, the third divided difference over four
    consecutive samples; on a uniform grid it is ``(q_{k+3} - 3 q_{k+2} + 3 q_{k+1} - q_k) / dt^3``.
    It is exact for a cubic and equals ``q'''`` at some point of the four-sample window otherwise.
    No filtering is applied, so the result is very sensitive to the sample step:

    * white noise of standard deviation ``sigma`` on ``q`` gives jerk noise of standard deviation
      ``sqrt(20) sigma / dt^3`` (uniform grid): filter or fit noisy data before calling;
    * a jump ``da`` in acceleration (infinite jerk, e.g. at the ends of the cubic "S-curve" or the
      corners of a trapezoid) at the fraction ``u`` of a uniform step appears as a peak of
      ``(1/2 + u (1 - u)) |da| / dt`` (between ``|da| / (2 dt)`` and ``3 |da| / (4 dt)``), which
      grows without bound as ``dt`` shrinks. Compare profiles at the same ``dt``; a peak that
      scales as ``1/dt`` is the finite-difference signature of a jerk impulse.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing, N >= 4.
    q : array_like, shape (N,) or (N, m)
        Position (m or rad).

    Returns
    -------
    t_mid : ndarray, shape (N - 3,)
        Centre of each four-sample window, ``mean(t_k .. t_{k+3})``, in s.
    jerk : ndarray, shape (N - 3,) or (N - 3, m)
        Jerk in m/s^3 or rad/s^3.

    Examples
    --------
    >>> tm, j = jerk([0.0, 1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 8.0, 27.0, 64.0])  # t^3
    >>> j.tolist()
    [6.0, 6.0]
    """
    tt = _time(t, min_len=4)
    Q, one = _signal(q, "q", tt.size)
    j = _third_derivative(tt, Q)
    t_mid = (tt[:-3] + tt[1:-2] + tt[2:-1] + tt[3:]) / 4.0
    return t_mid, (j[:, 0] if one else j)


def peak_jerk(t: ArrayLike, q: ArrayLike) -> PerAxis:
    """Peak absolute finite-difference jerk of the actual motion, per axis.

    ``max_k |6 q[t_k, ..., t_{k+3}]|``; see :func:`jerk` for the difference scheme, the absence of
    smoothing and the sensitivity to ``dt`` and noise.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing, N >= 4.
    q : array_like, shape (N,) or (N, m)
        Position (m or rad).

    Returns
    -------
    float or ndarray, shape (m,)
        Peak ``|jerk|`` in m/s^3 or rad/s^3.

    Examples
    --------
    >>> peak_jerk([0.0, 0.5, 1.0, 1.5], [0.0, 0.125, 1.0, 3.375])  # t^3
    6.0
    """
    tt = _time(t, min_len=4)
    Q, one = _signal(q, "q", tt.size)
    return _out(np.max(np.abs(_third_derivative(tt, Q)), axis=0), one)


# --------------------------------------------------------------------------------------------------
# summary
# --------------------------------------------------------------------------------------------------


def summary(
    t: ArrayLike,
    q: ArrayLike,
    ref: ArrayLike,
    start: ArrayLike,
    goal: ArrayLike,
    *,
    tau: ArrayLike | None = None,
    qdot: ArrayLike | None = None,
    scale: ArrayLike | None = None,
    band: float = 0.02,
    window: float | None = None,
    atol: float = HELD_ATOL,
) -> dict[str, FloatArray]:
    """Every metric of this module, per axis, for tables and JSON.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s, strictly increasing, N >= 4.
    q : array_like, shape (N,) or (N, m)
        Actual motion (m, m, rad).
    ref : array_like, same shape as ``q``
        Reference (m, m, rad); the tracking error is ``e = q - ref``.
    start, goal : float or array_like, shape (m,)
        Initial and final set point per axis (m or rad).
    tau : array_like, same shape as ``q``, optional
        Generalized force (N, N, N m).
    qdot : array_like, same shape as ``q``, optional
        Velocity (m/s, m/s, rad/s), for ``"mechanical_work"`` (needs ``tau`` too).
    scale : float or array_like, shape (m,), optional
        Normaliser of held axes (m or rad) for overshoot and settling, see :func:`overshoot` and
        :func:`held_axis_scale`. Required when an axis is held.
    band : float, optional
        Settling band, fraction of the displacement (default 0.02).
    window : float, optional
        Steady-state window in s (default: last 10 % of the record).
    atol : float, optional
        Held-axis threshold (m or rad).

    Returns
    -------
    dict of str to ndarray, shape (m,)
        Always the keys :data:`SUMMARY_KEYS`, each an array of shape ``(m,)`` (``(1,)`` for 1-D
        input); NaN marks a value that is undefined or whose input was not given:

        ========================  =================================  ========================
        key                       definition                         unit (x, y, theta)
        ========================  =================================  ========================
        ``overshoot_pct``         :func:`overshoot` of ``q``         %
        ``peak_time``             :func:`peak_time` of ``q``         s
        ``rise_time``             :func:`rise_time` 10-90 %          s (NaN if held)
        ``settling_time``         :func:`settling_time`, ``band``    s (NaN if not settled)
        ``steady_state_error``    :func:`steady_state_error`         m, m, rad
        ``rmse``                  :func:`rmse` of ``q - ref``        m, m, rad
        ``max_abs_error``         :func:`max_abs_error`              m, m, rad
        ``iae``                   :func:`iae` of ``q - ref``         m s, m s, rad s
        ``ise``                   :func:`ise` of ``q - ref``         m^2 s, m^2 s, rad^2 s
        ``itae``                  :func:`itae` of ``q - ref``        m s^2, m s^2, rad s^2
        ``peak_jerk``             :func:`peak_jerk` of ``q``         m/s^3, m/s^3, rad/s^3
        ``peak_abs_tau``          :func:`peak_abs` of ``tau``        N, N, N m
        ``control_energy``        :func:`control_energy`             N^2 s, N^2 s, N^2 m^2 s
        ``mechanical_work``       :func:`mechanical_work`            J
        ========================  =================================  ========================

        :data:`SUMMARY_UNITS` holds the units. For JSON use ``{k: v.tolist() for k, v in ...}``
        (NaN becomes ``NaN``, which :mod:`json` writes but strict JSON does not allow).

    Raises
    ------
    ShapeError, InvalidParameterError
        As the individual metrics; in particular a held axis without ``scale``.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 10.0, 1001)
    >>> q = np.column_stack([1.0 - np.exp(-t), np.zeros_like(t)])
    >>> s = summary(t, q, np.ones((t.size, 2)) * [1.0, 0.0], [0.0, 0.0], [1.0, 0.0], scale=1.0)
    >>> s["overshoot_pct"].tolist(), round(float(s["rise_time"][0]), 3)
    ([0.0, 0.0], 2.197)
    """
    tt = _time(t, min_len=4)
    Q, one_q = _signal(q, "q", tt.size)
    R, one_r = _signal(ref, "ref", tt.size)
    _same_shape(Q, R, "q", "ref", one_q, one_r)
    m = Q.shape[1]
    nan = np.full(m, np.nan)

    def arr(x: PerAxis) -> FloatArray:
        return np.atleast_1d(np.asarray(x, dtype=np.float64))

    E = Q - R
    out: dict[str, FloatArray] = {
        "overshoot_pct": arr(overshoot(tt, Q, start, goal, scale=scale, atol=atol)),
        "peak_time": arr(peak_time(tt, Q, start, goal, atol=atol)),
        "rise_time": arr(rise_time(tt, Q, start, goal, atol=atol)),
        "settling_time": arr(settling_time(tt, Q, start, goal, band, scale=scale, atol=atol)),
        "steady_state_error": arr(steady_state_error(tt, Q, goal, window=window)),
        "rmse": arr(rmse(Q, R)),
        "max_abs_error": arr(max_abs_error(Q, R)),
        "iae": arr(iae(tt, E)),
        "ise": arr(ise(tt, E)),
        "itae": arr(itae(tt, E)),
        "peak_jerk": arr(peak_jerk(tt, Q)),
        "peak_abs_tau": nan.copy(),
        "control_energy": nan.copy(),
        "mechanical_work": nan.copy(),
    }
    if tau is not None:
        T, one_t = _signal(tau, "tau", tt.size)
        _same_shape(Q, T, "q", "tau", one_q, one_t)
        out["peak_abs_tau"] = arr(peak_abs(T))
        out["control_energy"] = arr(control_energy(tt, T))
        if qdot is not None:
            V, one_v = _signal(qdot, "qdot", tt.size)
            _same_shape(Q, V, "q", "qdot", one_q, one_v)
            out["mechanical_work"] = arr(mechanical_work(tt, T, V))
    return out
