"""ROS 2 helpers (mecanum_adrc.ros2): wheel order, controller parameters, wheel-speed commands.

The checks come from the math: the two orders differ by swapping the rear wheels, so each
conversion is the other's inverse; the inverse kinematics of eq. 1 give four equal rates v/r for
a forward twist and the (-, +, +, -) pattern (this package's order) for a leftward one; the
ROS 2 controller's own formula (mecanum_drive_controller.cpp, written out below) agrees."""

from __future__ import annotations

import doctest

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import array_shapes, arrays

from mecanum_adrc import InvalidParameterError, Kinematics, Robot, ShapeError, ros2

finite = st.floats(-1e3, 1e3, allow_nan=False)


def test_the_orders_name_the_same_wheels():
    assert ros2.PACKAGE_WHEEL_ORDER == ("front_left", "front_right", "rear_left", "rear_right")
    assert ros2.ROS2_WHEEL_ORDER == ("front_left", "front_right", "rear_right", "rear_left")
    names = np.array(ros2.PACKAGE_WHEEL_ORDER)
    # Reordering the names themselves gives the other order.
    idx = ros2.to_ros2_wheel_order(np.arange(4.0)).astype(int)
    assert tuple(names[idx]) == ros2.ROS2_WHEEL_ORDER


@given(
    arrays(
        np.float64,
        array_shapes(min_dims=1, max_dims=3).map(lambda s: (*s[:-1], 4)),
        elements=finite,
    )
)
def test_the_conversions_are_inverse_for_any_leading_shape(a):
    there = ros2.to_ros2_wheel_order(a)
    assert there.shape == a.shape
    np.testing.assert_array_equal(ros2.from_ros2_wheel_order(there), a)
    np.testing.assert_array_equal(ros2.to_ros2_wheel_order(ros2.from_ros2_wheel_order(a)), a)
    # The front wheels keep their places, the rear ones swap.
    np.testing.assert_array_equal(there[..., :2], a[..., :2])
    np.testing.assert_array_equal(there[..., 2], a[..., 3])
    np.testing.assert_array_equal(there[..., 3], a[..., 2])


def test_the_conversion_copies():
    a = np.arange(4.0)
    ros2.to_ros2_wheel_order(a)[0] = 99.0
    assert a[0] == 0.0


@pytest.mark.parametrize("bad", [1.0, [1.0, 2.0, 3.0], np.zeros((4, 3))])
def test_a_last_axis_other_than_4_is_a_shape_error(bad):
    with pytest.raises(ShapeError):
        ros2.to_ros2_wheel_order(bad)
    with pytest.raises(ShapeError):
        ros2.from_ros2_wheel_order(bad)


def ros2_ik(vx, vy, wz, r, k):
    """mecanum_drive_controller's inverse kinematics (zero base_frame_offset), its order."""
    return np.array([vx - vy - k * wz, vx + vy + k * wz, vx - vy + k * wz, vx + vy - k * wz]) / r


@given(st.floats(-2, 2), st.floats(-2, 2), st.floats(-5, 5), st.floats(-10, 10))
def test_the_command_equals_the_ros2_controller_s_ik_of_the_body_twist(vx, vy, wz, theta):
    robot = Robot(wheel_radius=0.05, d1=0.2, d2=0.15)
    kin = Kinematics(robot)
    body = np.array([vx, vy, wz])
    world = Kinematics.body_to_world(body, theta)
    got = ros2.wheel_speed_command(kin, world, theta)
    want = ros2_ik(vx, vy, wz, robot.wheel_radius, robot.d1 + robot.d2)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-9)
    pkg = ros2.wheel_speed_command(kin, world, theta, order="package")
    np.testing.assert_allclose(ros2.to_ros2_wheel_order(pkg), got, rtol=0, atol=0)


def test_a_forward_twist_gives_four_equal_rates():
    robot = Robot()
    w = ros2.wheel_speed_command(Kinematics(robot), [0.3, 0.0, 0.0], 0.0)
    np.testing.assert_allclose(w, np.full(4, 0.3 / robot.wheel_radius), rtol=1e-14)


def test_forward_at_a_heading_is_along_the_heading():
    robot = Robot()
    theta = 0.7
    world = [0.3 * np.cos(theta), 0.3 * np.sin(theta), 0.0]
    w = ros2.wheel_speed_command(Kinematics(robot), world, theta)
    np.testing.assert_allclose(w, np.full(4, 0.3 / robot.wheel_radius), rtol=1e-12)


def test_a_lateral_twist_gives_the_plus_minus_pattern():
    robot = Robot()
    v = 0.2
    pkg = ros2.wheel_speed_command(Kinematics(robot), [0.0, v, 0.0], 0.0, order="package")
    # Moving left (+y): FL and RR turn backwards, FR and RL forwards (eq. 1).
    np.testing.assert_allclose(pkg, np.array([-1, 1, 1, -1]) * v / robot.wheel_radius, rtol=1e-14)
    rosw = ros2.wheel_speed_command(Kinematics(robot), [0.0, v, 0.0], 0.0)
    np.testing.assert_allclose(rosw, np.array([-1, 1, -1, 1]) * v / robot.wheel_radius)


def test_a_pure_rotation_turns_the_sides_oppositely():
    robot = Robot()
    w = ros2.wheel_speed_command(Kinematics(robot), [0.0, 0.0, 1.0], 0.3, order="package")
    d, r = robot.d1 + robot.d2, robot.wheel_radius
    np.testing.assert_allclose(w, np.array([-1, 1, -1, 1]) * d / r, rtol=1e-14)


def test_the_body_twist_of_the_command_is_the_commanded_twist():
    kin = Kinematics()
    world, theta = np.array([0.1, -0.2, 0.5]), -1.2
    rates = ros2.wheel_speed_command(kin, world, theta, order="package")
    np.testing.assert_allclose(
        Kinematics.body_to_world(kin.body_twist(rates), theta), world, rtol=1e-12, atol=1e-15
    )


def test_a_bad_order_is_rejected():
    with pytest.raises(InvalidParameterError):
        ros2.wheel_speed_command(Kinematics(), [0, 0, 0], 0.0, order="ros")  # type: ignore[arg-type]


PARAMS = {"wheels_radius": 0.05, "sum_of_robot_center_projection_on_X_Y_axis": 0.35}


@pytest.mark.parametrize(
    "params",
    [
        {"kinematics": PARAMS},
        {"ros__parameters": {"kinematics": PARAMS}},
        {f"kinematics.{k}": v for k, v in PARAMS.items()},
        {"kinematics": {"wheels_radius": 0.05, "wheels_k": 0.35}},
        {"kinematics": {**PARAMS, "base_frame_offset": {"x": 0.0, "y": 0.0, "theta": 0.0}}},
    ],
    ids=["nested", "ros__parameters", "dotted", "wheels_k", "zero offset"],
)
def test_robot_from_params_takes_r_and_the_lever_arm(params):
    base = Robot()
    robot = ros2.robot_from_ros2_params(params)
    assert robot.wheel_radius == 0.05
    assert robot.d1 + robot.d2 == pytest.approx(0.35, rel=1e-15)
    assert robot.d1 / robot.d2 == pytest.approx(base.d1 / base.d2, rel=1e-12)
    assert (robot.mass, robot.platform_inertia, robot.wheel_inertia) == (
        base.mass,
        base.platform_inertia,
        base.wheel_inertia,
    )
    np.testing.assert_array_equal(robot.friction, base.friction)


def test_robot_from_params_keeps_the_base_and_the_given_d1():
    base = Robot(mass=9.0, friction=(1.0, 1.0, 0.1))
    robot = ros2.robot_from_ros2_params({"kinematics": PARAMS}, base=base, d1=0.25)
    assert robot.mass == 9.0 and robot.d1 == 0.25
    assert robot.d2 == pytest.approx(0.10, rel=1e-12)


def test_the_params_round_trip_and_the_kinematics_agree():
    robot = Robot(wheel_radius=0.04, d1=0.2, d2=0.12)
    again = ros2.robot_from_ros2_params(ros2.ros2_params_from_robot(robot), d1=robot.d1)
    assert again == robot
    np.testing.assert_array_equal(Kinematics(again).jacobian, Kinematics(robot).jacobian)


@pytest.mark.parametrize(
    "params",
    [
        {},
        {"kinematics": {"wheels_radius": 0.05}},
        {"kinematics": {"sum_of_robot_center_projection_on_X_Y_axis": 0.3}},
        {"kinematics": {**PARAMS, "wheels_radius": -0.05}},
        {"kinematics": {**PARAMS, "wheels_radius": float("nan")}},
        {"kinematics": {**PARAMS, "base_frame_offset": {"x": 0.1, "y": 0.0, "theta": 0.0}}},
    ],
)
def test_bad_params_are_rejected(params):
    with pytest.raises(InvalidParameterError):
        ros2.robot_from_ros2_params(params)


def test_d1_must_be_below_the_sum():
    with pytest.raises(InvalidParameterError):
        ros2.robot_from_ros2_params({"kinematics": PARAMS}, d1=0.35)


def test_the_module_examples_hold():
    result = doctest.testmod(ros2)
    assert result.attempted > 0 and result.failed == 0
