"""Argument checks of the Python modules, with the rules of the binding's extractors.

The Rust binding (``crates/adrc-py/src/convert.rs``) and these functions apply the same rules:

* a *real number* is a Python ``int`` or ``float`` or a NumPy integer or floating-point scalar;
  ``bool`` and ``numpy.bool_``, complex numbers, strings, bytes, arrays and other objects are
  refused with :class:`~mecanum_adrc.exceptions.InvalidTypeError`;
* a non-finite value where a finite one is required, and a value outside its domain (``> 0``,
  ``>= 0``, an interval, one of a set of options), raise
  :class:`~mecanum_adrc.exceptions.InvalidParameterError`;
* arrays must have an integer or floating-point dtype (kinds ``i``, ``u``, ``f``); lists and
  tuples of a fixed length hold real numbers; a wrong length or shape, a ragged nested sequence,
  or a bare number where a sequence is expected raise :class:`~mecanum_adrc.exceptions.ShapeError`;
* a NumPy masked array (``numpy.ma.MaskedArray``) is refused wherever an array or a vector is
  expected, with :class:`~mecanum_adrc.exceptions.InvalidTypeError` (its hidden entries would
  otherwise be read as data); fill it first (``a.filled(...)``) or pass ``a.compressed()``;
* a list or tuple is read by iteration (a subclass whose ``__len__`` lies cannot change the
  length that is checked);
* a flag is a Python ``bool`` only (not ``numpy.bool_``, not a number: that catches swapped
  arguments);
* a count is an ``int`` or a NumPy integer (not a ``bool``) within its range.

Messages have the binding's form ``"{name} must be {expected}, got {got}"`` (for shapes ``"{name}
must have {expected}, got {got}"``) and always name the argument.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Mapping
from typing import Any, TypeVar

import numpy as np

from .exceptions import InvalidParameterError, InvalidTypeError, ShapeError

__all__ = [
    "MAX_RUN_BYTES",
    "REAL_TYPES",
    "all_finite",
    "array",
    "count",
    "finite",
    "flag",
    "fraction",
    "grid_points",
    "function",
    "instance",
    "is_real",
    "non_negative",
    "non_negative_array",
    "option",
    "per_axis",
    "positive",
    "positive_array",
    "real",
    "rows3",
    "same_shape",
    "sample_times",
    "shape_error",
    "signal",
    "signal_pair",
    "timed_signal",
    "type_error",
    "value_error",
    "vector",
]

#: The scalar types of a real number (``bool`` and ``numpy.bool_`` are excluded by :func:`is_real`).
REAL_TYPES = (int, float, np.integer, np.floating)

_NOT_ARRAYS = (str, bytes, bytearray, bool, np.bool_, complex, Mapping)

#: Cap on the memory of the arrays one run allocates up front (bytes, 4 GiB): a time grid (or a
#: closed-loop run) whose ``points x arrays x 8`` bytes exceed it is refused before anything is
#: allocated, with the memory it would need in the message (see :func:`grid_points`).
MAX_RUN_BYTES = 4 * 2**30

T = TypeVar("T")


# --------------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------------


def type_error(name: str, expected: str, got: str) -> InvalidTypeError:
    """``InvalidTypeError("{name} must be {expected}, got {got}")``."""
    return InvalidTypeError(f"{name} must be {expected}, got {got}")


def value_error(name: str, expected: str, got: Any) -> InvalidParameterError:
    """``InvalidParameterError("{name} must be {expected}, got {got}")``."""
    return InvalidParameterError(f"{name} must be {expected}, got {got}")


def shape_error(name: str, expected: str, got: str) -> ShapeError:
    """``ShapeError("{name} must have {expected}, got {got}")``."""
    return ShapeError(f"{name} must have {expected}, got {got}")


def _unit(text: str, unit: str) -> str:
    return f"{text} ({unit})" if unit else text


def _dtype(arr: np.ndarray) -> str:
    return f"an array of dtype {arr.dtype}"


def _first_bad(arr: np.ndarray, bad: np.ndarray) -> str:
    """The first entry of ``arr`` where ``bad`` holds, with its index (none for a 0-d array)."""
    if arr.ndim == 0:
        return repr(float(arr))
    idx = tuple(int(i) for i in np.argwhere(bad)[0])
    return f"{float(arr[idx])!r} at index {idx[0] if len(idx) == 1 else idx}"


# --------------------------------------------------------------------------------------------
# Scalars
# --------------------------------------------------------------------------------------------


def is_real(value: Any) -> bool:
    """Whether ``value`` is a real number: an int or float, Python or NumPy, not a bool."""
    return isinstance(value, REAL_TYPES) and not isinstance(value, (bool, np.bool_))


def real(value: Any, name: str, expected: str = "a real number") -> float:
    """``value`` as a float; NaN and infinities pass (see :func:`finite`).

    Raises
    ------
    InvalidTypeError
        ``value`` is not a real number (``expected`` says what is).
    InvalidParameterError
        An int beyond the float range.
    """
    if type(value) is float:
        return value
    if not is_real(value):
        raise type_error(name, expected, type(value).__name__)
    try:
        return float(value)
    except OverflowError:
        bits = int(value).bit_length()
        raise value_error(name, "within the float range", f"an int of {bits} bits") from None


def finite(value: Any, name: str, unit: str = "") -> float:
    """A finite real number (``unit`` for the messages)."""
    x = real(value, name, _unit("a real number", unit))
    if not math.isfinite(x):
        raise value_error(name, _unit("finite", unit), repr(x))
    return x


def positive(value: Any, name: str, unit: str = "") -> float:
    """A finite real number > 0 (``unit`` for the messages)."""
    x = real(value, name, _unit("a real number > 0", unit))
    if not 0.0 < x < math.inf:  # also false for NaN
        raise value_error(name, _unit("finite and > 0", unit), repr(x))
    return x


def non_negative(value: Any, name: str, unit: str = "") -> float:
    """A finite real number >= 0 (``unit`` for the messages)."""
    x = real(value, name, _unit("a real number >= 0", unit))
    if not 0.0 <= x < math.inf:
        raise value_error(name, _unit("finite and >= 0", unit), repr(x))
    return x


def fraction(value: Any, name: str, upper: float = 1.0, *, inclusive: bool = False) -> float:
    """A real number in the open interval ``(0, upper)``, or in ``(0, upper]`` if ``inclusive``."""
    interval = f"(0, {upper}]" if inclusive else f"(0, {upper})"
    x = real(value, name, f"a real number in {interval}")
    if not (0.0 < x <= upper if inclusive else 0.0 < x < upper):
        raise value_error(name, f"in {interval}", repr(x))
    return x


def flag(value: Any, name: str) -> bool:
    """A Python ``bool`` (numbers and ``numpy.bool_`` are refused, to catch swapped arguments)."""
    if not isinstance(value, bool):
        raise type_error(name, "True or False", type(value).__name__)
    return value


def count(value: Any, name: str, minimum: int = 0, maximum: int = 2**64 - 1) -> int:
    """An integer in ``[minimum, maximum]``: an ``int`` or a NumPy integer, not a ``bool``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise type_error(name, "an integer", type(value).__name__)
    v = int(value)
    if not minimum <= v <= maximum:
        raise value_error(name, f"an integer in [{minimum}, {maximum}]", v)
    return v


def option(value: Any, name: str, choices: Collection[str]) -> str:
    """One of the strings ``choices``."""
    known = f"one of {list(choices)}"
    if not isinstance(value, str):
        raise type_error(name, known, type(value).__name__)
    if value not in choices:
        raise value_error(name, known, repr(value))
    return value


def instance(value: Any, name: str, cls: type[T] | tuple[type, ...], expected: str) -> T:
    """``value`` if it is an instance of ``cls`` (``expected`` names the class for the message)."""
    if not isinstance(value, cls):
        raise type_error(name, expected, type(value).__name__)
    return value  # type: ignore[return-value]


def function(value: Any, name: str, expected: str) -> Callable[..., Any]:
    """``value`` if it is callable (``expected`` describes the call for the message)."""
    if not callable(value):
        raise type_error(name, expected, type(value).__name__)
    return value


def grid_points(span: float, dt: float, arrays: int, name: str) -> int:
    """The number of samples ``floor(span/dt + 1e-9) + 1`` of a uniform grid, checked against
    :data:`MAX_RUN_BYTES`.

    Parameters
    ----------
    span : float
        Length of the grid (s), finite and >= 0.
    dt : float
        Sample time (s), finite and > 0.
    arrays : int
        Float64 values stored per sample (for the memory estimate).
    name : str
        The parameters that set the size, for the message (e.g. ``"dt and t_end"``).

    Raises
    ------
    InvalidParameterError
        ``points x arrays x 8`` bytes exceed :data:`MAX_RUN_BYTES` (also when ``span/dt``
        overflows to infinity).
    """
    ratio = span / dt  # inf for a subnormal dt or a huge span: refused below
    points = math.floor(ratio + 1e-9) + 1.0 if math.isfinite(ratio) else math.inf
    need = points * arrays * 8.0
    if not need <= MAX_RUN_BYTES:
        got = f"{points:.4g} samples x {arrays} arrays x 8 bytes = {need / 2**30:.4g} GiB"
        raise value_error(
            name, f"such that the arrays fit in {MAX_RUN_BYTES / 2**30:g} GiB (MAX_RUN_BYTES)", got
        )
    return int(points)


# --------------------------------------------------------------------------------------------
# Arrays
# --------------------------------------------------------------------------------------------


def array(value: Any, name: str, expected: str = "an array of real numbers") -> np.ndarray:
    """``value`` as a float64 array of any shape, values unchecked (see :func:`all_finite`).

    Real numbers, and anything NumPy converts to an integer or floating-point array, are
    accepted (the array itself when it is already float64).

    Raises
    ------
    InvalidTypeError
        ``None``, a string, bytes, a bool, a complex number, a mapping, or an array of another
        dtype (bool, complex, object, string).
    ShapeError
        A ragged nested sequence.
    InvalidParameterError
        An int beyond the float range.
    """
    if is_real(value):  # the fast path of a scalar; float() also takes ints beyond int64
        return np.array(real(value, name, expected))
    if value is None or isinstance(value, _NOT_ARRAYS):
        raise type_error(name, expected, type(value).__name__)
    _not_masked(value, name, expected)
    try:
        arr = np.asarray(value)
    except ValueError:  # a ragged nested sequence
        raise shape_error(name, "a rectangular shape", "a ragged sequence") from None
    except (TypeError, IndexError, RecursionError):  # a failing __array__, a lying __len__
        raise type_error(name, expected, type(value).__name__) from None
    if arr.dtype.kind not in "iuf":
        raise type_error(name, expected, _dtype(arr))
    return arr.astype(np.float64, copy=False)


def all_finite(arr: np.ndarray, name: str) -> np.ndarray:
    """``arr`` if every entry is finite; else the first bad one is named in the message."""
    ok = np.isfinite(arr)
    if not ok.all():
        raise value_error(name, "finite", _first_bad(arr, ~ok))
    return arr


def _bounded(arr: np.ndarray, name: str, unit: str, strict: bool) -> np.ndarray:
    ok = np.isfinite(arr) & ((arr > 0.0) if strict else (arr >= 0.0))
    if not ok.all():
        bound = "> 0" if strict else ">= 0"
        raise value_error(name, _unit(f"finite and {bound}", unit), _first_bad(arr, ~ok))
    return arr


def positive_array(value: Any, name: str, unit: str = "") -> np.ndarray:
    """:func:`array` with every entry finite and > 0."""
    return _bounded(array(value, name, _unit("real numbers > 0", unit)), name, unit, True)


def non_negative_array(value: Any, name: str, unit: str = "") -> np.ndarray:
    """:func:`array` with every entry finite and >= 0."""
    return _bounded(array(value, name, _unit("real numbers >= 0", unit)), name, unit, False)


def vector(
    value: Any, name: str, n: int | None = 3, *, expected: str = "", finite: bool = True
) -> np.ndarray:
    """``n`` real numbers from a list, a tuple or a 1-D array, as a new float64 array.

    Parameters
    ----------
    value : list, tuple or numpy.ndarray
        The numbers.
    name : str
        Argument name for the messages.
    n : int or None
        Required length; ``None`` checks the types only (any length and shape).
    expected : str
        What is expected, for the messages (default ``"a sequence of n real numbers"``).
    finite : bool
        Whether NaN and infinities are refused.

    Raises
    ------
    InvalidTypeError
        Not a list, tuple or array; an item that is not a real number; an array of a dtype
        other than integer or floating point.
    ShapeError
        Another length or shape, or a bare number.
    InvalidParameterError
        A NaN or infinite entry (with ``finite``).
    """
    length = "" if n is None else f" {n}"
    what = expected or f"a sequence of{length} real numbers"
    _not_masked(value, name, what)
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "iuf":
            raise type_error(name, what, _dtype(value))
        if n is not None and value.shape != (n,):
            raise shape_error(name, f"shape ({n},)", f"shape {value.shape}")
        arr = value.astype(np.float64)
    elif isinstance(value, (list, tuple)):
        # the items are read by iteration and counted afterwards: a subclass whose __len__ lies
        # cannot make us read past the end or accept another length
        raw = list(list.__iter__(value) if isinstance(value, list) else tuple.__iter__(value))
        if n is not None and len(raw) != n:
            raise shape_error(name, f"length {n}", f"length {len(raw)}")
        items = [_item(x, name, what) for x in raw]
        arr = np.array(items, dtype=np.float64)
    elif is_real(value):
        raise shape_error(name, "a length" if n is None else f"length {n}", "a bare number")
    else:
        raise type_error(name, what, type(value).__name__)
    return all_finite(arr, name) if finite else arr


def _not_masked(value: Any, name: str, expected: str) -> None:
    """Refuse a NumPy masked array: its hidden entries would be read as data."""
    if isinstance(value, np.ma.MaskedArray):
        raise type_error(name, f"{expected} (not a masked array)", "a numpy.ma.MaskedArray")


def _item(x: Any, name: str, expected: str) -> float:
    if not is_real(x):
        raise type_error(name, expected, f"an item of type {type(x).__name__}")
    return real(x, name, expected)


def per_axis(
    value: Any, name: str, n: int = 3, *, expected: str = "", finite: bool = True
) -> np.ndarray:
    """A real number (the same on every axis) or a sequence of ``n``, as an array of shape (n,).

    Lists, tuples and arrays (of any rank) are sequences and go to :func:`vector`; anything else
    must be a real number.
    """
    if isinstance(value, (list, tuple, np.ndarray)):
        return vector(value, name, n, expected=expected, finite=finite)
    x = real(value, name, expected or f"a real number or a sequence of {n} real numbers")
    if finite and not math.isfinite(x):
        raise value_error(name, "finite", repr(x))
    return np.full(n, x)


def rows3(value: Any, name: str) -> np.ndarray:
    """An array of shape ``(N, 3)``, ``N >= 1``, as float64 (values unchecked)."""
    arr = array(value, name, "an array of real numbers of shape (N, 3)")
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] == 0:
        raise shape_error(name, "shape (N, 3) with N >= 1", f"shape {arr.shape}")
    return arr


# --------------------------------------------------------------------------------------------
# Sampled signals (the metrics)
# --------------------------------------------------------------------------------------------


def sample_times(t: Any, min_len: int = 2) -> np.ndarray:
    """Sample times ``t`` (s): 1-D, at least ``min_len`` of them, finite, strictly increasing."""
    tt = array(t, "t", "an array of sample times (s)")
    if tt.ndim != 1:
        raise shape_error("t", "shape (N,)", f"shape {tt.shape}")
    if tt.size < min_len:
        raise shape_error("t", f"at least {min_len} samples", f"{tt.size}")
    all_finite(tt, "t")
    steps = np.diff(tt)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0])
        got = f"t[{i + 1}] = {tt[i + 1]!r} <= t[{i}] = {tt[i]!r}"
        raise value_error("t", "strictly increasing", got)
    return tt


def signal(y: Any, name: str, n: int | None = None, min_len: int = 1) -> tuple[np.ndarray, bool]:
    """A finite signal of shape (N,) or (N, m): ``(Y, one_d)`` with ``Y`` of shape (N, m);
    ``n`` is the number of samples it must have (that of ``t``)."""
    a = array(y, name, "an array of real numbers of shape (N,) or (N, m)")
    if a.ndim not in (1, 2) or a.ndim == 2 and a.shape[1] < 1:
        raise shape_error(name, "shape (N,) or (N, m) with m >= 1", f"shape {a.shape}")
    one_d = a.ndim == 1
    if one_d:
        a = a[:, None]
    if n is not None and a.shape[0] != n:
        raise shape_error(name, f"{n} samples, as t", f"{a.shape[0]}")
    if a.shape[0] < min_len:
        raise shape_error(name, f"at least {min_len} samples", f"{a.shape[0]}")
    return all_finite(a, name), one_d


def same_shape(
    a: np.ndarray, b: np.ndarray, names: tuple[str, str], one_d: tuple[bool, bool]
) -> None:
    """Raise :class:`ShapeError` naming ``names[1]`` unless the signals ``a`` and ``b`` (from
    :func:`signal`, with their ``one_d`` flags) have the same shape."""
    if a.shape != b.shape or one_d[0] != one_d[1]:
        sa, sb = ((x.shape[0],) if one else x.shape for x, one in zip((a, b), one_d, strict=True))
        raise shape_error(names[1], f"the shape of {names[0]}, {sa}", f"shape {sb}")


def signal_pair(
    a: Any, b: Any, n: int | None = None, names: tuple[str, str] = ("y", "ref")
) -> tuple[np.ndarray, np.ndarray, bool]:
    """Two signals of the same shape (:func:`signal`, :func:`same_shape`): ``(A, B, one_d)``."""
    A, one_a = signal(a, names[0], n)
    B, one_b = signal(b, names[1], n)
    same_shape(A, B, names, (one_a, one_b))
    return A, B, one_a


def timed_signal(
    t: Any, y: Any, name: str, min_len: int = 2
) -> tuple[np.ndarray, np.ndarray, bool]:
    """Sample times (:func:`sample_times`) and a signal of as many samples (:func:`signal`):
    ``(t, Y, one_d)``."""
    tt = sample_times(t, min_len)
    Y, one_d = signal(y, name, tt.size)
    return tt, Y, one_d
