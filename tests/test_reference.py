"""Tests of the NumPy reference (``tests/reference.py``) against the mathematics.

Every expected value is derived in the test from the equations of ``docs/model.md`` (or from an
independent implementation such as ``scipy.signal``), never copied from the reference's output.
These tests need neither the compiled extension nor the Rust toolchain.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference as ref
import scipy.linalg
import scipy.signal
from hypothesis import given
from hypothesis import strategies as st
from strategies import finite, robots

radii = finite(0.02, 0.2)
half_sums = finite(0.05, 1.0)
angles = finite(-10.0, 10.0)
vec3 = st.tuples(finite(-100, 100), finite(-100, 100), finite(-100, 100)).map(np.array)
vec4 = st.tuples(*[finite(-100, 100)] * 4).map(np.array)

# Paper robot (section 1), with the two inertias from the formulas the page gives for them.
M_DEFAULT = 4.7
R_DEFAULT = 0.030
D_DEFAULT = 0.255 + 0.085
IP_DEFAULT = 4.7 * (0.578**2 + 0.260**2) / 12.0
IW_DEFAULT = 0.15 * 0.030**2 / 2.0


def assert_within(actual: np.ndarray, desired: np.ndarray | float, tol: np.ndarray | float) -> None:
    """Element-wise |actual - desired| <= tol (tol may be an array)."""
    diff = np.abs(np.asarray(actual) - np.asarray(desired))
    assert np.all(diff <= tol), f"|actual - desired| = {diff} exceeds {tol}"


def zeros_reference(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    z = np.zeros((n, 3))
    return z, z.copy(), z.copy()


# ------------------------------------------------------------------------------------------
# Section 1: inertia matrix
# ------------------------------------------------------------------------------------------


def test_default_inertia_matrix() -> None:
    m_xy = M_DEFAULT + 4 * IW_DEFAULT / R_DEFAULT**2
    m_th = IP_DEFAULT + 4 * D_DEFAULT**2 * IW_DEFAULT / R_DEFAULT**2
    got = ref.inertia_matrix(
        mass=M_DEFAULT,
        wheel_radius=R_DEFAULT,
        d1=0.255,
        d2=0.085,
        platform_inertia=IP_DEFAULT,
        wheel_inertia=IW_DEFAULT,
    )
    np.testing.assert_allclose(got, [m_xy, m_xy, m_th], rtol=1e-15)
    # 4 Iw / r^2 = 4 * 0.15 r^2 / 2 / r^2 = 0.3 kg exactly; the page prints 5.0, 5.0, 0.19201.
    np.testing.assert_allclose(got, [5.0, 5.0, 0.19200623333], rtol=1e-10)
    assert ref.DEFAULT_ROBOT["platform_inertia"] == pytest.approx(0.157326, abs=5e-7)
    assert ref.DEFAULT_ROBOT["wheel_inertia"] == pytest.approx(6.75e-5, rel=1e-12)
    controller = ref.ReferenceController(None, None, ref.DEFAULT_DT)
    np.testing.assert_allclose(controller.M, [m_xy, m_xy, m_th], rtol=1e-15)


# ------------------------------------------------------------------------------------------
# Section 2: kinematics
# ------------------------------------------------------------------------------------------


@given(radii, half_sums)
def test_pseudo_inverse_is_left_inverse_and_moore_penrose(r: float, d: float) -> None:
    j = ref.jacobian(d)
    j_star = ref.pseudo_inverse(r, d)
    assert j.shape == (4, 3) and j_star.shape == (3, 4)
    np.testing.assert_allclose(j_star @ (j / r), np.eye(3), atol=1e-12)
    np.testing.assert_allclose(j_star, np.linalg.pinv(j / r), rtol=1e-10, atol=1e-14)


@given(radii, half_sums)
def test_slip_projector(r: float, d: float) -> None:
    p = (1.0 / r) * ref.jacobian(d) @ ref.pseudo_inverse(r, d)
    np.testing.assert_allclose(p, p.T, atol=1e-12)
    np.testing.assert_allclose(p @ p, p, atol=1e-12)
    assert np.linalg.matrix_rank(p) == 3
    assert np.trace(p) == pytest.approx(3.0, abs=1e-12)
    # The slip direction (null space of J^T) is annihilated; the range of J is kept.
    slip = scipy.linalg.null_space(ref.jacobian(d).T)
    assert slip.shape == (4, 1)
    np.testing.assert_allclose(p @ slip, 0.0, atol=1e-12)
    np.testing.assert_allclose(p @ ref.jacobian(d), ref.jacobian(d), atol=1e-12)


def test_wheel_order_and_signs() -> None:
    """Section 2 table: front_left, front_right, rear_left, rear_right (REP-103 body frame)."""
    r, d = 0.05, 0.3
    np.testing.assert_allclose(ref.wheel_rates([1.0, 0.0, 0.0], r, d), [20.0] * 4)
    # Strafing left: front_left and rear_right turn backwards.
    np.testing.assert_allclose(ref.wheel_rates([0.0, 1.0, 0.0], r, d), [-20.0, 20.0, 20.0, -20.0])
    # Turning counter-clockwise: the left wheels turn backwards, the right ones forwards.
    np.testing.assert_allclose(ref.wheel_rates([0.0, 0.0, 1.0], r, d), [-6.0, 6.0, -6.0, 6.0])


@given(angles, angles)
def test_rotation(a: float, b: float) -> None:
    ra = ref.rotation(a)
    np.testing.assert_allclose(ra.T @ ra, np.eye(3), atol=1e-14)
    assert np.linalg.det(ra) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(ra @ ref.rotation(b), ref.rotation(a + b), atol=1e-12)
    np.testing.assert_allclose(ra @ ref.rotation(-a), np.eye(3), atol=1e-14)
    np.testing.assert_allclose(ra @ [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], atol=0)
    np.testing.assert_allclose(ra @ [1.0, 0.0, 0.0], [math.cos(a), math.sin(a), 0.0], atol=1e-15)


@given(radii, half_sums, vec3, vec4)
def test_twist_round_trip(r: float, d: float, nu: np.ndarray, w: np.ndarray) -> None:
    scale = max(1.0, float(np.max(np.abs(nu))))
    np.testing.assert_allclose(
        ref.body_twist(ref.wheel_rates(nu, r, d), r, d), nu, atol=1e-12 * scale / min(r, d)
    )
    # wheel rates -> twist -> wheel rates is the projection that removes slip.
    p = (1.0 / r) * ref.jacobian(d) @ ref.pseudo_inverse(r, d)
    np.testing.assert_allclose(
        ref.wheel_rates(ref.body_twist(w, r, d), r, d),
        p @ w,
        atol=1e-10 * max(1.0, np.abs(w).max()),
    )


@given(radii, half_sums, angles, vec3, vec3)
def test_wheel_torque_allocation(
    r: float, d: float, theta: float, force: np.ndarray, nu: np.ndarray
) -> None:
    tau_w = ref.wheel_torques(force, theta, r, d)
    assert tau_w.shape == (4,)
    fscale = max(1.0, float(np.abs(force).max()))
    # Round trip through virtual work.
    np.testing.assert_allclose(
        ref.generalized_force(tau_w, theta, r, d), force, atol=1e-12 * fscale / min(r, d)
    )
    # Power balance: sum of wheel torque x wheel rate == body force . body twist.
    f_body = ref.rotation(theta).T @ force
    power_wheels = float(np.dot(tau_w, ref.wheel_rates(nu, r, d)))
    power_body = float(np.dot(f_body, nu))
    pscale = fscale * max(1.0, float(np.abs(nu).max()))
    assert power_wheels == pytest.approx(power_body, abs=1e-10 * pscale / min(r, d))
    # Minimum norm: the allocation has no component along the slip direction, and equals the
    # minimum-norm least-squares solution of (1/r) J^T tau_w = F_body.
    slip = scipy.linalg.null_space(ref.jacobian(d).T)[:, 0]
    assert abs(float(np.dot(tau_w, slip))) <= 1e-12 * fscale
    lstsq = np.linalg.lstsq(ref.jacobian(d).T / r, f_body, rcond=None)[0]
    np.testing.assert_allclose(tau_w, lstsq, atol=1e-11 * fscale)


# ------------------------------------------------------------------------------------------
# Section 5: Butterworth filter
# ------------------------------------------------------------------------------------------

dts = finite(2e-4, 5e-3)


@given(dts, finite(0.01, 0.99))
def test_butterworth_coefficients_match_scipy(dt: float, frac: float) -> None:
    wc = frac * math.pi / dt
    got = np.array(ref.butterworth_coefficients(wc, dt))
    # Analog Butterworth, then the bilinear transform s -> 2 fs (z - 1)/(z + 1) with
    # 2 fs = K = wc / tan(wc dt / 2), i.e. pre-warped at wc.
    fs = wc / math.tan(wc * dt / 2) / 2
    b, a = scipy.signal.butter(2, wc, analog=True)
    bz, az = scipy.signal.bilinear(b, a, fs=fs)
    assert az[0] == pytest.approx(1.0, rel=1e-15)
    # b0, b1, b2 > 0 can be tiny (~ (wc dt / 2)^2): relative; a1 in (-2, 2), a2 in (0, 1) (a1 = 0
    # at wc dt = pi / 2): absolute.
    np.testing.assert_allclose(got[:3], bz, rtol=1e-12, atol=0)
    np.testing.assert_allclose(got[3:], az[1:], rtol=0, atol=1e-12)
    z, p, k = scipy.signal.butter(2, wc, analog=True, output="zpk")
    bz2, az2 = scipy.signal.zpk2tf(*scipy.signal.bilinear_zpk(z, p, k, fs=fs))
    np.testing.assert_allclose(got[:3], bz2.real, rtol=1e-12, atol=0)
    np.testing.assert_allclose(got[3:], az2[1:].real, rtol=0, atol=1e-12)


def _freq_response(coefficients: tuple[float, ...], z: complex) -> complex:
    b0, b1, b2, a1, a2 = coefficients
    return (b0 + b1 / z + b2 / z**2) / (1 + a1 / z + a2 / z**2)


@pytest.mark.parametrize("wc", [17.5, 25.0, 20.0, 1.0, 100.0, 3000.0])
def test_butterworth_dc_and_cutoff_gain(wc: float) -> None:
    dt = 1e-3
    c = ref.butterworth_coefficients(wc, dt)
    # Evaluating 1 + a1 + a2 ~ (wc dt)^2 cancels: the attainable accuracy is ~ eps / (wc dt)^2.
    tol = max(1e-12, 8 * np.finfo(float).eps / (wc * dt) ** 2)
    assert abs(_freq_response(c, 1.0) - 1.0) <= tol
    assert abs(_freq_response(c, np.exp(1j * wc * dt))) == pytest.approx(1 / math.sqrt(2), abs=tol)
    # Stable: both poles inside the unit circle.
    assert np.all(np.abs(np.roots([1.0, c[3], c[4]])) < 1.0)
    # Same with scipy's frequency response.
    _, h = scipy.signal.freqz([c[0], c[1], c[2]], [1.0, c[3], c[4]], worN=[0.0, wc * dt])
    np.testing.assert_allclose(np.abs(h), [1.0, 1 / math.sqrt(2)], atol=tol)


def test_butterworth_rejects_cutoff_above_nyquist() -> None:
    with pytest.raises(ValueError):
        ref.butterworth_coefficients(math.pi / 1e-3, 1e-3)
    with pytest.raises(ValueError):
        ref.Butterworth([10.0, 10.0, 4000.0], 1e-3)


@given(dts, st.integers(0, 2**32 - 1))
def test_butterworth_filter_matches_lfilter(dt: float, seed: int) -> None:
    rng = np.random.default_rng(seed)
    wc = rng.uniform(0.01, 0.99, 3) * math.pi / dt
    u = rng.uniform(-1, 1, (300, 3))
    filt = ref.Butterworth(wc, dt)
    got = filt.filter(u)
    for i in range(3):
        b0, b1, b2, a1, a2 = ref.butterworth_coefficients(wc[i], dt)
        expected = scipy.signal.lfilter([b0, b1, b2], [1.0, a1, a2], u[:, i])
        np.testing.assert_allclose(got[:, i], expected, rtol=1e-12, atol=1e-12)
    filt.reset()
    np.testing.assert_array_equal(filt.z1, 0.0)
    np.testing.assert_array_equal(filt.z2, 0.0)
    # The step response settles on the DC gain, 1.
    step = filt.filter(np.ones((5000, 3)))
    np.testing.assert_allclose(step[-1], 1.0, atol=1e-9)


# ------------------------------------------------------------------------------------------
# Section 3: disturbances
# ------------------------------------------------------------------------------------------


def test_disturbance_kinds() -> None:
    np.testing.assert_array_equal(ref.Disturbance.none().at(1.0, 3), 0.0)
    np.testing.assert_array_equal(ref.Disturbance.constant([1, 2, 3]).at(7.0, 9), [1, 2, 3])
    step = ref.Disturbance.step(0.5, [1.0, -2.0, 0.5])
    np.testing.assert_array_equal(step.at(0.5 - 1e-12, 0), 0.0)
    np.testing.assert_array_equal(step.at(0.5, 0), [1.0, -2.0, 0.5])  # t >= time
    np.testing.assert_array_equal(step.at(2.0, 0), [1.0, -2.0, 0.5])
    amp, om, ph = np.array([1.0, 2.0, 3.0]), np.array([0.5, 4.0, 10.0]), np.array([0.0, 1.0, -2])
    sine = ref.Disturbance.sine(amp, om, ph)
    for t in (0.0, 0.123, 4.5):
        np.testing.assert_allclose(sine.at(t, 0), amp * np.sin(om * t + ph), rtol=1e-15)
    table = np.arange(12.0).reshape(4, 3)
    samples = ref.Disturbance.samples(table)
    for k in range(4):
        # Row k over the whole period k, whatever the time.
        np.testing.assert_array_equal(samples.at(123.0, k), table[k])
    for k in (4, 5, 100):
        np.testing.assert_array_equal(samples.at(0.0, k), table[-1])
    with pytest.raises(ValueError):
        ref.Disturbance.samples(np.zeros((0, 3)))
    with pytest.raises(ValueError):
        ref.Disturbance.samples(np.zeros((5, 2)))


# ------------------------------------------------------------------------------------------
# Section 4.1: observer update rules
# ------------------------------------------------------------------------------------------

gain_sets = st.fixed_dictionaries(
    {
        "c1": st.tuples(*[finite(50.0, 500.0)] * 3),
        "c2": st.tuples(*[finite(1.0, 50.0)] * 3),
        "c3": st.tuples(*[finite(0.5, 20.0)] * 3),
        "cutoff": st.tuples(*[finite(5.0, 100.0)] * 3),
        "k1": st.tuples(*[finite(1.0, 400.0)] * 3),
        "k2": st.tuples(*[finite(1.0, 60.0)] * 3),
    }
)
small_vec3 = st.tuples(*[finite(-1.0, 1.0)] * 3).map(np.array)


@given(robots, gain_sets, dts, small_vec3, small_vec3, small_vec3, small_vec3)
def test_implicit_observer_solves_backward_euler(
    robot: dict,
    gains: dict,
    dt: float,
    y0: np.ndarray,
    v0: np.ndarray,
    dy1: np.ndarray,
    dy2: np.ndarray,
) -> None:
    c = ref.ReferenceController(robot, gains, dt, observer="implicit")
    m, mu = c.M, c.mu
    c1, c2, c3 = (np.array(gains[k]) for k in ("c1", "c2", "c3"))
    c.reset(y0, v0)
    # The first step sees no previous force: tau_prev = 0.
    tau_prev = np.zeros(3)
    y = y0.copy()
    for dy in (dy1 * dt, dy2 * 1e-6):  # a large and a small innovation
        x1_old, x2_old = c.x1_hat, c.x2_hat
        y = y + dy
        tau = c.step(y, np.zeros(3), np.zeros(3), np.zeros(3))
        x1, x2, s = c.x1_hat, c.x2_hat, c.observer_input
        e = y - x1
        scale = 1.0 + np.abs(x1_old) + np.abs(x2_old) + np.abs(tau_prev) / m
        assert_within(x1 - x1_old - dt * (x2 + c1 * e), 0.0, 1e-12 * scale)
        residual2 = x2 - x2_old - dt * (-mu / m * x2 + tau_prev / m + c2 * e + c3 * s)
        assert_within(residual2, 0.0, 1e-12 * scale)
        assert np.all(np.abs(s) <= 1.0)
        nonzero = e != 0.0
        np.testing.assert_array_equal(s[nonzero], np.sign(e[nonzero]))
        tau_prev = tau


@given(robots, gain_sets, dts, small_vec3, small_vec3, small_vec3)
def test_explicit_observer_is_forward_euler(
    robot: dict, gains: dict, dt: float, y0: np.ndarray, v0: np.ndarray, dy: np.ndarray
) -> None:
    c = ref.ReferenceController(robot, gains, dt, observer="explicit")
    m, mu = c.M, c.mu
    c1, c2, c3 = (np.array(gains[k]) for k in ("c1", "c2", "c3"))
    c.reset(y0, v0)
    # First step: no previous force, innovation or sign.
    c.step(y0 + dy * dt, np.zeros(3), np.zeros(3), np.zeros(3))
    np.testing.assert_allclose(c.x1_hat, y0 + dt * v0, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(c.x2_hat, v0 + dt * (-mu / m * v0), rtol=1e-14, atol=1e-15)
    e_prev = y0 + dy * dt - c.x1_hat
    np.testing.assert_array_equal(c.observer_input, np.sign(e_prev))
    # Step with a known previous force.
    tau_prev = c.step(y0, np.zeros(3), np.zeros(3), np.zeros(3))
    e_prev = y0 - c.x1_hat
    s_prev = c.observer_input
    x1_old, x2_old = c.x1_hat, c.x2_hat
    y2 = y0 - dy * dt
    c.step(y2, np.zeros(3), np.zeros(3), np.zeros(3))
    scale = 1.0 + np.abs(x1_old) + np.abs(x2_old) + np.abs(tau_prev) / m
    assert_within(c.x1_hat, x1_old + dt * (x2_old + c1 * e_prev), 1e-13 * scale)
    expected_x2 = x2_old + dt * ((-mu * x2_old + tau_prev) / m + c2 * e_prev + c3 * s_prev)
    assert_within(c.x2_hat, expected_x2, 1e-12 * scale)
    np.testing.assert_array_equal(c.observer_input, np.sign(y2 - c.x1_hat))


def test_reset_and_first_step() -> None:
    c = ref.ReferenceController(None, None, 1e-3)
    y0 = np.array([0.3, -0.2, 1.0])
    c.step(y0 + 0.1, y0, np.ones(3), np.ones(3))  # dirty the state
    c.reset(y0)
    np.testing.assert_array_equal(c.x1_hat, y0)
    np.testing.assert_array_equal(c.x2_hat, 0.0)
    np.testing.assert_array_equal(c.filter.z1, 0.0)
    np.testing.assert_array_equal(c.filter.z2, 0.0)
    # Same measurement, zero velocity, no previous force: nothing moves and tau is pure feedforward.
    acc = np.array([0.1, 0.2, 0.3])
    tau = c.step(y0, y0, np.zeros(3), acc)
    np.testing.assert_array_equal(c.x1_hat, y0)
    np.testing.assert_array_equal(c.x2_hat, 0.0)
    np.testing.assert_array_equal(c.observer_input, 0.0)
    np.testing.assert_array_equal(c.disturbance, 0.0)
    np.testing.assert_allclose(tau, c.M * acc, rtol=1e-15)


def test_control_law() -> None:
    """Section 6: tau = mu xh2 + M (xdd_d - K1 e1 - K2 e2) - Gamma_hat, Gamma_hat = M C3 yf."""
    gains = {"k1": (4.0, 9.0, 16.0), "k2": (1.0, 2.0, 3.0)}
    for rejection in (True, False):
        c = ref.ReferenceController(None, gains, 1e-3, rejection=rejection)
        c.reset([0.0, 0.0, 0.0], [0.5, -0.5, 0.1])
        yf_filter = ref.Butterworth(ref.DEFAULT_GAINS["cutoff"], 1e-3)
        y, xd, vd, ad = [0.01, 0.02, -0.03], [0.1, 0.0, 0.2], [0.3, 0.1, 0.0], [1.0, -1.0, 2.0]
        tau = c.step(y, xd, vd, ad)
        yf = yf_filter.step(c.observer_input)
        gamma_hat = c.M * np.array(ref.DEFAULT_GAINS["c3"]) * yf
        np.testing.assert_allclose(c.disturbance, gamma_hat, rtol=1e-15)
        e1 = np.array(y) - xd
        e2 = c.x2_hat - vd
        expected = c.mu * c.x2_hat + c.M * (
            np.array(ad) - np.array(gains["k1"]) * e1 - np.array(gains["k2"]) * e2
        )
        if rejection:
            expected = expected - gamma_hat
        np.testing.assert_allclose(tau, expected, rtol=1e-14)


# ------------------------------------------------------------------------------------------
# Section 7: plant integration
# ------------------------------------------------------------------------------------------


def test_rk4_matches_analytic_first_order_lag() -> None:
    """M v' + mu v = F: v = F/mu + (v0 - F/mu) e^{-t/T}, T = M/mu."""
    mass = np.array([5.0, 2.0, 0.2])
    mu = np.array([2.0, 0.5, 0.3])
    tau = np.array([1.0, -3.0, 0.2])
    delta = np.array([0.5, 0.25, -0.1])
    force = tau + delta
    q0 = np.array([0.1, -0.2, 0.3])
    v0 = np.array([0.4, 0.0, -1.0])
    dt, n_periods = 1e-2, 100
    q, v = q0, v0
    for k in range(n_periods):
        q, v = ref.advance_plant(
            q, v, tau, k, dt, mass, mu, ref.Disturbance.constant(delta), "rk4", substeps=4
        )
    t = n_periods * dt
    big_t = mass / mu
    v_inf = force / mu
    v_exact = v_inf + (v0 - v_inf) * np.exp(-t / big_t)
    q_exact = q0 + v_inf * t + (v0 - v_inf) * big_t * (1 - np.exp(-t / big_t))
    np.testing.assert_allclose(v, v_exact, rtol=0, atol=1e-11)
    np.testing.assert_allclose(q, q_exact, rtol=0, atol=1e-11)

    # Semi-implicit Euler is first order: halving h halves the error.
    errors = []
    for n in (10, 20, 40):
        q, v = q0, v0
        for k in range(n_periods):
            q, v = ref.advance_plant(
                q, v, tau, k, dt, mass, mu, ref.Disturbance.constant(delta),
                "semi_implicit_euler", substeps=n,
            )  # fmt: skip
        errors.append(np.abs(v - v_exact).max() + np.abs(q - q_exact).max())
    assert 1.8 < errors[0] / errors[1] < 2.2
    assert 1.8 < errors[1] / errors[2] < 2.2


def test_rk4_stage_times() -> None:
    """Stages at t, t + h/2, t + h/2, t + h, with sub-step j starting at t = k dt + j h.

    Frictionless, one sub-step: a step disturbance switching between t + h/2 and t + h is seen by
    the last stage only, so qd gains h (tau + v/6) / M and q gains h qd + h^2 (tau + v/6)/(2 M)
    with the k_i weights (1, 2, 2, 1)/6: k1q = qd, k2q = k3q = qd + h/2 tau/M, k4q = qd + h tau/M.
    """
    mass, tau, v, dt, k = np.full(3, 2.0), np.array([1.0, 2.0, 3.0]), np.array([6.0, 0, -6]), 0.1, 7
    step = ref.Disturbance.step(k * dt + 0.75 * dt, v)
    q, qd = ref.advance_plant(
        np.zeros(3), np.zeros(3), tau, k, dt, mass, np.zeros(3), step, "rk4", 1
    )
    np.testing.assert_allclose(qd, dt * (tau + v / 6) / mass, rtol=1e-14)
    np.testing.assert_allclose(q, dt / 6 * (0 + 4 * (dt / 2 * tau / mass) + dt * tau / mass))
    # Two sub-steps: the second starts at k dt + h = k dt + dt/2 and its mid stage (k dt + 3 dt/4)
    # already sees the step.
    q, qd = ref.advance_plant(
        np.zeros(3), np.zeros(3), tau, k, dt, mass, np.zeros(3), step, "rk4", 2
    )
    h = dt / 2
    np.testing.assert_allclose(qd, (2 * h * tau + h / 6 * (2 + 2 + 1) * v) / mass, rtol=1e-14)


# ------------------------------------------------------------------------------------------
# Section 8: closed-loop simulation
# ------------------------------------------------------------------------------------------


def test_simulation_records() -> None:
    """The record of section 8, re-derived from a fresh controller stepped on the recorded pose."""
    dt, n = 2e-3, 400
    t = np.arange(n) * dt
    pos = np.stack([0.2 * np.sin(2 * t), 0.1 * t, 0.3 * np.cos(t)], axis=1)
    vel = np.stack([0.4 * np.cos(2 * t), np.full(n, 0.1), -0.3 * np.sin(t)], axis=1)
    acc = np.stack([-0.8 * np.sin(2 * t), np.zeros(n), -0.3 * np.cos(t)], axis=1)
    d_mass, d_mu = np.array([0.5, -0.3, 0.02]), np.array([0.5, -1.0, 0.05])
    dist = ref.Disturbance.sine([2.0, 1.0, 0.1], [3.0, 5.0, 7.0], [0.0, 1.0, 2.0])
    q0 = np.array([0.01, -0.02, 0.3])
    out = ref.simulate(
        None, None, dt, pos, vel, acc, observer="explicit", mass_error=d_mass,
        friction_error=d_mu, disturbance=dist, integrator="rk4", substeps=3, q0=q0,
    )  # fmt: skip
    for key in ("pose", "velocity", "pos_ref", "vel_ref", "acc_ref", "tau", "gamma", "gamma_hat"):
        assert out[key].shape == (n, 3)
    np.testing.assert_array_equal(out["time"], np.arange(n) * dt)
    np.testing.assert_array_equal(out["pose"][0], q0)
    np.testing.assert_array_equal(out["velocity"][0], 0.0)
    np.testing.assert_array_equal(out["pos_ref"], pos)
    np.testing.assert_array_equal(out["vel_ref"], vel)
    np.testing.assert_array_equal(out["acc_ref"], acc)

    c = ref.ReferenceController(None, None, dt, observer="explicit")
    c.reset(q0, np.zeros(3))
    m_true, mu_true = c.M + d_mass, c.mu + d_mu
    for k in range(n):
        tau = c.step(out["pose"][k], pos[k], vel[k], acc[k])
        np.testing.assert_array_equal(out["tau"][k], tau)
        np.testing.assert_array_equal(out["x1_hat"][k], c.x1_hat)
        np.testing.assert_array_equal(out["x2_hat"][k], c.x2_hat)
        np.testing.assert_array_equal(out["gamma_hat"][k], c.disturbance)
        np.testing.assert_array_equal(out["observer_input"][k], c.observer_input)
        # Gamma makes the nominal model exact at t_k: M qdd + mu qd = tau + Gamma.
        delta = dist.at(k * dt, k)
        qdd = (tau + delta - mu_true * out["velocity"][k]) / m_true
        np.testing.assert_allclose(
            c.M * qdd + c.mu * out["velocity"][k], tau + out["gamma"][k], rtol=1e-12, atol=1e-12
        )
        # And the plant really has that acceleration at t_k (forward difference, O(dt)).
        if k + 1 < n:
            fd = (out["velocity"][k + 1] - out["velocity"][k]) / dt
            assert_within(fd, qdd, 0.05 * (1 + np.abs(qdd)))


def test_samples_disturbance_is_held_per_period() -> None:
    """Row k over control period k whatever the stage time; the last row after the end."""
    dt, n = 1e-3, 50
    table = np.random.default_rng(0).uniform(-3.0, 3.0, (20, 3))
    robot = {"friction": (0.0, 0.0, 0.0)}
    pos, vel, acc = zeros_reference(n)
    out = ref.simulate(
        robot, None, dt, pos, vel, acc, disturbance=ref.Disturbance.samples(table), substeps=7
    )
    rows = table[np.minimum(np.arange(n), len(table) - 1)]
    np.testing.assert_array_equal(out["gamma"], rows)
    # Frictionless, the acceleration is constant over a period: qd_{k+1} - qd_k = dt (tau + row)/M.
    m = ref.ReferenceController(robot, None, dt).M
    dv = np.diff(out["velocity"], axis=0)
    np.testing.assert_allclose(dv, dt * (out["tau"][:-1] + rows[:-1]) / m, rtol=1e-9, atol=1e-15)


def test_steady_state_error_without_rejection() -> None:
    """Rejection off, constant Gamma: e1 -> Gamma / (M K1) (section 6)."""
    dt, n = 1e-3, 10_000
    gamma = np.array([5.0, 0.0, 0.0])
    pos, vel, acc = zeros_reference(n)
    out = ref.simulate(
        None, None, dt, pos, vel, acc, rejection=False, disturbance=ref.Disturbance.constant(gamma)
    )
    m_x = M_DEFAULT + 4 * IW_DEFAULT / R_DEFAULT**2
    k1 = ref.DEFAULT_GAINS["k1"][0]
    expected = gamma[0] / (m_x * k1)  # 5 / (5 * 25) = 0.04 m
    e1 = out["pose"][-1] - out["pos_ref"][-1]
    assert e1[0] == pytest.approx(expected, rel=1e-6)
    np.testing.assert_array_equal(e1[1:], 0.0)
    # The estimate is still computed (and right) when it is not used.
    assert out["gamma_hat"][-1, 0] == pytest.approx(gamma[0], rel=1e-3)


@pytest.mark.parametrize("mass_error", [(0.0, 0.0, 0.0), (1.0, -1.0, 0.05)])
def test_implicit_rejection_of_constant_disturbance(mass_error: tuple[float, ...]) -> None:
    """Implicit observer, rejection on, |Gamma/M| <= C3: error -> 0 and Gamma_hat -> Gamma."""
    dt, n = 1e-3, 10_000
    t = np.arange(n) * dt
    # A reference that moves, then holds still for the last 6 s.
    ramp = np.clip(t, 0.0, 4.0)
    pos = np.stack([0.1 * ramp, -0.05 * ramp, 0.2 * ramp], axis=1)
    vel = np.stack([0.1 * (t < 4.0), -0.05 * (t < 4.0), 0.2 * (t < 4.0)], axis=1).astype(float)
    acc = np.zeros((n, 3))
    gamma = np.array([5.0, -3.0, 0.1])  # C3 M = (12.5, 12.5, 0.48)
    out = ref.simulate(
        None, None, dt, pos, vel, acc, disturbance=ref.Disturbance.constant(gamma),
        mass_error=mass_error,
    )  # fmt: skip
    m = ref.ReferenceController(None, None, dt).M
    c3 = np.array(ref.DEFAULT_GAINS["c3"])
    assert np.all(np.abs(gamma / m) <= c3)
    e1 = out["pose"][-1] - out["pos_ref"][-1]
    assert np.all(np.abs(e1) < 1e-6)
    np.testing.assert_allclose(out["gamma_hat"][-1], gamma, rtol=1e-3)
    # At rest the lumped disturbance is the external one, and s_k sits on the equivalent value.
    np.testing.assert_allclose(out["gamma"][-1], gamma, rtol=1e-9)
    np.testing.assert_allclose(out["observer_input"][-1], gamma / (m * c3), rtol=1e-6)


def test_explicit_observer_chatters() -> None:
    """Section 4.1 (the paper's gains): under a constant disturbance the explicit form's s_k
    switches sign."""
    dt, n = 1e-3, 6000
    pos, vel, acc = zeros_reference(n)
    out = ref.simulate(
        None, ref.PAPER_GAINS, dt, pos, vel, acc, observer="explicit",
        disturbance=ref.Disturbance.constant([5.0, 0.0, 0.0]),
    )  # fmt: skip
    s = out["observer_input"][-1000:, 0]
    assert set(np.unique(s)) <= {-1.0, 1.0}
    assert np.count_nonzero(np.diff(s)) > 50
    # The mean still carries Gamma / (M C3) = 0.4 on average.
    assert out["gamma_hat"][-1, 0] == pytest.approx(5.0, rel=0.05)


def test_observer_saturates_beyond_c3() -> None:
    """|Gamma/M| > C3 (the paper's gains): s_k sits at +1, Gamma_hat approaches M C3, the
    sliding regime is lost.

    With s = 1 the implicit observer's fixed point (plant at rest, tau = -Gamma) is
    e = (Gamma/M - C3) / (a C1 + C2), xh2 = -C1 e, and the law gives
    e1 = (Gamma - M C3 + (mu - M K2) xh2) / (M K1).
    """
    dt, n = 1e-3, 20_000
    gamma = 20.0  # Gamma / M = 4 > C3 = 2.5
    pos, vel, acc = zeros_reference(n)
    out = ref.simulate(
        None, ref.PAPER_GAINS, dt, pos, vel, acc,
        disturbance=ref.Disturbance.constant([gamma, 0.0, 0.0]), substeps=2,
    )  # fmt: skip
    m = M_DEFAULT + 4 * IW_DEFAULT / R_DEFAULT**2
    mu = ref.DEFAULT_ROBOT["friction"][0]
    c1, c2, c3 = (ref.PAPER_GAINS[k][0] for k in ("c1", "c2", "c3"))
    k1, k2 = ref.PAPER_GAINS["k1"][0], ref.PAPER_GAINS["k2"][0]
    assert gamma / m > c3
    s = out["observer_input"][:, 0]
    np.testing.assert_array_equal(s[-5000:], 1.0)
    bound = m * c3
    assert out["gamma_hat"][-1, 0] == pytest.approx(bound, rel=1e-6)
    err_hat = np.abs(out["gamma_hat"][-10_000:, 0] - bound)
    assert np.all(np.diff(err_hat[::1000]) <= 0)
    # The position settles on the fixed point computed above.
    e = (gamma / m - c3) / (mu / m * c1 + c2)
    x2 = -c1 * e
    e1 = (gamma - m * c3 + (mu - m * k2) * x2) / (m * k1)
    dist_to_fixed_point = np.abs(out["pose"][::2000, 0] - e1)
    assert np.all(np.diff(dist_to_fixed_point[3:]) < 0)
    assert out["pose"][-1, 0] == pytest.approx(e1, rel=1e-3)
    assert out["x2_hat"][-1, 0] == pytest.approx(x2, rel=1e-3)


def test_simulate_validation() -> None:
    pos, vel, acc = zeros_reference(3)
    with pytest.raises(ValueError):
        ref.simulate(None, None, 1e-3, pos, vel, acc, mass_error=(-5.0, 0.0, 0.0))
    with pytest.raises(ValueError):
        ref.simulate(None, None, 1e-3, pos, vel, acc, friction_error=(-3.0, 0.0, 0.0))
    with pytest.raises(ValueError):
        ref.simulate(None, None, 1e-3, pos, vel, acc, integrator="euler")
    with pytest.raises(ValueError):
        ref.simulate(None, None, 1e-3, pos, vel, acc, substeps=0)
    with pytest.raises(ValueError):
        ref.simulate(None, None, 1e-3, pos, vel, acc, observer="magic")
    with pytest.raises(ValueError):
        ref.simulate(None, None, 1e-3, pos[:, :2], vel, acc)
