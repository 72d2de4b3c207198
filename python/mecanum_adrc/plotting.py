"""Figures of the paper's experiment (Figs. 4-7 equivalents), written as PNG files.

Uses matplotlib with the non-interactive Agg backend; every axis is labelled with its unit.
"""

from __future__ import annotations

from pathlib import Path

from .experiments import ComparisonResult
from .labels import LABELS

__all__ = ["plot_comparison", "plot_error_history", "plot_monte_carlo", "plot_response"]

_UNITS = ("x (m)", "y (m)", "theta (rad)")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def plot_response(run, path: Path, *, title: str) -> Path:
    """Response vs reference for x, y, theta of one run (the paper's Figs. 4-6)."""
    plt = _pyplot()
    res = run.result
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.0), sharex=True, constrained_layout=True)
    for i, ax in enumerate(axes):
        ax.plot(res.time, res.pos_ref[:, i], "--", color="tab:gray", label="reference")
        ax.plot(res.time, res.pose[:, i], color="tab:blue", label="robot")
        ax.set_ylabel(_UNITS[i])
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best")
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_error_history(run, path: Path, *, title: str) -> Path:
    """Tracking error pose - reference of one run (the paper's Fig. 7)."""
    plt = _pyplot()
    res = run.result
    err = res.pose - res.pos_ref
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.0), sharex=True, constrained_layout=True)
    names = ("e_x (m)", "e_y (m)", "e_theta (rad)")
    for i, ax in enumerate(axes):
        ax.plot(res.time, err[:, i], color="tab:red")
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_ylabel(names[i])
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_comparison(result: ComparisonResult, out_dir: str | Path) -> list[Path]:
    """Write every figure of a comparison into ``out_dir``; returns the paths.

    Files: ``response_<profile>.png`` per profile (Figs. 4-6: step, trapezoid, S-curve, plus the
    extra profiles), ``error_history_cubic.png`` (Fig. 7, the S-curve run; or of the last profile
    run when the cubic was not run), and ``overview.png`` (x error and force of every profile).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    plant = result.config.experiment.plant
    paths = []
    fig_no = {"step": "Fig. 4", "trapezoid": "Fig. 5", "cubic": "Fig. 6"}
    for kind, run in result.runs.items():
        tag = fig_no.get(kind, "extra")
        title = f"{LABELS[kind]} reference, {plant} plant ({tag} equivalent)"
        paths.append(plot_response(run, out / f"response_{kind}.png", title=title))
    kind = "cubic" if "cubic" in result.runs else list(result.runs)[-1]
    paths.append(
        plot_error_history(
            result.runs[kind],
            out / f"error_history_{kind}.png",
            title=f"Error history, {LABELS[kind]} reference, {plant} plant (Fig. 7 equivalent)",
        )
    )
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True, constrained_layout=True)
    for kind, run in result.runs.items():
        res = run.result
        axes[0].plot(res.time, res.pose[:, 0] - res.pos_ref[:, 0], label=LABELS[kind])
        axes[1].plot(res.time, res.tau[:, 0], label=LABELS[kind])
    axes[0].set_ylabel("e_x (m)")
    axes[0].set_yscale("symlog", linthresh=1e-5)
    axes[1].set_ylabel("tau_x (N)")
    axes[1].set_yscale("symlog", linthresh=1.0)
    axes[1].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    fig.suptitle(f"All profiles, {plant} plant: x tracking error and force")
    path = out / "overview.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    paths.append(path)
    return paths


def plot_monte_carlo(results, out_dir: str | Path) -> Path:
    """Distributions of overshoot and RMSE per profile and axis (box plots), from
    :func:`mecanum_adrc.montecarlo.run_monte_carlo`; writes ``montecarlo.png``."""
    plt = _pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    kinds = list(results)
    fig, axes = plt.subplots(2, 3, figsize=(11.0, 6.5), constrained_layout=True)
    rows = (
        ("overshoot_pct", ("Mp x (%)", "Mp y (%)", "Mp theta (%)")),
        ("rmse", ("RMSE x (m)", "RMSE y (m)", "RMSE theta (rad)")),
    )
    for r, (key, names) in enumerate(rows):
        for i in range(3):
            ax = axes[r, i]
            data = [results[k].metrics[key][:, i] for k in kinds]
            ax.boxplot(data, showfliers=True)
            ax.set_xticks(range(1, len(kinds) + 1), [LABELS[k] for k in kinds], rotation=30)
            ax.set_ylabel(names[i])
            ax.grid(True, alpha=0.3)
    n = results[kinds[0]].trials
    fig.suptitle(f"Monte-Carlo: {n} randomized trials per profile")
    path = out / "montecarlo.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
