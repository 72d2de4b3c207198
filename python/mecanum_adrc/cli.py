"""Command line: ``mecanum-adrc compare`` (the paper's experiment) and ``mecanum-adrc config``.

Examples
--------
    mecanum-adrc compare --out out --json out/compare.json
    mecanum-adrc compare --plant paper --goal -0.3 0.3 0 --duration 3 --dt 5e-4
    mecanum-adrc config --dump my.toml && mecanum-adrc compare --config my.toml
    mecanum-adrc tune --plant paper --trials 4 --toml tuned.toml   (docs/tuning.md)
    mecanum-adrc tune --config examples/tuned.toml --plant wheeled,paper \
        --parametrization gains --include-baseline --optimizer optuna
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn, TypeVar

from . import __version__, _tune_cli, logs
from ._dask import backend_arguments, dask_requested
from ._dask import session as dask_session
from ._io import atomic_write_text, strict_dumps
from .config import (
    CONTROLLERS,
    PLANTS,
    PROFILE_ORDER,
    SENSORS,
    Config,
    default_config,
    dump_config,
    load_config,
)
from .exceptions import InvalidParameterError, MecanumAdrcError
from .experiments import (
    PAPER_TABLES,
    ComparisonResult,
    check_controllers,
    controllers_json,
    default_gains_json,
    run_controllers,
    run_default_gains,
)
from .labels import AXES, LABELS
from .metrics import SUMMARY_UNITS
from .montecarlo import Randomization, check_run, run_monte_carlo
from .plotting import (
    FORMATS,
    plot_comparison,
    plot_controllers,
    plot_monte_carlo,
    require_matplotlib,
)
from .sweep import load_design, sweep

__all__ = ["main", "format_controller_tables", "format_default_gains", "format_tables"]

#: Exit status after Ctrl-C (128 + SIGINT, the shell's convention).
EXIT_INTERRUPTED = 130

T = TypeVar("T")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="mecanum-adrc",
        description="ADRC with S-curve motion profiles for Mecanum robots (Rust core).",
    )
    p.add_argument("--version", action="version", version=f"mecanum-adrc {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    c = sub.add_parser(
        "compare",
        help="the paper's experiment: step vs trapezoid vs S-curve (Tables 2-3, Figs. 4-7)",
        description="Run every profile along the upper-left diagonal with theta held, print the "
        "paper's Tables 2 (overshoot) and 3 (RMSE) with the simulated values and the extra "
        "metrics, write the figures and optionally the numbers as JSON.",
    )
    _model_arguments(c)
    c.add_argument(
        "--shaping",
        type=float,
        nargs=2,
        metavar=("RATE", "JERK"),
        help="also run every profile with tau rate (N/s) and jerk (N/s^2) limits",
    )
    c.add_argument("--start", type=float, nargs=3, metavar=("X", "Y", "THETA"), help="m, m, rad")
    c.add_argument("--goal", type=float, nargs=3, metavar=("X", "Y", "THETA"), help="m, m, rad")
    c.add_argument("--duration", type=float, help="duration T of the timed profiles (s)")
    c.add_argument("--settle", type=float, help="time simulated after the move (s)")
    c.add_argument("--dt", type=float, help="control period (s)")
    c.add_argument(
        "--observer",
        choices=("implicit", "explicit", "boundary"),
        help="observer discretization (boundary: sat(e / 3 sigma), with --declared-noise)",
    )
    c.add_argument(
        "--declared-noise",
        type=float,
        nargs=3,
        metavar=("SX", "SY", "STHETA"),
        help="pose-noise standard deviation declared to the boundary observer (m, m, rad)",
    )
    lat = c.add_mutually_exclusive_group()
    lat.add_argument(
        "--latency",
        type=int,
        metavar="PERIODS",
        help="declared measurement latency the controller compensates (control periods)",
    )
    lat.add_argument(
        "--latency-time",
        type=float,
        metavar="SECONDS",
        help="the same in seconds (fractional periods too; replaces the config's latency)",
    )
    c.add_argument(
        "--torque-limit",
        type=float,
        metavar="NM",
        help="per-wheel torque limit known to the controller (N m): anti-windup",
    )
    c.add_argument("--no-rejection", action="store_true", help="turn disturbance rejection off")
    c.add_argument(
        "--no-default-gains",
        action="store_true",
        help="do not also run the ADRC at the library's default gains Gains() (shown by default "
        "next to the configuration's gains, the paper's unless [gains] sets others)",
    )
    c.add_argument(
        "--no-anti-windup",
        action="store_true",
        help="do not tell the observer the force the saturated motors deliver",
    )
    c.add_argument(
        "--profiles",
        type=lambda s: tuple(x.strip() for x in s.split(",") if x.strip()),
        help=f"comma-separated subset of {','.join(PROFILE_ORDER)}",
    )
    c.add_argument(
        "--out",
        type=Path,
        help="directory for the figures (needs the plot extra: pip install 'mecanum-adrc[plot]')",
    )
    c.add_argument(
        "--format", choices=FORMATS, default="png", help="file type of the figures (default png)"
    )
    c.add_argument("--json", type=Path, help="write the numbers to this JSON file")
    _controller_argument(c)
    _log_arguments(c)
    c.add_argument("--quiet", action="store_true", help="print nothing but errors")

    m = sub.add_parser(
        "montecarlo",
        help="randomized trials of the experiment's move (robustness statistics)",
        description="Run seeded randomized trials (mass, inertia, friction, disturbance, sensor "
        "noise) per profile in parallel, print statistics, optionally write a plot and JSON.",
    )
    _model_arguments(m)
    m.add_argument("--motor", type=float, default=0.1, help="relative R, Kt, Ke half-width")
    m.add_argument("--trials", type=int, default=1000, help="trials per profile (default 1000)")
    m.add_argument("--seed", type=int, default=0, help="seed of the run (default 0)")
    m.add_argument("--threads", type=int, help="worker threads (default: one per core)")
    _controller_argument(m)
    backend_arguments(m)
    m.add_argument(
        "--chunk", type=int, metavar="N", help="trials per call into Rust (per Dask task)"
    )
    m.add_argument(
        "--profiles",
        type=lambda s: tuple(x.strip() for x in s.split(",") if x.strip()),
        help=f"comma-separated subset of {','.join(PROFILE_ORDER)}",
    )
    m.add_argument("--mass", type=float, default=0.2, help="relative mass error half-width")
    m.add_argument("--inertia", type=float, default=0.2, help="relative inertia half-width")
    m.add_argument("--friction", type=float, default=0.5, help="relative friction half-width")
    m.add_argument(
        "--rolling",
        type=float,
        default=Randomization.rolling,
        help="relative rolling-resistance half-width (wheeled plant; default 0.5)",
    )
    m.add_argument(
        "--ripple",
        type=float,
        default=Randomization.ripple,
        help="relative roller-ripple half-width (wheeled plant; default 0.5)",
    )
    m.add_argument(
        "--disturbance",
        type=float,
        nargs=3,
        default=(5.0, 5.0, 0.2),
        metavar=("FX", "FY", "MZ"),
        help="constant disturbance half-widths (N, N, N m)",
    )
    m.add_argument(
        "--noise",
        type=float,
        nargs=3,
        default=(1e-5, 1e-5, 1e-4),
        metavar=("SX", "SY", "STH"),
        help="measurement noise standard deviations (m, m, rad)",
    )
    m.add_argument(
        "--out", type=Path, help="directory for montecarlo.png (needs the plot extra, as --plot)"
    )
    m.add_argument(
        "--plot",
        type=Path,
        metavar="FILE",
        help="write the distribution figure to FILE, type by extension (.png, .svg, .pdf); "
        "needs the plot extra: pip install 'mecanum-adrc[plot]'",
    )
    m.add_argument("--json", type=Path, help="write the statistics to this JSON file")
    m.add_argument(
        "--progress",
        action="store_true",
        help="show progress even when standard error is not a terminal (then as plain lines)",
    )
    m.add_argument("--quiet", action="store_true", help="no tables and no progress bar")

    _sweep_parser(sub)
    _tune_cli.add_parser(sub)

    g = sub.add_parser("config", help="show or write the embedded default configuration")
    g.add_argument(
        "--dump",
        nargs="?",
        const="-",
        metavar="PATH",
        help="write the defaults as TOML to PATH (or standard output)",
    )
    return p


def _apply_overrides(cfg: Config, args: argparse.Namespace) -> Config:
    exp_kw: dict[str, Any] = {}
    if getattr(args, "no_anti_windup", False):
        exp_kw["anti_windup"] = False
    if getattr(args, "shaping", None) is not None:
        exp_kw["shaping_rate"], exp_kw["shaping_jerk"] = args.shaping
    for name in ("plant", "sensors", "duration", "settle", "profiles"):
        value = getattr(args, name, None)
        if value is not None:
            exp_kw[name] = value
    for name in ("start", "goal"):
        value = getattr(args, name)
        if value is not None:
            exp_kw[name] = tuple(value)
    ctrl_kw: dict[str, Any] = {}
    if args.dt is not None:
        ctrl_kw["dt"] = args.dt
    if args.observer is not None:
        ctrl_kw["observer"] = args.observer
    if args.declared_noise is not None:
        ctrl_kw["noise"] = tuple(args.declared_noise)
    # One declaration of the latency: either option replaces the config's (both keys).
    if args.latency is not None:
        ctrl_kw.update(latency=args.latency, latency_time=None)
    if args.latency_time is not None:
        ctrl_kw.update(latency=None, latency_time=args.latency_time)
    if args.torque_limit is not None:
        ctrl_kw["torque_limit"] = args.torque_limit
    if args.no_rejection:
        ctrl_kw["rejection"] = False
    new = dataclasses.replace(
        cfg,
        experiment=dataclasses.replace(cfg.experiment, **exp_kw),
        controller=dataclasses.replace(cfg.controller, **ctrl_kw),
    )
    new.make_controller()  # validate dt/observer now, with a clear message
    return _with_sensors(new, args)


def _fmt(x: float) -> str:
    if not math.isfinite(x):
        return "-"
    if x == 0.0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-3:
        return f"{x:.3e}"
    return f"{x:.4g}"


def _table(title: str, rows: list[tuple[str, list[str]]], header: list[str]) -> str:
    names = ["coordinate"] + [r[0] for r in rows]
    columns = [header] + [r[1] for r in rows]
    widths = [max(len(c[i]) for c in columns) for i in range(len(header))]
    first = max(len(n) for n in names)

    def line(name: str, cells: list[str]) -> str:
        padded = (f"{c:>{w}}" for c, w in zip(cells, widths, strict=True))
        return "  ".join([f"{name:<{first}}", *padded])

    head = line("coordinate", header)
    return "\n".join([title, head, "-" * len(head)] + [line(n, c) for n, c in rows])


#: The extra metrics of the tables, in order.
_EXTRA_KEYS = (
    "max_abs_error",
    "settling_time",
    "steady_state_error",
    "iae",
    "peak_jerk",
    "peak_abs_tau",
    "control_energy",
)


def format_default_gains(config: ComparisonResult, defaults: ComparisonResult) -> str:
    """Tables 2 and 3 of the run at the library's default gains, the configuration's run's
    values in brackets."""
    kinds = list(defaults.runs)
    header = [LABELS[k] for k in kinds]
    g = defaults.config.gains
    blocks = []
    for key, title in (
        ("overshoot_pct", "Overshoot Mp (%)"),
        ("rmse", "RMSE (m, m, rad)"),
    ):
        new, old = defaults.table(key), config.table(key)
        rows = [
            (f"{key.split('_')[0]}({a})", [f"{_fmt(new[k][a])} [{_fmt(old[k][a])}]" for k in kinds])
            for a in AXES
        ]
        blocks.append(
            _table(
                f"{title} at the library's default gains Gains() (K1 = {_fmt(g.k1[0])}, "
                f"K2 = {_fmt(g.k2[0])}, cut-off {_fmt(g.cutoff[0])} rad/s)   "
                "[the configuration's gains]",
                rows,
                header,
            )
        )
    return "\n\n".join(blocks)


def format_tables(result: ComparisonResult) -> str:
    """The paper's Tables 2 and 3 (simulated, with the paper's hardware values in brackets) and
    the extra metrics, as text."""
    kinds = list(result.runs)
    header = [LABELS[k] for k in kinds]
    blocks = []
    for key, title in (
        ("overshoot_pct", "Table 2. Overshoot Mp (%)   [paper, hardware]"),
        ("rmse", "Table 3. RMSE (m, m, rad)   [paper, hardware]"),
    ):
        table = result.table(key)
        rows = []
        for a in AXES:
            cells = []
            for k in kinds:
                cell = _fmt(table[k][a])
                paper = PAPER_TABLES[key].get(k, {}).get(a)
                if paper is not None:
                    cell += f" [{_fmt(paper)}]"
                cells.append(cell)
            rows.append((f"{key.split('_')[0]}({a})", cells))
        blocks.append(_table(title, rows, header))
    rows = []
    for key in _EXTRA_KEYS:
        table = result.table(key)
        for i, a in enumerate(AXES):
            unit = SUMMARY_UNITS[key][i]
            rows.append((f"{key}({a}) [{unit}]", [_fmt(table[k][a]) for k in kinds]))
    wheel_keys = sorted({k for run in result.runs.values() for k in run.extra})
    units = {
        "peak_wheel_slip": "m/s",
        "peak_voltage": "V",
        "peak_current": "A",
        "peak_power": "W",
        "electrical_energy": "J",
    }
    for key in wheel_keys:
        cells = [_fmt(result.runs[k].extra.get(key, float("nan"))) for k in kinds]
        rows.append((f"{key} [{units.get(key, '')}]", cells))
    blocks.append(_table("Extra metrics (per axis unless noted)", rows, header))
    return "\n\n".join(blocks)


def _write(path: Path, text: str) -> None:
    """Write ``text`` and a newline to ``path`` atomically, creating its folder."""
    atomic_write_text(path, text + "\n")


def _finish(args: argparse.Namespace, t0: float, label: str, plot: Callable[[], list[Path]]) -> int:
    """Write the figures with ``plot`` (if any were asked for), name them and the elapsed time
    since ``t0`` (unless ``--quiet``); the exit status 0."""
    paths = plot()
    if paths and not args.quiet:
        print(f"{label}: {', '.join(str(p) for p in paths)}")
    if not args.quiet:
        print(f"({time.perf_counter() - t0:.2f} s)")
    return 0


def _in_worker(func: Callable[..., T], *args: Any, **kwargs: Any) -> T:
    """``func(*args, **kwargs)`` in a worker thread while the main thread waits interruptibly.

    The long calls into Rust release the GIL but only return between chunks; Python delivers
    SIGINT to the main thread only, so waiting here (in 50 ms slices) lets Ctrl-C raise
    :class:`KeyboardInterrupt` at once whatever the worker is doing. Files are written by the
    main thread after the worker is done, so an interrupt never leaves half a file.
    """
    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["value"] = func(*args, **kwargs)
        except BaseException as exc:  # handed to the main thread
            box["error"] = exc

    worker = threading.Thread(target=target, name="mecanum-adrc-run", daemon=True)
    worker.start()
    while worker.is_alive():
        worker.join(0.05)
    if "error" in box:
        raise box["error"]
    return box["value"]  # type: ignore[no-any-return]


def _show_progress(args: argparse.Namespace) -> bool:
    """The progress bar: on a terminal, or forced by ``--progress``; never with ``--quiet``."""
    if args.quiet:
        return False
    return bool(args.progress or sys.stderr.isatty())


def _compare(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    if args.out is not None:
        require_matplotlib("compare --out")  # before any work
    controllers = check_controllers(args.controller, "--controller")
    log_formats = _log_formats(args)  # their packages checked before any work
    cfg = load_config(args.config) if args.config else default_config()
    cfg = _apply_overrides(cfg, args)
    exp, ctrl = cfg.experiment, cfg.controller
    if not args.quiet:
        who = "" if controllers == ("adrc",) else f"controllers {', '.join(controllers)}, "
        print(
            f"mecanum-adrc {__version__}: {exp.plant} plant, move {list(exp.start)} -> "
            f"{list(exp.goal)} (m, m, rad), T = {exp.duration} s, dt = {ctrl.dt} s, {who}"
            f"{ctrl.observer} observer, rejection {'on' if ctrl.rejection else 'off'}",
            flush=True,
        )
    results = _in_worker(run_controllers, cfg, controllers)
    defaults = None
    if "adrc" in controllers and not args.no_default_gains:
        defaults = _in_worker(run_default_gains, cfg)
    single = results[controllers[0]] if len(controllers) == 1 else None
    if not args.quiet:
        print()
        print(format_tables(single) if single is not None else format_controller_tables(results))
        if defaults is not None:
            print()
            print(format_default_gains(results["adrc"], defaults))
    if args.json is not None:
        doc = results["adrc"].to_json() if controllers == ("adrc",) else controllers_json(results)
        if defaults is not None:
            doc["default_gains"] = default_gains_json(defaults)
        _write(args.json, strict_dumps(doc))
        if not args.quiet:
            print(f"\nnumbers: {args.json}")
    if args.log is not None:
        written = _write_logs(results, args.log, log_formats)
        if not args.quiet:
            print(f"run logs: {len(written)} files in {args.log}")

    def plot() -> list[Path]:
        if args.out is None:
            return []
        if single is not None:
            return plot_comparison(single, args.out, fmt=args.format)
        return plot_controllers(results, args.out, fmt=args.format)

    return _finish(args, t0, "figures", plot)


def _model_arguments(p: argparse.ArgumentParser) -> None:
    """``--config``, ``--plant`` and ``--sensors``: the model a run uses (compare, montecarlo)."""
    p.add_argument("--config", type=Path, help="TOML file with robot, gains and options")
    p.add_argument("--plant", choices=PLANTS, help="plant model (default from the config)")
    p.add_argument("--sensors", choices=SENSORS, help="sensor set of the wheeled plant")
    for flag, unit, what in (
        ("tracker-noise", "M", "standard deviation of the tracker's x and y noise (m)"),
        ("imu-noise", "RAD", "standard deviation of the IMU yaw noise (rad)"),
        ("imu-bias", "RAD", "constant IMU yaw bias (rad)"),
    ):
        p.add_argument(f"--{flag}", type=float, metavar=unit, help=f"{what}; [sensors]")
    p.add_argument(
        "--sensor-delay",
        type=int,
        metavar="PERIODS",
        help="delay of the pose measurement (control periods); [sensors] delay",
    )


def _with_sensors(cfg: Config, args: argparse.Namespace) -> Config:
    """``cfg`` with the sensor parameters given on the command line (``--tracker-noise`` ...)
    replacing those of its ``[sensors]``; checked now, the message naming the flag."""
    flags = {"tracker_noise": "tracker_noise", "imu_noise": "imu_noise", "imu_bias": "imu_bias"}
    flags["delay"] = "sensor_delay"  # [sensors] key: the --flag's attribute
    given = {k: getattr(args, a) for k, a in flags.items() if getattr(args, a, None) is not None}
    if not given:
        return cfg
    new = dataclasses.replace(cfg, sensors=dataclasses.replace(cfg.sensors, **given))
    new.make_sensors()
    return new


def _controller_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--controller",
        type=lambda s: tuple(x.strip() for x in s.split(",") if x.strip()),
        default=("adrc",),
        metavar="NAMES",
        help=f"comma-separated controllers side by side, of {','.join(CONTROLLERS)} (default "
        "adrc); the baselines' gains from [baselines] or derived from [gains] (the same "
        "closed-loop bandwidth)",
    )


def _log_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--log",
        type=Path,
        metavar="DIR",
        help="write each run's signals to DIR/<profile>.<format> (DIR/<controller>/... with "
        "several controllers); Parquet and MCAP need the logs extra: "
        "pip install 'mecanum-adrc[logs]'",
    )
    p.add_argument(
        "--log-format",
        default="parquet",
        metavar="FORMATS",
        help="comma-separated formats of --log, of parquet,csv,mcap (default parquet)",
    )


def _log_formats(args: argparse.Namespace) -> tuple[str, ...]:
    """The formats of ``--log-format`` (checked, their packages present), or () without
    ``--log``."""
    names = tuple(x.strip() for x in args.log_format.split(",") if x.strip())
    known = tuple(logs.FORMATS.values())
    bad = [n for n in names if n not in known]
    if bad or not names or len(set(names)) != len(names):
        raise InvalidParameterError(
            f"--log-format must be distinct names of {','.join(known)}, got {args.log_format!r}"
        )
    if args.log is None:
        return ()
    for fmt in names:
        logs.require(fmt, "--log")
    return names


def _write_logs(
    results: dict[str, ComparisonResult], folder: Path, formats: tuple[str, ...]
) -> list[Path]:
    """Every run's log: ``folder/<run>.<ext>`` per format, in ``folder/<controller>/`` when
    there are several controllers."""
    written = []
    ext = {fmt: e for e, fmt in logs.FORMATS.items()}
    for name, result in results.items():
        where = folder if len(results) == 1 else folder / name
        for kind, run in result.runs.items():
            for fmt in formats:
                written.append(logs.write(run.result, where / f"{kind}{ext[fmt]}", format=fmt))
    return written


def format_controller_tables(results: dict[str, ComparisonResult]) -> str:
    """:func:`format_tables` for several controllers side by side: one row per coordinate and
    controller (the paper's hardware values on a row of their own), one column per profile."""
    names = list(results)
    kinds = list(results[names[0]].runs)
    header = [LABELS[k] for k in kinds]
    blocks = []
    for key, title in (
        ("overshoot_pct", "Table 2. Overshoot Mp (%) per controller"),
        ("rmse", "Table 3. RMSE (m, m, rad) per controller"),
    ):
        tables = {n: results[n].table(key) for n in names}
        rows = []
        for a in AXES:
            label = f"{key.split('_')[0]}({a})"
            for n in names:
                rows.append((f"{label} {n}", [_fmt(tables[n][k][a]) for k in kinds]))
            paper = [PAPER_TABLES[key].get(k, {}).get(a) for k in kinds]
            if any(v is not None for v in paper):
                rows.append((f"{label} [paper, hardware]", [_fmt(v or math.nan) for v in paper]))
        blocks.append(_table(title, rows, header))
    rows = []
    for key in _EXTRA_KEYS:
        tables = {n: results[n].table(key) for n in names}
        for i, a in enumerate(AXES):
            unit = SUMMARY_UNITS[key][i]
            for n in names:
                cells = [_fmt(tables[n][k][a]) for k in kinds]
                rows.append((f"{key}({a}) [{unit}] {n}", cells))
    blocks.append(_table("Extra metrics per controller", rows, header))
    return "\n\n".join(blocks)


def _montecarlo(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    if args.out is not None or args.plot is not None:
        require_matplotlib("montecarlo --plot" if args.plot is not None else "montecarlo --out")
    controllers = check_controllers(args.controller, "--controller")
    dask = dask_requested(args)
    cfg = load_config(args.config) if args.config else default_config()
    exp_kw = {k: getattr(args, k) for k in ("plant", "sensors") if getattr(args, k) is not None}
    cfg = dataclasses.replace(cfg, experiment=dataclasses.replace(cfg.experiment, **exp_kw))
    cfg = _with_sensors(cfg, args)
    rnd = Randomization(
        mass=args.mass,
        inertia=args.inertia,
        friction=args.friction,
        motor=args.motor,
        disturbance=tuple(args.disturbance),
        noise=tuple(args.noise),
        rolling=args.rolling,
        ripple=args.ripple,
    )
    profile = (args.profiles or cfg.experiment.profiles or ("cubic",))[0]
    for name in controllers:  # the gains, widths and move checked in the core, before any work
        check_run(cfg, profile, name, args.seed, rnd)
    options: dict[str, Any] = {
        "profiles": args.profiles,
        "show_progress": _show_progress(args),
        "trials": args.trials,
        "seed": args.seed,
        "threads": args.threads,
        "chunk": args.chunk,
        "randomization": rnd,
    }
    per: dict[str, dict[str, Any]] = {}
    if dask:  # in the main thread: Ctrl-C closes the cluster on its way out
        with dask_session(None, args.scheduler, args.workers, "--scheduler/--workers") as client:
            for name in controllers:
                per[name] = run_monte_carlo(cfg, controller=name, client=client, **options)
    else:
        for name in controllers:
            per[name] = _in_worker(run_monte_carlo, cfg, controller=name, **options)
    summaries = {n: {k: r.summary() for k, r in res.items()} for n, res in per.items()}
    if not args.quiet:
        kinds = list(per[controllers[0]])
        rows = []
        for col in ("overshoot_pct", "rmse", "max_abs_error", "final_error", "peak_abs_tau"):
            for a in ("x", "y", "theta"):
                for n in controllers:
                    cells = []
                    for k in kinds:
                        st = summaries[n][k][f"{col}_{a}"]
                        cells.append(f"{_fmt(st['mean'])} ({_fmt(st['p95'])})")
                    rows.append((f"{col}({a})" + ("" if len(controllers) == 1 else f" {n}"), cells))
        print()
        who = "" if controllers == ("adrc",) else f", controllers {', '.join(controllers)}"
        print(
            _table(
                f"Monte-Carlo, {args.trials} trials per profile, seed {args.seed}{who}: "
                "mean (95th percentile)",
                rows,
                [LABELS[k] for k in kinds],
            )
        )
    if args.json is not None:
        doc: dict[str, Any] = {
            "schema": "mecanum-adrc/montecarlo/1",
            "trials": args.trials,
            "seed": args.seed,
            "randomization": dataclasses.asdict(rnd),
            "config": cfg.to_dict(),
        }
        if controllers == ("adrc",):
            doc["summary"] = summaries["adrc"]
        else:  # side by side
            doc["schema"] = "mecanum-adrc/montecarlo-controllers/1"
            doc["controllers"] = {
                n: {"gains": cfg.baseline_gains(n), "summary": summaries[n]} for n in controllers
            }
        _write(args.json, strict_dumps(doc))  # non-finite numbers as null

    def plot() -> list[Path]:
        targets = [] if args.out is None else [args.out / "montecarlo.png"]
        if args.plot is not None:
            targets.append(args.plot)
        if len(controllers) == 1:
            results, labels = per[controllers[0]], None
        else:  # one box per profile and controller, side by side
            results = {f"{k}/{n}": r for n, res in per.items() for k, r in res.items()}
            labels = {f"{k}/{n}": f"{LABELS[k]}\n{n}" for n, res in per.items() for k in res}
        return [plot_monte_carlo(results, path, labels=labels) for path in targets]

    return _finish(args, t0, "figure", plot)


def _sweep_parser(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``sweep`` subcommand's arguments (docs/scale.md)."""
    s = sub.add_parser(
        "sweep",
        help="a parameter sweep (grid or random design) of Monte-Carlo trials, to Parquet",
        description="Run the design of a TOML file (docs/scale.md): every design point's "
        "Monte-Carlo trials, on local threads or a Dask cluster, one Parquet row per trial; "
        "resumable (the chunks already written are skipped). Prints the per-point summary.",
    )
    s.add_argument("design", type=Path, help="TOML design file")
    s.add_argument("--out", type=Path, help="Parquet file of the rows (resumable)")
    s.add_argument("--json", type=Path, help="write the per-point summary to this JSON file")
    backend_arguments(s)
    s.add_argument("--threads", type=int, metavar="N", help="local threads (default: one per core)")
    s.add_argument("--quiet", action="store_true", help="no table and no progress bar")


def _sweep(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    design = load_design(args.design)
    dask = dask_requested(args)
    result = sweep(
        design,
        out=args.out,
        backend="dask" if dask else "local",
        workers=args.workers if dask else args.threads,
        scheduler=args.scheduler,
        progress=None if not args.quiet else False,
    )
    if args.json is not None:
        _write(args.json, result.summary_json())
    if not args.quiet:
        n = len(result.columns["point"])
        print(f"mecanum-adrc {__version__}: {n} trials, {len(design.points())} design points")
        print(result.format_summary())
        if args.out is not None:
            print(f"rows: {args.out}")
        print(f"({time.perf_counter() - t0:.2f} s)")
    return 0


def _config(args: argparse.Namespace) -> int:
    text = dump_config()
    if args.dump in (None, "-"):
        sys.stdout.write(text)
    else:
        atomic_write_text(args.dump, text)
    return 0


def _interrupted() -> NoReturn:
    """After Ctrl-C: one line on standard error, then leave at once with status 130.

    ``os._exit`` does not wait for the worker thread (a Rust chunk may still be running); the
    files are safe, since only the main thread writes them, atomically.
    """
    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        pass
    sys.stderr.write("\nmecanum-adrc: interrupted\n")
    sys.stderr.flush()
    os._exit(EXIT_INTERRUPTED)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``mecanum-adrc``; returns the exit status (2 for bad input, 130 after
    Ctrl-C, which ends the process at once)."""
    try:
        args = _parser().parse_args(argv)
        if args.command == "compare":
            return _compare(args)
        if args.command == "montecarlo":
            return _montecarlo(args)
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "tune":
            return _tune_cli.run_cli(args)
        return _config(args)
    except KeyboardInterrupt:
        return _interrupted()
    except (MecanumAdrcError, ValueError, TypeError, OSError) as exc:
        print(f"mecanum-adrc: error: {exc}", file=sys.stderr)
        return 2
    except (ArithmeticError, RecursionError, MemoryError, LookupError) as exc:
        # a safety net: every known input is refused with a package exception before this
        print(f"mecanum-adrc: error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
