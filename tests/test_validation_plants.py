"""Validation of the public API, table-driven: the plants.

Disturbance, PaperPlant, Motor, Contact, Sensors, Multipliers, WheeledPlant and their methods.

Builders and checks: ``validation_cases.py``; completeness: ``test_validation_coverage.py``.
"""

from __future__ import annotations

import pytest
from validation_cases import VALUE, Case, Cases, case_ids, check

from mecanum_adrc import (
    Contact,
    Disturbance,
    Gains,
    Motor,
    Multipliers,
    PaperPlant,
    Robot,
    Sensors,
    WheeledPlant,
)

CASES = Cases()

# Disturbance ------------------------------------------------------------------------------
CASES.per_axis(
    "Disturbance.constant", "value", Disturbance.constant, valid=[1, -2, 3], required=True
)
CASES.scalar(
    "Disturbance.step", "time", lambda v: Disturbance.step(v, 1.0), valid=2.0, required=True
)
CASES.per_axis(
    "Disturbance.step", "value", lambda v: Disturbance.step(1.0, v), valid=[1, 2, 3], required=True
)
CASES.per_axis(
    "Disturbance.sine",
    "amplitude",
    lambda v: Disturbance.sine(v, 1.0),
    valid=[1, 2, 3],
    required=True,
)
CASES.per_axis(
    "Disturbance.sine", "omega", lambda v: Disturbance.sine(1.0, v), valid=[2, 3, 4], required=True
)
CASES.per_axis(
    "Disturbance.sine", "phase", lambda v: Disturbance.sine(1.0, 2.0, v), valid=[0, 1, 2]
)
CASES.rows("Disturbance.samples", "values", Disturbance.samples, valid=[[1, 2, 3], [4, 5, 6]])
CASES.scalar(
    "Disturbance.at", "t", lambda v: Disturbance.sine(1.0, 2.0).at(v), valid=1.0, required=True
)
CASES.count(
    "Disturbance.at",
    "k",
    lambda v: Disturbance.samples([[1.0, 2.0, 3.0]] * 3).at(0.0, v),
    valid=1,
    minimum=0,
)

# PaperPlant and its methods ---------------------------------------------------------------
CASES.instance("PaperPlant", "robot", lambda v: PaperPlant(v), wrong=Gains())
CASES.scalar(
    "PaperPlant", "dt", lambda v: PaperPlant(dt=v), valid=1.0, domain="positive", required=True
)
CASES.vector("PaperPlant", "mass_error", lambda v: PaperPlant(mass_error=v), valid=[1, 1, 0])
CASES.extra(
    "PaperPlant",
    "mass_error",
    lambda v: PaperPlant(mass_error=v),
    {"total_mass_not_positive": ([-100.0, 0.0, 0.0], VALUE)},
)
CASES.vector(
    "PaperPlant", "friction_error", lambda v: PaperPlant(friction_error=v), valid=[1, 0, 0]
)
CASES.extra(
    "PaperPlant",
    "friction_error",
    lambda v: PaperPlant(friction_error=v),
    {"total_friction_negative": ([-100.0, 0.0, 0.0], VALUE)},
)
CASES.instance("PaperPlant", "disturbance", lambda v: PaperPlant(disturbance=v), wrong=Robot())
CASES.option("PaperPlant", "integrator", lambda v: PaperPlant(integrator=v), required=True)
CASES.count(
    "PaperPlant", "substeps", lambda v: PaperPlant(substeps=v), valid=10, minimum=1, required=True
)


def _pp_method(name, *args):
    p = PaperPlant()
    p.advance([1.0, -1.0, 0.5])
    r = getattr(p, name)(*args)
    return r, p.pose, p.velocity, p.time


CASES.vector("PaperPlant.reset", "q0", lambda v: _pp_method("reset", v), valid=[1, 2, 3])
CASES.vector("PaperPlant.reset", "v0", lambda v: _pp_method("reset", None, v), valid=[1, 0, 2])
CASES.vector(
    "PaperPlant.advance", "tau", lambda v: _pp_method("advance", v), valid=[1, 2, 3], required=True
)
CASES.vector(
    "PaperPlant.lumped_disturbance",
    "tau",
    lambda v: _pp_method("lumped_disturbance", v),
    valid=[1, 2, 3],
    required=True,
)

# Motor, Contact, Sensors, Multipliers -----------------------------------------------------
_MOTOR_ARGS = {
    "resistance": (2.0, "positive"),
    "torque_constant": (1.0, "positive"),
    "back_emf_constant": (1.0, "positive"),
    "gear_ratio": (47.0, "positive"),
    "efficiency": (1.0, "positive"),
    "coulomb_friction": (0.0, "nonneg"),
    "viscous_friction": (0.0, "nonneg"),
    "rotor_inertia": (0.0, "nonneg"),
    "friction_smoothing": (1.0, "positive"),
}
CASES.keywords("scalar", "Motor", Motor, _MOTOR_ARGS)
CASES.extra("Motor", "efficiency", lambda v: Motor(efficiency=v), {"above_one": (1.5, VALUE)})
_DATASHEET = {
    "voltage": (12.0, "positive"),
    "no_load_speed": (23.0, "positive"),
    "no_load_current": (None, "positive"),
    "stall_current": (5.0, "positive"),
    "stall_torque": (2.0, "positive"),
    "gear_ratio": (47.0, "positive"),
    "efficiency": (1.0, "positive"),
    "viscous_fraction": (1.0, "nonneg"),
    "rotor_inertia": (0.0, "nonneg"),
    "friction_smoothing": (1.0, "positive"),
}
CASES.keywords("scalar", "Motor.from_datasheet", Motor.from_datasheet, _DATASHEET)
CASES.extra(
    "Motor.from_datasheet",
    "viscous_fraction",
    lambda v: Motor.from_datasheet(viscous_fraction=v),
    {"above_one": (1.5, VALUE)},
)
_MOTOR = Motor()
CASES.scalar(
    "Motor.no_load_wheel_rate", "voltage", _MOTOR.no_load_wheel_rate, valid=12.0, required=True
)
CASES.scalar(
    "Motor.stall_wheel_torque", "voltage", _MOTOR.stall_wheel_torque, valid=12.0, required=True
)
CASES.scalar(
    "Motor.wheel_torque",
    "voltage",
    lambda v: _MOTOR.wheel_torque(v, 1.0),
    valid=12.0,
    required=True,
)
CASES.scalar(
    "Motor.wheel_torque",
    "wheel_rate",
    lambda v: _MOTOR.wheel_torque(12.0, v),
    valid=3.0,
    required=True,
)
_CONTACT = {"friction": (1.0, "positive"), "slip_velocity": (1.0, "positive")}
_CONTACT.update(roller_damping=(0.0, "nonneg"), gravity=(10.0, "positive"))
CASES.keywords("scalar", "Contact", Contact, _CONTACT)
CASES.option("Sensors", "source", lambda v: Sensors(source=v), required=True)
_SENSORS = {"tracker_noise": (0.0, "nonneg"), "imu_noise": (0.0, "nonneg")}
CASES.keywords("scalar", "Sensors", Sensors, {**_SENSORS, "imu_bias": (1.0, "finite")})
CASES.count("Sensors", "encoder_counts", lambda v: Sensors(encoder_counts=v), valid=1000, minimum=1)
CASES.count("Sensors", "speed_window", lambda v: Sensors(speed_window=v), valid=5, minimum=1)
CASES.count("Sensors", "delay", lambda v: Sensors(delay=v), valid=2, minimum=0)
_FACTORS = """mass yaw_inertia wheel_inertia rotor_inertia contact_friction roller_damping
    resistance torque_constant back_emf_constant motor_friction efficiency""".split()
_MULTIPLIERS = {k: (1.0, "positive") for k in _FACTORS}
CASES.keywords("scalar", "Multipliers", Multipliers, _MULTIPLIERS, required=True)

# WheeledPlant and its methods -------------------------------------------------------------
CASES.instance("WheeledPlant", "robot", lambda v: WheeledPlant(v), wrong=Gains())
CASES.scalar(
    "WheeledPlant",
    "dt",
    lambda v: WheeledPlant(dt=v, substeps=3000),
    valid=1.0,
    domain="positive",
    required=True,
)
for _k, _wrong in [
    ("motor", Contact()),
    ("contact", Motor()),
    ("sensors", Robot()),
    ("multipliers", Sensors()),
]:
    CASES.instance("WheeledPlant", _k, lambda v, k=_k: WheeledPlant(**{k: v}), wrong=_wrong)
CASES.scalar(
    "WheeledPlant",
    "battery_voltage",
    lambda v: WheeledPlant(battery_voltage=v),
    valid=12.0,
    domain="positive",
)
CASES.flag(
    "WheeledPlant",
    "friction_compensation",
    lambda v: WheeledPlant(friction_compensation=v),
    required=True,
)
CASES.count(
    "WheeledPlant",
    "substeps",
    lambda v: WheeledPlant(substeps=v),
    valid=20,
    minimum=1,
    extra={"too_few_for_stiffness": (1, VALUE)},
)
CASES.count(
    "WheeledPlant",
    "seed",
    lambda v: WheeledPlant(seed=v),
    valid=7,
    minimum=0,
    extra={"2**64": (2**64, VALUE)},
)
CASES.extra(
    "WheeledPlant",
    "efficiency",
    lambda v: WheeledPlant(multipliers=Multipliers(efficiency=v)),
    {"true_efficiency_above_one": (2.0, VALUE)},
)


def _wp_method(name, *args):
    p = WheeledPlant(sensors=Sensors.ideal())
    p.advance([1.0, -1.0, 0.5])
    r = getattr(p, name)(*args)
    return r, p.pose, p.velocity, p.time, p.wheel_rate


CASES.vector("WheeledPlant.reset", "q0", lambda v: _wp_method("reset", v), valid=[1, 2, 3])
CASES.vector("WheeledPlant.reset", "v0", lambda v: _wp_method("reset", None, v), valid=[0, 0, 1])
CASES.vector(
    "WheeledPlant.advance",
    "tau",
    lambda v: _wp_method("advance", v),
    valid=[1, 2, 0],
    required=True,
)
CASES.vector(
    "WheeledPlant.advance_voltages",
    "voltages",
    lambda v: _wp_method("advance_voltages", v),
    valid=[1, 2, 3, 4],
    n=4,
    required=True,
)
CASES.vector(
    "WheeledPlant.lumped_disturbance",
    "tau",
    lambda v: _wp_method("lumped_disturbance", v),
    valid=[1, 2, 0],
    required=True,
)


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_invalid_input(case: Case) -> None:
    check(case)
