"""The library's default gains (docs/tuning.md section 8), the paper's gains beside them, and
where each is used: ``Gains()`` / ``Controller()`` take the defaults, the embedded experiment
configuration the paper's, ``[gains] preset`` chooses, ``compare`` shows both."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import reference

import mecanum_adrc as ma
from mecanum_adrc import InvalidParameterError
from mecanum_adrc.config import default_config, dump_config, from_dict, load_config
from mecanum_adrc.experiments import default_gains_json, run_comparison, run_default_gains

ROOT = Path(__file__).resolve().parent.parent
KEYS = ("c1", "c2", "c3", "cutoff", "k1", "k2")


def _values(g: ma.Gains) -> dict[str, tuple[float, ...]]:
    return {k: tuple(float(x) for x in getattr(g, k)) for k in KEYS}


def test_the_defaults_are_the_documented_bandwidth_set():
    """wn = 20 rad/s at zeta = 1 gives K1 = wn^2 and K2 = 2 zeta wn; cut-offs 200 rad/s; the
    paper's C1 and C2; C3 = 5 on every axis."""
    wn, zeta = 20.0, 1.0
    g = ma.Gains()
    np.testing.assert_array_equal(g.k1, wn**2)
    np.testing.assert_array_equal(g.k2, 2 * zeta * wn)
    np.testing.assert_array_equal(g.cutoff, 200.0)
    np.testing.assert_array_equal(g.c3, 5.0)
    np.testing.assert_array_equal(g.c1, ma.Gains.paper().c1)
    np.testing.assert_array_equal(g.c2, ma.Gains.paper().c2)
    assert _values(g) == {k: tuple(v) for k, v in reference.DEFAULT_GAINS.items()}


def test_the_papers_gains():
    p = ma.Gains.paper()
    assert _values(p) == {k: tuple(v) for k, v in reference.PAPER_GAINS.items()}
    # from_bandwidth keeps the paper's observer and cut-offs: wn = 5, zeta = 1 is the paper.
    assert ma.Gains.from_bandwidth(5.0, 1.0) == p
    assert p != ma.Gains()


def test_controller_and_partial_gains_start_from_the_defaults():
    assert ma.Controller().gains == ma.Gains()
    g = ma.Gains(k1=100.0)
    np.testing.assert_array_equal(g.k1, 100.0)
    for k in ("c1", "c2", "c3", "cutoff", "k2"):
        np.testing.assert_array_equal(getattr(g, k), getattr(ma.Gains(), k))


def test_the_defaults_are_accepted_below_the_nyquist_limit_of_the_longest_interval():
    """The default fault policy accepts intervals up to 2 dt, so the 200 rad/s cut-offs need
    2 dt < pi / 200: accepted just below dt = pi / 400, refused just above with a message that
    says what to do."""
    limit = math.pi / (2 * 200.0)
    for dt in (1e-4, 1e-3, 5e-3, 0.999 * limit):
        for observer in ("implicit", "explicit"):
            ma.Controller(dt=dt, observer=observer)
    with pytest.raises(InvalidParameterError, match=r"Nyquist.*Gains\.tune"):
        ma.Controller(dt=1.001 * limit)
    ma.Controller(gains=ma.Gains.tune(ma.Robot(), 1.001 * limit), dt=1.001 * limit)


def test_the_embedded_configuration_keeps_the_papers_gains(tmp_path: Path):
    cfg = default_config()
    assert cfg.gains == ma.Gains.paper()
    path = tmp_path / "c.toml"
    path.write_text(dump_config(cfg))
    assert load_config(path).gains == ma.Gains.paper()  # the dump round-trips


def test_gains_preset():
    assert from_dict({}).gains == ma.Gains.paper()
    assert from_dict({"gains": {"preset": "paper"}}).gains == ma.Gains.paper()
    assert from_dict({"gains": {"preset": "default"}}).gains == ma.Gains()
    # Keys given replace the preset's, the others keep the preset's.
    g = from_dict({"gains": {"preset": "default", "k1": 100.0}}).gains
    assert g == ma.Gains(k1=100.0)
    g = from_dict({"gains": {"k1": 100.0}}).gains
    assert g == ma.Gains(**{**{k: getattr(ma.Gains.paper(), k) for k in KEYS}, "k1": 100.0})
    with pytest.raises(InvalidParameterError, match="preset"):
        from_dict({"gains": {"preset": "fast"}})


def test_the_candidate_file_is_the_default():
    assert load_config(ROOT / "examples" / "tuned.toml").gains == ma.Gains()


@pytest.fixture(scope="module")
def short_config():
    cfg = default_config()
    exp = dataclasses.replace(
        cfg.experiment, plant="paper", profiles=("step", "cubic"), duration=2.0, settle=1.0
    )
    return dataclasses.replace(cfg, experiment=exp)


def test_run_default_gains_is_the_comparison_at_gains(short_config):
    """The same runs as run_comparison with Gains() put in the configuration."""
    got = run_default_gains(short_config)
    assert got is not None and got.config.gains == ma.Gains()
    want = run_comparison(dataclasses.replace(short_config, gains=ma.Gains()))
    for kind in ("step", "cubic"):
        np.testing.assert_array_equal(got.runs[kind].result.pose, want.runs[kind].result.pose)
    doc = default_gains_json(got)
    assert doc["gains"]["k1"] == [400.0, 400.0, 400.0]
    assert list(doc["profiles"]) == ["step", "cubic"]
    # Nothing to add when the configuration's gains are the defaults already.
    assert run_default_gains(dataclasses.replace(short_config, gains=ma.Gains())) is None


def test_the_faster_defaults_track_the_s_curve_better_on_the_paper_plant(short_config):
    """Exact model, exact pose: the tracking error of a smooth move is the law's lag, which
    falls with wn (20 against 5 rad/s)."""
    paper = run_comparison(short_config).runs["cubic"].metrics["rmse"]
    fast = run_default_gains(short_config)
    assert fast is not None
    assert np.all(fast.runs["cubic"].metrics["rmse"][:2] < paper[:2])


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    proc = subprocess.run(
        [sys.executable, "-m", "mecanum_adrc", *args],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    return proc


SHORT = ("--plant", "paper", "--profiles", "step,cubic", "--duration", "2", "--settle", "1")


def test_compare_shows_both_gain_sets(tmp_path: Path):
    js = tmp_path / "c.json"
    proc = _cli("compare", *SHORT, "--json", str(js))
    assert "at the library's default gains Gains() (K1 = 400" in proc.stdout
    data = json.loads(js.read_text())
    assert data["config"]["gains"]["k1"] == [25.0, 25.0, 25.0]
    assert data["default_gains"]["gains"]["k1"] == [400.0, 400.0, 400.0]
    assert list(data["default_gains"]["profiles"]) == ["step", "cubic"]
    assert set(data["default_gains"]["profiles"]["cubic"]) == set(data["profiles"]["cubic"])


def test_compare_without_the_default_gains_and_at_the_defaults(tmp_path: Path):
    js = tmp_path / "c.json"
    proc = _cli("compare", *SHORT, "--no-default-gains", "--json", str(js))
    assert "default gains" not in proc.stdout and "default_gains" not in json.loads(js.read_text())
    cfg = tmp_path / "d.toml"
    cfg.write_text('[gains]\npreset = "default"\n')
    _cli("compare", *SHORT, "--config", str(cfg), "--quiet", "--json", str(js))
    data = json.loads(js.read_text())
    assert "default_gains" not in data and data["config"]["gains"]["k1"] == [400.0] * 3
