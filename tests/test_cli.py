"""The console command, run as a user runs it (in a subprocess)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from mecanum_adrc.config import default_config, dump_config, from_dict, load_config

PNG = b"\x89PNG\r\n\x1a\n"


def run(*args, check=True):
    proc = subprocess.run(
        [sys.executable, "-m", "mecanum_adrc", *args],
        capture_output=True,
        text=True,
        timeout=120,
        env={**__import__("os").environ, "MPLBACKEND": "Agg"},
    )
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_compare_prints_tables_writes_figures_and_json(tmp_path: Path):
    out = tmp_path / "figs"
    js = tmp_path / "n" / "compare.json"
    proc = run("compare", "--out", str(out), "--json", str(js))
    text = proc.stdout
    assert "Table 2. Overshoot Mp (%)" in text and "Table 3. RMSE" in text
    assert "[11.07]" in text  # the paper's hardware value is printed beside ours
    for kind in ("step", "trapezoid", "cubic", "quintic", "jerk_limited"):
        assert (out / f"response_{kind}.png").read_bytes()[:8] == PNG
    assert (out / "error_history_cubic.png").read_bytes()[:8] == PNG
    assert (out / "overview.png").read_bytes()[:8] == PNG
    data = json.loads(js.read_text())
    assert data["schema"] == "mecanum-adrc/compare/1"
    assert data["config"]["experiment"]["goal"] == [-0.5, 0.5, 0.0]


def test_options_reach_the_run(tmp_path: Path):
    js = tmp_path / "c.json"
    run(
        "compare",
        "--quiet",
        "--profiles",
        "step,cubic",
        "--goal",
        "-0.2",
        "0.3",
        "0",
        "--duration",
        "2",
        "--settle",
        "1",
        "--dt",
        "5e-4",
        "--observer",
        "explicit",
        "--no-rejection",
        "--json",
        str(js),
    )
    data = json.loads(js.read_text())
    assert list(data["profiles"]) == ["step", "cubic"]
    c = data["config"]
    assert c["experiment"]["goal"] == [-0.2, 0.3, 0.0]
    assert c["controller"] == {"dt": 5e-4, "observer": "explicit", "rejection": False}
    assert data["profiles"]["cubic"]["duration"] == 2.0


def test_config_dump_round_trips(tmp_path: Path):
    proc = run("config", "--dump")
    assert proc.stdout == dump_config()
    path = tmp_path / "cfg.toml"
    run("config", "--dump", str(path))
    assert load_config(path).to_dict() == default_config().to_dict()


def test_config_file_changes_the_robot(tmp_path: Path):
    path = tmp_path / "heavy.toml"
    path.write_text('[robot]\nmass = 9.4\n[experiment]\nprofiles = ["cubic"]\n')
    js = tmp_path / "c.json"
    run("compare", "--quiet", "--config", str(path), "--json", str(js))
    data = json.loads(js.read_text())
    assert data["config"]["robot"]["mass"] == 9.4
    assert list(data["profiles"]) == ["cubic"]


@pytest.mark.parametrize(
    ("content", "needle"),
    [
        ("[robot]\nmass = -1\n", "mass"),
        ("[robot]\nmas = 1\n", "unknown keys"),
        ("[gains]\ncutoff = [17.5, 25, 20000]\n", "cutoff"),
        ("[experiment]\nplant = 'moon'\n", "plant"),
        ("[robot\n", "TOML"),
    ],
)
def test_bad_config_exits_2_with_a_message(tmp_path: Path, content, needle):
    path = tmp_path / "bad.toml"
    path.write_text(content)
    proc = run("compare", "--config", str(path), check=False)
    assert proc.returncode == 2
    assert needle in proc.stderr


def test_from_dict_keeps_defaults_for_missing_keys():
    cfg = from_dict({"gains": {"k1": 16.0}})
    assert list(cfg.gains.k1) == [16.0, 16.0, 16.0]
    assert cfg.robot == default_config().robot
