"""Monte-Carlo runs: determinism, agreement with a single simulation, statistics, CLI."""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from mecanum_adrc import InvalidParameterError, metrics, simulate
from mecanum_adrc.config import default_config
from mecanum_adrc.montecarlo import Randomization, monte_carlo

SMALL = dataclasses.replace(
    default_config(),
    experiment=dataclasses.replace(
        default_config().experiment, duration=1.0, settle=0.5, plant="paper"
    ),
)
WHEELED = dataclasses.replace(
    SMALL, experiment=dataclasses.replace(SMALL.experiment, plant="wheeled")
)


def test_results_do_not_depend_on_threads_or_chunks():
    a = monte_carlo(SMALL, trials=24, seed=7, threads=1)
    b = monte_carlo(SMALL, trials=24, seed=7, threads=2, chunk=5)
    for key in a.metrics:
        np.testing.assert_array_equal(a.metrics[key], b.metrics[key])
    c = monte_carlo(SMALL, trials=24, seed=8, threads=2)
    assert not np.array_equal(a.metrics["rmse"], c.metrics["rmse"])


@pytest.mark.parametrize("profile", ["step", "cubic", "jerk_limited"])
def test_without_randomness_every_trial_is_the_nominal_simulation(profile):
    """Zero widths and zero noise: each trial is the deterministic run, and the Rust-side
    streaming metrics equal mecanum_adrc.metrics on that run's arrays."""
    from mecanum_adrc.experiments import make_profile
    from mecanum_adrc.profiles import grid

    none = Randomization(mass=0, inertia=0, friction=0, disturbance=(0, 0, 0), noise=(0, 0, 0))
    mc = monte_carlo(SMALL, profile=profile, trials=3, randomization=none)
    exp = SMALL.experiment
    prof = make_profile(profile, exp)
    ref = grid(prof, SMALL.controller.dt, t_end=exp.duration + exp.settle)
    import mecanum_adrc as m

    res = simulate(
        SMALL.make_controller(),
        m.PaperPlant(),
        ref.position,
        ref.velocity,
        ref.acceleration,
        q0=exp.start,
    )
    scale = metrics.held_axis_scale(exp.start, exp.goal, SMALL.robot.d)
    expected = {
        "rmse": metrics.rmse(res.pose, res.pos_ref),
        "max_abs_error": metrics.max_abs_error(res.pose, res.pos_ref),
        "overshoot_pct": metrics.overshoot(res.time, res.pose, exp.start, exp.goal, scale=scale),
        "peak_abs_tau": metrics.peak_abs(res.tau),
        "final_error": res.pose[-1] - np.array(exp.goal),
    }
    for key, value in expected.items():
        for trial in range(3):
            np.testing.assert_allclose(mc.metrics[key][trial], value, rtol=1e-9, atol=1e-15)


def test_randomization_widens_the_distribution():
    calm = monte_carlo(SMALL, trials=40, randomization=Randomization(disturbance=(0.5, 0.5, 0.0)))
    rough = monte_carlo(SMALL, trials=40, randomization=Randomization(disturbance=(8.0, 8.0, 0.0)))
    assert rough.metrics["max_abs_error"][:, 0].mean() > calm.metrics["max_abs_error"][:, 0].mean()


def test_summary_and_dataframe_columns():
    mc = monte_carlo(SMALL, trials=30)
    cols = mc.to_dict()
    assert len(cols["trial"]) == 30
    assert {"rmse_x", "rmse_y", "rmse_theta", "overshoot_pct_theta", "peak_voltage"} <= set(cols)
    s = mc.summary()
    x = cols["rmse_x"]
    assert s["rmse_x"]["mean"] == pytest.approx(x.mean())
    assert s["rmse_x"]["std"] == pytest.approx(x.std(ddof=1))
    assert s["rmse_x"]["min"] <= s["rmse_x"]["p5"] <= s["rmse_x"]["median"] <= s["rmse_x"]["max"]


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"trials": 0}, "trials"),
        ({"seed": -1}, "seed"),
        ({"threads": 0}, "threads"),
        ({"randomization": Randomization(mass=1.5)}, "mass"),
        ({"randomization": Randomization(noise=(-1.0, 0.0, 0.0))}, "noise"),
        ({"profile": "zigzag"}, "zigzag"),
    ],
)
def test_bad_arguments(kwargs, needle):
    with pytest.raises((InvalidParameterError, ValueError), match=needle):
        monte_carlo(SMALL, **kwargs)


def test_cli(tmp_path):
    js = tmp_path / "mc.json"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "mecanum_adrc",
            "montecarlo",
            "--trials",
            "20",
            "--profiles",
            "step,cubic",
            "--json",
            str(js),
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "Monte-Carlo, 20 trials" in proc.stdout
    doc = json.loads(js.read_text())
    assert doc["schema"] == "mecanum-adrc/montecarlo/1"
    assert set(doc["summary"]) == {"step", "cubic"}
    assert (tmp_path / "montecarlo.png").read_bytes()[:4] == b"\x89PNG"


def test_wheeled_plant_trials_are_deterministic_and_vary():
    a = monte_carlo(WHEELED, trials=8, seed=3, threads=1)
    b = monte_carlo(WHEELED, trials=8, seed=3, threads=2, chunk=3)
    for key in a.metrics:
        np.testing.assert_array_equal(a.metrics[key], b.metrics[key])
    assert np.all(a.metrics["peak_voltage"] > 0)  # wheel signals are recorded
    assert np.ptp(a.metrics["rmse"][:, 0]) > 0  # trials differ


# The Dask backends: the same trials, bit for bit -------------------------------------------


@pytest.mark.parametrize("controller", ["adrc", "ladrc", "pid"])
def test_dask_workers_give_the_local_trials_bit_for_bit(client, controller):
    """Trial i depends on (seed, i) only: chunks of 3 by trial index on two worker processes,
    finishing in any order, merge into the local run's arrays."""
    local = monte_carlo(SMALL, controller=controller, trials=10, seed=5, threads=1)
    seen = []
    dask = monte_carlo(
        SMALL,
        controller=controller,
        trials=10,
        seed=5,
        chunk=3,
        client=client,
        progress=lambda done, total: seen.append((done, total)),
    )
    assert dask.metrics.keys() == local.metrics.keys()
    for key in local.metrics:
        np.testing.assert_array_equal(dask.metrics[key], local.metrics[key], err_msg=key)
    assert (dask.controller, dask.plant) == (controller, "paper")
    assert seen[0] == (0, 10) and seen[-1] == (10, 10) and len(seen) == 1 + 4  # 3+3+3+1
    assert len(set(client.run(os.getpid).values())) == 2  # two processes really served it


def test_dask_runs_a_python_plant_in_the_workers(client):
    pytest.importorskip("mujoco")
    from mecanum_adrc.config import Config, ExperimentConfig

    exp = ExperimentConfig(
        plant="mujoco", sensors="tracker", goal=(-0.1, 0.1, 0.0), duration=0.2, settle=0.05
    )
    cfg = Config(experiment=exp)
    local = monte_carlo(cfg, trials=2, seed=7, threads=1)
    dask = monte_carlo(cfg, trials=2, seed=7, chunk=1, client=client)
    for key in local.metrics:
        np.testing.assert_array_equal(dask.metrics[key], local.metrics[key], err_msg=key)
    assert dask.plant == "mujoco"


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"workers": 2, "threads": 2}, "threads: local threads, not with workers"),
        ({"workers": 2, "scheduler": "tcp://127.0.0.1:1"}, "give one Dask backend"),
        ({"workers": 0}, "workers"),
        ({"scheduler": "tcp://127.0.0.1:1"}, "scheduler: cannot connect"),
        ({"controller": "lqr"}, "controller"),
    ],
)
def test_bad_backends_are_refused_before_any_trial(kwargs, needle):
    pytest.importorskip("distributed")
    with pytest.raises(InvalidParameterError, match=needle):
        monte_carlo(SMALL, trials=2, **kwargs)


def test_cli_on_a_local_cluster_prints_the_local_statistics(tmp_path):
    pytest.importorskip("distributed")
    common = ["montecarlo", "--plant", "paper", "--trials", "6", "--profiles", "cubic"]
    common += ["--seed", "2", "--quiet"]
    docs = []
    for extra in (["--threads", "1"], ["--workers", "1", "--chunk", "2"]):
        js = tmp_path / f"{len(docs)}.json"
        proc = subprocess.run(
            [sys.executable, "-m", "mecanum_adrc", *common, *extra, "--json", str(js)],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert proc.returncode == 0, proc.stderr
        docs.append(json.loads(js.read_text()))
    assert docs[0] == docs[1]
    proc = subprocess.run(
        [sys.executable, "-m", "mecanum_adrc", *common, "--workers", "2", "--threads", "2"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip() == (
        "mecanum-adrc: error: --threads: local threads, not with --workers/--scheduler"
    )


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"randomization": Randomization(mass=1.5)}, "mass"),
        ({"randomization": Randomization(noise=(-1.0, 0.0, 0.0))}, "noise"),
    ],
)
def test_bad_widths_on_dask_fail_before_a_cluster_starts(monkeypatch, kwargs, needle):
    from mecanum_adrc import montecarlo as mc

    def never(*args, **kw):
        raise AssertionError("a Dask session was opened")

    monkeypatch.setattr(mc, "session", never)
    with pytest.raises(InvalidParameterError, match=needle):
        monte_carlo(SMALL, trials=2, workers=2, **kwargs)


@pytest.mark.parametrize(
    ("extra", "line"),
    [
        (["--workers", "1", "--mass", "1.5"], "mass must be a relative half-width in [0, 1)"),
        (["--scheduler", "tcp://127.0.0.1:9"], "scheduler: cannot connect to 'tcp://127.0.0.1:9'"),
    ],
)
def test_cli_dask_errors_are_one_line(extra, line):
    pytest.importorskip("distributed")
    proc = subprocess.run(
        [sys.executable, "-m", "mecanum_adrc", "montecarlo", "--plant", "paper", "--trials", "2"]
        + extra,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    err = proc.stderr.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"mecanum-adrc: error: {line}"), proc.stderr
