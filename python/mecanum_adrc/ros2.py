"""ROS 2 conventions: wheel order, controller parameters and wheel-speed commands.

This package and ROS 2 agree on the frames (REP-103: body x forward, y left, z up; yaw
counter-clockwise from the world x axis; SI units) and on the wheel kinematics, but list the
wheels in different orders:

=========================  ==========================================
this package               front_left, front_right, rear_left, rear_right
``mecanum_drive_controller``  front_left, front_right, rear_right, rear_left
=========================  ==========================================

The helpers here convert between the two, read the kinematic parameters of a
``mecanum_drive_controller`` configuration into a :class:`~mecanum_adrc.Robot`, and turn a
commanded world-frame twist into wheel-speed commands for a velocity-controlled drive. See
docs/ros2.md for the mapping and its sources.

Example
-------
>>> import numpy as np
>>> from mecanum_adrc import ros2
>>> ros2.to_ros2_wheel_order([1.0, 2.0, 3.0, 4.0])          # FL, FR, RL, RR in
array([1., 2., 4., 3.])
>>> robot = ros2.robot_from_ros2_params(
...     {"kinematics": {"wheels_radius": 0.03, "sum_of_robot_center_projection_on_X_Y_axis": 0.34}}
... )
>>> round(robot.d1 + robot.d2, 12)
0.34
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._core import Kinematics, Robot
from .exceptions import InvalidParameterError, InvalidTypeError, ShapeError

__all__ = [
    "PACKAGE_WHEEL_ORDER",
    "ROS2_WHEEL_ORDER",
    "from_ros2_wheel_order",
    "robot_from_ros2_params",
    "ros2_params_from_robot",
    "to_ros2_wheel_order",
    "wheel_speed_command",
]

PACKAGE_WHEEL_ORDER: tuple[str, ...] = tuple(Kinematics.wheel_names)
"""This package's wheel order: front_left, front_right, rear_left, rear_right."""

ROS2_WHEEL_ORDER: tuple[str, ...] = ("front_left", "front_right", "rear_right", "rear_left")
"""The wheel order of ROS 2 ``mecanum_drive_controller`` (its command interfaces)."""

# Index k of the ROS 2 order is wheel _TO_ROS2[k] of this package's order. Swapping the two rear
# wheels is its own inverse, so the same permutation converts both ways.
_TO_ROS2 = np.array([PACKAGE_WHEEL_ORDER.index(w) for w in ROS2_WHEEL_ORDER])
_FROM_ROS2 = np.array([ROS2_WHEEL_ORDER.index(w) for w in PACKAGE_WHEEL_ORDER])

_RADIUS = "wheels_radius"
_LEVER = "sum_of_robot_center_projection_on_X_Y_axis"
_LEVER_OLD = "wheels_k"  # the same quantity in earlier releases of the controller


def _four(values: ArrayLike, name: str) -> NDArray[np.float64]:
    try:
        a = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise InvalidTypeError(f"{name}: expected an array of real numbers ({e})") from None
    if a.ndim == 0 or a.shape[-1] != 4:
        raise ShapeError(f"{name}: expected an array whose last axis has length 4, got {a.shape}")
    return a


def to_ros2_wheel_order(values: ArrayLike) -> NDArray[np.float64]:
    """Reorder per-wheel values from this package's order to the ROS 2 controller's.

    Parameters
    ----------
    values : array_like, shape (..., 4)
        Per-wheel values (rates in rad/s, torques in N m, ...) in the order front_left,
        front_right, rear_left, rear_right, along the last axis.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        The same values in the order front_left, front_right, rear_right, rear_left (a new
        float64 array).
    """
    return _four(values, "values")[..., _TO_ROS2]


def from_ros2_wheel_order(values: ArrayLike) -> NDArray[np.float64]:
    """Reorder per-wheel values from the ROS 2 controller's order to this package's.

    Parameters
    ----------
    values : array_like, shape (..., 4)
        Per-wheel values in the order front_left, front_right, rear_right, rear_left (the
        ``mecanum_drive_controller`` command interfaces), along the last axis.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        The same values in the order front_left, front_right, rear_left, rear_right.
    """
    return _four(values, "values")[..., _FROM_ROS2]


def _positive(params: Mapping[str, Any], key: str) -> float:
    x = params[key]
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise InvalidTypeError(f"{key}: expected a real number, got {type(x).__name__}")
    x = float(x)
    if not np.isfinite(x) or x <= 0.0:
        raise InvalidParameterError(f"{key}: expected a finite value > 0 m, got {x}")
    return x


def _kinematics_section(params: Mapping[str, Any]) -> dict[str, Any]:
    """The ``kinematics`` parameters, from nested or dotted keys, under ``ros__parameters``."""
    if not isinstance(params, Mapping):
        raise InvalidTypeError(f"params: expected a mapping, got {type(params).__name__}")
    if "ros__parameters" in params:
        params = params["ros__parameters"]
    out: dict[str, Any] = {}
    nested = params.get("kinematics", {})
    if isinstance(nested, Mapping):
        out.update(nested)
    for key, value in params.items():
        if isinstance(key, str) and key.startswith("kinematics."):
            out[key[len("kinematics.") :]] = value
    return out


def robot_from_ros2_params(
    params: Mapping[str, Any], *, base: Robot | None = None, d1: float | None = None
) -> Robot:
    """A :class:`~mecanum_adrc.Robot` with the kinematics of a ``mecanum_drive_controller``.

    Parameters
    ----------
    params : mapping
        The controller's parameters as loaded from its YAML file: the node's mapping, with or
        without its ``ros__parameters`` level, holding ``kinematics.wheels_radius`` (m) and
        ``kinematics.sum_of_robot_center_projection_on_X_Y_axis`` (m; ``kinematics.wheels_k``
        in earlier releases), nested (``{"kinematics": {...}}``) or as dotted keys.
    base : Robot, optional
        Where the parameters ROS 2 does not know come from (mass, inertias, friction);
        default the paper's robot.
    d1 : float, optional
        Distance from the centre to the wheel axes along x (m). ROS 2 gives only the sum
        d = d1 + d2, which is all the kinematics and the inertia M use; by default d is split
        in ``base``'s ratio d1 : d2.

    Returns
    -------
    Robot
        ``base`` with ``wheel_radius = wheels_radius`` and ``d1 + d2 =
        sum_of_robot_center_projection_on_X_Y_axis``.

    Raises
    ------
    InvalidParameterError
        A length missing, not finite or not positive, ``d1`` not below the sum, or a non-zero
        ``kinematics.base_frame_offset`` (this package's body frame is the robot's centre).
    """
    kin = _kinematics_section(params)
    if _RADIUS not in kin:
        raise InvalidParameterError(f"params: kinematics.{_RADIUS} is missing")
    lever_key = _LEVER if _LEVER in kin else _LEVER_OLD
    if lever_key not in kin:
        raise InvalidParameterError(f"params: kinematics.{_LEVER} is missing")
    r = _positive(kin, _RADIUS)
    d = _positive(kin, lever_key)
    offset = kin.get("base_frame_offset") or {}
    if isinstance(offset, Mapping) and any(float(v) != 0.0 for v in offset.values()):
        raise InvalidParameterError(
            "params: kinematics.base_frame_offset must be zero (the body frame here is the "
            f"robot's centre), got {dict(offset)}"
        )
    b = Robot() if base is None else base
    if d1 is None:
        first = d * b.d1 / (b.d1 + b.d2)
    else:
        first = _positive({"d1": d1}, "d1")
        if first >= d:
            raise InvalidParameterError(f"d1: expected a value below d1 + d2 = {d} m, got {first}")
    return Robot(
        mass=b.mass,
        wheel_radius=r,
        d1=first,
        d2=d - first,
        platform_inertia=b.platform_inertia,
        wheel_inertia=b.wheel_inertia,
        friction=tuple(float(x) for x in b.friction),
    )


def ros2_params_from_robot(robot: Robot) -> dict[str, Any]:
    """The ``kinematics`` parameters of a ``mecanum_drive_controller`` for ``robot``.

    Parameters
    ----------
    robot : Robot
        The robot.

    Returns
    -------
    dict
        ``{"kinematics": {"wheels_radius": r, "sum_of_robot_center_projection_on_X_Y_axis":
        d1 + d2, "base_frame_offset": {"x": 0.0, "y": 0.0, "theta": 0.0}}}`` (m, rad), ready to
        merge under the controller's ``ros__parameters``.
    """
    if not isinstance(robot, Robot):
        raise InvalidTypeError(f"robot: expected a Robot, got {type(robot).__name__}")
    return {
        "kinematics": {
            "base_frame_offset": {"x": 0.0, "y": 0.0, "theta": 0.0},
            _RADIUS: robot.wheel_radius,
            _LEVER: robot.d1 + robot.d2,
        }
    }


def wheel_speed_command(
    kin: Kinematics,
    twist_world: ArrayLike,
    theta: float,
    *,
    order: Literal["ros2", "package"] = "ros2",
) -> NDArray[np.float64]:
    """Wheel-speed commands (rad/s) for a velocity-controlled drive.

    The commanded world-frame twist (for instance the reference velocity of a motion profile,
    or a controller's velocity output) is rotated into the body frame at heading ``theta`` and
    mapped by the inverse kinematics, ``(1/r) J R(theta)^T twist_world`` (eq. 1): the same
    wheel rates ``mecanum_drive_controller`` computes from a body twist on its
    ``~/reference`` topic.

    Parameters
    ----------
    kin : Kinematics
        The robot's kinematics.
    twist_world : array_like, shape (3,)
        World-frame velocity (m/s, m/s, rad/s): x, y and yaw rate.
    theta : float
        Heading (rad), yaw counter-clockwise from the world x axis.
    order : {"ros2", "package"}
        Wheel order of the result: ``"ros2"`` (default) front_left, front_right, rear_right,
        rear_left, for the controller's command interfaces; ``"package"`` this package's
        front_left, front_right, rear_left, rear_right.

    Returns
    -------
    numpy.ndarray, shape (4,)
        Wheel rates (rad/s), positive when the wheel drives the robot forward.
    """
    if not isinstance(kin, Kinematics):
        raise InvalidTypeError(f"kin: expected a Kinematics, got {type(kin).__name__}")
    if order not in ("ros2", "package"):
        raise InvalidParameterError(f"order: expected 'ros2' or 'package', got {order!r}")
    body = Kinematics.world_to_body(twist_world, theta)
    rates = kin.wheel_rates(body)
    return to_ros2_wheel_order(rates) if order == "ros2" else rates
