"""Tracking-error, effort and smoothness metrics: RMSE, maximum error, IAE, ISE, ITAE, peak
force, control effort, mechanical work and finite-difference jerk.

Conventions as in :mod:`mecanum_adrc.metrics`; integrals use the trapezoidal rule.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._validate import flag, sample_times, shape_error, signal, signal_pair, timed_signal
from ._docs import documented
from ._response import FloatArray, PerAxis, _out


def _trapz(t: FloatArray, f: FloatArray) -> FloatArray:
    """Trapezoidal integral over ``t`` of each column of ``f`` (N, m) -> (m,)."""
    dt = np.diff(t)[:, None]
    return np.sum(0.5 * (f[1:] + f[:-1]) * dt, axis=0)


# --------------------------------------------------------------------------------------------------
# error metrics
# --------------------------------------------------------------------------------------------------


@documented
def rmse(y: ArrayLike, ref: ArrayLike, *, t: ArrayLike | None = None) -> PerAxis:
    """Root-mean-square tracking error, per axis, in the axis unit (m or rad).

    Without ``t`` it is the sample RMSE ``sqrt(mean_k (y_k - ref_k)^2)`` (the usual definition, as
    in the paper's Table 3; appropriate for uniform sampling). With ``t`` it is the time-weighted
    RMS ``sqrt(int (y - ref)^2 dt / (t[-1] - t[0]))`` (trapezoidal), for non-uniform sampling.

    Parameters
    ----------
    {y}
    {ref}
    t : array_like, shape (N,), optional
        Sample times in s, strictly increasing; selects the time-weighted form.

    Returns
    -------
    {result}
        RMSE (m or rad), >= 0.

    Examples
    --------
    >>> rmse([1.0, -1.0, 1.0, -1.0], [0.0, 0.0, 0.0, 0.0])
    1.0
    """
    Y, R, one_y = signal_pair(y, ref)
    e2 = (Y - R) ** 2
    if t is None:
        return _out(np.sqrt(np.mean(e2, axis=0)), one_y)
    tt = sample_times(t)
    if tt.size != Y.shape[0]:
        raise shape_error("y", f"{tt.size} samples, as t", f"{Y.shape[0]}")
    return _out(np.sqrt(_trapz(tt, e2) / (tt[-1] - tt[0])), one_y)


@documented
def max_abs_error(y: ArrayLike, ref: ArrayLike) -> PerAxis:
    """Largest absolute tracking error ``max_k |y_k - ref_k|``, per axis (m or rad).

    Parameters
    ----------
    {y}
    {ref}

    Returns
    -------
    {result}
        Maximum absolute error (m or rad).

    Examples
    --------
    >>> max_abs_error([0.0, 0.2, -0.5], [0.0, 0.0, 0.0])
    0.5
    """
    Y, R, one_y = signal_pair(y, ref)
    return _out(np.max(np.abs(Y - R), axis=0), one_y)


@documented
def iae(t: ArrayLike, e: ArrayLike) -> PerAxis:
    """Integral of the absolute error ``int |e| dt`` (trapezoidal), per axis.

    Parameters
    ----------
    {t}
    {e}

    Returns
    -------
    {result}
        IAE in m s or rad s.

    Examples
    --------
    >>> iae([0.0, 1.0, 2.0], [1.0, -1.0, -1.0])
    2.0
    """
    tt, E, one = timed_signal(t, e, "e")
    return _out(_trapz(tt, np.abs(E)), one)


@documented
def ise(t: ArrayLike, e: ArrayLike) -> PerAxis:
    """Integral of the squared error ``int e^2 dt`` (trapezoidal), per axis.

    Parameters
    ----------
    {t}
    {e}

    Returns
    -------
    {result}
        ISE in m^2 s or rad^2 s.

    Examples
    --------
    >>> ise([0.0, 1.0, 2.0], [2.0, 2.0, 2.0])
    8.0
    """
    tt, E, one = timed_signal(t, e, "e")
    return _out(_trapz(tt, E**2), one)


@documented
def itae(t: ArrayLike, e: ArrayLike) -> PerAxis:
    """Integral of time-weighted absolute error ``int (t - t[0]) |e| dt`` (trapezoidal), per axis.

    The weight is the time since the start of the record, ``t - t[0]``, so the result does not
    depend on the clock's origin.

    Parameters
    ----------
    {t}
    {e}

    Returns
    -------
    {result}
        ITAE in m s^2 or rad s^2.

    Examples
    --------
    >>> itae([10.0, 11.0, 12.0], [1.0, 1.0, 1.0])  # int_0^2 t dt
    2.0
    """
    tt, E, one = timed_signal(t, e, "e")
    return _out(_trapz(tt, (tt - tt[0])[:, None] * np.abs(E)), one)


# --------------------------------------------------------------------------------------------------
# effort and smoothness
# --------------------------------------------------------------------------------------------------


@documented
def peak_abs(tau: ArrayLike) -> PerAxis:
    """Peak absolute value ``max_k |tau_k|``, per axis.

    Parameters
    ----------
    tau : array_like, shape (N,) or (N, m)
        Generalized force (N for x, y; N m for theta), or any signal.

    Returns
    -------
    {result}
        Peak ``|tau|`` in the unit of ``tau``.

    Examples
    --------
    >>> peak_abs([[1.0, -3.0, 0.1], [-2.0, 1.0, 0.0]]).tolist()
    [2.0, 3.0, 0.1]
    """
    T, one = signal(tau, "tau")
    return _out(np.max(np.abs(T), axis=0), one)


@documented
def control_energy(t: ArrayLike, tau: ArrayLike) -> PerAxis:
    """Control effort ``int tau^2 dt`` (trapezoidal), per axis.

    This is the quadratic effort of optimal control, not a physical energy: its unit is N^2 s for a
    force (x, y) and (N m)^2 s for the torque (theta). For the mechanical work the actuators do, see
    :func:`mechanical_work` (needs the velocity).

    Parameters
    ----------
    {t}
    {tau}

    Returns
    -------
    {result}
        Effort in N^2 s (x, y) or N^2 m^2 s (theta).

    Examples
    --------
    >>> control_energy([0.0, 1.0, 2.0], [3.0, 3.0, 3.0])  # 3 N for 2 s
    18.0
    """
    tt, T, one = timed_signal(t, tau, "tau")
    return _out(_trapz(tt, T**2), one)


@documented
def mechanical_work(
    t: ArrayLike, tau: ArrayLike, qdot: ArrayLike, *, per_axis: bool = True
) -> PerAxis:
    """Absolute mechanical work of the generalized force, in J.

    ``per_axis=True``: ``int |tau_i qdot_i| dt`` for each axis ``i`` (work done and work absorbed
    both count). ``per_axis=False``: ``int |tau . qdot| dt``, the absolute net power of all axes
    integrated (a float). Trapezoidal rule.

    Parameters
    ----------
    {t}
    {tau}
    qdot : array_like, same shape as ``tau``
        Velocity (m/s, m/s, rad/s), in the same frame as ``tau``.
    per_axis : bool, optional
        Per-axis absolute work (default) or absolute total power.

    Returns
    -------
    {result}
        Work in J (N m = N m/s s; N m rad/s s = J).

    Examples
    --------
    >>> mechanical_work([0.0, 1.0, 2.0], [2.0, 2.0, 2.0], [0.5, 0.5, 0.5])  # 2 N at 0.5 m/s, 2 s
    2.0
    """
    tt = sample_times(t)
    T, V, one_t = signal_pair(tau, qdot, tt.size, ("tau", "qdot"))
    if flag(per_axis, "per_axis"):
        return _out(_trapz(tt, np.abs(T * V)), one_t)
    return float(_trapz(tt, np.abs(np.sum(T * V, axis=1))[:, None])[0])


def _third_derivative(t: FloatArray, Q: FloatArray) -> FloatArray:
    """``6 * q[t_k, ..., t_{k+3}]`` (third divided difference), shape (N - 3, m)."""
    d = Q
    for order in (1, 2, 3):
        d = (d[1:] - d[:-1]) / (t[order:] - t[:-order])[:, None]
    return 6.0 * d


@documented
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
    {t4}
    {q}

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
    tt, Q, one = timed_signal(t, q, "q", min_len=4)
    j = _third_derivative(tt, Q)
    t_mid = (tt[:-3] + tt[1:-2] + tt[2:-1] + tt[3:]) / 4.0
    return t_mid, (j[:, 0] if one else j)


@documented
def peak_jerk(t: ArrayLike, q: ArrayLike) -> PerAxis:
    """Peak absolute finite-difference jerk of the actual motion, per axis.

    ``max_k |6 q[t_k, ..., t_{k+3}]|``; see :func:`jerk` for the difference scheme, the absence of
    smoothing and the sensitivity to ``dt`` and noise.

    Parameters
    ----------
    {t4}
    {q}

    Returns
    -------
    {result}
        Peak ``|jerk|`` in m/s^3 or rad/s^3.

    Examples
    --------
    >>> peak_jerk([0.0, 0.5, 1.0, 1.5], [0.0, 0.125, 1.0, 3.375])  # t^3
    6.0
    """
    tt, Q, one = timed_signal(t, q, "q", min_len=4)
    return _out(np.max(np.abs(_third_derivative(tt, Q)), axis=0), one)
