"""Figures of the paper's experiment (Figs. 4-7 equivalents) and of the Monte-Carlo runs.

Needs matplotlib, the ``plot`` extra (``pip install 'mecanum-adrc[plot]'``); this module imports
it only when a figure is made, so the rest of the package works without it.

Every ``*_figure`` function returns a :class:`matplotlib.figure.Figure` built directly (not
through ``pyplot``): no global backend is selected or changed, no window opens, and the figures
are freed with their last reference. :func:`save_figure` writes one atomically, its type taken
from the file's extension (``.png``, ``.svg``, ``.pdf``). Every axis is labelled with its unit.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import _core
from ._io import atomic_write
from .exceptions import InvalidParameterError
from .experiments import ComparisonResult, ProfileRun
from .labels import LABELS

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "FORMATS",
    "comparison_figures",
    "controllers_figure",
    "disturbance_figure",
    "error_figure",
    "failed_trials",
    "monte_carlo_figure",
    "overview_figure",
    "path_figure",
    "plot_comparison",
    "plot_controllers",
    "plot_error_history",
    "plot_monte_carlo",
    "plot_response",
    "require_matplotlib",
    "response_figure",
    "save_figure",
    "wheels_figure",
]

#: File types :func:`save_figure` writes (by extension).
FORMATS = ("png", "svg", "pdf")

#: What to install when matplotlib is missing.
PLOT_EXTRA = "pip install 'mecanum-adrc[plot]'"

_UNITS = ("x (m)", "y (m)", "theta (rad)")
_ERRORS = ("e_x (m)", "e_y (m)", "e_theta (rad)")
_FORCES = ("tau_x (N)", "tau_y (N)", "tau_theta (N m)")
_WHEELS = ("front left", "front right", "rear left", "rear right")
_DPI = 110


def require_matplotlib(what: str = "plotting") -> None:
    """Raise :class:`InvalidParameterError` naming the ``plot`` extra unless matplotlib can be
    imported (the CLI calls it before any work)."""
    try:
        import matplotlib.figure  # noqa: F401
    except ImportError:
        raise InvalidParameterError(
            f"{what} needs matplotlib, which is not installed: {PLOT_EXTRA}"
        ) from None


def _figure(**kwargs: Any) -> Figure:
    require_matplotlib()
    from matplotlib.figure import Figure

    return Figure(**kwargs)


def save_figure(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write ``fig`` to ``path`` atomically (a temporary file, then ``os.replace``); the type is
    the extension's, one of :data:`FORMATS`. Returns the path.

    Raises
    ------
    InvalidParameterError
        Another extension.
    """
    dest = Path(path)
    ext = dest.suffix.lower().lstrip(".")
    if ext not in FORMATS:
        raise InvalidParameterError(
            f"path must end in one of {['.' + f for f in FORMATS]}, got {str(dest)!r}"
        )
    return atomic_write(dest, lambda f: fig.savefig(f, format=ext, dpi=_DPI))


# --------------------------------------------------------------------------------------------
# One run
# --------------------------------------------------------------------------------------------


def _stacked_figure(
    title: str,
    ylabels: Sequence[str],
    draw: Callable[[int, Axes], None],
    *,
    figsize: tuple[float, float] = (7.5, 7.0),
    **legend: Any,
) -> Figure:
    """Three rows of axes over a shared time axis: ``draw(i, ax)`` fills row ``i``, labelled
    ``ylabels[i]`` and gridded; a legend on the first row when ``legend`` options are given."""
    fig = _figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    for i, ax in enumerate(axes):
        draw(i, ax)
        ax.set_ylabel(ylabels[i])
        ax.grid(True, alpha=0.3)
    if legend:
        axes[0].legend(**legend)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title)
    return fig


def response_figure(run: ProfileRun, *, title: str) -> Figure:
    """Response vs reference for x, y, theta of one run (the paper's Figs. 4-6)."""
    res = run.result

    def draw(i: int, ax: Axes) -> None:
        ax.plot(res.time, res.pos_ref[:, i], "--", color="tab:gray", label="reference")
        ax.plot(res.time, res.pose[:, i], color="tab:blue", label="robot")

    return _stacked_figure(title, _UNITS, draw, loc="best")


def error_figure(run: ProfileRun, *, title: str) -> Figure:
    """Tracking error pose - reference of one run (the paper's Fig. 7)."""
    res = run.result
    err = res.pose - res.pos_ref

    def draw(i: int, ax: Axes) -> None:
        ax.plot(res.time, err[:, i], color="tab:red")
        ax.axhline(0.0, color="k", lw=0.6)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))

    return _stacked_figure(title, _ERRORS, draw)


def disturbance_figure(run: ProfileRun, *, title: str) -> Figure:
    """The observer's disturbance estimate ``gamma_hat`` against the true lumped disturbance
    ``gamma`` (eq. 9) of one run, per axis (N, N, N m)."""
    res = run.result

    def draw(i: int, ax: Axes) -> None:
        ax.plot(res.time, res.gamma[:, i], color="k", lw=1.2, label="true gamma")
        ax.plot(res.time, res.gamma_hat[:, i], "--", color="tab:orange", label="estimate")

    names = ("Gamma_x (N)", "Gamma_y (N)", "Gamma_theta (N m)")
    return _stacked_figure(title, names, draw, loc="best")


def wheels_figure(run: ProfileRun, *, title: str) -> Figure | None:
    """Per-wheel motor torque at the wheel (``eta G Kt i``, default motor, before friction;
    N m), armature current (A) and voltage (V) of one run; ``None`` when the plant has no
    wheels."""
    res = run.result
    if res.wheel_current is None or res.wheel_voltage is None:
        return None
    motor = _core.Motor()
    gain = motor.efficiency * motor.gear_ratio * motor.torque_constant
    rows = (gain * res.wheel_current, res.wheel_current, res.wheel_voltage)

    def draw(i: int, ax: Axes) -> None:
        data = rows[i]
        for w in range(data.shape[1]):
            ax.plot(res.time, data[:, w], lw=1.0, label=_WHEELS[w])

    labels = ("torque at wheel (N m)", "current (A)", "voltage (V)")
    return _stacked_figure(
        title, labels, draw, figsize=(7.5, 7.5), loc="best", fontsize="small", ncol=2
    )


def plot_response(run: ProfileRun, path: str | os.PathLike[str], *, title: str) -> Path:
    """Write :func:`response_figure` to ``path`` (type by extension); returns the path."""
    return save_figure(response_figure(run, title=title), path)


def plot_error_history(run: ProfileRun, path: str | os.PathLike[str], *, title: str) -> Path:
    """Write :func:`error_figure` to ``path`` (type by extension); returns the path."""
    return save_figure(error_figure(run, title=title), path)


# --------------------------------------------------------------------------------------------
# All runs of a comparison
# --------------------------------------------------------------------------------------------


def path_figure(result: ComparisonResult) -> Figure:
    """The x-y path of every profile with the straight reference path, start and goal (left),
    and the cross-track deviation from that line against the progress along it (right, mm)."""
    exp = result.config.experiment
    fig = _figure(figsize=(12.0, 5.5), layout="constrained")
    ax, ax_c = fig.subplots(1, 2)
    p0 = np.asarray(exp.start[:2], dtype=float)
    delta = np.asarray(exp.goal[:2], dtype=float) - p0
    length = float(np.hypot(*delta))
    ax.plot(*zip(exp.start[:2], exp.goal[:2], strict=True), ":", color="k", label="reference")
    for kind, run in result.runs.items():
        xy = run.result.pose[:, :2]
        (line,) = ax.plot(xy[:, 0], xy[:, 1], lw=1.2, label=LABELS[kind])
        if length > 0.0:
            u = delta / length
            rel = xy - p0
            along = rel @ u / length
            cross = rel[:, 0] * u[1] - rel[:, 1] * u[0]
            ax_c.plot(along, 1e3 * cross, lw=1.0, color=line.get_color(), label=LABELS[kind])
    ax.plot(*exp.start[:2], "o", color="tab:green", label="start")
    ax.plot(*exp.goal[:2], "*", color="tab:red", ms=12, label="goal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize="small")
    ax_c.axhline(0.0, color="k", lw=0.6)
    ax_c.set_xlabel("progress along the line start -> goal (1 = goal)")
    ax_c.set_ylabel("cross-track deviation (mm, + to the right)")
    for a in (ax, ax_c):
        a.grid(True, alpha=0.3)
    fig.suptitle(f"Path in the plane, every profile, {exp.plant} plant")
    return fig


def overview_figure(result: ComparisonResult) -> Figure:
    """Every profile on every axis: tracking error (left) and force (right), linear axes.

    When one profile's error dwarfs the others' (the step's, tens of centimetres against
    millimetres), an inset on the error panel shows the other profiles on their own linear
    scale, placed where the large curve leaves room.
    """
    exp = result.config.experiment
    fig = _figure(figsize=(11.0, 8.0), layout="constrained")
    axes = fig.subplots(3, 2, sharex=True)
    colors: dict[str, Any] = {}
    for i in range(3):
        ax_e, ax_f = axes[i]
        peaks = {}
        for kind, run in result.runs.items():
            res = run.result
            err = res.pose[:, i] - res.pos_ref[:, i]
            (line,) = ax_e.plot(res.time, err, lw=1.0, label=LABELS[kind], color=colors.get(kind))
            colors[kind] = line.get_color()
            ax_f.plot(res.time, res.tau[:, i], lw=1.0, color=colors[kind])
            finite = err[np.isfinite(err)]
            peaks[kind] = (
                float(np.abs(finite).max()) if finite.size else 0.0,
                float(finite.mean()) if finite.size else 0.0,
            )
        big = max(peaks, key=lambda k: peaks[k][0])
        rest = [k for k in peaks if k != big]
        second = max((peaks[k][0] for k in rest), default=0.0)
        if rest and peaks[big][0] > 10.0 * second:
            # the big curve sits above zero: room below it on the right, and vice versa
            box = (0.55, 0.5, 0.42, 0.45) if peaks[big][1] > 0 else (0.55, 0.05, 0.42, 0.45)
            inset = ax_e.inset_axes(box)
            for kind in rest:
                res = result.runs[kind].result
                err = res.pose[:, i] - res.pos_ref[:, i]
                inset.plot(res.time, err, lw=0.9, color=colors[kind])
            inset.set_title(f"without {LABELS[big]}", fontsize="x-small")
            inset.tick_params(labelsize="x-small")
            inset.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
            inset.yaxis.get_offset_text().set_fontsize("x-small")
            inset.grid(True, alpha=0.3)
        ax_e.set_ylabel(_ERRORS[i])
        ax_f.set_ylabel(_FORCES[i])
        for ax in (ax_e, ax_f):
            ax.grid(True, alpha=0.3)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    fig.legend(
        *axes[0, 0].get_legend_handles_labels(), loc="outside lower center", ncol=len(result.runs)
    )
    axes[-1, 0].set_xlabel("time (s)")
    axes[-1, 1].set_xlabel("time (s)")
    fig.suptitle(f"All profiles, {exp.plant} plant: tracking error and force per axis")
    return fig


def comparison_figures(result: ComparisonResult) -> dict[str, Figure]:
    """Every figure of a comparison by file stem (see :func:`plot_comparison`)."""
    plant = result.config.experiment.plant
    figs: dict[str, Figure] = {}
    fig_no = {"step": "Fig. 4", "trapezoid": "Fig. 5", "cubic": "Fig. 6"}
    for kind, run in result.runs.items():
        tag = fig_no.get(kind, "extra")
        title = f"{LABELS[kind]} reference, {plant} plant ({tag} equivalent)"
        figs[f"response_{kind}"] = response_figure(run, title=title)
    kind = "cubic" if "cubic" in result.runs else list(result.runs)[-1]
    run = result.runs[kind]
    figs[f"error_history_{kind}"] = error_figure(
        run, title=f"Error history, {LABELS[kind]} reference, {plant} plant (Fig. 7 equivalent)"
    )
    figs["overview"] = overview_figure(result)
    figs["path"] = path_figure(result)
    figs[f"disturbance_{kind}"] = disturbance_figure(
        run, title=f"Disturbance estimate vs true, {LABELS[kind]} reference, {plant} plant"
    )
    wheels = wheels_figure(run, title=f"Wheels, {LABELS[kind]} reference, {plant} plant")
    if wheels is not None:
        figs[f"wheels_{kind}"] = wheels
    return figs


def plot_comparison(
    result: ComparisonResult, out_dir: str | os.PathLike[str], *, fmt: str = "png"
) -> list[Path]:
    """Write every figure of a comparison into ``out_dir`` as ``fmt`` files; returns the paths.

    Files: ``response_<profile>`` per profile (Figs. 4-6), ``error_history_<kind>`` (Fig. 7, the
    S-curve run, or the last profile's when the cubic was not run), ``overview`` (error and
    force of every profile on every axis), ``path`` (x-y path), ``disturbance_<kind>``
    (``gamma_hat`` vs ``gamma``) and, on the wheeled plant, ``wheels_<kind>`` (torque, current,
    voltage per wheel).
    """
    if fmt not in FORMATS:
        raise InvalidParameterError(f"fmt must be one of {list(FORMATS)}, got {fmt!r}")
    out = Path(out_dir)
    return [
        save_figure(fig, out / f"{stem}.{fmt}") for stem, fig in comparison_figures(result).items()
    ]


# --------------------------------------------------------------------------------------------
# Several controllers
# --------------------------------------------------------------------------------------------


def controllers_figure(results: Mapping[str, ComparisonResult], kind: str | None = None) -> Figure:
    """The controllers overlaid on one profile's run (default the S-curve, else the last
    profile): tracking error (left) and force (right) per axis, one line per controller."""
    names = list(results)
    runs = results[names[0]].runs
    if kind is None:
        kind = "cubic" if "cubic" in runs else list(runs)[-1]
    fig = _figure(figsize=(12.0, 8.0), layout="constrained")
    axes = fig.subplots(3, 2, sharex=True)
    for name in names:
        res = results[name].runs[kind].result
        for i in range(3):
            axes[i, 0].plot(res.time, res.error[:, i], lw=1.0, label=name)
            axes[i, 1].plot(res.time, res.tau[:, i], lw=1.0, label=name)
    for i in range(3):
        axes[i, 0].set_ylabel(_ERRORS[i])
        axes[i, 1].set_ylabel(_FORCES[i])
        for ax in axes[i]:
            ax.grid(True, alpha=0.3)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    axes[0, 0].legend(loc="best", fontsize="small")
    axes[-1, 0].set_xlabel("time (s)")
    axes[-1, 1].set_xlabel("time (s)")
    plant = results[names[0]].config.experiment.plant
    fig.suptitle(
        f"Controllers side by side, {LABELS[kind]} reference, {plant} plant: tracking error and "
        "force per axis"
    )
    return fig


def plot_controllers(
    results: Mapping[str, ComparisonResult], out_dir: str | os.PathLike[str], *, fmt: str = "png"
) -> list[Path]:
    """Several controllers' comparisons: every figure of :func:`plot_comparison` per
    controller in ``out_dir/<controller>/``, and ``controllers.<fmt>``
    (:func:`controllers_figure`) in ``out_dir``; returns the paths."""
    if fmt not in FORMATS:
        raise InvalidParameterError(f"fmt must be one of {list(FORMATS)}, got {fmt!r}")
    out = Path(out_dir)
    paths = [save_figure(controllers_figure(results), out / f"controllers.{fmt}")]
    for name, result in results.items():
        paths += plot_comparison(result, out / name, fmt=fmt)
    return paths


# --------------------------------------------------------------------------------------------
# Monte-Carlo
# --------------------------------------------------------------------------------------------


def _ranges(rnd: Any) -> str:
    pct = ", ".join(
        f"{name} +-{100 * getattr(rnd, name):g} %"
        for name in ("mass", "inertia", "friction", "motor")
    )
    dist = "/".join(f"{v:g}" for v in rnd.disturbance)
    noise = "/".join(f"{v:g}" for v in rnd.noise)
    return f"{pct}; disturbance +-{dist} (N, N, N m); noise sd {noise} (m, m, rad)"


def failed_trials(
    result: Any, tolerance: tuple[float, float, float] = (0.05, 0.05, 0.1)
) -> np.ndarray:
    """Mask of the failed trials of one :class:`~mecanum_adrc.montecarlo.MonteCarloResult`: a
    metric that is not finite (a diverged run), or a final error above ``tolerance`` on some
    axis (m, m, rad; default 5 cm, 5 cm, 0.1 rad: the robot did not reach the goal)."""
    m = result.metrics
    bad = np.zeros(result.trials, dtype=bool)
    for col in m.values():
        c = np.asarray(col, dtype=float)
        bad |= ~np.isfinite(c.reshape(c.shape[0], -1)).all(axis=1)
    with np.errstate(invalid="ignore"):
        bad |= (np.abs(m["final_error"]) > np.asarray(tolerance)).any(axis=1)
    return bad


def monte_carlo_figure(
    results: Mapping[str, Any],
    *,
    tolerance: tuple[float, float, float] = (0.05, 0.05, 0.1),
    labels: Mapping[str, str] | None = None,
) -> Figure:
    """Distributions of overshoot and RMSE per profile and axis, from
        :func:`mecanum_adrc.montecarlo.run_monte_carlo`.

        Failed trials (:func:`failed_trials`: not finite, or a final error above ``tolerance``,
    m, m, rad) are counted per profile (in the tick labels) and left out of the boxes, so that
    a few runs that never reached the goal cannot squash the bulk; the boxes show the
    quartiles, the whiskers the 5th and 95th percentiles of the others (RMSE on a log scale:
    the step's is two decades above the timed profiles'). The title names the plant, the seed,
    the trial count, the tolerance and the randomization ranges. ``labels`` names the boxes
    (default: the profile names of the keys); with several controllers the keys are e.g.
    ``"cubic/pid"``.
    """
    kinds = list(results)
    first = results[kinds[0]]
    fig = _figure(figsize=(12.0, 7.0), layout="constrained")
    axes = fig.subplots(2, 3)
    rows = (
        ("overshoot_pct", ("Mp x (%)", "Mp y (%)", "Mp theta (%)")),
        ("rmse", ("RMSE x (m)", "RMSE y (m)", "RMSE theta (rad)")),
    )
    failed = {k: failed_trials(results[k], tolerance) for k in kinds}
    box_labels = LABELS if labels is None else labels
    ticks = [f"{box_labels[k]}\n({int(failed[k].sum())} failed)" for k in kinds]
    for r, (key, names) in enumerate(rows):
        for i in range(3):
            ax = axes[r, i]
            data = [results[k].metrics[key][~failed[k], i] for k in kinds]
            ax.boxplot([d if d.size else [math.nan] for d in data], whis=(5, 95), showfliers=False)
            ax.set_xticks(range(1, len(kinds) + 1), ticks, rotation=30, fontsize="small")
            ax.set_ylabel(names[i])
            ax.grid(True, alpha=0.3, which="both")
            if key == "rmse":  # the step's RMSE is ~100 times the timed profiles': decades
                ax.set_yscale("log")
            else:
                ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    plant = getattr(first, "plant", "") or "?"
    fig.suptitle(
        f"Monte-Carlo, {plant} plant, seed {first.seed}, {first.trials} trials per profile "
        f"(failed: final error > {'/'.join(f'{v:g}' for v in tolerance)} m, m, rad or not "
        f"finite; whiskers 5-95 %)\n{_ranges(first.randomization)}",
        fontsize="medium",
    )
    return fig


def plot_monte_carlo(
    results: Mapping[str, Any],
    path: str | os.PathLike[str],
    *,
    labels: Mapping[str, str] | None = None,
) -> Path:
    """Write :func:`monte_carlo_figure` to ``path`` (type by extension; a folder gets
    ``montecarlo.png`` in it, as before); returns the file's path."""
    dest = Path(path)
    if dest.suffix.lower().lstrip(".") not in FORMATS:
        dest = dest / "montecarlo.png"
    return save_figure(monte_carlo_figure(results, labels=labels), dest)
