"""Monte-Carlo robustness runs: many seeded trials of the paper's move, in parallel in Rust.

The paper's own future work asks for "multiple experimental trials and computing statistical
metrics to evaluate repeatability and robustness". Each trial draws, from its own seeded generator,
the true plant's mass and yaw inertia (relative error), friction (relative error per axis), a
constant external disturbance (uniform per axis) and the measurement-noise stream, then runs the
closed loop on the Rust side (rayon threads, GIL released) and keeps only its metrics. On the
wheeled plant the motor constants vary too, the sensors draw their own seeded noise, and there is
no external disturbance input. Trial ``i``
depends on ``(seed, i)`` alone, so the results are bit-identical whatever the thread count, the
chunking used for the progress bar, or the backend: local threads (default) or Dask worker
processes (``client=``, ``scheduler=`` or ``workers=``; the trials split into chunks by trial
index, each chunk one call into Rust on a worker; docs/scale.md).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import sys
import uuid
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core, _validate, metrics
from ._build import make_plant, make_reference
from ._dask import run_tasks, session
from .config import CONTROLLERS, PROFILE_ORDER, Config, default_config, validate_experiment
from .exceptions import InvalidParameterError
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
    delay : int
        Delay of the measurement in whole control periods (>= 0; default 0): each trial measures
        the plant's pose as its own sensors give it ``delay`` periods ago, plus the Gaussian
        ``noise`` (on the wheeled plant on top of the sensor set's own delay). With the noise it
        gives the paper plant, which has no sensor model, a tracker's measurement (e.g. 50 um,
        0.5 mrad, 2 periods late); it draws nothing, so it leaves every draw as it is.
    """

    mass: float = 0.2
    inertia: float = 0.2
    friction: float = 0.5
    motor: float = 0.1
    disturbance: tuple[float, float, float] = (5.0, 5.0, 0.2)
    noise: tuple[float, float, float] = (1e-5, 1e-5, 1e-4)
    rolling: float = _core.DEFAULT_RANDOMIZATION_ROLLING
    ripple: float = _core.DEFAULT_RANDOMIZATION_RIPPLE
    delay: int = 0

    def __post_init__(self) -> None:
        # Types only: the values (ranges, finiteness, lengths) are checked when a run uses them,
        # so that a Randomization can be built first and rejected by monte_carlo.
        for name in ("mass", "inertia", "friction", "motor", "rolling", "ripple"):
            _validate.real(getattr(self, name), name)
        if isinstance(self.delay, bool) or not isinstance(self.delay, (int, np.integer)):
            raise _validate.type_error("delay", "an integer (periods)", type(self.delay).__name__)
        for name in ("disturbance", "noise"):
            _validate.vector(getattr(self, name), name, None, finite=False)


@dataclass(frozen=True)
class MonteCarloResult:
    """Per-trial metrics of one profile: arrays of shape (trials, 3) (x, y, theta), or
    (trials,) for the wheel metrics (zero on plants without wheels); ``plant`` is the plant
    model the trials ran on ("paper", "wheeled" or "mujoco"), ``controller`` the controller
    (:data:`~mecanum_adrc.config.CONTROLLERS`)."""

    profile: str
    seed: int
    randomization: Randomization
    metrics: dict[str, np.ndarray] = field(repr=False)
    plant: str = ""
    controller: str = "adrc"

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
    controller: str = "adrc",
    trials: int = 1000,
    seed: int = 0,
    threads: int | None = None,
    randomization: Randomization | None = None,
    chunk: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    client: Any = None,
    scheduler: str | None = None,
    workers: int | None = None,
    retries: int = 3,
) -> MonteCarloResult:
    """Run ``trials`` randomized closed-loop trials of one profile of the experiment's move.

    Parameters
    ----------
    config : Config, optional
        Nominal robot, gains, controller options and the move (default: the embedded one).
    profile : str
        One of ``mecanum_adrc.config.PROFILE_ORDER``.
    controller : str
        "adrc" (default), "ladrc" or "pid" (:data:`~mecanum_adrc.config.CONTROLLERS`), with the
        gains of :meth:`Config.baseline_gains`.
    trials : int
        Number of trials (>= 1).
    seed : int
        Seed of the run (>= 0); trial ``i`` is seeded from ``(seed, i)``.
    threads : int, optional
        Local backend: worker threads (default: one per core); worker processes for a plant
        written in Python (``plant = "mujoco"``). The results do not depend on it.
    randomization : Randomization, optional
        What varies; default :class:`Randomization()`.
    chunk : int, optional
        Trials per call into Rust (per task on Dask). Default: local, all at once without
        ``progress``, about 2 % of the trials with it; Dask, four tasks per worker thread. The
        results do not depend on it.
    progress : callable, optional
        Called as ``progress(0, trials)`` when the trials start, then as ``progress(done,
        trials)`` after each chunk.
    client : distributed.Client, optional
        Run the chunks as tasks on this Dask client (the ``dask`` extra).
    scheduler : str, optional
        Or on the Dask scheduler at this address (``"tcp://host:8786"``), connected for the call.
    workers : int, optional
        Or on a ``LocalCluster`` of this many single-threaded worker processes started and
        closed by the call. At most one of ``client``, ``scheduler``, ``workers``.
    retries : int
        Dask: times a chunk is retried after a worker failure (default 3).

    Returns
    -------
    MonteCarloResult

    Raises
    ------
    InvalidParameterError
        A bad argument, ``threads`` with a Dask backend, more than one of ``client``,
        ``scheduler``, ``workers``, an unreachable scheduler (after 3 s): before any trial.
    """
    if config is not None:
        _validate.instance(config, "config", Config, "a Config")
    cfg = default_config() if config is None else config
    exp = cfg.experiment
    validate_experiment(exp)
    _validate.option(profile, "profile", PROFILE_ORDER)
    _validate.option(controller, "controller", CONTROLLERS)
    trials = _validate.count(trials, "trials", 1)
    seed = _validate.count(seed, "seed")
    if threads is not None:
        threads = _validate.count(threads, "threads", 1)
    if chunk is not None:
        chunk = _validate.count(chunk, "chunk", 1)
    retries = _validate.count(retries, "retries")
    dask = _dask_backend(client, scheduler, workers, threads)
    if randomization is None:
        rnd = Randomization()
    else:
        rnd = _validate.instance(randomization, "randomization", Randomization, "a Randomization")
    if progress is not None:
        _validate.function(progress, "progress", "callable as progress(done, trials)")
    cfg.controller_for(controller)  # its gains checked before any trial
    if dask:
        check_run(cfg, profile, controller, seed, rnd)  # before a cluster starts
        with session(client, scheduler, workers, "client/scheduler/workers") as c:
            return _dask_monte_carlo(
                c, cfg, profile, controller, trials, seed, rnd, chunk, progress, retries
            )
    if exp.plant in PYTHON_PLANTS:
        return _python_monte_carlo(cfg, profile, controller, trials, seed, threads, rnd, progress)
    if chunk is None:
        chunk = trials if progress is None else max(1, math.ceil(trials / 50))
    parts: list[dict[str, np.ndarray]] = []
    done = 0
    if progress is not None:
        progress(0, trials)  # the run has started
    while done < trials:
        n = min(chunk, trials - done)
        parts.append(
            rust_trials(
                cfg,
                profile,
                rnd,
                controller=controller,
                seed=seed,
                first=done,
                trials=n,
                threads=threads,
            )
        )
        done += n
        if progress is not None:
            progress(done, trials)
    merged = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    return MonteCarloResult(profile, seed, rnd, merged, plant=exp.plant, controller=controller)


def _dask_backend(client: Any, scheduler: Any, workers: Any, threads: int | None) -> bool:
    """Whether a Dask backend is asked for (one of client, scheduler, workers), checked."""
    given = [
        n
        for n, v in (("client", client), ("scheduler", scheduler), ("workers", workers))
        if v is not None
    ]
    if len(given) > 1:
        raise InvalidParameterError(f"{'/'.join(given)}: give one Dask backend, not several")
    if given and threads is not None:
        raise InvalidParameterError(f"threads: local threads, not with {given[0]} (Dask)")
    if workers is not None:
        _validate.count(workers, "workers", 1)
    return bool(given)


def rust_trials(
    cfg: Config,
    profile: str,
    rnd: Randomization,
    *,
    controller: str = "adrc",
    seed: int,
    first: int,
    trials: int,
    threads: int | None,
    periods: int | None = None,
) -> dict[str, np.ndarray]:
    """Trials ``first .. first + trials`` of one profile on a core plant: one call into Rust
    (``_core.monte_carlo_trials``, GIL released, ``threads`` rayon threads); the per-trial
    metric arrays (``rmse`` ... ``failed``). ``periods``: only the reference's first periods
    (a check run)."""
    exp = cfg.experiment
    _, ref = make_reference(profile, cfg)
    cut = slice(None) if periods is None else slice(periods)
    scale = metrics.held_axis_scale(exp.start, exp.goal, cfg.robot.d)
    move: dict[str, Any] = {"start": exp.start, "goal": exp.goal, "held_scale": scale}
    widths = dataclasses.asdict(rnd)  # the widths, disturbance, noise, rolling, ripple
    for name in ("disturbance", "noise"):  # read here, as plain tuples (the core checks values)
        widths[name] = tuple(_validate.vector(getattr(rnd, name), name, 3, finite=False))
    run: dict[str, Any] = {"trials": trials, "seed": seed, "first": first, "threads": threads}
    plant = make_plant(exp.plant, cfg)  # nominal: the trials draw their truth around it
    return _core.monte_carlo_trials(  # type: ignore[no-any-return]
        cfg.controller_for(controller, plant),
        plant,
        ref.position[cut],
        ref.velocity[cut],
        ref.acceleration[cut],
        **move,
        **run,
        **widths,
    )


def run_trials(task: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """One chunk of a Dask Monte-Carlo run, on a worker: trials ``first .. first + trials``
    of ``task`` (config, profile, controller, randomization, seed, first, trials) in one Rust
    thread, or one after another in this process for a Python plant. Also the runner of a
    sweep's or the tuner's chunks (:func:`mecanum_adrc.sweep.run_chunk`)."""
    cfg, rnd = task["config"], task["randomization"]
    profile, controller, seed = task["profile"], task["controller"], task["seed"]
    first, n = task["first"], task["trials"]
    if cfg.experiment.plant in PYTHON_PLANTS:
        rows = [
            _python_trial(cfg, profile, controller, seed, i, rnd) for i in range(first, first + n)
        ]
        return {k: np.stack([r[k] for r in rows]) for k in rows[0]}
    return rust_trials(
        cfg,
        profile,
        rnd,
        controller=controller,
        seed=seed,
        first=first,
        trials=n,
        threads=1,
    )


def check_run(cfg: Config, profile: str, controller: str, seed: int, rnd: Randomization) -> None:
    """Raise the error a run of ``controller`` with these widths would raise, from one trial of
    one control period here, in the core (its checks of the widths, the controller and the
    move): a Dask run with a bad value fails in one line before a cluster starts or a task is
    sent. A Python plant's run is checked on the paper plant (the widths' rules are the same)."""
    _validate.option(profile, "profile", PROFILE_ORDER)
    check = cfg
    if cfg.experiment.plant in PYTHON_PLANTS:
        exp = dataclasses.replace(cfg.experiment, plant="paper")
        check = dataclasses.replace(cfg, experiment=exp)
    rust_trials(
        check,
        profile,
        rnd,
        controller=controller,
        seed=seed,
        first=0,
        trials=1,
        threads=1,
        periods=1,
    )


def _dask_monte_carlo(
    client: Any,
    cfg: Config,
    profile: str,
    controller: str,
    trials: int,
    seed: int,
    rnd: Randomization,
    chunk: int | None,
    progress: Callable[[int, int], None] | None,
    retries: int,
) -> MonteCarloResult:
    """:func:`monte_carlo` on a Dask client: chunks by trial index, results merged in order."""
    if chunk is None:
        slots = max(1, sum(client.nthreads().values()))
        chunk = max(1, math.ceil(trials / (4 * slots)))
    firsts = list(range(0, trials, chunk))
    base = {"config": cfg, "profile": profile, "controller": controller, "randomization": rnd}
    tasks: dict[int, dict[str, Any]] = {
        cid: {**base, "seed": seed, "first": f, "trials": min(chunk, trials - f)}
        for cid, f in enumerate(firsts)
    }
    parts: dict[int, dict[str, np.ndarray]] = {}
    done = 0
    if progress is not None:
        progress(0, trials)

    def finished(cid: int, cols: dict[str, np.ndarray]) -> None:
        nonlocal done
        parts[cid] = cols
        done += tasks[cid]["trials"]
        if progress is not None:
            progress(done, trials)

    key = f"montecarlo-{profile}-{controller}-{uuid.uuid4().hex[:8]}"
    run_tasks(client, run_trials, tasks, finished, retries, key)
    ordered = [parts[cid] for cid in range(len(firsts))]
    merged = {k: np.concatenate([p[k] for p in ordered]) for k in ordered[0]}
    plant = cfg.experiment.plant
    return MonteCarloResult(profile, seed, rnd, merged, plant=plant, controller=controller)


#: Plants written in Python: their trials run in worker processes (:func:`_python_monte_carlo`).
PYTHON_PLANTS = ("mujoco",)


def _python_trial(
    cfg: Config,
    profile: str,
    controller: str,
    seed: int,
    index: int,
    rnd: Randomization,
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
        cfg.controller_for(controller),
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
    controller: str,
    trials: int,
    seed: int,
    workers: int | None,
    rnd: Randomization,
    progress: Callable[[int, int], None] | None,
) -> MonteCarloResult:
    """:func:`monte_carlo` for a plant written in Python: each trial in a worker process
    (``concurrent.futures.ProcessPoolExecutor``, ``workers`` of them, default one per core;
    1: in this process). Results are bit-identical whatever the worker count. The external
    disturbance, the noise widths and the delay of ``rnd`` are not used (the plant's sensor
    model draws the noise and delays the pose; no force input); ``peak_voltage`` is zero
    (torque-driven motors), as on the plants without wheels."""
    args = [(cfg, profile, controller, seed, i, rnd) for i in range(trials)]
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
    plant = cfg.experiment.plant
    return MonteCarloResult(profile, seed, rnd, merged, plant=plant, controller=controller)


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
    client: Any = None,
    scheduler: str | None = None,
    workers: int | None = None,
    **options: Any,
) -> dict[str, MonteCarloResult]:
    """:func:`monte_carlo` for several profiles (default: the experiment's), same seed each;
    with ``scheduler`` or ``workers`` one Dask client (or local cluster) serves them all."""
    cfg = default_config() if config is None else config
    kinds = tuple(cfg.experiment.profiles if profiles is None else profiles)
    dask = _dask_backend(client, scheduler, workers, options.get("threads"))
    ctx = (
        session(client, scheduler, workers, "client/scheduler/workers")
        if dask
        else contextlib.nullcontext()
    )
    out = {}
    with ctx as c:
        for kind in kinds:
            bar = progress_bar(kind) if show_progress else None
            out[kind] = monte_carlo(cfg, profile=kind, progress=bar, client=c, **options)
    return out
