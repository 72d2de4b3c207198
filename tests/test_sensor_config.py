"""``[sensors]``: the sensor set's parameters in the configuration (and on the command line),
reaching the plants of compare, montecarlo and the sweeps."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mecanum_adrc as ma
from mecanum_adrc import InvalidParameterError
from mecanum_adrc._build import make_plant
from mecanum_adrc.config import (
    SENSOR_KEYS,
    SensorConfig,
    default_config,
    dump_config,
    from_dict,
    load_config,
    make_sensors,
)
from mecanum_adrc.montecarlo import Randomization, monte_carlo

GIVEN = {
    "tracker_noise": 5e-5,
    "imu_noise": 2e-4,
    "imu_bias": 0.0,
    "encoder_counts": 4096,
    "speed_window": 4,
    "delay": 2,
}


def _fields(s: ma.Sensors) -> dict[str, object]:
    return {k: getattr(s, k) for k in ("source", *SENSOR_KEYS)}


@pytest.mark.parametrize("preset", ["odometry_imu", "tracker", "odometry"])
def test_no_parameters_is_the_preset(preset):
    assert make_sensors(preset) == ma.Sensors(source=preset)
    assert make_sensors(preset, SensorConfig()) == ma.Sensors(source=preset)


def test_ideal_preset_keeps_its_own_parameters_where_none_is_given():
    s = make_sensors("ideal", SensorConfig(tracker_noise=1e-4))
    want = _fields(ma.Sensors.ideal())
    want["tracker_noise"] = 1e-4
    assert _fields(s) == want


@pytest.mark.parametrize("key", SENSOR_KEYS)
def test_each_parameter_replaces_the_presets(key):
    s = make_sensors("tracker", SensorConfig(**{key: GIVEN[key]}))
    want = _fields(ma.Sensors(source="tracker"))
    want[key] = GIVEN[key]
    assert _fields(s) == want


def test_the_section_round_trips_and_reaches_the_plant(tmp_path: Path):
    cfg = from_dict({"experiment": {"sensors": "tracker"}, "sensors": GIVEN})
    assert cfg.sensors == SensorConfig(**GIVEN)
    path = tmp_path / "c.toml"
    path.write_text(dump_config(cfg))
    assert load_config(path).sensors == cfg.sensors
    assert "sensors" not in default_config().to_dict()  # nothing set, nothing written
    plant = make_plant("wheeled", cfg)
    assert _fields(plant.sensors) == {"source": "tracker", **GIVEN}


@pytest.mark.parametrize(
    ("section", "needle"),
    [
        ({"tracker_noise": -1.0}, r"\[sensors\].*tracker_noise"),
        ({"delay": 10_000_000}, r"\[sensors\].*delay"),
        ({"colour": 1}, "unknown keys"),
    ],
)
def test_bad_parameters_name_the_section_and_key(section, needle):
    with pytest.raises((InvalidParameterError, TypeError), match=needle):
        from_dict({"sensors": section})


def _mc(cfg, noise: float):
    cfg = dataclasses.replace(cfg, sensors=dataclasses.replace(cfg.sensors, tracker_noise=noise))
    return monte_carlo(cfg, profile="cubic", trials=4, seed=3, randomization=Randomization())


def test_montecarlo_measures_with_the_configured_sensors():
    """The same trials measured by a tracker 100 times noisier track the true pose worse, on
    average over the trials."""
    cfg = from_dict(
        {
            "experiment": {"plant": "wheeled", "sensors": "tracker", "duration": 2.0},
            "sensors": {"imu_bias": 0.0},
        }
    )
    quiet, loud = _mc(cfg, 1e-5), _mc(cfg, 1e-3)
    rq = np.asarray(quiet.metrics["rmse"])[:, :2]
    rl = np.asarray(loud.metrics["rmse"])[:, :2]
    assert np.all(rl.mean(axis=0) > 2 * rq.mean(axis=0))


def test_cli_flags_set_the_sensor_parameters(tmp_path: Path):
    js = tmp_path / "c.json"
    args = ["compare", "--quiet", "--no-default-gains", "--profiles", "cubic"]
    args += ["--duration", "1", "--settle", "0.5", "--sensors", "tracker"]
    args += ["--tracker-noise", "3e-5", "--imu-noise", "1e-4", "--imu-bias", "0"]
    args += ["--sensor-delay", "3", "--json", str(js)]
    proc = subprocess.run(
        [sys.executable, "-m", "mecanum_adrc", *args], capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    got = json.loads(js.read_text())["config"]["sensors"]
    assert got == {"tracker_noise": 3e-5, "imu_noise": 1e-4, "imu_bias": 0.0, "delay": 3}
    bad = subprocess.run(
        [sys.executable, "-m", "mecanum_adrc", *args[:-2], "--tracker-noise", "-1"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert bad.returncode == 2 and "tracker_noise" in bad.stderr


def test_the_tracker_example_loads_with_its_sensors_and_declarations():
    cfg = load_config(Path(__file__).resolve().parent.parent / "examples" / "tracker.toml")
    assert cfg.gains == ma.Gains()
    s = cfg.make_sensors()
    assert (s.source, s.tracker_noise, s.imu_noise, s.imu_bias, s.delay) == (
        "tracker",
        5e-5,
        5e-4,
        0.0,
        2,
    )
    c = cfg.make_controller()
    assert c.latency == s.delay  # the delay the plant has is the one declared
    np.testing.assert_array_equal(c.noise, [s.tracker_noise, s.tracker_noise, s.imu_noise])


def test_a_sweep_varies_the_sensor_parameters():
    """sensors.* fields of a design reach each point's plant: the noisier tracker's point
    tracks the true pose worse on the same trials (common random numbers)."""
    from mecanum_adrc.sweep import Design, design_from_dict, sweep

    cfg = from_dict(
        {
            "experiment": {"plant": "wheeled", "sensors": "tracker", "duration": 2.0},
            "sensors": {"imu_bias": 0.0, "delay": 1},
        }
    )
    d = Design(config=cfg, grid={"sensors.tracker_noise": [1e-5, 1e-3]}, trials=3)
    res = sweep(d, workers=1, progress=False)
    quiet, loud = (res.columns["point"] == i for i in (0, 1))
    for axis in ("rmse_x", "rmse_y"):
        assert res.columns[axis][loud].mean() > 2 * res.columns[axis][quiet].mean()
    # The design file's [sensors] section overrides the base's; a count field takes integers.
    d2 = design_from_dict({"sensors": {"delay": 3}, "grid": {"sensors.speed_window": [2, 5]}})
    assert d2.config.sensors.delay == 3
    with pytest.raises(TypeError, match="sensors.speed_window must be an integer"):
        design_from_dict({"grid": {"sensors.speed_window": [2.5]}})


@pytest.mark.parametrize("preset", ["odometry_imu", "tracker", "odometry", "ideal"])
def test_with_sensors_gives_the_sensor_set_back(preset):
    s = make_sensors(preset, SensorConfig(tracker_noise=7e-5, delay=3))
    cfg = default_config().with_sensors(s)
    assert _fields(cfg.make_sensors()) == _fields(s)
    assert from_dict(cfg.to_dict()).make_sensors() == s  # and through the file
