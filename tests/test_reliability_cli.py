"""Reliability of the command line and its files (issue 11, items 7-9; issue 15, items 2 and 6).

Every test runs the command as a user does, in a subprocess: Ctrl-C, atomic and strict output,
the progress bar on a terminal and in a log, and the install without matplotlib.
"""

from __future__ import annotations

import importlib.util
import json
import os
import pty
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from paths import PACKAGE_ROOT

from mecanum_adrc import _io

ROOT = Path(__file__).resolve().parents[1]
ENV = {
    **os.environ,
    "PYTHONPATH": PACKAGE_ROOT,
    "MPLBACKEND": "Agg",
    "OPENBLAS_NUM_THREADS": "1",
}
#: A short move of one profile: a quick run for the tests that do not need a long one.
FAST = '[experiment]\nduration = 1.0\nsettle = 0.2\nprofiles = ["cubic"]\n'
NO_MPL = "import sys; sys.modules['matplotlib'] = None; "


def _cli(*args: str, prelude: str = "") -> list[str]:
    code = prelude + "from mecanum_adrc.cli import main; raise SystemExit(main(sys.argv[1:]))"
    return [sys.executable, "-c", "import sys; " + code, *args]


def run(*args: str, prelude: str = "", timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(
        _cli(*args, prelude=prelude), capture_output=True, text=True, timeout=timeout, env=ENV
    )


@pytest.fixture
def fast(tmp_path: Path) -> Path:
    path = tmp_path / "fast.toml"
    path.write_text(FAST)
    return path


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def _one_error_line(stderr: str) -> str:
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert len(lines) == 1, stderr
    assert "Traceback" not in stderr
    return lines[0]


# --------------------------------------------------------------------------------------------
# 7. Ctrl-C
# --------------------------------------------------------------------------------------------


def _interrupt(args: list[str], started: str, stream: str) -> tuple[int, float, str]:
    """Start the command, wait until it prints ``started`` on ``stream`` (its work is under
    way), send SIGINT; returns (exit status, seconds from SIGINT to exit, stderr)."""
    proc = subprocess.Popen(
        _cli(*args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=ENV, text=False
    )
    try:
        watched = proc.stdout if stream == "stdout" else proc.stderr
        assert watched is not None
        seen = b""
        deadline = time.monotonic() + 120
        while started.encode() not in seen:
            assert time.monotonic() < deadline, seen
            ready, _, _ = select.select([watched], [], [], 1.0)
            if ready:
                chunk = os.read(watched.fileno(), 4096)
                assert chunk, f"exited early: {seen!r} {proc.wait()}"
                seen += chunk
        time.sleep(0.3)  # well inside the run
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        elapsed = time.monotonic() - t0
        return proc.returncode, elapsed, err.decode()
    finally:
        _kill(proc)


def _kill(proc: subprocess.Popen) -> None:
    """A run that did not stop is killed, so that a failing test leaves no process behind
    (one left running for half an hour slows every later test)."""
    if proc.poll() is None:
        proc.kill()
        proc.wait()


def test_ctrl_c_stops_montecarlo_within_a_second(tmp_path: Path):
    js = tmp_path / "mc.json"
    args = ["montecarlo", "--trials", "100000", "--profiles", "cubic", "--progress"]
    code, elapsed, err = _interrupt([*args, "--json", str(js)], "0/100000", "stderr")
    assert code == 130
    assert elapsed < 1.0
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
    assert err.strip().splitlines()[-1] == "mecanum-adrc: interrupted"
    assert not js.exists() and _leftovers(tmp_path) == []


def test_ctrl_c_stops_quiet_montecarlo_and_keeps_an_old_file(tmp_path: Path):
    js = tmp_path / "mc.json"
    js.write_text('{"old": true}\n')
    # --quiet: nothing is printed, so wait for the worker to be deep in the run instead
    proc = subprocess.Popen(
        _cli("montecarlo", "--quiet", "--trials", "100000", "--json", str(js)),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=ENV,
    )
    try:
        time.sleep(4.0)
        assert proc.poll() is None
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        elapsed = time.monotonic() - t0
    finally:
        _kill(proc)
    assert proc.returncode == 130 and elapsed < 1.0
    assert _one_error_line(err.decode()) == "mecanum-adrc: interrupted"
    assert js.read_text() == '{"old": true}\n' and _leftovers(tmp_path) == []


def test_ctrl_c_stops_compare_within_a_second(tmp_path: Path):
    js = tmp_path / "c.json"
    # A run far longer than the test waits: 100 s on the MuJoCo plant (about half a millisecond
    # per period) where it is installed (CI); else the wheeled plant's 200 s moves, five
    # profiles (a few seconds on an idle machine since the plant became fast)
    if importlib.util.find_spec("mujoco") is not None:
        args = ["compare", "--plant", "mujoco", "--profiles", "cubic", "--duration", "100"]
    else:
        args = ["compare", "--duration", "200"]
    args += ["--json", str(js)]
    code, elapsed, err = _interrupt(args, "mecanum-adrc", "stdout")
    assert code == 130
    assert elapsed < 1.0
    assert _one_error_line(err) == "mecanum-adrc: interrupted"
    assert not js.exists() and _leftovers(tmp_path) == []


# --------------------------------------------------------------------------------------------
# 8. Atomic output
# --------------------------------------------------------------------------------------------


class _Late:
    """Serializable until the end: json fails on the last item, after much has been written."""


def test_failed_write_keeps_the_old_file_and_no_temporary(tmp_path: Path):
    path = tmp_path / "out.json"
    path.write_text("old good file\n")
    doc = {"a": list(range(10_000)), "z": _Late()}

    def write(f) -> None:
        f.write(b"{")  # something is written before the failure
        f.write(json.dumps(doc).encode())

    with pytest.raises(TypeError):
        _io.atomic_write(path, write)
    assert path.read_text() == "old good file\n"
    assert _leftovers(tmp_path) == []
    with pytest.raises(TypeError):
        _io.atomic_write_text(path, _io.strict_dumps(doc))
    assert path.read_text() == "old good file\n"


def test_failed_write_in_a_read_only_folder_keeps_the_old_file(tmp_path: Path):
    if os.geteuid() == 0:
        pytest.skip("root writes into read-only folders")
    folder = tmp_path / "ro"
    folder.mkdir()
    path = folder / "out.json"
    path.write_text("old\n")
    folder.chmod(0o555)
    try:
        with pytest.raises(PermissionError):
            _io.atomic_write_text(path, "new\n")
        assert path.read_text() == "old\n"
        assert _leftovers(folder) == []
    finally:
        folder.chmod(0o755)


def test_a_good_write_replaces_the_file_with_the_usual_mode(tmp_path: Path):
    path = tmp_path / "sub" / "out.txt"
    _io.atomic_write_text(path, "one\n")
    _io.atomic_write_text(path, "two\n")
    assert path.read_text() == "two\n"
    mask = os.umask(0)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask
    assert _leftovers(path.parent) == []


def test_a_failing_figure_keeps_the_old_file(tmp_path: Path):
    from matplotlib.figure import Figure

    from mecanum_adrc.plotting import save_figure

    path = tmp_path / "fig.png"
    path.write_bytes(b"old figure")
    fig = Figure()
    fig.subplots().set_title(r"$\frac{$")  # bad mathtext: fails when drawn
    with pytest.raises(ValueError):
        save_figure(fig, path)
    assert path.read_bytes() == b"old figure" and _leftovers(tmp_path) == []


def test_cli_json_goes_through_a_temporary_file(tmp_path: Path, fast: Path):
    js = tmp_path / "c.json"
    js.write_text("old\n")
    # a directory where the JSON should go: the write fails, nothing is left behind
    bad = tmp_path / "dir.json"
    bad.mkdir()
    proc = run("compare", "--quiet", "--config", str(fast), "--json", str(bad))
    assert proc.returncode == 2
    _one_error_line(proc.stderr)
    assert _leftovers(tmp_path) == []
    proc = run("compare", "--quiet", "--config", str(fast), "--json", str(js))
    assert proc.returncode == 0, proc.stderr
    assert json.loads(js.read_text())["schema"] == "mecanum-adrc/compare/1"


# --------------------------------------------------------------------------------------------
# 9. Strict JSON
# --------------------------------------------------------------------------------------------


def _refuse(name: str):
    raise AssertionError(f"non-standard JSON constant {name}")


def test_montecarlo_json_is_strict_with_non_finite_metrics(tmp_path: Path, fast: Path):
    js = tmp_path / "mc.json"
    # The reproducer (noise 1e308) is now refused before any work (the core's bound
    # of physical parameters, 1e12): one line naming the parameter, exit 2, no file.
    args = ["montecarlo", "--quiet", "--config", str(fast), "--plant", "paper"]
    refused = run(*args, "--noise", "1e308", "1e308", "1e308", "--trials", "3", "--json", str(js))
    assert refused.returncode == 2 and "noise" in refused.stderr
    assert len(refused.stderr.strip().splitlines()) == 1 and not js.exists()
    # The largest accepted noise: every measurement is beyond the signal bound (a sensor fault,
    # held), whatever that does to the metrics the JSON stays strict.
    big = "1e12"
    proc = run(*args, "--noise", big, big, big, "--trials", "3", "--json", str(js))
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(js.read_text(), parse_constant=_refuse)
    # each statistic is a number or null; the config's infinite shaping limits (shaping off)
    # are null
    stats = doc["summary"]["cubic"]
    assert all(
        v is None or isinstance(v, float)
        for col in stats.values()
        if isinstance(col, dict)
        for v in col.values()
    )
    assert doc["config"]["experiment"]["shaping_rate"] is None
    assert doc["randomization"]["noise"] == [1e12, 1e12, 1e12]


def test_strict_dumps_writes_null_for_every_non_finite_kind():
    data = {
        "f": float("nan"),
        "i": [float("inf"), -float("inf")],
        "np": np.float64("nan"),
        "arr": np.array([1.0, np.inf]),
        "t": (np.nan, 2),
    }
    out = json.loads(_io.strict_dumps(data), parse_constant=_refuse)
    assert out == {"f": None, "i": [None, None], "np": None, "arr": [1.0, None], "t": [None, 2]}


# --------------------------------------------------------------------------------------------
# 10. Errors outside the hierarchy, as the CLI shows them
# --------------------------------------------------------------------------------------------


def test_compare_refuses_a_run_too_big_for_memory_up_front():
    t0 = time.monotonic()
    proc = run("compare", "--dt", "1e-7", "--duration", "100000")
    assert proc.returncode == 2
    line = _one_error_line(proc.stderr)
    assert "dt" in line and "GiB" in line and "MAX_RUN_BYTES" in line
    assert time.monotonic() - t0 < 30  # refused, not attempted


def test_deeply_nested_toml_is_one_line_and_exit_2(tmp_path: Path):
    path = tmp_path / "deep.toml"
    path.write_text("[experiment]\nstart = " + "[" * 3000 + "]" * 3000 + "\n")
    proc = run("compare", "--config", str(path))
    assert proc.returncode == 2
    line = _one_error_line(proc.stderr)
    assert "TOML" in line and "deep" in line


# --------------------------------------------------------------------------------------------
# Issue 15, 2: without matplotlib
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args",
    [("compare", "--out", "{tmp}/figs"), ("montecarlo", "--plot", "{tmp}/figs/mc.png")],
)
def test_without_matplotlib_plots_stop_before_any_work(tmp_path: Path, args):
    argv = [a.format(tmp=tmp_path) for a in args]
    t0 = time.monotonic()
    proc = run(*argv, prelude=NO_MPL, timeout=60)
    assert proc.returncode == 2
    line = _one_error_line(proc.stderr)
    assert "pip install 'mecanum-adrc[plot]'" in line and "matplotlib" in line
    assert not (tmp_path / "figs").exists()
    assert proc.stdout == ""  # nothing ran: no header, no tables
    assert time.monotonic() - t0 < 30


def test_without_matplotlib_everything_else_works(tmp_path: Path, fast: Path):
    js = tmp_path / "c.json"
    proc = run("compare", "--config", str(fast), "--json", str(js), prelude=NO_MPL)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(js.read_text())["profiles"]["cubic"]["duration"] == 1.0
    probe = subprocess.run(
        [
            sys.executable,
            "-c",
            NO_MPL + "import mecanum_adrc, mecanum_adrc.plotting, mecanum_adrc.cli; print('ok')",
        ],
        capture_output=True,
        text=True,
        env=ENV,
        timeout=60,
    )
    assert probe.stdout.strip() == "ok", probe.stderr


# --------------------------------------------------------------------------------------------
# Issue 15, 6: the progress bar
# --------------------------------------------------------------------------------------------


def _mc_args(fast: Path) -> list[str]:
    return ["montecarlo", "--config", str(fast), "--plant", "paper", "--trials", "60"]


def test_progress_bar_on_a_terminal(fast: Path):
    leader, follower = pty.openpty()
    proc = subprocess.Popen(_cli(*_mc_args(fast)), stdout=subprocess.PIPE, stderr=follower, env=ENV)
    os.close(follower)
    seen = b""
    while True:
        ready, _, _ = select.select([leader], [], [], 120)
        assert ready, seen
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # the terminal closed: the process ended
            break
        if not chunk:
            break
        seen += chunk
    proc.communicate(timeout=60)
    os.close(leader)
    assert proc.returncode == 0
    assert b"\r" in seen and b"[" in seen and b"60/60" in seen


def test_no_progress_frames_in_a_redirected_log(fast: Path):
    proc = run(*_mc_args(fast))
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""  # not a terminal: no bar at all
    forced = run(*_mc_args(fast), "--progress")
    assert forced.returncode == 0, forced.stderr
    assert "\r" not in forced.stderr
    lines = forced.stderr.splitlines()
    assert lines[0] == "cubic: 0/60 trials" and lines[-1] == "cubic: 60/60 trials"
    quiet = run(*_mc_args(fast), "--progress", "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == "" and quiet.stdout == ""
