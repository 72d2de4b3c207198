"""Exceptions raised by mecanum-adrc.

Every error the package raises on purpose derives from :class:`MecanumAdrcError`. Bad values
and bad shapes are also :class:`ValueError`, wrong types also :class:`TypeError`, an object in
use by another call also :class:`RuntimeError`, so code that catches the builtin exceptions keeps
working.
"""

from __future__ import annotations

__all__ = [
    "MecanumAdrcError",
    "InvalidParameterError",
    "ShapeError",
    "InvalidTypeError",
    "BusyError",
]


class MecanumAdrcError(Exception):
    """Base class of every exception raised by mecanum-adrc."""


class InvalidParameterError(MecanumAdrcError, ValueError):
    """A value is out of its domain: NaN or infinite, non-positive where positivity is required,
    a cut-off above the Nyquist frequency, an unknown option name, ..."""


class ShapeError(MecanumAdrcError, ValueError):
    """An array or sequence has the wrong length or shape."""


class InvalidTypeError(MecanumAdrcError, TypeError):
    """An argument has the wrong type (for example a string where a number is expected)."""


class BusyError(MecanumAdrcError, RuntimeError):
    """An object is in use by another call: a ``step_batch`` or ``simulate`` running in another
    thread, or a callback of the same call (a ``__float__`` that pickles the controller). Wait
    for that call to return; the object is unchanged."""
