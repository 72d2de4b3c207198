"""The summary of a motion: every metric per axis, for tables and JSON."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._validate import same_shape, sample_times, signal, signal_pair
from . import _response as response
from . import _tracking as tracking
from ._response import HELD_ATOL, FloatArray, PerAxis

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

#: Keys of the dictionary returned by :func:`summary`, in table order.
SUMMARY_KEYS: tuple[str, ...] = tuple(SUMMARY_UNITS)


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
    """Every metric of :mod:`mecanum_adrc.metrics`, per axis, for tables and JSON.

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
    tt = sample_times(t, min_len=4)
    Q, R, one_q = signal_pair(q, ref, tt.size, ("q", "ref"))
    m = Q.shape[1]
    nan = np.full(m, np.nan)

    def arr(x: PerAxis) -> FloatArray:
        return np.atleast_1d(np.asarray(x, dtype=np.float64))

    E = Q - R
    out: dict[str, FloatArray] = {
        "overshoot_pct": arr(response.overshoot(tt, Q, start, goal, scale=scale, atol=atol)),
        "peak_time": arr(response.peak_time(tt, Q, start, goal, atol=atol)),
        "rise_time": arr(response.rise_time(tt, Q, start, goal, atol=atol)),
        "settling_time": arr(
            response.settling_time(tt, Q, start, goal, band, scale=scale, atol=atol)
        ),
        "steady_state_error": arr(response.steady_state_error(tt, Q, goal, window=window)),
        "rmse": arr(tracking.rmse(Q, R)),
        "max_abs_error": arr(tracking.max_abs_error(Q, R)),
        "iae": arr(tracking.iae(tt, E)),
        "ise": arr(tracking.ise(tt, E)),
        "itae": arr(tracking.itae(tt, E)),
        "peak_jerk": arr(tracking.peak_jerk(tt, Q)),
        "peak_abs_tau": nan.copy(),
        "control_energy": nan.copy(),
        "mechanical_work": nan.copy(),
    }
    if tau is not None:
        T, one_t = signal(tau, "tau", tt.size)
        same_shape(Q, T, ("q", "tau"), (one_q, one_t))
        out["peak_abs_tau"] = arr(tracking.peak_abs(T))
        out["control_energy"] = arr(tracking.control_energy(tt, T))
        if qdot is not None:
            V, one_v = signal(qdot, "qdot", tt.size)
            same_shape(Q, V, ("q", "qdot"), (one_q, one_v))
            out["mechanical_work"] = arr(tracking.mechanical_work(tt, T, V))
    return out
