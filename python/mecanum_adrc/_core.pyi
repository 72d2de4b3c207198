"""Type stubs of the Rust extension ``mecanum_adrc._core`` (hand-written, checked by stubtest)."""

from collections.abc import Sequence
from typing import ClassVar, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "__version__",
    "STATUS_DT_CLAMPED",
    "STATUS_INNOVATION_GATED",
    "STATUS_MEASUREMENT_INVALID",
    "STATUS_RECOVERING",
    "Butterworth",
    "Contact",
    "Controller",
    "Disturbance",
    "Gains",
    "Kinematics",
    "Motor",
    "Multipliers",
    "PaperPlant",
    "Robot",
    "Sensors",
    "WheeledPlant",
    "monte_carlo_trials",
    "simulate",
]

__version__: str
STATUS_MEASUREMENT_INVALID: int
STATUS_INNOVATION_GATED: int
STATUS_DT_CLAMPED: int
STATUS_RECOVERING: int
STATUS_DIVERGED: int

_Vec = Sequence[float] | NDArray[np.floating]
_PerAxis = float | Sequence[float] | NDArray[np.floating]
_F = NDArray[np.float64]

DEFAULT_DT: float
"""Default control period (s): 1 ms."""
DEFAULT_OBSERVER: str
BOUNDARY_SIGMAS: float
"""Default observer form: ``'implicit'``."""
DEFAULT_SUBSTEPS: int
"""Default sub-steps per period of the paper plant."""
DEFAULT_INTEGRATOR: str
"""Default integrator of the paper plant: ``'rk4'``."""
DEFAULT_WHEELED_SUBSTEPS: int
"""Default sub-steps per period of the wheeled plant (its default integrator, ROS2): 1."""
DEFAULT_WHEELED_RK4_SUBSTEPS: int
"""Default sub-steps per period of the wheeled plant with ``integrator="rk4"``: 10."""
DEFAULT_BATTERY_VOLTAGE: float
"""Default battery voltage of the wheeled plant (V)."""
DEFAULT_RANDOMIZATION_ROLLING: float
"""Default Monte-Carlo half-width of the rolling-resistance multiplier (relative): 0.5."""
DEFAULT_RANDOMIZATION_RIPPLE: float
"""Default Monte-Carlo half-width of the roller-ripple multiplier (relative): 0.5."""
DEFAULT_TORQUE_LIMIT: float
"""Default wheel-torque limit of :func:`tuning_report` (N m): the default motor's stall torque."""
DEFAULT_TUNE_RATIO: float
"""Default ``wo / wn`` of :func:`tuning_report`."""
DEFAULT_TUNE_ZETA: float
"""Default damping ratio of :func:`tuning_report`."""
DEFAULT_NOISE_FRACTION: float
"""Default noise budget of :func:`tuning_report`: force-noise std over the axis force limit."""
DT_RANGE: tuple[float, float]
"""Accepted control periods (s), for every period everywhere."""
MAX_SIGNAL: float
"""Largest accepted pose, velocity or acceleration magnitude (m, rad, s)."""
MAX_GAIN: float
"""Largest accepted gain or force magnitude (N, N m)."""
MAX_SUBSTEPS: int
"""Largest number of integration sub-steps per control period."""

@final
class Robot:
    """Physical parameters of a four-wheel Mecanum robot; defaults are the paper's robot.

    Parameters
    ----------
    mass : float
        Robot mass m (kg), default 4.7.
    wheel_radius : float
        Wheel radius r (m), default 0.030.
    d1, d2 : float
        Distances from the centre to the wheel axes along x and y (m), defaults 0.255 and 0.085.
    platform_inertia : float
        Yaw inertia Ip (kg m^2), default m (L^2 + W^2) / 12 = 0.1573 (not in the paper).
    wheel_inertia : float
        Wheel spin inertia Iw (kg m^2), default 6.75e-5 (not in the paper).
    friction : sequence of 3 floats
        Viscous friction (mu_x, mu_y, mu_theta) in N s/m, N s/m, N m s/rad; default (2, 2, 0.2).
    """

    def __new__(
        cls,
        *,
        mass: float | None = None,
        wheel_radius: float | None = None,
        d1: float | None = None,
        d2: float | None = None,
        platform_inertia: float | None = None,
        wheel_inertia: float | None = None,
        friction: _Vec | None = None,
    ) -> Robot: ...
    @property
    def mass(self) -> float:
        """Mass (kg)."""
    @property
    def wheel_radius(self) -> float:
        """Wheel radius r (m)."""
    @property
    def d1(self) -> float:
        """d1: distance from the centre to the wheel axes along x (m)."""
    @property
    def d2(self) -> float:
        """d2: distance from the centre to the wheel axes along y (m)."""
    @property
    def d(self) -> float:
        """Lever arm d = d1 + d2 (m)."""
    @property
    def platform_inertia(self) -> float:
        """Yaw inertia Ip of the platform (kg m^2)."""
    @property
    def wheel_inertia(self) -> float:
        """Wheel spin inertia Iw (kg m^2)."""
    @property
    def friction(self) -> _F:
        """(mu_x, mu_y, mu_theta) in N s/m, N s/m, N m s/rad."""
    @property
    def inertia(self) -> _F:
        """Diagonal of M (eq. 7): m + 4 Iw/r^2 twice, Ip + 4 d^2 Iw/r^2 (kg, kg, kg m^2)."""
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> tuple[object, tuple[()], None]: ...

@final
class Gains:
    """Observer (C1, C2, C3), filter cut-off and controller (K1, K2) gains per axis (x, y, theta).

    Each argument is a float (same on every axis) or a sequence of 3. Defaults (the library's,
    docs/tuning.md "The default gains"; not the paper's, see :meth:`paper`): C1 = 250 1/s,
    C2 = 15 1/s^2, C3 = 5 m/s^2 (rad/s^2 on theta), cut-offs 200 rad/s, and
    K1 = 400 1/s^2, K2 = 40 1/s (wn = 20 rad/s, zeta = 1). Made for a 1 kHz loop (or faster):
    for a slower one use :meth:`tune`.
    """

    def __new__(
        cls,
        *,
        c1: _PerAxis | None = None,
        c2: _PerAxis | None = None,
        c3: _PerAxis | None = None,
        cutoff: _PerAxis | None = None,
        k1: _PerAxis | None = None,
        k2: _PerAxis | None = None,
    ) -> Gains: ...
    @staticmethod
    def paper() -> Gains:
        """The paper's gains: C1 = 250 1/s, C2 = 15 1/s^2, C3 = 2.5 m/s^2, cut-offs
        (17.5, 25, 20) rad/s, and K1 = 25 1/s^2, K2 = 10 1/s (wn = 5 rad/s, zeta = 1; not in
        the paper)."""
    @staticmethod
    def from_bandwidth(
        wn: _PerAxis | None = None,
        zeta: _PerAxis | None = None,
        *,
        c1: _PerAxis | None = None,
        c2: _PerAxis | None = None,
        c3: _PerAxis | None = None,
        cutoff: _PerAxis | None = None,
    ) -> Gains:
        """Gains with K1 = wn^2, K2 = 2 zeta wn (wn in rad/s; defaults 5 rad/s and 1); the
        observer gains and cut-offs as given, or the paper's."""
    @staticmethod
    def tune(
        robot: Robot | None = None,
        dt: float = 0.001,
        *,
        noise: _PerAxis = 0.0,
        latency: float = 0.0,
        torque_limit: float = 1.5,
        ratio: float = 5.0,
        zeta: float = 1.0,
        noise_fraction: float = 0.05,
    ) -> Gains:
        """The closed-form tuning (docs/tuning.md) from the period ``dt`` (s), the robot, the
        measurement noise std (m, m, rad), the uncompensated latency (s) and the wheel-torque
        limit (N m): ``wo = ratio wn``, C1 = 2 wo, C2 = wo^2, cut-off wo, C3 from the noise and
        the force limit, K1 = wn^2, K2 = 2 zeta wn. The details: :func:`tuning_report`."""
    @property
    def c1(self) -> _F:
        """C1 (1/s)."""
    @property
    def c2(self) -> _F:
        """C2 (1/s^2)."""
    @property
    def c3(self) -> _F:
        """C3 (m/s^2 on x, y; rad/s^2 on theta): the largest |M^-1 Gamma| the observer tracks."""
    @property
    def cutoff(self) -> _F:
        """Butterworth cut-offs (rad/s)."""
    @property
    def k1(self) -> _F:
        """K1 (1/s^2)."""
    @property
    def k2(self) -> _F:
        """K2 (1/s)."""
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> tuple[object, tuple[()], None]: ...

class _Baseline:
    """Methods of the baseline controllers (stub-only base; at run time each class has them)."""

    def step(
        self,
        y: _Vec,
        pos_ref: _Vec,
        vel_ref: _Vec | None = (0.0, 0.0, 0.0),
        acc_ref: _Vec | None = (0.0, 0.0, 0.0),
    ) -> _F:
        """One control period: measured pose ``y`` (m, m, rad), reference position, velocity
        and acceleration; returns tau (N, N, N m), world frame. A non-finite or out-of-range
        measurement is refused (InvalidParameterError): these controllers have no fault policy."""
    def reset(self, y0: _Vec | None = (0.0, 0.0, 0.0), v0: _Vec | None = (0.0, 0.0, 0.0)) -> None:
        """Starts from pose ``y0`` (m, m, rad) moving at ``v0`` (m/s, m/s, rad/s)."""
    def set_applied_force(self, tau: _Vec) -> None:
        """The force actually applied over the period the last step started (N, N, N m)."""
    @property
    def dt(self) -> float:
        """Control period (s)."""
    @property
    def x1_hat(self) -> _F:
        """Position estimate (m, m, rad)."""
    @property
    def x2_hat(self) -> _F:
        """Velocity estimate (m/s, m/s, rad/s)."""
    @property
    def disturbance(self) -> _F:
        """Disturbance estimate (N, N, N m)."""
    @property
    def observer_input(self) -> _F:
        """Innovation of the last step (m, m, rad): the linear ESO's ``y - z1[k|k-1]``, the
        PID's tracking error."""

@final
class LinearAdrc(_Baseline):
    """Linear ADRC: a current-form linear extended state observer (poles of the estimation error
    at ``exp(-observer_bandwidth dt)``) and the law ``tau = M (kp e + kd e' + r'' - z3)`` with
    ``kp = wc^2``, ``kd = 2 wc`` (docs/model.md section 11).

    Parameters
    ----------
    robot : Robot, optional
        The model (``b0 = 1 / M``); default the paper's.
    observer_bandwidth : float or sequence of 3
        w_o (rad/s), below pi / dt.
    controller_bandwidth : float or sequence of 3
        w_c (rad/s), below pi / dt.
    dt : float
        Control period (s).
    """

    def __new__(
        cls,
        robot: Robot | None = None,
        *,
        observer_bandwidth: _PerAxis,
        controller_bandwidth: _PerAxis,
        dt: float | None = 0.001,
    ) -> LinearAdrc: ...
    @property
    def observer_bandwidth(self) -> _F:
        """Observer bandwidth w_o (rad/s)."""
    @property
    def controller_bandwidth(self) -> _F:
        """Closed-loop bandwidth w_c (rad/s)."""
    def __copy__(self) -> LinearAdrc: ...

@final
class Pid(_Baseline):
    """PID with reference feedforward, filtered derivative and back-calculation anti-windup:
    ``tau = M (r'' + kp e + kd (r' - v_f) + ki I)``, gains from one bandwidth w (closed loop
    ``(s + w)^3``: ``kp = 3 w^2``, ``ki = w^3``, ``kd = 3 w``), derivative filter ``1 / (N w)``
    (docs/model.md section 11).

    Parameters
    ----------
    robot : Robot, optional
        The model (M scales the law); default the paper's.
    bandwidth : float or sequence of 3
        w (rad/s); ``kd dt = 3 w dt`` must stay below 2.
    filter_ratio : float
        N of the derivative filter.
    dt : float
        Control period (s).
    """

    def __new__(
        cls,
        robot: Robot | None = None,
        *,
        bandwidth: _PerAxis,
        filter_ratio: float | None = 10.0,
        dt: float | None = 0.001,
    ) -> Pid: ...
    @property
    def gains(self) -> dict[str, _F]:
        """kp (1/s^2), ki (1/s^3), kd (1/s) and derivative_filter (s), per axis."""
    def __copy__(self) -> Pid: ...

@final
class Kinematics:
    """Kinematics (eqs. 1-2) and force allocation; wheel order front_left, front_right,
    rear_left, rear_right (REP-103 body frame)."""

    wheel_names: ClassVar[list[str]]
    def __new__(cls, robot: Robot | None = None) -> Kinematics: ...
    @property
    def jacobian(self) -> _F:
        """J of eq. 1 (4 x 3) without the factor 1/r: wheel_rates = (1/r) J body_twist."""
    @property
    def pseudo_inverse(self) -> _F:
        """J* (3 x 4), the Moore-Penrose pseudo-inverse of (1/r) J (corrected eq. 2)."""
    def wheel_rates(self, body_twist: _Vec) -> _F:
        """Wheel rates (rad/s) of a body twist (m/s, m/s, rad/s)."""
    def body_twist(self, wheel_rates: _Vec) -> _F:
        """Body twist (m/s, m/s, rad/s) of four wheel rates (rad/s), least squares."""
    def wheel_torques(self, tau: _Vec, theta: float | None = 0.0) -> _F:
        """Minimum-norm wheel torques (N m) for a world-frame generalized force (N, N, N m) at
        heading theta (rad)."""
    def generalized_force(self, wheel_torques: _Vec, theta: float | None = 0.0) -> _F:
        """World-frame generalized force (N, N, N m) of 4 wheel torques (N m), by virtual work."""
    @staticmethod
    def world_to_body(v: _Vec, theta: float) -> _F:
        """R(theta)^T v: world components to body components (theta in rad)."""
    @staticmethod
    def body_to_world(v: _Vec, theta: float) -> _F:
        """R(theta) v: body components to world components (theta in rad)."""
    @staticmethod
    def rotation(theta: float) -> _F:
        """R(theta), 3 x 3."""

@final
class Butterworth:
    """Second-order Butterworth low-pass filters of eq. 15, one per axis, discretized by the
    bilinear transform pre-warped at the cut-off (docs/model.md, section 5).

    Parameters
    ----------
    cutoff : float or sequence of 3 floats
        Cut-off w_c (rad/s), each below the Nyquist frequency pi / dt.
    dt : float
        Sample period (s).
    """

    def __new__(cls, cutoff: _PerAxis, dt: float) -> Butterworth: ...
    def step(self, u: _Vec) -> _F:
        """Filter one sample of 3 inputs; returns the 3 outputs."""
    def reset(self) -> None:
        """State back to rest (zero)."""
    @property
    def coefficients(self) -> _F:
        """Shape (3, 5): (b0, b1, b2, a1, a2) per axis, with a0 = 1."""

@final
class Controller:
    """The ADRC loop: observer (eq. 13), Butterworth filter (eq. 15), control law (eq. 17).

    Parameters
    ----------
    robot : Robot, optional
        Nominal model (default: the paper's robot).
    gains : Gains, optional
        Gains (default: ``Gains()``, the library's defaults; the paper's: ``Gains.paper()``).
    dt : float
        Control period (s), default 1e-3.
    observer : {"implicit", "explicit", "boundary"}
        Discretization of the observer (docs/model.md, section 4.1); default "implicit".
        "boundary" is the implicit form with ``sat(e / width)`` instead of ``sign(e)``, the
        layer's width ``BOUNDARY_SIGMAS * noise`` (3 sigma; section 4.2): for noisy poses.
    rejection : bool
        Subtract the disturbance estimate from the control law (default True).
    noise : float or sequence of 3, optional
        Declared standard deviation of the measurement noise (m, m, rad), per axis; sets the
        boundary observer's layer width (required to be zero, i.e. left out, with the others).
    latency : int, optional
        Declared measurement latency in control periods, 0-64 (default: none): the measurement
        of a step is the pose that many periods earlier. The observer runs on it with the force
        sent then, and the law on the pose predicted for now with the nominal model and the
        forces sent since (docs/model.md, section 6.1).
    latency_time : float, optional
        The declared latency in seconds instead, finite, >= 0, at most 64 periods: a whole
        number of periods (within 1e-9 relative) is ``latency``; a fractional one
        ``(d + f) dt``, ``0 < f < 1``, is compensated too, over the partial period with the
        force held in it (section 6.1). Giving both ``latency`` and ``latency_time`` is a
        ValueError.
    torque_limit : float, optional
        Per-wheel torque limit known to the controller (N m; None or inf: none). The force is
        scaled as a whole so that no wheel torque exceeds it (the direction of the generalized
        force kept), the observer takes the scaled force as applied, and the law's position
        term follows a braking curve so that a large saturated step does not overshoot
        (docs/model.md, section 6.2).
    braking : float or sequence of 3, optional
        The deceleration the robot can brake at per axis (m/s^2, m/s^2, rad/s^2), when lower
        than the torque limit allows (wheel traction: a wheel torque beyond it slips); the
        braking curve uses half of the lower of the two. Default: the torque limit's.
    strict : bool
        Raise on an invalid or gated measurement instead of holding (default False).
    dt_min, dt_max : float
        Range of sample intervals used with timestamps or after held steps (s); default dt/2
        and 2 dt; outside it the interval is clamped and flagged.
    innovation_gate : float
        Largest accepted |y - prediction| per axis (m, m, rad); default inf (off).
    shaping_rate, shaping_jerk : float or sequence of 3, optional
        Rate (N/s) and jerk (N/s^2) limits on tau (see :meth:`set_shaping`); default off.

    Not thread-safe: one controller belongs to one loop. Calls from several threads are
    serialized by the GIL (``step_batch`` releases it; a call on the same controller during it
    raises RuntimeError instead of racing).
    """

    def __new__(
        cls,
        robot: Robot | None = None,
        gains: Gains | None = None,
        dt: float | None = 0.001,
        *,
        observer: str | None = "implicit",
        rejection: bool | None = True,
        strict: bool | None = False,
        dt_min: float | None = None,
        dt_max: float | None = None,
        innovation_gate: float | None = None,
        shaping_rate: _PerAxis | None = None,
        shaping_jerk: _PerAxis | None = None,
        noise: _PerAxis | None = None,
        latency: int | None = None,
        latency_time: float | None = None,
        torque_limit: float | None = None,
        braking: _PerAxis | None = None,
    ) -> Controller: ...
    def set_shaping(self, rate: _PerAxis | None = None, jerk: _PerAxis | None = None) -> None:
        """Actuator-signal shaping (the paper's future work 3): rate (N/s; N m/s on theta) and
        jerk (N/s^2; N m/s^2) limits on tau, per axis; None or inf turns a limit off. The
        shaped force is what :meth:`step` returns and what the observer takes as applied."""
    @property
    def shaping_rate(self) -> _F:
        """Rate limits on tau (N/s, N/s, N m/s); inf: off."""
    @property
    def shaping_jerk(self) -> _F:
        """Jerk limits on tau (N/s^2, N/s^2, N m/s^2); inf: off."""
    def step(
        self,
        y: _Vec | None,
        pos_ref: _Vec,
        vel_ref: _Vec | None = (0.0, 0.0, 0.0),
        acc_ref: _Vec | None = (0.0, 0.0, 0.0),
        *,
        t: float | None = None,
    ) -> _F:
        """One control period: measured pose y (m, m, rad), reference position (m, m, rad),
        velocity (m/s, m/s, rad/s, default 0) and acceleration (m/s^2, m/s^2, rad/s^2, default 0).
        Returns the generalized force tau (N, N, N m), world frame, to hold until the next step.

        ``y`` may be None or hold NaN/inf (a sensor dropout): the observer and filter are left
        untouched, the last output is returned and :attr:`status` says so (``strict=True``
        raises instead). ``t`` is the measurement's timestamp (s): the interval to the previous
        accepted one is the observer's step, clamped to [dt_min, dt_max] (flagged); a timestamp
        that is not after the previous one raises InvalidParameterError."""
    def step_into(
        self,
        out: NDArray[np.float64],
        y: _Vec | None,
        pos_ref: _Vec,
        vel_ref: _Vec | None = (0.0, 0.0, 0.0),
        acc_ref: _Vec | None = (0.0, 0.0, 0.0),
        *,
        t: float | None = None,
    ) -> None:
        """:meth:`step` writing tau (N, N, N m) into ``out`` (a contiguous, writeable float64
        array of shape (3,)) instead of allocating a new array: the cheapest call in a loop."""
    def step_batch(
        self,
        y: ArrayLike,
        pos_ref: ArrayLike,
        vel_ref: ArrayLike | None = None,
        acc_ref: ArrayLike | None = None,
    ) -> _F:
        """One :meth:`step` per row of (N, 3) arrays (measurements and reference, e.g. a logged
        run), in Rust with the GIL released; returns tau, shape (N, 3) (N, N, N m)."""
    def reset(
        self,
        y0: _Vec | None = (0.0, 0.0, 0.0),
        v0: _Vec | None = None,
        *,
        full: bool | None = False,
    ) -> None:
        """Bumpless reset: the position estimate jumps to y0 (m, m, rad; default 0), the velocity
        estimate to v0 if given (m/s, m/s, rad/s), while the disturbance estimate, the filter
        and the last force are kept, so the output does not jump. ``full=True`` returns to the
        constructed state at y0 and v0 (default 0): filter at rest, no previous force."""
    def set_applied_force(self, tau: _Vec) -> None:
        """Tell the observer the force (N, N, N m) the actuators actually delivered over the
        period the last step started (after saturation): anti-windup. Call it after
        :meth:`step` and before the next one."""
    def set_gains(self, gains: Gains) -> None:
        """New gains while running: the observer state carries over and the disturbance
        estimate does not jump (the filter restarts at the steady state of its output)."""
    def set_policy(
        self,
        *,
        strict: bool | None = None,
        dt_min: float | None = None,
        dt_max: float | None = None,
        innovation_gate: float | None = None,
    ) -> None:
        """Change the fault policy (see docs/reliability.md); arguments left out are kept."""
    def snapshot(self) -> _F:
        """The full state (versioned float64 array) for :meth:`restore` or pickling."""
    def restore(self, state: ArrayLike) -> None:
        """Continue from a :meth:`snapshot`, bit-identically."""
    @staticmethod
    def from_state(state: ArrayLike) -> Controller:
        """A controller from a :meth:`snapshot`."""
    def __reduce__(self) -> tuple[object, tuple[list[float]]]: ...
    @property
    def status(self) -> int:
        """Flags of the last step (0: normal); see :class:`mecanum_adrc.Status`."""
    @property
    def held_steps(self) -> int:
        """Consecutive held steps (0 after an accepted measurement)."""
    @property
    def fault_count(self) -> int:
        """Held steps since construction or the last full reset."""
    @property
    def strict(self) -> bool:
        """Raise instead of holding on an invalid or gated measurement."""
    @property
    def dt_min(self) -> float:
        """Smallest sample interval used (s), default dt / 2."""
    @property
    def dt_max(self) -> float:
        """Largest sample interval used (s), default 2 dt."""
    @property
    def innovation_gate(self) -> float:
        """Largest accepted |y - prediction| per axis (m, m, rad); inf: off (default)."""
    @property
    def robot(self) -> Robot:
        """The nominal robot the controller uses (M and mu of eq. 7)."""
    @property
    def gains(self) -> Gains:
        """The gains in use (observer C1-C3, filter cut-offs, K1, K2)."""
    @property
    def dt(self) -> float:
        """Control period (s)."""
    @property
    def observer(self) -> str:
        """ "implicit", "explicit" or "boundary"."""
    @property
    def noise(self) -> _F:
        """Declared measurement-noise standard deviation (m, m, rad); zero unless declared."""
    @property
    def torque_limit(self) -> float:
        """Per-wheel torque limit known to the controller (N m); inf: none."""
    @property
    def braking_deceleration(self) -> _F:
        """Braking deceleration per axis that the torque limit allows the law's conditioning
        (m/s^2, m/s^2, rad/s^2; docs/model.md, section 6.2)."""
    @property
    def latency(self) -> int:
        """Declared measurement latency, whole control periods (0: none; with a
        ``latency_time`` of ``(d + f) dt``, ``0 <= f < 1``, the d)."""
    @property
    def latency_time(self) -> float:
        """Declared measurement latency (s): ``latency_time`` as given, or ``latency`` times
        ``dt``."""
    @property
    def predicted_pose(self) -> _F:
        """The pose predicted for now from the delayed estimate (m, m, rad), what the law uses
        with a declared latency; ``x1_hat`` without one."""
    @property
    def boundary_width(self) -> _F:
        """Boundary-layer width ``BOUNDARY_SIGMAS * noise`` of the boundary observer (m, m,
        rad); zero with the other observers."""
    @property
    def rejection(self) -> bool:
        """Whether the disturbance estimate is subtracted in the law (eq. 17)."""
    @property
    def x1_hat(self) -> _F:
        """Observer position estimate (m, m, rad)."""
    @property
    def x2_hat(self) -> _F:
        """Observer velocity estimate (m/s, m/s, rad/s)."""
    @property
    def disturbance(self) -> _F:
        """Disturbance estimate Gamma_hat = M C3 LPF(s) of the last step (N, N, N m)."""
    @property
    def observer_input(self) -> _F:
        """Sign term s of the last step, the filter input (dimensionless, in [-1, 1])."""
    @property
    def filter_output(self) -> _F:
        """Butterworth output of the last step (dimensionless)."""
    @property
    def last_force(self) -> _F:
        """tau returned by the last step (N, N, N m)."""
    def __copy__(self) -> Controller: ...

@final
class Disturbance:
    """External disturbance delta(t) (N, N, N m) acting on the plant."""

    @staticmethod
    def none() -> Disturbance: ...
    @staticmethod
    def constant(value: _PerAxis) -> Disturbance:
        """A constant force (N, N, N m)."""
    @staticmethod
    def step(time: float, value: _PerAxis) -> Disturbance:
        """Zero before ``time`` (s), ``value`` (N, N, N m) from then on."""
    @staticmethod
    def sine(amplitude: _PerAxis, omega: _PerAxis, phase: _PerAxis | None = None) -> Disturbance:
        """amplitude sin(omega t + phase) per axis (N; rad/s; rad)."""
    @staticmethod
    def samples(values: ArrayLike) -> Disturbance:
        """Row k of an (N, 3) array (N, N, N m) held over control period k; the last row held."""
    @property
    def kind(self) -> str:
        """ "none", "constant", "step", "sine" or "samples"."""
    def at(self, t: float, k: int | None = 0) -> _F:
        """delta (N, N, N m) at time t (s) in control period k."""

@final
class PaperPlant:
    """The paper's plant (eq. 8): (M + dM) qdd + (mu + dmu) qd = tau + delta(t).

    Parameters
    ----------
    robot : Robot, optional
        Nominal robot (default: the paper's).
    dt : float
        Control period (s), the zero-order-hold interval of tau; default 1e-3.
    mass_error : sequence of 3 floats
        dM (kg, kg, kg m^2), absolute; M + dM must stay > 0.
    friction_error : sequence of 3 floats
        dmu (N s/m, N s/m, N m s/rad), absolute; mu + dmu must stay >= 0.
    disturbance : Disturbance, optional
        delta(t), default none.
    integrator : {"rk4", "semi_implicit_euler"}
    substeps : int
        Integration sub-steps per control period (>= 1), default 10.
    """

    def __new__(
        cls,
        robot: Robot | None = None,
        *,
        dt: float = 0.001,
        mass_error: _Vec | None = None,
        friction_error: _Vec | None = None,
        disturbance: Disturbance | None = None,
        integrator: str = "rk4",
        substeps: int = 10,
    ) -> PaperPlant: ...
    def reset(self, q0: _Vec | None = (0.0, 0.0, 0.0), v0: _Vec | None = (0.0, 0.0, 0.0)) -> None:
        """Pose q0 (m, m, rad) and velocity v0 (m/s, m/s, rad/s), time back to 0."""
    def advance(self, tau: _Vec) -> None:
        """Advance one period dt with tau (N, N, N m) held."""
    def lumped_disturbance(self, tau: _Vec) -> _F:
        """True Gamma = delta - dM qdd - dmu qd (N, N, N m) now, under tau."""
    @property
    def pose(self) -> _F:
        """Pose (m, m, rad)."""
    @property
    def velocity(self) -> _F:
        """Velocity (m/s, m/s, rad/s)."""
    @property
    def time(self) -> float:
        """Time (s): periods advanced since reset times dt."""
    @property
    def dt(self) -> float:
        """Control period (s)."""
    @property
    def robot(self) -> Robot:
        """The nominal robot."""
    @property
    def integrator(self) -> str:
        """The integrator: 'rk4' or 'semi_implicit_euler'."""
    @property
    def substeps(self) -> int:
        """Sub-steps per control period."""

def simulate(
    controller: Controller | LinearAdrc | Pid,
    plant: PaperPlant | WheeledPlant,
    pos: ArrayLike,
    vel: ArrayLike,
    acc: ArrayLike,
    q0: _Vec | None = None,
    anti_windup: bool = True,
) -> dict[str, _F]:
    """Closed-loop run in Rust with the GIL released; use ``mecanum_adrc.simulate``."""

def tuning_report(
    robot: Robot | None = None,
    dt: float = 0.001,
    *,
    noise: _PerAxis = 0.0,
    latency: float = 0.0,
    torque_limit: float = 1.5,
    ratio: float = 5.0,
    zeta: float = 1.0,
    noise_fraction: float = 0.05,
) -> dict[str, object]:
    """The closed-form tuning (docs/tuning.md) with its derivation's quantities: ``gains``
    (:class:`Gains`), ``wn`` and ``wo`` (rad/s, per axis), ``limit`` (per axis "discrete",
    "latency" or "noise": the rule that set wn), ``force_limit`` (N, N, N m), ``tau_noise``
    (predicted std of the force due to the noise, N, N, N m), ``linear`` and ``pid`` (keyword
    arguments of :class:`LinearAdrc` and :class:`Pid` from the same wn and wo)."""

def monte_carlo_trials(
    controller: Controller | LinearAdrc | Pid,
    plant: PaperPlant | WheeledPlant,
    pos: ArrayLike,
    vel: ArrayLike,
    acc: ArrayLike,
    *,
    start: _Vec,
    goal: _Vec,
    held_scale: _PerAxis,
    trials: int,
    seed: int = 0,
    first: int = 0,
    threads: int | None = None,
    mass: float = 0.0,
    inertia: float = 0.0,
    friction: float = 0.0,
    motor: float = 0.0,
    disturbance: _PerAxis | None = None,
    noise: _PerAxis | None = None,
    rolling: float = 0.5,
    ripple: float = 0.5,
    delay: int = 0,
) -> dict[str, _F]:
    """Trials ``first .. first + trials`` of a seeded randomized run, in parallel with the GIL
    released; per-trial metrics. Use ``mecanum_adrc.montecarlo.monte_carlo``."""

@final
class Motor:
    """Physical constants of one DC gear motor (SI units; "motor shaft" is before the gearbox).

    Defaults: the documented class of a 12 V, 47:1, 25 mm gear motor (220 rpm and 0.3 A at no
    load, 5 A and 1.5 N m at stall), derived as in ``Motor.from_datasheet()``
    (docs/plant.md, section 2).

    Parameters
    ----------
    resistance : float
        Armature resistance R (ohm), default V / I_stall = 2.4.
    torque_constant : float
        Kt (N m/A), motor shaft, default 0.01012.
    back_emf_constant : float
        Ke (V s/rad), motor shaft, default 0.01042.
    gear_ratio : float
        G (motor turns per wheel turn), default 47.
    efficiency : float
        Gearbox efficiency eta in (0, 1], applied to the net motor torque in both power
        directions; default 0.65.
    coulomb_friction : float
        tau_c (N m), motor shaft, default 1.52e-3 (half of the no-load loss Kt I_nl).
    viscous_friction : float
        b (N m s/rad), motor shaft, default 1.40e-6 (the other half, at the no-load speed).
    rotor_inertia : float
        J_r (kg m^2), motor shaft, default 3e-7; reflected to the wheel as eta G^2 J_r.
    friction_smoothing : float
        w_eps (rad/s, motor shaft) of the regularized Coulomb law tau_c tanh(w_m / w_eps);
        default 1.
    """

    def __new__(
        cls,
        *,
        resistance: float | None = None,
        torque_constant: float | None = None,
        back_emf_constant: float | None = None,
        gear_ratio: float | None = None,
        efficiency: float | None = None,
        coulomb_friction: float | None = None,
        viscous_friction: float | None = None,
        rotor_inertia: float | None = None,
        friction_smoothing: float | None = None,
    ) -> Motor: ...
    @staticmethod
    def from_datasheet(
        *,
        voltage: float | None = None,
        no_load_speed: float | None = None,
        no_load_current: float | None = None,
        stall_current: float | None = None,
        stall_torque: float | None = None,
        gear_ratio: float | None = None,
        efficiency: float | None = None,
        viscous_fraction: float | None = None,
        rotor_inertia: float | None = None,
        friction_smoothing: float | None = None,
    ) -> Motor:
        """Derive the constants from datasheet values (docs/plant.md, 2.1).

        Parameters
        ----------
        voltage : float
            Rated voltage (V), default 12.
        no_load_speed : float
            No-load speed at the gearbox output (rad/s), default 220 rpm = 23.04 rad/s.
        no_load_current, stall_current : float
            Currents (A), defaults 0.3 and 5.
        stall_torque : float
            Stall torque at the output (N m), default 1.5.
        gear_ratio, efficiency : float
            G (default 47) and eta (default 0.65).
        viscous_fraction : float
            Share of the no-load friction that is viscous, in [0, 1]; default 0.5.
        rotor_inertia : float
            J_r (kg m^2), default 3e-7.
        friction_smoothing : float
            w_eps (rad/s, motor shaft), default 1.

        Returns
        -------
        Motor
            R = V / I_stall, Ke = (V - R I_nl) / (G w_nl),
            Kt = tau_stall / (eta G (I_stall - (1 - f_v) I_nl)), tau_c = (1 - f_v) Kt I_nl,
            b = f_v Kt I_nl / (G w_nl).
        """
    @property
    def resistance(self) -> float:
        """Armature resistance R (ohm)."""
    @property
    def torque_constant(self) -> float:
        """Torque constant Kt (N m/A)."""
    @property
    def back_emf_constant(self) -> float:
        """Back-EMF constant Ke (V s/rad)."""
    @property
    def gear_ratio(self) -> float:
        """Gear ratio G (dimensionless)."""
    @property
    def efficiency(self) -> float:
        """Gearbox efficiency eta (dimensionless)."""
    @property
    def coulomb_friction(self) -> float:
        """Coulomb friction tau_c (N m), motor shaft."""
    @property
    def viscous_friction(self) -> float:
        """Viscous friction b (N m s/rad), motor shaft."""
    @property
    def rotor_inertia(self) -> float:
        """Rotor inertia J_r (kg m^2), motor shaft."""
    @property
    def friction_smoothing(self) -> float:
        """Friction smoothing speed w_eps (rad/s), motor shaft."""
    @property
    def reflected_inertia(self) -> float:
        """eta G^2 J_r (kg m^2): the rotor's inertia seen at the wheel."""
    def no_load_wheel_rate(self, voltage: float) -> float:
        """Steady no-load wheel rate (rad/s) at ``voltage`` (V):
        (Kt V / R - tau_c) / (G (Kt Ke / R + b))."""
    def stall_wheel_torque(self, voltage: float) -> float:
        """Wheel torque at stall (N m) at ``voltage`` (V): eta G (Kt V / R - tau_c)."""
    def wheel_torque(self, voltage: float, wheel_rate: float) -> tuple[float, float]:
        """(wheel torque (N m), armature current (A)) at ``voltage`` (V) and ``wheel_rate``
        (rad/s), rotor inertia excluded."""
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> tuple[object, tuple[()], None]: ...

@final
class Contact:
    """Wheel-ground contact of the Mecanum rollers (docs/plant.md, section 3).

    Parameters
    ----------
    friction : float
        Coulomb coefficient mu_c of the rollers on the ground, default 0.7. The normal load per
        wheel is m g / 4.
    slip_velocity : float
        v_eps (m/s) of the regularized law F = -mu_c N tanh(v_s / v_eps), default 0.01.
    roller_damping : float
        c_r (N s/m): viscous resistance of the free rollers, default 0.25 (no-slip lateral
        damping 8 c_r = 2 N s/m).
    gravity : float
        g (m/s^2), default 9.80665.
    rolling_resistance : float
        c_w (N/N): kinetic rolling resistance of the wheel against its rim speed, default 0.009
        (0 with ``roller_resistance = 0``: off).
    roller_resistance : float
        c_n (N/N): kinetic rolling resistance of the free rollers, default 0.04.
    breakaway : float
        b in [1, 10]: resistance at rest over the kinetic one, default 1.5.
    stribeck_velocity : float
        v_s (m/s) of the fall from breakaway to kinetic resistance, default 0.005.
    presliding : float
        x_0 (m): pre-rolling displacement of the LuGre state, default 5e-4.
    rollers : int
        Rollers per wheel n_r in [1, 64], default 9.
    ripple : float
        Relative ripple a in [0, 0.1) of the rolling radius r (1 + a cos(n_r phi)), default
        0.005 (0: off).
    """

    def __new__(
        cls,
        *,
        friction: float | None = None,
        slip_velocity: float | None = None,
        roller_damping: float | None = None,
        gravity: float | None = None,
        rolling_resistance: float | None = None,
        roller_resistance: float | None = None,
        breakaway: float | None = None,
        stribeck_velocity: float | None = None,
        presliding: float | None = None,
        rollers: int | None = None,
        ripple: float | None = None,
    ) -> Contact: ...
    @staticmethod
    def ideal_rollers() -> Contact:
        """The first model's contact: no rolling resistance, no ripple."""
    @property
    def friction(self) -> float:
        """Contact friction coefficient mu_c (dimensionless)."""
    @property
    def slip_velocity(self) -> float:
        """Slip-velocity smoothing v_eps (m/s)."""
    @property
    def roller_damping(self) -> float:
        """Roller damping c_r (N s/m)."""
    @property
    def gravity(self) -> float:
        """Gravity g (m/s^2)."""
    @property
    def rolling_resistance(self) -> float:
        """Rolling resistance c_w of the wheels (N/N)."""
    @property
    def roller_resistance(self) -> float:
        """Rolling resistance c_n of the rollers (N/N)."""
    @property
    def breakaway(self) -> float:
        """Breakaway ratio b (dimensionless)."""
    @property
    def stribeck_velocity(self) -> float:
        """Stribeck velocity v_s (m/s)."""
    @property
    def presliding(self) -> float:
        """Pre-rolling distance x_0 (m)."""
    @property
    def rollers(self) -> int:
        """Rollers per wheel n_r."""
    @property
    def ripple(self) -> float:
        """Ripple amplitude a (fraction of the radius)."""
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> tuple[object, tuple[()], None]: ...

@final
class Sensors:
    """Sensors of the wheeled plant (docs/plant.md, section 4); noise from the plant's seed.

    Parameters
    ----------
    source : {"odometry_imu", "tracker", "odometry"}
        Pose measurement: encoders for x, y rotated by the IMU yaw, IMU for theta (the paper's
        sensors; the default, as in ``Config`` and the CLI); external tracker for x, y plus IMU
        yaw; dead reckoning from the encoders alone.
    tracker_noise : float
        Standard deviation of the tracker's x and y noise (m), default 5e-4.
    imu_noise : float
        Standard deviation of the IMU yaw noise (rad), default 5e-4.
    imu_bias : float
        Constant IMU yaw bias (rad), default 1e-3.
    encoder_counts : int
        Encoder counts per wheel revolution, default 2256 (48 per motor turn times 47).
    speed_window : int
        Periods over which the driver's speed estimate differences the counts, default 10.
    delay : int
        Delay of the pose measurement in whole control periods, default 0.
    """

    def __new__(
        cls,
        *,
        source: str = "odometry_imu",
        tracker_noise: float | None = None,
        imu_noise: float | None = None,
        imu_bias: float | None = None,
        encoder_counts: int | None = None,
        speed_window: int | None = None,
        delay: int | None = None,
    ) -> Sensors: ...
    @staticmethod
    def ideal() -> Sensors:
        """Noise-free tracker and IMU, no delay, 2^30 counts per turn, one-period window."""
    @property
    def source(self) -> str:
        """ "tracker", "odometry" or "odometry_imu"."""
    @property
    def tracker_noise(self) -> float:
        """sigma of x and y (m)."""
    @property
    def imu_noise(self) -> float:
        """sigma of the yaw (rad)."""
    @property
    def imu_bias(self) -> float:
        """Yaw bias (rad)."""
    @property
    def encoder_counts(self) -> int:
        """Counts per wheel revolution."""
    @property
    def speed_window(self) -> int:
        """Speed-estimate window (periods)."""
    @property
    def delay(self) -> int:
        """Measurement delay (periods)."""
    @property
    def encoder_step(self) -> float:
        """Angle quantization step 2 pi / encoder_counts (rad)."""
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> tuple[object, tuple[()], None]: ...

@final
class Multipliers:
    """Multipliers of the true plant's parameters for robustness runs (1 = nominal, each > 0).

    The controller and the motor driver's inverse model keep the nominal values, so these are
    the model errors the loop must absorb. ``efficiency`` times the motor's efficiency must stay
    <= 1 (checked by ``WheeledPlant``).

    Parameters
    ----------
    mass, yaw_inertia, wheel_inertia, rotor_inertia : float
        m (also the normal loads), Ip, Iw and J_r.
    contact_friction, roller_damping : float
        mu_c and c_r.
    resistance, torque_constant, back_emf_constant, motor_friction, efficiency : float
        R, Kt, Ke, (tau_c, b) and eta.
    rolling_resistance, ripple : float
        (c_w, c_n) and the ripple amplitude (the product must stay below 0.1).
    """

    def __new__(
        cls,
        *,
        mass: float = 1.0,
        yaw_inertia: float = 1.0,
        wheel_inertia: float = 1.0,
        rotor_inertia: float = 1.0,
        contact_friction: float = 1.0,
        roller_damping: float = 1.0,
        resistance: float = 1.0,
        torque_constant: float = 1.0,
        back_emf_constant: float = 1.0,
        motor_friction: float = 1.0,
        efficiency: float = 1.0,
        rolling_resistance: float = 1.0,
        ripple: float = 1.0,
    ) -> Multipliers: ...
    @property
    def mass(self) -> float:
        """Multiplier of the true mass (dimensionless, 1 = nominal)."""
    @property
    def yaw_inertia(self) -> float:
        """Multiplier of the true yaw inertia Ip (dimensionless, 1 = nominal)."""
    @property
    def wheel_inertia(self) -> float:
        """Multiplier of the true wheel inertia Iw (dimensionless, 1 = nominal)."""
    @property
    def rotor_inertia(self) -> float:
        """Multiplier of the true rotor inertia J_r (dimensionless, 1 = nominal)."""
    @property
    def contact_friction(self) -> float:
        """Multiplier of the true contact friction mu_c (dimensionless, 1 = nominal)."""
    @property
    def roller_damping(self) -> float:
        """Multiplier of the true roller damping c_r (dimensionless, 1 = nominal)."""
    @property
    def resistance(self) -> float:
        """Multiplier of the true armature resistance R (dimensionless, 1 = nominal)."""
    @property
    def torque_constant(self) -> float:
        """Multiplier of the true torque constant Kt (dimensionless, 1 = nominal)."""
    @property
    def back_emf_constant(self) -> float:
        """Multiplier of the true back-EMF constant Ke (dimensionless, 1 = nominal)."""
    @property
    def motor_friction(self) -> float:
        """Multiplier of the true motor friction (tau_c and b) (dimensionless, 1 = nominal)."""
    @property
    def efficiency(self) -> float:
        """Multiplier of the true gearbox efficiency eta (dimensionless, 1 = nominal)."""
    @property
    def rolling_resistance(self) -> float:
        """Multiplier of the rolling resistance (dimensionless, 1 = nominal)."""
    @property
    def ripple(self) -> float:
        """Multiplier of the roller ripple (dimensionless, 1 = nominal)."""
    def __eq__(self, value: object, /) -> bool: ...
    def __reduce__(self) -> tuple[object, tuple[()], None]: ...

@final
class WheeledPlant:
    """A wheel-level Mecanum plant (docs/plant.md): rigid body with the world/body rotation,
    four wheel spin states, DC gear motors behind a battery-limited driver, friction-limited
    45-degree roller contact, encoders, tracker or odometry, IMU, measurement delay.

    Each period the driver turns the world-frame force tau into wheel torques (minimum-norm
    allocation at the measured heading), then into voltages with the inverse motor model
    V = R i + Ke G w_hat, i = (tau_w / (eta G) + f_c friction(G w_hat)) / Kt, at the encoder speed
    estimate w_hat, clipped to +-battery_voltage, and held while the integrator advances
    ``substeps`` sub-steps (docs/plant.md, 6).

    Parameters
    ----------
    robot : Robot, optional
        Nominal robot (default: the paper's): geometry, m, Ip, Iw; its M and mu define
        ``lumped_disturbance``.
    dt : float
        Control period (s), default 1e-3.
    motor : Motor, optional
        Nominal motor of each wheel (default ``Motor()``).
    contact : Contact, optional
        Default ``Contact()``.
    sensors : Sensors, optional
        Default ``Sensors()``.
    multipliers : Multipliers, optional
        True-plant parameter multipliers, default all 1.
    battery_voltage : float
        V_b (V), default 12.
    friction_compensation : bool
        The driver adds a fraction of the nominal motor friction to the current demand (default
        True).
    compensation_fraction : float
        That fraction f_c in [0, 1], default 0.5: the lowest true/nominal motor-friction ratio
        of the Monte-Carlo range, so that the driver never over-compensates
        (docs/heading-loss.md).
    integrator : str
        "rosenbrock" (default): the linearly implicit ROS2, L-stable, one sub-step per period by
        default; or "rk4": the first formulation, classical RK4 with explicit sub-steps.
    substeps : int, optional
        Sub-steps per period; None: the integrator's default (``DEFAULT_WHEELED_SUBSTEPS`` = 1
        for "rosenbrock", ``DEFAULT_WHEELED_RK4_SUBSTEPS`` = 10 for "rk4"). With "rk4" rejected
        when too few for the stiffness of the contact and friction laws.
    seed : int
        Seed of the sensor noise (0 <= seed < 2^64), default 0; ``reset`` restarts the stream.

    Raises
    ------
    InvalidParameterError
        A parameter out of its domain; the message names it.
    """

    def __new__(
        cls,
        robot: Robot | None = None,
        *,
        dt: float = 0.001,
        motor: Motor | None = None,
        contact: Contact | None = None,
        sensors: Sensors | None = None,
        multipliers: Multipliers | None = None,
        battery_voltage: float | None = 12.0,
        friction_compensation: bool = True,
        compensation_fraction: float | None = 0.5,
        integrator: str | None = "rosenbrock",
        substeps: int | None = None,
        seed: int | None = 0,
    ) -> WheeledPlant: ...
    def reset(self, q0: _Vec | None = (0.0, 0.0, 0.0), v0: _Vec | None = (0.0, 0.0, 0.0)) -> None:
        """Pose q0 (m, m, rad), world velocity v0 (m/s, m/s, rad/s) with the wheels rolling
        without slip; time, encoders, odometry, delay line and noise back to their start."""
    def advance(self, tau: _Vec) -> _F:
        """One period with the generalized force tau (N, N, N m, world) demanded; returns the
        force the driver reports as applied (N, N, N m): tau itself unless a motor saturates."""
    def advance_voltages(self, voltages: _Vec) -> None:
        """One period with four armature voltages (V) held, clipped to the battery voltage."""
    def measure(self) -> _F:
        """Pose measurement (m, m, rad) of the current period (delayed, noisy)."""
    def lumped_disturbance(self, tau: _Vec) -> _F:
        """Gamma = M qdd + mu qd - tau_applied (N, N, N m) now under tau, with the robot's
        nominal M and mu and the true world acceleration."""
    @property
    def pose(self) -> _F:
        """True pose (m, m, rad)."""
    @property
    def velocity(self) -> _F:
        """True world velocity (m/s, m/s, rad/s)."""
    @property
    def time(self) -> float:
        """Time (s): periods advanced since reset times dt."""
    @property
    def dt(self) -> float:
        """Control period (s)."""
    @property
    def robot(self) -> Robot:
        """The nominal robot (the controller's model)."""
    @property
    def motor(self) -> Motor:
        """Nominal motor (the driver's model)."""
    @property
    def true_motor(self) -> Motor:
        """The plant's motor: nominal times the multipliers."""
    @property
    def contact(self) -> Contact:
        """Nominal wheel-ground contact."""
    @property
    def sensors(self) -> Sensors:
        """Sensor configuration."""
    @property
    def multipliers(self) -> Multipliers:
        """Multipliers of the true plant's parameters (1 = nominal)."""
    @property
    def battery_voltage(self) -> float:
        """V_b (V)."""
    @property
    def friction_compensation(self) -> bool:
        """Whether the driver compensates the modelled motor friction."""
    @property
    def integrator(self) -> str:
        """The integrator: "rosenbrock" (linearly implicit ROS2) or "rk4"."""
    @property
    def substeps(self) -> int:
        """Sub-steps per control period."""
    @property
    def seed(self) -> int:
        """Seed of the measurement noise."""
    @property
    def wheel_angle(self) -> _F:
        """True wheel angles (rad), shape (4,), order front_left, front_right, rear_left,
        rear_right."""
    @property
    def wheel_rate(self) -> _F:
        """True wheel rates (rad/s), shape (4,)."""
    @property
    def encoder_angle(self) -> _F:
        """Quantized wheel angles counts * 2 pi / encoder_counts (rad), shape (4,)."""
    @property
    def encoder_counts(self) -> NDArray[np.int64]:
        """Encoder counts floor(angle / step), shape (4,)."""
    @property
    def wheel_speed_estimate(self) -> _F:
        """The driver's wheel speed estimate (rad/s), shape (4,)."""
    @property
    def odometry(self) -> _F:
        """Dead-reckoned pose from the encoders (m, m, rad), whatever the pose source."""
    @property
    def slip(self) -> _F:
        """Current slip speed along each roller axis ((J nu)_i - r phi'_i) / sqrt 2 (m/s)."""
    @property
    def wheel_voltage(self) -> _F:
        """Armature voltages of the last period (V), shape (4,)."""
    @property
    def wheel_current(self) -> _F:
        """Armature currents, mean over the last period (A), shape (4,)."""
    @property
    def wheel_slip(self) -> _F:
        """Slip speeds, mean over the last period (m/s), shape (4,)."""
    @property
    def top_speed(self) -> float:
        """Steady speed along x with all motors at the battery voltage (m/s)."""
    @property
    def slip_acceleration(self) -> float:
        """Largest acceleration along x or y without slip, mu_c g / sqrt 2 (m/s^2)."""
    @property
    def traction_limit(self) -> float:
        """mu_c N per wheel (N)."""
    @property
    def equivalent_inertia(self) -> _F:
        """No-slip equivalent M of eq. 9 (kg, kg, kg m^2): m + 4 I / r^2, Ip + 4 d^2 I / r^2
        with I = Iw + eta G^2 J_r + the speed-estimate lag term (docs/plant.md, 5)."""
    @property
    def equivalent_friction(self) -> _F:
        """No-slip equivalent viscous friction, body frame (N s/m, N s/m, N m s/rad)."""
    @property
    def effective_wheel_inertia(self) -> float:
        """Iw + eta G^2 J_r (kg m^2)."""
    @property
    def lag_inertia(self) -> float:
        """Apparent extra wheel inertia of the speed-estimate lag (kg m^2)."""
    def equivalent_robot(self) -> Robot:
        """The controller's nominal Robot from this plant's no-slip equivalent model
        (docs/plant.md 5.1), computed from the NOMINAL parameters (multipliers at 1): mass,
        geometry and yaw inertia as ``robot``, ``wheel_inertia = effective_wheel_inertia +
        lag_inertia`` (kg m^2), ``friction = equivalent_friction``; its ``inertia`` is
        ``equivalent_inertia``."""
