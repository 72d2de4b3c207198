"""The numeric tuner (docs/tuning.md, section 8): cost, reproducibility, improvement, errors."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

import mecanum_adrc
from mecanum_adrc import _core, cli
from mecanum_adrc.config import default_config, load_config
from mecanum_adrc.sweep import Design, evaluate_points, sweep
from mecanum_adrc.tuning import Cost, tune


def _small(plant: str = "paper", duration: float = 1.0, **exp):
    base = default_config()
    e = dataclasses.replace(base.experiment, plant=plant, duration=duration, settle=0.3, **exp)
    return dataclasses.replace(base, experiment=e)


#: A tiny budget: 2 parameters x population 3 x 3 generations, 2 trials each.
BUDGET = dict(parameters=("wn", "cutoff_factor"), trials=2, maxiter=2, popsize=3, workers=2)


def _cols(**kw):
    names = [
        f"{k}_{a}"
        for k in ("rmse", "overshoot_pct", "peak_abs_tau", "final_error", "max_abs_error")
        for a in ("x", "y", "theta")
    ]
    cols = {n: np.zeros(1) for n in names + ["peak_voltage", "peak_wheel_slip"]}
    cols.update({k: np.array([v], dtype=float) for k, v in kw.items()})
    return cols


def test_cost_of_a_trial_by_hand() -> None:
    """1 mm RMSE on x and y costs 1, 2 mrad on theta 2, 0.5 % overshoot 0.5; 12.1 V against an
    11 V limit adds 100 x (0.1)^2 = 1; the wheel torque bound r/4 (Fx + Fy + Ft/d) of 100 N
    each is 0.03/4 x (200 + 100/0.34) = 3.706 N m, over 1.5: effort 0.01 x 2.47 and penalty
    100 x 1.47^2."""
    c = Cost()
    r = _core.Robot()
    j = c.of_trials(_cols(rmse_x=1e-3, rmse_y=1e-3, rmse_theta=2e-3, overshoot_pct_y=0.5), r)
    assert j[0] == pytest.approx(1 + 2 + 0.5)
    j = c.of_trials(_cols(peak_voltage=12.1), r)
    assert j[0] == pytest.approx(100 * (12.1 / 11 - 1) ** 2)
    t = r.wheel_radius / 4 * (200 + 100 / r.d) / 1.5
    j = c.of_trials(_cols(peak_abs_tau_x=100, peak_abs_tau_y=100, peak_abs_tau_theta=100), r)
    assert j[0] == pytest.approx(0.01 * t + 100 * (t - 1) ** 2)
    # failed trials: a non-finite metric, a lost heading, a final error beyond the bound
    for bad in ({"rmse_x": np.nan}, {"max_abs_error_theta": 0.06}, {"final_error_y": -0.03}):
        assert c.of_trials(_cols(**bad), r)[0] == c.failure


def test_evaluate_points_is_the_sweeps_runner() -> None:
    """The same point through ``sweep`` and through ``evaluate_points``: identical metrics."""
    cfg = _small()
    design = Design(config=cfg, grid={"gains.wn": [8.0, 12.0]}, trials=3, chunk=2, seed=4)
    rows = sweep(design, progress=False).columns
    points = design.points()
    cols = evaluate_points(design, points, workers=2)
    for p, c in enumerate(cols):
        sel = rows["point"] == p
        for k, v in c.items():
            np.testing.assert_array_equal(v, rows[k][sel])


def test_reproducible_and_better_than_the_paper_gains() -> None:
    a = tune(_small(), seed=3, **BUDGET)
    b = tune(_small(), seed=3, **BUDGET)
    assert a.values == b.values and a.cost == b.cost and a.history == b.history
    assert a.gains == b.gains
    assert len(a.evaluations) == 3 * 2 * 3
    assert a.history == sorted(a.history, reverse=True)  # the best so far never rises
    assert a.cost == min(j for _, j in a.evaluations) == a.history[-1]
    assert a.cost < a.baseline_cost  # the paper's gains on the same trials


def test_wheeled_plant_improves_too() -> None:
    """A 3 s move (a 1 s one saturates the motors, docs/experiment.md)."""
    r = tune(_small("wheeled", 3.0, sensors="ideal"), seed=1, **{**BUDGET, "trials": 1})
    assert r.cost < r.baseline_cost


def test_cli_writes_a_usable_config(tmp_path, capsys) -> None:
    js, tm = tmp_path / "t.json", tmp_path / "t.toml"
    args = [
        "tune",
        "--plant",
        "paper",
        "--duration",
        "1",
        "--params",
        "wn",
        "--trials",
        "1",
        "--maxiter",
        "1",
        "--popsize",
        "3",
        "--json",
        str(js),
        "--toml",
        str(tm),
    ]
    assert cli.main(args) == 0
    out = capsys.readouterr().out
    assert "k1 (1/s^2)" in out and "generation 1" in out
    doc = json.loads(js.read_text())
    cfg = load_config(tm)
    np.testing.assert_array_equal(cfg.gains.k1, doc["gains"]["k1"])
    assert doc["gains"]["k1"][0] == pytest.approx(doc["values"]["wn"] ** 2)
    assert len(doc["history"]) == 2 and doc["cost"] == doc["history"][-1]


@pytest.mark.parametrize(
    ("kw", "name"),
    [
        ({"parameters": ("wn", "foo")}, "parameters"),
        ({"parameters": ()}, "parameters"),
        ({"bounds": {"wn": (5.0, 1.0)}}, "bounds.wn"),
        ({"bounds": {"zeta": (0.5, 1.0)}}, "bounds"),
        ({"trials": 0}, "trials"),
        ({"popsize": 0}, "popsize"),
        ({"profile": "sine"}, "profile"),
        ({"cost": Cost(slip_limit=0.0)}, "cost.slip_limit"),
        ({"cost": Cost(overshoot=-1.0)}, "cost.overshoot"),
        ({"noise": -1.0}, "noise"),
        ({"config": _small("mujoco")}, "plant"),
        ({"backend": "mpi"}, "backend"),
        ({"bounds": {"wn": (1.0,)}}, "bounds.wn"),
        ({"randomization": {"mass": 0.1}}, "randomization"),
    ],
)
def test_bad_arguments_are_one_line_naming_the_field(kw, name) -> None:
    kw = {"config": _small(), **kw}
    with pytest.raises(mecanum_adrc.MecanumAdrcError, match=rf"^{name}\b") as e:
        tune(**kw)
    assert "\n" not in str(e.value)


def test_cli_bad_argument(capsys) -> None:
    assert cli.main(["tune", "--params", "wn,foo", "--plant", "paper"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("mecanum-adrc: error: parameters") and "\n" not in err


def test_dask_backend_gives_the_local_result() -> None:
    """The candidates through a Dask cluster (2 worker processes): the same best gains, cost and
    history as on local threads."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    client = distributed.Client(cluster)
    try:
        kw = {**BUDGET, "maxiter": 1, "workers": None}
        on_dask = tune(_small(), seed=5, backend="dask", client=client, **kw)
    finally:
        client.close()
        cluster.close()
    local = tune(_small(), seed=5, **kw)
    assert on_dask.values == local.values and on_dask.history == local.history
