"""Closed-loop simulation: the Rust loop for the core plants, a Python loop for any other plant.

:func:`simulate` runs a :class:`~mecanum_adrc.Controller` against a plant. The core plants
(``PaperPlant``, ``WheeledPlant``) run in Rust with the GIL released; any other object that
implements :class:`PlantProtocol` (a plant written in Python, e.g.
:class:`mecanum_adrc.mujoco_plant.MujocoPlant`) runs through a Python loop with the same order of
operations and returns the same :class:`SimulationResult` (NaN where the plant lacks a signal).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Protocol, cast, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core, _validate, logs
from .exceptions import InvalidParameterError
from .profiles import Profile, ProfileSample, grid

__all__ = ["ClippedWheelTorques", "PlantProtocol", "PlantWrapper", "SimulationResult", "simulate"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class SimulationResult:
    """Everything a closed-loop run records, one row per control step.

    Attributes
    ----------
    time : ndarray, shape (N,)
        t_k = k dt (s).
    pose, velocity : ndarray, shape (N, 3)
        Plant pose (m, m, rad) and velocity (m/s, m/s, rad/s) at t_k.
    pos_ref, vel_ref, acc_ref : ndarray, shape (N, 3)
        The reference that was tracked.
    tau : ndarray, shape (N, 3)
        Generalized force applied over [t_k, t_k + dt) (N, N, N m), world frame.
    gamma, gamma_hat : ndarray, shape (N, 3)
        True lumped disturbance (eq. 9) and its estimate M C3 LPF(s) (N, N, N m).
    x1_hat, x2_hat : ndarray, shape (N, 3)
        Observer estimates after step k (m, m, rad; m/s, m/s, rad/s).
    observer_input : ndarray, shape (N, 3)
        Sign term s_k fed to the Butterworth filter (dimensionless, in [-1, 1]).
    measured : ndarray, shape (N, 3)
        Measurement y_k the controller received (m, m, rad); equals ``pose`` for an exact sensor.
    applied : ndarray, shape (N, 3)
        Generalized force the actuators delivered (N, N, N m); equals ``tau`` without saturation.
    wheel_voltage, wheel_current, wheel_slip : ndarray, shape (N, 4), or None
        Armature voltage (V), current (A) and slip speed (m/s) per wheel (front_left,
        front_right, rear_left, rear_right), for plants that model their wheels; else None.
        A Python plant that provides some of the three but not all gets NaN for the others.
    """

    time: Array
    pose: Array
    velocity: Array
    pos_ref: Array
    vel_ref: Array
    acc_ref: Array
    tau: Array
    gamma: Array
    gamma_hat: Array
    x1_hat: Array
    x2_hat: Array
    observer_input: Array
    measured: Array
    applied: Array
    wheel_voltage: Array | None = None
    wheel_current: Array | None = None
    wheel_slip: Array | None = None

    @property
    def error(self) -> Array:
        """Tracking error pose - pos_ref (m, m, rad), shape (N, 3)."""
        return self.pose - self.pos_ref

    def to_dict(self) -> dict[str, Array]:
        """The arrays by name (a dict of ndarrays, for DataFrames and ``np.savez``); signals the
        plant does not have (None) are left out."""
        items = ((f.name, getattr(self, f.name)) for f in fields(self))
        return {name: value for name, value in items if value is not None}

    def to_parquet(self, path: str | os.PathLike[str]) -> Path:
        """Write the run log as Parquet (needs pyarrow; :func:`mecanum_adrc.logs.write`)."""
        return logs.write(self, path, format="parquet")

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the run log as CSV, floats exact (:func:`mecanum_adrc.logs.write`)."""
        return logs.write(self, path, format="csv")

    def to_mcap(self, path: str | os.PathLike[str]) -> Path:
        """Write the run log as MCAP for Foxglove (needs mcap; :func:`mecanum_adrc.logs.write`)."""
        return logs.write(self, path, format="mcap")


@runtime_checkable
class PlantProtocol(Protocol):
    """What :func:`simulate` needs of a plant written in Python (the core plants have it too).

    A plant owns its control period and its clock. One control period of the loop is::

        y = plant.measure()                     # what the sensors report now (m, m, rad)
        tau = controller.step(y, ref...)        # world-frame generalized force (N, N, N m)
        gamma = plant.lumped_disturbance(tau)   # optional: Gamma of eq. 9 now (N, N, N m)
        applied = plant.advance(tau)            # one period on; the force delivered

    Required members: ``reset``, ``advance``, ``measure``, ``pose``, ``velocity``, ``dt``,
    ``time``. Optional, looked up with ``getattr``: ``lumped_disturbance(tau)`` (else the
    result's ``gamma`` is NaN) and the wheel signals over the last period, properties
    ``wheel_voltage`` (V), ``wheel_current`` (A), ``wheel_slip`` (m/s), each 4 values in the
    order front_left, front_right, rear_left, rear_right (a missing one is NaN; none at all
    gives None in the result).
    """

    @property
    def dt(self) -> float:
        """Control period (s): what one :meth:`advance` integrates over."""
        ...

    @property
    def time(self) -> float:
        """Time since the last :meth:`reset` (s): periods advanced times ``dt``."""
        ...

    @property
    def pose(self) -> Any:
        """True pose (x, y, theta) now (m, m, rad), world frame."""
        ...

    @property
    def velocity(self) -> Any:
        """True velocity now (m/s, m/s, rad/s), world frame."""
        ...

    def reset(self, q0: Any, v0: Any) -> None:
        """Put the plant at pose ``q0`` (m, m, rad) with velocity ``v0`` (m/s, m/s, rad/s) and
        its clock at 0."""
        ...

    def advance(self, tau: Any) -> Any:
        """Hold the world-frame force ``tau`` (N, N, N m) over one period; return the force
        actually delivered (``tau`` itself without saturation; None means ``tau``)."""
        ...

    def measure(self) -> Any:
        """The pose measurement now (m, m, rad): the true pose for an exact sensor."""
        ...


class PlantWrapper:
    """A :class:`PlantProtocol` plant around another one (a core plant or a wrapper): every
    member delegates to ``inner``; a subclass overrides what it changes (the measurement, the
    force delivered). The base for sensor or actuator models written in Python on top of the
    core's physics."""

    def __init__(self, inner: Any) -> None:
        self.inner = inner

    dt = property(lambda self: self.inner.dt, doc="Control period (s).")
    time = property(lambda self: self.inner.time, doc="Time since the last reset (s).")
    pose = property(lambda self: self.inner.pose, doc="True pose (m, m, rad).")
    velocity = property(lambda self: self.inner.velocity, doc="True velocity (m/s, m/s, rad/s).")

    def reset(self, q0: Any, v0: Any) -> None:
        """Reset ``inner`` at pose ``q0`` (m, m, rad), velocity ``v0`` (m/s, m/s, rad/s)."""
        self.inner.reset(q0, v0)

    def measure(self) -> Array:
        """``inner``'s measurement (m, m, rad)."""
        return np.asarray(self.inner.measure(), dtype=float)

    def advance(self, tau: Any) -> Array:
        """One period of ``inner`` under ``tau`` (N, N, N m); the force it delivered."""
        out = self.inner.advance(tau)
        return np.asarray(tau if out is None else out, dtype=float)

    def lumped_disturbance(self, tau: Any) -> Array:
        """``inner``'s Gamma of eq. 9 under ``tau`` (N, N, N m)."""
        return np.asarray(self.inner.lumped_disturbance(tau), dtype=float)


class ClippedWheelTorques(PlantWrapper):
    """Wheel torques clipped one by one at +-``limit`` (N m), at the true heading: the naive
    actuator saturation (docs/model.md section 6.2). ``advance`` turns ``tau`` into the four
    wheel torques with ``inner``'s robot (the paper's if it has none), clips them and delivers
    the generalized force they make, which it returns (fed back by
    ``simulate(..., anti_windup=True)``)."""

    def __init__(self, inner: Any, limit: float) -> None:
        super().__init__(inner)
        self.limit = _validate.positive(limit, "limit", "N m")
        robot = getattr(inner, "robot", None)
        self.kinematics = _core.Kinematics(robot if isinstance(robot, _core.Robot) else None)

    def advance(self, tau: Any) -> Array:
        """One period with the clipped wheel torques; the generalized force delivered."""
        theta = float(self.inner.pose[2])
        kin = self.kinematics
        w = np.clip(kin.wheel_torques(tau, theta), -self.limit, self.limit)
        return super().advance(kin.generalized_force(w, theta))


_CORE_PLANTS = (_core.PaperPlant, _core.WheeledPlant)
_PROTOCOL = ("reset", "advance", "measure", "pose", "velocity", "dt", "time")
_WHEEL_SIGNALS = ("wheel_voltage", "wheel_current", "wheel_slip")


def _reference(
    controller: _core.Controller,
    pos: ArrayLike | Profile | ProfileSample,
    vel: ArrayLike | None,
    acc: ArrayLike | None,
    q0: ArrayLike | None,
    t_end: float | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, ArrayLike | None]:
    """The reference arrays and the start pose (issue 15: a sampled step starts at its goal)."""
    if isinstance(pos, Profile):
        if vel is not None or acc is not None:
            raise InvalidParameterError(
                "vel and acc must be left out when pos is a Profile (it gives them)"
            )
        if t_end is None and pos.duration == 0.0:
            raise InvalidParameterError(
                f"t_end is required for a {pos.kind!r} profile of duration 0 (s): "
                "how long to simulate"
            )
        ref = grid(pos, controller.dt, t_end)
        start = pos.start if q0 is None else q0
        return ref.position, ref.velocity, ref.acceleration, start
    if t_end is not None:
        raise InvalidParameterError("t_end applies only when pos is a Profile")
    if isinstance(pos, ProfileSample):
        if q0 is None:
            # row 0 is the profile at t = 0, which for a step is already the goal: the run would
            # start there and show nothing. The start must be explicit.
            raise InvalidParameterError(
                "q0 is required with a ProfileSample: its first row is the profile at t = 0, "
                "which for a step is the goal, not the start; pass the Profile itself (its "
                "start is used) or q0=profile.start"
            )
        if vel is not None or acc is not None:
            raise InvalidParameterError(
                "vel and acc must be left out when pos is a ProfileSample (it gives them)"
            )
        return pos.position, pos.velocity, pos.acceleration, q0
    pos_arr = _validate.rows3(pos, "pos")
    zeros = np.zeros_like(pos_arr)
    return (
        pos_arr,
        zeros if vel is None else vel,  # type: ignore[return-value]
        zeros if acc is None else acc,  # type: ignore[return-value]
        q0,
    )


def simulate(
    controller: _core.Controller | _core.LinearAdrc | _core.Pid,
    plant: _core.PaperPlant | _core.WheeledPlant | PlantProtocol,
    pos: ArrayLike | Profile | ProfileSample,
    vel: ArrayLike | None = None,
    acc: ArrayLike | None = None,
    *,
    q0: ArrayLike | None = None,
    t_end: float | None = None,
    anti_windup: bool = True,
    log: str | os.PathLike[str] | None = None,
) -> SimulationResult:
    """Run ``controller`` against ``plant`` over a reference.

    A core plant (``PaperPlant``, ``WheeledPlant``) runs in Rust with the GIL released; any
    other :class:`PlantProtocol` object runs through a Python loop with the same order of
    operations (``measure``, ``Controller.step``, ``lumped_disturbance``, ``advance``).

    Parameters
    ----------
    controller : Controller, LinearAdrc or Pid
        Its robot, gains, period and options are used; the object itself is not modified (the
        run starts from a copy reset at ``q0``).
    plant : PaperPlant, WheeledPlant or PlantProtocol
        Must have the controller's ``dt``. A core plant is copied, not modified; a Python plant
        is reset at ``q0`` and driven in place (it holds the final state afterwards).
    pos : array_like of shape (N, 3), Profile or ProfileSample
        Reference position at t_k = k dt (m, m, rad). A :class:`~mecanum_adrc.profiles.Profile`
        is sampled on the controller's grid up to ``t_end`` and gives the velocity and
        acceleration; the run then starts at ``profile.start``. A ``ProfileSample`` gives the
        three arrays and needs ``q0``.
    vel, acc : array_like, shape (N, 3), optional
        Reference velocity (m/s, m/s, rad/s) and acceleration (m/s^2, m/s^2, rad/s^2); zeros if
        omitted. Left out with a Profile or a ProfileSample.
    q0 : array_like, shape (3,), optional
        Initial pose (m, m, rad); the robot starts at rest. Default: ``profile.start`` for a
        Profile, ``pos[0]`` for arrays (a reference that starts where the robot is: for a
        sampled step, whose first row is already the goal, pass the start). Required with a
        ProfileSample.
    t_end : float, optional
        With a Profile: the last reference time (s), default ``profile.duration``; required for
        a step (duration 0).
    anti_windup : bool
        Tell the controller the force the plant actually delivered when it differs from the
        command (actuator saturation), default True; False models a loop without that feedback.
    log : path, optional
        Also write the run log there (:func:`mecanum_adrc.logs.write`), the format by extension:
        ``.parquet`` (pyarrow), ``.csv``, ``.mcap`` (Foxglove; mcap). The extension and the
        format's package are checked before the run.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ShapeError
        An array is not (N, 3) or the arrays differ in length.
    InvalidParameterError
        Non-finite values, ``plant.dt != controller.dt``, a ProfileSample without ``q0``, a step
        Profile without ``t_end``; a ``log`` of unknown extension or whose package (the
        ``logs`` extra) is missing.
    InvalidTypeError
        ``controller`` of the wrong class, a ``plant`` that is neither a core plant nor
        implements :class:`PlantProtocol`, or a non-numeric ``pos``.

    Examples
    --------
    >>> import numpy as np
    >>> from mecanum_adrc import Controller, PaperPlant, profiles, simulate
    >>> step = profiles.step([0.0, 0.0, 0.0], [-0.1, 0.1, 0.0])
    >>> res = simulate(Controller(), PaperPlant(), step, t_end=3.0)   # starts at step.start
    >>> bool(np.all(np.abs(res.pose[-1] - step.goal) < 1e-3))
    True
    """
    _validate.instance(controller, "controller", _CONTROLLERS, "a Controller, LinearAdrc or Pid")
    if log is not None:
        logs.require(logs.format_of(log, name="log"), "log")  # before the run
    result = _run(controller, plant, pos, vel, acc, q0, t_end, anti_windup)
    if log is not None:
        logs.write(result, log)
    return result


def _run(
    controller: Any,
    plant: Any,
    pos: ArrayLike | Profile | ProfileSample,
    vel: ArrayLike | None,
    acc: ArrayLike | None,
    q0: ArrayLike | None,
    t_end: float | None,
    anti_windup: bool,
) -> SimulationResult:
    """:func:`simulate` without the log: the core loop or the Python loop."""
    pos_arr, vel, acc, start = _reference(controller, pos, vel, acc, q0, t_end)
    if isinstance(plant, _CORE_PLANTS):
        q = cast(Any, start)  # read and checked by the binding (its messages name q0)
        out = _core.simulate(controller, plant, pos_arr, vel, acc, q, anti_windup)
        return SimulationResult(**out)
    missing = [n for n in _PROTOCOL if not (hasattr(type(plant), n) or hasattr(plant, n))]
    if missing:
        raise _validate.type_error(
            "plant",
            "a PaperPlant, a WheeledPlant or an object implementing PlantProtocol",
            f"{type(plant).__name__} without {', '.join(missing)}",
        )
    return _python_loop(controller, plant, pos_arr, vel, acc, start, anti_windup)


#: The controllers `simulate` drives (the core's, behind its `Control` trait).
_CONTROLLERS = (_core.Controller, _core.LinearAdrc, _core.Pid)


def _python_loop(
    controller: _core.Controller | _core.LinearAdrc | _core.Pid,
    plant: Any,
    pos: ArrayLike,
    vel: ArrayLike,
    acc: ArrayLike,
    q0: ArrayLike | None,
    anti_windup: bool,
) -> SimulationResult:
    """The closed loop of ``sim::simulate_with`` (crates/adrc-core/src/sim/closed_loop.rs),
    step for step, with a Python plant."""
    p = np.ascontiguousarray(_validate.rows3(pos, "pos"))
    v = np.ascontiguousarray(_validate.rows3(vel, "vel"))
    a = np.ascontiguousarray(_validate.rows3(acc, "acc"))
    for name, arr in (("vel", v), ("acc", a)):
        if arr.shape != p.shape:
            raise _validate.shape_error(name, f"shape {p.shape} like pos", f"shape {arr.shape}")
    for name, arr in (("pos", p), ("vel", v), ("acc", a)):
        _validate.all_finite(arr, name)
    dt = controller.dt
    plant_dt = _validate.real(plant.dt, "plant.dt")
    if not (math.isfinite(plant_dt) and abs(plant_dt - dt) <= 1e-12 * dt):
        raise _validate.value_error("plant.dt", f"equal to the controller's dt = {dt} s", plant_dt)
    start = p[0].copy() if q0 is None else _validate.vector(q0, "q0")
    ctrl = controller.__copy__()
    zero = np.zeros(3)
    if isinstance(ctrl, _core.Controller):
        ctrl.reset(start, zero, full=True)
    else:
        ctrl.reset(start, zero)
    plant.reset(start, zero)
    n = p.shape[0]
    rec = {name: np.full((n, 3), np.nan) for name in _N3}
    time = np.empty(n)
    gamma_of = getattr(plant, "lumped_disturbance", None)
    wheels = [w for w in _WHEEL_SIGNALS if hasattr(type(plant), w) or hasattr(plant, w)]
    wheel_rec = {name: np.full((n, 4), np.nan) for name in wheels}
    pose, measured, velocity = rec["pose"], rec["measured"], rec["velocity"]
    taus, gammas, applied_rec = rec["tau"], rec["gamma"], rec["applied"]
    gamma_hat, x1, x2, s_in = rec["gamma_hat"], rec["x1_hat"], rec["x2_hat"], rec["observer_input"]
    for k in range(n):
        q = plant.pose
        y = plant.measure()
        tau = ctrl.step(y, p[k], v[k], a[k])
        time[k] = plant.time
        pose[k] = q
        measured[k] = y
        velocity[k] = plant.velocity
        taus[k] = tau
        if gamma_of is not None:
            gammas[k] = gamma_of(tau)
        gamma_hat[k] = ctrl.disturbance
        x1[k] = ctrl.x1_hat
        x2[k] = ctrl.x2_hat
        s_in[k] = ctrl.observer_input
        applied = plant.advance(tau)
        if applied is None:
            applied = tau
        else:
            applied = np.asarray(applied, dtype=np.float64)
            if anti_windup and not np.array_equal(applied, tau):
                ctrl.set_applied_force(applied)
        applied_rec[k] = applied
        for name in wheels:
            wheel_rec[name][k] = getattr(plant, name)
    extra: dict[str, Any] = dict.fromkeys(_WHEEL_SIGNALS)
    if wheels:
        extra = {name: wheel_rec.get(name, np.full((n, 4), np.nan)) for name in _WHEEL_SIGNALS}
    return SimulationResult(
        time=time, pos_ref=p.copy(), vel_ref=v.copy(), acc_ref=a.copy(), **rec, **extra
    )


_N3 = (
    "pose",
    "velocity",
    "tau",
    "gamma",
    "gamma_hat",
    "x1_hat",
    "x2_hat",
    "observer_input",
    "measured",
    "applied",
)
