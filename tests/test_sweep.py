"""Parameter sweeps: the same rows on every backend, a lost worker changes nothing, a stopped
run resumes, and a bad design is refused in one line before any trial runs."""

from __future__ import annotations

import dataclasses
import json
import os

import numpy as np
import pytest

from mecanum_adrc import InvalidParameterError, MecanumAdrcError
from mecanum_adrc.cli import main
from mecanum_adrc.config import default_config
from mecanum_adrc.sweep import Design, design_from_dict, load_design, read_results, sweep

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")

# The paper plant on a short move: about 1 ms per trial.
CFG = default_config()
CFG = dataclasses.replace(
    CFG, experiment=dataclasses.replace(CFG.experiment, plant="paper", duration=1.0, settle=0.3)
)


def _design(**kw):
    base = {
        "config": CFG,
        "grid": {"gains.wn": [4.0, 6.0], "controller.observer": ["implicit", "explicit"]},
        "trials": 6,
        "chunk": 4,
        "failure": {"final_error": 0.005},
    }
    return Design(**{**base, **kw})


def _same_file(a, b):
    ta, tb = pq.read_table(a), pq.read_table(b)
    assert ta.equals(tb, check_metadata=True)
    return ta


def test_rows_cover_every_point_and_trial_in_order(tmp_path):
    d = _design()
    res = sweep(d, out=tmp_path / "r.parquet", workers=2, progress=False)
    pts = d.points()
    assert len(pts) == 4
    n = len(pts) * d.trials
    np.testing.assert_array_equal(res.columns["point"], np.repeat(np.arange(4), d.trials))
    np.testing.assert_array_equal(res.columns["trial"], np.tile(np.arange(d.trials), 4))
    for p, point in enumerate(pts):
        sel = res.columns["point"] == p
        for name, value in point.items():
            assert set(res.columns[name][sel].tolist()) == {value}
    table, info = read_results(tmp_path / "r.parquet")
    assert table.num_rows == n
    assert info["design"] == d.to_dict()
    import mecanum_adrc

    assert info["version"] == mecanum_adrc.__version__
    assert not (tmp_path / "r.parquet.parts").exists()
    # a trial depends on (seed, trial) and its point only: the same as a one-point design
    one = sweep(
        Design(config=CFG, grid={"gains.wn": [6.0], "controller.observer": ["explicit"]}, trials=6),
        progress=False,
    )
    sel = res.columns["point"] == 3
    np.testing.assert_array_equal(one.columns["rmse_x"], res.columns["rmse_x"][sel])


def test_summary_per_point(tmp_path):
    d = _design()
    res = sweep(d, workers=1, progress=False)
    summary = res.summary()
    assert [e["params"] for e in summary] == d.points()
    for e in summary:
        sel = res.columns["point"] == e["point"]
        assert e["failures"] == int(res.columns["failed"][sel].sum())
        v = res.columns["rmse_x"][sel]
        assert e["metrics"]["rmse_x"]["mean"] == pytest.approx(v.mean())
        assert e["metrics"]["rmse_x"]["p50"] == pytest.approx(np.median(v))
    failed = np.abs(res.columns["final_error_x"]) > 0.005
    assert np.all(res.columns["failed"][failed])
    assert json.loads(res.summary_json())["points"][0]["params"] == d.points()[0]


def test_random_design_is_seeded():
    spec = {"gains.wn": {"low": 3.0, "high": 8.0}, "experiment.profile": ["cubic", "quintic"]}
    a = Design(config=CFG, random=spec, samples=5, trials=1, seed=3)
    b = Design(config=CFG, random=spec, samples=5, trials=1, seed=3)
    c = Design(config=CFG, random=spec, samples=5, trials=1, seed=4)
    assert a.points() == b.points() != c.points()
    assert all(3.0 <= p["gains.wn"] <= 8.0 for p in a.points())


def test_dask_local_cluster_writes_the_local_backends_file(tmp_path, client):
    d = _design()
    sweep(d, out=tmp_path / "local.parquet", workers=2, progress=False)
    sweep(d, out=tmp_path / "dask.parquet", backend="dask", client=client, progress=False)
    _same_file(tmp_path / "local.parquet", tmp_path / "dask.parquet")


def test_a_worker_killed_mid_run_changes_nothing(tmp_path, client):
    # 16 chunks of a wheeled-plant trial (~40 ms each): tasks are running when a worker dies
    cfg = dataclasses.replace(
        CFG, experiment=dataclasses.replace(CFG.experiment, plant="wheeled", sensors="ideal")
    )
    d = Design(config=cfg, grid={"gains.wn": [4.0, 6.0]}, trials=16, chunk=2)
    before = set(client.scheduler_info()["workers"])
    killed: list[str] = []

    def kill_one(done, total):
        if killed:
            return
        busy = [w for w, keys in client.processing().items() if keys]
        if busy:
            killed.append(busy[0])
            try:
                client.run(os._exit, 1, workers=[busy[0]])
            except Exception:  # the worker died before it could answer: the point
                pass

    sweep(d, out=tmp_path / "dask.parquet", backend="dask", client=client, progress=kill_one)
    assert killed and killed[0] in before
    client.wait_for_workers(2, timeout=30)
    assert killed[0] not in client.scheduler_info()["workers"]  # it died (the nanny restarted it)
    sweep(d, out=tmp_path / "local.parquet", workers=2, progress=False)
    _same_file(tmp_path / "local.parquet", tmp_path / "dask.parquet")


def test_a_stopped_run_resumes_from_its_parts(tmp_path):
    d = _design(chunk=2)  # 12 chunks
    out = tmp_path / "r.parquet"

    def stop(done, total):
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep(d, out=out, workers=1, progress=stop)
    parts = sorted((tmp_path / "r.parquet.parts").glob("chunk-*.parquet"))
    assert 3 <= len(parts) < 12 and not out.exists()
    res = sweep(d, out=out, workers=2, progress=False)
    assert res.skipped == len(parts)
    sweep(d, out=tmp_path / "fresh.parquet", workers=2, progress=False)
    _same_file(out, tmp_path / "fresh.parquet")
    # the parts of another design are refused
    other = tmp_path / "other.parquet"
    with pytest.raises(KeyboardInterrupt):
        sweep(d, out=other, workers=1, progress=stop)
    with pytest.raises(InvalidParameterError, match="another design"):
        sweep(_design(trials=3), out=other, workers=1, progress=False)


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"grid": {"gains.kk": [1.0]}}, "gains.kk"),
        ({"grid": {}}, "grid"),
        ({"grid": {"gains.wn": []}}, "grid.gains.wn"),
        ({"grid": {"randomization.mass": [0.1, 1.5]}}, "randomization.mass"),
        ({"grid": {"gains.k1_x": [-1.0]}}, "gains.k1_x"),
        ({"grid": {"experiment.profile": ["cubic", "sine"]}}, "experiment.profile"),
        ({"grid": {"controller.dt": [0.5]}}, "design point 0"),
        ({"random": {"gains.wn": {"low": 5.0, "high": 2.0}}, "samples": 2}, "random.gains.wn"),
        ({"trials": 0}, "trials"),
        ({"failure": {"rmsee": 1.0}}, "rmsee"),
    ],
)
def test_a_bad_design_is_one_line_naming_the_field(kw, field):
    if "random" in kw:
        kw = {"grid": None, **kw}
    with pytest.raises(MecanumAdrcError) as err:
        _design(**kw)
    msg = str(err.value)
    assert field in msg and "\n" not in msg


def test_a_missing_scheduler_fails_before_anything_runs(tmp_path):
    pytest.importorskip("distributed")
    out = tmp_path / "r.parquet"
    with pytest.raises(InvalidParameterError, match="scheduler") as err:
        sweep(_design(), out=out, backend="dask", scheduler="tcp://127.0.0.1:9", progress=False)
    assert "\n" not in str(err.value)
    assert not out.exists() and not (tmp_path / "r.parquet.parts").exists()


DESIGN_TOML = """
[sweep]
trials = 4
chunk = 2
seed = 1
profile = "quintic"

[experiment]
plant = "paper"
duration = 1.0
settle = 0.3

[grid]
"gains.zeta" = [0.8, 1.0]
"randomization.disturbance_x" = [0.0, 3.0]

[randomization]
noise = [0.0, 0.0, 0.0]
"""


def test_toml_design_and_cli(tmp_path, capsys, client):
    path = tmp_path / "design.toml"
    path.write_text(DESIGN_TOML)
    d = load_design(path)
    assert d.profile == "quintic" and len(d.points()) == 4
    assert d.config.experiment.plant == "paper"
    sweep(d, out=tmp_path / "api.parquet", progress=False)
    out, js = tmp_path / "cli.parquet", tmp_path / "s.json"
    assert main(["sweep", str(path), "--out", str(out), "--json", str(js)]) == 0
    _same_file(out, tmp_path / "api.parquet")
    assert json.loads(js.read_text())["design"] == d.to_dict()
    # --scheduler: the running LocalCluster of two worker processes, the same file
    cluster_out = tmp_path / "cluster.parquet"
    address = client.scheduler.address
    assert main(["sweep", str(path), "--out", str(cluster_out), "--scheduler", address]) == 0
    _same_file(cluster_out, tmp_path / "api.parquet")
    bad = tmp_path / "bad.toml"
    bad.write_text(DESIGN_TOML.replace("gains.zeta", "gains.zetta"))
    capsys.readouterr()
    assert main(["sweep", str(bad), "--out", str(tmp_path / "bad.parquet")]) == 2
    err = capsys.readouterr().err
    assert "gains.zetta" in err and err.count("\n") == 1
    assert not (tmp_path / "bad.parquet.parts").exists()


def test_design_from_dict_refuses_unknown_sections():
    with pytest.raises(InvalidParameterError, match="grids"):
        design_from_dict({"grids": {}})
