"""Figures (issue 15, item 5): Figure objects without pyplot, saved by extension, the content of
``compare --out`` and of the Monte-Carlo figure."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from paths import PACKAGE_ROOT

pytest.importorskip("matplotlib")

from matplotlib.figure import Figure  # noqa: E402

from mecanum_adrc import plotting  # noqa: E402
from mecanum_adrc.config import default_config  # noqa: E402
from mecanum_adrc.exceptions import InvalidParameterError  # noqa: E402
from mecanum_adrc.experiments import run_comparison  # noqa: E402
from mecanum_adrc.montecarlo import MonteCarloResult, Randomization  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MAGIC = {"png": b"\x89PNG\r\n\x1a\n", "svg": b"<?xml", "pdf": b"%PDF"}


def _config(plant: str, profiles=("step", "cubic"), duration=1.0):
    cfg = default_config()
    exp = dataclasses.replace(
        cfg.experiment, plant=plant, duration=duration, settle=0.3, profiles=profiles
    )
    return dataclasses.replace(cfg, experiment=exp)


@pytest.fixture(scope="module")
def wheeled():
    return run_comparison(_config("wheeled", duration=4.0))  # the paper's T: no saturation


@pytest.fixture(scope="module")
def paper():
    return run_comparison(_config("paper", ("trapezoid",)))


def test_every_comparison_figure_is_a_figure_with_labelled_axes(wheeled):
    figs = plotting.comparison_figures(wheeled)
    expected = {
        "response_step",
        "response_cubic",
        "error_history_cubic",
        "overview",
        "path",
        "disturbance_cubic",
        "wheels_cubic",
    }
    assert set(figs) == expected
    for stem, fig in figs.items():
        assert isinstance(fig, Figure), stem
        main_axes = [ax for ax in fig.axes if ax.get_label() != "inset_axes"]
        for ax in main_axes:
            if ax.get_ylabel():  # every panel names its quantity with a unit
                assert "(" in ax.get_ylabel(), (stem, ax.get_ylabel())
        assert fig.get_suptitle()


def test_overview_has_every_axis_on_linear_scales(wheeled):
    fig = plotting.overview_figure(wheeled)
    ylabels = {ax.get_ylabel() for ax in fig.axes}
    for name in ("e_x (m)", "e_y (m)", "e_theta (rad)", "tau_x (N)", "tau_y (N)"):
        assert name in ylabels
    assert all(ax.get_yscale() == "linear" for ax in fig.axes)
    # the step's error dwarfs the cubic's: an inset shows the cubic on its own scale
    assert any(ax.child_axes for ax in fig.axes)


def test_disturbance_figure_draws_gamma_and_its_estimate(wheeled):
    run = wheeled.runs["cubic"]
    fig = plotting.disturbance_figure(run, title="t")
    ax = fig.axes[0]
    ys = [line.get_ydata() for line in ax.get_lines()]
    assert any(np.array_equal(y, run.result.gamma[:, 0]) for y in ys)
    assert any(np.array_equal(y, run.result.gamma_hat[:, 0]) for y in ys)


def test_the_paper_plant_has_no_wheel_figure(paper):
    figs = plotting.comparison_figures(paper)
    assert not any(stem.startswith("wheels") for stem in figs)
    assert plotting.wheels_figure(paper.runs["trapezoid"], title="t") is None


@pytest.mark.parametrize("fmt", plotting.FORMATS)
def test_saved_by_extension(tmp_path: Path, paper, fmt: str):
    paths = plotting.plot_comparison(paper, tmp_path / "out", fmt=fmt)
    assert {p.suffix for p in paths} == {f".{fmt}"}
    for p in paths:
        assert p.read_bytes()[: len(MAGIC[fmt])] == MAGIC[fmt]
    assert not [p for p in (tmp_path / "out").iterdir() if p.name.endswith(".tmp")]


def test_unknown_extension_is_refused(tmp_path: Path, paper):
    fig = plotting.path_figure(paper)
    with pytest.raises(InvalidParameterError, match="path"):
        plotting.save_figure(fig, tmp_path / "fig.bmpx")
    with pytest.raises(InvalidParameterError, match="fmt"):
        plotting.plot_comparison(paper, tmp_path, fmt="gif")


def test_figures_never_touch_pyplot_or_the_backend(tmp_path: Path):
    code = f"""
import dataclasses, sys
import matplotlib
# the raw rcParams entry (get_backend() would resolve it, importing pyplot)
def backend():
    return repr(dict.__getitem__(matplotlib.rcParams, "backend"))
before = backend()
from mecanum_adrc import plotting
from mecanum_adrc.config import default_config
from mecanum_adrc.experiments import run_comparison
cfg = default_config()
exp = dataclasses.replace(cfg.experiment, plant="paper", duration=1.0, settle=0.2,
                          profiles=("cubic",))
res = run_comparison(dataclasses.replace(cfg, experiment=exp))
plotting.plot_comparison(res, {str(tmp_path)!r})
assert "matplotlib.pyplot" not in sys.modules, "pyplot was imported"
assert backend() == before, (before, backend())
print("ok")
"""
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    env["PYTHONPATH"] = PACKAGE_ROOT
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300
    )
    assert proc.stdout.strip() == "ok", proc.stderr


def _mc(profile: str, rmse: np.ndarray, final: np.ndarray) -> MonteCarloResult:
    n = rmse.shape[0]
    m = {
        "overshoot_pct": np.abs(rmse) * 10,
        "rmse": rmse,
        "max_abs_error": np.abs(rmse) * 2,
        "final_error": final,
        "peak_abs_tau": np.ones((n, 3)),
        "peak_wheel_slip": np.zeros(n),
        "peak_voltage": np.zeros(n),
    }
    return MonteCarloResult(profile, 7, Randomization(mass=0.3), m, plant="paper")


def test_monte_carlo_figure_counts_failures_and_keeps_the_bulk_readable(tmp_path: Path):
    rng = np.random.default_rng(1)
    n = 50
    rmse = 1e-3 * (1 + 0.1 * rng.random((n, 3)))
    final = 1e-4 * np.ones((n, 3))
    rmse[:3] = [1e3, 1e3, 1e3]  # three runs that never arrived...
    final[:3] = 2.0
    rmse[3, 0] = np.nan  # ... and one that diverged
    results = {"cubic": _mc("cubic", rmse, final)}
    assert plotting.failed_trials(results["cubic"]).sum() == 4
    fig = plotting.monte_carlo_figure(results)
    title = fig.get_suptitle()
    assert "paper plant" in title and "seed 7" in title and "mass +-30 %" in title
    rmse_x = next(ax for ax in fig.axes if ax.get_ylabel() == "RMSE x (m)")
    assert "4 failed" in rmse_x.get_xticklabels()[0].get_text()
    low, high = rmse_x.get_ylim()
    assert high < 1.0  # the bulk (about 1e-3 m) is not squashed by the 1e3 m failures
    path = plotting.plot_monte_carlo(results, tmp_path / "mc.svg")
    assert path.read_bytes()[:5] == MAGIC["svg"]
    assert plotting.plot_monte_carlo(results, tmp_path).name == "montecarlo.png"
