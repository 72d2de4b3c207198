"""Plain NumPy reference implementation of ``docs/model.md``.

This module is written from the specification page ``docs/model.md`` alone, independently of the
Rust core, and is used by the test-suite to cross-check it. It favours literal fidelity to the page
(same formulas, same order of operations) over speed: the interface takes and returns NumPy
arrays, and inside, every step is a plain Python loop over the three axes with Python floats. It is
not meant for production use.

Conventions (section "Units" of the page): lengths m, angles rad, time s, mass kg, inertia kg m^2,
force N, torque N m, viscous friction N s/m on x and y and N m s/rad on theta. Three-vectors are
ordered ``(x, y, theta)`` and every model matrix is diagonal, so the dynamics, the observer, the
filter and the control law are element-wise on 3-vectors.

The module depends on NumPy only, so that it can also be loaded from its file path when the
compiled extension of the package is not available.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "DEFAULT_ROBOT",
    "DEFAULT_GAINS",
    "PAPER_GAINS",
    "DEFAULT_DT",
    "inertia_matrix",
    "feedback_gains",
    "jacobian",
    "pseudo_inverse",
    "rotation",
    "wheel_rates",
    "body_twist",
    "wheel_torques",
    "generalized_force",
    "butterworth_coefficients",
    "Butterworth",
    "Disturbance",
    "ReferenceController",
    "plant_derivative",
    "advance_plant",
    "simulate",
]

#: Default robot of section 1. ``platform_inertia`` and ``wheel_inertia`` are computed from the
#: formulas the page gives for them (solid box 4.7 kg, 578 x 260 mm; disc 0.15 kg, r = 30 mm);
#: the table prints them rounded as 0.157326 kg m^2 and 6.75e-5 kg m^2.
DEFAULT_ROBOT: dict[str, Any] = {
    "mass": 4.7,
    "wheel_radius": 0.030,
    "d1": 0.255,
    "d2": 0.085,
    "platform_inertia": 4.7 * (0.578**2 + 0.260**2) / 12.0,
    "wheel_inertia": 0.15 * 0.030**2 / 2.0,
    "friction": (2.0, 2.0, 0.2),
}

#: The paper's gains: observer gains (section 4), filter cut-offs (section 5) and the feedback
#: gains of wn = 5 rad/s, zeta = 1 on every axis (section 6).
PAPER_GAINS: dict[str, Any] = {
    "c1": (250.0, 250.0, 250.0),
    "c2": (15.0, 15.0, 15.0),
    "c3": (2.5, 2.5, 2.5),
    "cutoff": (17.5, 25.0, 20.0),
    "k1": (25.0, 25.0, 25.0),
    "k2": (10.0, 10.0, 10.0),
}

#: The library's default gains (docs/tuning.md, "The default gains"): the paper's C1 and C2,
#: C3 = 5, cut-offs 200 rad/s, wn = 20 rad/s at zeta = 1 (K1 = wn^2, K2 = 2 wn).
DEFAULT_GAINS: dict[str, Any] = {
    "c1": (250.0, 250.0, 250.0),
    "c2": (15.0, 15.0, 15.0),
    "c3": (5.0, 5.0, 5.0),
    "cutoff": (200.0, 200.0, 200.0),
    "k1": (20.0**2,) * 3,
    "k2": (2.0 * 20.0,) * 3,
}

#: Default control period (s), section 6.
DEFAULT_DT: float = 1e-3

_OBSERVERS = ("implicit", "explicit", "boundary")
#: Section 4.2: boundary-layer width per declared noise standard deviation.
BOUNDARY_SIGMAS = 3.0
_INTEGRATORS = ("rk4", "semi_implicit_euler")


# --------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------


def _vec3(value: Any, name: str) -> np.ndarray:
    """Return ``value`` as a new float64 array of shape (3,), broadcasting a scalar."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(3, float(arr))
    if arr.shape != (3,):
        raise ValueError(f"{name} must be a scalar or have 3 elements, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr}")
    return arr.copy()


def _list3(value: Any, name: str) -> list[float]:
    """Return ``value`` as a list of 3 Python floats (validated by :func:`_vec3`)."""
    return [float(v) for v in _vec3(value, name)]


def _tuple3(value: Any, name: str) -> tuple[float, float, float]:
    """Return ``value`` as a tuple of 3 Python floats (validated by :func:`_vec3`)."""
    x, y, z = _list3(value, name)
    return (x, y, z)


def _array_property(attr: str, doc: str) -> property:
    """A read-only property: the list ``self.<attr>`` as a new array."""
    return property(lambda self: np.array(getattr(self, attr)), doc=doc)


def _sign(x: float) -> float:
    """sign(x) with sign(0) = 0."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


def _positive(value: Any, name: str) -> float:
    x = float(value)
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return x


def _nonnegative(value: Any, name: str) -> float:
    x = float(value)
    if not (math.isfinite(x) and x >= 0.0):
        raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
    return x


def _robot_params(robot: Mapping[str, Any] | None) -> dict[str, Any]:
    """Validate a robot dict (missing keys take the section-1 defaults)."""
    unknown = set(robot or {}) - set(DEFAULT_ROBOT)
    if unknown:
        raise ValueError(f"unknown robot parameters: {sorted(unknown)}")
    p = {**DEFAULT_ROBOT, **(robot or {})}
    out = {
        "mass": _positive(p["mass"], "mass"),
        "wheel_radius": _positive(p["wheel_radius"], "wheel_radius"),
        "d1": _nonnegative(p["d1"], "d1"),
        "d2": _nonnegative(p["d2"], "d2"),
        "platform_inertia": _positive(p["platform_inertia"], "platform_inertia"),
        "wheel_inertia": _positive(p["wheel_inertia"], "wheel_inertia"),
        "friction": _vec3(p["friction"], "friction"),
    }
    _positive(out["d1"] + out["d2"], "d1 + d2")
    if np.any(out["friction"] < 0.0):
        raise ValueError(f"friction must be >= 0, got {out['friction']}")
    return out


def _gain_params(gains: Mapping[str, Any] | None) -> dict[str, np.ndarray]:
    """Validate a gains dict (missing keys take the defaults)."""
    unknown = set(gains or {}) - set(DEFAULT_GAINS)
    if unknown:
        raise ValueError(f"unknown gains: {sorted(unknown)}")
    p = {**DEFAULT_GAINS, **(gains or {})}
    out = {key: _vec3(p[key], key) for key in DEFAULT_GAINS}
    for key in ("c1", "c2", "c3", "k1", "k2"):
        if np.any(out[key] < 0.0):
            raise ValueError(f"{key} must be >= 0, got {out[key]}")
    if np.any(out["cutoff"] <= 0.0):
        raise ValueError(f"cutoff must be > 0, got {out['cutoff']}")
    return out


# --------------------------------------------------------------------------------------------
# Section 1: inertia matrix; section 6: feedback gains
# --------------------------------------------------------------------------------------------


def inertia_matrix(
    mass: float,
    wheel_radius: float,
    d1: float,
    d2: float,
    platform_inertia: float,
    wheel_inertia: float,
) -> np.ndarray:
    """Diagonal of the inertia matrix M (eq. 7).

    ``M = diag(m + 4 Iw / r^2, m + 4 Iw / r^2, Ip + 4 d^2 Iw / r^2)`` with ``d = d1 + d2``.

    Parameters
    ----------
    mass : float
        Platform mass m (kg).
    wheel_radius : float
        Wheel radius r (m).
    d1, d2 : float
        Half wheel-base and half track, d = d1 + d2 (m).
    platform_inertia : float
        Platform yaw inertia Ip (kg m^2).
    wheel_inertia : float
        Inertia of one wheel about its axle Iw (kg m^2).

    Returns
    -------
    ndarray, shape (3,)
        ``(M_x, M_y, M_theta)`` in (kg, kg, kg m^2).
    """
    m = float(mass)
    r = float(wheel_radius)
    d = float(d1) + float(d2)
    ip = float(platform_inertia)
    iw = float(wheel_inertia)
    return np.array(
        [
            m + 4.0 * iw / r**2,
            m + 4.0 * iw / r**2,
            ip + 4.0 * d**2 * iw / r**2,
        ]
    )


def feedback_gains(wn: Any, zeta: Any) -> tuple[np.ndarray, np.ndarray]:
    """Feedback gains from a closed-loop natural frequency and damping (section 6).

    Parameters
    ----------
    wn : float or array_like, shape (3,)
        Natural frequency (rad/s) per axis.
    zeta : float or array_like, shape (3,)
        Damping ratio (dimensionless) per axis.

    Returns
    -------
    k1 : ndarray, shape (3,)
        ``wn^2`` (1/s^2).
    k2 : ndarray, shape (3,)
        ``2 zeta wn`` (1/s).
    """
    wn = _vec3(wn, "wn")
    zeta = _vec3(zeta, "zeta")
    return wn**2, 2.0 * zeta * wn


# --------------------------------------------------------------------------------------------
# Section 2: kinematics
# --------------------------------------------------------------------------------------------


def jacobian(d: float) -> np.ndarray:
    """Wheel Jacobian J (eq. 1), without the 1/r factor.

    Rows in wheel order front_left, front_right, rear_left, rear_right (the paper's
    theta_1..theta_4); columns ``(vx, vy, omega)``.

    Parameters
    ----------
    d : float
        ``d1 + d2`` (m).

    Returns
    -------
    ndarray, shape (4, 3)
        ``[[1, -1, -d], [1, 1, d], [1, 1, -d], [1, -1, d]]`` (columns dimensionless,
        dimensionless, m).
    """
    d = float(d)
    return np.array(
        [
            [1.0, -1.0, -d],
            [1.0, 1.0, d],
            [1.0, 1.0, -d],
            [1.0, -1.0, d],
        ]
    )


def pseudo_inverse(r: float, d: float) -> np.ndarray:
    """Moore-Penrose pseudo-inverse J* of ``(1/r) J`` (inverse kinematics, section 2).

    Parameters
    ----------
    r, d : float
        Wheel radius and ``d1 + d2`` (m).

    Returns
    -------
    ndarray, shape (3, 4)
        ``(r/4) [[1, 1, 1, 1], [-1, 1, 1, -1], [-1/d, 1/d, -1/d, 1/d]]``; maps wheel rates
        (rad/s) to the body twist (m/s, m/s, rad/s).
    """
    r = float(r)
    d = float(d)
    return (r / 4.0) * np.array(
        [
            [1.0, 1.0, 1.0, 1.0],
            [-1.0, 1.0, 1.0, -1.0],
            [-1.0 / d, 1.0 / d, -1.0 / d, 1.0 / d],
        ]
    )


def rotation(theta: float) -> np.ndarray:
    """Rotation R(theta) from the body frame to the world frame (section 2).

    Parameters
    ----------
    theta : float
        Heading (rad).

    Returns
    -------
    ndarray, shape (3, 3)
        ``[[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]]``; ``nu = R^T qdot_world``.
    """
    c = math.cos(float(theta))
    s = math.sin(float(theta))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def wheel_rates(body_twist: Any, r: float, d: float) -> np.ndarray:
    """Forward kinematics: wheel rates from the body twist, ``(1/r) J nu`` (eq. 1).

    Parameters
    ----------
    body_twist : array_like, shape (3,)
        ``(vx, vy, omega)`` in the body frame (m/s, m/s, rad/s).
    r, d : float
        Wheel radius and ``d1 + d2`` (m).

    Returns
    -------
    ndarray, shape (4,)
        Wheel angular rates (rad/s), order front_left, front_right, rear_left, rear_right.
    """
    nu = np.asarray(body_twist, dtype=float)
    return (1.0 / float(r)) * (jacobian(d) @ nu)


def body_twist(wheel_rates: Any, r: float, d: float) -> np.ndarray:
    """Inverse kinematics: body twist from wheel rates, ``J* wheel_rates`` (section 2).

    Parameters
    ----------
    wheel_rates : array_like, shape (4,)
        Wheel angular rates (rad/s).
    r, d : float
        Wheel radius and ``d1 + d2`` (m).

    Returns
    -------
    ndarray, shape (3,)
        ``(vx, vy, omega)`` (m/s, m/s, rad/s); the least-squares twist, exact when the rates are in
        the range of J (no slip).
    """
    w = np.asarray(wheel_rates, dtype=float)
    return pseudo_inverse(r, d) @ w


def wheel_torques(tau_world: Any, theta: float, r: float, d: float) -> np.ndarray:
    """Minimum-norm wheel torques producing a world-frame generalized force (section 2).

    ``F_body = R(theta)^T tau_world``, then ``tau_w = r (J*/r)^T F_body``.

    Parameters
    ----------
    tau_world : array_like, shape (3,)
        Generalized force in the world frame (N, N, N m).
    theta : float
        Heading (rad).
    r, d : float
        Wheel radius and ``d1 + d2`` (m).

    Returns
    -------
    ndarray, shape (4,)
        Wheel torques (N m), order front_left, front_right, rear_left, rear_right.
    """
    f_body = rotation(theta).T @ np.asarray(tau_world, dtype=float)
    r = float(r)
    j_plus = pseudo_inverse(r, d) / r
    return r * (j_plus.T @ f_body)


def generalized_force(wheel_torques: Any, theta: float, r: float, d: float) -> np.ndarray:
    """World-frame generalized force produced by wheel torques (section 2, virtual work).

    ``F_body = (1/r) J^T tau_w``, then ``tau_world = R(theta) F_body``.

    Parameters
    ----------
    wheel_torques : array_like, shape (4,)
        Wheel torques (N m), order front_left, front_right, rear_left, rear_right.
    theta, r, d : float
        Heading (rad), wheel radius and ``d1 + d2`` (m).

    Returns
    -------
    ndarray, shape (3,)
        Generalized force in the world frame (N, N, N m).
    """
    tau_w = np.asarray(wheel_torques, dtype=float)
    f_body = (1.0 / float(r)) * (jacobian(d).T @ tau_w)
    return rotation(theta) @ f_body


# --------------------------------------------------------------------------------------------
# Section 5: Butterworth disturbance filter
# --------------------------------------------------------------------------------------------


def butterworth_coefficients(wc: Any, dt: float) -> tuple[Any, Any, Any, Any, Any]:
    """Coefficients of the pre-warped bilinear second-order Butterworth low-pass (section 5).

    ``K = wc / tan(wc dt / 2)``, ``a0 = K^2 + sqrt(2) wc K + wc^2``, ``b0 = b2 = wc^2 / a0``,
    ``b1 = 2 wc^2 / a0``, ``a1 = 2 (wc^2 - K^2) / a0``, ``a2 = (K^2 - sqrt(2) wc K + wc^2) / a0``;
    the denominator is ``1 + a1 z^-1 + a2 z^-2``.

    Parameters
    ----------
    wc : float or array_like
        Cut-off frequency (rad/s), per axis; each must satisfy ``0 < wc < pi / dt``.
    dt : float
        Sampling period (s).

    Returns
    -------
    b0, b1, b2, a1, a2 : float or ndarray
        Dimensionless coefficients, of the shape of ``wc``.
    """
    dt = _positive(dt, "dt")
    wc = np.asarray(wc, dtype=float)
    if not np.all(np.isfinite(wc)) or np.any(wc <= 0.0) or np.any(wc >= math.pi / dt):
        raise ValueError(f"cut-off must satisfy 0 < wc < pi/dt = {math.pi / dt}, got {wc}")
    sqrt2 = math.sqrt(2.0)
    k = wc / np.tan(wc * dt / 2.0)
    a0 = k**2 + sqrt2 * wc * k + wc**2
    b0 = wc**2 / a0
    b1 = 2.0 * wc**2 / a0
    b2 = wc**2 / a0
    a1 = 2.0 * (wc**2 - k**2) / a0
    a2 = (k**2 - sqrt2 * wc * k + wc**2) / a0
    if wc.ndim == 0:
        return float(b0), float(b1), float(b2), float(a1), float(a2)
    return b0, b1, b2, a1, a2


class Butterworth:
    """Second-order Butterworth low-pass, one per axis, transposed direct form II (section 5).

    Per step and per axis, with input u and state (z1, z2) starting at 0::

        yf = b0 u + z1
        z1 <- b1 u - a1 yf + z2
        z2 <- b2 u - a2 yf

    Parameters
    ----------
    wc : float or array_like, shape (3,)
        Cut-off frequencies (rad/s), ``0 < wc < pi / dt``.
    dt : float
        Sampling period (s).

    Attributes
    ----------
    b0, b1, b2, a1, a2 : ndarray, shape (3,)
        Coefficients of :func:`butterworth_coefficients`.
    z1, z2 : ndarray, shape (3,)
        Filter state.
    """

    def __init__(self, wc: Any, dt: float) -> None:
        self.wc = _vec3(wc, "wc")
        self.dt = float(dt)
        self.b0, self.b1, self.b2, self.a1, self.a2 = butterworth_coefficients(self.wc, self.dt)
        self._coef = [
            (float(self.b0[i]), float(self.b1[i]), float(self.b2[i]), float(self.a1[i]),
             float(self.a2[i]))
            for i in range(3)
        ]  # fmt: skip
        self.reset()

    def reset(self) -> None:
        """Put the filter at rest (zero state)."""
        self._z1 = [0.0, 0.0, 0.0]
        self._z2 = [0.0, 0.0, 0.0]

    z1 = _array_property("_z1", "First state of the transposed direct form II, per axis.")
    z2 = _array_property("_z2", "Second state of the transposed direct form II, per axis.")

    def _step_list(self, u: Sequence[float]) -> list[float]:
        out = [0.0, 0.0, 0.0]
        for i in range(3):
            b0, b1, b2, a1, a2 = self._coef[i]
            ui = u[i]
            yf = b0 * ui + self._z1[i]
            z1_new = b1 * ui - a1 * yf + self._z2[i]
            z2_new = b2 * ui - a2 * yf
            self._z1[i] = z1_new
            self._z2[i] = z2_new
            out[i] = yf
        return out

    def step(self, u: Any) -> np.ndarray:
        """Filter one sample.

        Parameters
        ----------
        u : array_like, shape (3,)
            Input sample (any unit).

        Returns
        -------
        ndarray, shape (3,)
            Output sample (unit of the input).
        """
        return np.array(self._step_list([float(v) for v in _vec3(u, "u")]))

    def filter(self, u: Any) -> np.ndarray:
        """Filter a whole sequence from the current state.

        Parameters
        ----------
        u : array_like, shape (N, 3)
            Input samples.

        Returns
        -------
        ndarray, shape (N, 3)
            Output samples.
        """
        u = np.asarray(u, dtype=float)
        return np.array([self._step_list([float(v) for v in row]) for row in u]).reshape(u.shape)


# --------------------------------------------------------------------------------------------
# Section 3: external disturbance
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Disturbance:
    """External disturbance delta(t) of section 3 (N, N, N m).

    Build it with one of the class methods :meth:`none`, :meth:`constant`, :meth:`step`,
    :meth:`sine`, :meth:`samples`, and evaluate it with :meth:`at`.

    Attributes
    ----------
    kind : str
        ``"none"``, ``"constant"``, ``"step"``, ``"sine"`` or ``"samples"``.
    value : tuple of 3 float
        Constant value, or value after the step (N, N, N m).
    time : float
        Step time (s).
    amplitude : tuple of 3 float
        Sine amplitude (N, N, N m).
    omega : tuple of 3 float
        Sine angular frequency (rad/s).
    phase : tuple of 3 float
        Sine phase (rad).
    table : ndarray, shape (N, 3) or None
        Samples: row k is held over control period k; after the last row the last row is held.
    """

    kind: str = "none"
    value: tuple[float, float, float] = (0.0, 0.0, 0.0)
    time: float = 0.0
    amplitude: tuple[float, float, float] = (0.0, 0.0, 0.0)
    omega: tuple[float, float, float] = (0.0, 0.0, 0.0)
    phase: tuple[float, float, float] = (0.0, 0.0, 0.0)
    table: np.ndarray | None = None

    @classmethod
    def none(cls) -> Disturbance:
        """No disturbance: delta(t) = 0."""
        return cls("none")

    @classmethod
    def constant(cls, value: Any) -> Disturbance:
        """Constant disturbance ``delta(t) = value`` (N, N, N m)."""
        return cls("constant", value=_tuple3(value, "value"))

    @classmethod
    def step(cls, time: float, value: Any) -> Disturbance:
        """Step: 0 for ``t < time``, ``value`` (N, N, N m) for ``t >= time`` (s)."""
        t = float(time)
        if not math.isfinite(t):
            raise ValueError(f"step time must be finite, got {time!r}")
        return cls("step", value=_tuple3(value, "value"), time=t)

    @classmethod
    def sine(cls, amplitude: Any, omega: Any, phase: Any = 0.0) -> Disturbance:
        """Sine ``amplitude * sin(omega t + phase)``, element-wise (N, rad/s, rad)."""
        return cls(
            "sine",
            amplitude=_tuple3(amplitude, "amplitude"),
            omega=_tuple3(omega, "omega"),
            phase=_tuple3(phase, "phase"),
        )

    @classmethod
    def samples(cls, array: Any) -> Disturbance:
        """Zero-order-hold samples, one row (N, N, N m) per control period (shape (N, 3))."""
        table = np.array(array, dtype=float)
        if table.ndim != 2 or table.shape[1] != 3 or table.shape[0] < 1:
            raise ValueError(f"samples must have shape (N >= 1, 3), got {table.shape}")
        if not np.all(np.isfinite(table)):
            raise ValueError("samples must be finite")
        table.setflags(write=False)
        return cls("samples", table=table)

    def _at_list(self, t: float, k: int) -> list[float]:
        if self.kind == "none":
            return [0.0, 0.0, 0.0]
        if self.kind == "constant":
            return list(self.value)
        if self.kind == "step":
            return list(self.value) if t >= self.time else [0.0, 0.0, 0.0]
        if self.kind == "sine":
            return [
                self.amplitude[i] * math.sin(self.omega[i] * t + self.phase[i]) for i in range(3)
            ]
        if self.kind == "samples":
            assert self.table is not None
            row = min(int(k), self.table.shape[0] - 1)
            return [float(v) for v in self.table[row]]
        raise ValueError(f"unknown disturbance kind {self.kind!r}")

    def at(self, t: float, k: int) -> np.ndarray:
        """Evaluate delta during control period k at time t.

        Parameters
        ----------
        t : float
            Time (s); used by ``step`` and ``sine``.
        k : int
            Index of the control period containing t; used by ``samples`` (row ``min(k, N-1)``),
            whatever t is.

        Returns
        -------
        ndarray, shape (3,)
            delta (N, N, N m).
        """
        return np.array(self._at_list(float(t), int(k)))


# --------------------------------------------------------------------------------------------
# Sections 4 and 6: observer, filter and control law
# --------------------------------------------------------------------------------------------


def zero_order_hold(m: float, mu: float, dt: float) -> tuple[float, float, float, float]:
    """Exact zero-order hold of ``m qdd + mu qd = f`` over dt (section 6.1):
    ``(phi, alpha, beta, gamma)`` with ``q' = q + alpha v + beta f``, ``v' = phi v + gamma f``.

    With ``x = (mu / m) dt``: ``phi = exp(-x)``, ``alpha = dt s1``, ``beta = dt^2 s2 / m``,
    ``gamma = dt s1 / m``, ``s1 = (1 - exp(-x)) / x``, ``s2 = (x - 1 + exp(-x)) / x^2``; for
    ``x < 0.01`` the Taylor series of s1 and s2 to the ``x^5`` term.
    """
    x = mu / m * dt
    if x < 1e-2:
        s1 = sum((-x) ** n / math.factorial(n + 1) for n in range(6))
        s2 = sum((-x) ** n / math.factorial(n + 2) for n in range(6))
    else:
        s1 = -math.expm1(-x) / x
        s2 = (x + math.expm1(-x)) / (x * x)
    return math.exp(-x), dt * s1, dt * dt * s2 / m, dt * s1 / m


class ReferenceController:
    """ADRC controller of sections 4.1 and 6: ESO (eq. 13), Butterworth (eq. 15), law (eq. 17).

    Every quantity is per axis; the implementation loops over the three axes with Python floats.

    Parameters
    ----------
    robot : dict
        Keys ``mass`` (kg), ``wheel_radius`` (m), ``d1``, ``d2`` (m), ``platform_inertia`` and
        ``wheel_inertia`` (kg m^2), ``friction`` (3-sequence, N s/m, N s/m, N m s/rad). Missing keys
        take the section-1 defaults.
    gains : dict
        Keys ``c1`` (1/s), ``c2`` (1/s^2), ``c3`` (m/s^2, rad/s^2 on theta), ``cutoff`` (rad/s),
        ``k1`` (1/s^2), ``k2`` (1/s), each a 3-sequence (or a scalar for every axis). Missing keys
        take the defaults.
    dt : float
        Control period (s); every cut-off must be below ``pi / dt``.
    observer : {"implicit", "explicit", "boundary"}
        Discretization of the observer (section 4.1; "boundary": section 4.2).
    rejection : bool
        Subtract the disturbance estimate in the control law.
    noise : array_like, shape (3,), optional
        Declared measurement-noise standard deviation (m, m, rad) of the boundary form: layer
        width ``delta = BOUNDARY_SIGMAS * noise`` (section 4.2). Zero if omitted.
    latency : int
        Declared measurement latency d (periods, section 6.1); 0: none.
    latency_time : float, optional
        Declared measurement latency L (s) instead: ``L = (d + f) dt`` with d whole periods and
        ``0 <= f < 1`` (f = 0 within 1e-9 relative); the fraction is predicted over too.
    torque_limit : float
        Per-wheel torque limit (N m, section 6.2); inf: none.
    braking : array_like, shape (3,), optional
        Declared available deceleration per axis (m/s^2, m/s^2, rad/s^2, section 6.2).

    Attributes
    ----------
    M : ndarray, shape (3,)
        Nominal inertia (kg, kg, kg m^2).
    mu : ndarray, shape (3,)
        Nominal friction (N s/m, N s/m, N m s/rad).
    x1_hat : ndarray, shape (3,)
        Position estimate after the last step (m, m, rad).
    x2_hat : ndarray, shape (3,)
        Velocity estimate after the last step (m/s, m/s, rad/s).
    disturbance : ndarray, shape (3,)
        Disturbance estimate ``Gamma_hat = M C3 yf`` of the last step (N, N, N m); computed also
        when rejection is off. 0 after a reset.
    observer_input : ndarray, shape (3,)
        Filter input ``s_k`` of the last step (dimensionless, in [-1, 1]). 0 after a reset.
    """

    def __init__(
        self,
        robot: Mapping[str, Any] | None,
        gains: Mapping[str, Any] | None,
        dt: float,
        observer: str = "implicit",
        rejection: bool = True,
        noise: Any = None,
        latency: int = 0,
        torque_limit: float = math.inf,
        braking: Any = None,
        latency_time: float | None = None,
    ) -> None:
        if observer not in _OBSERVERS:
            raise ValueError(f"observer must be one of {_OBSERVERS}, got {observer!r}")
        p = _robot_params(robot)
        g = _gain_params(gains)
        self.dt = _positive(dt, "dt")
        self.observer = observer
        self.rejection = bool(rejection)
        self.M = inertia_matrix(
            p["mass"], p["wheel_radius"], p["d1"], p["d2"], p["platform_inertia"],
            p["wheel_inertia"],
        )  # fmt: skip
        self.mu = p["friction"]
        self.c1 = g["c1"]
        self.c2 = g["c2"]
        self.c3 = g["c3"]
        self.k1 = g["k1"]
        self.k2 = g["k2"]
        self.filter = Butterworth(g["cutoff"], self.dt)
        # Per-axis Python floats used by the step loop.
        self._m = [float(v) for v in self.M]
        self._mu = [float(v) for v in self.mu]
        self._a = [self._mu[i] / self._m[i] for i in range(3)]  # a = mu / M (1/s)
        self._b = [1.0 / self._m[i] for i in range(3)]  # b = 1 / M (1/kg)
        self._c1 = [float(v) for v in self.c1]
        self._c2 = [float(v) for v in self.c2]
        self._c3 = [float(v) for v in self.c3]
        self._k1 = [float(v) for v in self.k1]
        self._k2 = [float(v) for v in self.k2]
        sigma = [0.0, 0.0, 0.0] if noise is None else _list3(noise, "noise")
        self._delta = [BOUNDARY_SIGMAS * x if observer == "boundary" else 0.0 for x in sigma]
        # Section 4.2: the boundary form's velocity and disturbance estimates use the filter
        # output yf with the gains c1 delta and M (C3 + (C2 + a C1) delta).
        self._vel_gain = [self._c1[i] * self._delta[i] for i in range(3)]
        self._dist_gain = [
            self._m[i] * (self._c3[i] + (self._c2[i] + self._a[i] * self._c1[i]) * self._delta[i])
            for i in range(3)
        ]
        # Section 6.1: latency (d + f) dt, exact zero-order hold of the nominal model per axis
        # over a period, over f dt and over (1 - f) dt.
        self.latency, self.fraction = int(latency), 0.0
        if latency_time is not None:
            periods = float(latency_time) / self.dt
            if abs(periods - round(periods)) <= 1e-9 * max(1.0, periods):
                self.latency = round(periods)
            else:
                self.latency = math.floor(periods)
                self.fraction = periods - self.latency
        self._delayed = self.latency > 0 or self.fraction > 0.0
        f = self.fraction
        self._zoh = [zero_order_hold(self._m[i], self._mu[i], self.dt) for i in range(3)]
        self._zoh_f = [zero_order_hold(self._m[i], self._mu[i], f * self.dt) for i in range(3)]
        self._zoh_g = [
            zero_order_hold(self._m[i], self._mu[i], (1.0 - f) * self.dt) for i in range(3)
        ]
        # Section 6.2: torque limit, braking deceleration a_b = half the lower of the limit's
        # guaranteed per-axis deceleration and the declared one.
        self.torque_limit = float(torque_limit)
        self._r = float(p["wheel_radius"])
        self._d = float(p["d1"]) + float(p["d2"])
        force = 4.0 * self.torque_limit / self._r / (2.0 * math.sqrt(2.0) + 1.0)
        per_axis = [force, force, force * self._d]
        declared = [math.inf] * 3 if braking is None else _list3(braking, "braking")
        self._conditioned = math.isfinite(self.torque_limit) or braking is not None
        self.braking = [0.5 * min(per_axis[i] / self._m[i], declared[i]) for i in range(3)]
        self.reset(np.zeros(3))

    def reset(self, y0: Any, v0: Any = None) -> None:
        """Reset the observer to ``xh1 = y0``, ``xh2 = v0`` (default 0) and the filter to rest.

        The stored previous force, innovation and sign become 0.

        Parameters
        ----------
        y0 : array_like, shape (3,)
            Initial position estimate (m, m, rad).
        v0 : array_like, shape (3,), optional
            Initial velocity estimate (m/s, m/s, rad/s); 0 if omitted.
        """
        self._x1 = _list3(y0, "y0")
        self._x2 = [0.0, 0.0, 0.0] if v0 is None else _list3(v0, "v0")
        self.filter.reset()
        self._e_prev = [0.0, 0.0, 0.0]
        self._s_prev = [0.0, 0.0, 0.0]
        self._tau_prev = [0.0, 0.0, 0.0]
        self._gamma_hat = [0.0, 0.0, 0.0]
        # Section 6.1: the forces sent so far, newest last (at rest under no force before).
        self._sent = [[0.0, 0.0, 0.0] for _ in range(self.latency + 2)]
        self.predicted_pose = np.array(self._x1)

    x1_hat = _array_property("_x1", "Position estimate (m, m, rad).")
    x2_hat = _array_property("_x2", "Velocity estimate (m/s, m/s, rad/s).")
    disturbance = _array_property("_gamma_hat", "Disturbance estimate M C3 LPF(s) (N, N, N m).")
    observer_input = _array_property("_s_prev", "Sign term s_k fed to the filter, in [-1, 1].")

    def _advance_explicit(self, i: int, y: float) -> tuple[float, float]:
        """Forward-Euler observer update of axis i (section 4.1); returns (e_k, s_k)."""
        dt = self.dt
        x1_old, x2_old = self._x1[i], self._x2[i]
        e_prev, s_prev, tau_prev = self._e_prev[i], self._s_prev[i], self._tau_prev[i]
        # Both right-hand sides use the old xh2.
        self._x1[i] = x1_old + dt * (x2_old + self._c1[i] * e_prev)
        self._x2[i] = x2_old + dt * (
            self._b[i] * (-self._mu[i] * x2_old + tau_prev)
            + self._c2[i] * e_prev
            + self._c3[i] * s_prev
        )
        e_k = y - self._x1[i]
        s_k = _sign(e_k)  # sign(0) = 0
        return e_k, s_k

    def _advance_implicit(self, i: int, y: float) -> tuple[float, float]:
        """Backward-Euler observer update of axis i with set-valued sign (section 4.1)."""
        dt = self.dt
        a = self._a[i]
        b = self._b[i]
        c1 = self._c1[i]
        c2 = self._c2[i]
        c3 = self._c3[i]
        tau_prev = self._tau_prev[i]
        x1_old = self._x1[i]
        x2_old = self._x2[i]
        g = 1.0 + a * dt
        big_a = 1.0 + c1 * dt + c2 * dt**2 / g
        w = y - x1_old - dt * (x2_old + dt * b * tau_prev) / g
        h = c3 * dt**2 / g
        if h > 0.0 and abs(w) <= h:
            e_k = 0.0  # the sign term holds the error at zero
            s_k = w / h
        else:
            s_k = _sign(w)
            e_k = (w - h * s_k) / big_a
        self._x2[i] = (x2_old + dt * (b * tau_prev + c2 * e_k + c3 * s_k)) / g
        self._x1[i] = y - e_k
        return e_k, s_k

    def _predict(
        self, x1: Sequence[float], vbar: Sequence[float], extra: Sequence[float]
    ) -> tuple[list[float], list[float]]:
        """Section 6.1: the estimate at the sample time t_k - (d + f) dt carried to t_k with the
        forces sent since, sub-interval by sub-interval (the direct O(d) form)."""
        d, f, dt = self.latency, self.fraction, self.dt
        q = list(x1)
        mean = list(vbar)
        for i in range(3):
            phi, alpha, beta, gamma = self._zoh[i]
            pf, af, bf, gf = self._zoh_f[i]
            pg, ag, bg, gg = self._zoh_g[i]
            f1 = self._sent[-(d + 1)][i] + extra[i]  # held over [t_{k-d-1}, t_{k-d})
            f2 = self._sent[-(d + 2)][i] + extra[i] if f > 0.0 else 0.0  # over the one before
            # The sample interval [s_{k-1}, s_k]: f dt under f2, then (1 - f) dt under f1; its
            # mean velocity vbar gives the velocity v_s at its start.
            vs = (dt * vbar[i] - bf * f2 - ag * gf * f2 - bg * f1) / (af + ag * pf)
            vb = pf * vs + gf * f2  # at the period boundary t_{k-d-1}
            vk = pg * vb + gg * f1  # at the sample time s_k
            q[i] += af * vk + bf * f1  # over f dt to t_{k-d}
            v = pf * vk + gf * f1
            v_last = vb
            for j in range(d, 0, -1):
                fj = self._sent[-j][i] + extra[i]
                v_last = v
                q[i] += alpha * v + beta * fj
                v = phi * v + gamma * fj
            mean[i] = (alpha * v_last + beta * (self._sent[-1][i] + extra[i])) / dt
        return q, mean

    def _advance_boundary(self, i: int, y: float) -> tuple[float, float]:
        """Backward-Euler observer update of axis i with sat(e / delta) (section 4.2)."""
        dt = self.dt
        a, b = self._a[i], self._b[i]
        c1, c2, c3 = self._c1[i], self._c2[i], self._c3[i]
        delta = self._delta[i]
        g = 1.0 + a * dt
        big_a = 1.0 + c1 * dt + c2 * dt**2 / g
        w = y - self._x1[i] - dt * (self._x2[i] + dt * b * self._tau_prev[i]) / g
        h = c3 * dt**2 / g
        band = h + big_a * delta
        if band > 0.0 and abs(w) <= band:
            s_k = w / band  # inside the layer: A e = w - (h / delta) e, s = e / delta
            e_k = delta * s_k
        else:
            s_k = _sign(w)
            e_k = (w - h * s_k) / big_a
        self._x2[i] = (self._x2[i] + dt * (b * self._tau_prev[i] + c2 * e_k + c3 * s_k)) / g
        self._x1[i] = y - e_k
        return e_k, s_k

    def step(self, y: Any, pos_ref: Any, vel_ref: Any, acc_ref: Any) -> np.ndarray:
        """One control step at t_k: advance the observer, filter, then compute the control law.

        Parameters
        ----------
        y : array_like, shape (3,)
            Measured pose ``y_k`` (m, m, rad).
        pos_ref : array_like, shape (3,)
            Reference pose ``x_d`` (m, m, rad).
        vel_ref : array_like, shape (3,)
            Reference velocity ``xd_d`` (m/s, m/s, rad/s).
        acc_ref : array_like, shape (3,)
            Reference acceleration ``xdd_d`` (m/s^2, m/s^2, rad/s^2).

        Returns
        -------
        ndarray, shape (3,)
            Generalized force ``tau_k`` in the world frame (N, N, N m), to be held over
            ``[t_k, t_k + dt)``.
        """
        return np.array(
            self._step_list(
                _list3(y, "y"),
                _list3(pos_ref, "pos_ref"),
                _list3(vel_ref, "vel_ref"),
                _list3(acc_ref, "acc_ref"),
            )
        )

    def _step_list(
        self,
        y: Sequence[float],
        x_d: Sequence[float],
        xd_d: Sequence[float],
        xdd_d: Sequence[float],
    ) -> list[float]:
        # 1. Observer from t_{k-1} to t_k (with a latency (d + f) dt: over the sample interval
        # ending at t_k - (d + f) dt, with the force held over it: the one sent d periods before
        # the last, and with a fraction f its time average with the one before).
        d, f = self.latency, self.fraction
        if self._delayed:
            last, before = self._sent[-(d + 1)], self._sent[-(d + 2)]
            if f > 0.0:
                self._tau_prev = [(1.0 - f) * last[i] + f * before[i] for i in range(3)]
            else:
                self._tau_prev = list(last)
        advance = {
            "explicit": self._advance_explicit,
            "implicit": self._advance_implicit,
            "boundary": self._advance_boundary,
        }[self.observer]
        e = [0.0, 0.0, 0.0]
        s = [0.0, 0.0, 0.0]
        for i in range(3):
            e[i], s[i] = advance(i, y[i])

        # 2. Filter the sign term; disturbance estimate in force units, Gamma_hat = M C3 yf.
        yf = self.filter._step_list(s)
        gamma_hat = [self._dist_gain[i] * yf[i] for i in range(3)]

        # 3. Control law (eq. 17) on the velocity estimate (section 4.2: x2 + C1 delta yf), or
        # with a latency on the pose and mean velocity predicted for now (section 6.1).
        v_hat = [self._x2[i] + self._vel_gain[i] * yf[i] for i in range(3)]
        q = list(y)
        self.predicted_pose = np.array(self._x1)  # without latency: the position estimate
        if self._delayed:
            extra = gamma_hat if self.rejection else [0.0, 0.0, 0.0]
            q, v_hat = self._predict(self._x1, v_hat, extra)
            self.predicted_pose = np.array(q)
        tau = [0.0, 0.0, 0.0]
        for i in range(3):
            e1 = q[i] - x_d[i]
            e2 = v_hat[i] - xd_d[i]
            tau_i = self._mu[i] * v_hat[i] + self._m[i] * (
                xdd_d[i] - self._k1[i] * e1 - self._k2[i] * e2
            )
            if self.rejection:
                tau_i = tau_i - gamma_hat[i]
            # Section 6.2: the velocity command (K1 / K2) e1 capped by sqrt(2 a_b |e1|).
            if self._conditioned and self._k2[i] > 0.0:
                cmd = min(
                    self._k1[i] / self._k2[i] * abs(e1), math.sqrt(2.0 * self.braking[i] * abs(e1))
                )
                tau_i = tau_i + self._m[i] * (
                    self._k1[i] * e1 - self._k2[i] * math.copysign(cmd, e1)
                )
            tau[i] = tau_i
        if math.isfinite(self.torque_limit):
            # Scaled as a whole so that no wheel torque at the heading the law used exceeds it.
            peak = float(np.max(np.abs(wheel_torques(tau, q[2], self._r, self._d))))
            if peak > self.torque_limit:
                tau = [t * self.torque_limit / peak for t in tau]
        self._sent = [*self._sent[1:], list(tau)]

        self._e_prev = e
        self._s_prev = s
        self._tau_prev = tau
        self._gamma_hat = gamma_hat
        return list(tau)


# --------------------------------------------------------------------------------------------
# Section 7: plant integration
# --------------------------------------------------------------------------------------------


def plant_derivative(
    t: float,
    k: int,
    qd: Any,
    tau: Any,
    mass: Any,
    friction: Any,
    disturbance: Disturbance,
) -> np.ndarray:
    """Acceleration of the true plant (eq. 8), ``(tau + delta(t) - (mu + dmu) qd) / (M + dM)``.

    Parameters
    ----------
    t : float
        Time (s).
    k : int
        Control period containing t (for ``samples`` disturbances).
    qd : array_like, shape (3,)
        Velocity (m/s, m/s, rad/s).
    tau : array_like, shape (3,)
        Applied generalized force (N, N, N m).
    mass : array_like, shape (3,)
        True inertia ``M + dM`` (kg, kg, kg m^2).
    friction : array_like, shape (3,)
        True friction ``mu + dmu`` (N s/m, N s/m, N m s/rad).
    disturbance : Disturbance
        External disturbance delta.

    Returns
    -------
    ndarray, shape (3,)
        ``qdd`` (m/s^2, m/s^2, rad/s^2).
    """
    delta = disturbance._at_list(float(t), int(k))
    return np.array(
        [(float(tau[i]) + delta[i] - float(friction[i]) * float(qd[i])) / float(mass[i])
         for i in range(3)]
    )  # fmt: skip


def advance_plant(
    q: Any,
    qd: Any,
    tau: Any,
    k: int,
    dt: float,
    mass: Any,
    friction: Any,
    disturbance: Disturbance | None = None,
    integrator: str = "rk4",
    substeps: int = 10,
) -> tuple[np.ndarray, np.ndarray]:
    """Advance the plant state over control period k, ``[k dt, (k + 1) dt)`` (section 7).

    ``tau`` is held; the period is split into ``n = substeps`` sub-steps of ``h = dt / n``, sub-step
    j starting at ``t = k dt + j h``. With ``f_qd(t, qd) = (tau + delta(t) - (mu + dmu) qd) /
    (M + dM)``:

    - ``"rk4"``: classical Runge-Kutta 4 on ``(q, qd)`` with stages at t, t + h/2, t + h/2, t + h;
    - ``"semi_implicit_euler"``: ``qd <- qd + h f_qd(t, qd)``, then ``q <- q + h qd``.

    Parameters
    ----------
    q, qd : array_like, shape (3,)
        Pose (m, m, rad) and velocity (m/s, m/s, rad/s) at ``t_k``.
    tau : array_like, shape (3,)
        Generalized force held over the period (N, N, N m).
    k : int
        Index of the control period.
    dt : float
        Control period (s).
    mass : array_like, shape (3,)
        True inertia ``M + dM`` (kg, kg, kg m^2), > 0.
    friction : array_like, shape (3,)
        True friction ``mu + dmu`` (N s/m, N s/m, N m s/rad), >= 0.
    disturbance : Disturbance, optional
        External disturbance (none if omitted).
    integrator : {"rk4", "semi_implicit_euler"}
        Integration scheme.
    substeps : int
        Number n of sub-steps, >= 1.

    Returns
    -------
    q, qd : ndarray, shape (3,)
        State at ``t_{k+1}`` (m, m, rad; m/s, m/s, rad/s).
    """
    if integrator not in _INTEGRATORS:
        raise ValueError(f"integrator must be one of {_INTEGRATORS}, got {integrator!r}")
    n = int(substeps)
    if n < 1 or n != substeps:
        raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")
    dist = Disturbance.none() if disturbance is None else disturbance
    q_out, qd_out = _advance_plant_list(
        _list3(q, "q"), _list3(qd, "qd"), _list3(tau, "tau"), int(k), float(dt),
        _list3(mass, "mass"), _list3(friction, "friction"), dist, integrator, n,
    )  # fmt: skip
    return np.array(q_out), np.array(qd_out)


def _advance_plant_list(
    q: list[float],
    qd: list[float],
    tau: list[float],
    k: int,
    dt: float,
    mass: list[float],
    friction: list[float],
    dist: Disturbance,
    integrator: str,
    n: int,
) -> tuple[list[float], list[float]]:
    """Per-axis float implementation of :func:`advance_plant` (no validation)."""
    q = list(q)
    qd = list(qd)
    h = dt / n
    for j in range(n):
        t = k * dt + j * h
        if integrator == "rk4":
            d_t = dist._at_list(t, k)
            d_mid = dist._at_list(t + h / 2, k)
            d_end = dist._at_list(t + h, k)
            for i in range(3):
                m_i = mass[i]
                mu_i = friction[i]
                tau_i = tau[i]
                v = qd[i]
                k1q = v
                k1v = (tau_i + d_t[i] - mu_i * v) / m_i
                k2q = v + h / 2 * k1v
                k2v = (tau_i + d_mid[i] - mu_i * k2q) / m_i
                k3q = v + h / 2 * k2v
                k3v = (tau_i + d_mid[i] - mu_i * k3q) / m_i
                k4q = v + h * k3v
                k4v = (tau_i + d_end[i] - mu_i * k4q) / m_i
                q[i] = q[i] + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
                qd[i] = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        else:
            d_t = dist._at_list(t, k)
            for i in range(3):
                qd[i] = qd[i] + h * ((tau[i] + d_t[i] - friction[i] * qd[i]) / mass[i])
                q[i] = q[i] + h * qd[i]
    return q, qd


# --------------------------------------------------------------------------------------------
# Section 8: closed-loop simulation
# --------------------------------------------------------------------------------------------


def _ref_array(value: Any, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    return arr


def simulate(
    robot: Mapping[str, Any] | None,
    gains: Mapping[str, Any] | None,
    dt: float,
    pos: Any,
    vel: Any,
    acc: Any,
    *,
    observer: str = "implicit",
    rejection: bool = True,
    noise: Any = None,
    mass_error: Sequence[float] = (0.0, 0.0, 0.0),
    friction_error: Sequence[float] = (0.0, 0.0, 0.0),
    disturbance: Disturbance | None = None,
    integrator: str = "rk4",
    substeps: int = 10,
    q0: Any = None,
) -> dict[str, np.ndarray]:
    """Closed-loop simulation of the controller on the paper's plant (sections 7-8).

    For k = 0..N-1: ``y_k = q(t_k)``, ``tau_k = controller.step(y_k, pos_k, vel_k, acc_k)``, record,
    then advance the plant by dt with ``tau_k`` held. Initial pose ``q0`` (default ``pos[0]``),
    initial velocity 0, ``controller.reset(q0, 0)``.

    Parameters
    ----------
    robot, gains : dict
        As for :class:`ReferenceController` (nominal model, used by the controller).
    dt : float
        Control period (s).
    pos, vel, acc : array_like, shape (N, 3)
        Reference pose (m, m, rad), velocity (m/s, m/s, rad/s), acceleration (m/s^2, m/s^2,
        rad/s^2).
    observer : {"implicit", "explicit", "boundary"}
        Observer discretization.
    rejection : bool
        Subtract the disturbance estimate in the control law.
    noise : array_like, shape (3,), optional
        Declared noise of the boundary form (m, m, rad), as for :class:`ReferenceController`.
    mass_error : sequence of 3 float
        dM, absolute (kg, kg, kg m^2); ``M + dM > 0``.
    friction_error : sequence of 3 float
        dmu, absolute (N s/m, N s/m, N m s/rad); ``mu + dmu >= 0``.
    disturbance : Disturbance, optional
        External disturbance delta(t) (none if omitted).
    integrator : {"rk4", "semi_implicit_euler"}
        Plant integrator.
    substeps : int
        Plant sub-steps per control period, >= 1.
    q0 : array_like, shape (3,), optional
        Initial pose (m, m, rad); ``pos[0]`` if omitted.

    Returns
    -------
    dict of ndarray
        ``time`` (N,) s; and, each (N, 3): ``pose`` q_k, ``velocity`` qd_k, ``pos_ref``,
        ``vel_ref``, ``acc_ref``, ``tau`` (N, N, N m), ``gamma`` (true lumped disturbance
        ``delta(t_k) - dM qdd_k - dmu qd_k``, N, N, N m), ``gamma_hat`` (estimate), ``x1_hat``,
        ``x2_hat`` (observer state after step k), ``observer_input`` (s_k).
    """
    pos = _ref_array(pos, "pos")
    vel = _ref_array(vel, "vel")
    acc = _ref_array(acc, "acc")
    if not (pos.shape == vel.shape == acc.shape):
        raise ValueError("pos, vel and acc must have the same shape")
    n_steps = pos.shape[0]
    if n_steps < 1:
        raise ValueError("the reference must have at least one row")
    if integrator not in _INTEGRATORS:
        raise ValueError(f"integrator must be one of {_INTEGRATORS}, got {integrator!r}")
    dist = Disturbance.none() if disturbance is None else disturbance

    controller = ReferenceController(
        robot, gains, dt, observer=observer, rejection=rejection, noise=noise
    )
    dt = controller.dt
    d_mass = _vec3(mass_error, "mass_error")
    d_mu = _vec3(friction_error, "friction_error")
    true_mass = controller.M + d_mass
    true_mu = controller.mu + d_mu
    if np.any(true_mass <= 0.0):
        raise ValueError(f"M + dM must be > 0, got {true_mass}")
    if np.any(true_mu < 0.0):
        raise ValueError(f"mu + dmu must be >= 0, got {true_mu}")

    q = _list3(pos[0] if q0 is None else q0, "q0")
    qd = [0.0, 0.0, 0.0]
    controller.reset(q, [0.0, 0.0, 0.0])
    m_true = [float(v) for v in true_mass]
    mu_true = [float(v) for v in true_mu]
    dm = [float(v) for v in d_mass]
    dmu = [float(v) for v in d_mu]
    n_sub = int(substeps)
    if n_sub < 1 or n_sub != substeps:
        raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")

    keys = (
        "pose", "velocity", "pos_ref", "vel_ref", "acc_ref", "tau", "gamma", "gamma_hat",
        "x1_hat", "x2_hat", "observer_input",
    )  # fmt: skip
    rows: dict[str, list[list[float]]] = {key: [] for key in keys}
    time = np.zeros(n_steps)
    pos_l = pos.tolist()
    vel_l = vel.tolist()
    acc_l = acc.tolist()

    for k in range(n_steps):
        t_k = k * dt
        y_k = list(q)  # exact measurement y_k = q(t_k)
        tau_k = controller._step_list(y_k, pos_l[k], vel_l[k], acc_l[k])
        delta_k = dist._at_list(t_k, k)
        qdd_k = [(tau_k[i] + delta_k[i] - mu_true[i] * qd[i]) / m_true[i] for i in range(3)]
        gamma_k = [delta_k[i] - dm[i] * qdd_k[i] - dmu[i] * qd[i] for i in range(3)]

        time[k] = t_k
        rows["pose"].append(list(q))
        rows["velocity"].append(list(qd))
        rows["pos_ref"].append(pos_l[k])
        rows["vel_ref"].append(vel_l[k])
        rows["acc_ref"].append(acc_l[k])
        rows["tau"].append(tau_k)
        rows["gamma"].append(gamma_k)
        rows["gamma_hat"].append(list(controller._gamma_hat))
        rows["x1_hat"].append(list(controller._x1))
        rows["x2_hat"].append(list(controller._x2))
        rows["observer_input"].append(list(controller._s_prev))

        q, qd = _advance_plant_list(q, qd, tau_k, k, dt, m_true, mu_true, dist, integrator, n_sub)

    out = {key: np.array(rows[key], dtype=float).reshape(n_steps, 3) for key in keys}
    out["time"] = time
    return out
