"""The controller in a ros2_control-style update loop, with ROS 2 conventions.

A ros2_control controller is configured from its YAML parameters, activated, then called once per
period with the state interfaces (here: the pose and the wheel velocities, listed in the order of
``mecanum_drive_controller``: front_left, front_right, rear_right, rear_left) and writes the
command interfaces in the same order. This script does that without ROS: ``Hardware`` stands in
for the hardware interface (the wheel-level plant, ``WheeledPlant``), ``AdrcController`` is what
a ros2_control plugin would wrap. It writes both command kinds a Mecanum base offers:

- ``effort`` (N m): the ADRC force allocated to the wheels, for torque-controlled drives;
- ``velocity`` (rad/s): the reference velocity mapped to wheel speeds, for velocity-controlled
  drives (what ``mecanum_drive_controller`` sends), see ``mecanum_adrc.ros2.wheel_speed_command``.

Frames follow REP-103: x forward, y left, yaw counter-clockwise; docs/ros2.md has the mapping.
"""

import numpy as np

from mecanum_adrc import Controller, Gains, Kinematics, Status, WheeledPlant, profiles, ros2

DT = 1e-3  # update period (s): controller_manager update_rate 1000 Hz

# The controller's YAML, as a ROS 2 launch file would load it (lengths in m).
PARAMS = {
    "adrc_mecanum_controller": {
        "ros__parameters": {
            "front_left_wheel_command_joint_name": "front_left_wheel_joint",
            "front_right_wheel_command_joint_name": "front_right_wheel_joint",
            "rear_right_wheel_command_joint_name": "rear_right_wheel_joint",
            "rear_left_wheel_command_joint_name": "rear_left_wheel_joint",
            "kinematics": {
                "base_frame_offset": {"x": 0.0, "y": 0.0, "theta": 0.0},
                "wheels_radius": 0.03,
                "sum_of_robot_center_projection_on_X_Y_axis": 0.34,
            },
        }
    }
}


class Hardware:
    """Stand-in for the hardware interface: state and command interfaces in ROS 2 wheel order."""

    def __init__(self, plant: WheeledPlant, kin: Kinematics):
        self.plant, self.kin = plant, kin

    def read(self) -> dict[str, np.ndarray]:
        return {
            "pose": self.plant.measure(),  # (x, y, yaw) from the tracker (m, m, rad)
            "wheel_velocity": ros2.to_ros2_wheel_order(self.plant.wheel_speed_estimate),
        }

    def write(self, commands: dict[str, np.ndarray]) -> None:
        effort = ros2.from_ros2_wheel_order(commands["effort"])  # back to FL, FR, RL, RR
        theta = self.plant.pose[2]
        self.plant.advance(self.kin.generalized_force(effort, theta=theta))


class AdrcController:
    """on_configure / on_activate / update, the life cycle of a ros2_control controller."""

    def on_configure(self, params: dict) -> None:
        self.robot = ros2.robot_from_ros2_params(params)
        self.kin = Kinematics(self.robot)
        self.ctrl = Controller(self.robot, Gains.from_bandwidth(wn=5.0, zeta=1.0), DT)
        self.move = profiles.cubic(start=[0.0, 0.0, 0.0], goal=[0.4, 0.2, 0.5], duration=2.0)
        self.faults = 0

    def on_activate(self, state: dict[str, np.ndarray]) -> None:
        self.ctrl.reset(state["pose"])

    def update(self, time: float, state: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        ref = self.move.sample(time)
        tau = self.ctrl.step(state["pose"], ref.position, ref.velocity, ref.acceleration)
        if self.ctrl.status:
            self.faults += 1
            print(f"t = {time:.3f} s: {Status(self.ctrl.status)}")
        theta = self.ctrl.x1_hat[2]
        return {
            "effort": ros2.to_ros2_wheel_order(self.kin.wheel_torques(tau, theta=theta)),
            "velocity": ros2.wheel_speed_command(self.kin, ref.velocity, theta),
        }


controller = AdrcController()
controller.on_configure(PARAMS["adrc_mecanum_controller"])
hardware = Hardware(WheeledPlant(controller.robot, dt=DT, seed=1), controller.kin)
hardware.plant.reset([0.0, 0.0, 0.0])
controller.on_activate(hardware.read())

for k in range(3000):  # 3 s: the 2 s move and 1 s of holding
    commands = controller.update(k * DT, hardware.read())
    hardware.write(commands)

goal = controller.move.sample(3.0).position
error = hardware.plant.pose - goal
print("joint order:", ", ".join(ros2.ROS2_WHEEL_ORDER))
print("final pose error (m, m, rad):", np.round(error, 4))
print("last effort command (N m):", np.round(commands["effort"], 4))
print("wheel speed command at t = 1 s (rad/s):", end=" ")
ref = controller.move.sample(1.0)
print(np.round(ros2.wheel_speed_command(controller.kin, ref.velocity, ref.position[2]), 3))
print("held steps:", controller.faults)
