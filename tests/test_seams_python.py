"""Issue 11, items 10 and 12: inputs that used to escape the exception hierarchy (OverflowError,
ZeroDivisionError, RecursionError, IndexError, MemoryError) and masked arrays, on the Python
side. Each must give a package exception that names the parameter."""

from __future__ import annotations

import numpy as np
import pytest

from mecanum_adrc import _validate, config, metrics, profiles
from mecanum_adrc.exceptions import InvalidParameterError, InvalidTypeError, MecanumAdrcError
from mecanum_adrc.experiments import run_comparison
from mecanum_adrc.montecarlo import Randomization, monte_carlo

START, GOAL = [0.0, 0.0, 0.0], [1.0, -0.5, 0.2]


@pytest.fixture(scope="module")
def prof() -> profiles.Profile:
    return profiles.cubic(START, GOAL, 1.0)


def _raises(exc: type[Exception], func, *names: str) -> MecanumAdrcError:
    with pytest.raises(exc) as info:
        func()
    assert isinstance(info.value, MecanumAdrcError)
    msg = str(info.value)
    for name in names:
        assert name in msg, msg
    return info.value


def test_huge_int_randomization_is_a_parameter_error():
    _raises(InvalidParameterError, lambda: Randomization(mass=2**2000), "mass")


def test_grid_overflow_is_a_parameter_error(prof):
    _raises(InvalidParameterError, lambda: profiles.grid(prof, 1e-3, t_end=1e308), "t_end", "GiB")
    _raises(InvalidParameterError, lambda: profiles.grid(prof, 5e-324), "dt", "GiB")


def test_grid_memory_cap_names_the_need(prof):
    # 1e9 samples x 13 arrays x 8 bytes is about 97 GiB, over the 4 GiB cap: refused at once
    err = _raises(InvalidParameterError, lambda: profiles.grid(prof, 1e-9), "dt")
    assert "MAX_RUN_BYTES" in str(err)
    # just under the cap is accepted in principle: the check is the estimate, not an attempt
    n_max = _validate.MAX_RUN_BYTES // (13 * 8)
    assert _validate.grid_points((n_max - 1) * 1.0, 1.0, 13, "dt") == n_max


def test_huge_int_duration_in_a_config_is_a_parameter_error():
    _raises(
        InvalidParameterError,
        lambda: config.from_dict({"experiment": {"duration": 2**2000}}),
        "experiment.duration",
    )


@pytest.mark.parametrize("make", [profiles.cubic, profiles.quintic])
def test_a_duration_whose_cube_underflows_is_refused(make):
    _raises(InvalidParameterError, lambda: make(START, GOAL, 5e-324), "duration")
    _raises(InvalidParameterError, lambda: make(START, GOAL, 1e-110), "duration")
    p = make(START, GOAL, 1e-100)  # tiny but its derivatives are finite: accepted
    assert np.isfinite(profiles.grid(p, 1e-2).jerk).all()


def test_deep_toml_is_a_parameter_error(tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text("[gains]\nk1 = " + "[" * 3000 + "]" * 3000 + "\n")
    _raises(InvalidParameterError, lambda: config.load_config(path), "deep.toml", "TOML")


class _LongLiar(list):
    def __len__(self) -> int:
        return 3


class _ShortLiar(list):
    def __len__(self) -> int:
        return 1


@pytest.mark.parametrize("cls", [_LongLiar, _ShortLiar])
def test_a_list_whose_len_lies_is_measured_by_its_items(cls):
    short = cls([0.0])  # says 3 (or 1), holds 1
    long = cls([0.0, 0.0, 0.0, 0.0, 0.0])  # holds 5
    for bad in (short, long) if cls is _LongLiar else (long,):
        _raises(MecanumAdrcError, lambda b=bad: profiles.cubic(b, GOAL, 1.0), "start")
        _raises(MecanumAdrcError, lambda b=bad: _validate.vector(b, "goal"), "goal")
        rnd = Randomization(noise=bad)  # types only; the length is checked by the run
        _raises(MecanumAdrcError, lambda r=rnd: monte_carlo(trials=1, randomization=r), "noise")
        _raises(
            MecanumAdrcError,
            lambda b=bad: config.from_dict({"experiment": {"start": b}}),
            "experiment.start",
        )
    ok = cls([0.1, 0.2, 0.3])
    assert _validate.vector(ok, "v").tolist() == [0.1, 0.2, 0.3]


def test_comparison_too_big_for_memory_is_refused_before_running():
    cfg = config.default_config()
    import dataclasses

    big = dataclasses.replace(cfg, experiment=dataclasses.replace(cfg.experiment, settle=1e7))
    err = _raises(InvalidParameterError, lambda: run_comparison(big), "settle", "GiB")
    assert "MAX_RUN_BYTES" in str(err)


# --------------------------------------------------------------------------------------------
# 12. Masked arrays
# --------------------------------------------------------------------------------------------

MASKED = np.ma.array([0.1, 999.0, 0.3], mask=[0, 1, 0])


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: profiles.cubic(MASKED, GOAL, 1.0), "start"),
        (lambda: profiles.trapezoid(START, MASKED, duration=1.0, accel_fraction=0.25), "goal"),
        (lambda: Randomization(noise=MASKED), "noise"),
        (lambda: Randomization(disturbance=MASKED), "disturbance"),
        (lambda: _validate.array(MASKED, "a"), "a"),
        (lambda: _validate.per_axis(MASKED, "k"), "k"),
        (lambda: metrics.rmse(np.ma.array([1.0, 2.0, 3.0], mask=[0, 1, 0]), [1.0, 2.0, 3.0]), "y"),
        (lambda: metrics.held_axis_scale(MASKED, GOAL, 0.3), "start"),
        (lambda: config.from_dict({"experiment": {"goal": MASKED}}), "experiment.goal"),
    ],
)
def test_masked_arrays_are_refused_by_name(call, name):
    err = _raises(InvalidTypeError, call, name)
    assert "masked" in str(err)


def test_a_filled_masked_array_is_an_ordinary_array():
    p = profiles.cubic(MASKED.filled(0.2), GOAL, 1.0)
    assert p.start.tolist() == [0.1, 0.2, 0.3]
