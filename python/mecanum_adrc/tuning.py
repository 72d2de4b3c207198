"""Numeric tuning: the gains that minimize a simulated cost, robustly over Monte-Carlo robots.

:func:`tune` searches a few parameters of the bandwidth parametrization (docs/tuning.md):

==================  ============================================================  =============
``wn``              closed-loop bandwidth (rad/s): K1 = wn^2, K2 = 2 zeta wn      2 .. 60, log
``ratio``           observer bandwidth over wn: wo = ratio wn, C1 = 2 wo,         2 .. 10
                    C2 = wo^2
``cutoff_factor``   disturbance filter cut-off over wo                            0.1 .. 2, log
``zeta``            damping ratio                                                 0.5 .. 2
==================  ============================================================  =============

with C3 from the closed form (:meth:`Gains.tune`: the declared ``noise`` and the torque limit).
With ``split_theta`` the heading gets its own copy of each parameter. Every candidate runs the
same ``trials`` Monte-Carlo trials (seeded from ``(seed, i)``: common random numbers) of one
profile of the experiment's move, through :func:`mecanum_adrc.sweep.evaluate_points` (local
threads, or Dask); the optimizer is SciPy's differential evolution with a fixed seed, its
population evaluated as one batch. Same arguments, same seed: the same result, bit for bit.

The cost (:class:`Cost`) of one trial, on the **true** pose::

    J = (rmse_x + rmse_y) / (2 rmse_scale) + rmse_theta / theta_scale
        + overshoot * max(Mp_x, Mp_y)                        [Mp in %]
        + effort * T_peak / torque_limit
        + penalty * (excess(V_peak / voltage_limit) + excess(slip_peak / slip_limit)
                     + excess(T_peak / torque_limit)),       excess(u) = max(0, u - 1)^2

with ``T_peak = r / 4 (peak |Fx| + peak |Fy| + peak |Ftheta| / d)``, a bound on the largest wheel
torque of the minimum-norm allocation (the motor current is the torque over the torque
constant, so the torque constraint is the current constraint); a trial that fails (a
non-finite metric, or the sanity bounds of docs/heading-loss.md) or a candidate outside the
discrete stability region costs ``failure``. The cost of a candidate is the mean over the
trials. The wheel metrics (voltage, slip) are zero on the paper plant.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core, _validate
from ._io import atomic_write_text
from ._sweep_design import Design, point_objects
from .config import (
    PLANTS,
    PROFILE_ORDER,
    SENSORS,
    Config,
    default_config,
    dump_config,
    load_config,
)
from .exceptions import InvalidParameterError, MecanumAdrcError
from .labels import AXES
from .montecarlo import FAILURE_BOUNDS, Randomization
from .sweep import evaluate_points

__all__ = ["PARAMETERS", "Cost", "TuneResult", "tune"]

#: The parameters the tuner may vary: (low, high, log scale).
PARAMETERS: dict[str, tuple[float, float, bool]] = {
    "wn": (2.0, 60.0, True),
    "ratio": (2.0, 10.0, False),
    "cutoff_factor": (0.1, 2.0, True),
    "zeta": (0.5, 2.0, False),
}
DEFAULT_PARAMETERS: tuple[str, ...] = ("wn", "ratio", "cutoff_factor")
_FIXED = {"wn": 5.0, "ratio": 5.0, "cutoff_factor": 1.0, "zeta": 1.0}


@dataclass(frozen=True)
class Cost:
    """Weights and limits of the cost (module docstring). Units: m, rad, %, N m, V, m/s."""

    rmse_scale: float = 1e-3
    theta_scale: float = 1e-3
    overshoot: float = 1.0
    effort: float = 0.01
    torque_limit: float = 1.5
    voltage_limit: float = 11.0
    slip_limit: float = 0.02
    penalty: float = 100.0
    failure: float = 1e3

    def validate(self) -> None:
        """Each field a positive real (weights may be zero); one-line error naming it."""
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if f.name in ("rmse_scale", "theta_scale", "torque_limit", "voltage_limit"):
                _validate.positive(v, f"cost.{f.name}")
            elif f.name == "slip_limit":
                _validate.positive(v, f"cost.{f.name}", "m/s")
            else:
                _validate.non_negative(v, f"cost.{f.name}")

    def of_trials(self, cols: Mapping[str, np.ndarray], robot: _core.Robot) -> np.ndarray:
        """The cost of each trial from the metric columns of
        :func:`mecanum_adrc.sweep.evaluate_points`."""
        rmse = (cols["rmse_x"] + cols["rmse_y"]) / (2 * self.rmse_scale)
        rmse = rmse + cols["rmse_theta"] / self.theta_scale
        mp = np.maximum(cols["overshoot_pct_x"], cols["overshoot_pct_y"])
        torque = (
            robot.wheel_radius
            / 4
            * (
                cols["peak_abs_tau_x"]
                + cols["peak_abs_tau_y"]
                + cols["peak_abs_tau_theta"] / robot.d
            )
        )
        t = torque / self.torque_limit

        def excess(u: np.ndarray) -> np.ndarray:
            return np.maximum(0.0, u - 1.0) ** 2

        pen = excess(cols["peak_voltage"] / self.voltage_limit)
        pen = pen + excess(cols["peak_wheel_slip"] / self.slip_limit) + excess(t)
        j = rmse + self.overshoot * mp + self.effort * t + self.penalty * pen
        failed = ~np.isfinite(j) | (cols["max_abs_error_theta"] > FAILURE_BOUNDS["theta_error"])
        for a in AXES:
            failed |= np.abs(cols[f"final_error_{a}"]) > FAILURE_BOUNDS["final_error"]
        return np.where(failed, self.failure, j)


@dataclass(frozen=True)
class TuneResult:
    """The outcome of :func:`tune`.

    Attributes
    ----------
    gains : Gains
        The best candidate's gains.
    values : dict of str to float
        Its parameters (``wn``, ``ratio``, ... ; ``<name>_theta`` with ``split_theta``).
    cost : float
        Its cost (mean over the trials).
    baseline_cost : float
        The cost of the configuration's own gains on the same trials.
    history : list of float
        The best cost after each generation (the initial population first).
    evaluations : list of (dict, float)
        Every candidate evaluated, in order, with its cost.
    config : Config
        The configuration with the best gains (:meth:`to_toml` writes it).
    """

    gains: _core.Gains
    values: dict[str, float]
    cost: float
    baseline_cost: float
    history: list[float]
    evaluations: list[tuple[dict[str, float], float]] = field(repr=False)
    config: Config = field(repr=False)

    def to_dict(self) -> dict[str, Any]:
        """Plain data: the gains, values, costs and history (JSON-ready)."""
        g = self.gains
        return {
            "schema": "mecanum-adrc/tune/1",
            "gains": {k: getattr(g, k).tolist() for k in ("c1", "c2", "c3", "cutoff", "k1", "k2")},
            "values": dict(self.values),
            "cost": self.cost,
            "baseline_cost": self.baseline_cost,
            "history": list(self.history),
            "evaluations": len(self.evaluations),
        }

    def to_json(self) -> str:
        """:meth:`to_dict` as JSON."""
        return json.dumps(self.to_dict(), indent=2, allow_nan=False)

    def to_toml(self) -> str:
        """The configuration with the best gains, as a TOML file for ``--config``."""
        return dump_config(self.config)

    def format_table(self) -> str:
        """The best gains per axis and the costs, as text."""
        g = self.gains
        rows: list[tuple[str, ...]] = [("", *AXES)]
        units = {"c1": "1/s", "c2": "1/s^2", "c3": "m/s^2", "cutoff": "rad/s"}
        units |= {"k1": "1/s^2", "k2": "1/s"}
        for k, u in units.items():
            rows.append((f"{k} ({u})", *(f"{x:.5g}" for x in getattr(g, k))))
        w = [max(len(r[i]) for r in rows) for i in range(4)]
        lines = ["  ".join(c.rjust(w[i]) for i, c in enumerate(r)) for r in rows]
        vals = ", ".join(f"{k} = {v:.4g}" for k, v in self.values.items())
        lines.append(f"parameters: {vals}")
        lines.append(f"cost {self.cost:.6g} (the configuration's gains: {self.baseline_cost:.6g})")
        return "\n".join(lines)


def _names(parameters: Sequence[str], split_theta: bool) -> list[str]:
    out = list(parameters)
    if split_theta:
        out += [f"{p}_theta" for p in parameters]
    return out


def _point(values: Mapping[str, float], c3: np.ndarray) -> dict[str, float]:
    """The sweep point (``gains.<gain>_<axis>`` fields) of one candidate."""
    point: dict[str, float] = {}
    for i, a in enumerate(AXES):

        def get(p: str, axis: str = a) -> float:
            if axis == "theta" and f"{p}_theta" in values:
                return float(values[f"{p}_theta"])
            return float(values.get(p, _FIXED[p]))

        wn, wo = get("wn"), get("ratio") * get("wn")
        point[f"gains.k1_{a}"] = wn * wn
        point[f"gains.k2_{a}"] = 2 * get("zeta") * wn
        point[f"gains.c1_{a}"] = 2 * wo
        point[f"gains.c2_{a}"] = wo * wo
        point[f"gains.c3_{a}"] = float(c3[i])
        point[f"gains.cutoff_{a}"] = get("cutoff_factor") * wo
    return point


def _baseline_point(g: _core.Gains) -> dict[str, float]:
    return {
        f"gains.{k}_{a}": float(getattr(g, k)[i])
        for k in ("c1", "c2", "c3", "cutoff", "k1", "k2")
        for i, a in enumerate(AXES)
    }


def tune(
    config: Config | None = None,
    *,
    profile: str = "cubic",
    parameters: Sequence[str] = DEFAULT_PARAMETERS,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    split_theta: bool = False,
    noise: Any = 0.0,
    trials: int = 8,
    seed: int = 0,
    maxiter: int = 10,
    popsize: int = 6,
    cost: Cost | None = None,
    randomization: Randomization | None = None,
    backend: str = "local",
    workers: int | None = None,
    client: Any = None,
    progress: Callable[[int, float], None] | None = None,
) -> TuneResult:
    """Minimize :class:`Cost` over the gains (module docstring).

    Parameters
    ----------
    config : Config, optional
        Robot, controller options, the move, the plant ("paper" or "wheeled") and sensors;
        its gains are the baseline (default: the embedded configuration, the paper's gains).
    profile : str
        The reference profile of the move (one of ``PROFILE_ORDER``; default "cubic").
    parameters : sequence of str
        Which of :data:`PARAMETERS` vary (the others stay at wn 5, ratio 5, cut-off factor 1,
        zeta 1).
    bounds : mapping, optional
        ``{name: (low, high)}`` overriding :data:`PARAMETERS`' ranges.
    split_theta : bool
        Give the heading its own copy of each parameter.
    noise : float or 3 floats
        Declared measurement noise (m, m, rad) for C3 (:meth:`Gains.tune`).
    trials : int
        Monte-Carlo trials per candidate (>= 1).
    seed : int
        Seed of the trials and of the optimizer.
    maxiter, popsize : int
        Differential evolution's generations and population size per parameter; the budget is
        ``popsize * len(parameters) * (maxiter + 1)`` candidates.
    cost : Cost, optional
        Weights and limits (default :class:`Cost()`).
    randomization : Randomization, optional
        What varies between trials (default :class:`Randomization()`, the project's).
    backend, workers, client
        As :func:`mecanum_adrc.sweep.sweep` (local threads by default, or Dask).
    progress : callable, optional
        ``progress(generation, best_cost)`` after each generation.

    Returns
    -------
    TuneResult

    Raises
    ------
    InvalidParameterError, InvalidTypeError
        A bad argument, one line naming it.
    """
    try:
        from scipy.optimize import differential_evolution  # type: ignore[import-untyped]
    except ImportError:  # pragma: no cover - depends on the environment
        raise InvalidParameterError(
            "tune: needs scipy (pip install 'mecanum-adrc[tune]')"
        ) from None
    cfg = (
        default_config()
        if config is None
        else _validate.instance(config, "config", Config, "a Config")
    )
    if cfg.experiment.plant not in ("paper", "wheeled"):
        raise InvalidParameterError(
            "plant: the tuner runs the core's plants 'paper' and 'wheeled', got "
            f"{cfg.experiment.plant!r}"
        )
    _validate.option(profile, "profile", PROFILE_ORDER)
    _validate.instance(parameters, "parameters", (list, tuple), "a list of parameter names")
    if not parameters:
        raise InvalidParameterError("parameters: empty (nothing to tune)")
    for p in parameters:
        _validate.option(p, "parameters", tuple(PARAMETERS))
    if len(set(parameters)) != len(parameters):
        raise InvalidParameterError(f"parameters: repeated names in {list(parameters)}")
    split_theta = _validate.flag(split_theta, "split_theta")
    ranges = {p: PARAMETERS[p] for p in parameters}
    _validate.instance(bounds or {}, "bounds", Mapping, "a mapping of name to (low, high)")
    for name, b in (bounds or {}).items():
        _validate.instance(b, f"bounds.{name}", (list, tuple), "a (low, high) pair")
        if len(b) != 2:
            raise _validate.value_error(f"bounds.{name}", "a (low, high) pair", tuple(b))
        if name not in ranges:
            raise InvalidParameterError(f"bounds: {name!r} is not among the tuned parameters")
        lo = _validate.positive(b[0], f"bounds.{name}")
        hi = _validate.positive(b[1], f"bounds.{name}")
        if not lo < hi:
            raise _validate.value_error(f"bounds.{name}", "(low, high) with low < high", tuple(b))
        ranges[name] = (lo, hi, ranges[name][2])
    trials = _validate.count(trials, "trials", 1)
    seed = _validate.count(seed, "seed", 0, 2**32 - 1)
    maxiter = _validate.count(maxiter, "maxiter", 0)
    popsize = _validate.count(popsize, "popsize", 1)
    cost = Cost() if cost is None else _validate.instance(cost, "cost", Cost, "a Cost")
    cost.validate()
    if progress is not None:
        _validate.function(progress, "progress", "callable as progress(generation, best_cost)")
    rnd = Randomization() if randomization is None else randomization
    _validate.instance(rnd, "randomization", Randomization, "a Randomization")
    _validate.option(backend, "backend", ("local", "dask"))
    c3 = _core.Gains.tune(
        cfg.robot, cfg.controller.dt, noise=noise, torque_limit=cost.torque_limit
    ).c3
    design = Design(
        config=cfg, profile=profile, randomization=rnd, trials=trials, seed=seed, chunk=trials
    )
    names = _names(parameters, split_theta)
    spans = [ranges[n.removesuffix("_theta")] for n in names]

    def values_of(x: np.ndarray) -> dict[str, float]:
        return {
            n: float(math.exp(v) if log else v)
            for n, v, (_, _, log) in zip(names, x, spans, strict=True)
        }

    evaluations: list[tuple[dict[str, float], float]] = []

    def costs(points: list[dict[str, float]]) -> list[float]:
        ok, out = [], [cost.failure] * len(points)
        for i, p in enumerate(points):
            try:
                point_objects(design, p)
                ok.append(i)
            except MecanumAdrcError:
                pass  # outside the stability region: the failure cost
        cols = evaluate_points(
            design, [points[i] for i in ok], backend=backend, workers=workers, client=client
        )
        for i, c in zip(ok, cols, strict=True):
            out[i] = float(np.mean(cost.of_trials(c, cfg.robot)))
        return out

    history: list[float] = []

    def batch(_func: Any, xs: Any) -> list[float]:
        xs = [np.asarray(x, dtype=float) for x in xs]
        vals = [values_of(x) for x in xs]
        js = costs([_point(v, c3) for v in vals])
        evaluations.extend(zip(vals, js, strict=True))
        history.append(min(history[-1] if history else math.inf, *js))
        if progress is not None:
            progress(len(history) - 1, history[-1])
        return js

    baseline = costs([_baseline_point(cfg.gains)])[0]
    de_bounds = [(math.log(lo), math.log(hi)) if log else (lo, hi) for lo, hi, log in spans]
    res = differential_evolution(
        lambda x: math.inf,  # never called: the population goes through ``batch``
        de_bounds,
        seed=seed,
        maxiter=maxiter,
        popsize=popsize,
        polish=False,
        tol=0.0,
        updating="deferred",
        workers=batch,
        init="latinhypercube",
    )
    best = values_of(res.x)
    best_point = _point(best, c3)
    best_cfg, _, _ = point_objects(design, best_point)
    return TuneResult(
        gains=best_cfg.gains,
        values=best,
        cost=float(res.fun),
        baseline_cost=baseline,
        history=history,
        evaluations=evaluations,
        config=best_cfg,
    )


# -------------------------------------------------------------------------------------------
# Command line: ``mecanum-adrc tune`` (registered by cli.py)
# -------------------------------------------------------------------------------------------


def add_parser(sub: Any) -> None:
    """The ``tune`` subcommand's arguments."""
    t = sub.add_parser(
        "tune",
        help="numeric tuning: gains minimizing a simulated cost over Monte-Carlo robots",
        description="Differential evolution (seeded) over the bandwidth parameters "
        "(docs/tuning.md), each candidate run on the same seeded Monte-Carlo trials; prints the "
        "best gains and the cost history, optionally writes them as JSON and as a TOML config.",
    )
    t.add_argument("--config", type=Path, help="TOML file with robot, gains and options")
    t.add_argument("--plant", choices=[p for p in PLANTS if p != "mujoco"], help="plant model")
    t.add_argument("--sensors", choices=SENSORS, help="sensor set of the wheeled plant")
    t.add_argument("--profile", default="cubic", choices=PROFILE_ORDER, help="reference profile")
    t.add_argument(
        "--params",
        type=lambda s: tuple(x.strip() for x in s.split(",") if x.strip()),
        default=DEFAULT_PARAMETERS,
        help=f"comma-separated subset of {','.join(PARAMETERS)} (default "
        f"{','.join(DEFAULT_PARAMETERS)})",
    )
    t.add_argument("--split-theta", action="store_true", help="separate parameters for theta")
    t.add_argument(
        "--noise",
        type=float,
        nargs=3,
        default=(0.0, 0.0, 0.0),
        metavar=("X", "Y", "T"),
        help="declared measurement noise std for C3 (m, m, rad)",
    )
    t.add_argument("--torque-limit", type=float, default=Cost.torque_limit, help="N m per wheel")
    t.add_argument("--trials", type=int, default=8, help="trials per candidate (default 8)")
    t.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    t.add_argument("--maxiter", type=int, default=10, help="generations (default 10)")
    t.add_argument("--popsize", type=int, default=6, help="population per parameter (default 6)")
    t.add_argument("--duration", type=float, help="duration T of the move (s)")
    t.add_argument("--threads", type=int, help="local threads (default: one per core)")
    t.add_argument("--json", type=Path, help="write the result as JSON")
    t.add_argument("--toml", type=Path, help="write the configuration with the best gains")
    t.add_argument("--quiet", action="store_true", help="print nothing but errors")


def run_cli(args: Any) -> int:
    """Run ``mecanum-adrc tune``."""
    cfg = load_config(args.config) if args.config is not None else default_config()
    exp_kw = {
        k: getattr(args, k)
        for k in ("plant", "sensors", "duration")
        if getattr(args, k) is not None
    }
    cfg = dataclasses.replace(cfg, experiment=dataclasses.replace(cfg.experiment, **exp_kw))

    def show(gen: int, best: float) -> None:
        print(f"generation {gen}: best cost {best:.6g}", flush=True)

    result = tune(
        cfg,
        profile=args.profile,
        parameters=args.params,
        split_theta=args.split_theta,
        noise=tuple(args.noise),
        trials=args.trials,
        seed=args.seed,
        maxiter=args.maxiter,
        popsize=args.popsize,
        cost=Cost(torque_limit=args.torque_limit),
        workers=args.threads,
        progress=None if args.quiet else show,
    )
    if args.json is not None:
        atomic_write_text(args.json, result.to_json() + "\n")
    if args.toml is not None:
        atomic_write_text(args.toml, result.to_toml())
    if not args.quiet:
        print(result.format_table())
    return 0
