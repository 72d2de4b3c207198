"""Numeric tuning: the gains that minimize a simulated cost, robustly over Monte-Carlo robots and
over one or more plant models.

:func:`tune` searches a few parameters of one of two parametrizations (docs/tuning.md, section 7).
The **bandwidth** one (``parametrization="bandwidth"``, the default):

==================  ============================================================  =============
``wn``              closed-loop bandwidth (rad/s): K1 = wn^2, K2 = 2 zeta wn      2 .. 60, log
``ratio``           observer bandwidth over wn: wo = ratio wn, C1 = 2 wo,         2 .. 10
                    C2 = wo^2
``cutoff_factor``   disturbance filter cut-off over wo                            0.1 .. 2, log
``zeta``            damping ratio                                                 0.5 .. 2
==================  ============================================================  =============

with C3 from the closed form (:meth:`Gains.tune`: the declared ``noise`` and the torque limit);
the parameters not tuned stay at wn 5, ratio 5, cut-off factor 1, zeta 1. The **gains** one
(``parametrization="gains"``): the gains themselves, each on a log scale, so that any gain set
is in the search space (the paper's observer, C1 = 250 and C2 = 15, is not in the bandwidth
one's, which has C2 = (C1 / 2)^2):

==================  ============================================================  =============
``k1``, ``k2``      the law's gains (1/s^2, 1/s)                                  1 .. 1e4,
                                                                                  1 .. 400
``cutoff``          the disturbance filter's cut-off (rad/s)                      5 .. 1000
``c1``, ``c2``      the observer's gains (1/s, 1/s^2)                             10 .. 1500,
                                                                                  1 .. 1e5
``c3_xy``           C3 of x and y (m/s^2)                                         0.5 .. 1e4
``c3_theta``        C3 of theta (rad/s^2)                                         0.5 .. 1e4
==================  ============================================================  =============

the gains not tuned keep the configuration's values. With ``split_theta`` the heading gets its
own copy of each parameter (``<name>_theta``; C3 has its own already). ``include_baseline``
puts the configuration's own gains into the first population (it must be in the search space),
so that the reported best is never worse than them.

Every candidate runs the same ``trials`` Monte-Carlo trials (seeded from ``(seed, i)``: common
random numbers) of one profile of the experiment's move on each of ``plants``, through
:func:`mecanum_adrc.sweep.evaluate_points` (local threads on the core's plants, local processes
on the MuJoCo plant, whose trials are the ones of :func:`mecanum_adrc.montecarlo.monte_carlo`;
or Dask). The optimizer is SciPy's differential evolution (``optimizer="de"``) or optuna's TPE
sampler (``"optuna"``), both seeded, a whole population (one batch of candidates) evaluated at
once. Same arguments, same seed: the same result, bit for bit.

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
discrete stability region costs ``failure``. The cost of a candidate on a plant is the mean over
the trials; over several plants the costs combine by ``aggregate``: ``"max"`` (the default: the
worst plant, a minimax design over the set of models, so that no plant's cost is hidden by
another's) or ``"mean"`` (their arithmetic mean, ``math.fsum`` in the order of ``plants``). The
wheel metrics (voltage, slip) are zero on the paper plant; the voltage also on the MuJoCo one
(torque-driven hubs).
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core, _validate
from ._dask import session
from ._sweep_design import Design, point_objects
from .config import PLANTS, PROFILE_ORDER, Config, default_config, dump_config
from .exceptions import InvalidParameterError, MecanumAdrcError
from .labels import AXES
from .montecarlo import FAILURE_BOUNDS, PYTHON_PLANTS, Randomization
from .sweep import evaluate_points

__all__ = [
    "AGGREGATES",
    "GAIN_PARAMETERS",
    "OPTIMIZERS",
    "PARAMETERS",
    "PARAMETRIZATIONS",
    "Cost",
    "TuneResult",
    "tune",
]

#: The bandwidth parametrization's parameters: (low, high, log scale).
PARAMETERS: dict[str, tuple[float, float, bool]] = {
    "wn": (2.0, 60.0, True),
    "ratio": (2.0, 10.0, False),
    "cutoff_factor": (0.1, 2.0, True),
    "zeta": (0.5, 2.0, False),
}
DEFAULT_PARAMETERS: tuple[str, ...] = ("wn", "ratio", "cutoff_factor")
_FIXED = {"wn": 5.0, "ratio": 5.0, "cutoff_factor": 1.0, "zeta": 1.0}

#: The gains parametrization's parameters (the gains, x and y shared unless noted): (low, high,
#: log scale); units 1/s^2, 1/s, rad/s, 1/s, 1/s^2, m/s^2, rad/s^2.
GAIN_PARAMETERS: dict[str, tuple[float, float, bool]] = {
    "k1": (1.0, 1e4, True),
    "k2": (1.0, 400.0, True),
    "cutoff": (5.0, 1000.0, True),
    "c1": (10.0, 1500.0, True),
    "c2": (1.0, 1e5, True),
    "c3_xy": (0.5, 1e4, True),
    "c3_theta": (0.5, 1e4, True),
}
DEFAULT_GAIN_PARAMETERS: tuple[str, ...] = tuple(GAIN_PARAMETERS)

#: Parametrization name to its parameters and the default subset.
PARAMETRIZATIONS: dict[str, dict[str, tuple[float, float, bool]]] = {
    "bandwidth": PARAMETERS,
    "gains": GAIN_PARAMETERS,
}
_DEFAULTS = {"bandwidth": DEFAULT_PARAMETERS, "gains": DEFAULT_GAIN_PARAMETERS}
#: Parameters that ``split_theta`` copies for the heading.
_SPLIT = {"bandwidth": tuple(PARAMETERS), "gains": ("k1", "k2", "cutoff", "c1", "c2")}
#: The optimizers: SciPy's differential evolution, optuna's TPE sampler.
OPTIMIZERS: tuple[str, ...] = ("de", "optuna")
#: How the costs on several plants combine.
AGGREGATES: tuple[str, ...] = ("max", "mean")
_GAINS = ("c1", "c2", "c3", "cutoff", "k1", "k2")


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
        The best candidate's gains (the configuration's own when ``include_baseline`` and
        nothing did better).
    values : dict of str to float
        Its parameters (``wn``, ``ratio``, ... or ``k1``, ``c3_xy``, ...; ``<name>_theta`` with
        ``split_theta``).
    cost : float
        Its cost: the per-plant costs (each the mean over the trials) combined by ``aggregate``.
    baseline_cost : float
        The cost of the configuration's own gains on the same trials and plants.
    history : list of float
        The best cost after each generation (differential evolution) or round (optuna), the
        initial population first.
    evaluations : list of (dict, float)
        Every candidate evaluated, in order, with its cost.
    config : Config
        The configuration with the best gains (:meth:`to_toml` writes it).
    plants : tuple of str
        The plants judged on, in order.
    aggregate : str
        How their costs combine ("max" or "mean").
    plant_costs, baseline_plant_costs : dict of str to float
        The best candidate's and the configuration's gains' cost on each plant.
    optimizer, parametrization : str
        As given to :func:`tune`.
    """

    gains: _core.Gains
    values: dict[str, float]
    cost: float
    baseline_cost: float
    history: list[float]
    evaluations: list[tuple[dict[str, float], float]] = field(repr=False)
    config: Config = field(repr=False)
    plants: tuple[str, ...] = ("paper",)
    aggregate: str = "max"
    plant_costs: dict[str, float] = field(default_factory=dict)
    baseline_plant_costs: dict[str, float] = field(default_factory=dict)
    optimizer: str = "de"
    parametrization: str = "bandwidth"

    @property
    def improved(self) -> bool:
        """Whether the best candidate costs less than the configuration's own gains."""
        return self.cost < self.baseline_cost

    def to_dict(self) -> dict[str, Any]:
        """Plain data: the gains, values, costs (also per plant) and history (JSON-ready)."""
        g = self.gains
        return {
            "schema": "mecanum-adrc/tune/1",
            "gains": {k: getattr(g, k).tolist() for k in _GAINS},
            "values": dict(self.values),
            "cost": self.cost,
            "baseline_cost": self.baseline_cost,
            "plants": list(self.plants),
            "aggregate": self.aggregate,
            "plant_costs": dict(self.plant_costs),
            "baseline_plant_costs": dict(self.baseline_plant_costs),
            "optimizer": self.optimizer,
            "parametrization": self.parametrization,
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
        """The best gains per axis and the costs (per plant too), as text."""
        g = self.gains
        rows: list[tuple[str, ...]] = [("", *AXES)]
        units = {"c1": "1/s", "c2": "1/s^2", "c3": "m/s^2", "cutoff": "rad/s"}
        units |= {"k1": "1/s^2", "k2": "1/s"}
        for k, u in units.items():
            rows.append((f"{k} ({u})", *(f"{x:.5g}" for x in getattr(g, k))))
        w = [max(len(r[i]) for r in rows) for i in range(4)]
        lines = ["  ".join(c.rjust(w[i]) for i, c in enumerate(r)) for r in rows]
        vals = ", ".join(f"{k} = {v:.4g}" for k, v in self.values.items())
        lines.append(f"parameters ({self.parametrization}): {vals}")

        def per(costs: Mapping[str, float]) -> str:
            if len(self.plants) == 1:
                return ""
            inner = ", ".join(f"{p} {costs[p]:.6g}" for p in self.plants)
            return f" ({self.aggregate} of {inner})"

        lines.append(
            f"cost {self.cost:.6g}{per(self.plant_costs)}; the configuration's gains: "
            f"{self.baseline_cost:.6g}{per(self.baseline_plant_costs)}"
        )
        if not self.improved:
            lines.append("no candidate did better than the configuration's gains")
        return "\n".join(lines)


@dataclass(frozen=True)
class _Space:
    """One tuned parameter: its name, the parametrization's name it copies, range and scale."""

    name: str
    base: str
    low: float
    high: float
    log: bool

    @property
    def theta(self) -> bool:
        """Whether it sets the heading only."""
        return self.name != self.base or self.name == "c3_theta"

    def to_x(self, v: float) -> float:
        return math.log(v) if self.log else v

    def of_x(self, x: float) -> float:
        return float(math.exp(x) if self.log else x)


def _bandwidth_point(values: Mapping[str, float], c3: np.ndarray) -> dict[str, float]:
    """The sweep point (``gains.<gain>_<axis>`` fields) of a bandwidth candidate."""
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


def _gains_point(values: Mapping[str, float], base: _core.Gains) -> dict[str, float]:
    """The sweep point of a gains candidate: the tuned gains, the others ``base``'s."""
    point = _baseline_point(base)
    for a in AXES:
        for g in ("k1", "k2", "cutoff", "c1", "c2"):
            key = f"{g}_theta" if a == "theta" and f"{g}_theta" in values else g
            if key in values:
                point[f"gains.{g}_{a}"] = float(values[key])
        key = "c3_theta" if a == "theta" else "c3_xy"
        if key in values:
            point[f"gains.c3_{a}"] = float(values[key])
    return point


def _baseline_point(g: _core.Gains) -> dict[str, float]:
    return {f"gains.{k}_{a}": float(getattr(g, k)[i]) for k in _GAINS for i, a in enumerate(AXES)}


def _baseline_values(
    parametrization: str,
    spaces: Sequence[_Space],
    g: _core.Gains,
    to_point: Callable[[Mapping[str, float]], dict[str, float]],
) -> dict[str, float]:
    """The parameters of the gains ``g``, checked: the point they give must be ``g`` (to 1e-9
    relative) and each inside its range; else a one-line error naming ``include_baseline``."""
    out: dict[str, float] = {}
    for s in spaces:
        i = 2 if s.theta else 0
        k1, k2, c1 = float(g.k1[i]), float(g.k2[i]), float(g.c1[i])
        if parametrization == "bandwidth":
            wn, wo = math.sqrt(k1), c1 / 2
            v = {
                "wn": wn,
                "zeta": k2 / (2 * wn),
                "ratio": wo / wn,
                "cutoff_factor": float(g.cutoff[i]) / wo,
            }[s.base]
        else:
            v = float(getattr(g, s.base.removesuffix("_xy").removesuffix("_theta"))[i])
        out[s.name] = v
    want, got = _baseline_point(g), to_point(out)
    for key, w in want.items():
        if not math.isclose(got[key], w, rel_tol=1e-9, abs_tol=0.0):
            hint = " (use parametrization='gains')" if parametrization == "bandwidth" else ""
            raise InvalidParameterError(
                f"include_baseline: the configuration's gains are not in the {parametrization} "
                f"parametrization of {[s.name for s in spaces]}: {key} = {w:.6g} would be "
                f"{got[key]:.6g}{hint}"
            )
    for s in spaces:
        if not s.low <= out[s.name] <= s.high:
            raise InvalidParameterError(
                f"include_baseline: {s.name} = {out[s.name]:.6g} of the configuration's gains is "
                f"outside its range [{s.low:.6g}, {s.high:.6g}] (widen it with bounds=)"
            )
    return out


def _plant_names(plants: Any, default: str) -> tuple[str, ...]:
    """``plants`` as a tuple of plant names (a comma-separated string is split), checked."""
    if plants is None:
        return (default,)
    if isinstance(plants, str):
        items = [p.strip() for p in plants.split(",") if p.strip()]
    else:
        _validate.instance(plants, "plants", (list, tuple), "a plant name or a list of them")
        items = list(plants)
    if not items:
        raise InvalidParameterError("plants: empty (no plant to judge the gains on)")
    for p in items:
        _validate.option(p, "plants", PLANTS)
    if len(set(items)) != len(items):
        raise InvalidParameterError(f"plants: repeated names in {items}")
    if "mujoco" in items:
        try:
            importlib.import_module("mujoco")
        except ImportError:
            raise InvalidParameterError(
                "plants: 'mujoco' needs the mujoco package (pip install 'mecanum-adrc[mujoco]')"
            ) from None
    return tuple(items)


def _paper_randomization(rnd: Randomization, sensors: _core.Sensors) -> Randomization:
    """The paper plant's Monte-Carlo measurement for a sensor set: it has no sensor model, so
    the tracker's noise (x, y) and the IMU's (theta) join the Gaussian noise of ``rnd`` (root sum
    of squares, independent errors as on the wheeled plant) and its delay joins ``rnd``'s."""
    if sensors.source != "tracker":
        raise InvalidParameterError(
            "sensors: the paper plant (no sensor model) takes a tracker's noise and delay only; "
            f"source 'tracker' needed, got {sensors.source!r} (leave the paper plant out)"
        )
    base = _validate.vector(rnd.noise, "randomization.noise", 3, finite=False)
    own = np.array([sensors.tracker_noise, sensors.tracker_noise, sensors.imu_noise])
    noise = np.sqrt(base * base + own * own)
    delay = _validate.count(rnd.delay, "randomization.delay") + int(sensors.delay)
    return dataclasses.replace(rnd, noise=(noise[0], noise[1], noise[2]), delay=delay)


def _optuna() -> Any:
    try:
        return importlib.import_module("optuna")
    except ImportError:
        raise InvalidParameterError(
            "optimizer: 'optuna' needs optuna (pip install 'mecanum-adrc[tune]')"
        ) from None


def tune(
    config: Config | None = None,
    *,
    profile: str = "cubic",
    plants: str | Sequence[str] | None = None,
    aggregate: str = "max",
    parametrization: str = "bandwidth",
    parameters: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    split_theta: bool = False,
    include_baseline: bool = False,
    noise: Any = 0.0,
    sensors: _core.Sensors | None = None,
    trials: int = 8,
    seed: int = 0,
    optimizer: str = "de",
    maxiter: int = 10,
    popsize: int = 6,
    cost: Cost | None = None,
    randomization: Randomization | None = None,
    backend: str = "local",
    workers: int | None = None,
    client: Any = None,
    scheduler: str | None = None,
    progress: Callable[[int, float], None] | None = None,
) -> TuneResult:
    """Minimize :class:`Cost` over the gains (module docstring).

    Parameters
    ----------
    config : Config, optional
        Robot, gains, controller options (declared noise, latency, observer), the move and the
        sensors; its gains are the baseline (default: the embedded configuration, the paper's
        gains).
    profile : str
        The reference profile of the move (one of ``PROFILE_ORDER``; default "cubic").
    plants : str or sequence of str, optional
        The plants to judge on ("wheeled", "paper", "mujoco", or several: a list or a
        comma-separated string); default the configuration's ``experiment.plant``. Each runs the
        same trial indices from the same seed. MuJoCo needs the optional ``mujoco`` package.
    aggregate : {"max", "mean"}
        How the per-plant costs combine (module docstring); default "max".
    parametrization : {"bandwidth", "gains"}
        What varies (module docstring); default "bandwidth".
    parameters : sequence of str, optional
        Which of the parametrization's parameters vary (:data:`PARAMETERS`,
        :data:`GAIN_PARAMETERS`); default wn, ratio, cutoff_factor, or every gain.
    bounds : mapping, optional
        ``{name: (low, high)}`` overriding a tuned parameter's range.
    split_theta : bool
        Give the heading its own copy of each parameter.
    include_baseline : bool
        Put the configuration's gains into the first population (differential evolution:
        ``x0``, in place of one Latin-hypercube member; optuna: the first trial) and report
        them when no candidate costs less: the result is then never worse than the baseline.
        The gains must be in the search space (an error otherwise).
    noise : float or 3 floats
        Declared measurement noise (m, m, rad) for the bandwidth parametrization's C3
        (:meth:`Gains.tune`).
    sensors : Sensors, optional
        The robot's pose sensors instead of the configuration's (:meth:`Config.make_sensors`:
        the named set ``experiment.sensors`` with ``[sensors]``' parameters): the wheeled and
        MuJoCo plants measure with them; the paper plant, which has no sensor model, gets their
        noise (tracker x, y, IMU theta; source "tracker" only) and delay on top of the
        randomization's Gaussian noise and delay (:class:`Randomization`). Left out, a
        configuration that sets ``[sensors]`` gives them, so a file means the same here as in
        ``compare`` and ``montecarlo`` (and on the paper plant too).
    trials : int
        Monte-Carlo trials per candidate and plant (>= 1).
    seed : int
        Seed of the trials and of the optimizer.
    optimizer : {"de", "optuna"}
        SciPy's differential evolution (default) or optuna's TPE sampler (seeded; the optional
        extra ``mecanum-adrc[tune]``), asked for one batch of candidates per round.
    maxiter, popsize : int
        Generations (rounds) after the first and population size per parameter; the budget is
        ``max(5, popsize * n) * (maxiter + 1)`` candidates for ``n`` tuned parameters (SciPy's
        population has at least 5 members; optuna's rounds are the same size), each run on
        every plant.
    cost : Cost, optional
        Weights and limits (default :class:`Cost()`).
    randomization : Randomization, optional
        What varies between trials (default :class:`Randomization()`, the project's).
    backend, workers, client, scheduler
        As :func:`mecanum_adrc.sweep.sweep`: local threads by default (worker processes for the
        MuJoCo plant; ``workers`` of them, default one per core), or Dask (``backend="dask"``:
        ``client``, ``scheduler``, or a ``LocalCluster`` of ``workers`` processes started once
        for the whole run).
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
    cfg = (
        default_config()
        if config is None
        else _validate.instance(config, "config", Config, "a Config")
    )
    names = _plant_names(plants, cfg.experiment.plant)
    _validate.option(aggregate, "aggregate", AGGREGATES)
    _validate.option(parametrization, "parametrization", tuple(PARAMETRIZATIONS))
    _validate.option(optimizer, "optimizer", OPTIMIZERS)
    if optimizer == "de":
        try:
            from scipy.optimize import differential_evolution  # type: ignore[import-untyped]
        except ImportError:  # pragma: no cover - depends on the environment
            raise InvalidParameterError(
                "tune: needs scipy (pip install 'mecanum-adrc[tune]')"
            ) from None
    else:
        optuna = _optuna()
    _validate.option(profile, "profile", PROFILE_ORDER)
    table = PARAMETRIZATIONS[parametrization]
    if parameters is None:
        parameters = _DEFAULTS[parametrization]
    _validate.instance(parameters, "parameters", (list, tuple), "a list of parameter names")
    if not parameters:
        raise InvalidParameterError("parameters: empty (nothing to tune)")
    for p in parameters:
        _validate.option(p, "parameters", tuple(table))
    if len(set(parameters)) != len(parameters):
        raise InvalidParameterError(f"parameters: repeated names in {list(parameters)}")
    split_theta = _validate.flag(split_theta, "split_theta")
    include_baseline = _validate.flag(include_baseline, "include_baseline")
    ranges = {p: table[p] for p in parameters}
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
    if sensors is not None:
        _validate.instance(sensors, "sensors", _core.Sensors, "a Sensors")
    elif cfg.sensors.given():
        sensors = cfg.make_sensors()
    _validate.option(backend, "backend", ("local", "dask"))
    if workers is not None:
        workers = _validate.count(workers, "workers", 1)
    if backend == "local" and (client is not None or scheduler is not None):
        raise InvalidParameterError("client/scheduler: only with backend='dask'")

    spaces: list[_Space] = []
    for p in parameters:
        lo, hi, log = ranges[p]
        spaces.append(_Space(p, p, lo, hi, log))
    if split_theta:
        for p in parameters:
            if p in _SPLIT[parametrization]:
                lo, hi, log = ranges[p]
                spaces.append(_Space(f"{p}_theta", p, lo, hi, log))

    if parametrization == "bandwidth":
        c3 = _core.Gains.tune(
            cfg.robot, cfg.controller.dt, noise=noise, torque_limit=cost.torque_limit
        ).c3

        def to_point(values: Mapping[str, float]) -> dict[str, float]:
            return _bandwidth_point(values, c3)

    else:

        def to_point(values: Mapping[str, float]) -> dict[str, float]:
            return _gains_point(values, cfg.gains)

    start = (
        _baseline_values(parametrization, spaces, cfg.gains, to_point) if include_baseline else None
    )

    designs: dict[str, Design] = {}
    for name in names:
        pcfg = cfg if sensors is None else cfg.with_sensors(sensors)
        pcfg = dataclasses.replace(
            pcfg, experiment=dataclasses.replace(pcfg.experiment, plant=name)
        )
        prnd = rnd
        if name == "paper" and sensors is not None:
            prnd = _paper_randomization(rnd, sensors)
        designs[name] = Design(
            config=pcfg,
            profile=profile,
            randomization=prnd,
            trials=trials,
            seed=seed,
            # a Python plant: one task per trial (processes, slow trials); else one Rust call
            chunk=1 if name in PYTHON_PLANTS else trials,
        )
    first = designs[names[0]]

    def combine(per: Mapping[str, float]) -> float:
        vals = [per[n] for n in names]
        return max(vals) if aggregate == "max" else math.fsum(vals) / len(vals)

    def run(dclient: Any) -> TuneResult:
        def costs(points: list[dict[str, float]]) -> list[dict[str, float]]:
            out = [dict.fromkeys(names, cost.failure) for _ in points]
            ok = []
            for i, p in enumerate(points):
                try:
                    point_objects(first, p)
                    ok.append(i)
                except MecanumAdrcError:
                    pass  # outside the stability region: the failure cost on every plant
            for name in names:
                cols = evaluate_points(
                    designs[name],
                    [points[i] for i in ok],
                    backend=backend,
                    workers=workers,
                    client=dclient,
                )
                for i, c in zip(ok, cols, strict=True):
                    out[i][name] = float(np.mean(cost.of_trials(c, cfg.robot)))
            return out

        evaluations: list[tuple[dict[str, float], float]] = []
        per_plant: list[dict[str, float]] = []
        history: list[float] = []

        def batch(vals: list[dict[str, float]]) -> list[float]:
            per = costs([to_point(v) for v in vals])
            js = [combine(c) for c in per]
            evaluations.extend(zip(vals, js, strict=True))
            per_plant.extend(per)
            history.append(min(history[-1] if history else math.inf, *js))
            if progress is not None:
                progress(len(history) - 1, history[-1])
            return js

        base_per = costs([_baseline_point(cfg.gains)])[0]
        baseline = combine(base_per)
        if optimizer == "de":
            _run_de(differential_evolution, spaces, start, batch, seed, maxiter, popsize)
        else:
            _run_optuna(optuna, spaces, start, batch, seed, maxiter, popsize)
        best = min(range(len(evaluations)), key=lambda i: evaluations[i][1])
        values, j = evaluations[best]
        per = per_plant[best]
        if start is not None and baseline <= j:
            # the baseline itself (its member may differ from it in the last bit: exp(log x))
            values, j, per = dict(start), baseline, base_per
            gains = cfg.gains
        else:
            gains = point_objects(first, to_point(values))[0].gains
        exp = cfg.experiment
        if len(names) == 1:
            exp = dataclasses.replace(exp, plant=names[0])
        return TuneResult(
            gains=gains,
            values=dict(values),
            cost=j,
            baseline_cost=baseline,
            history=history,
            evaluations=evaluations,
            config=dataclasses.replace(cfg, gains=gains, experiment=exp),
            plants=names,
            aggregate=aggregate,
            plant_costs=dict(per),
            baseline_plant_costs=dict(base_per),
            optimizer=optimizer,
            parametrization=parametrization,
        )

    if backend == "dask":
        # one client for the whole run (a LocalCluster started once, not per generation)
        with session(client, scheduler, workers) as dclient:
            return run(dclient)
    return run(None)


def _population(popsize: int, n: int) -> int:
    """Candidates per generation: ``popsize`` per parameter, at least 5 (SciPy's smallest
    differential-evolution population; optuna's rounds are the same size)."""
    return max(5, popsize * n)


def _run_de(
    differential_evolution: Any,
    spaces: Sequence[_Space],
    start: Mapping[str, float] | None,
    batch: Callable[[list[dict[str, float]]], list[float]],
    seed: int,
    maxiter: int,
    popsize: int,
) -> None:
    """SciPy's differential evolution (seeded, Latin-hypercube start, no polishing), each
    generation evaluated as one batch."""

    def evaluate(_func: Any, xs: Any) -> list[float]:
        vals = [{s.name: s.of_x(float(v)) for s, v in zip(spaces, x, strict=True)} for x in xs]
        return batch(vals)

    de_bounds = [(s.to_x(s.low), s.to_x(s.high)) for s in spaces]
    kw: dict[str, Any] = {}
    if start is not None:
        kw["x0"] = np.clip([s.to_x(start[s.name]) for s in spaces], *np.array(de_bounds).T)
    differential_evolution(
        lambda x: math.inf,  # never called: the population goes through ``evaluate``
        de_bounds,
        seed=seed,
        maxiter=maxiter,
        popsize=popsize,
        polish=False,
        tol=0.0,
        updating="deferred",
        workers=evaluate,
        init="latinhypercube",
        **kw,
    )


def _run_optuna(
    optuna: Any,
    spaces: Sequence[_Space],
    start: Mapping[str, float] | None,
    batch: Callable[[list[dict[str, float]]], list[float]],
    seed: int,
    maxiter: int,
    popsize: int,
) -> None:
    """optuna's TPE sampler (seeded) through ask and tell: ``maxiter + 1`` rounds of
    :func:`_population` candidates, each round asked in full, evaluated as one batch, then told
    (the sampler sees the results of the earlier rounds only)."""
    dists = {
        s.name: optuna.distributions.FloatDistribution(s.low, s.high, log=s.log) for s in spaces
    }
    verbosity = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        study = optuna.create_study(
            direction="minimize", sampler=optuna.samplers.TPESampler(seed=seed)
        )
        if start is not None:
            study.enqueue_trial(dict(start))
        n = _population(popsize, len(spaces))
        for _ in range(maxiter + 1):
            asked = [study.ask(dists) for _ in range(n)]
            js = batch([{s.name: float(t.params[s.name]) for s in spaces} for t in asked])
            for t, j in zip(asked, js, strict=True):
                study.tell(t, j)
    finally:
        optuna.logging.set_verbosity(verbosity)
