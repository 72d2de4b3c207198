"""Run logs: Parquet, CSV and MCAP files read back equal the in-memory arrays exactly."""

from __future__ import annotations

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
    import dataclasses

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
