"""Type stubs of the Rust extension ``mecanum_adrc._core`` (hand-written, checked by stubtest)."""

from collections.abc import Sequence
from typing import ClassVar, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "__version__",
    "Butterworth",
    "Controller",
    "Disturbance",
    "Gains",
    "Kinematics",
    "PaperPlant",
    "Robot",
    "monte_carlo_trials",
    "simulate",
]

__version__: str

_Vec = Sequence[float] | NDArray[np.floating]
_PerAxis = float | Sequence[float] | NDArray[np.floating]
_F = NDArray[np.float64]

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
        """d1 (m)."""
    @property
    def d2(self) -> float:
        """d2 (m)."""
    @property
    def d(self) -> float:
        """Lever arm d = d1 + d2 (m)."""
    @property
    def platform_inertia(self) -> float:
        """Ip (kg m^2)."""
    @property
    def wheel_inertia(self) -> float:
        """Iw (kg m^2)."""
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

    Each argument is a float (same on every axis) or a sequence of 3. Defaults: the paper's
    C1 = 250 1/s, C2 = 15 1/s^2, C3 = 2.5 m/s^2, cut-offs (17.5, 25, 20) rad/s, and
    K1 = 25 1/s^2, K2 = 10 1/s (wn = 5 rad/s, zeta = 1; not in the paper).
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
    def from_bandwidth(
        wn: _PerAxis | None = None,
        zeta: _PerAxis | None = None,
        *,
        c1: _PerAxis | None = None,
        c2: _PerAxis | None = None,
        c3: _PerAxis | None = None,
        cutoff: _PerAxis | None = None,
    ) -> Gains:
        """Gains with K1 = wn^2, K2 = 2 zeta wn (wn in rad/s; defaults 5 rad/s and 1)."""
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
    def wheel_torques(self, tau: _Vec, theta: float = 0.0) -> _F:
        """Minimum-norm wheel torques (N m) for a world-frame generalized force (N, N, N m) at
        heading theta (rad)."""
    def generalized_force(self, wheel_torques: _Vec, theta: float = 0.0) -> _F:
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
        Gains (default: ``Gains()``).
    dt : float
        Control period (s), default 1e-3.
    observer : {"implicit", "explicit"}
        Discretization of the observer (docs/model.md, section 4.1); default "implicit".
    rejection : bool
        Subtract the disturbance estimate from the control law (default True).
    """

    def __new__(
        cls,
        robot: Robot | None = None,
        gains: Gains | None = None,
        dt: float = 0.001,
        *,
        observer: str = "implicit",
        rejection: bool = True,
    ) -> Controller: ...
    def step(
        self,
        y: _Vec,
        pos_ref: _Vec,
        vel_ref: _Vec | None = None,
        acc_ref: _Vec | None = None,
    ) -> _F:
        """One control period: measured pose y (m, m, rad), reference position (m, m, rad),
        velocity (m/s, m/s, rad/s, default 0) and acceleration (m/s^2, m/s^2, rad/s^2, default 0).
        Returns the generalized force tau (N, N, N m), world frame, to hold until the next step."""
    def step_into(
        self,
        out: NDArray[np.float64],
        y: _Vec,
        pos_ref: _Vec,
        vel_ref: _Vec | None = None,
        acc_ref: _Vec | None = None,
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
    def reset(self, y0: _Vec | None = None, v0: _Vec | None = None) -> None:
        """Observer at pose y0 (m, m, rad; default 0) with velocity v0 (default 0), filter at
        rest, no previous force."""
    @property
    def robot(self) -> Robot: ...
    @property
    def gains(self) -> Gains: ...
    @property
    def dt(self) -> float:
        """Control period (s)."""
    @property
    def observer(self) -> str:
        """ "implicit" or "explicit"."""
    @property
    def rejection(self) -> bool: ...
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
    def at(self, t: float, k: int = 0) -> _F:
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
    def reset(self, q0: _Vec | None = None, v0: _Vec | None = None) -> None:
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
    def dt(self) -> float: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def integrator(self) -> str: ...
    @property
    def substeps(self) -> int: ...

def simulate(
    controller: Controller,
    plant: PaperPlant,
    pos: ArrayLike,
    vel: ArrayLike,
    acc: ArrayLike,
    q0: _Vec | None = None,
) -> dict[str, _F]:
    """Closed-loop run in Rust with the GIL released; use ``mecanum_adrc.simulate``."""

def monte_carlo_trials(
    controller: Controller,
    plant: PaperPlant,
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
    disturbance: _PerAxis | None = None,
    noise: _PerAxis | None = None,
) -> dict[str, _F]:
    """Trials ``first .. first + trials`` of a seeded randomized run, in parallel with the GIL
    released; per-trial metrics. Use ``mecanum_adrc.montecarlo.monte_carlo``."""
