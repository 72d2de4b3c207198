"""The controller's model from the wheeled plant's no-slip equivalent (issue 12; docs/plant.md
5.1): ``WheeledPlant.equivalent_robot()`` and ``experiment.controller_model``."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mecanum_adrc import InvalidParameterError, Motor, Multipliers, Robot, Sensors, WheeledPlant
from mecanum_adrc.config import default_config, from_dict
from mecanum_adrc.montecarlo import Randomization, monte_carlo


def test_equivalent_robot_is_the_equivalent_model_of_the_nominal_plant() -> None:
    plant = WheeledPlant()
    robot = plant.equivalent_robot()
    nominal = Robot()
    # M_eq = m + 4 I / r^2 (and Ip + 4 d^2 I / r^2) with I = Iw + eta G^2 J_r + lag.
    np.testing.assert_allclose(robot.inertia, plant.equivalent_inertia, rtol=1e-14)
    np.testing.assert_allclose(robot.friction, plant.equivalent_friction, rtol=1e-14)
    i = plant.effective_wheel_inertia + plant.lag_inertia
    assert robot.wheel_inertia == pytest.approx(i, rel=1e-15)
    m = Motor()
    assert i > nominal.wheel_inertia + m.efficiency * m.gear_ratio**2 * m.rotor_inertia
    for key in ("mass", "wheel_radius", "d1", "d2", "platform_inertia"):
        assert getattr(robot, key) == getattr(nominal, key), key
    # A randomized plant's truth never reaches the controller: the multipliers are ignored.
    heavy = WheeledPlant(multipliers=Multipliers(mass=1.2, rotor_inertia=1.5, motor_friction=0.5))
    assert not np.allclose(heavy.equivalent_inertia, plant.equivalent_inertia)
    np.testing.assert_array_equal(heavy.equivalent_robot().inertia, robot.inertia)
    np.testing.assert_array_equal(heavy.equivalent_robot().friction, robot.friction)
    # The speed-estimate lag belongs to the sensors' window: W = 1 gives a smaller I.
    ideal = WheeledPlant(sensors=Sensors.ideal()).equivalent_robot()
    assert ideal.wheel_inertia < robot.wheel_inertia


def test_controller_model_key_is_parsed_and_checked() -> None:
    cfg = from_dict({"experiment": {"controller_model": "equivalent"}})
    assert cfg.experiment.controller_model == "equivalent"
    assert default_config().experiment.controller_model == "equivalent"
    nominal = from_dict({"experiment": {"controller_model": "nominal"}})
    with pytest.raises(InvalidParameterError, match="controller_model"):
        from_dict({"experiment": {"controller_model": "true"}})
    plant = WheeledPlant()
    ctrl = cfg.make_controller(plant)
    np.testing.assert_array_equal(ctrl.robot.inertia, plant.equivalent_robot().inertia)
    np.testing.assert_array_equal(nominal.make_controller(plant).robot.inertia, Robot().inertia)
    # Without a plant (or with one without an equivalent model): the configured robot.
    np.testing.assert_array_equal(cfg.make_controller().robot.inertia, Robot().inertia)


def _experiment(plant: str, model: str):
    base = default_config()
    exp = dataclasses.replace(
        base.experiment, plant=plant, controller_model=model, duration=1.0, settle=0.3
    )
    return dataclasses.replace(base, experiment=exp)


def test_montecarlo_uses_the_equivalent_model_when_asked() -> None:
    rnd = Randomization()
    runs = {
        (plant, model): monte_carlo(_experiment(plant, model), trials=3, randomization=rnd)
        for plant in ("wheeled", "paper")
        for model in ("nominal", "equivalent")
    }
    a, b = (runs["wheeled", m].metrics["rmse"] for m in ("nominal", "equivalent"))
    assert not np.array_equal(a, b)
    # The paper plant's model is the robot itself: the key changes nothing there.
    c, d = (runs["paper", m].metrics["rmse"] for m in ("nominal", "equivalent"))
    np.testing.assert_array_equal(c, d)
