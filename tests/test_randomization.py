"""Monte-Carlo widths of the rolling resistance and the roller ripple (issue 12): wired from
``Randomization`` and the CLI to the core's draw (``sim/randomization.rs``; its unit test checks
that a width w draws the multiplier in ``[1 - w, 1 + w]``)."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from mecanum_adrc import _core
from mecanum_adrc.cli import main
from mecanum_adrc.config import default_config
from mecanum_adrc.montecarlo import Randomization, monte_carlo

# A short move on the wheeled plant with exact sensors and no measurement noise: with every
# width at 0 the trials differ in nothing.
CFG = dataclasses.replace(
    default_config(),
    experiment=dataclasses.replace(
        default_config().experiment, plant="wheeled", sensors="ideal", duration=1.0, settle=0.3
    ),
)
NONE = Randomization(
    mass=0.0,
    inertia=0.0,
    friction=0.0,
    motor=0.0,
    disturbance=(0.0, 0.0, 0.0),
    noise=(0.0, 0.0, 0.0),
    rolling=0.0,
    ripple=0.0,
)


def _run(**widths: float) -> dict[str, np.ndarray]:
    rnd = dataclasses.replace(NONE, **widths)
    return monte_carlo(CFG, profile="cubic", trials=4, seed=3, randomization=rnd).metrics


def test_defaults_are_the_cores() -> None:
    r = Randomization()
    assert r.rolling == _core.DEFAULT_RANDOMIZATION_ROLLING == 0.5
    assert r.ripple == _core.DEFAULT_RANDOMIZATION_RIPPLE == 0.5


def test_zero_widths_give_identical_trials_and_each_width_varies_them() -> None:
    same = _run()
    for key in ("rmse", "max_abs_error", "final_error", "peak_voltage"):
        assert np.all(same[key] == same[key][0]), key
    for name in ("rolling", "ripple"):
        varied = _run(**{name: 0.5})["rmse"]
        # The drawn multiplier differs per trial, so does the run; trial order as drawn.
        assert len({tuple(row) for row in varied.tolist()}) == 4, name


@pytest.mark.parametrize("name", ["rolling", "ripple"])
def test_widths_outside_zero_to_one_are_refused_naming_the_field(name: str) -> None:
    for bad in (1.0, -0.1):
        with pytest.raises(ValueError, match=name):
            _run(**{name: bad})


def test_cli_flags_reach_the_run(tmp_path) -> None:
    out = tmp_path / "mc.json"
    args = ["montecarlo", "--trials", "2", "--profiles", "cubic", "--quiet", "--json", str(out)]
    assert main([*args, "--rolling", "0.25", "--ripple", "0"]) == 0
    doc = json.loads(out.read_text())
    assert doc["randomization"]["rolling"] == 0.25 and doc["randomization"]["ripple"] == 0.0
