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

Layout: ``_response`` (the step-response metrics, set points and held axes), ``_tracking`` (the
tracking errors, effort and smoothness), ``_summary`` (:func:`summary`); every name is importable
from ``mecanum_adrc.metrics``.
"""

from __future__ import annotations

from ..exceptions import (  # noqa: F401  (importable from here, as from the former module)
    InvalidParameterError,
    InvalidTypeError,
    ShapeError,
)
from ._response import (  # FloatArray, PerAxis: the type aliases of the signatures
    HELD_ATOL,
    FloatArray,  # noqa: F401
    PerAxis,  # noqa: F401
    held_axis_scale,
    overshoot,
    peak_time,
    rise_time,
    settling_time,
    steady_state_error,
)
from ._summary import SUMMARY_KEYS, SUMMARY_UNITS, summary
from ._tracking import (
    control_energy,
    iae,
    ise,
    itae,
    jerk,
    max_abs_error,
    mechanical_work,
    peak_abs,
    peak_jerk,
    rmse,
)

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
