"""Monte-Carlo robustness runs: many seeded trials of the paper's move, in parallel in Rust.

The paper's own future work asks for "multiple experimental trials and computing statistical
metrics to evaluate repeatability and robustness". Each trial draws, from its own seeded generator,
the true plant's mass and yaw inertia (relative error), friction (relative error per axis), a
constant external disturbance (uniform per axis) and the measurement-noise stream, then runs the
closed loop on the Rust side (rayon threads, GIL released) and keeps only its metrics. On the
wheeled plant the motor constants vary too, the sensors draw their own seeded noise, and there is
no external disturbance input. Trial ``i``
depends on ``(seed, i)`` alone, so the results are bit-identical whatever the thread count or the
chunking used for the progress bar.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core, _validate, metrics
from ._build import make_plant, make_reference
from .config import PROFILE_ORDER, Config, default_config, validate_experiment
from .labels import AXES
from .simulation import simulate

__all__ = [
    "MonteCarloResult",
    "Randomization",
    "monte_carlo",
    "run_monte_carlo",
]

#: Per-trial metric arrays: shape (trials, 3), except the wheel ones, shape (trials,).
PER_AXIS = ("overshoot_pct", "rmse", "max_abs_error", "final_error", "peak_abs_tau")
SCALARS = ("peak_wheel_slip", "peak_voltage")
UNITS = {
    "overshoot_pct": ("%", "%", "%"),
    "rmse": ("m", "m", "rad"),
    "max_abs_error": ("m", "m", "rad"),
    "final_error": ("m", "m", "rad"),
    "peak_abs_tau": ("N", "N", "N m"),
    "peak_wheel_slip": "m/s",
    "peak_voltage": "V",
}


#: The sanity bounds of a failed trial (the core's ``FAIL_THETA_ERROR``, ``FAIL_FINAL_ERROR``;
#: docs/heading-loss.md): max |theta error| in rad, |final error| per axis in m (rad for theta).
FAILURE_BOUNDS = {"theta_error": 0.05, "final_error": 0.02}


@dataclass(frozen=True)
class Randomization:
    """What varies between trials (uniform draws).

    Attributes
    ----------
    mass, inertia, friction : float
        Relative half-widths in [0, 1): the true mass is ``m (1 + u)`` with ``u ~ U(-mass,
        mass)``, likewise the yaw inertia and each friction coefficient (on the wheeled plant:
        the contact and the motor friction). Defaults 20 %, 20 %, 50 %.
    motor : float
        Relative half-width of the motor constants R, Kt, Ke (wheeled plant); default 10 %.
    disturbance : tuple of 3 floats
        Constant external disturbance drawn in ``[-d, d]`` per axis (N, N, N m), paper's plant
        only; default (5, 5, 0.2), inside the observer's C3 bound (12.5 N, 12.5 N, 0.48 N m).
    noise : tuple of 3 floats
        Standard deviation of Gaussian measurement noise (m, m, rad); default (1e-5, 1e-5, 1e-4).
    rolling : float
        Relative half-width in [0, 1) of the rolling-resistance multiplier (wheels and rollers
        together, ``Multipliers.rolling_resistance``), wheeled plant only; default 0.5
        (``_core.DEFAULT_RANDOMIZATION_ROLLING``; docs/plant.md, 8). 0: every trial has the
        nominal rolling resistance.
    ripple : float
        Relative half-width in [0, 1) of the roller-ripple amplitude multiplier
        (``Multipliers.ripple``), wheeled plant only; default 0.5
        (``_core.DEFAULT_RANDOMIZATION_RIPPLE``). Both are drawn after every other draw of a
        trial, so that changing them leaves the other draws as they are.
    """

    mass: float = 0.2
    inertia: float = 0.2
    friction: float = 0.5
    motor: float = 0.1
    disturbance: tuple[float, float, float] = (5.0, 5.0, 0.2)
    noise: tuple[float, float, float] = (1e-5, 1e-5, 1e-4)
    rolling: float = _core.DEFAULT_RANDOMIZATION_ROLLING
    ripple: float = _core.DEFAULT_RANDOMIZATION_RIPPLE

    def __post_init__(self) -> None:
        # Types only: the values (ranges, finiteness, lengths) are checked when a run uses them,
        # so that a Randomization can be built first and rejected by monte_carlo.
        for name in ("mass", "inertia", "friction", "motor", "rolling", "ripple"):
            _validate.real(getattr(self, name), name)
        for name in ("disturbance", "noise"):
            _validate.vector(getattr(self, name), name, None, finite=False)


@dataclass(frozen=True)
class MonteCarloResult:
    """Per-trial metrics of one profile: arrays of shape (trials, 3) (x, y, theta), or
    (trials,) for the wheel metrics (zero on plants without wheels); ``plant`` is the plant
    model the trials ran on ("paper" or "wheeled")."""

    profile: str
    seed: int
    randomization: Randomization
    metrics: dict[str, np.ndarray] = field(repr=False)
    plant: str = ""

    @property
    def trials(self) -> int:
        """Number of trials."""
        return int(self.metrics["rmse"].shape[0])

    def to_dict(self) -> dict[str, np.ndarray]:
        """Flat columns for a DataFrame: ``trial``, then ``<metric>_<axis>`` and the wheel
        metrics, each of length ``trials`` (``pandas.DataFrame(result.to_dict())``)."""
        out: dict[str, np.ndarray] = {"trial": np.arange(self.trials)}
        for key in PER_AXIS:
            for i, a in enumerate(AXES):
                out[f"{key}_{a}"] = self.metrics[key][:, i]
        for key in SCALARS:
            out[key] = self.metrics[key]
        return out

    @property
    def failures(self) -> int:
        """Trials that failed a sanity bound (counted in the core): ``max |theta error| >
        FAILURE_BOUNDS["theta_error"]`` rad, or ``|final error| > FAILURE_BOUNDS["final_error"]``
        (m, m, rad) on an axis, or a metric not finite. Counted, never hidden in a percentile."""
        failed = self.metrics.get("failed")
        return 0 if failed is None else int(np.count_nonzero(failed))

    def summary(self) -> dict[str, dict[str, float]]:
        """Statistics per column of :meth:`to_dict`: mean, std (ddof 1), min, p5, median, p95,
        max; and ``failures``: the count and share of trials failing a sanity bound, with the
        bounds (:attr:`failures`)."""
        stats: dict[str, dict[str, float]] = {
            "failures": {
                "count": float(self.failures),
                "fraction": self.failures / self.trials,
                **{f"bound_{k}": v for k, v in FAILURE_BOUNDS.items()},
            }
        }
        for name, col in self.to_dict().items():
            if name == "trial":
                continue
            c = np.asarray(col, dtype=float)
            stats[name] = {
                "mean": float(c.mean()),
                "std": float(c.std(ddof=1)) if c.size > 1 else 0.0,
                "min": float(c.min()),
                "p5": float(np.percentile(c, 5)),
                "median": float(np.median(c)),
                "p95": float(np.percentile(c, 95)),
                "max": float(c.max()),
            }
        return stats


def monte_carlo(
    config: Config | None = None,
    *,
    profile: str = "cubic",
    trials: int = 1000,
    seed: int = 0,
    threads: int | None = None,
    randomization: Randomization | None = None,
    chunk: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> MonteCarloResult:
    """Run ``trials`` randomized closed-loop trials of one profile of the experiment's move.

    Parameters
    ----------
    config : Config, optional
        Nominal robot, gains, controller options and the move (default: the embedded one).
    profile : str
        One of ``mecanum_adrc.config.PROFILE_ORDER``.
    trials : int
        Number of trials (>= 1).
    seed : int
        Seed of the run (>= 0); trial ``i`` is seeded from ``(seed, i)``.
    threads : int, optional
        Worker threads (default: one per core); worker processes for a plant written in
        Python (``plant = "mujoco"``). The results do not depend on it.
    randomization : Randomization, optional
        What varies; default :class:`Randomization()`.
    chunk : int, optional
        Trials per call into Rust (for ``progress``); default: all at once without ``progress``,
        about 2 % of the trials with it. The results do not depend on it.
    progress : callable, optional
        Called as ``progress(0, trials)`` when the trials start, then as ``progress(done,
        trials)`` after each chunk.

    Returns
    -------
    MonteCarloResult
    """
    if config is not None:
        _validate.instance(config, "config", Config, "a Config")
    cfg = default_config() if config is None else config
    exp = cfg.experiment
    validate_experiment(exp)
    _validate.option(profile, "profile", PROFILE_ORDER)
    trials = _validate.count(trials, "trials", 1)
    seed = _validate.count(seed, "seed")
    if threads is not None:
        threads = _validate.count(threads, "threads", 1)
    if chunk is not None:
        chunk = _validate.count(chunk, "chunk", 1)
    if randomization is None:
        rnd = Randomization()
    else:
        rnd = _validate.instance(randomization, "randomization", Randomization, "a Randomization")
    if progress is not None:
        _validate.function(progress, "progress", "callable as progress(done, trials)")
    if exp.plant in PYTHON_PLANTS:
        return _python_monte_carlo(cfg, profile, trials, seed, threads, rnd, progress)
    _, ref = make_reference(profile, cfg)
    plant = make_plant(exp.plant, cfg)  # nominal: the trials draw their truth around it
    controller = cfg.make_controller(plant)
    scale = metrics.held_axis_scale(exp.start, exp.goal, cfg.robot.d)
    if chunk is None:
        chunk = trials if progress is None else max(1, math.ceil(trials / 50))
    pos, vel, acc = ref.position, ref.velocity, ref.acceleration
    move: dict[str, Any] = {"start": exp.start, "goal": exp.goal, "held_scale": scale}
    widths = dataclasses.asdict(rnd)  # the widths, disturbance, noise, rolling, ripple
    for name in ("disturbance", "noise"):  # read here, as plain tuples (the core checks values)
        widths[name] = tuple(_validate.vector(getattr(rnd, name), name, 3, finite=False))
    parts: list[dict[str, np.ndarray]] = []
    done = 0
    if progress is not None:
        progress(0, trials)  # the run has started
    while done < trials:
        n = min(chunk, trials - done)
        run: dict[str, Any] = {"trials": n, "seed": seed, "first": done, "threads": threads}
        parts.append(
            _core.monte_carlo_trials(controller, plant, pos, vel, acc, **move, **run, **widths)
        )
        done += n
        if progress is not None:
            progress(done, trials)
    merged = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    return MonteCarloResult(profile, seed, rnd, merged, plant=exp.plant)


#: Plants written in Python: their trials run in worker processes (:func:`_python_monte_carlo`).
PYTHON_PLANTS = ("mujoco",)


def _python_trial(
    cfg: Config, profile: str, seed: int, index: int, rnd: Randomization
) -> dict[str, np.ndarray]:
    """Trial ``index`` of a Python-plant run: its draws come from ``SeedSequence((seed,
    index))`` alone (mass, yaw inertia, floor friction, torque limit, sensor-noise seed), so the
    result does not depend on which process runs it or in which order."""
    exp = cfg.experiment
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence((seed, index))))
    u = rng.uniform(-1.0, 1.0, size=4)
    torque = _core.Motor().stall_wheel_torque(12.0)
    plant = make_plant(
        exp.plant,
        cfg,
        mass_scale=1.0 + rnd.mass * u[0],
        inertia_scale=1.0 + rnd.inertia * u[1],
        friction=0.7 * (1.0 + rnd.friction * u[2]),
        torque_limit=torque * (1.0 + rnd.motor * u[3]),
        seed=int(rng.integers(0, 2**63)),
    )
    prof, ref = make_reference(profile, cfg)
    res = simulate(
        cfg.make_controller(),
        plant,
        ref.position,
        ref.velocity,
        ref.acceleration,
        q0=exp.start,
        anti_windup=exp.anti_windup,
    )
    scale = metrics.held_axis_scale(exp.start, exp.goal, cfg.robot.d)
    summ = metrics.summary(res.time, res.pose, res.pos_ref, exp.start, exp.goal, scale=scale)
    slip = res.wheel_slip
    return {
        "overshoot_pct": summ["overshoot_pct"],
        "rmse": summ["rmse"],
        "max_abs_error": summ["max_abs_error"],
        "final_error": res.pose[-1] - np.asarray(exp.goal),
        "peak_abs_tau": np.max(np.abs(res.tau), axis=0),
        "peak_wheel_slip": np.array(np.nan if slip is None else np.max(np.abs(slip))),
        "peak_voltage": np.array(0.0),  # torque-driven: no voltage (zero, as without wheels)
    }


def _python_monte_carlo(
    cfg: Config,
    profile: str,
    trials: int,
    seed: int,
    workers: int | None,
    rnd: Randomization,
    progress: Callable[[int, int], None] | None,
) -> MonteCarloResult:
    """:func:`monte_carlo` for a plant written in Python: each trial in a worker process
    (``concurrent.futures.ProcessPoolExecutor``, ``workers`` of them, default one per core;
    1: in this process). Results are bit-identical whatever the worker count. The external
    disturbance and the noise widths of ``rnd`` are not used (the plant's sensor model draws
    the noise; no force input); ``peak_voltage`` is zero (torque-driven motors), as on the
    plants without wheels."""
    args = [(cfg, profile, seed, i, rnd) for i in range(trials)]
    rows: list[dict[str, np.ndarray]] = []
    if workers == 1:
        for a in args:
            rows.append(_python_trial(*a))
            if progress is not None:
                progress(len(rows), trials)
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(_python_trial, *a) for a in args]
            for f in futures:  # in trial order
                rows.append(f.result())
                if progress is not None:
                    progress(len(rows), trials)
    merged = {k: np.stack([r[k] for r in rows]) for k in rows[0]}
    return MonteCarloResult(profile, seed, rnd, merged)


def progress_bar(
    label: str, stream: Any = None, *, terminal: bool | None = None
) -> Callable[[int, int], None]:
    """A progress report on ``stream`` (default standard error) for :func:`monte_carlo`.

    Parameters
    ----------
    label : str
        Shown before the bar (the profile).
    stream : file-like, optional
        Where to write; default ``sys.stderr``.
    terminal : bool, optional
        Whether ``stream`` is a terminal (default: ``stream.isatty()``). On a terminal the bar
        is redrawn in place with ``\\r``; elsewhere (a log file, a pipe) one plain line is
        written per tenth of the run, never a ``\\r``.
    """
    out = sys.stderr if stream is None else stream
    if terminal is None:
        isatty = getattr(out, "isatty", None)
        terminal = bool(isatty()) if callable(isatty) else False
    shown = [-1]  # the last tenth written as a line

    def update(done: int, total: int) -> None:
        if terminal:
            width = 30
            filled = int(round(width * done / total))
            end = "\n" if done >= total else ""
            bar = f"[{'#' * filled}{'.' * (width - filled)}]"
            out.write(f"\r{label:<16} {bar} {done}/{total}{end}")
        else:
            tenth = 10 * done // total
            if tenth == shown[0]:
                return
            shown[0] = tenth
            out.write(f"{label}: {done}/{total} trials\n")
        out.flush()

    return update


def run_monte_carlo(
    config: Config | None = None,
    *,
    profiles: Sequence[str] | None = None,
    show_progress: bool = False,
    **options: Any,
) -> dict[str, MonteCarloResult]:
    """:func:`monte_carlo` for several profiles (default: the experiment's), same seed each."""
    cfg = default_config() if config is None else config
    kinds = tuple(cfg.experiment.profiles if profiles is None else profiles)
    out = {}
    for kind in kinds:
        bar = progress_bar(kind) if show_progress else None
        out[kind] = monte_carlo(cfg, profile=kind, progress=bar, **options)
    return out
