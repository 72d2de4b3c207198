"""The boundary-layer observer (docs/model.md, section 4.2): sat(e / delta) instead of sign(e).

Agreement with the NumPy reference (written from the page), the linear error dynamics inside
the layer (section 4.2's eigenvalues), and the reason for the form: with measurement noise the
disturbance estimate is much less noisy than the sign form's, on two plants, judged on the true
disturbance and the true pose.
"""

from __future__ import annotations

import numpy as np
import pytest
import reference as ref
from hypothesis import given
from hypothesis import strategies as st
from strategies import finite, robots
from test_agreement import (
    FEW,
    MANY,
    assert_agree,
    comparison_horizon,
    evaluate,
    gain_sets,
    rust_gains,
    rust_robot,
    streams,
    trajectories,
    triple,
)

import mecanum_adrc as ma
from mecanum_adrc import _core, profiles
from mecanum_adrc.simulation import PlantWrapper

STATE = ("tau", "x1_hat", "x2_hat", "disturbance")


def band(robot: dict, gains: dict, dt: float, delta: np.ndarray) -> np.ndarray:
    """``h + A delta`` per axis (section 4.2): the |w| inside which s = w / band."""
    m = ref.inertia_matrix(**{k: v for k, v in robot.items() if k != "friction"})
    g = 1.0 + np.array(robot["friction"]) / m * dt
    big_a = 1.0 + np.array(gains["c1"]) * dt + np.array(gains["c2"]) * dt**2 / g
    return np.array(gains["c3"]) * dt**2 / g + big_a * delta


def test_width_is_three_sigma_and_the_option_is_checked():
    assert _core.BOUNDARY_SIGMAS == ref.BOUNDARY_SIGMAS == 3.0
    c = ma.Controller(observer="boundary", noise=(1e-5, 2e-5, 1e-4))
    np.testing.assert_array_equal(c.boundary_width, 3.0 * np.array([1e-5, 2e-5, 1e-4]))
    assert c.observer == "boundary"
    np.testing.assert_array_equal(ma.Controller().boundary_width, np.zeros(3))
    with pytest.raises(ValueError, match="noise"):
        ma.Controller(noise=1e-5)  # the implicit form does not use it
    with pytest.raises(ValueError, match="noise"):
        ma.Controller(observer="boundary", noise=-1e-5)
    with pytest.raises(ValueError, match="observer"):
        ma.Controller(observer="layer")
    # The snapshot carries the form and the noise.
    c.step([1e-5, 0.0, 0.0], [0.0, 0.0, 0.0])
    d = ma.Controller.from_state(c.snapshot())
    np.testing.assert_array_equal(d.boundary_width, c.boundary_width)
    for _ in range(50):
        a, b = c.step([2e-5, -1e-5, 0.0], [0.0] * 3), d.step([2e-5, -1e-5, 0.0], [0.0] * 3)
        np.testing.assert_array_equal(a, b)


@st.composite
def boundary_cases(draw: st.DrawFn) -> dict:
    dt = draw(finite(2e-4, 5e-3))
    return {
        "robot": draw(robots),
        "gains": draw(gain_sets(dt, "implicit")),
        "dt": dt,
        "rejection": draw(st.booleans()),
        "n_steps": draw(st.integers(50, 400)),
        "reference": draw(trajectories()),
        "measurement": draw(trajectories()),
        "declared": draw(triple(1e-7, 1e-3)),
        "noise": draw(st.sampled_from([0.0, 1e-6, 1e-4, 1e-3])),
        "seed": draw(st.integers(0, 2**32 - 1)),
    }


@MANY
@given(boundary_cases())
def test_boundary_steps_agree_with_the_reference(case: dict) -> None:
    """Per step, Rust and the reference give the same tau, estimates and filter input for the
    same measurement stream (tolerance of tests/test_agreement.py; the filter input weighted by
    the band, as the implicit form's by h). Inside the band a difference d of w moves x2 by
    dt C3 d / band <= d g / dt, at most the implicit form's amplification on re-entry, so the
    implicit form's sensitivity horizon (test_agreement.comparison_horizon) bounds it too."""
    dt, n = case["dt"], case["n_steps"]
    pos, vel, acc, y = streams(case)
    rust = ma.Controller(
        rust_robot(case["robot"]), rust_gains(case["gains"]), dt, observer="boundary",
        rejection=case["rejection"], noise=case["declared"],
    )  # fmt: skip
    expected = ref.ReferenceController(
        case["robot"], case["gains"], dt, observer="boundary", rejection=case["rejection"],
        noise=case["declared"],
    )  # fmt: skip
    rust.reset(y[0], None, full=True)
    expected.reset(y[0], None)
    got: dict[str, list[np.ndarray]] = {k: [] for k in (*STATE, "observer_input")}
    want: dict[str, list[np.ndarray]] = {k: [] for k in (*STATE, "observer_input")}
    for k in range(n):
        got["tau"].append(np.array(rust.step(y[k], pos[k], vel[k], acc[k])))
        want["tau"].append(expected.step(y[k], pos[k], vel[k], acc[k]))
        for key in (*STATE[1:], "observer_input"):
            got[key].append(np.array(getattr(rust, key)))
            want[key].append(getattr(expected, key))
    want_s = np.array(want["observer_input"])
    horizon = comparison_horizon(want_s, case["gains"]["c1"], dt, "implicit")
    for key in STATE:
        assert_agree(key, np.array(got[key]), np.array(want[key]), horizon=horizon)
    delta = ref.BOUNDARY_SIGMAS * np.array(case["declared"])
    assert_agree(
        "observer_input", np.array(got["observer_input"]), want_s, horizon=horizon,
        weight=band(case["robot"], case["gains"], dt, delta), scale=float(np.max(np.abs(y))),
    )  # fmt: skip


@FEW
@given(boundary_cases(), st.sampled_from(["rk4", "semi_implicit_euler"]))
def test_boundary_closed_loop_agrees_with_the_reference(case: dict, integrator: str) -> None:
    """The paper plant under a constant disturbance, closed loop, both implementations."""
    dt, n = case["dt"], case["n_steps"]
    pos, vel, acc = evaluate(case["reference"], np.arange(n) * dt)
    force = (3.0, -2.0, 0.1)
    expected = ref.simulate(
        case["robot"], case["gains"], dt, pos, vel, acc, observer="boundary",
        rejection=case["rejection"], noise=case["declared"],
        disturbance=ref.Disturbance.constant(force), integrator=integrator,
    )  # fmt: skip
    ctrl = ma.Controller(
        rust_robot(case["robot"]), rust_gains(case["gains"]), dt, observer="boundary",
        rejection=case["rejection"], noise=case["declared"],
    )  # fmt: skip
    plant = ma.PaperPlant(
        rust_robot(case["robot"]), dt=dt, disturbance=ma.Disturbance.constant(force),
        integrator=integrator,
    )  # fmt: skip
    result = ma.simulate(ctrl, plant, pos, vel, acc)
    for key in ("pose", "velocity", "tau", "gamma_hat", "x1_hat", "x2_hat"):
        assert_agree(key, getattr(result, key), expected[key])


@pytest.mark.parametrize("width", [3e-6, 3e-5, 1.5e-4])
def test_inside_the_layer_the_error_decays_with_the_linear_eigenvalues(width):
    """Section 4.2: inside the layer the observer is backward Euler of the linear observer with
    C2 + C3 / delta, one-period map N^-1, N = [[1 + C1 dt, -dt], [(C2 + C3/delta) dt, g]].
    A frictionless robot (a = 0, g = 1), no feedback (K1 = K2 = 0) and no rejection make the
    force zero; the true robot rests at 0 (noiseless y = 0), so the estimate is the error.
    Its sequence is N^-k x0 and decays at the spectral radius of N^-1."""
    dt = 1e-3
    robot = ma.Robot(friction=(0.0, 0.0, 0.0))
    c1, c2, c3 = 250.0, 15.0, 2.5
    gains = ma.Gains(c1=c1, c2=c2, c3=c3, k1=0.0, k2=0.0)
    ctrl = ma.Controller(robot, gains, dt, observer="boundary", rejection=False, noise=width / 3.0)
    x0 = np.array([0.4 * width, 0.0])
    ctrl.reset([x0[0]] * 3, [0.0] * 3, full=True)
    n = np.array([[1.0 + c1 * dt, -dt], [(c2 + c3 / width) * dt, 1.0]])
    f = np.linalg.inv(n)
    rho = max(abs(np.linalg.eigvals(f)))
    x = x0.copy()
    norms = []
    for k in range(300):
        ctrl.step([0.0] * 3, [0.0] * 3)
        x = f @ x
        assert np.all(np.abs(ctrl.observer_input) < 1.0), k  # inside the layer
        np.testing.assert_allclose(ctrl.x1_hat, x[0], rtol=1e-9, atol=1e-12 * width)
        np.testing.assert_allclose(ctrl.x2_hat, x[1], rtol=1e-9, atol=1e-12 * width / dt)
        norms.append(np.hypot(ctrl.x1_hat[0], ctrl.x2_hat[0] * dt))
        assert np.all(ctrl.last_force == 0.0)
    # The measured decay rate over the last 200 periods is the spectral radius.
    rate = (norms[-1] / norms[99]) ** (1.0 / 200)
    assert rate == pytest.approx(rho, rel=2e-2)
    assert rho < 1.0


class NoisyPaperPlant(PlantWrapper):
    """The paper plant (a core PaperPlant) with Gaussian pose noise: a PlantProtocol."""

    def __init__(self, sigma: np.ndarray, seed: int, **kw: object) -> None:
        super().__init__(ma.PaperPlant(**kw))
        self.sigma = np.asarray(sigma, dtype=float)
        self.seed = seed
        self.rng = np.random.default_rng(seed)

    def reset(self, q0, v0):
        self.rng = np.random.default_rng(self.seed)
        super().reset(q0, v0)

    def measure(self):
        return self.inner.pose + self.sigma * self.rng.normal(size=3)


def noisy_run(observer: str, sigma: float, plant: str):
    """The diagonal S-curve (0.5 m on x and y in 3 s) at Gains.from_bandwidth(20, 1) with
    200 rad/s cut-offs, pose noise sigma on x, y and 10 sigma (rad) on theta."""
    sig = np.array([sigma, sigma, 10.0 * sigma])
    gains = ma.Gains.from_bandwidth(20.0, 1.0, cutoff=200.0)
    kw = {"noise": sig} if observer == "boundary" else {}
    ctrl = ma.Controller(gains=gains, observer=observer, **kw)
    if plant == "wheeled":
        sensors = ma.Sensors(
            source="tracker", tracker_noise=sigma, imu_noise=10.0 * sigma, imu_bias=0.0,
            encoder_counts=2**30, speed_window=1,
        )  # fmt: skip
        p = ma.WheeledPlant(sensors=sensors, seed=1)
    else:
        p = NoisyPaperPlant(
            sig, 1, mass_error=(0.5, 0.5, 0.01), disturbance=ma.Disturbance.sine(
                (3.0, 2.0, 0.1), (2.0, 3.0, 1.0)
            )
        )  # fmt: skip
    prof = profiles.make("cubic", [0.0, 0.0, 0.0], [0.5, 0.5, 0.0], duration=3.0)
    r = ma.simulate(ctrl, p, prof, t_end=4.0)
    late = slice(500, None)  # after the first 0.5 s
    gamma_err = np.sqrt(np.mean((r.gamma_hat - r.gamma)[late] ** 2, axis=0))
    pose_rmse = np.sqrt(np.mean(np.sum((r.pose - r.pos_ref)[:, :2] ** 2, axis=1)))
    return gamma_err, pose_rmse


@pytest.mark.parametrize("plant", ["wheeled", "paper"])
@pytest.mark.parametrize("sigma", [1e-5, 5e-5])
def test_noise_is_kept_out_of_the_disturbance_estimate(plant, sigma):
    """With 10-50 µm of pose noise the sign term saturates on most periods and the estimate
    becomes noise; the layer keeps the observer linear: the RMS error of Gamma_hat against the
    true Gamma is at most 0.6 times the sign form's on x and y, and the tracking error of the
    true pose is not worse."""
    g_sign, rmse_sign = noisy_run("implicit", sigma, plant)
    g_layer, rmse_layer = noisy_run("boundary", sigma, plant)
    assert np.all(g_layer[:2] <= 0.6 * g_sign[:2]), (g_layer, g_sign)
    assert rmse_layer <= rmse_sign, (rmse_layer, rmse_sign)


def test_config_and_cli_select_the_boundary_observer(tmp_path):
    """``[controller] observer = "boundary"`` with ``noise``, and ``latency``; the CLI's
    --declared-noise and --latency."""
    import json
    import subprocess
    import sys

    from mecanum_adrc import config

    cfg = config.from_dict({"controller": {"observer": "boundary", "noise": [1e-5, 1e-5, 1e-4]}})
    c = cfg.make_controller()
    np.testing.assert_allclose(c.boundary_width, [3e-5, 3e-5, 3e-4])
    assert cfg.to_dict()["controller"]["noise"] == [1e-5, 1e-5, 1e-4]
    assert "noise" not in config.default_config().to_dict()["controller"]
    with pytest.raises(ValueError, match="noise"):
        config.from_dict({"controller": {"noise": 1e-5}})  # implicit: not used
    js = tmp_path / "out.json"
    args = ["compare", "--profiles", "cubic", "--duration", "1", "--settle", "0.2",
            "--observer", "boundary", "--declared-noise", "1e-5", "1e-5", "1e-4", "--latency", "2",
            "--torque-limit", "1.5",
            "--json", str(js), "--quiet"]  # fmt: skip
    subprocess.run([sys.executable, "-m", "mecanum_adrc", *args], check=True)
    got = json.loads(js.read_text())["config"]["controller"]
    assert got["observer"] == "boundary" and got["noise"] == [1e-5, 1e-5, 1e-4]
    assert got["latency"] == 2  # docs/model.md 6.1, tests/test_latency.py
    assert got["torque_limit"] == 1.5  # docs/model.md 6.2, tests/test_windup.py
    assert config.from_dict({"controller": {"latency": 3}}).make_controller().latency == 3
    with pytest.raises(ValueError, match="latency"):
        config.from_dict({"controller": {"latency": 100}})
