"""The numeric tuner (docs/tuning.md, section 7): cost, reproducibility, improvement, several
plants (MuJoCo too), the gains parametrization, the baseline, optuna, errors.

Every test gives its gains explicitly (the configuration's own: the paper's, or the candidate
``CANDIDATE`` of examples/tuned.toml), never relying on the library's defaults changing or not.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys

import numpy as np
import pytest

import mecanum_adrc
from mecanum_adrc import _core, cli
from mecanum_adrc.config import default_config, load_config
from mecanum_adrc.montecarlo import Randomization, monte_carlo
from mecanum_adrc.sweep import Design, evaluate_points, sweep
from mecanum_adrc.tuning import GAIN_PARAMETERS, Cost, tune

#: The paper's gains, given explicitly.
PAPER = _core.Gains(c1=250.0, c2=15.0, c3=2.5, cutoff=(17.5, 25.0, 20.0), k1=25.0, k2=10.0)
#: The candidate defaults of examples/tuned.toml (issue 13, item 6).
CANDIDATE = _core.Gains(c1=250.0, c2=15.0, c3=(5.0, 5.0, 2.5), cutoff=200.0, k1=400.0, k2=40.0)
#: A tracker like the acceptance's noisy row: 50 um, 0.5 mrad, no IMU bias, 2 periods late.
TRACKER = _core.Sensors(
    source="tracker", tracker_noise=5e-5, imu_noise=5e-4, imu_bias=0.0,
    encoder_counts=2**30, speed_window=1, delay=2,
)  # fmt: skip


def _small(plant: str = "paper", duration: float = 1.0, gains=PAPER, **exp):
    base = default_config()
    e = dataclasses.replace(base.experiment, plant=plant, duration=duration, settle=0.3, **exp)
    return dataclasses.replace(base, gains=gains, experiment=e)


def _declared(cfg, noise=(5e-5, 5e-5, 5e-4), latency=2):
    """``cfg`` with the tracker's noise and latency declared (boundary observer)."""
    c = dataclasses.replace(cfg.controller, observer="boundary", noise=noise, latency=latency)
    return dataclasses.replace(cfg, controller=c)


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
        ({"backend": "mpi"}, "backend"),
        ({"bounds": {"wn": (1.0,)}}, "bounds.wn"),
        ({"randomization": {"mass": 0.1}}, "randomization"),
        ({"plants": ("wheeled", "moon")}, "plants"),
        ({"plants": ()}, "plants"),
        ({"plants": "paper,paper"}, "plants"),
        ({"plants": 3}, "plants"),
        ({"aggregate": "median"}, "aggregate"),
        ({"optimizer": "cma"}, "optimizer"),
        ({"parametrization": "pid"}, "parametrization"),
        ({"parametrization": "gains", "parameters": ("wn",)}, "parameters"),
        ({"parametrization": "gains", "bounds": {"c3": (1.0, 2.0)}}, "bounds"),
        # the paper's observer (C2 = 15, not (C1/2)^2) is not in the bandwidth parametrization
        ({"include_baseline": True}, "include_baseline"),
        # the paper's cut-offs differ per axis: not in the shared-axis gains parametrization
        ({"include_baseline": True, "parametrization": "gains"}, "include_baseline"),
        (
            {
                "config": _small(gains=CANDIDATE),
                "include_baseline": True,
                "parametrization": "gains",
                "bounds": {"k1": (1.0, 100.0)},
            },
            "include_baseline",
        ),
        ({"include_baseline": 1}, "include_baseline"),
        ({"sensors": "tracker"}, "sensors"),
        ({"sensors": _core.Sensors()}, "sensors"),  # encoders: nothing the paper plant can do
        ({"workers": 0}, "workers"),
        ({"scheduler": "tcp://127.0.0.1:1"}, "client/scheduler"),
    ],
)
def test_bad_arguments_are_one_line_naming_the_field(kw, name) -> None:
    kw = {"config": _small(), **kw}
    with pytest.raises(mecanum_adrc.MecanumAdrcError, match=rf"^{name}\b") as e:
        tune(**kw)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize(("module", "kw"), [("mujoco", {"plants": "mujoco"}), ("optuna", {})])
def test_a_missing_optional_package_is_one_line(monkeypatch, module, kw) -> None:
    """Without mujoco (optuna): ``plants`` (``optimizer``) names the package and the extra."""
    monkeypatch.setitem(sys.modules, module, None)  # ``import`` raises ImportError
    kw = {"config": _small(), **kw}
    if module == "optuna":
        kw["optimizer"] = "optuna"
    with pytest.raises(mecanum_adrc.MecanumAdrcError) as e:
        tune(**kw)
    msg = str(e.value)
    assert msg.startswith("plants" if module == "mujoco" else "optimizer")
    assert f"needs {module}" in msg or f"needs the {module} package" in msg
    assert "pip install 'mecanum-adrc[" in msg and "\n" not in msg


@pytest.mark.parametrize(
    ("argv", "name"),
    [
        (["--params", "wn,foo", "--plant", "paper"], "parameters"),
        (["--plant", "paper,moon"], "plants"),
        (["--plant", "paper", "--parametrization", "gains", "--params", "wn"], "parameters"),
        (["--plant", "paper", "--sensor", "delay"], "--sensor"),
        (["--plant", "paper", "--sensor", "colour=red"], "--sensor"),
        (["--plant", "paper", "--sensor", "delay=two"], "--sensor delay"),
        (["--plant", "paper", "--threads", "2", "--workers", "2"], "--threads"),
    ],
)
def test_cli_bad_argument(capsys, argv, name) -> None:
    assert cli.main(["tune", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"mecanum-adrc: error: {name}") and "\n" not in err


def test_dask_backend_gives_the_local_result() -> None:
    """The candidates through a Dask cluster (2 worker processes): the same best gains, cost and
    history as on local threads; with MuJoCo, its trials on the workers too."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    client = distributed.Client(cluster)
    try:
        kw = {**BUDGET, "maxiter": 1, "workers": None}
        on_dask = tune(_small(), seed=5, backend="dask", client=client, **kw)
        mj: dict = {}
        try:
            import mujoco  # noqa: F401
        except ImportError:
            pass
        else:
            mj = dict(plants=("paper", "mujoco"), parameters=("wn",), trials=1, maxiter=0)
            mj_dask = tune(_mujoco_cfg(), seed=5, popsize=2, backend="dask", client=client, **mj)
    finally:
        client.close()
        cluster.close()
    local = tune(_small(), seed=5, **kw)
    assert on_dask.values == local.values and on_dask.history == local.history
    if mj:
        mj_local = tune(_mujoco_cfg(), seed=5, popsize=2, workers=2, **mj)
        assert mj_dask.evaluations == mj_local.evaluations
        assert mj_dask.baseline_plant_costs == mj_local.baseline_plant_costs


# -------------------------------------------------------------------------------------------
# Several plants, the gains parametrization, the baseline, optuna
# -------------------------------------------------------------------------------------------

#: Two plants' worth of a tiny budget: 2 parameters x population 2 x 2 generations, 2 trials.
TINY = dict(trials=2, maxiter=1, popsize=2, workers=2)


@pytest.mark.parametrize("aggregate", ["max", "mean"])
def test_the_cost_over_plants_is_the_rule_of_the_per_plant_costs(aggregate) -> None:
    """Best and baseline: the aggregate is the rule applied to the per-plant costs; each
    plant's baseline cost is the one a run on that plant alone finds (its own trials, the same
    seed), bit for bit."""
    cfg = _small("wheeled", 1.5, sensors="ideal")
    kw = {**TINY, "parameters": ("wn", "cutoff_factor"), "seed": 2}
    r = tune(cfg, plants=("wheeled", "paper"), aggregate=aggregate, **kw)

    def rule(per):
        vals = [per["wheeled"], per["paper"]]
        return max(vals) if aggregate == "max" else math.fsum(vals) / 2

    assert r.plants == ("wheeled", "paper") and r.aggregate == aggregate
    assert r.cost == rule(r.plant_costs) and r.baseline_cost == rule(r.baseline_plant_costs)
    assert r.cost == min(j for _, j in r.evaluations)
    for plant in r.plants:
        alone = tune(cfg, plants=plant, **{**kw, "maxiter": 0, "popsize": 1})
        assert alone.baseline_cost == r.baseline_plant_costs[plant]
        assert alone.plant_costs == {plant: alone.cost}
    doc = json.loads(r.to_json())
    assert doc["plant_costs"] == r.plant_costs and doc["plants"] == ["wheeled", "paper"]


def test_a_comma_separated_string_names_the_plants() -> None:
    kw = {**TINY, "parameters": ("wn",), "maxiter": 0, "seed": 1}
    a = tune(_small(), plants="paper, wheeled", **kw)
    b = tune(_small(), plants=["paper", "wheeled"], **kw)
    assert a.plants == b.plants == ("paper", "wheeled") and a.evaluations == b.evaluations


def test_the_gains_parametrization_holds_the_paper_observer() -> None:
    """Tuning C1 and C2 alone: every other gain is the configuration's (the candidate's), and
    the candidate's own observer (C1 = 250, C2 = 15, which the bandwidth mapping cannot give)
    is a point of the space: included, it is evaluated first and costs the baseline's cost."""
    pytest.importorskip("optuna")
    cfg = _small(gains=CANDIDATE)
    r = tune(
        cfg, parametrization="gains", parameters=("c1", "c2"), include_baseline=True,
        optimizer="optuna", **TINY,
    )  # fmt: skip
    first, j0 = r.evaluations[0]
    assert first == {"c1": 250.0, "c2": 15.0} and j0 == r.baseline_cost
    for k in ("c3", "cutoff", "k1", "k2"):
        np.testing.assert_array_equal(getattr(r.gains, k), getattr(CANDIDATE, k))
    np.testing.assert_array_equal(r.gains.c1, [r.values["c1"]] * 3)
    np.testing.assert_array_equal(r.gains.c2, [r.values["c2"]] * 3)
    for name, v in r.values.items():
        lo, hi, _ = GAIN_PARAMETERS[name]
        assert lo <= v <= hi


def test_split_theta_and_c3_of_the_gains_parametrization() -> None:
    r = tune(
        _small(gains=CANDIDATE), parametrization="gains", parameters=("k1", "c3_xy", "c3_theta"),
        split_theta=True, **{**TINY, "maxiter": 0},
    )  # fmt: skip
    assert set(r.values) == {"k1", "c3_xy", "c3_theta", "k1_theta"}
    g = r.gains
    assert g.k1[0] == g.k1[1] == r.values["k1"] and g.k1[2] == r.values["k1_theta"]
    assert g.c3[0] == g.c3[1] == r.values["c3_xy"] and g.c3[2] == r.values["c3_theta"]


@pytest.mark.parametrize("optimizer", ["de", "optuna"])
@pytest.mark.parametrize("seed", [0, 7])
def test_with_the_baseline_included_the_best_is_never_worse_than_it(optimizer, seed) -> None:
    """A strong baseline (the candidate on the paper plant) and a budget too small to beat it
    by chance: the reported best is no worse, and when nothing beat it, it is the baseline
    itself (its gains, its per-plant costs)."""
    if optimizer == "optuna":
        pytest.importorskip("optuna")
    cfg = _declared(_small(gains=CANDIDATE))
    r = tune(
        cfg, plants=("paper",), parametrization="gains", include_baseline=True,
        sensors=TRACKER, optimizer=optimizer, seed=seed, trials=2, maxiter=0, popsize=1,
    )  # fmt: skip
    assert r.cost <= r.baseline_cost
    assert r.cost <= min(j for _, j in r.evaluations)
    if not r.improved:
        assert r.gains == CANDIDATE and r.plant_costs == r.baseline_plant_costs
        assert r.values == {
            "k1": 400.0, "k2": 40.0, "cutoff": 200.0, "c1": 250.0, "c2": 15.0,
            "c3_xy": 5.0, "c3_theta": 2.5,
        }  # fmt: skip
    else:
        assert r.gains != CANDIDATE


def test_optuna_is_reproducible_bit_for_bit_and_seeded() -> None:
    pytest.importorskip("optuna")
    kw = {**TINY, "parameters": ("wn", "cutoff_factor"), "optimizer": "optuna"}
    a = tune(_small(), seed=3, **kw)
    b = tune(_small(), seed=3, **kw)
    c = tune(_small(), seed=4, **kw)
    assert a.evaluations == b.evaluations and a.history == b.history and a.gains == b.gains
    assert a.evaluations != c.evaluations
    assert len(a.evaluations) == 5 * 2  # max(5, popsize x parameters) x (maxiter + 1)
    assert a.history == sorted(a.history, reverse=True)
    assert a.cost == min(j for _, j in a.evaluations) == a.history[-1]


def test_the_paper_plant_measures_the_sensor_sets_noise_and_delay() -> None:
    """With ``sensors``, the paper plant (no sensor model) gets the tracker's noise in root sum
    of squares with the randomization's, and its delay: the same trials as that randomization
    given directly."""
    cfg = _declared(_small(gains=CANDIDATE))
    kw = {"plants": "paper", "parameters": ("wn",), "trials": 3, "maxiter": 0, "popsize": 1}
    with_sensors = tune(cfg, sensors=TRACKER, **kw)
    base = np.array(Randomization().noise)
    own = np.array([5e-5, 5e-5, 5e-4])
    noise = tuple(np.sqrt(base**2 + own**2))
    direct = tune(cfg, randomization=Randomization(noise=noise, delay=2), **kw)
    assert with_sensors.baseline_cost == direct.baseline_cost
    assert with_sensors.evaluations == direct.evaluations
    undelayed = tune(cfg, randomization=Randomization(noise=noise), **kw)
    assert undelayed.baseline_cost != direct.baseline_cost


def test_a_configurations_sensors_section_is_the_sensors_argument() -> None:
    """A configuration with ``[sensors]`` (and the preset) means what ``sensors=`` means: the
    same trials on the wheeled and the paper plant."""
    from mecanum_adrc.config import SENSOR_KEYS, SensorConfig

    cfg = _declared(_small("wheeled", 1.0, gains=CANDIDATE, sensors="tracker"))
    from_file = dataclasses.replace(
        cfg, sensors=SensorConfig(**{k: getattr(TRACKER, k) for k in SENSOR_KEYS})
    )
    kw = {"plants": "wheeled,paper", "parameters": ("wn",), "trials": 2, "maxiter": 0}
    a = tune(from_file, popsize=1, **kw)
    b = tune(cfg, sensors=TRACKER, popsize=1, **kw)
    assert a.baseline_cost == b.baseline_cost and a.evaluations == b.evaluations


def test_evaluate_points_keeps_every_randomization_field() -> None:
    """A sweep's chunk carries the whole randomization (rolling, ripple, delay too)."""
    cfg = _small("wheeled", 1.0, sensors="ideal")
    for rnd in (Randomization(rolling=0.0, ripple=0.0), Randomization(delay=3)):
        design = Design(config=cfg, randomization=rnd, trials=2, seed=1, chunk=2)
        cols = evaluate_points(design, [{}], workers=1)[0]
        mc = monte_carlo(cfg, trials=2, seed=1, randomization=rnd, threads=1).to_dict()
        for k, v in cols.items():
            np.testing.assert_array_equal(v, mc[k])


def test_a_measurement_delay_in_the_monte_carlo_and_its_declaration() -> None:
    """``Randomization.delay``: 0 is the undelayed run bit for bit; 2 periods late and
    undeclared, the RMSE grows by speed x delay; declared (``latency=2``), the predictor takes
    most of it back."""
    cfg = _declared(_small(gains=CANDIDATE), latency=None)

    def rmse(rnd, c=cfg):
        return monte_carlo(c, trials=4, seed=0, randomization=rnd).metrics["rmse"][:, 0].mean()

    noise = (5e-5, 5e-5, 5e-4)
    now = rmse(Randomization(noise=noise))
    assert now == rmse(Randomization(noise=noise, delay=0))
    late = rmse(Randomization(noise=noise, delay=2))
    declared = rmse(Randomization(noise=noise, delay=2), _declared(cfg))
    assert late > 3 * now and declared < 0.5 * late
    with pytest.raises(mecanum_adrc.InvalidTypeError, match="^delay"):
        Randomization(delay=1.5)
    with pytest.raises(mecanum_adrc.MecanumAdrcError, match="delay") as e:
        monte_carlo(cfg, trials=1, randomization=Randomization(delay=10**6))
    assert "\n" not in str(e.value)


def test_cli_several_plants_gains_baseline_optuna_sensors(tmp_path, capsys) -> None:
    pytest.importorskip("optuna")
    cfg = tmp_path / "c.toml"
    cfg.write_text(
        "[gains]\nc1 = 250.0\nc2 = 15.0\nc3 = [5.0, 5.0, 2.5]\ncutoff = 200.0\nk1 = 400.0\n"
        'k2 = 40.0\n[controller]\nobserver = "boundary"\nnoise = [5e-5, 5e-5, 5e-4]\n'
        'latency = 2\n[experiment]\nduration = 1.5\nsettle = 0.3\nsensors = "tracker"\n'
    )
    js = tmp_path / "t.json"
    argv = [
        "tune", "--config", str(cfg), "--plant", "wheeled,paper", "--aggregate", "mean",
        "--parametrization", "gains", "--params", "k1,k2", "--include-baseline",
        "--optimizer", "optuna", "--sensor", "tracker_noise=5e-5", "--sensor", "imu_bias=0",
        "--sensor", "delay=2", "--trials", "1", "--maxiter", "1", "--popsize", "2",
        "--threads", "2", "--json", str(js),
    ]  # fmt: skip
    assert cli.main(argv) == 0
    out = capsys.readouterr().out
    assert "mean of wheeled" in out and "parameters (gains): k1 = " in out
    doc = json.loads(js.read_text())
    assert doc["plants"] == ["wheeled", "paper"] and doc["optimizer"] == "optuna"
    assert doc["cost"] <= doc["baseline_cost"]
    assert doc["cost"] == math.fsum(doc["plant_costs"].values()) / 2
    assert doc["evaluations"] == 5 * 2  # max(5, 2 x 2) per round, 2 rounds


# -------------------------------------------------------------------------------------------
# The MuJoCo plant (real MuJoCo; skipped without it)
# -------------------------------------------------------------------------------------------


def _mujoco_cfg():
    """A short move on the MuJoCo plant (14 cm in 0.8 s, 0.3 s settling), exact pose."""
    cfg = _small("mujoco", 0.8, gains=CANDIDATE, sensors="ideal", goal=(-0.1, 0.1, 0.0))
    return cfg


def test_mujoco_candidates_run_the_monte_carlo_trials_in_processes() -> None:
    """On the MuJoCo plant (with the paper plant, judged on the worst): the same result in
    2 worker processes as in this process, bit for bit, and run twice; the MuJoCo baseline's
    cost is the cost of :func:`monte_carlo`'s own MuJoCo trials (the same path, reused)."""
    pytest.importorskip("mujoco")
    cfg = _mujoco_cfg()
    kw = dict(
        plants=("paper", "mujoco"), parameters=("wn",), trials=1, maxiter=1, popsize=2, seed=5
    )
    a = tune(cfg, workers=2, **kw)
    b = tune(cfg, workers=1, **kw)
    assert a.evaluations == b.evaluations and a.history == b.history and a.gains == b.gains
    assert a.cost == max(a.plant_costs.values()) < Cost().failure
    assert len(a.evaluations) == 5 * 2  # SciPy's smallest population (5) x (maxiter + 1)
    mc = monte_carlo(cfg, trials=1, seed=5, threads=1).to_dict()
    own = float(np.mean(Cost().of_trials(mc, cfg.robot)))
    assert a.baseline_plant_costs["mujoco"] == own


def test_mujoco_with_a_sensor_set() -> None:
    """A sensor set (``Config.with_sensors``) reaches the MuJoCo plant's trials (the runner of
    the tuner's candidates): the tracker's noise changes the metrics, and the same sensor set
    gives the same ones."""
    pytest.importorskip("mujoco")
    design = Design(config=_mujoco_cfg(), trials=1, seed=2, chunk=1)
    ideal = evaluate_points(design, [{}], workers=1)[0]
    tracked = dataclasses.replace(design, config=_mujoco_cfg().with_sensors(TRACKER))
    noisy = [evaluate_points(tracked, [{}], workers=1)[0] for _ in range(2)]
    assert ideal["rmse_x"][0] != noisy[0]["rmse_x"][0]
    for k, v in noisy[0].items():
        np.testing.assert_array_equal(v, noisy[1][k])


def test_a_sweep_on_the_mujoco_plant_runs_in_processes() -> None:
    """``sweep`` of a MuJoCo design: its chunks in 2 worker processes, the rows those of
    :func:`monte_carlo`'s MuJoCo trials."""
    pytest.importorskip("mujoco")
    cfg = _mujoco_cfg()
    rows = sweep(Design(config=cfg, trials=2, seed=3, chunk=1), workers=2, progress=False).columns
    mc = monte_carlo(cfg, trials=2, seed=3, threads=1).to_dict()
    for k in ("rmse_x", "overshoot_pct_y", "peak_wheel_slip", "final_error_theta"):
        np.testing.assert_array_equal(rows[k], mc[k])
