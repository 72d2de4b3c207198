"""Validation of the public API, table-driven: the plants and the closed-loop runs on them.

Disturbance, PaperPlant, Motor, Contact, Sensors, Multipliers, WheeledPlant and their methods;
``simulate``, ``montecarlo.monte_carlo`` and ``Randomization``, ``experiments.make_plant`` and
``make_profile``.

Builders and checks: ``validation_cases.py``; completeness: ``test_validation_coverage.py``.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest
from validation_cases import NAN, SHAPE, TYPE, VALUE, Case, Cases, case_ids, check, keyword

import mecanum_adrc
from mecanum_adrc import Contact, Disturbance, Motor, Multipliers, PaperPlant, Sensors, WheeledPlant
from mecanum_adrc.config import default_config
from mecanum_adrc.experiments import make_plant, make_profile
from mecanum_adrc.montecarlo import Randomization, monte_carlo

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
CASES.instance("PaperPlant", "robot", lambda v: PaperPlant(v), wrong=mecanum_adrc.Gains())
CASES.scalar(
    "PaperPlant", "dt", keyword(PaperPlant, "dt"), valid=1.0, domain="positive", required=True
)
CASES.vector("PaperPlant", "mass_error", keyword(PaperPlant, "mass_error"), valid=[1, 1, 0])
CASES.extra(
    "PaperPlant",
    "mass_error",
    keyword(PaperPlant, "mass_error"),
    {"total_mass_not_positive": ([-100.0, 0.0, 0.0], VALUE)},
)
CASES.vector("PaperPlant", "friction_error", keyword(PaperPlant, "friction_error"), valid=[1, 0, 0])
CASES.extra(
    "PaperPlant",
    "friction_error",
    keyword(PaperPlant, "friction_error"),
    {"total_friction_negative": ([-100.0, 0.0, 0.0], VALUE)},
)
CASES.instance(
    "PaperPlant", "disturbance", keyword(PaperPlant, "disturbance"), wrong=mecanum_adrc.Robot()
)
CASES.option("PaperPlant", "integrator", keyword(PaperPlant, "integrator"), required=True)
CASES.count(
    "PaperPlant", "substeps", keyword(PaperPlant, "substeps"), valid=10, minimum=1, required=True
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
CASES.extra("Motor", "efficiency", keyword(Motor, "efficiency"), {"above_one": (1.5, VALUE)})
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
    keyword(Motor.from_datasheet, "viscous_fraction"),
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
CASES.option("Sensors", "source", keyword(Sensors, "source"), required=True)
_NOISE = {"tracker_noise": (0.0, "nonneg"), "imu_noise": (0.0, "nonneg")}
CASES.keywords("scalar", "Sensors", Sensors, {**_NOISE, "imu_bias": (1.0, "finite")})
CASES.count("Sensors", "encoder_counts", keyword(Sensors, "encoder_counts"), valid=1000, minimum=1)
CASES.count("Sensors", "speed_window", keyword(Sensors, "speed_window"), valid=5, minimum=1)
CASES.count("Sensors", "delay", keyword(Sensors, "delay"), valid=2, minimum=0)
_FACTORS = """mass yaw_inertia wheel_inertia rotor_inertia contact_friction roller_damping
    resistance torque_constant back_emf_constant motor_friction efficiency""".split()
_MULTIPLIERS = {k: (1.0, "positive") for k in _FACTORS}
CASES.keywords("scalar", "Multipliers", Multipliers, _MULTIPLIERS, required=True)

# WheeledPlant and its methods -------------------------------------------------------------
CASES.instance("WheeledPlant", "robot", lambda v: WheeledPlant(v), wrong=mecanum_adrc.Gains())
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
    ("sensors", mecanum_adrc.Robot()),
    ("multipliers", Sensors()),
]:
    CASES.instance("WheeledPlant", _k, lambda v, k=_k: WheeledPlant(**{k: v}), wrong=_wrong)
CASES.scalar(
    "WheeledPlant",
    "battery_voltage",
    keyword(WheeledPlant, "battery_voltage"),
    valid=12.0,
    domain="positive",
)
CASES.flag(
    "WheeledPlant",
    "friction_compensation",
    keyword(WheeledPlant, "friction_compensation"),
    required=True,
)
CASES.option("WheeledPlant", "integrator", keyword(WheeledPlant, "integrator"))
CASES.count(
    "WheeledPlant",
    "substeps",
    lambda v: WheeledPlant(integrator="rk4", substeps=v),  # RK4: bounded by the stiffness
    valid=20,
    minimum=1,
    extra={"too_few_for_stiffness": (1, VALUE)},
)
CASES.count(
    "WheeledPlant",
    "seed",
    keyword(WheeledPlant, "seed"),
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


# simulate, montecarlo, experiments: the runs on the plants ---------------------------------
SIM_N = 20
SIM_POS = np.zeros((SIM_N, 3))
SIM_POS[5:] = [1.0, -1.0, 0.0]
SIM_ZERO = np.zeros((SIM_N, 3))


_MC_BASE = default_config()
MC_CFG = dataclasses.replace(
    _MC_BASE, experiment=dataclasses.replace(_MC_BASE.experiment, duration=0.1, settle=0.02)
)


def _mc(**kw):
    args: dict[str, Any] = {"profile": "cubic", "trials": 2, "seed": 0, "threads": 1}
    args.update(kw)
    cfg = args.pop("config", MC_CFG)
    return monte_carlo(cfg, **args)


# simulate ---------------------------------------------------------------------------------


def _sim(controller=None, plant=None, pos=SIM_POS, vel=None, acc=None, q0=None):
    c = mecanum_adrc.Controller() if controller is None else controller
    p = PaperPlant() if plant is None else plant
    return mecanum_adrc.simulate(c, p, pos, vel, acc, q0=q0)


CASES.instance(
    "simulate",
    "controller",
    lambda v: mecanum_adrc.simulate(v, PaperPlant(), SIM_POS),
    wrong=mecanum_adrc.Robot(),
    required=True,
)
CASES.instance(
    "simulate",
    "plant",
    lambda v: mecanum_adrc.simulate(mecanum_adrc.Controller(), v, SIM_POS),
    wrong=Disturbance.none(),
    required=True,
)
CASES.extra(
    "simulate", "dt", lambda v: _sim(plant=PaperPlant(dt=v)), {"plant_dt_mismatch": (2e-3, VALUE)}
)
CASES.rows("simulate", "pos", keyword(_sim, "pos"), valid=SIM_POS)
CASES.rows(
    "simulate",
    "vel",
    keyword(_sim, "vel"),
    valid=SIM_ZERO + [1.0, 0.0, 0.0],
    required=False,
    extra={"fewer_rows": (SIM_ZERO[:-1], SHAPE)},
)
CASES.rows(
    "simulate",
    "acc",
    keyword(_sim, "acc"),
    valid=SIM_ZERO + [0.0, 1.0, 0.0],
    required=False,
    extra={"more_rows": (np.zeros((SIM_N + 1, 3)), SHAPE)},
)
CASES.vector("simulate", "q0", keyword(_sim, "q0"), valid=[1, 0, 0])
CASES.rows(
    "simulate",
    "pos",
    lambda v: _sim(plant=WheeledPlant(sensors=Sensors.ideal()), pos=v),
    valid=SIM_POS,
    skip=("3d", "empty", "dict", "object", "bool_array", "int_array"),
)


# montecarlo, experiments ------------------------------------------------------------------
CASES.instance(
    "montecarlo.monte_carlo", "config", keyword(_mc, "config"), wrong=mecanum_adrc.Robot()
)
CASES.option("montecarlo.monte_carlo", "profile", keyword(_mc, "profile"), required=True)
CASES.count(
    "montecarlo.monte_carlo", "trials", keyword(_mc, "trials"), valid=2, minimum=1, required=True
)
CASES.count(
    "montecarlo.monte_carlo",
    "seed",
    keyword(_mc, "seed"),
    valid=3,
    minimum=0,
    required=True,
    extra={"2**64": (2**64, VALUE)},
)
CASES.count("montecarlo.monte_carlo", "threads", keyword(_mc, "threads"), valid=2, minimum=1)
CASES.count(
    "montecarlo.monte_carlo", "chunk", keyword(_mc, "chunk"), valid=1, minimum=1, skip=("huge",)
)  # a chunk larger than the run is harmless
CASES.instance(
    "montecarlo.monte_carlo",
    "randomization",
    keyword(_mc, "randomization"),
    wrong=mecanum_adrc.Robot(),
)
CASES.emit(
    "montecarlo.monte_carlo",
    "progress",
    keyword(_mc, "progress"),
    {"int": (1, TYPE), "str": ("abc", TYPE)},
)
for _k in ("mass", "inertia", "friction"):
    CASES.scalar(
        "montecarlo.Randomization",
        _k,
        lambda v, k=_k: _mc(randomization=Randomization(**{k: v})),
        valid=0.0,
        domain="nonneg",
        extra={"one": (1.0, VALUE)},
    )
for _k in ("disturbance", "noise"):
    CASES.emit(
        "montecarlo.Randomization",
        _k,
        lambda v, k=_k: _mc(randomization=Randomization(**{k: v})),
        {
            "nan_element": ((NAN, 0.0, 0.0), VALUE),
            "length2": ((1.0, 1.0), SHAPE),
            "negative_element": ((0.0, 0.0, -1.0), VALUE),
            "str": ("abc", TYPE),
        },
    )
CASES.option(
    "experiments.make_plant", ("kind", "plant"), lambda v: make_plant(v, MC_CFG), required=True
)
CASES.option(
    "experiments.make_profile",
    ("kind", "profile"),
    lambda v: make_profile(v, MC_CFG.experiment),
    required=True,
)


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_invalid_input(case: Case) -> None:
    check(case)
