"""The Butterworth disturbance filter (eq. 15): pre-warped Tustin, against scipy.signal."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from mecanum_adrc import Butterworth, InvalidParameterError

PAPER_CUTOFF = (17.5, 25.0, 20.0)


def response(coeffs, w, dt):
    b, a = coeffs[:3], np.r_[1.0, coeffs[3:]]
    _, h = signal.freqz(b, a, worN=[w * dt])
    return h[0]


@pytest.mark.parametrize("dt", [1e-3, 1e-4, 5e-3])
def test_coefficients_equal_scipy_digital_butterworth(dt):
    """scipy's digital design pre-warps the bilinear transform at the cut-off, as we do."""
    f = Butterworth(PAPER_CUTOFF, dt)
    for i, wc in enumerate(PAPER_CUTOFF):
        b, a = signal.butter(2, wc / (2 * np.pi), fs=1 / dt)
        np.testing.assert_allclose(f.coefficients[i], np.r_[b, a[1:]], rtol=1e-10, atol=1e-15)


def test_dc_gain_and_half_power_at_cutoff_1khz():
    dt = 1e-3
    f = Butterworth(PAPER_CUTOFF, dt)
    for i, wc in enumerate(PAPER_CUTOFF):
        c = f.coefficients[i]
        assert abs(response(c, 0.0, dt)) == pytest.approx(1.0, abs=1e-9)
        assert abs(response(c, wc, dt)) == pytest.approx(1 / np.sqrt(2), rel=0.01)
        # The continuous filter at the same frequency, within 1 % up to the cut-off.
        for w in np.linspace(0.1, 1.0, 10) * wc:
            _, hc = signal.freqs([wc**2], [1, np.sqrt(2) * wc, wc**2], worN=[w])
            assert abs(response(c, w, dt)) == pytest.approx(abs(hc[0]), rel=0.01)


def test_time_response_equals_lfilter():
    dt = 1e-3
    f = Butterworth(PAPER_CUTOFF, dt)
    rng = np.random.default_rng(7)
    u = np.sign(rng.standard_normal((2000, 3)))
    out = np.array([f.step(row) for row in u])
    for i in range(3):
        c = f.coefficients[i]
        ref = signal.lfilter(c[:3], np.r_[1.0, c[3:]], u[:, i])
        np.testing.assert_allclose(out[:, i], ref, atol=1e-12)
    f.reset()
    np.testing.assert_allclose(f.step([0, 0, 0]), 0.0)


def test_step_response_settles_to_input():
    f = Butterworth(20.0, 1e-3)
    for _ in range(3000):
        y = f.step([1.0, -2.0, 0.5])
    np.testing.assert_allclose(y, [1.0, -2.0, 0.5], atol=1e-12)


@pytest.mark.parametrize(
    ("cutoff", "dt", "name"),
    [(0.0, 1e-3, "cutoff"), (-1.0, 1e-3, "cutoff"), (4000.0, 1e-3, "cutoff"), (10.0, 0.0, "dt")],
)
def test_rejects_bad_parameters(cutoff, dt, name):
    with pytest.raises(InvalidParameterError, match=name):
        Butterworth(cutoff, dt)
