"""Pose references: :class:`Profile` (a straight line on one time scaling) and its factories."""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .._validate import (
    fraction,
    function,
    grid_points,
    instance,
    non_negative,
    option,
    per_axis,
    positive,
    positive_array,
    vector,
)
from ..exceptions import InvalidParameterError
from . import scalings
from ._samples import ProfileSample, times_ordered

_AXES = "(x, y, theta)"
_POSE = f"3 real numbers {_AXES} in (m, m, rad)"
_UNITS = {
    "v_max": "m/s, m/s, rad/s",
    "a_max": "m/s^2, m/s^2, rad/s^2",
    "j_max": "m/s^3, m/s^3, rad/s^3",
}


def _pose(value: Any, name: str) -> np.ndarray:
    """A finite pose ``(x, y, theta)`` (m, m, rad) as a new read-only float64 array."""
    arr = vector(value, name, 3, expected=_POSE)
    arr.setflags(write=False)
    return arr


def _limit(value: Any, name: str) -> np.ndarray:
    """A per-axis limit (``v_max``, ``a_max``, ``j_max``): a real number (the same on every
    axis) or 3 real numbers, each finite and > 0, as an array of shape (3,)."""
    unit = _UNITS[name]
    expected = f"a real number or 3 real numbers {_AXES} > 0 ({unit})"
    return positive_array(per_axis(value, name, 3, expected=expected, finite=False), name, unit)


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

    def __init__(
        self, start: Any, goal: Any, scaling: scalings.TimeScaling, *, kind: str = "custom"
    ):
        self._start = _pose(start, "start")
        self._goal = _pose(goal, "goal")
        instance(scaling, "scaling", scalings.TimeScaling, "a TimeScaling")
        delta = self._goal - self._start
        delta.setflags(write=False)
        self._delta = delta
        # axes on which start + 1 * delta is not bit for bit the goal (rounding, or -0.0)
        end = self._start + delta
        differs = (end != self._goal) | (np.signbit(end) != np.signbit(self._goal))
        self._inexact = np.flatnonzero(differs).tolist()
        self._scaling = scaling if np.any(delta != 0.0) else scalings.StepScaling()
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
    def scaling(self) -> scalings.TimeScaling:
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
        tt, ordered = times_ordered(t)
        sc = self._scaling
        out = np.empty((4,) + tt.shape + (3,))  # one block: position, velocity, acceleration, jerk
        if not (isinstance(sc, scalings._ClosedForm) and sc._unit_s):  # a custom scaling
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
    return Profile(start, goal, scalings.StepScaling(), kind="step")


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
        Of kind ``"trapezoid"`` (a step for a zero-length move).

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
    p0, p1 = _pose(start, "start"), _pose(goal, "goal")
    v = None if v_max is None else _limit(v_max, "v_max")
    a = None if a_max is None else _limit(a_max, "a_max")
    if duration is None:
        if accel_fraction is not None or v is None or a is None:
            raise InvalidParameterError(
                "trapezoid needs v_max and a_max (minimum time), or a duration (s) with exactly "
                "one of a_max, accel_fraction, v_max"
            )
        T = None
    else:
        T = scalings.duration_options(duration, a, accel_fraction, v)
        if accel_fraction is not None:
            accel_fraction = fraction(accel_fraction, "accel_fraction", 0.5, inclusive=True)
    delta = _moves(p0, p1)
    if delta is None:
        return Profile(p0, p1, scalings.StepScaling(), kind="trapezoid")
    vs = None if v is None else _scaling_limit(v, delta)
    as_ = None if a is None else _scaling_limit(a, delta)
    if not all(math.isfinite(x) for x in (vs, as_) if x is not None):
        return Profile(p0, p1, scalings.StepScaling(), kind="trapezoid")  # |delta| ~ 1e-308: a step
    if T is None:
        sc = scalings.TrapezoidalScaling(vs, as_)  # type: ignore[arg-type]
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
        sc = scalings.TrapezoidalScaling.from_duration(
            T, a_max=as_, accel_fraction=accel_fraction, v_max=vs
        )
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
        ``T`` (s), > 0; the peak speed along the line is ``1.5 |goal - start| / T``, at ``T/2``.

    Returns
    -------
    Profile
        Of kind ``"cubic"``.
    """
    return _timed(start, goal, scalings.CubicScaling, duration, "cubic")


def quintic(start: Any, goal: Any, duration: float) -> Profile:
    """Quintic reference ``s = 10u^3 - 15u^4 + 6u^5``, ``u = t/T``: zero boundary acceleration.

    Parameters
    ----------
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).
    duration : float
        ``T`` (s), > 0; the peak speed along the line is ``1.875 |goal - start| / T``, at
        ``T/2``, and the peak acceleration ``5.7735 |goal - start| / T^2``.

    Returns
    -------
    Profile
        Of kind ``"quintic"``.
    """
    return _timed(start, goal, scalings.QuinticScaling, duration, "quintic")


def _timed(
    start: Any, goal: Any, scaling: Callable[[Any], scalings.TimeScaling], duration: Any, kind: str
) -> Profile:
    """A profile on the scaling of a given duration (s); the poses are checked first."""
    p0, p1 = _pose(start, "start"), _pose(goal, "goal")
    return Profile(p0, p1, scaling(duration), kind=kind)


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
        Of kind ``"jerk_limited"`` (a step for a zero-length move).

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
    p0, p1 = _pose(start, "start"), _pose(goal, "goal")
    v, a, j = _limit(v_max, "v_max"), _limit(a_max, "a_max"), _limit(j_max, "j_max")
    delta = _moves(p0, p1)
    if delta is None:
        return Profile(p0, p1, scalings.StepScaling(), kind="jerk_limited")
    lims = [_scaling_limit(x, delta) for x in (v, a, j)]
    if not all(math.isfinite(x) for x in lims):
        return Profile(
            p0, p1, scalings.StepScaling(), kind="jerk_limited"
        )  # |delta| ~ 1e-308: a step
    sc = scalings.JerkLimitedScaling(*lims)
    return Profile(p0, p1, sc, kind="jerk_limited")


def from_scaling(
    start: Any,
    goal: Any,
    scaling: scalings.TimeScaling | Callable[[np.ndarray], Any],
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
        Of kind ``kind``.

    Examples
    --------
    >>> import numpy as np
    >>> f = lambda t: (np.sin(np.pi * t / 2) ** 2, np.pi / 2 * np.sin(np.pi * t), 0.0, 0.0)
    >>> p = from_scaling([0, 0, 0], [1, 1, 0], f, duration=1.0)
    >>> p.sample(1.0).position.tolist()
    [1.0, 1.0, 0.0]
    """
    if isinstance(scaling, scalings.TimeScaling):
        if duration is not None:
            raise InvalidParameterError("duration is only for a callable scaling")
        sc = scaling
    else:
        function(scaling, "scaling", "a TimeScaling or a callable t -> (s, ds, d2s, d3s)")
        if duration is None:
            raise InvalidParameterError("a callable scaling needs duration (s), > 0")
        sc = scalings.CallableScaling(scaling, duration)
    return Profile(start, goal, sc, kind=kind)


PROFILES: dict[str, Callable[..., Profile]] = {
    "step": step,
    "trapezoid": trapezoid,
    "cubic": cubic,
    "quintic": quintic,
    "jerk_limited": jerk_limited,
}
"""Profile constructors by name, each ``f(start, goal, **options) -> Profile``."""

ALIASES: dict[str, str] = {"s_curve": "cubic", "scurve": "cubic", "s-curve": "cubic"}
"""The paper's names for profiles: its "S-curve" is the cubic time scaling (docs/profiles.md)."""


def make(kind: str, start: Any, goal: Any, **options: Any) -> Profile:
    """Build a profile by name (for experiment configuration files).

    Parameters
    ----------
    kind : str
        One of ``"step"``, ``"trapezoid"``, ``"cubic"``, ``"quintic"``, ``"jerk_limited"``, or
        an alias of :data:`ALIASES` (``"s_curve"``: the paper's name of the cubic).
    start, goal : array_like
        Poses ``(x, y, theta)`` (m, m, rad).
    **options
        Keyword arguments of the constructor (``duration``, ``v_max``, ``a_max``, ``j_max``,
        ``accel_fraction``).

    Returns
    -------
    Profile
        Of kind ``kind``.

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
    if isinstance(kind, str):
        kind = ALIASES.get(kind, kind)
    fn = PROFILES[option(kind, "kind", sorted(PROFILES))]
    sig = inspect.signature(fn)
    try:
        sig.bind(start, goal, **options)
    except TypeError as exc:
        accepted = [n for n in sig.parameters if n not in ("start", "goal")]
        raise InvalidParameterError(
            f"profile {kind!r} takes options {accepted}, got {sorted(options)} ({exc})"
        ) from None
    return fn(start, goal, **options)


_GRID_ARRAYS = 13  # time, and 3 each of position, velocity, acceleration, jerk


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
        If ``dt`` is not finite and > 0, or ``t_end`` is negative or not finite, or the grid
        would need more than :data:`mecanum_adrc._validate.MAX_RUN_BYTES` (4 GiB) for its
        ``N x 13`` float64 values (time, position, velocity, acceleration, jerk).

    Examples
    --------
    >>> g = grid(cubic([0, 0, 0], [1, 0, 0], 1.0), 0.25)
    >>> g.time.tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    instance(profile, "profile", Profile, "a Profile")
    h = positive(dt, "dt", "s")
    end = profile.duration if t_end is None else non_negative(t_end, "t_end", "s")
    n = grid_points(end, h, _GRID_ARRAYS, "dt and t_end")
    return profile.sample(np.arange(n, dtype=np.float64) * h)
