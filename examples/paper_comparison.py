"""The paper's comparison (step vs trapezoid vs S-curve) from Python, with a custom move.

The same as `mecanum-adrc compare`, but with the results in your hands.
"""

import dataclasses

from mecanum_adrc.cli import format_tables
from mecanum_adrc.config import default_config
from mecanum_adrc.experiments import run_comparison

cfg = default_config()
cfg = dataclasses.replace(
    cfg,
    experiment=dataclasses.replace(cfg.experiment, goal=(-0.3, 0.3, 0.0), duration=3.0),
)
result = run_comparison(cfg)
print(format_tables(result))

# Every run keeps its full time series:
cubic = result.runs["cubic"].result
print("peak |x error| of the S-curve run (m):", abs(cubic.error[:, 0]).max())
