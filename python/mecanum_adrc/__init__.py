"""mecanum-adrc: Active Disturbance Rejection Control for Mecanum-wheeled robots.

The observer, filter, controller and plant run in Rust (``mecanum_adrc._core``); this package adds
configuration, motion profiles and analysis. Units: m, rad, s, kg, N, N m.

Example
-------
>>> import numpy as np
>>> from mecanum_adrc import Controller
>>> ctrl = Controller()                      # the paper's robot, the default gains, dt = 1 ms
>>> ctrl.reset([0.0, 0.0, 0.0])
>>> tau = ctrl.step([0.0, 0.0, 0.0], [-0.1, 0.1, 0.0])
>>> bool(tau[0] < 0 < tau[1])
True
"""

from __future__ import annotations

from ._core import (
    Butterworth,
    Contact,
    Controller,
    Disturbance,
    Gains,
    Kinematics,
    LinearAdrc,
    Motor,
    Multipliers,
    PaperPlant,
    Pid,
    Robot,
    Sensors,
    WheeledPlant,
    __version__,
    tuning_report,
)
from .exceptions import InvalidParameterError, InvalidTypeError, MecanumAdrcError, ShapeError
from .simulation import PlantProtocol, SimulationResult, simulate
from .status import Status

__all__ = [
    "Butterworth",
    "Contact",
    "Controller",
    "Disturbance",
    "Gains",
    "InvalidParameterError",
    "InvalidTypeError",
    "Kinematics",
    "LinearAdrc",
    "MecanumAdrcError",
    "Motor",
    "Multipliers",
    "PaperPlant",
    "Pid",
    "PlantProtocol",
    "Robot",
    "Sensors",
    "ShapeError",
    "SimulationResult",
    "Status",
    "WheeledPlant",
    "__version__",
    "simulate",
    "tuning_report",
]
