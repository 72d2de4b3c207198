"""Closed-loop simulation: a thin wrapper over the Rust loop that returns a result object."""

from __future__ import annotations

import os
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core, _validate, logs

__all__ = ["SimulationResult", "simulate"]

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


def simulate(
    controller: _core.Controller,
    plant: _core.PaperPlant | _core.WheeledPlant,
    pos: ArrayLike,
    vel: ArrayLike | None = None,
    acc: ArrayLike | None = None,
    *,
    q0: ArrayLike | None = None,
    anti_windup: bool = True,
) -> SimulationResult:
    """Run ``controller`` against ``plant`` over a sampled reference, in Rust with the GIL released.

    Parameters
    ----------
    controller : Controller
        Its robot, gains, period and options are used; the object itself is not modified (the
        run starts from a copy reset at ``q0``).
    plant : PaperPlant or WheeledPlant
        Must have the controller's ``dt``; copied, not modified.
    pos : array_like, shape (N, 3)
        Reference position at t_k = k dt (m, m, rad).
    vel, acc : array_like, shape (N, 3), optional
        Reference velocity (m/s, m/s, rad/s) and acceleration (m/s^2, m/s^2, rad/s^2); zeros if
        omitted.
    q0 : array_like, shape (3,), optional
        Initial pose (m, m, rad), default ``pos[0]``; the robot starts at rest.
    anti_windup : bool
        Tell the controller the force the plant actually delivered when it differs from the
        command (actuator saturation), default True; False models a loop without that feedback.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ShapeError
        An array is not (N, 3) or the arrays differ in length.
    InvalidParameterError
        Non-finite values, or ``plant.dt != controller.dt``.
    InvalidTypeError
        ``controller`` or ``plant`` of the wrong class, or a non-numeric ``pos``.

    Examples
    --------
    >>> import numpy as np
    >>> from mecanum_adrc import Controller, PaperPlant, simulate
    >>> pos = np.tile([-0.1, 0.1, 0.0], (3000, 1))   # a step to the upper left
    >>> res = simulate(Controller(), PaperPlant(), pos, q0=[0.0, 0.0, 0.0])
    >>> bool(np.all(np.abs(res.pose[-1] - pos[-1]) < 1e-3))
    True
    """
    _validate.instance(controller, "controller", _core.Controller, "a Controller")
    plants = (_core.PaperPlant, _core.WheeledPlant)
    _validate.instance(plant, "plant", plants, "a PaperPlant or a WheeledPlant")
    pos_arr = _validate.rows3(pos, "pos")
    zeros = np.zeros_like(pos_arr)
    vel = zeros if vel is None else vel
    acc = zeros if acc is None else acc
    out = _core.simulate(controller, plant, pos_arr, vel, acc, q0, anti_windup)
    return SimulationResult(**out)
