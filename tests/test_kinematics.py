"""Kinematics (eqs. 1-2), rotation and the wheel-torque allocation, through the Rust core."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mecanum_adrc import Kinematics, Robot

finite = st.floats(-10, 10, allow_nan=False)
vec3 = st.tuples(finite, finite, finite).map(np.array)
vec4 = st.tuples(finite, finite, finite, finite).map(np.array)
angle = st.floats(-10, 10, allow_nan=False)
robots = st.builds(
    lambda r, d1, d2: Robot(wheel_radius=r, d1=d1, d2=d2),
    st.floats(0.01, 0.3),
    st.floats(0.0, 0.6),
    st.floats(0.01, 0.6),
)


def test_matrices_of_the_paper_robot():
    k = Kinematics()
    d = 0.255 + 0.085
    np.testing.assert_array_equal(k.jacobian, [[1, -1, -d], [1, 1, d], [1, 1, -d], [1, -1, d]])
    r = 0.030
    expected = (r / 4) * np.array([[1, 1, 1, 1], [-1, 1, 1, -1], [-1 / d, 1 / d, -1 / d, 1 / d]])
    np.testing.assert_allclose(k.pseudo_inverse, expected, rtol=1e-15)
    np.testing.assert_allclose(k.pseudo_inverse, np.linalg.pinv(k.jacobian / r), atol=1e-14)
    assert Kinematics.wheel_names == ["front_left", "front_right", "rear_left", "rear_right"]


@given(robots)
def test_pseudo_inverse_is_a_left_inverse_and_jj_star_a_projector(robot):
    k = Kinematics(robot)
    j = k.jacobian / robot.wheel_radius
    np.testing.assert_allclose(k.pseudo_inverse @ j, np.eye(3), atol=1e-12)
    p = j @ k.pseudo_inverse
    np.testing.assert_allclose(p @ p, p, atol=1e-12)
    np.testing.assert_allclose(p, p.T, atol=1e-12)
    assert np.linalg.matrix_rank(p) == 3
    assert not np.allclose(p, np.eye(4))


@given(robots, vec3)
def test_wheel_rates_round_trip(robot, twist):
    k = Kinematics(robot)
    np.testing.assert_allclose(k.body_twist(k.wheel_rates(twist)), twist, atol=1e-9)


def test_rep103_directions():
    """Forward: all wheels forward. Left strafe: FL and RR backwards. Counter-clockwise turn:
    left wheels backwards, right wheels forwards."""
    k = Kinematics()
    np.testing.assert_array_less(0, k.wheel_rates([1, 0, 0]))
    np.testing.assert_array_equal(np.sign(k.wheel_rates([0, 1, 0])), [-1, 1, 1, -1])
    np.testing.assert_array_equal(np.sign(k.wheel_rates([0, 0, 1])), [-1, 1, -1, 1])


def test_slip_component_is_invisible_to_the_body():
    """A wheel-rate vector orthogonal to the range of J (front pair against rear pair) moves
    nothing: it is pure slip."""
    k = Kinematics()
    fight = np.array([1.0, 1.0, -1.0, -1.0])
    assert np.allclose(k.jacobian.T @ fight, 0)
    np.testing.assert_allclose(k.body_twist(fight), 0, atol=1e-15)


@given(angle, vec3)
def test_rotation_round_trip(theta, v):
    b = Kinematics.world_to_body(v, theta)
    np.testing.assert_allclose(Kinematics.body_to_world(b, theta), v, atol=1e-12)
    np.testing.assert_allclose(Kinematics.rotation(theta).T @ v, b, atol=1e-12)
    assert b[2] == v[2]


@given(robots, vec3, angle, vec3)
def test_allocation_reproduces_the_force_by_virtual_work(robot, tau, theta, twist):
    k = Kinematics(robot)
    tw = k.wheel_torques(tau, theta)
    np.testing.assert_allclose(k.generalized_force(tw, theta), tau, atol=1e-9)
    # Power balance in the body frame: sum(tau_w * wheel_rate) = F_body . nu.
    f_body = Kinematics.world_to_body(tau, theta)
    assert np.dot(tw, k.wheel_rates(twist)) == pytest.approx(np.dot(f_body, twist), abs=1e-8)


@given(robots, vec3, vec4)
def test_allocation_is_minimum_norm(robot, tau, null_mix):
    """Adding any null-space component (same force) can only increase the torque norm."""
    k = Kinematics(robot)
    tw = k.wheel_torques(tau)
    fight = np.array([1.0, 1.0, -1.0, -1.0])
    other = tw + fight * null_mix[0]
    np.testing.assert_allclose(k.generalized_force(other), tau, atol=1e-8)
    assert np.linalg.norm(other) >= np.linalg.norm(tw) - 1e-12
