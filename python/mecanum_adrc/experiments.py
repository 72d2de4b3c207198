"""The paper's experiment: step vs trapezoid vs S-curve along the upper-left diagonal.

Section 4 of the paper compares three references for the same move (x and y together towards
the upper left, theta held) under ADRC and reports overshoot Mp % (Table 2) and RMSE (Table 3) per
coordinate. :func:`run_comparison` repeats it on a simulated plant, with the quintic and the
seven-segment jerk-limited profiles as extra rows, and computes every metric of
:mod:`mecanum_adrc.metrics` per profile and axis.

The paper's numbers come from hardware (a dSPACE DS1103 prototype); :data:`PAPER_TABLES` keeps them
for side-by-side printing only. Nothing here is tuned to reproduce them.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core, _validate, metrics
from ._build import make_plant, make_profile, make_reference
from .config import CONTROLLERS, Config, _finite_or_null, default_config, validate_experiment
from .exceptions import InvalidParameterError
from .labels import AXES, LABELS
from .simulation import SimulationResult, simulate

__all__ = [
    "AXES",
    "PAPER_TABLES",
    "ComparisonResult",
    "ProfileRun",
    "JSON_SCHEMA",
    "CONTROLLERS_SCHEMA",
    "controllers_json",
    "default_gains_json",
    "make_plant",
    "make_profile",
    "run_comparison",
    "run_controllers",
    "run_default_gains",
]

JSON_SCHEMA = "mecanum-adrc/compare/1"
#: The document of several controllers side by side (:func:`controllers_json`).
CONTROLLERS_SCHEMA = "mecanum-adrc/compare-controllers/1"

#: The paper's hardware results (Tables 2 and 3): Mp in %, RMSE in m, m, rad.
PAPER_TABLES: dict[str, dict[str, dict[str, float]]] = {
    "overshoot_pct": {
        "step": {"x": 11.07, "y": 7.99, "theta": 4.58},
        "trapezoid": {"x": 8.66, "y": 7.50, "theta": 4.74},
        "cubic": {"x": 4.87, "y": 5.02, "theta": 2.60},
    },
    "rmse": {
        "step": {"x": 0.0011, "y": 3.7086e-4, "theta": 0.0071},
        "trapezoid": {"x": 2.7131e-4, "y": 1.8441e-4, "theta": 0.0044},
        "cubic": {"x": 3.1448e-5, "y": 6.3554e-4, "theta": 0.0630},
    },
}


@dataclass(frozen=True)
class ProfileRun:
    """One profile's closed-loop run and its metrics (per axis x, y, theta)."""

    kind: str
    duration: float
    result: SimulationResult
    metrics: dict[str, np.ndarray]
    extra: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class ComparisonResult:
    """All runs of :func:`run_comparison`, in profile order, of one controller (one of
    :data:`~mecanum_adrc.config.CONTROLLERS`)."""

    config: Config
    runs: dict[str, ProfileRun]
    controller: str = "adrc"

    def table(self, key: str) -> dict[str, dict[str, float]]:
        """``{profile: {axis: value}}`` for one metric key of :data:`metrics.SUMMARY_KEYS`."""
        out = {}
        for kind, run in self.runs.items():
            out[kind] = {a: float(v) for a, v in zip(AXES, run.metrics[key], strict=True)}
        return out

    def to_json(self) -> dict[str, Any]:
        """The numbers in the documented schema (docs/experiment.md); NaN and inf become null."""
        out: dict[str, Any] = {
            "schema": JSON_SCHEMA,
            "config": _finite_or_null(self.config.to_dict()),
            "units": _units(),
            "profiles": self.profiles_json(),
            "paper": PAPER_TABLES,
        }
        return out

    def profiles_json(self) -> dict[str, Any]:
        """The ``profiles`` entry of :meth:`to_json`: per profile its label, duration, metrics
        (per axis) and extra metrics; NaN and inf as None."""

        def clean(x: float) -> float | None:
            return None if not math.isfinite(x) else x

        out: dict[str, Any] = {}
        for kind, run in self.runs.items():
            out[kind] = {
                "label": LABELS[kind],
                "duration": run.duration,
                "metrics": {
                    key: {a: clean(float(v)) for a, v in zip(AXES, vals, strict=True)}
                    for key, vals in run.metrics.items()
                },
                "extra": {k: clean(v) for k, v in run.extra.items()},
            }
        return out

    def dumps(self) -> str:
        """:meth:`to_json` as a JSON string."""
        return json.dumps(self.to_json(), indent=2, allow_nan=False)


def _units() -> dict[str, dict[str, str]]:
    return {k: dict(zip(AXES, u, strict=True)) for k, u in metrics.SUMMARY_UNITS.items()}


def controllers_json(results: dict[str, ComparisonResult]) -> dict[str, Any]:
    """Several controllers' comparisons side by side (schema :data:`CONTROLLERS_SCHEMA`):
    ``config``, ``units``, ``paper`` as in :meth:`ComparisonResult.to_json`, and
    ``controllers``: per controller its ``gains`` (:meth:`Config.baseline_gains`) and its
    ``profiles``, each exactly the ``profiles`` of that controller's single document."""
    first = next(iter(results.values()))
    return {
        "schema": CONTROLLERS_SCHEMA,
        "config": _finite_or_null(first.config.to_dict()),
        "units": _units(),
        "controllers": {
            name: {
                "gains": _finite_or_null(r.config.baseline_gains(name)),
                "profiles": r.profiles_json(),
            }
            for name, r in results.items()
        },
        "paper": PAPER_TABLES,
    }


def _wheel_extra(res: SimulationResult) -> dict[str, float]:
    if res.wheel_voltage is None or res.wheel_current is None or res.wheel_slip is None:
        return {}
    dt = float(res.time[1] - res.time[0]) if len(res.time) > 1 else 0.0
    power = np.sum(res.wheel_voltage * res.wheel_current, axis=1)  # W, electrical, all wheels
    return {
        "peak_wheel_slip": float(np.max(np.abs(res.wheel_slip))),
        "peak_voltage": float(np.max(np.abs(res.wheel_voltage))),
        "peak_current": float(np.max(np.abs(res.wheel_current))),
        "peak_power": float(np.max(power)),
        "electrical_energy": float(np.sum(np.abs(power)) * dt),
    }


#: Float64 values a closed-loop run stores per sample (:class:`SimulationResult`: time, 13
#: arrays of 3, 3 of 4 wheels) plus its reference grid (time and 4 arrays of 3).
RUN_ARRAYS = 1 + 13 * 3 + 3 * 4 + 13


def _check_memory(cfg: Config, copies: int) -> None:
    """Refuse a comparison whose runs would need more than ``MAX_RUN_BYTES`` (4 GiB) of arrays,
    before anything is allocated (every run is kept)."""
    exp = cfg.experiment
    span = max(
        max(exp.duration, make_profile(kind, exp).duration) + exp.settle for kind in exp.profiles
    )
    runs = copies * len(exp.profiles)
    _validate.grid_points(span, cfg.controller.dt, RUN_ARRAYS * runs, "dt, duration and settle")


def run_comparison(
    config: Config | None = None, *, controller: str = "adrc", **plant_options: Any
) -> ComparisonResult:
    """Run every profile of ``config.experiment`` in closed loop and compute the metrics.

    Parameters
    ----------
    config : Config, optional
        Robot, gains, controller options and the experiment (default: the embedded one).
    controller : str
        "adrc" (the paper's, default), "ladrc" or "pid" (:data:`CONTROLLERS`), with the gains
        of :meth:`Config.baseline_gains`; the observer and rejection options apply to "adrc"
        only, actuator shaping too (refused with a baseline).
    **plant_options
        Extra keyword arguments of the plant (e.g. ``disturbance=``, ``mass_error=``).

    Returns
    -------
    ComparisonResult

    Raises
    ------
    InvalidParameterError
        A bad configuration, or runs whose arrays would need more than
        :data:`mecanum_adrc._validate.MAX_RUN_BYTES` (4 GiB): ``samples x`` :data:`RUN_ARRAYS`
        ``x runs x 8`` bytes, with ``samples = (duration + settle) / dt``.

    Notes
    -----
    Each run lasts ``duration + settle`` (the step: the same, so that every metric covers the
    same window), starts at rest at ``start``, and uses a fresh copy of the controller. Overshoot
    of a held axis (theta here) is normalised by :func:`metrics.held_axis_scale`: D for x or y and
    D / d rad for theta, with D the translational displacement and d = d1 + d2.
    """
    cfg = default_config() if config is None else config
    _validate.instance(cfg, "config", Config, "a Config")
    exp = cfg.experiment
    validate_experiment(exp)
    _validate.option(controller, "controller", CONTROLLERS)
    _check_memory(cfg, 2 if exp.shaped else 1)
    plant = make_plant(exp.plant, cfg, **plant_options)
    controllers = {"": _controller(cfg, controller, plant)}
    if exp.shaped:
        shaped = cfg.make_controller(plant)
        shaped.set_shaping(exp.shaping_rate, exp.shaping_jerk)
        controllers["_shaped"] = shaped
    scale = metrics.held_axis_scale(exp.start, exp.goal, cfg.robot.d)
    runs: dict[str, ProfileRun] = {}
    for suffix, ctrl in controllers.items():
        for kind in exp.profiles:
            prof, ref = make_reference(kind, cfg)
            pos, vel, acc = ref.position, ref.velocity, ref.acceleration
            res = simulate(ctrl, plant, pos, vel, acc, q0=exp.start, anti_windup=exp.anti_windup)
            effort: dict[str, Any] = {"tau": res.tau, "qdot": res.velocity}
            summ = metrics.summary(
                res.time, res.pose, res.pos_ref, exp.start, exp.goal, **effort, scale=scale
            )
            runs[kind + suffix] = ProfileRun(
                kind + suffix, prof.duration, res, summ, _wheel_extra(res)
            )
    return ComparisonResult(cfg, runs, controller)


def _controller(cfg: Config, name: str, plant: Any) -> Any:
    """The controller ``name`` of ``cfg``; refused with a baseline when the experiment asks for
    actuator shaping (the ADRC's only)."""
    if cfg.experiment.shaped and name != "adrc":
        raise InvalidParameterError(
            f"controller: actuator shaping (shaping_rate, shaping_jerk) is the ADRC's only, "
            f"not {name!r}'s"
        )
    return cfg.controller_for(name, plant)


def run_controllers(
    config: Config | None = None, controllers: tuple[str, ...] = ("adrc",), **plant_options: Any
) -> dict[str, ComparisonResult]:
    """:func:`run_comparison` for each of ``controllers`` (names of :data:`CONTROLLERS`, in
    order, no repeats), on the same configuration and plant; every controller is built first,
    so a bad name or gain fails before any run."""
    cfg = default_config() if config is None else config
    _validate.instance(cfg, "config", Config, "a Config")
    names = check_controllers(controllers)
    for name in names:
        _controller(cfg, name, None)  # built on the configured robot: checks before any run
    return {name: run_comparison(cfg, controller=name, **plant_options) for name in names}


def run_default_gains(
    config: Config | None = None, **plant_options: Any
) -> ComparisonResult | None:
    """:func:`run_comparison` of the ADRC with the library's default gains (``Gains()``,
    docs/tuning.md) instead of the configuration's, every other option the same; None when the
    configuration's gains are those already. ``compare`` shows it next to the configuration's
    run (by default the paper's gains)."""
    cfg = default_config() if config is None else config
    _validate.instance(cfg, "config", Config, "a Config")
    defaults = _core.Gains()
    if cfg.gains == defaults:
        return None
    return run_comparison(dataclasses.replace(cfg, gains=defaults), **plant_options)


def default_gains_json(result: ComparisonResult) -> dict[str, Any]:
    """The ``default_gains`` entry of compare's JSON documents: the gains (``Gains()``) and the
    ``profiles`` of :func:`run_default_gains`' result, as in :meth:`ComparisonResult.to_json`."""
    return {
        "gains": _finite_or_null(result.config.baseline_gains("adrc")),
        "profiles": result.profiles_json(),
    }


def check_controllers(controllers: Any, name: str = "controllers") -> tuple[str, ...]:
    """``controllers`` as a tuple of names of :data:`CONTROLLERS`: non-empty, no repeats; an
    error naming ``name`` otherwise."""
    _validate.instance(controllers, name, (list, tuple), "a sequence of controller names")
    names = tuple(controllers)
    bad = [c for c in names if c not in CONTROLLERS]
    if bad or not names or len(set(names)) != len(names):
        raise _validate.value_error(
            name, f"distinct names of {', '.join(CONTROLLERS)}", ",".join(map(str, names))
        )
    return names
