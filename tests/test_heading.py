"""Issue 12 item 1: the default wheeled Monte-Carlo run keeps the heading (docs/heading-loss.md).

The driver compensates the fraction 0.5 of the nominal motor friction, the lowest true/nominal
ratio of the randomization range (+-50 %): it can never inject energy, so the yaw disturbance
stays inside the observer's bound M_theta C3 and no trial loses the heading.
"""

from __future__ import annotations

import numpy as np

from mecanum_adrc.montecarlo import FAILURE_BOUNDS, monte_carlo


def test_no_heading_lost_in_100_default_trials():
    mc = monte_carlo(profile="cubic", trials=100)
    theta = mc.metrics["max_abs_error"][:, 2]
    # Lost = beyond the sanity bound (0.05 rad); the specification holds 0.01 rad.
    assert mc.failures == 0
    assert np.all(theta <= 0.01), float(theta.max())
    s = mc.summary()["failures"]
    assert s["count"] == 0.0 and s["bound_theta_error"] == FAILURE_BOUNDS["theta_error"]
    # With the controller on the plant's equivalent model (the default, docs/plant.md 5.4) x
    # meets the issue's 2 mm p95 RMSE; y does not (the rollers' rolling resistance; documented).
    assert mc.summary()["rmse_x"]["p95"] <= 2e-3


def test_failures_are_counted_not_hidden():
    mc = monte_carlo(profile="cubic", trials=4)
    failed = mc.metrics["failed"]
    theta = mc.metrics["max_abs_error"][:, 2]
    final = np.abs(mc.metrics["final_error"]).max(axis=1)
    expect = (theta > FAILURE_BOUNDS["theta_error"]) | (final > FAILURE_BOUNDS["final_error"])
    assert np.array_equal(failed.astype(bool), expect)
    assert mc.failures == int(expect.sum())
