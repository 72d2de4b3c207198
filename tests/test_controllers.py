"""Controllers side by side (``--controller adrc,ladrc,pid``): the baselines' gains derived from
the ADRC's closed-loop bandwidth, each controller's numbers in the tables and the JSON, the ADRC's
equal to the single-controller run, and bad names refused in one line naming the flag."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from mecanum_adrc import Gains, InvalidParameterError, LinearAdrc, Pid
from mecanum_adrc.cli import _fmt, main
from mecanum_adrc.config import CONTROLLERS, BaselineConfig, default_config, from_dict
from mecanum_adrc.experiments import run_comparison, run_controllers
from mecanum_adrc.montecarlo import monte_carlo

CFG = default_config()
CFG = dataclasses.replace(
    CFG,
    experiment=dataclasses.replace(
        CFG.experiment, plant="paper", profiles=("step", "cubic"), duration=0.6, settle=0.3
    ),
)
FLAGS = ["--plant", "paper", "--profiles", "step,cubic", "--duration", "0.6", "--settle", "0.3"]


def test_the_baselines_get_the_adrcs_closed_loop_bandwidth():
    """w_n = sqrt(K1): the linear ADRC's law kp = w_c^2, kd = 2 w_c is the ADRC's (K1, K2) when
    K2 = 2 sqrt(K1); the PID's triple pole sits at w_n; the LESO's bandwidth is the ADRC's
    disturbance-filter cut-off."""
    k1 = np.array([16.0, 36.0, 64.0])
    gains = Gains(k1=k1, k2=2 * np.sqrt(k1), cutoff=[30.0, 40.0, 50.0])
    cfg = dataclasses.replace(CFG, gains=gains)
    wn = np.sqrt(k1)
    ladrc = cfg.controller_for("ladrc")
    assert isinstance(ladrc, LinearAdrc)
    np.testing.assert_array_equal(ladrc.controller_bandwidth**2, k1)
    np.testing.assert_array_equal(2 * ladrc.controller_bandwidth, gains.k2)
    np.testing.assert_array_equal(ladrc.observer_bandwidth, [30.0, 40.0, 50.0])
    pid = cfg.controller_for("pid")
    assert isinstance(pid, Pid)
    np.testing.assert_allclose(pid.gains["kp"], 3 * k1, rtol=1e-15)
    np.testing.assert_allclose(pid.gains["ki"], wn**3, rtol=1e-15)
    np.testing.assert_allclose(pid.gains["kd"], 3 * wn, rtol=1e-15)
    assert cfg.baseline_gains("adrc") == cfg.to_dict()["gains"]


def test_gains_from_the_config_file_override_the_derived_ones(tmp_path):
    cfg = from_dict({"baselines": {"pid_bandwidth": [3.0, 4.0, 5.0], "pid_filter_ratio": 8.0}})
    np.testing.assert_array_equal(cfg.controller_for("pid").gains["kd"], [9.0, 12.0, 15.0])
    assert cfg.to_dict()["baselines"] == {"pid_bandwidth": [3.0, 4.0, 5.0], "pid_filter_ratio": 8.0}
    assert "baselines" not in default_config().to_dict()  # the default documents stay as they were
    with pytest.raises(InvalidParameterError, match=r"\[baselines\] \(ladrc\).*bandwidth"):
        from_dict({"baselines": {"ladrc_observer_bandwidth": -1.0}})
    with pytest.raises(InvalidParameterError, match="unknown keys"):
        from_dict({"baselines": {"pid_gain": 1.0}})
    assert BaselineConfig() == default_config().baselines


def test_the_adrc_entry_equals_the_single_controller_run():
    many = run_controllers(CFG, ("pid", "adrc", "ladrc"))
    assert list(many) == ["pid", "adrc", "ladrc"]
    one = run_comparison(CFG)
    assert one.controller == "adrc"
    for kind, run in one.runs.items():
        for key, value in run.metrics.items():
            np.testing.assert_array_equal(many["adrc"].runs[kind].metrics[key], value)
    # the three are different loops: the cubic's RMSE differs between every pair
    rmse = {n: many[n].runs["cubic"].metrics["rmse"][0] for n in many}
    assert len(set(rmse.values())) == 3


def _compare(tmp_path, *extra):
    js = tmp_path / f"c{len(list(tmp_path.iterdir()))}.json"
    proc = subprocess.run(
        [sys.executable, "-m", "mecanum_adrc", "compare", *FLAGS, "--json", str(js), *extra],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout, json.loads(js.read_text())


def test_compare_side_by_side_in_the_tables_and_the_json(tmp_path):
    text, doc = _compare(tmp_path, "--controller", "adrc,ladrc,pid")
    single_text, single = _compare(tmp_path)
    assert single["schema"] == "mecanum-adrc/compare/1" and "controllers" not in single
    _, explicit = _compare(tmp_path, "--controller", "adrc")
    assert explicit == single  # the default is adrc, its document unchanged
    assert doc["schema"] == "mecanum-adrc/compare-controllers/1"
    assert list(doc["controllers"]) == list(CONTROLLERS)
    assert doc["controllers"]["adrc"]["profiles"] == single["profiles"]
    assert doc["config"] == single["config"]
    wn = math.sqrt(CFG.gains.k1[0])
    assert doc["controllers"]["pid"]["gains"] == {"bandwidth": [wn] * 3}
    lines = text.splitlines()
    for name in CONTROLLERS:
        prof = doc["controllers"][name]["profiles"]
        for axis in ("x", "y"):
            row = next(line for line in lines if line.startswith(f"rmse({axis}) {name} "))
            cells = row.split()[2:]
            assert cells == [_fmt(prof[k]["metrics"]["rmse"][axis]) for k in ("step", "cubic")]
    assert "[paper, hardware]" in text


@pytest.mark.parametrize("value", ["adrc,lqr", "pid,pid", ","])
@pytest.mark.parametrize("command", ["compare", "montecarlo"])
def test_bad_controller_names_give_one_line_naming_the_flag(capsys, command, value):
    assert main([command, "--controller", value]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("mecanum-adrc: error: --controller must be")
    assert "adrc, ladrc, pid" in err[0]


def test_shaping_is_the_adrcs_only_and_refused_before_any_run(monkeypatch):
    from mecanum_adrc import experiments

    shaped = dataclasses.replace(
        CFG, experiment=dataclasses.replace(CFG.experiment, shaping_rate=100.0)
    )
    with pytest.raises(InvalidParameterError, match="shaping.*'pid'"):
        run_comparison(shaped, controller="pid")

    def never(*args, **kwargs):
        raise AssertionError("a comparison ran")

    monkeypatch.setattr(experiments, "run_comparison", never)
    with pytest.raises(InvalidParameterError, match="shaping.*'ladrc'"):
        run_controllers(shaped, ("adrc", "ladrc"))


def test_montecarlo_side_by_side_and_the_adrc_summary_unchanged(tmp_path, capsys):
    base = ["montecarlo", "--plant", "paper", "--trials", "8", "--profiles", "cubic"]
    docs = []
    for extra in (["--quiet"], ["--controller", "adrc,pid"]):
        js = tmp_path / f"{len(docs)}.json"
        assert main([*base, *extra, "--json", str(js)]) == 0
        docs.append(json.loads(js.read_text()))
    single, both = docs
    lines = capsys.readouterr().out.splitlines()
    for name in ("adrc", "pid"):  # one table row per metric, axis and controller
        st = both["controllers"][name]["summary"]["cubic"]["rmse_y"]
        row = next(line for line in lines if line.startswith(f"rmse(y) {name} "))
        assert row.split()[2:] == [_fmt(st["mean"]), f"({_fmt(st['p95'])})"]
    assert single["schema"] == "mecanum-adrc/montecarlo/1" and "controllers" not in single
    assert both["schema"] == "mecanum-adrc/montecarlo-controllers/1"
    assert both["controllers"]["adrc"]["summary"] == single["summary"]
    paper = dataclasses.replace(
        default_config(), experiment=dataclasses.replace(default_config().experiment, plant="paper")
    )
    pid = monte_carlo(paper, profile="cubic", controller="pid", trials=8, seed=0)
    # the CLI's default widths are Randomization()'s
    got = both["controllers"]["pid"]["summary"]["cubic"]["rmse_x"]["mean"]
    assert got == pytest.approx(float(pid.metrics["rmse"][:, 0].mean()), rel=1e-12)


def test_figures_per_controller_and_overlaid(tmp_path):
    pytest.importorskip("matplotlib")
    png = b"\x89PNG\r\n\x1a\n"
    assert (
        main(["compare", "--quiet", *FLAGS, "--controller", "adrc,pid", "--out", str(tmp_path)])
        == 0
    )
    assert (tmp_path / "controllers.png").read_bytes()[:8] == png
    for name in ("adrc", "pid"):
        for stem in ("response_step", "response_cubic", "overview", "error_history_cubic"):
            assert (tmp_path / name / f"{stem}.png").read_bytes()[:8] == png
    mc = ["montecarlo", "--quiet", "--plant", "paper", "--trials", "4", "--profiles", "cubic"]
    assert main([*mc, "--controller", "ladrc,pid", "--plot", str(tmp_path / "mc.svg")]) == 0
    svg = (tmp_path / "mc.svg").read_text()
    assert "ladrc" in svg and "pid" in svg  # one box per profile and controller, labelled
