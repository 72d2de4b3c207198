"""The wheel-level plant (docs/plant.md): no-slip limit, top speed, slip threshold, sensors,
validation. Expected numbers are computed here from the model's equations."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from mecanum_adrc import (
    Contact,
    Controller,
    InvalidParameterError,
    Motor,
    Multipliers,
    PaperPlant,
    Robot,
    Sensors,
    simulate,
)
from mecanum_adrc import WheeledPlant as _WheeledPlant
from mecanum_adrc.exceptions import InvalidTypeError

DT = 1e-3
ROBOT = Robot()


def _legacy_contact(**kw) -> Contact:
    """The first model's contact (no rolling resistance, no ripple), on which the numbers of
    docs/plant.md sections 5-7 were derived."""
    return Contact(rolling_resistance=0.0, roller_resistance=0.0, ripple=0.0, **kw)


def WheeledPlant(*args, **kw):  # noqa: N802 (stands in for the class)
    """The plant of the first model: ideal rollers, the full nominal friction compensated."""
    kw.setdefault("contact", Contact.ideal_rollers())
    kw.setdefault("compensation_fraction", 1.0)
    return _WheeledPlant(*args, **kw)


def quintic(n: int, t_move: float, goal: list[float]):
    """Rest-to-rest quintic from 0 to ``goal`` in ``t_move`` s, then held; (N, 3) arrays."""
    u = np.minimum(np.arange(n) * DT / t_move, 1.0)[:, None]
    g = np.asarray(goal)[None, :]
    pos = g * u**3 * (10 - 15 * u + 6 * u**2)
    vel = g * 30 * u**2 * (1 - u) ** 2 / t_move
    acc = g * 60 * u * (1 - u) * (1 - 2 * u) / t_move**2
    return pos, vel, acc


def equivalent(motor: Motor, contact: Contact, window: int):
    """No-slip M and mu of eq. 9 from the parameters (docs/plant.md, 5): wheel inertia
    Iw + eta G^2 J_r plus the speed-estimate lag c (W + 1) dt / 2, c = eta G^2 (Kt Ke / R + b)."""
    g2 = motor.efficiency * motor.gear_ratio**2
    c = g2 * (motor.torque_constant * motor.back_emf_constant / motor.resistance)
    c += g2 * motor.viscous_friction
    iw = ROBOT.wheel_inertia + g2 * motor.rotor_inertia + c * (window + 1) * DT / 2
    r2 = ROBOT.wheel_radius**2
    m = np.array(
        [
            ROBOT.mass + 4 * iw / r2,
            ROBOT.mass + 4 * iw / r2,
            ROBOT.platform_inertia + 4 * ROBOT.d**2 * iw / r2,
        ]
    )
    cr = contact.roller_damping
    mu = np.array([0.0, 8 * cr, 8 * cr * ROBOT.d1**2])
    return m, mu


def test_no_slip_limit_matches_eq9_with_equivalent_m_and_mu():
    """Generous friction, ideal sensors, a motor without Coulomb friction: the wheeled plant
    under the loop (rejection off, so that the tracking error shows the inertia) agrees with
    eq. 9 with the equivalent M and mu to 0.5 % of its difference from the nominal model."""
    motor = Motor(coulomb_friction=0.0)
    contact = _legacy_contact(friction=10.0)
    wheeled = WheeledPlant(motor=motor, contact=contact, sensors=Sensors.ideal(), substeps=20)
    m_eq, mu_eq = equivalent(motor, contact, 1)
    np.testing.assert_allclose(wheeled.equivalent_inertia, m_eq, rtol=1e-12)
    np.testing.assert_allclose(wheeled.equivalent_friction, mu_eq, atol=1e-15)
    ideal = PaperPlant(mass_error=m_eq - ROBOT.inertia, friction_error=mu_eq - ROBOT.friction)
    ctrl = Controller(rejection=False)
    pos, vel, acc = quintic(3000, 2.0, [-0.2, 0.2, 0.0])
    rw = simulate(ctrl, wheeled, pos, vel, acc)
    ri = simulate(ctrl, ideal, pos, vel, acc)
    rn = simulate(ctrl, PaperPlant(), pos, vel, acc)
    d_eq = np.abs(rw.pose - ri.pose).max(axis=0)
    d_nom = np.abs(rw.pose - rn.pose).max(axis=0)
    assert np.all(d_eq[:2] < 0.005 * d_nom[:2]), (d_eq, d_nom)
    assert np.all(d_eq[:2] < 1e-5)
    assert rw.wheel_slip is not None and rw.wheel_slip.shape == (3000, 4)
    assert np.abs(rw.wheel_slip).max() < 1e-3 * contact.slip_velocity * 100


def test_top_speed_under_the_voltage_limit():
    """At V_b = 12 V (the rated voltage) and no load the wheels turn at the datasheet's 220 rpm:
    straight along x the robot's top speed is 0.030 * 220 * 2 pi / 60 = 0.6912 m/s."""
    expected = ROBOT.wheel_radius * 220 * 2 * math.pi / 60
    plant = WheeledPlant()
    assert plant.top_speed == pytest.approx(expected, rel=1e-12)
    for _ in range(1500):
        plant.advance_voltages([12.0] * 4)
    assert plant.velocity[0] == pytest.approx(expected, rel=1e-6)
    # At 9 V from the motor constants: w = (Kt V / R - tau_c) / (G (Kt Ke / R + b)).
    m = plant.motor
    w9 = (m.torque_constant * 9 / m.resistance - m.coulomb_friction) / (
        m.gear_ratio * (m.torque_constant * m.back_emf_constant / m.resistance + m.viscous_friction)
    )
    low = WheeledPlant(battery_voltage=9.0)
    assert low.top_speed == pytest.approx(ROBOT.wheel_radius * w9, rel=1e-12)


def test_saturation_through_the_loop():
    """A far step along x: the controller asks for more than the motors give, the voltages sit
    at +-V_b, the speed levels off at the top speed, and the applied force is reported."""
    n = 2000
    pos = np.tile([5.0, 0.0, 0.0], (n, 1))
    plant = WheeledPlant(
        sensors=Sensors.ideal(), contact=_legacy_contact(friction=10.0), substeps=20
    )
    res = simulate(Controller(), plant, pos, q0=[0.0, 0.0, 0.0])
    assert res.wheel_voltage is not None and res.wheel_current is not None
    assert res.wheel_voltage.shape == (n, 4)
    assert np.abs(res.wheel_voltage).max() == pytest.approx(12.0)
    assert res.velocity[-1, 0] == pytest.approx(plant.top_speed, rel=1e-3)
    assert np.all(res.applied[-100:, 0] < 0.1 * res.tau[-100:, 0])
    # PaperPlant has no wheels.
    assert simulate(Controller(), PaperPlant(), pos[:10]).wheel_voltage is None


def push(plant: WheeledPlant, accel: float, periods: int) -> np.ndarray:
    tau = [plant.equivalent_inertia[0] * accel, 0.0, 0.0]
    for _ in range(periods):
        plant.advance(tau)
    return plant.slip


def test_slip_threshold():
    """Along x the traction of the 45-degree rollers allows a* = mu_c g / sqrt 2. Below it the
    contact creeps at v_eps atanh(a / a*); above it the slip speed grows without bound."""
    contact = _legacy_contact()
    a_star = contact.friction * contact.gravity / math.sqrt(2)
    plant = WheeledPlant(sensors=Sensors.ideal())
    assert plant.slip_acceleration == pytest.approx(a_star, rel=1e-12)
    creep = push(plant, 0.5 * a_star, 40)
    np.testing.assert_allclose(np.abs(creep), contact.slip_velocity * math.atanh(0.5), rtol=0.03)
    slipping = push(WheeledPlant(sensors=Sensors.ideal()), 1.5 * a_star, 30)
    assert np.all(np.abs(slipping) > 10 * contact.slip_velocity)


def test_encoder_quantization():
    plant = WheeledPlant()
    step = 2 * math.pi / plant.sensors.encoder_counts
    assert plant.sensors.encoder_step == pytest.approx(step)
    for k in range(300):
        plant.advance_voltages([4.0, -3.0, 2.0 * math.sin(0.02 * k), 1.0])
        q = plant.encoder_angle
        np.testing.assert_array_equal(q, plant.encoder_counts * step)
        err = plant.wheel_angle - q
        assert np.all((err >= 0) & (err < step))


def test_pose_noise_statistics():
    """Mean and standard deviation of y - q against bias and sigma; 5-sigma tolerances from the
    sample size (sd of the mean sigma / sqrt n, of the sample sd sigma / sqrt(2 n))."""
    sensors = Sensors(source="tracker", tracker_noise=1e-3, imu_noise=2e-3, imu_bias=-5e-3)
    plant = WheeledPlant(sensors=sensors, seed=99)
    plant.reset([0.1, 0.2, 0.3])
    n = 20_000
    err = np.empty((n, 3))
    for k in range(n):
        err[k] = plant.measure() - plant.pose
        plant.advance_voltages([0.0] * 4)
    for i, (sigma, bias) in enumerate([(1e-3, 0.0), (1e-3, 0.0), (2e-3, -5e-3)]):
        assert abs(err[:, i].mean() - bias) < 5 * sigma / math.sqrt(n)
        assert abs(err[:, i].std() - sigma) < 5 * sigma / math.sqrt(2 * n)
    # Same seed, same noise after reset; another seed, other noise.
    plant.reset([0.1, 0.2, 0.3])
    np.testing.assert_array_equal(plant.measure() - plant.pose, err[0])
    other = WheeledPlant(sensors=sensors, seed=100)
    other.reset([0.1, 0.2, 0.3])
    assert not np.array_equal(other.measure() - other.pose, err[0])


def test_measurement_delay():
    plant = WheeledPlant(
        sensors=Sensors(source="tracker", tracker_noise=0, imu_noise=0, imu_bias=0, delay=3)
    )
    poses = []
    for k in range(20):
        poses.append(plant.pose)
        np.testing.assert_array_equal(plant.measure(), poses[max(k - 3, 0)])
        plant.advance_voltages([3.0, 1.0, 2.0, 0.5])


def test_lumped_disturbance_and_time():
    plant = WheeledPlant()
    assert plant.time == 0.0
    g = plant.lumped_disturbance([1.0, 0.0, 0.0])
    # At rest with zero slip the contact carries no force yet: qdd = 0, Gamma = -tau.
    np.testing.assert_allclose(g, [-1.0, 0.0, 0.0], atol=1e-12)
    plant.advance([1.0, 0.0, 0.0])
    assert plant.time == pytest.approx(DT)
    plant.reset()
    assert plant.time == 0.0


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: WheeledPlant(dt=0.0), "dt"),
        (lambda: WheeledPlant(battery_voltage=-12.0), "battery_voltage"),
        (lambda: WheeledPlant(substeps=0), "substeps"),
        # RK4 is limited by the stiffest rate; the linearly implicit default is not.
        (
            lambda: WheeledPlant(integrator="rk4", contact=_legacy_contact(slip_velocity=1e-5)),
            "substeps",
        ),
        (lambda: WheeledPlant(seed=-1), "seed"),
        (lambda: WheeledPlant(multipliers=Multipliers(efficiency=1.6)), "efficiency"),
        (lambda: Motor(resistance=-2.4), "resistance"),
        (lambda: Motor(efficiency=1.5), "efficiency"),
        (lambda: Motor(coulomb_friction=float("nan")), "coulomb_friction"),
        (lambda: Motor.from_datasheet(stall_current=0.1), "stall_current"),
        (lambda: Motor.from_datasheet(viscous_fraction=2.0), "viscous_fraction"),
        (lambda: Contact(friction=0.0), "friction"),
        (lambda: Contact(roller_damping=-1.0), "roller_damping"),
        (lambda: Sensors(tracker_noise=-1e-3), "tracker_noise"),
        (lambda: Sensors(encoder_counts=0), "encoder_counts"),
        (lambda: Sensors(speed_window=0), "speed_window"),
        (lambda: Sensors(delay=-2), "delay"),
        (lambda: Sensors(source="gps"), "source"),
        (lambda: Multipliers(mass=0.0), "mass"),
        (lambda: Multipliers(torque_constant=float("inf")), "torque_constant"),
    ],
)
def test_bad_parameters_are_rejected_with_their_name(make, name):
    with pytest.raises(InvalidParameterError, match=name) as info:
        make()
    assert isinstance(info.value, ValueError)
    assert str(info.value).startswith(name)


def test_wrong_types_and_shapes():
    with pytest.raises(InvalidTypeError, match="substeps"):
        WheeledPlant(substeps=2.5)  # type: ignore[arg-type]
    with pytest.raises(InvalidTypeError, match="resistance"):
        Motor(resistance="2.4")  # type: ignore[arg-type]
    plant = WheeledPlant()
    with pytest.raises(ValueError, match="voltages"):
        plant.advance_voltages([1.0, 2.0])
    with pytest.raises(InvalidParameterError, match="tau"):
        plant.advance([float("nan"), 0.0, 0.0])
    with pytest.raises(InvalidParameterError, match="plant.dt"):
        simulate(Controller(), WheeledPlant(dt=2e-3), np.zeros((5, 3)))
    with pytest.raises(TypeError, match="WheeledPlant"):
        simulate(Controller(), object(), np.zeros((5, 3)))  # type: ignore[arg-type]


def test_parameter_classes():
    m = Motor()
    assert Motor.from_datasheet() == m
    assert m.resistance == pytest.approx(12 / 5)
    # Ke from the no-load point: (V - R I_nl) / (G w_nl).
    assert m.back_emf_constant == pytest.approx((12 - 2.4 * 0.3) / (47 * 220 * math.pi / 30))
    assert m.stall_wheel_torque(12.0) == pytest.approx(1.5)
    assert m.reflected_inertia == pytest.approx(0.65 * 47**2 * 3e-7)
    for obj in (m, Contact(friction=0.5), Sensors(source="odometry_imu"), Multipliers(mass=1.2)):
        assert pickle.loads(pickle.dumps(obj)) == obj
        assert type(obj).__name__ in repr(obj)
    plant = WheeledPlant(multipliers=Multipliers(resistance=1.1), seed=7)
    assert plant.true_motor.resistance == pytest.approx(1.1 * plant.motor.resistance)
    assert plant.seed == 7 and plant.substeps == 1 and plant.friction_compensation
    assert plant.sensors == Sensors() and plant.contact == Contact.ideal_rollers()
    assert plant.multipliers == Multipliers(resistance=1.1)
    assert plant.robot == ROBOT


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda: Contact(rollers=0), "rollers"),
        (lambda: Contact(ripple=0.2), "ripple"),
        (lambda: Contact(breakaway=0.5), "breakaway"),
        (lambda: Contact(presliding=0.0), "presliding"),
        (lambda: Contact(roller_resistance=-0.1), "roller_resistance"),
        (lambda: _WheeledPlant(compensation_fraction=1.5), "compensation_fraction"),
        (lambda: _WheeledPlant(multipliers=Multipliers(ripple=30.0)), "ripple"),
    ],
)
def test_new_contact_parameters_are_checked(make, needle):
    with pytest.raises(InvalidParameterError, match=needle):
        make()


def test_new_physics_defaults_and_round_trip():
    p = _WheeledPlant()
    assert p.compensation_fraction == 0.5 and p.contact == Contact()
    c = Contact(rollers=12, ripple=0.01, breakaway=2.0)
    assert pickle.loads(pickle.dumps(c)) == c and c.rollers == 12
    ideal = Contact.ideal_rollers()
    assert ideal.rolling_resistance == ideal.roller_resistance == ideal.ripple == 0.0
    m = Multipliers(rolling_resistance=1.3, ripple=0.7)
    assert pickle.loads(pickle.dumps(m)) == m


def test_integrator_option_and_the_two_schemes_agree():
    """The default (linearly implicit ROS2, one sub-step) against the first formulation (RK4,
    10 sub-steps) on a 0.5 s push of 5 N along x with exact sensors: the same pose within 0.1 %
    of the travel (the tolerance of crates/adrc-core/tests/integrator.rs, from its convergence
    study; with the default 2256-count encoders a count edge crossed at another time makes the
    difference a whole count instead)."""
    a, b = _WheeledPlant(), _WheeledPlant(integrator="rk4")
    assert (a.integrator, a.substeps, b.integrator, b.substeps) == ("rosenbrock", 1, "rk4", 10)
    a = _WheeledPlant(sensors=Sensors.ideal())
    b = _WheeledPlant(sensors=Sensors.ideal(), integrator="rk4")
    for _ in range(500):
        a.advance([5.0, 0.0, 0.0])
        b.advance([5.0, 0.0, 0.0])
    travel = abs(b.pose[0])
    assert travel > 0.01
    assert np.max(np.abs(a.pose - b.pose)) < 1e-3 * travel
    with pytest.raises(InvalidParameterError, match="integrator"):
        _WheeledPlant(integrator="euler")
    with pytest.raises(InvalidParameterError, match="substeps"):
        _WheeledPlant(integrator="rk4", substeps=1)  # RK4 beyond its stability limit
    assert _WheeledPlant(substeps=1).substeps == 1
