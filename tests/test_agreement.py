"""Property tests: the Rust core agrees with the independent NumPy reference.

``tests/reference.py`` is written from ``docs/model.md`` alone; these tests drive it and the
compiled extension with the same random robots, gains, periods, references, disturbances, model
errors, observers and integrators, and require agreement for every recorded quantity at every
step.

Tolerance, everywhere in this file: for each compared array ``a`` (one recorded quantity over the
whole run), ``|rust - ref| <= 1e-9 * max(1, max |ref|)`` element-wise, the scale being that
array's largest magnitude in the reference. Two refinements, both forced by the conditioning of
the implicit observer (section 4.1 of the page), not by a looser demand:

- ``observer_input`` of the implicit observer is compared as ``h s`` with ``h = C3 dt^2 / g``
  against the pose scale ``1e-9 * max(1, max |pose|)``. In the sliding branch ``s = w / h`` is a
  quotient of a difference of positions by ``h`` (1e-8 to 1e-4 m), so one rounding unit of a
  position moves ``s`` by ``eps |y| / h``, up to ~1e-8: no two implementations that are not
  bit-identical can agree on ``s`` itself to 1e-9. A wrong branch or a wrong sign is still a
  difference of at least ``h``, far above the tolerance.
- Per axis, only the steps before the *sensitivity horizon* (:func:`comparison_horizon`) are
  compared. Each time the implicit observer re-enters the sliding branch after ``m`` saturated
  steps, a position-estimate difference ``d`` becomes a velocity-estimate difference ``d / dt``,
  and the saturated steps turn a velocity difference ``v`` into ``d <= v dt min(m, 1/(C1 dt))``:
  differences are amplified by up to ``min(m, 1/(C1 dt))`` (<= 100 here) per re-entry. Where the
  observer keeps leaving and re-entering the sliding set (saturation beyond the C3 bound, with
  the error crossing zero), rounding differences grow geometrically, so comparisons stop once the
  accumulated amplification exceeds 1e3. Runs that stay in (or never reach) the sliding regime,
  and every explicit-observer run, are compared over every step; the fixed 10,000-step paper case
  requires the full horizon.

These imports are deliberately unconditional: without the compiled extension the module fails
(it does not skip).
"""

from __future__ import annotations

import math

import numpy as np
import reference as ref
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from strategies import finite, robots

import mecanum_adrc as ma

RTOL = 1e-9

RECORDED = (
    "time",
    "pose",
    "velocity",
    "pos_ref",
    "vel_ref",
    "acc_ref",
    "tau",
    "gamma",
    "gamma_hat",
    "x1_hat",
    "x2_hat",
    "observer_input",
)
CONTROLLER_STATE = ("tau", "x1_hat", "x2_hat", "disturbance", "observer_input")

# Per-example cost is dominated by the Python reference loop; scale the example counts of the
# expensive tests from the active profile (conftest.py): fast -> 25, slow -> 500.
_N = settings.default.max_examples
MANY = settings(max_examples=_N, suppress_health_check=[HealthCheck.too_slow])
FEW = settings(max_examples=max(10, _N // 5), suppress_health_check=[HealthCheck.too_slow])


AMPLIFICATION_LIMIT = 1e3


def comparison_horizon(
    s: np.ndarray, c1: tuple[float, ...], dt: float, observer: str
) -> np.ndarray:
    """Per axis, the number of leading steps compared (module docstring).

    ``s`` is the reference's ``observer_input`` (N, 3). For the implicit observer, a step with
    ``|s| = 1`` is saturated (``s = sign(w)``), one with ``|s| < 1`` is in the sliding branch; each
    re-entry into the sliding branch after ``m`` saturated steps multiplies the amplification by
    ``max(1, min(m, 1 / (C1 dt)))``; the horizon is the first step where it exceeds 1e3.
    """
    n = s.shape[0]
    horizon = np.full(3, n)
    if observer != "implicit":
        return horizon
    for i in range(3):
        cap = max(1.0, 1.0 / (c1[i] * dt))
        amplification, saturated = 1.0, 0
        for k in range(n):
            if abs(s[k, i]) == 1.0:
                saturated += 1
                continue
            if saturated:
                amplification *= max(1.0, min(float(saturated), cap))
                saturated = 0
            if amplification > AMPLIFICATION_LIMIT:
                horizon[i] = k
                break
    return horizon


def sign_term_weight(robot: dict, gains: dict, dt: float, observer: str) -> np.ndarray:
    """``h = C3 dt^2 / (1 + a dt)`` per axis for the implicit observer (1 for the explicit)."""
    if observer != "implicit":
        return np.ones(3)
    m = ref.inertia_matrix(**{k: v for k, v in robot.items() if k != "friction"})
    g = 1.0 + np.array(robot["friction"]) / m * dt
    return np.array(gains["c3"]) * dt**2 / g


def assert_agree(
    name: str,
    rust: np.ndarray,
    expected: np.ndarray,
    *,
    horizon: np.ndarray | None = None,
    weight: np.ndarray | None = None,
    scale: float | None = None,
) -> None:
    """|rust - ref| <= 1e-9 * max(1, max |ref|) element-wise; reports the first bad step.

    ``horizon`` (3,) limits the compared steps per axis; ``weight`` (3,) multiplies both arrays
    per axis before comparing; ``scale`` replaces ``max |ref|`` (of the weighted array).
    """
    rust = np.asarray(rust, dtype=float)
    expected = np.asarray(expected, dtype=float)
    assert rust.shape == expected.shape, f"{name}: shape {rust.shape} != {expected.shape}"
    if weight is not None:
        rust = rust * weight
        expected = expected * weight
    if scale is None:
        scale = float(np.max(np.abs(expected), initial=0.0))
    allowed = RTOL * max(1.0, scale)
    diff = np.abs(rust - expected)
    bad = ~(diff <= allowed)  # also catches NaN
    if horizon is not None and expected.ndim == 2:
        bad &= np.arange(expected.shape[0])[:, None] < horizon[None, :]
    if np.any(bad):
        step = int(np.argwhere(bad)[0][0])
        raise AssertionError(
            f"{name}: {int(bad.sum())} elements differ; first at step {step}: "
            f"rust={rust[step]!r} ref={expected[step]!r}; max |diff| = {np.nanmax(diff):.3e}, "
            f"allowed {allowed:.3e} (weight {weight}, horizon {horizon})"
        )


# ------------------------------------------------------------------------------------------
# Strategies
# ------------------------------------------------------------------------------------------


def triple(lo: float, hi: float) -> st.SearchStrategy[tuple[float, float, float]]:
    return st.tuples(finite(lo, hi), finite(lo, hi), finite(lo, hi))


dts = finite(2e-4, 5e-3)
observers = st.sampled_from(["implicit", "explicit"])
integrators = st.sampled_from(["rk4", "semi_implicit_euler"])


@st.composite
def gain_sets(draw: st.DrawFn, dt: float, observer: str) -> dict[str, tuple[float, ...]]:
    """C1 50-500 (forward Euler needs C1 dt <= 1 to be stable), C2 1-50, C3 0.5-20, cut-offs
    5-100 rad/s (< pi/dt), K1 = wn^2 and K2 = 2 zeta wn with wn 1-20 rad/s, zeta 0.5-1.5."""
    c1_hi = 500.0 if observer == "implicit" else min(500.0, 1.0 / dt)
    wn = np.array(draw(triple(1.0, 20.0)))
    zeta = np.array(draw(triple(0.5, 1.5)))
    k1, k2 = ref.feedback_gains(wn, zeta)
    cutoff = draw(triple(5.0, 100.0))
    assert max(cutoff) < math.pi / dt
    return {
        "c1": draw(triple(50.0, c1_hi)),
        "c2": draw(triple(1.0, 50.0)),
        "c3": draw(triple(0.5, 20.0)),
        "cutoff": cutoff,
        "k1": tuple(float(v) for v in k1),
        "k2": tuple(float(v) for v in k2),
    }


@st.composite
def trajectories(draw: st.DrawFn) -> dict[str, np.ndarray]:
    """Per axis p0 + v t + sum_i A_i sin(w_i t + phi_i), with the analytic derivatives."""
    n_sines = draw(st.integers(0, 3))

    def rows(lo: float, hi: float) -> np.ndarray:
        values = draw(st.lists(triple(lo, hi), min_size=n_sines, max_size=n_sines))
        return np.array(values, dtype=float).reshape(n_sines, 3)

    return {
        "p0": np.array(draw(triple(-1.0, 1.0))),
        "v": np.array(draw(triple(-0.5, 0.5))),
        "amp": rows(-0.5, 0.5),
        "omega": rows(0.1, 10.0),
        "phase": rows(-3.2, 3.2),
    }


def evaluate(traj: dict[str, np.ndarray], t: np.ndarray) -> tuple[np.ndarray, ...]:
    """pos, vel, acc (each (N, 3)) of a trajectory at times t (N,)."""
    t = t[:, None]
    pos = traj["p0"] + traj["v"] * t
    vel = np.broadcast_to(traj["v"], pos.shape).copy()
    acc = np.zeros_like(pos)
    for i in range(traj["amp"].shape[0]):
        a, w, p = traj["amp"][i], traj["omega"][i], traj["phase"][i]
        pos = pos + a * np.sin(w * t + p)
        vel = vel + a * w * np.cos(w * t + p)
        acc = acc - a * w**2 * np.sin(w * t + p)
    return np.ascontiguousarray(pos), np.ascontiguousarray(vel), np.ascontiguousarray(acc)


@st.composite
def disturbances(
    draw: st.DrawFn, dt: float, substeps: int, n_steps: int
) -> tuple[str, tuple[object, ...]]:
    """(kind, args) of one of the five kinds; forces up to 30 N (x, y) and 1 N m (theta)."""
    kind = draw(st.sampled_from(["none", "constant", "step", "sine", "samples"]))
    lim = np.array([30.0, 30.0, 1.0])
    if kind == "none":
        return kind, ()
    if kind == "constant":
        return kind, (tuple(float(v) for v in np.array(draw(triple(-1.0, 1.0))) * lim),)
    if kind == "step":
        # A step time inside period k_s, kept away from the sub-step stage times
        # k dt + j h and k dt + j h + h/2 (h = dt / substeps), where the two implementations'
        # floating-point stage times could legitimately round to either side.
        k_s = draw(st.integers(0, n_steps))
        frac = draw(finite(0.0, 1.0))
        u = frac * 2 * substeps  # in units of h/2
        if abs(u - round(u)) < 0.05:
            u = round(u) + 0.5
        time = (k_s + u / (2 * substeps)) * dt
        value = tuple(float(v) for v in np.array(draw(triple(-1.0, 1.0))) * lim)
        return kind, (time, value)
    if kind == "sine":
        amplitude = tuple(float(v) for v in np.array(draw(triple(-1.0, 1.0))) * lim)
        return kind, (amplitude, draw(triple(0.0, 50.0)), draw(triple(-3.2, 3.2)))
    # samples: fewer or more rows than steps (the last row is held after the end)
    n_rows = draw(st.integers(1, n_steps + 5))
    seed = draw(st.integers(0, 2**32 - 1))
    table = np.random.default_rng(seed).uniform(-1.0, 1.0, (n_rows, 3)) * lim
    return kind, (table,)


def make_disturbances(spec: tuple[str, tuple[object, ...]]) -> tuple[object, ref.Disturbance]:
    kind, args = spec
    return getattr(ma.Disturbance, kind)(*args), getattr(ref.Disturbance, kind)(*args)


def rust_robot(robot: dict) -> ma.Robot:
    return ma.Robot(**robot)


def rust_gains(gains: dict) -> ma.Gains:
    return ma.Gains(**gains)


@st.composite
def closed_loop_cases(draw: st.DrawFn, min_steps: int, max_steps: int) -> dict:
    dt = draw(dts)
    observer = draw(observers)
    robot = draw(robots)
    m = ref.inertia_matrix(**{k: v for k, v in robot.items() if k != "friction"})
    mu = np.array(robot["friction"])
    substeps = draw(st.integers(1, 20))
    n_steps = draw(st.integers(min_steps, max_steps))
    if draw(st.booleans()):
        mass_error = tuple(float(v) for v in np.array(draw(triple(-0.5, 1.0))) * m)
        friction_error = tuple(float(v) for v in np.array(draw(triple(-1.0, 1.0))) * mu)
    else:
        mass_error = friction_error = (0.0, 0.0, 0.0)
    q0 = draw(st.none() | triple(-0.2, 0.2))
    return {
        "robot": robot,
        "gains": draw(gain_sets(dt, observer)),
        "dt": dt,
        "observer": observer,
        "rejection": draw(st.booleans()),
        "integrator": draw(integrators),
        "substeps": substeps,
        "n_steps": n_steps,
        "trajectory": draw(trajectories()),
        "disturbance": draw(disturbances(dt, substeps, n_steps)),
        "mass_error": mass_error,
        "friction_error": friction_error,
        "q0_offset": q0,
    }


def run_both(case: dict) -> tuple[object, dict[str, np.ndarray]]:
    dt = case["dt"]
    t = np.arange(case["n_steps"]) * dt
    pos, vel, acc = evaluate(case["trajectory"], t)
    q0 = None if case["q0_offset"] is None else pos[0] + np.array(case["q0_offset"])
    rust_dist, ref_dist = make_disturbances(case["disturbance"])

    expected = ref.simulate(
        case["robot"], case["gains"], dt, pos, vel, acc, observer=case["observer"],
        rejection=case["rejection"], mass_error=case["mass_error"],
        friction_error=case["friction_error"], disturbance=ref_dist,
        integrator=case["integrator"], substeps=case["substeps"], q0=q0,
    )  # fmt: skip
    # Keep to runs that stay bounded (a few random gain sets are not stable at coarse dt).
    assume(all(np.all(np.isfinite(v)) for v in expected.values()))
    assume(np.max(np.abs(expected["pose"])) < 1e4)

    controller = ma.Controller(
        rust_robot(case["robot"]), rust_gains(case["gains"]), dt, observer=case["observer"],
        rejection=case["rejection"],
    )  # fmt: skip
    plant = ma.PaperPlant(
        rust_robot(case["robot"]), dt=dt, mass_error=case["mass_error"],
        friction_error=case["friction_error"], disturbance=rust_dist,
        integrator=case["integrator"], substeps=case["substeps"],
    )  # fmt: skip
    result = ma.simulate(controller, plant, pos, vel, acc, q0=q0)
    return result, expected


def check_simulation(case: dict, result: object, expected: dict[str, np.ndarray]) -> np.ndarray:
    """Compare every recorded array; returns the horizon used."""
    dt, observer = case["dt"], case["observer"]
    horizon = comparison_horizon(expected["observer_input"], case["gains"]["c1"], dt, observer)
    if np.any(horizon < len(expected["time"])):
        event("comparison horizon shortened by re-entries into the sliding branch")
    for key in RECORDED:
        if key == "observer_input":
            assert_agree(
                key, result.observer_input, expected[key], horizon=horizon,
                weight=sign_term_weight(case["robot"], case["gains"], dt, observer),
                scale=float(np.max(np.abs(expected["pose"]))),
            )  # fmt: skip
        else:
            assert_agree(key, getattr(result, key), expected[key], horizon=horizon)
    return horizon


# ------------------------------------------------------------------------------------------
# (a) Controller.step, fed the same measurement stream
# ------------------------------------------------------------------------------------------


@st.composite
def controller_cases(draw: st.DrawFn) -> dict:
    dt = draw(dts)
    observer = draw(observers)
    return {
        "robot": draw(robots),
        "gains": draw(gain_sets(dt, observer)),
        "dt": dt,
        "observer": observer,
        "rejection": draw(st.booleans()),
        "n_steps": draw(st.integers(50, 500)),
        "reference": draw(trajectories()),
        "measurement": draw(trajectories()),
        "noise": draw(st.sampled_from([0.0, 1e-6, 1e-3])),
        "seed": draw(st.integers(0, 2**32 - 1)),
        "reset_at": draw(st.none() | st.integers(1, 49)),
        "reset_state": (draw(triple(-1.0, 1.0)), draw(st.none() | triple(-1.0, 1.0))),
    }


def streams(case: dict) -> tuple[np.ndarray, ...]:
    """The reference (pos, vel, acc) and the measurement stream y (a smooth trajectory plus
    optional Gaussian noise) of a controller case, each (N, 3)."""
    t = np.arange(case["n_steps"]) * case["dt"]
    pos, vel, acc = evaluate(case["reference"], t)
    y = evaluate(case["measurement"], t)[0]
    if case["noise"] > 0:
        y = y + np.random.default_rng(case["seed"]).normal(0.0, case["noise"], y.shape)
    return pos, vel, acc, y


@MANY
@given(controller_cases())
def test_controller_steps_agree(case: dict) -> None:
    """Per step, Rust ``Controller.step`` and ``ReferenceController.step`` return the same tau
    and leave the same x1_hat, x2_hat, disturbance and observer_input, for a measurement stream
    (a smooth trajectory plus optional noise, not the plant) that is the same for both; with an
    optional reset part-way. Tolerance: module docstring (per array over the run)."""
    dt, n = case["dt"], case["n_steps"]
    pos, vel, acc, y = streams(case)

    rust = ma.Controller(
        rust_robot(case["robot"]), rust_gains(case["gains"]), dt, observer=case["observer"],
        rejection=case["rejection"],
    )  # fmt: skip
    expected = ref.ReferenceController(
        case["robot"], case["gains"], dt, observer=case["observer"], rejection=case["rejection"]
    )
    rust.reset(y[0], None, full=True)
    expected.reset(y[0], None)
    got: dict[str, list[np.ndarray]] = {k: [] for k in CONTROLLER_STATE}
    want: dict[str, list[np.ndarray]] = {k: [] for k in CONTROLLER_STATE}
    for k in range(n):
        if k == case["reset_at"]:
            y0, v0 = case["reset_state"]
            rust.reset(np.array(y0), None if v0 is None else np.array(v0), full=True)
            expected.reset(y0, v0)
        got["tau"].append(np.array(rust.step(y[k], pos[k], vel[k], acc[k])))
        want["tau"].append(expected.step(y[k], pos[k], vel[k], acc[k]))
        for key in CONTROLLER_STATE[1:]:
            got[key].append(np.array(getattr(rust, key)))
            want[key].append(getattr(expected, key))
    want_s = np.array(want["observer_input"])
    horizon = comparison_horizon(want_s, case["gains"]["c1"], dt, case["observer"])
    if np.any(horizon < n):
        event("comparison horizon shortened by re-entries into the sliding branch")
    for key in CONTROLLER_STATE[:-1]:
        assert_agree(key, np.array(got[key]), np.array(want[key]), horizon=horizon)
    assert_agree(
        "observer_input", np.array(got["observer_input"]), want_s, horizon=horizon,
        weight=sign_term_weight(case["robot"], case["gains"], dt, case["observer"]),
        scale=float(np.max(np.abs(y))),
    )  # fmt: skip


# ------------------------------------------------------------------------------------------
# (b) Closed-loop simulation
# ------------------------------------------------------------------------------------------


@MANY
@given(closed_loop_cases(min_steps=1, max_steps=2000))
def test_simulation_agrees_short_runs(case: dict) -> None:
    """Rust ``simulate`` and ``reference.simulate`` agree for every recorded array at every step
    (random robot, gains, dt, reference, disturbance of each kind, model errors, both observers,
    both integrators, 1-20 sub-steps). Tolerance: module docstring."""
    result, expected = run_both(case)
    check_simulation(case, result, expected)


@FEW
@given(closed_loop_cases(min_steps=10_000, max_steps=12_000))
def test_simulation_agrees_long_runs(case: dict) -> None:
    """As the short-run test, over 10,000-12,000 steps. Tolerance: module docstring,
    |rust - ref| <= 1e-9 * max(1, max |ref|) per array, element-wise."""
    result, expected = run_both(case)
    assert len(expected["time"]) >= 10_000
    check_simulation(case, result, expected)


@settings(max_examples=1)
@given(st.just(None))
def test_simulation_agrees_long_paper_case(_: None) -> None:
    """A fixed 10,000-step case with the paper's parameters: the defaults of both sides (which
    must coincide), the implicit observer, a step disturbance switching exactly on the control
    grid (t = 4000 dt, where the sub-step start time k dt + j h with j = 0 is exact), RK4 with 10
    sub-steps. Tolerance: module docstring."""
    dt, n = 1e-3, 10_000
    t = np.arange(n) * dt
    traj = {
        "p0": np.zeros(3),
        "v": np.array([0.05, -0.02, 0.01]),
        "amp": np.array([[0.3, 0.2, 0.5]]),
        "omega": np.array([[0.7, 1.1, 0.4]]),
        "phase": np.array([[0.0, 1.0, -0.5]]),
    }
    pos, vel, acc = evaluate(traj, t)
    value = (5.0, -4.0, 0.2)
    expected = ref.simulate(
        ref.DEFAULT_ROBOT, ref.DEFAULT_GAINS, dt, pos, vel, acc,
        disturbance=ref.Disturbance.step(4000 * dt, value), mass_error=(0.5, 0.5, 0.01),
        friction_error=(1.0, 1.0, 0.05),
    )  # fmt: skip
    plant = ma.PaperPlant(
        ma.Robot(), dt=dt, mass_error=(0.5, 0.5, 0.01), friction_error=(1.0, 1.0, 0.05),
        disturbance=ma.Disturbance.step(4000 * dt, value),
    )  # fmt: skip
    result = ma.simulate(ma.Controller(), plant, pos, vel, acc)
    case = {
        "robot": ref.DEFAULT_ROBOT, "gains": ref.DEFAULT_GAINS, "dt": dt, "observer": "implicit"
    }  # fmt: skip
    horizon = check_simulation(case, result, expected)
    np.testing.assert_array_equal(horizon, n)  # every step of every axis compared


def test_default_robot_and_gains_agree() -> None:
    """The Rust defaults are the page's (section 1 with Ip and Iw from their formulas, paper
    gains, K1 = 25, K2 = 10, dt = 1 ms)."""
    robot = ma.Robot()
    for key, value in ref.DEFAULT_ROBOT.items():
        assert_agree(f"Robot.{key}", np.asarray(getattr(robot, key)), np.asarray(value))
    expected_m = ref.inertia_matrix(
        **{k: v for k, v in ref.DEFAULT_ROBOT.items() if k != "friction"}
    )
    assert_agree("Robot.inertia", robot.inertia, expected_m)
    gains = ma.Gains()
    for key, value in ref.DEFAULT_GAINS.items():
        assert_agree(f"Gains.{key}", np.asarray(getattr(gains, key)), np.asarray(value))
    assert ma.Controller().dt == ref.DEFAULT_DT


@MANY
@given(dts, triple(5.0, 100.0))
def test_butterworth_coefficients_agree(dt: float, cutoff: tuple[float, float, float]) -> None:
    """Rust ``Butterworth.coefficients`` (3 x 5) matches section 5. Tolerance: module docstring."""
    expected = np.array(ref.butterworth_coefficients(np.array(cutoff), dt)).T
    assert_agree("coefficients", ma.Butterworth(cutoff, dt).coefficients, expected)


@MANY
@given(robots, finite(-10.0, 10.0), triple(-100.0, 100.0), triple(-5.0, 5.0))
def test_kinematics_agree(
    robot: dict, theta: float, force: tuple[float, ...], twist: tuple[float, ...]
) -> None:
    """Rust ``Kinematics`` matches section 2. Tolerance: module docstring."""
    kin = ma.Kinematics(rust_robot(robot))
    r, d = robot["wheel_radius"], robot["d1"] + robot["d2"]
    assert_agree("jacobian", kin.jacobian, ref.jacobian(d))
    assert_agree("pseudo_inverse", kin.pseudo_inverse, ref.pseudo_inverse(r, d))
    assert_agree("rotation", ma.Kinematics.rotation(theta), ref.rotation(theta))
    rates = ref.wheel_rates(np.array(twist), r, d)
    assert_agree("wheel_rates", kin.wheel_rates(np.array(twist)), rates)
    assert_agree("body_twist", kin.body_twist(rates), ref.body_twist(rates, r, d))
    torques = ref.wheel_torques(np.array(force), theta, r, d)
    assert_agree("wheel_torques", kin.wheel_torques(np.array(force), theta), torques)
    assert_agree(
        "generalized_force",
        kin.generalized_force(torques, theta),
        ref.generalized_force(torques, theta, r, d),
    )


def test_reset_restores_a_fresh_controller() -> None:
    """Section 4.1: after ``reset(y0, v0, full=True)`` (the reference's ``reset``) the state
    is ``xh1 = y0``, ``xh2 = v0`` (0 if omitted), the filter at rest and the stored previous
    force, innovation and sign 0, so a used controller behaves, step for step, like a fresh one
    reset the same way (and like the reference). Tolerance: module docstring."""
    dt, n = 1e-3, 200
    t = np.arange(n) * dt
    y = np.stack([0.1 * np.sin(3 * t), 0.05 * t, 0.2 * np.cos(2 * t)], axis=1)
    pos = np.zeros((n, 3))
    for observer in ("implicit", "explicit"):
        for v0 in (None, np.array([0.3, -0.2, 0.1])):
            used = ma.Controller(dt=dt, observer=observer)
            used.reset(y[0], np.array([1.0, 2.0, 3.0]), full=True)
            for k in range(20):
                used.step(y[k] + 0.01, pos[k], pos[k], pos[k])
            fresh = ma.Controller(dt=dt, observer=observer)
            expected = ref.ReferenceController(None, None, dt, observer=observer)
            for c in (used, fresh):
                c.reset(y[0], v0, full=True)  # full: back to the constructed state
            expected.reset(y[0], v0)
            np.testing.assert_array_equal(used.x1_hat, y[0])
            np.testing.assert_array_equal(used.x2_hat, np.zeros(3) if v0 is None else v0)
            rows = {"used": [], "fresh": [], "ref": []}
            for k in range(n):
                for name, c in (("used", used), ("fresh", fresh), ("ref", expected)):
                    tau = c.step(y[k], pos[k], pos[k], pos[k])
                    rows[name].append(np.concatenate([tau, c.disturbance, c.x2_hat]))
            label = f"{observer}, v0={v0}"
            assert_agree(
                f"used vs fresh ({label})", np.array(rows["used"]), np.array(rows["fresh"])
            )
            assert_agree(f"fresh vs ref ({label})", np.array(rows["fresh"]), np.array(rows["ref"]))
