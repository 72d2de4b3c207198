"""Notebook friendliness: every ``_core`` class has a repr showing its parameters, every public
method and getter has a docstring at runtime, and ``Status`` prints its flag names."""

from __future__ import annotations

import inspect
import re

import numpy as np
import pytest

import mecanum_adrc
from mecanum_adrc import (
    Butterworth,
    Contact,
    Controller,
    Disturbance,
    Gains,
    Kinematics,
    Motor,
    Multipliers,
    PaperPlant,
    Robot,
    Sensors,
    Status,
    WheeledPlant,
    _core,
)

CLASSES = [
    c
    for c in vars(_core).values()
    if isinstance(c, type) and not issubclass(c, BaseException) and c.__module__.endswith("_core")
]
NS = {c.__name__: c for c in CLASSES}


def test_the_class_list_is_the_package_s():
    exported = {n for n in mecanum_adrc.__all__ if isinstance(getattr(mecanum_adrc, n), type)}
    assert {c.__name__ for c in CLASSES} <= exported


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_every_public_method_and_getter_has_a_docstring(cls):
    assert (cls.__doc__ or "").strip(), cls
    members = [
        (name, member)
        for name, member in vars(cls).items()
        if not name.startswith("_")
        and (
            callable(member) or inspect.isdatadescriptor(member) or isinstance(member, staticmethod)
        )
    ]
    assert members
    for name, member in members:
        doc = getattr(member, "__doc__", None)
        assert doc and doc.strip(), f"{cls.__name__}.{name} has no docstring"


def test_every_module_function_has_a_docstring():
    functions = [f for n, f in vars(_core).items() if callable(f) and not isinstance(f, type)]
    assert functions
    for f in functions:
        assert (f.__doc__ or "").strip(), f


def test_help_shows_the_text():
    assert "N m" in Kinematics.wheel_torques.__doc__
    assert "rad/s" in Kinematics.wheel_rates.__doc__


EXAMPLES = [
    Robot(),
    Robot(mass=3.0, wheel_radius=0.05, d1=0.2, d2=0.1, friction=(1.0, 1.5, 0.1)),
    Gains(),
    Gains.from_bandwidth(wn=7.0, zeta=0.8),
    Motor(),
    Contact(friction=0.5),
    Sensors(),
    Sensors(source="odometry", delay=2),
    Multipliers(mass=1.2, resistance=0.9),
]


@pytest.mark.parametrize("obj", EXAMPLES, ids=repr)
def test_the_repr_of_a_value_class_rebuilds_it(obj):
    assert eval(repr(obj), NS) == obj


@pytest.mark.parametrize(
    "d",
    [
        Disturbance.none(),
        Disturbance.constant([1.5, -2.0, 0.25]),
        Disturbance.step(0.5, [1.0, 0.0, -0.5]),
        Disturbance.sine([1.0, 2.0, 0.5], [3.0, 1.0, 2.0], [0.0, 0.5, 1.0]),
    ],
    ids=lambda d: d.kind,
)
def test_the_repr_of_a_disturbance_rebuilds_it(d):
    again = eval(repr(d), NS)
    assert again.kind == d.kind
    for k, t in [(0, 0.0), (300, 0.3), (700, 0.7), (2500, 2.5)]:
        np.testing.assert_array_equal(again.at(t, k), d.at(t, k))


def test_the_repr_of_sampled_disturbance_counts_its_rows():
    assert "3 rows" in repr(Disturbance.samples(np.zeros((3, 3))))


def test_the_repr_of_a_filter_rebuilds_it():
    f = Butterworth([10.0, 20.0, 30.0], 2e-3)
    np.testing.assert_array_equal(eval(repr(f), NS).coefficients, f.coefficients)


def test_the_repr_of_kinematics_gives_r_and_d():
    robot = Robot(wheel_radius=0.05, d1=0.2, d2=0.15)
    text = repr(Kinematics(robot))
    values = dict(re.findall(r"(\w+)=([-+0-9.e]+)", text))
    assert float(values["wheel_radius"]) == pytest.approx(robot.wheel_radius, rel=1e-12)
    assert float(values["d"]) == pytest.approx(robot.d1 + robot.d2, rel=1e-12)


@pytest.mark.parametrize(
    "obj, shown",
    [
        (Controller(dt=2e-3), ["dt=0.002", "observer", "rejection"]),
        (PaperPlant(dt=2e-3, substeps=4), ["dt=0.002", "substeps=4", "integrator"]),
        (WheeledPlant(seed=7), ["seed=7", "battery_voltage"]),
    ],
    ids=lambda x: type(x).__name__ if not isinstance(x, list) else "",
)
def test_the_repr_of_a_stateful_class_shows_its_parameters(obj, shown):
    text = repr(obj)
    assert text.startswith(type(obj).__name__ + "(")
    for s in shown:
        assert s in text


def test_the_repr_of_a_controller_shows_its_robot_and_gains():
    """The nominal model and the gains read back from the repr equal the controller's own."""
    from mecanum_adrc import Gains

    robot = Robot(mass=6.25, wheel_radius=0.05, d1=0.2, d2=0.15)
    gains = Gains.from_bandwidth(wn=7.0, zeta=0.8)
    text = repr(Controller(robot, gains))
    inner_robot = re.search(r"robot=(Robot\([^)]*\([^)]*\)\))", text)
    inner_gains = re.search(r"gains=(Gains\((?:[^()]|\([^)]*\))*\))", text)
    assert inner_robot and inner_gains, text
    assert inner_robot.group(1) == repr(robot)
    assert inner_gains.group(1) == repr(gains)
    k1 = re.search(r"k1=\(([^)]*)\)", inner_gains.group(1))
    assert k1 and [float(v) for v in k1.group(1).split(",")] == pytest.approx([49.0] * 3)


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_no_repr_is_the_default_one(cls):
    default = {
        "Butterworth": lambda: Butterworth(10.0, 1e-3),
        "Disturbance": lambda: Disturbance.constant(1.0),
        "LinearAdrc": lambda: _core.LinearAdrc(observer_bandwidth=100.0, controller_bandwidth=10.0),
        "Pid": lambda: _core.Pid(bandwidth=10.0),
    }
    obj = default.get(cls.__name__, cls)()
    assert " object at 0x" not in repr(obj)
    assert cls.__name__ in repr(obj)


def test_status_names_its_flags():
    assert str(Status(0)) == "OK"
    assert str(Status.MEASUREMENT_INVALID | Status.DT_CLAMPED) == "MEASUREMENT_INVALID|DT_CLAMPED"
    assert f"{Status(Status.DIVERGED)}" == "DIVERGED"
    assert format(Status(5), "d") == "5"
    every = Status(0)
    for flag in Status:
        every |= flag
        assert str(flag) == flag.name
    assert str(every).split("|") == [f.name for f in sorted(Status, key=int) if f]


def test_status_of_a_held_step_reads_as_its_flag():
    c = Controller()
    c.reset([0.0, 0.0, 0.0])
    c.step(None, [0.0, 0.0, 0.0])
    assert "MEASUREMENT_INVALID" in str(Status(c.status)).split("|")
