"""The objects of an experiment: the profile and the plant its configuration describes.

Shared by :mod:`mecanum_adrc.experiments` (the comparison, which also exports them) and
:mod:`mecanum_adrc.montecarlo` (the randomized trials).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core, _validate, profiles
from .config import PLANTS, PROFILE_ORDER, Config, ExperimentConfig
from .mujoco_plant import MujocoPlant

__all__ = ["make_plant", "make_profile", "make_reference"]


def make_profile(kind: str, exp: ExperimentConfig) -> profiles.Profile:
    """The profile ``kind`` for the experiment's move (see :class:`ExperimentConfig`).

    All timed profiles last ``exp.duration``; trapezoid and jerk-limited reach the cubic's peak
    velocity 1.5 D/T (the jerk-limited one also its peak acceleration 6 D/T^2).

    Raises
    ------
    InvalidTypeError
        ``kind`` is not a string, or ``exp`` not an :class:`ExperimentConfig`.
    InvalidParameterError
        ``kind`` is not one of :data:`~mecanum_adrc.config.PROFILE_ORDER`.
    """
    _validate.option(kind, "kind", PROFILE_ORDER)
    _validate.instance(exp, "exp", ExperimentConfig, "an ExperimentConfig")
    t = exp.duration
    if kind == "step":
        return profiles.step(exp.start, exp.goal)
    if kind == "trapezoid":
        return profiles.trapezoid(
            exp.start, exp.goal, duration=t, accel_fraction=exp.accel_fraction
        )
    if kind in ("cubic", "quintic"):
        return profiles.make(kind, exp.start, exp.goal, duration=t)
    if kind == "jerk_limited":
        delta = np.abs(np.subtract(exp.goal, exp.start))
        scale = float(delta.max())
        # Limits on the axis that moves most; the others are synchronized on the same scaling.
        return profiles.jerk_limited(
            exp.start,
            exp.goal,
            v_max=1.5 * scale / t,
            a_max=6.0 * scale / t**2,
            j_max=72.0 * scale / t**3,
        )
    raise AssertionError(f"unhandled profile kind {kind!r}")  # pragma: no cover


def make_plant(kind: str, config: Config, **options: Any) -> Any:
    """The plant ``kind`` ("wheeled", "paper" or "mujoco") for the configuration's robot and
    period; the wheeled and MuJoCo plants get the configuration's sensor set
    (:meth:`Config.make_sensors`: the preset ``experiment.sensors`` with ``[sensors]``) unless
    ``sensors=`` is given (the MuJoCo plant needs the optional ``mujoco`` package).

    Raises
    ------
    InvalidTypeError, InvalidParameterError
        ``kind`` is not one of :data:`~mecanum_adrc.config.PLANTS` (or not a string), or
        ``config`` is not a :class:`Config`.
    """
    _validate.option(kind, "kind", PLANTS)
    _validate.instance(config, "config", Config, "a Config")
    dt = config.controller.dt
    if kind == "paper":
        return _core.PaperPlant(config.robot, dt=dt, **options)
    if "sensors" not in options:
        options["sensors"] = config.make_sensors()
    if kind == "mujoco":
        return MujocoPlant(config.robot, dt=dt, **options)
    # kind == "wheeled"
    return _core.WheeledPlant(config.robot, dt=dt, **options)


def make_reference(kind: str, config: Config) -> tuple[profiles.Profile, profiles.ProfileSample]:
    """The profile ``kind`` of the configuration's move, and its samples on the control grid
    ``t_k = k dt`` until the end of the move plus the settling time (at least ``duration +
    settle``; s): the reference a closed-loop run tracks."""
    exp = config.experiment
    prof = make_profile(kind, exp)
    t_end = max(exp.duration + exp.settle, prof.duration + exp.settle)
    return prof, profiles.grid(prof, config.controller.dt, t_end=t_end)
