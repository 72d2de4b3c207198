"""The defaults shown in the signatures are the core's (exported once by the binding)."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import mecanum_adrc
from mecanum_adrc import Controller, PaperPlant, WheeledPlant, _core


def _default(obj, name):
    return inspect.signature(obj).parameters[name].default


def test_signature_defaults_are_the_core_constants() -> None:
    assert _default(Controller, "dt") == _core.DEFAULT_DT
    assert _default(Controller, "observer") == _core.DEFAULT_OBSERVER
    assert _default(PaperPlant, "dt") == _core.DEFAULT_DT
    assert _default(PaperPlant, "substeps") == _core.DEFAULT_SUBSTEPS
    assert _default(PaperPlant, "integrator") == _core.DEFAULT_INTEGRATOR
    assert _default(WheeledPlant, "dt") == _core.DEFAULT_DT
    # The wheeled plant's sub-steps default to its integrator's (None in the signature).
    assert _default(WheeledPlant, "substeps") is None
    assert _default(WheeledPlant, "integrator") == "rosenbrock"
    assert WheeledPlant().substeps == _core.DEFAULT_WHEELED_SUBSTEPS == 1
    assert WheeledPlant(integrator="rk4").substeps == _core.DEFAULT_WHEELED_RK4_SUBSTEPS == 10
    assert _default(WheeledPlant, "battery_voltage") == _core.DEFAULT_BATTERY_VOLTAGE


def test_left_out_and_none_mean_the_shown_default_where_none_is_typed() -> None:
    """Where a stub parameter is ``T | None = value``, None and leaving it out agree."""
    a, b = Controller(), Controller(dt=None, observer=None, rejection=None, strict=None)
    assert (a.dt, a.observer, a.rejection, a.strict) == (b.dt, b.observer, b.rejection, b.strict)
    assert a.dt == _core.DEFAULT_DT
    p, q = WheeledPlant(), WheeledPlant(battery_voltage=None, substeps=None, seed=None)
    assert (p.battery_voltage, p.substeps, p.seed) == (q.battery_voltage, q.substeps, q.seed)


def test_plants_own_their_clock() -> None:
    for plant in (PaperPlant(dt=2e-3), WheeledPlant(dt=2e-3)):
        assert plant.time == 0.0
        for _ in range(5):
            plant.advance([0.1, 0.0, 0.0])
        assert plant.time == 5 * plant.dt == 5 * 2e-3
        plant.reset()
        assert plant.time == 0.0


def test_mismatched_periods_are_refused_in_the_core() -> None:
    z = np.zeros((4, 3))
    with pytest.raises(mecanum_adrc.InvalidParameterError, match="plant.dt"):
        mecanum_adrc.simulate(Controller(dt=1e-3), PaperPlant(dt=2e-3), z, z, z)


def test_the_wheeled_plant_and_the_cli_default_to_the_same_sensors() -> None:
    """`WheeledPlant()`, `Sensors()` and the default experiment (Config, the CLI) agree: the
    paper's encoders + IMU."""
    from mecanum_adrc import Sensors
    from mecanum_adrc.config import Config

    assert Sensors().source == WheeledPlant().sensors.source == Config().experiment.sensors
    assert Sensors().source == "odometry_imu"
