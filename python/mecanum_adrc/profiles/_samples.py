"""Results of the time scalings and profiles, and the check of sample times they share."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._validate import array, value_error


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


_TIMES = "a real number or an array of real numbers (s)"


def times(t: Any, name: str = "t") -> np.ndarray:
    """Float array of sample times (s), any shape; raise unless every entry is >= 0 (``+inf``
    allowed).

    Raises
    ------
    InvalidTypeError
        ``t`` is not a real number or an array of real numbers.
    InvalidParameterError
        An entry is NaN or negative.
    """
    return _checked(array(t, name, _TIMES), name)


def _checked(arr: np.ndarray, name: str) -> np.ndarray:
    if not np.all(arr >= 0.0):  # also False for NaN: one pass in the common case
        if np.isnan(arr).any():
            raise value_error(name, ">= 0 s (not NaN)", "NaN")
        raise value_error(name, ">= 0 s", f"minimum {float(arr.min())!r}")
    return arr


def times_ordered(t: Any, name: str = "t") -> tuple[np.ndarray, bool]:
    """:func:`times`, and whether the times are 1-D and non-decreasing (a grid).

    For a grid one pass checks both: non-decreasing from ``t[0] >= 0`` leaves no negative or
    NaN entry (comparisons with NaN are false).
    """
    arr = array(t, name, _TIMES)
    if arr.ndim == 1 and arr.size > 0 and arr[0] >= 0.0 and np.all(arr[1:] >= arr[:-1]):
        return arr, True
    return _checked(arr, name), False
