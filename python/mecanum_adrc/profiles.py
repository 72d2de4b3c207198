"""Reference generator: straight-line motion profiles for the (x, y, theta) pose.

A reference is a *path* plus a *time scaling* (Lynch and Park, *Modern Robotics*, ch. 9; the
paper's Definition 3.1). The path here is the straight segment from a start pose to a goal pose,

    x_d(t) = start + (goal - start) s(t),        s : [0, T] -> [0, 1],

so all three axes share one time scaling and the robot stays on the segment. The time scalings are

* :class:`StepScaling` -- ``s = 1`` for ``t >= 0`` (duration 0);
* :class:`TrapezoidalScaling` -- constant acceleration, cruise, constant deceleration (triangular
  when the cruise velocity cannot be reached);
* :class:`CubicScaling` -- ``3u^2 - 2u^3``, ``u = t/T`` (the paper's "S-curve", eqs. 10-11);
* :class:`QuinticScaling` -- ``10u^3 - 15u^4 + 6u^5``;
* :class:`JerkLimitedScaling` -- the seven-segment jerk-limited S-curve;
* :class:`CallableScaling` -- any user function, or subclass :class:`TimeScaling`.

End-of-motion policy (eq. 11): the formulas are evaluated on the closed interval ``0 <= t <= T``
(so at ``t = T`` the acceleration and jerk are the left limits of the last segment); for
``t > T`` the goal is held with zero velocity, acceleration and jerk. Negative or NaN times raise
:class:`~mecanum_adrc.exceptions.InvalidParameterError`; ``t = +inf`` is accepted and holds the
goal.

Units: positions m (x, y) and rad (theta); velocities m/s, rad/s; accelerations m/s^2, rad/s^2;
jerks m/s^3, rad/s^3; time s. The time scaling ``s`` is dimensionless, so its limits are in
1/s, 1/s^2, 1/s^3.

Everything is vectorized over the sample times: no Python loop runs per sample point.
"""

from __future__ import annotations

import abc
import inspect
import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from .exceptions import InvalidParameterError, InvalidTypeError, ShapeError

__all__ = [
    "ScalingSample",
    "ProfileSample",
    "TimeScaling",
    "StepScaling",
    "TrapezoidalScaling",
    "CubicScaling",
    "QuinticScaling",
    "JerkLimitedScaling",
    "CallableScaling",
    "JerkLimitedTimes",
    "jerk_limited_times",
    "jerk_limited_trajectory",
    "Profile",
    "step",
    "trapezoid",
    "cubic",
    "quintic",
    "jerk_limited",
    "from_scaling",
    "make",
    "grid",
    "PROFILES",
]

_AXES = "(x, y, theta)"


# --------------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------------


class ScalingSample(NamedTuple):
    """Values of a time scaling at the requested times.

    Attributes
    ----------
    s : numpy.ndarray
        Path parameter in [0, 1] (dimensionless), same shape as the times.
    ds : numpy.ndarray
        ``ds/dt`` (1/s).
    d2s : numpy.ndarray
        ``d^2 s/dt^2`` (1/s^2).
    d3s : numpy.ndarray
        ``d^3 s/dt^3`` (1/s^3).
    """

    s: np.ndarray
    ds: np.ndarray
    d2s: np.ndarray
    d3s: np.ndarray


class ProfileSample(NamedTuple):
    """A sampled reference.

    For a :class:`Profile`, ``position`` ... ``jerk`` have shape ``(N, 3)`` for an array of ``N``
    times (generally ``t.shape + (3,)``) and shape ``(3,)`` for a scalar time; the columns are
    ``(x, y, theta)``. For :func:`jerk_limited_trajectory` they are one-dimensional distances and
    have the broadcast shape of the inputs.

    Attributes
    ----------
    time : float or numpy.ndarray
        Sample times (s): a float for a scalar time, else the times as a float array.
    position : numpy.ndarray
        Desired pose (m, m, rad).
    velocity : numpy.ndarray
        Desired velocity (m/s, m/s, rad/s).
    acceleration : numpy.ndarray
        Desired acceleration (m/s^2, m/s^2, rad/s^2).
    jerk : numpy.ndarray
        Desired jerk (m/s^3, m/s^3, rad/s^3). Dirac impulses at acceleration jumps are not
        represented.
    """

    time: Any
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray


# --------------------------------------------------------------------------------------------
# Validation helpers
# --------------------------------------------------------------------------------------------


_REAL_SCALARS = (int, float, np.integer, np.floating)


def _as_real(value: Any, name: str, what: str, *, copy: bool = False) -> np.ndarray:
    """The shared type check: ``value`` as a float64 array of real numbers, any shape.

    Ints and NumPy integer or float scalars and arrays are accepted. Raises
    :class:`InvalidTypeError` naming ``name`` (``what`` says what was expected) for ``None``,
    strings (also numeric ones such as ``"1.0"``), bytes, bools (Python, NumPy, or arrays of
    them), complex numbers, dicts and other objects.
    """
    if isinstance(value, _REAL_SCALARS) and not isinstance(value, (bool, np.bool_)):
        try:  # fast path for scalars; float() also takes ints beyond the int64 range
            return np.array(float(value))
        except OverflowError:
            raise InvalidParameterError(f"{name} must be finite, got {value!r}") from None
    if value is None or isinstance(value, (str, bytes, bool, np.bool_, complex, dict)):
        raise InvalidTypeError(f"{name} must be {what}, got {type(value).__name__} {value!r}")
    try:
        arr = np.array(value, copy=copy) if copy else np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged nested sequences, failing __array__
        raise InvalidTypeError(f"{name} must be {what}, got {value!r} ({exc})") from None
    if arr.dtype.kind not in "iuf":
        raise InvalidTypeError(
            f"{name} must be {what}, got {type(value).__name__} of dtype {arr.dtype}"
            + (" (bools are not numbers here)" if arr.dtype.kind == "b" else "")
        )
    return arr.astype(np.float64, copy=False)


def _as_float(value: Any, name: str, what: str) -> float:
    """A real scalar as a Python float (type checked, value not)."""
    arr = _as_real(value, name, what)
    if arr.ndim != 0:
        raise InvalidTypeError(f"{name} must be {what}, got an array of shape {arr.shape}")
    return float(arr)


_TIMES = "a real number or an array of real numbers (s)"


def _as_times(t: Any, name: str = "t") -> np.ndarray:
    """Float array of times; raise unless every entry is >= 0 (``+inf`` allowed)."""
    arr = _as_real(t, name, _TIMES)
    if not np.all(arr >= 0.0):  # also False for NaN: one pass in the common case
        if np.isnan(arr).any():
            raise InvalidParameterError(f"{name} must not be NaN (expected times >= 0 s)")
        raise InvalidParameterError(f"{name} must be >= 0 s, got minimum {float(arr.min())!r}")
    return arr


def _as_times_ordered(t: Any, name: str = "t") -> tuple[np.ndarray, bool]:
    """:func:`_as_times`, and whether the times are 1-D and non-decreasing (a grid).

    For a grid one pass checks both: non-decreasing from ``t[0] >= 0`` leaves no negative or
    NaN entry (comparisons with NaN are false).
    """
    arr = _as_real(t, name, _TIMES)
    if arr.ndim == 1 and arr.size > 0 and arr[0] >= 0.0 and np.all(arr[1:] >= arr[:-1]):
        return arr, True
    return _as_times(arr, name), False


def _as_pose(value: Any, name: str) -> np.ndarray:
    arr = _as_real(value, name, f"3 real numbers {_AXES} in (m, m, rad)", copy=True)
    if arr.shape != (3,):
        raise ShapeError(f"{name} must have length 3 {_AXES}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidParameterError(
            f"{name} must be finite {_AXES} in (m, m, rad) (no NaN or inf), got {arr.tolist()}"
        )
    arr.setflags(write=False)
    return arr


def _as_positive(value: Any, name: str, unit: str) -> float:
    """A finite scalar > 0."""
    x = _as_float(value, name, f"a real number > 0 ({unit})")
    if not (math.isfinite(x) and x > 0.0):
        raise InvalidParameterError(f"{name} must be finite and > 0 ({unit}), got {value!r}")
    return x


def _as_nonneg(value: Any, name: str, unit: str) -> float:
    """A finite scalar >= 0."""
    x = _as_float(value, name, f"a real number >= 0 ({unit})")
    if not (math.isfinite(x) and x >= 0.0):
        raise InvalidParameterError(f"{name} must be finite and >= 0 ({unit}), got {value!r}")
    return x


def _as_positive_array(value: Any, name: str, unit: str) -> np.ndarray:
    arr = _as_real(value, name, f"real numbers > 0 ({unit})")
    if not np.all(np.isfinite(arr) & (arr > 0.0)):
        raise InvalidParameterError(f"{name} must be finite and > 0 ({unit}), got {value!r}")
    return arr


def _as_axis_limit(value: Any, name: str, unit: str) -> np.ndarray:
    """A per-axis limit: a scalar (same for all axes) or a 3-vector, finite and > 0."""
    arr = _as_real(value, name, f"a real number or 3 real numbers {_AXES} > 0 ({unit})")
    if arr.shape not in ((), (3,)):
        raise ShapeError(
            f"{name} must be a scalar or have length 3 {_AXES} ({unit}), got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr) & (arr > 0.0)):
        raise InvalidParameterError(
            f"{name} must be finite and > 0 on every axis ({unit}), got {arr.tolist()}"
        )
    return np.broadcast_to(arr, (3,))


def _scaling_limit(limit: np.ndarray, delta: np.ndarray) -> float:
    """Limit on the time scaling from per-axis limits: min over moving axes of limit/|delta|.

    An axis moving by ``delta_i`` along the line has ``|x_i^(k)| = |delta_i| |s^(k)|``, so
    ``|x_i^(k)| <= limit_i`` for every axis iff ``|s^(k)| <= min_i limit_i / |delta_i|``. Returns
    ``inf`` if that overflows (every moving axis moves by less than about 1e-300); the callers
    then use a step, the limit of such a move.
    """
    moving = delta != 0.0
    with np.errstate(over="ignore"):
        return float(np.min(limit[moving] / np.abs(delta[moving])))


_UNITS = {
    "v_max": "m/s, m/s, rad/s",
    "a_max": "m/s^2, m/s^2, rad/s^2",
    "j_max": "m/s^3, m/s^3, rad/s^3",
}


# --------------------------------------------------------------------------------------------
# Piecewise-cubic evaluation (trapezoid and jerk-limited scalings)
# --------------------------------------------------------------------------------------------


class _Pieces(NamedTuple):
    """A piecewise cubic in Taylor form about one anchor time per segment.

    Segment ``k`` covers ``breaks[k-1] <= t < breaks[k]`` (right-continuous; the last one also
    takes ``t = T``). On it, with ``tau = t - anchor[k]``,
    ``x = c0 + c1 tau + c2 tau^2/2 + c3 tau^3/6``. A segment of the first half is anchored at its
    start, one of the second half at its *end*: the end state of the motion (``x = D``, rest) is
    then exact, and the state near the end is computed without cancellation. All tables have a
    last axis of length n (n - 1 for ``breaks``) and broadcast over leading axes.
    """

    breaks: np.ndarray
    anchor: np.ndarray
    c0: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    c3: np.ndarray


def _taylor_into(t: np.ndarray, coef: tuple[np.ndarray, ...], top: Any, out: np.ndarray) -> None:
    """Evaluate the cubic Taylor form with per-sample coefficients, in place, into ``out``.

    ``coef = (anchor, c0, c1, c2, c3)``, one entry per sample (shaped like ``out[0]``), or
    ``(anchor, c0, c1, c2)`` if ``c3`` is zero everywhere (a piecewise quadratic). With
    ``tau = t - anchor``, ``out[0..3]`` receive ``x = c0 + c1 tau + c2 tau^2/2 + c3 tau^3/6``
    clipped to ``[0, top]`` and its three derivatives, in Horner form:
    ``x3 = c3``, ``x2 = c2 + tau c3``, ``x1 = c1 + tau (c2 + tau c3/2)``,
    ``x0 = c0 + tau (c1 + tau (c2/2 + tau c3/6))``. The coefficient arrays are overwritten.
    """
    anchor, c0, c1, c2 = coef[:4]
    tau = np.subtract(t, anchor, out=anchor)
    if len(coef) == 4:  # c3 = 0
        out[3] = 0.0
        out[2] = c2
        np.multiply(tau, c2, out=out[1])
        np.add(out[1], c1, out=out[1])  # x1 = c1 + tau c2
        w = np.multiply(c2, 0.5, out=c2)  # c2/2
    else:
        c3 = coef[4]
        w = np.multiply(tau, c3)
        np.add(c2, w, out=out[2])  # x2 = c2 + tau c3
        np.multiply(w, 0.5, out=w)
        np.add(w, c2, out=w)
        np.multiply(w, tau, out=w)
        np.add(w, c1, out=out[1])  # x1 = c1 + tau (c2 + tau c3/2)
        np.divide(c3, 6.0, out=w)
        np.multiply(w, tau, out=w)
        np.multiply(c2, 0.5, out=c2)
        np.add(w, c2, out=w)  # c2/2 + tau c3/6
        out[3] = c3
    np.multiply(w, tau, out=w)
    np.add(w, c1, out=w)
    np.multiply(w, tau, out=w)
    np.add(w, c0, out=w)  # x0 = c0 + tau (c1 + tau w)
    np.minimum(w, top, out=w)
    np.maximum(w, 0.0, out=out[0])


def _pieces_coef(t: np.ndarray, pc: _Pieces, ordered: bool) -> tuple[np.ndarray, ...]:
    """Per-sample ``(anchor, c0, c1, c2, c3)`` of 1-D tables: each sample's segment entries
    (``c3`` left out if it is zero everywhere; see :func:`_taylor_into`).

    Segment ``k`` of a sample is the number of breakpoints ``<= t``. For ``ordered`` (1-D,
    non-decreasing) times the samples of a segment form a run, segment ``k`` starting at the
    first sample ``>= breaks[k-1]``: the entries are repeated by run length. Otherwise they are
    gathered by the segment index. Either way one pass per table.
    """
    tables = pc[1:] if pc.c3.any() else pc[1:5]  # without c3 if it is zero (quadratic)
    if ordered:
        starts = [0, *np.searchsorted(t, pc.breaks, side="left").tolist(), t.size]
        runs = [b - a for a, b in zip(starts[:-1], starts[1:], strict=True)]
        return tuple(np.repeat(c, runs) for c in tables)
    k = np.searchsorted(pc.breaks, t.ravel(), side="right")
    return tuple(np.take(c, k).reshape(t.shape) for c in tables)


def _pieces_into(t: np.ndarray, pc: _Pieces, out: np.ndarray, ordered: bool) -> None:
    """A scaling (value clipped to ``[0, 1]``) from 1-D tables, into ``out`` (4, ...)."""
    _taylor_into(t, _pieces_coef(t, pc, ordered), 1.0, out)


def _pieces_eval(t: np.ndarray, pc: _Pieces, top: Any) -> tuple[Any, Any, Any, Any]:
    """Value and three derivatives at ``t`` (inside ``[0, T]``); the value is clipped to
    ``[0, top]``. Vectorized over samples and over batched tables (leading axes of the tables
    broadcast against ``t``)."""
    if pc.breaks.ndim == 1:  # flat, so that the rows are arrays also for a scalar t
        flat = t.reshape(-1)
        out = np.empty((4, flat.size))
        _taylor_into(flat, _pieces_coef(flat, pc, False), top, out)
        out = out.reshape((4,) + t.shape)
    else:  # batched tables: gather along the last axis, broadcasting the leading ones
        shape = np.broadcast_shapes(t.shape, pc.breaks.shape[:-1])
        k = np.zeros(shape, dtype=np.intp)
        for i in range(pc.breaks.shape[-1]):
            k += t >= pc.breaks[..., i]
        lead = (1,) * (k.ndim - (pc.anchor.ndim - 1))
        kk = k[..., None]
        coef = tuple(
            np.take_along_axis(c.reshape(lead + c.shape), kk, axis=-1)[..., 0] for c in pc[1:]
        )
        out = np.empty((4,) + shape)
        _taylor_into(t, coef, top, out)
    return out[0, ...], out[1, ...], out[2, ...], out[3, ...]


# --------------------------------------------------------------------------------------------
# Time scalings
# --------------------------------------------------------------------------------------------


class TimeScaling(abc.ABC):
    """Base class of time scalings ``s : [0, T] -> [0, 1]``, ``s(0) = 0``, ``s(T) = 1``.

    To write a custom scaling, subclass it and implement :attr:`duration` and :meth:`evaluate`;
    calling the instance (``scaling(t)``) validates ``t`` and applies the end-of-motion policy
    (for ``t > T``: ``s = 1``, derivatives 0). Wrap it in a pose reference with
    :func:`from_scaling`. For a plain function, :class:`CallableScaling` does the same.

    Examples
    --------
    >>> import numpy as np
    >>> class Sine(TimeScaling):
    ...     '''Cycloid-like scaling s = u - sin(2 pi u) / (2 pi), u = t / T.'''
    ...     def __init__(self, T):
    ...         self._T = float(T)
    ...     @property
    ...     def duration(self):
    ...         return self._T
    ...     def evaluate(self, t):
    ...         T, w = self._T, 2 * np.pi / self._T
    ...         return (t / T - np.sin(w * t) / (2 * np.pi), (1 - np.cos(w * t)) / T,
    ...                 w * np.sin(w * t) / T, w * w * np.cos(w * t) / T)
    >>> float(Sine(2.0)(1.0).s)
    0.5
    """

    #: True if :meth:`_sample` gives ``0 <= s <= 1``, so ``s = 1`` exactly where the goal is held.
    _unit_s = False

    @property
    @abc.abstractmethod
    def duration(self) -> float:
        """Duration ``T`` of the motion (s)."""

    @abc.abstractmethod
    def evaluate(self, t: np.ndarray) -> tuple[Any, Any, Any, Any]:
        """Raw formulas on the motion interval.

        Parameters
        ----------
        t : numpy.ndarray
            Float array of times with ``0 <= t <= duration`` (s), already validated.

        Returns
        -------
        tuple
            ``(s, ds, d2s, d3s)`` (dimensionless, 1/s, 1/s^2, 1/s^3), arrays broadcastable to
            ``t.shape``.
        """

    def __call__(self, t: Any) -> ScalingSample:
        """Evaluate the scaling at ``t`` (s) with the end-of-motion policy.

        Parameters
        ----------
        t : float or array_like
            Times (s), ``t >= 0``, not NaN.

        Returns
        -------
        ScalingSample
            ``s, ds, d2s, d3s`` with the shape of ``t``.

        Raises
        ------
        InvalidParameterError
            If ``t`` is NaN or negative.
        """
        return self._sample(_as_times(t))

    def _sample(self, t: np.ndarray) -> ScalingSample:
        T = self.duration
        inside = t <= T
        values = self.evaluate(np.minimum(t, T))
        s, ds, d2s, d3s = (
            np.broadcast_to(np.asarray(v, dtype=np.float64), t.shape) for v in values
        )
        if not inside.all():
            s = np.where(inside, s, 1.0)
            ds = np.where(inside, ds, 0.0)
            d2s = np.where(inside, d2s, 0.0)
            d3s = np.where(inside, d3s, 0.0)
        return ScalingSample(s, ds, d2s, d3s)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(duration={self.duration!r})"


class _ClosedForm(TimeScaling):
    """Base of the built-in scalings: the formulas are written in place into one block.

    Subclasses implement :meth:`_evaluate_into`. For sorted 1-D times (a grid) the formulas are
    evaluated on the motion ``t <= T`` only and the held tail is filled; otherwise at
    ``min(t, T)``, then the held samples are overwritten. ``s`` is in ``[0, 1]``, and exactly 1
    where the goal is held (the pose reference relies on it).
    """

    _unit_s = True

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "evaluate" in vars(cls) and "_evaluate_into" not in vars(cls):
            cls._unit_s = False  # a user subclass overriding evaluate: the generic path

    @abc.abstractmethod
    def _evaluate_into(self, t: np.ndarray, out: np.ndarray, ordered: bool) -> None:
        """Write ``s, ds, d2s, d3s`` (1, 1/s, 1/s^2, 1/s^3) at ``t`` into ``out[0..3]``.

        ``t`` is a float array with ``0 <= t <= duration`` (s), ``out`` has shape
        ``(4,) + t.shape``; ``ordered`` tells that ``t`` is 1-D and non-decreasing.
        """

    def _evaluate(self, t: Any) -> tuple[Any, Any, Any, Any]:
        tt = np.asarray(t, dtype=np.float64)
        out = np.empty((4,) + tt.shape)
        self._evaluate_into(tt.reshape(-1), out.reshape(4, -1), False)  # rows are arrays
        return out[0, ...], out[1, ...], out[2, ...], out[3, ...]

    def _rows(self, t: np.ndarray, ordered: bool) -> np.ndarray:
        """``s, ds, d2s, d3s`` at validated times ``t`` with the end-of-motion policy, as the
        rows of one array of shape ``(4,) + t.shape``; ``ordered``: ``t`` is 1-D and
        non-decreasing."""
        T = self.duration
        out = np.empty((4,) + t.shape)
        if ordered:  # the motion t[:n] <= T, then the goal held
            n = int(np.searchsorted(t, T, side="right"))
            self._evaluate_into(t[:n], out[:, :n], True)
            out[0, n:] = 1.0
            out[1:, n:] = 0.0
        else:  # any shape and order (a scalar as one sample: rows must be arrays)
            self._evaluate_into(np.minimum(t, T).reshape(-1), out.reshape(4, -1), False)
            after = t > T
            if after.any():
                np.copyto(out[0, ...], 1.0, where=after)
                np.copyto(out[1:], 0.0, where=after)
        return out

    def _sample(self, t: np.ndarray) -> ScalingSample:
        if not self._unit_s:
            return super()._sample(t)
        rows = self._rows(t, t.ndim == 1 and bool(np.all(t[1:] >= t[:-1])))
        return ScalingSample(rows[0, ...], rows[1, ...], rows[2, ...], rows[3, ...])


class StepScaling(_ClosedForm):
    """Step: ``s(t) = 1`` for every ``t >= 0``; duration 0 s.

    The derivatives are returned as zero. The true derivatives of a step are Dirac impulses at
    ``t = 0`` (velocity), and their derivatives; they are **not represented**.
    """

    @property
    def duration(self) -> float:
        """0.0 (s)."""
        return 0.0

    def evaluate(self, t: np.ndarray) -> tuple[Any, Any, Any, Any]:
        """``(1, 0, 0, 0)`` for every ``t``."""
        return self._evaluate(t)

    def _evaluate_into(self, t: np.ndarray, out: np.ndarray, ordered: bool) -> None:
        out[0] = 1.0
        out[1:] = 0.0

    def __repr__(self) -> str:
        return "StepScaling()"


class TrapezoidalScaling(_ClosedForm):
    """Trapezoidal velocity: accelerate at ``a``, cruise at ``v``, decelerate at ``a``.

    With ``T_a = v / a`` and ``T`` the duration (unit distance, ``s`` goes 0 to 1):

    * ``0 <= t < T_a``: ``s = a t^2 / 2``, ``ds = a t``, ``d2s = a``;
    * ``T_a <= t <= T - T_a``: ``s = v (t - T_a / 2)``, ``ds = v``, ``d2s = 0``;
    * ``T - T_a < t <= T``: ``s = 1 - a (T - t)^2 / 2``, ``ds = a (T - t)``, ``d2s = -a``.

    The jerk is returned as zero; the Dirac impulses at the four acceleration jumps (three in the
    triangular case) are not represented.

    The constructor takes *limits* and gives the minimum-time profile: if ``v_max^2 / a_max <= 1``
    the cruise velocity is reached and ``T = 1 / v_max + v_max / a_max``; otherwise the profile
    is triangular with peak ``sqrt(a_max)`` and ``T = 2 / sqrt(a_max)``. For a prescribed
    duration use :meth:`from_duration`.

    Parameters
    ----------
    v_max : float
        Velocity limit of the scaling (1/s), > 0.
    a_max : float
        Acceleration limit of the scaling (1/s^2), > 0.

    Raises
    ------
    InvalidParameterError
        If a limit is not finite and > 0.

    Examples
    --------
    >>> sc = TrapezoidalScaling(0.5, 1.0)      # T = 1/0.5 + 0.5/1
    >>> sc.duration
    2.5
    >>> TrapezoidalScaling(4.0, 1.0).duration  # triangular: T = 2 / sqrt(1)
    2.0
    """

    def __init__(self, v_max: float, a_max: float) -> None:
        v = _as_positive(v_max, "v_max", "1/s")
        a = _as_positive(a_max, "a_max", "1/s^2")
        if v * v <= a:  # v^2 / (2a) per ramp, two ramps fit in the unit distance
            ta = v / a
            tv = max(1.0 / v - ta, 0.0)
        else:  # triangular: never reaches v; peak sqrt(a) at T/2 = 1/sqrt(a)
            v = math.sqrt(a)
            ta = 1.0 / v
            tv = 0.0
        self._set(v, a, ta, tv)

    def _set(self, v: float, a: float, ta: float, tv: float) -> None:
        self._v, self._a, self._ta, self._tv = v, a, ta, tv
        T = self._T = 2.0 * ta + tv
        # ramp up (anchored at 0), cruise (anchored at ta), ramp down (anchored at T)
        self._pieces = _Pieces(
            np.array([ta, ta + tv]),
            np.array([0.0, ta, T]),
            np.array([0.0, 0.5 * v * ta, 1.0]),
            np.array([0.0, v, 0.0]),
            np.array([a, 0.0, -a]),
            np.zeros(3),
        )

    @classmethod
    def from_duration(
        cls,
        duration: float,
        *,
        a_max: float | None = None,
        accel_fraction: float | None = None,
        v_max: float | None = None,
    ) -> TrapezoidalScaling:
        """Trapezoid of a given duration (Lynch and Park, sec. 9.2.2.2).

        Give exactly one of ``a_max``, ``accel_fraction``, ``v_max``:

        * ``a_max``: ramps at ``a``; cruise ``v = (a T - sqrt(a^2 T^2 - 4 a)) / 2``. Needs
          ``T >= 2 / sqrt(a)`` (equality: triangular).
        * ``accel_fraction`` ``f`` in (0, 1/2]: ``T_a = f T``, ``v = 1 / (T - T_a)``,
          ``a = v / T_a`` (``f = 1/2``: triangular).
        * ``v_max``: cruises at ``v``; ``T_a = T - 1/v``, ``a = v / T_a``. Needs ``1 < v T <= 2``.

        Parameters
        ----------
        duration : float
            ``T`` (s), > 0.
        a_max : float, optional
            Acceleration of the ramps (1/s^2).
        accel_fraction : float, optional
            Fraction of ``T`` spent accelerating (also the fraction spent decelerating).
        v_max : float, optional
            Cruise velocity (1/s).

        Returns
        -------
        TrapezoidalScaling

        Raises
        ------
        InvalidParameterError
            If not exactly one option is given, a value is not finite and > 0, or the
            combination is infeasible (the message gives the bound).

        Examples
        --------
        >>> TrapezoidalScaling.from_duration(3.0, accel_fraction=1/3).duration
        3.0
        """
        T = _as_positive(duration, "duration", "s")
        given = [
            k
            for k, x in (("a_max", a_max), ("accel_fraction", accel_fraction), ("v_max", v_max))
            if x is not None
        ]
        if len(given) != 1:
            raise InvalidParameterError(
                "with a duration give exactly one of a_max, accel_fraction, v_max; got "
                f"{given or 'none'}"
            )
        self = cls.__new__(cls)
        if a_max is not None:
            a = _as_positive(a_max, "a_max", "1/s^2")
            disc = a * a * T * T - 4.0 * a
            if disc < 0.0:
                if a * T * T < 4.0 * (1.0 - 1e-12):
                    raise InvalidParameterError(
                        f"duration must be >= 2/sqrt(a_max) = {2.0 / math.sqrt(a)!r} s for "
                        f"a_max = {a!r} 1/s^2, got {T!r} s"
                    )
                disc = 0.0
            # smaller root of v^2 - a T v + a = 0, in the cancellation-free form
            v = 2.0 * a / (a * T + math.sqrt(disc))
            ta = min(v / a, 0.5 * T)
            self._set(v, a, ta, max(T - 2.0 * ta, 0.0))
        elif accel_fraction is not None:
            f = _as_positive(accel_fraction, "accel_fraction", "dimensionless")
            if f > 0.5:
                raise InvalidParameterError(f"accel_fraction must be in (0, 0.5], got {f!r}")
            ta = f * T
            v = 1.0 / (T - ta)
            self._set(v, v / ta, ta, max(T - 2.0 * ta, 0.0))
        else:
            v = _as_positive(v_max, "v_max", "1/s")
            if not (1.0 < v * T <= 2.0):
                raise InvalidParameterError(
                    f"v_max must satisfy 1/duration < v_max <= 2/duration, i.e. in "
                    f"({1.0 / T!r}, {2.0 / T!r}] 1/s for duration {T!r} s, got {v!r}"
                )
            ta = T - 1.0 / v
            self._set(v, v / ta, ta, max(T - 2.0 * ta, 0.0))
        return self

    @property
    def duration(self) -> float:
        """Duration ``T`` (s)."""
        return self._T

    @property
    def peak_velocity(self) -> float:
        """Cruise (or triangular peak) velocity of ``s`` (1/s)."""
        return self._v

    @property
    def acceleration(self) -> float:
        """Magnitude of the ramp acceleration of ``s`` (1/s^2)."""
        return self._a

    @property
    def accel_time(self) -> float:
        """Duration of one ramp ``T_a`` (s)."""
        return self._ta

    def evaluate(self, t: np.ndarray) -> tuple[Any, Any, Any, Any]:
        """Piecewise formulas above; the ramp down is expanded about ``T`` (exact end state)."""
        return self._evaluate(t)

    def _evaluate_into(self, t: np.ndarray, out: np.ndarray, ordered: bool) -> None:
        _pieces_into(t, self._pieces, out, ordered)

    def __repr__(self) -> str:
        return (
            f"TrapezoidalScaling(duration={self._T!r}, peak_velocity={self._v!r}, "
            f"acceleration={self._a!r})"
        )


class CubicScaling(_ClosedForm):
    """Cubic polynomial ``s = 3u^2 - 2u^3``, ``u = t/T`` (the paper's "S-curve", eq. 10).

    ``ds = 6u(1-u)/T``, ``d2s = (6 - 12u)/T^2``, ``d3s = -12/T^3``. The velocity is zero at both
    ends, the acceleration is not: ``d2s(0) = 6/T^2`` and ``d2s(T) = -6/T^2``. The reference
    therefore still has two acceleration jumps (at ``t = 0`` and ``t = T``, where the jerk is a
    Dirac impulse, not represented); it does not eliminate jerk. Peak ``|ds| = 1.5/T``.

    Parameters
    ----------
    duration : float
        ``T`` (s), > 0.

    Examples
    --------
    >>> sc = CubicScaling(2.0)
    >>> float(sc(0.0).d2s), float(sc(2.0).d2s)   # 6/T^2, -6/T^2
    (1.5, -1.5)
    """

    def __init__(self, duration: float) -> None:
        self._T = _as_positive(duration, "duration", "s")

    @property
    def duration(self) -> float:
        """Duration ``T`` (s)."""
        return self._T

    def evaluate(self, t: np.ndarray) -> tuple[Any, Any, Any, Any]:
        """The cubic and its derivatives."""
        return self._evaluate(t)

    def _evaluate_into(self, t: np.ndarray, out: np.ndarray, ordered: bool) -> None:
        # in place, scratch in the rows not yet written: u in out[3], then the formulas
        T = self._T
        s, ds, d2s, u = out
        np.divide(t, T, out=u)
        np.multiply(u, -2.0, out=ds)  # s = u^2 (3 - 2u)
        np.add(ds, 3.0, out=ds)
        np.multiply(u, u, out=s)
        np.multiply(s, ds, out=s)
        np.minimum(s, 1.0, out=s)  # no rounding above 1 (the goal is exactly s = 1)
        np.subtract(1.0, u, out=d2s)  # ds = 6u (1 - u) / T
        np.multiply(u, 6.0 / T, out=ds)
        np.multiply(ds, d2s, out=ds)
        np.multiply(u, -12.0 / (T * T), out=d2s)  # d2s = (6 - 12u) / T^2
        np.add(d2s, 6.0 / (T * T), out=d2s)
        u[...] = -12.0 / (T * T * T)


class QuinticScaling(_ClosedForm):
    """Quintic polynomial ``s = 10u^3 - 15u^4 + 6u^5``, ``u = t/T``.

    ``ds = 30u^2(1-u)^2/T``, ``d2s = 60u(1-u)(1-2u)/T^2``, ``d3s = 60(1 - 6u + 6u^2)/T^3``.
    Zero velocity and acceleration at both ends; peak ``|ds| = 1.875/T`` at ``u = 1/2``, peak
    ``|d2s| = 10/sqrt(3)/T^2 = 5.7735/T^2`` at ``u = (1 -+ 1/sqrt(3))/2``. The jerk is bounded but
    jumps from 0 to ``60/T^3`` at both ends.

    Parameters
    ----------
    duration : float
        ``T`` (s), > 0.
    """

    def __init__(self, duration: float) -> None:
        self._T = _as_positive(duration, "duration", "s")

    @property
    def duration(self) -> float:
        """Duration ``T`` (s)."""
        return self._T

    def evaluate(self, t: np.ndarray) -> tuple[Any, Any, Any, Any]:
        """The quintic and its derivatives."""
        return self._evaluate(t)

    def _evaluate_into(self, t: np.ndarray, out: np.ndarray, ordered: bool) -> None:
        # in place: u in out[3], w = u (1 - u) in out[2] until the last two rows are written
        T = self._T
        s, ds, uw, u = out
        np.divide(t, T, out=u)
        np.multiply(u, 6.0, out=s)  # s = u^3 (10 + u (6u - 15))
        np.subtract(s, 15.0, out=s)
        np.multiply(s, u, out=s)
        np.add(s, 10.0, out=s)
        np.multiply(u, u, out=uw)
        np.multiply(uw, u, out=uw)
        np.multiply(uw, s, out=s)
        np.minimum(s, 1.0, out=s)  # no rounding above 1 (the goal is exactly s = 1)
        np.subtract(1.0, u, out=uw)
        np.multiply(uw, u, out=uw)
        np.multiply(uw, uw, out=ds)  # ds = 30 (u (1 - u))^2 / T
        np.multiply(ds, 30.0 / T, out=ds)
        d3s = np.multiply(uw, -6.0)  # d3s = 60 (1 - 6 u (1 - u)) / T^3
        np.add(d3s, 1.0, out=d3s)
        np.multiply(d3s, 60.0 / (T * T * T), out=d3s)
        np.multiply(u, -2.0, out=u)  # d2s = 60 u (1 - u) (1 - 2u) / T^2
        np.add(u, 1.0, out=u)
        np.multiply(uw, u, out=uw)
        np.multiply(uw, 60.0 / (T * T), out=out[2])
        out[3] = d3s


# --------------------------------------------------------------------------------------------
# Seven-segment jerk-limited profile (rest to rest, symmetric)
# --------------------------------------------------------------------------------------------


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


def _jl_times(D: Any, v: Any, a: Any, j: Any) -> JerkLimitedTimes:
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


def _jl_pieces(D: Any, jt: JerkLimitedTimes, j: Any) -> _Pieces:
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

    return _Pieces(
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
    D = _as_real(distance, "distance", "a real number or an array of real numbers >= 0")
    if not np.all(np.isfinite(D) & (D >= 0.0)):
        raise InvalidParameterError(f"distance must be finite and >= 0, got {distance!r}")
    v = _as_positive_array(v_max, "v_max", "distance/s")
    a = _as_positive_array(a_max, "a_max", "distance/s^2")
    j = _as_positive_array(j_max, "j_max", "distance/s^3")
    return _jl_times(D, v, a, j)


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
    tt = _as_times(t)
    jt = jerk_limited_times(distance, v_max, a_max, j_max)
    D = np.asarray(distance, dtype=np.float64)
    pc = _jl_pieces(D, jt, np.asarray(j_max, dtype=np.float64))
    if pc.breaks.ndim == 1:  # scalar parameters: use the fast 1-D path
        T = float(jt.duration)
        Dmax = float(D)
    else:
        T, Dmax = pc.anchor[..., -1], pc.c0[..., -1]
    inside = tt <= T
    p, v, a, jk = _pieces_eval(np.minimum(tt, T), pc, Dmax)
    p = np.where(inside, p, Dmax)
    v, a, jk = (np.where(inside, x, 0.0) for x in (v, a, jk))
    return ProfileSample(float(tt) if tt.ndim == 0 else tt, p, v, a, jk)


class JerkLimitedScaling(_ClosedForm):
    """Seven-segment jerk-limited S-curve from 0 to 1, minimum time for the limits.

    Jerk ``+j, 0, -j`` (acceleration phase), cruise, ``-j, 0, +j`` (deceleration phase); the
    velocity, acceleration and jerk never exceed the limits. Degenerate cases (no
    constant-acceleration segment when ``a_max`` is not reached, no cruise when ``v_max`` is not
    reached, or both) are handled in closed form; see :func:`jerk_limited_times`.

    Parameters
    ----------
    v_max : float
        Velocity limit of ``s`` (1/s), > 0.
    a_max : float
        Acceleration limit of ``s`` (1/s^2), > 0.
    j_max : float
        Jerk limit of ``s`` (1/s^3), > 0.

    Examples
    --------
    >>> sc = JerkLimitedScaling(0.5, 1.0, 4.0)   # T = 1/0.5 + 0.5/1 + 1/4
    >>> sc.duration
    2.75
    """

    def __init__(self, v_max: float, a_max: float, j_max: float) -> None:
        self._v = _as_positive(v_max, "v_max", "1/s")
        self._a = _as_positive(a_max, "a_max", "1/s^2")
        self._j = _as_positive(j_max, "j_max", "1/s^3")
        self._times = JerkLimitedTimes(
            *(float(x) for x in _jl_times(1.0, self._v, self._a, self._j))
        )
        self._pieces = _jl_pieces(1.0, self._times, self._j)

    @property
    def duration(self) -> float:
        """Duration ``T`` (s)."""
        return self._times.duration

    @property
    def times(self) -> JerkLimitedTimes:
        """Segment times and peaks (floats; s, 1/s, 1/s^2)."""
        return self._times

    def evaluate(self, t: np.ndarray) -> tuple[Any, Any, Any, Any]:
        """Piecewise cubic formulas; the deceleration is the mirror image of the acceleration."""
        return self._evaluate(t)

    def _evaluate_into(self, t: np.ndarray, out: np.ndarray, ordered: bool) -> None:
        _pieces_into(t, self._pieces, out, ordered)

    def __repr__(self) -> str:
        return (
            f"JerkLimitedScaling(v_max={self._v!r}, a_max={self._a!r}, j_max={self._j!r}, "
            f"duration={self.duration!r})"
        )


class CallableScaling(TimeScaling):
    """A time scaling from a function of time.

    Parameters
    ----------
    func : callable
        ``func(t) -> (s, ds, d2s, d3s)`` for a float array ``t`` with ``0 <= t <= duration``
        (s), returning arrays (or scalars) broadcastable to ``t.shape``, in (1, 1/s, 1/s^2,
        1/s^3). It must satisfy ``s(0) = 0`` and ``s(duration) = 1``.
    duration : float
        ``T`` (s), > 0.

    Raises
    ------
    InvalidParameterError
        If ``duration`` is not finite and > 0, or ``|s(0)| > 1e-9`` or ``|s(T) - 1| > 1e-9``.
    InvalidTypeError
        If ``func`` is not callable.

    Examples
    --------
    >>> import numpy as np
    >>> lin = CallableScaling(lambda t: (t / 2.0, 0.5, 0.0, 0.0), 2.0)
    >>> float(lin(1.0).s), float(lin(5.0).ds)
    (0.5, 0.0)
    """

    def __init__(self, func: Callable[[np.ndarray], Any], duration: float) -> None:
        if not callable(func):
            raise InvalidTypeError(f"func must be callable t -> (s, ds, d2s, d3s), got {func!r}")
        self._func = func
        self._T = _as_positive(duration, "duration", "s")
        s0, s1 = np.broadcast_to(np.asarray(func(np.array([0.0, self._T]))[0], float), (2,))
        if not (abs(s0) <= 1e-9 and abs(s1 - 1.0) <= 1e-9):
            raise InvalidParameterError(
                f"func must give s(0) = 0 and s(duration) = 1, got s(0) = {s0!r}, "
                f"s({self._T!r}) = {s1!r}"
            )

    @property
    def duration(self) -> float:
        """Duration ``T`` (s)."""
        return self._T

    def evaluate(self, t: np.ndarray) -> tuple[Any, Any, Any, Any]:
        """``func(t)``."""
        return tuple(self._func(t))  # type: ignore[return-value]


# --------------------------------------------------------------------------------------------
# Pose references
# --------------------------------------------------------------------------------------------


class Profile:
    """Straight-line reference from ``start`` to ``goal`` on one time scaling.

    ``position(t) = start + (goal - start) s(t)``, velocity ``(goal - start) s'(t)`` and so on:
    the three axes are synchronized, so every sample lies on the segment from start to goal. A
    zero-length move (``start == goal``) has duration 0 and holds the start.

    Usually built by :func:`step`, :func:`trapezoid`, :func:`cubic`, :func:`quintic`,
    :func:`jerk_limited`, :func:`from_scaling` or :func:`make`.

    Parameters
    ----------
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad), finite.
    scaling : TimeScaling
        The time scaling.
    kind : str, optional
        A label (``"cubic"``, ...), default ``"custom"``.

    Raises
    ------
    ShapeError
        If a pose does not have length 3.
    InvalidParameterError
        If a pose has a NaN or infinite entry.
    """

    def __init__(self, start: Any, goal: Any, scaling: TimeScaling, *, kind: str = "custom"):
        self._start = _as_pose(start, "start")
        self._goal = _as_pose(goal, "goal")
        if not isinstance(scaling, TimeScaling):
            raise InvalidTypeError(f"scaling must be a TimeScaling, got {type(scaling).__name__}")
        delta = self._goal - self._start
        delta.setflags(write=False)
        self._delta = delta
        # axes on which start + 1 * delta is not bit for bit the goal (rounding, or -0.0)
        end = self._start + delta
        differs = (end != self._goal) | (np.signbit(end) != np.signbit(self._goal))
        self._inexact = np.flatnonzero(differs).tolist()
        self._scaling = scaling if np.any(delta != 0.0) else StepScaling()
        self._kind = str(kind)

    @property
    def start(self) -> np.ndarray:
        """Start pose (m, m, rad), read-only, shape (3,)."""
        return self._start

    @property
    def goal(self) -> np.ndarray:
        """Goal pose (m, m, rad), read-only, shape (3,)."""
        return self._goal

    @property
    def delta(self) -> np.ndarray:
        """``goal - start`` (m, m, rad), read-only, shape (3,)."""
        return self._delta

    @property
    def duration(self) -> float:
        """Duration ``T`` of the motion (s); the goal is held for ``t > T``."""
        return self._scaling.duration

    @property
    def scaling(self) -> TimeScaling:
        """The time scaling (a :class:`StepScaling` for a zero-length move)."""
        return self._scaling

    @property
    def kind(self) -> str:
        """Label of the profile (``"step"``, ``"trapezoid"``, ...)."""
        return self._kind

    def sample(self, t: Any) -> ProfileSample:
        """Sample the reference.

        Parameters
        ----------
        t : float or array_like
            Times (s), ``t >= 0``, not NaN; ``t > duration`` holds the goal (velocity,
            acceleration and jerk zero). Need not be sorted.

        Returns
        -------
        ProfileSample
            ``time`` (float array, or float) and ``position``, ``velocity``,
            ``acceleration``, ``jerk`` of shape ``t.shape + (3,)``: ``(N, 3)`` for ``N`` times,
            ``(3,)`` for a scalar; C-contiguous.

        Raises
        ------
        InvalidParameterError
            If ``t`` is NaN or negative.

        Examples
        --------
        >>> p = cubic([0.0, 0.0, 0.0], [1.0, 2.0, 0.0], 2.0)
        >>> p.sample(1.0).position.tolist()
        [0.5, 1.0, 0.0]
        >>> p.sample([0.0, 1.0, 2.0, 3.0]).velocity.shape
        (4, 3)
        """
        tt, ordered = _as_times_ordered(t)
        sc = self._scaling
        out = np.empty((4,) + tt.shape + (3,))  # one block: position, velocity, acceleration, jerk
        if not (isinstance(sc, _ClosedForm) and sc._unit_s):  # a custom scaling
            self._fill(out, np.stack(sc._sample(tt)))
        elif not ordered:
            self._fill(out, sc._rows(tt, False))
        else:  # a grid: the motion t[:n] <= T, then the goal held
            n = int(np.searchsorted(tt, sc.duration, side="right"))
            rows = np.empty((4, n))
            sc._evaluate_into(tt[:n], rows, True)
            self._fill(out[:, :n], rows)
            for i, g in enumerate(self._goal.tolist()):
                out[0, n:, i] = g
            out[1:, n:] = 0.0
        time = float(tt) if tt.ndim == 0 else tt
        return ProfileSample(time, out[0], out[1], out[2], out[3])

    def _fill(self, out: np.ndarray, rows: np.ndarray) -> None:
        """``out[k][..., i] = start_i [k = 0] + delta_i rows[k]``; the goal exactly at s = 1.

        One column at a time (a strided write per axis and derivative), vectorized over the
        samples. Python floats as factors: cheaper per call than NumPy scalars.
        """
        s = rows[0]
        moved = np.empty(s.shape)
        for i, (d, x0) in enumerate(zip(self._delta.tolist(), self._start.tolist(), strict=True)):
            np.multiply(s, d, out=moved)
            np.add(moved, x0, out=out[0][..., i])
            np.multiply(rows[1:], d, out=out[1:][..., i])
        # s = 1 is the goal exactly. With s <= 1 (built-in scalings) start + delta is the goal
        # except on the axes where it rounds differently; a custom scaling may exceed 1, then
        # the goal is held there too.
        if self._scaling._unit_s:
            if self._inexact:
                hold = s >= 1.0
                for i in self._inexact:
                    np.copyto(out[0][..., i], self._goal[i], where=hold)
        else:
            hold = s >= 1.0
            if hold.all():
                out[0][...] = self._goal
            elif hold.any():
                out[0][hold] = self._goal

    def __repr__(self) -> str:
        return (
            f"Profile(kind={self._kind!r}, start={self._start.tolist()}, "
            f"goal={self._goal.tolist()}, duration={self.duration!r})"
        )


def _moves(start: np.ndarray, goal: np.ndarray) -> np.ndarray | None:
    delta = goal - start
    return delta if np.any(delta != 0.0) else None


def step(start: Any, goal: Any) -> Profile:
    """Step reference: the goal from ``t = 0`` on (duration 0 s).

    Parameters
    ----------
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).

    Returns
    -------
    Profile
        Position = goal for every ``t >= 0``; velocity, acceleration, jerk zero (the Dirac
        impulses of a step are not represented).
    """
    return Profile(start, goal, StepScaling(), kind="step")


def trapezoid(
    start: Any,
    goal: Any,
    *,
    v_max: Any = None,
    a_max: Any = None,
    duration: float | None = None,
    accel_fraction: float | None = None,
) -> Profile:
    """Trapezoidal-velocity reference along the straight line.

    Either minimum time for limits (``v_max`` and ``a_max``, no ``duration``): per-axis limits
    become ``v_s = min_i v_max_i/|delta_i|``, ``a_s = min_i a_max_i/|delta_i|`` over the moving
    axes, and ``T = 1/v_s + v_s/a_s`` (``T = 2/sqrt(a_s)``, triangular, if ``v_s^2 > a_s``). Or a
    given ``duration`` with exactly one of ``a_max`` (ramps at the limit), ``accel_fraction``
    (fraction of ``T`` accelerating, in (0, 1/2]) or ``v_max`` (cruise at the limit); see
    :meth:`TrapezoidalScaling.from_duration`.

    Parameters
    ----------
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).
    v_max : float or array_like of 3, optional
        Velocity limit (m/s, m/s, rad/s).
    a_max : float or array_like of 3, optional
        Acceleration limit (m/s^2, m/s^2, rad/s^2).
    duration : float, optional
        ``T`` (s).
    accel_fraction : float, optional
        Fraction of ``T`` spent accelerating (with ``duration``).

    Returns
    -------
    Profile

    Raises
    ------
    InvalidParameterError
        Bad or missing limits, or an infeasible duration.
    ShapeError
        A pose or a limit of the wrong length.

    Examples
    --------
    >>> p = trapezoid([0, 0, 0], [2.0, 0, 0], v_max=1.0, a_max=2.0)   # T = D/v + v/a
    >>> p.duration
    2.5
    """
    p0, p1 = _as_pose(start, "start"), _as_pose(goal, "goal")
    v = None if v_max is None else _as_axis_limit(v_max, "v_max", _UNITS["v_max"])
    a = None if a_max is None else _as_axis_limit(a_max, "a_max", _UNITS["a_max"])
    if duration is None:
        if accel_fraction is not None or v is None or a is None:
            raise InvalidParameterError(
                "trapezoid needs v_max and a_max (minimum time), or a duration (s) with exactly "
                "one of a_max, accel_fraction, v_max"
            )
        T = None
    else:
        T = _as_positive(duration, "duration", "s")
        given = [
            n
            for n, x in (("a_max", a), ("accel_fraction", accel_fraction), ("v_max", v))
            if x is not None
        ]
        if len(given) != 1:
            raise InvalidParameterError(
                "with a duration give exactly one of a_max, accel_fraction, v_max; got "
                f"{given or 'none'}"
            )
        if accel_fraction is not None:
            accel_fraction = _as_positive(accel_fraction, "accel_fraction", "dimensionless")
            if accel_fraction > 0.5:
                raise InvalidParameterError(
                    f"accel_fraction must be in (0, 0.5], got {accel_fraction!r}"
                )
    delta = _moves(p0, p1)
    if delta is None:
        return Profile(p0, p1, StepScaling(), kind="trapezoid")
    vs = None if v is None else _scaling_limit(v, delta)
    as_ = None if a is None else _scaling_limit(a, delta)
    if not all(math.isfinite(x) for x in (vs, as_) if x is not None):
        return Profile(p0, p1, StepScaling(), kind="trapezoid")  # |delta| ~ 1e-308: a step
    if T is None:
        sc = TrapezoidalScaling(vs, as_)  # type: ignore[arg-type]
    else:
        # feasibility in pose terms (1/v_s and 2/sqrt(a_s) are times of the binding axis)
        if as_ is not None and as_ * T * T < 4.0 * (1.0 - 1e-12):
            raise InvalidParameterError(
                f"duration must be >= {2.0 / math.sqrt(as_)!r} s = 2 sqrt(|delta_i|/a_max_i) "
                f"on the binding axis, for a trapezoid ramping at a_max; got {T!r} s"
            )
        if vs is not None and not (1.0 < vs * T <= 2.0):
            raise InvalidParameterError(
                f"v_max: cruising at v_max needs duration in ({1.0 / vs!r}, {2.0 / vs!r}] s "
                f"(|delta_i|/v_max_i on the binding axis, and twice that); got duration {T!r} s"
            )
        sc = TrapezoidalScaling.from_duration(T, a_max=as_, accel_fraction=accel_fraction, v_max=vs)
    return Profile(p0, p1, sc, kind="trapezoid")


def cubic(start: Any, goal: Any, duration: float) -> Profile:
    """Cubic ("S-curve" of the paper, eqs. 10-11) reference: ``s = 3u^2 - 2u^3``, ``u = t/T``.

    Note the acceleration jumps to ``6 delta/T^2`` at ``t = 0`` and from ``-6 delta/T^2`` at
    ``t = T``: two acceleration jumps remain.

    Parameters
    ----------
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).
    duration : float
        ``T`` (s), > 0.

    Returns
    -------
    Profile
    """
    p0, p1 = _as_pose(start, "start"), _as_pose(goal, "goal")
    return Profile(p0, p1, CubicScaling(duration), kind="cubic")


def quintic(start: Any, goal: Any, duration: float) -> Profile:
    """Quintic reference ``s = 10u^3 - 15u^4 + 6u^5``, ``u = t/T``: zero boundary acceleration.

    Parameters
    ----------
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).
    duration : float
        ``T`` (s), > 0.

    Returns
    -------
    Profile
    """
    p0, p1 = _as_pose(start, "start"), _as_pose(goal, "goal")
    return Profile(p0, p1, QuinticScaling(duration), kind="quintic")


def jerk_limited(start: Any, goal: Any, *, v_max: Any, a_max: Any, j_max: Any) -> Profile:
    """Seven-segment jerk-limited reference, minimum time for the per-axis limits.

    The limits on the scaling are ``min_i limit_i/|delta_i|`` over the moving axes, so no axis
    exceeds its own limit and the slowest-allowed axis sets the pace.

    Parameters
    ----------
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).
    v_max : float or array_like of 3
        Velocity limit (m/s, m/s, rad/s).
    a_max : float or array_like of 3
        Acceleration limit (m/s^2, m/s^2, rad/s^2).
    j_max : float or array_like of 3
        Jerk limit (m/s^3, m/s^3, rad/s^3).

    Returns
    -------
    Profile

    Raises
    ------
    InvalidParameterError
        A limit that is not finite and > 0, or a non-finite pose.
    ShapeError
        A pose or a limit of the wrong length.

    Examples
    --------
    >>> p = jerk_limited([0, 0, 0], [1.0, 0, 0], v_max=0.5, a_max=1.0, j_max=4.0)
    >>> p.duration            # D/v + v/a + a/j
    2.75
    """
    p0, p1 = _as_pose(start, "start"), _as_pose(goal, "goal")
    v = _as_axis_limit(v_max, "v_max", _UNITS["v_max"])
    a = _as_axis_limit(a_max, "a_max", _UNITS["a_max"])
    j = _as_axis_limit(j_max, "j_max", _UNITS["j_max"])
    delta = _moves(p0, p1)
    if delta is None:
        return Profile(p0, p1, StepScaling(), kind="jerk_limited")
    lims = [_scaling_limit(x, delta) for x in (v, a, j)]
    if not all(math.isfinite(x) for x in lims):
        return Profile(p0, p1, StepScaling(), kind="jerk_limited")  # |delta| ~ 1e-308: a step
    sc = JerkLimitedScaling(*lims)
    return Profile(p0, p1, sc, kind="jerk_limited")


def from_scaling(
    start: Any,
    goal: Any,
    scaling: TimeScaling | Callable[[np.ndarray], Any],
    duration: float | None = None,
    *,
    kind: str = "custom",
) -> Profile:
    """Reference from a custom time scaling.

    Parameters
    ----------
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).
    scaling : TimeScaling or callable
        A :class:`TimeScaling` instance, or ``f(t) -> (s, ds, d2s, d3s)`` (then ``duration`` is
        required; see :class:`CallableScaling`).
    duration : float, optional
        ``T`` (s) for a callable.
    kind : str, optional
        Label, default ``"custom"``.

    Returns
    -------
    Profile

    Examples
    --------
    >>> import numpy as np
    >>> f = lambda t: (np.sin(np.pi * t / 2) ** 2, np.pi / 2 * np.sin(np.pi * t), 0.0, 0.0)
    >>> p = from_scaling([0, 0, 0], [1, 1, 0], f, duration=1.0)
    >>> p.sample(1.0).position.tolist()
    [1.0, 1.0, 0.0]
    """
    if isinstance(scaling, TimeScaling):
        if duration is not None:
            raise InvalidParameterError("duration is only for a callable scaling")
        sc = scaling
    else:
        if not callable(scaling):
            raise InvalidTypeError(
                "scaling must be a TimeScaling or a callable t -> (s, ds, d2s, d3s), got "
                f"{type(scaling).__name__}"
            )
        if duration is None:
            raise InvalidParameterError("a callable scaling needs duration (s), > 0")
        sc = CallableScaling(scaling, duration)
    return Profile(start, goal, sc, kind=kind)


PROFILES: dict[str, Callable[..., Profile]] = {
    "step": step,
    "trapezoid": trapezoid,
    "cubic": cubic,
    "quintic": quintic,
    "jerk_limited": jerk_limited,
}
"""Profile constructors by name, each ``f(start, goal, **options) -> Profile``."""


def make(kind: str, start: Any, goal: Any, **options: Any) -> Profile:
    """Build a profile by name (for experiment configuration files).

    Parameters
    ----------
    kind : str
        One of ``"step"``, ``"trapezoid"``, ``"cubic"``, ``"quintic"``, ``"jerk_limited"``.
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).
    **options
        Keyword arguments of the constructor (``duration``, ``v_max``, ``a_max``, ``j_max``,
        ``accel_fraction``).

    Returns
    -------
    Profile

    Raises
    ------
    InvalidParameterError
        Unknown kind, or an option the constructor does not take (the message lists the
        accepted ones).

    Examples
    --------
    >>> make("quintic", [0, 0, 0], [1, 0, 0], duration=2.0).duration
    2.0
    """
    if not isinstance(kind, str):
        raise InvalidTypeError(
            f"kind must be a str, one of {sorted(PROFILES)}, got {type(kind).__name__} {kind!r}"
        )
    try:
        fn = PROFILES[kind]
    except KeyError:
        raise InvalidParameterError(
            f"kind must be one of {sorted(PROFILES)}, got {kind!r}"
        ) from None
    sig = inspect.signature(fn)
    try:
        sig.bind(start, goal, **options)
    except TypeError as exc:
        accepted = [n for n in sig.parameters if n not in ("start", "goal")]
        raise InvalidParameterError(
            f"profile {kind!r} takes options {accepted}, got {sorted(options)} ({exc})"
        ) from None
    return fn(start, goal, **options)


def grid(profile: Profile, dt: float, t_end: float | None = None) -> ProfileSample:
    """Sample a profile on the uniform grid ``t_k = k dt``, ``k = 0 .. N-1``.

    ``N = floor(t_end/dt + 1e-9) + 1``, so ``t_end`` itself is included when it is a multiple
    of ``dt`` (to within 1e-9 dt of rounding).

    Parameters
    ----------
    profile : Profile
        The reference.
    dt : float
        Sample time (s), > 0.
    t_end : float, optional
        Last time (s), >= 0; default ``profile.duration``.

    Returns
    -------
    ProfileSample
        ``time`` of shape (N,), the other arrays of shape (N, 3).

    Raises
    ------
    InvalidParameterError
        If ``dt`` is not finite and > 0, or ``t_end`` is negative or not finite.

    Examples
    --------
    >>> g = grid(cubic([0, 0, 0], [1, 0, 0], 1.0), 0.25)
    >>> g.time.tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    if not isinstance(profile, Profile):
        raise InvalidTypeError(f"profile must be a Profile, got {type(profile).__name__}")
    h = _as_positive(dt, "dt", "s")
    end = profile.duration if t_end is None else _as_nonneg(t_end, "t_end", "s")
    n = int(math.floor(end / h + 1e-9)) + 1
    return profile.sample(np.arange(n, dtype=np.float64) * h)
