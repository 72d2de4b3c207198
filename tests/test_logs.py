"""Run logs: Parquet, CSV and MCAP files read back equal the in-memory arrays exactly."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mecanum_adrc import Controller, InvalidParameterError, PaperPlant, WheeledPlant, logs, simulate
from mecanum_adrc.profiles import cubic, grid


def _run(plant):
    ref = grid(cubic([0, 0, 0], [-0.2, 0.2, 0.1], duration=0.3), 1e-3, t_end=0.4)
    res = simulate(Controller(), plant, ref.position, ref.velocity, ref.acceleration)
    return res


@pytest.fixture(scope="module", params=["paper", "wheeled"])
def result(request):
    return _run(PaperPlant() if request.param == "paper" else WheeledPlant())


def _expected(result):
    out = {}
    for name, arr in result.to_dict().items():
        arr = np.asarray(arr)
        if arr.ndim == 1:
            out[name] = arr
            continue
        sfx = ("x", "y", "theta") if arr.shape[1] == 3 else logs._suffixes(arr.shape[1])
        for i, s in enumerate(sfx):
            out[f"{name}_{s}"] = arr[:, i]
    return out


def test_columns_cover_every_signal(result):
    cols = logs.columns(result)
    assert list(cols)[0] == "time"
    assert cols.keys() == _expected(result).keys()
    for name in ("pose_theta", "tau_x", "gamma_hat_y", "measured_x", "pos_ref_y"):
        assert name in cols
    if result.wheel_voltage is not None:
        assert "wheel_voltage_front_left" in cols and "wheel_slip_rear_right" in cols


def test_parquet_round_trip(result, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    path = result.to_parquet(tmp_path / "run.parquet")
    table = pq.read_table(path)
    exp = _expected(result)
    assert table.column_names == list(exp)
    for k, v in exp.items():
        np.testing.assert_array_equal(table.column(k).to_numpy(), v, strict=True)
    import mecanum_adrc

    assert table.schema.metadata[b"mecanum_adrc.version"].decode() == mecanum_adrc.__version__


def test_csv_round_trip(result, tmp_path):
    back = logs.read_csv(result.to_csv(tmp_path / "run.csv"))
    exp = _expected(result)
    assert list(back) == list(exp)
    for k, v in exp.items():
        np.testing.assert_array_equal(back[k], v)


def test_mcap_round_trip(result, tmp_path):
    pytest.importorskip("mcap")
    from mcap.reader import make_reader

    path = result.to_mcap(tmp_path / "run.mcap")
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    schemas = {s.encoding for s in summary.schemas.values()}
    assert schemas == {"jsonschema"}
    back = logs.read_mcap(path)
    t = result.time
    ns = np.round(t * 1e9).astype(np.int64)
    for name, arr in result.to_dict().items():
        if name == "time":
            continue
        ch = back[f"/{name}"]
        np.testing.assert_array_equal(ch["log_time"], ns)
        np.testing.assert_array_equal(ch["time"], t)
        arr = np.asarray(arr)
        if arr.ndim == 1:
            np.testing.assert_array_equal(ch["value"], arr)
        else:
            sfx = logs._suffixes(arr.shape[1])
            for i, s in enumerate(sfx):
                np.testing.assert_array_equal(ch[s], arr[:, i])


def test_write_chooses_the_format_by_extension(result, tmp_path):
    back = logs.read_csv(logs.write(result, tmp_path / "a.CSV"))
    np.testing.assert_array_equal(back["time"], result.time)
    with pytest.raises(InvalidParameterError, match="unknown log format"):
        logs.write(result, tmp_path / "a.txt")
    with pytest.raises(TypeError, match="result"):
        logs.write(object(), tmp_path / "a.csv")


def test_a_dropout_nan_survives_every_format(tmp_path):
    res = _run(PaperPlant())
    measured = res.measured.copy()
    measured[5] = np.nan
    res = dataclasses.replace(res, measured=measured)
    np.testing.assert_array_equal(
        logs.read_csv(res.to_csv(tmp_path / "a.csv"))["measured_x"], measured[:, 0]
    )
    if pytest.importorskip("mcap"):
        back = logs.read_mcap(res.to_mcap(tmp_path / "a.mcap"))["/measured"]
        np.testing.assert_array_equal(back["y"], measured[:, 1])


# simulate(log=...) and compare --log: the files read back equal the in-memory runs ---------


@pytest.mark.parametrize("suffix", [".parquet", ".csv", ".mcap"])
def test_simulate_writes_the_log_it_returns(tmp_path, suffix):
    if suffix != ".csv":
        pytest.importorskip("pyarrow.parquet" if suffix == ".parquet" else "mcap")
    ref = grid(cubic([0, 0, 0], [-0.2, 0.2, 0.1], duration=0.3), 1e-3, t_end=0.4)
    path = tmp_path / f"run{suffix}"
    res = simulate(
        Controller(), WheeledPlant(), ref.position, ref.velocity, ref.acceleration, log=path
    )
    if suffix == ".parquet":
        table = pytest.importorskip("pyarrow.parquet").read_table(path)
        back = {k: table.column(k).to_numpy() for k in table.column_names}
    elif suffix == ".csv":
        back = logs.read_csv(path)
    else:
        back = {"time": logs.read_mcap(path)["/pose"]["time"]}
        back |= {f"pose_{a}": logs.read_mcap(path)["/pose"][a] for a in ("x", "y", "theta")}
    exp = _expected(res)
    for k, v in back.items():
        np.testing.assert_array_equal(v, exp[k], err_msg=k)
    assert len(back) == (len(exp) if suffix != ".mcap" else 4)


def test_simulate_refuses_a_bad_log_before_the_run(tmp_path, monkeypatch):
    from mecanum_adrc import simulation

    def never(*args, **kwargs):
        raise AssertionError("the run started")

    monkeypatch.setattr(simulation, "_run", never)
    z = np.zeros((10, 3))
    with pytest.raises(InvalidParameterError, match=r"^log: unknown log format '\.txt'"):
        simulate(Controller(), PaperPlant(), z, log=tmp_path / "a.txt")
    monkeypatch.setitem(__import__("sys").modules, "mcap.writer", None)
    with pytest.raises(InvalidParameterError, match=r"log: mcap logs need mcap.*\[logs\]"):
        simulate(Controller(), PaperPlant(), z, log=tmp_path / "a.mcap")
    assert not list(tmp_path.iterdir())


def test_compare_log_writes_every_profile_and_controller(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    pytest.importorskip("mcap")
    from mecanum_adrc.cli import main
    from mecanum_adrc.config import default_config
    from mecanum_adrc.experiments import run_controllers

    argv = ["compare", "--quiet", "--plant", "paper", "--profiles", "step,cubic"]
    argv += ["--duration", "0.5", "--settle", "0.2"]
    argv += ["--controller", "adrc,pid", "--log", str(tmp_path / "logs")]
    assert main([*argv, "--log-format", "mcap,parquet,csv"]) == 0
    cfg = default_config()
    exp = dataclasses.replace(
        cfg.experiment, plant="paper", profiles=("step", "cubic"), duration=0.5, settle=0.2
    )
    cfg = dataclasses.replace(cfg, experiment=exp)
    runs = run_controllers(cfg, ("adrc", "pid"))
    files = sorted(
        p.relative_to(tmp_path / "logs").as_posix() for p in (tmp_path / "logs").rglob("*.*")
    )
    assert files == sorted(
        f"{c}/{k}.{e}"
        for c in ("adrc", "pid")
        for k in ("step", "cubic")
        for e in ("mcap", "parquet", "csv")
    )
    for c, result in runs.items():
        for kind, run in result.runs.items():
            exp = _expected(run.result)
            table = pq.read_table(tmp_path / "logs" / c / f"{kind}.parquet")
            assert table.column_names == list(exp)
            for k, v in exp.items():
                np.testing.assert_array_equal(table.column(k).to_numpy(), v, strict=True)
            csv = logs.read_csv(tmp_path / "logs" / c / f"{kind}.csv")
            for k, v in exp.items():
                np.testing.assert_array_equal(csv[k], v)
            tau = logs.read_mcap(tmp_path / "logs" / c / f"{kind}.mcap")["/tau"]
            np.testing.assert_array_equal(tau["x"], run.result.tau[:, 0])
            np.testing.assert_array_equal(tau["log_time"], np.round(run.result.time * 1e9))


def test_compare_log_of_one_controller_is_flat_and_parquet_by_default(tmp_path):
    pytest.importorskip("pyarrow.parquet")
    from mecanum_adrc.cli import main

    argv = ["compare", "--quiet", "--plant", "paper", "--profiles", "cubic"]
    argv += ["--duration", "0.3", "--settle", "0.1", "--log", str(tmp_path)]
    assert main(argv) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["cubic.parquet"]


@pytest.mark.parametrize(
    ("fmt", "module", "needle"),
    [("parquet", "pyarrow.parquet", "pyarrow"), ("mcap", "mcap.writer", "mcap")],
)
def test_compare_log_without_its_package_exits_2_before_any_run(
    tmp_path, monkeypatch, capsys, fmt, module, needle
):
    from mecanum_adrc import cli

    def never(*args, **kwargs):
        raise AssertionError("the comparison started")

    monkeypatch.setattr(cli, "run_controllers", never)
    monkeypatch.setitem(__import__("sys").modules, module, None)
    argv = ["compare", "--log", str(tmp_path / "logs"), "--log-format", f"csv,{fmt}"]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert f"--log: {fmt} logs need {needle}" in err[0] and "mecanum-adrc[logs]" in err[0]
    assert not (tmp_path / "logs").exists()
    assert cli.main(["compare", "--log", str(tmp_path), "--log-format", "hdf5"]) == 2
    assert "--log-format" in capsys.readouterr().err
