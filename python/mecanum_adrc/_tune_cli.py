"""The command line of the numeric tuner: ``mecanum-adrc tune`` (registered by cli.py).

The tuner itself is :func:`mecanum_adrc.tuning.tune` (docs/tuning.md, section 7); this module
turns the flags into its arguments, and ``--sensor KEY=VALUE`` into a sensor set.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from . import _core
from ._dask import backend_arguments, dask_requested
from ._io import atomic_write_text
from .config import (
    PLANTS,
    PROFILE_ORDER,
    SENSOR_KEYS,
    SENSORS,
    SensorConfig,
    default_config,
    load_config,
    make_sensors,
)
from .exceptions import InvalidParameterError
from .tuning import (
    AGGREGATES,
    DEFAULT_PARAMETERS,
    GAIN_PARAMETERS,
    OPTIMIZERS,
    PARAMETERS,
    PARAMETRIZATIONS,
    Cost,
    tune,
)

__all__ = ["add_parser", "run_cli", "sensor_set"]


#: The ``--sensor KEY=VALUE`` keys: ``source`` (the preset) and the ``[sensors]`` parameters,
#: with their types.
_SENSOR_KEYS: dict[str, type] = {"source": str} | {
    k: int if k in ("encoder_counts", "speed_window", "delay") else float for k in SENSOR_KEYS
}


def sensor_set(name: str, items: Sequence[str]) -> _core.Sensors:
    """The sensor set ``name`` (one of :data:`~mecanum_adrc.config.SENSORS`) with the fields of
    ``items`` (``"KEY=VALUE"``, the keyword arguments of :class:`Sensors`) changed; one-line
    errors naming ``--sensor``."""
    fields: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or key not in _SENSOR_KEYS:
            raise InvalidParameterError(
                f"--sensor: {item!r} is not KEY=VALUE with KEY one of {list(_SENSOR_KEYS)}"
            )
        try:
            fields[key] = _SENSOR_KEYS[key](text.strip())
        except ValueError:
            raise InvalidParameterError(
                f"--sensor {key}: not {'an integer' if _SENSOR_KEYS[key] is int else 'a number'}"
                f": {text.strip()!r}"
            ) from None
    preset = fields.pop("source", name)  # a source given: that preset, else the named one
    return make_sensors(preset, SensorConfig(**fields))


def add_parser(sub: Any) -> None:
    """The ``tune`` subcommand's arguments."""
    t = sub.add_parser(
        "tune",
        help="numeric tuning: gains minimizing a simulated cost over Monte-Carlo robots",
        description="Differential evolution or optuna's TPE (seeded) over the bandwidth "
        "parameters or the gains themselves (docs/tuning.md, section 7), each candidate run on "
        "the same seeded Monte-Carlo trials on one or more plants (the worst plant's cost, or "
        "the mean); prints the best gains, the per-plant costs and the cost history, optionally "
        "writes them as JSON and as a TOML config.",
    )
    t.add_argument("--config", type=Path, help="TOML file with robot, gains and options")
    t.add_argument(
        "--plant",
        metavar="PLANTS",
        help=f"plant model, or several comma-separated ({','.join(PLANTS)}; default: the "
        "configuration's); mujoco needs mecanum-adrc[mujoco]",
    )
    t.add_argument(
        "--aggregate",
        choices=AGGREGATES,
        default="max",
        help="how the costs on several plants combine (default max: the worst plant)",
    )
    t.add_argument("--sensors", choices=SENSORS, help="sensor set of the wheeled/MuJoCo plants")
    t.add_argument(
        "--sensor",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="change a field of the sensor set (repeatable): "
        f"{', '.join(_SENSOR_KEYS)}; e.g. --sensors tracker --sensor tracker_noise=5e-5 "
        "--sensor imu_bias=0 --sensor delay=2 (the paper plant gets the tracker's noise and "
        "delay)",
    )
    t.add_argument("--profile", default="cubic", choices=PROFILE_ORDER, help="reference profile")
    t.add_argument(
        "--parametrization",
        choices=tuple(PARAMETRIZATIONS),
        default="bandwidth",
        help="bandwidth (wn, ratio, cutoff_factor, zeta) or the gains themselves (default "
        "bandwidth)",
    )
    t.add_argument(
        "--params",
        type=lambda s: tuple(x.strip() for x in s.split(",") if x.strip()),
        default=None,
        help=f"comma-separated subset of the parametrization's parameters: {','.join(PARAMETERS)}"
        f" (default {','.join(DEFAULT_PARAMETERS)}), or {','.join(GAIN_PARAMETERS)} (default "
        "all)",
    )
    t.add_argument("--split-theta", action="store_true", help="separate parameters for theta")
    t.add_argument(
        "--include-baseline",
        action="store_true",
        help="start from the configuration's gains (in the first population): the result is "
        "never worse than them",
    )
    t.add_argument(
        "--optimizer",
        choices=OPTIMIZERS,
        default="de",
        help="de: SciPy's differential evolution (default); optuna: optuna's TPE sampler",
    )
    t.add_argument(
        "--noise",
        type=float,
        nargs=3,
        default=(0.0, 0.0, 0.0),
        metavar=("X", "Y", "T"),
        help="declared measurement noise std for C3 of the bandwidth parametrization (m, m, rad)",
    )
    t.add_argument("--torque-limit", type=float, default=Cost.torque_limit, help="N m per wheel")
    t.add_argument(
        "--trials", type=int, default=8, help="trials per candidate and plant (default 8)"
    )
    t.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    t.add_argument("--maxiter", type=int, default=10, help="generations (default 10)")
    t.add_argument("--popsize", type=int, default=6, help="population per parameter (default 6)")
    t.add_argument("--duration", type=float, help="duration T of the move (s)")
    t.add_argument(
        "--threads",
        type=int,
        help="local threads (worker processes on the MuJoCo plant; default: one per core)",
    )
    backend_arguments(t)
    t.add_argument("--json", type=Path, help="write the result as JSON")
    t.add_argument("--toml", type=Path, help="write the configuration with the best gains")
    t.add_argument("--quiet", action="store_true", help="print nothing but errors")


def run_cli(args: Any) -> int:
    """Run ``mecanum-adrc tune``."""
    t0 = time.perf_counter()
    cfg = load_config(args.config) if args.config is not None else default_config()
    exp_kw = {k: getattr(args, k) for k in ("sensors", "duration") if getattr(args, k) is not None}
    cfg = dataclasses.replace(cfg, experiment=dataclasses.replace(cfg.experiment, **exp_kw))
    sensors = sensor_set(cfg.experiment.sensors, args.sensor) if args.sensor else None
    dask = dask_requested(args)

    def show(gen: int, best: float) -> None:
        print(f"generation {gen}: best cost {best:.6g}", flush=True)

    result = tune(
        cfg,
        profile=args.profile,
        plants=args.plant,
        aggregate=args.aggregate,
        parametrization=args.parametrization,
        parameters=args.params,
        split_theta=args.split_theta,
        include_baseline=args.include_baseline,
        noise=tuple(args.noise),
        sensors=sensors,
        trials=args.trials,
        seed=args.seed,
        optimizer=args.optimizer,
        maxiter=args.maxiter,
        popsize=args.popsize,
        cost=Cost(torque_limit=args.torque_limit),
        backend="dask" if dask else "local",
        workers=args.workers if dask else args.threads,
        scheduler=args.scheduler,
        progress=None if args.quiet else show,
    )
    if args.json is not None:
        atomic_write_text(args.json, result.to_json() + "\n")
    if args.toml is not None:
        atomic_write_text(args.toml, result.to_toml())
    if not args.quiet:
        print(result.format_table())
        print(f"({time.perf_counter() - t0:.1f} s)")
    return 0
