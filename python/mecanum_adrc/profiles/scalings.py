"""Time scalings ``s : [0, T] -> [0, 1]`` of the straight-line profiles.

* :class:`StepScaling` -- ``s = 1`` for ``t >= 0`` (duration 0);
* :class:`TrapezoidalScaling` -- constant acceleration, cruise, constant deceleration;
* :class:`CubicScaling` -- ``3u^2 - 2u^3``, ``u = t/T`` (the paper's "S-curve", eqs. 10-11);
* :class:`QuinticScaling` -- ``10u^3 - 15u^4 + 6u^5``;
* :class:`JerkLimitedScaling` -- the seven-segment jerk-limited S-curve;
* :class:`CallableScaling` -- any user function, or subclass :class:`TimeScaling`.

The built-in ones write their formulas in place into one block (``_ClosedForm``); the trapezoid
and the jerk-limited S-curve are both piecewise polynomials and share one evaluation
(``_Piecewise``, on the engine of ``_pieces``). Units: ``s`` is dimensionless, its derivatives
are in 1/s, 1/s^2, 1/s^3; times in s.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .._validate import fraction, function, positive
from ..exceptions import InvalidParameterError
from ._jerk import JerkLimitedTimes, segment_pieces, segment_times
from ._pieces import Pieces, pieces_into
from ._samples import ScalingSample, times

__all__ = [
    "CallableScaling",
    "CubicScaling",
    "JerkLimitedScaling",
    "QuinticScaling",
    "StepScaling",
    "TimeScaling",
    "TrapezoidalScaling",
]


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
        return self._sample(times(t))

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

    def _repr_fields(self) -> dict[str, Any]:
        """The keyword fields of the repr (the subclasses name their parameters)."""
        return {"duration": self.duration}

    def __repr__(self) -> str:
        fields = ", ".join(f"{k}={v!r}" for k, v in self._repr_fields().items())
        return f"{type(self).__name__}({fields})"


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

    _T: float  # the duration (s)

    @property
    def duration(self) -> float:
        """Duration ``T`` (s)."""
        return self._T

    def evaluate(self, t: np.ndarray) -> tuple[Any, Any, Any, Any]:
        """The formulas of the scaling (see the class documentation) at ``0 <= t <= T``."""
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

    _T = 0.0

    def _evaluate_into(self, t: np.ndarray, out: np.ndarray, ordered: bool) -> None:
        out[0] = 1.0
        out[1:] = 0.0

    def _repr_fields(self) -> dict[str, Any]:
        return {}


class _Piecewise(_ClosedForm):
    """Base of the piecewise-polynomial scalings (trapezoid, jerk-limited): the subclass sets
    the segment table ``_pieces`` (a :class:`~mecanum_adrc.profiles._pieces.Pieces` of the unit
    distance, the second half anchored at ``T``, so that the end state is exact) and the
    duration ``_T``; evaluation is the shared piecewise engine."""

    _pieces: Pieces

    def _evaluate_into(self, t: np.ndarray, out: np.ndarray, ordered: bool) -> None:
        pieces_into(t, self._pieces, out, ordered)


class TrapezoidalScaling(_Piecewise):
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
        v = positive(v_max, "v_max", "1/s")
        a = positive(a_max, "a_max", "1/s^2")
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
        self._pieces = Pieces(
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
        T = duration_options(duration, a_max, accel_fraction, v_max)
        self = cls.__new__(cls)
        if a_max is not None:
            a = positive(a_max, "a_max", "1/s^2")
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
            f = fraction(accel_fraction, "accel_fraction", 0.5, inclusive=True)
            ta = f * T
            v = 1.0 / (T - ta)
            self._set(v, v / ta, ta, max(T - 2.0 * ta, 0.0))
        else:
            v = positive(v_max, "v_max", "1/s")
            if not (1.0 < v * T <= 2.0):
                raise InvalidParameterError(
                    f"v_max must satisfy 1/duration < v_max <= 2/duration, i.e. in "
                    f"({1.0 / T!r}, {2.0 / T!r}] 1/s for duration {T!r} s, got {v!r}"
                )
            ta = T - 1.0 / v
            self._set(v, v / ta, ta, max(T - 2.0 * ta, 0.0))
        return self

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

    def _repr_fields(self) -> dict[str, Any]:
        return {"duration": self._T, "peak_velocity": self._v, "acceleration": self._a}


class _Polynomial(_ClosedForm):
    """Base of the polynomial scalings of a given duration ``T`` (s), in ``u = t/T``."""

    def __init__(self, duration: float) -> None:
        T = positive(duration, "duration", "s")
        # The derivatives divide by T^3: a T so small that T^3 underflows (or 60/T^3 overflows)
        # would give ZeroDivisionError or infinite references.
        cube = T * T * T
        if cube == 0.0 or not math.isfinite(60.0 / cube):
            raise InvalidParameterError(
                f"duration must be large enough that 60/T^3 is finite (T > 7e-103 s), got {T!r}"
            )
        self._T = T


class CubicScaling(_Polynomial):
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


class QuinticScaling(_Polynomial):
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


class JerkLimitedScaling(_Piecewise):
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
        self._v = positive(v_max, "v_max", "1/s")
        self._a = positive(a_max, "a_max", "1/s^2")
        self._j = positive(j_max, "j_max", "1/s^3")
        self._times = JerkLimitedTimes(
            *(float(x) for x in segment_times(1.0, self._v, self._a, self._j))
        )
        self._T = float(self._times.duration)
        self._pieces = segment_pieces(1.0, self._times, self._j)

    @property
    def times(self) -> JerkLimitedTimes:
        """Segment times and peaks (floats; s, 1/s, 1/s^2)."""
        return self._times

    def _repr_fields(self) -> dict[str, Any]:
        return {"v_max": self._v, "a_max": self._a, "j_max": self._j, "duration": self._T}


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
        self._func = function(func, "func", "callable as func(t) -> (s, ds, d2s, d3s)")
        self._T = positive(duration, "duration", "s")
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


def duration_options(duration: Any, a_max: Any, accel_fraction: Any, v_max: Any) -> float:
    """The duration (s) of a trapezoid of given duration, checked with its options: exactly one
    of ``a_max``, ``accel_fraction``, ``v_max`` must be given (not None).

    Raises
    ------
    InvalidParameterError
        ``duration`` is not finite and > 0, or not exactly one option is given.
    """
    T = positive(duration, "duration", "s")
    options = (("a_max", a_max), ("accel_fraction", accel_fraction), ("v_max", v_max))
    given = [k for k, x in options if x is not None]
    if len(given) != 1:
        raise InvalidParameterError(
            "with a duration give exactly one of a_max, accel_fraction, v_max; got "
            f"{given or 'none'}"
        )
    return T
