"""The controller inside your own 1 kHz loop, with the wheel-torque allocation.

Here the "robot" is the paper's plant simulated step by step (PaperPlant), standing in for your
hardware driver: replace `plant.pose` by your pose measurement and `plant.advance` by sending the
wheel torques to the motors.
"""

import numpy as np

from mecanum_adrc import Controller, Disturbance, Gains, Kinematics, PaperPlant, Robot, profiles

DT = 1e-3  # control period (s): a 1 kHz loop

robot = Robot()  # the paper's robot (Table 1 + documented estimates)
gains = Gains.from_bandwidth(wn=5.0, zeta=1.0)  # K1 = 25 1/s^2, K2 = 10 1/s; paper's observer
ctrl = Controller(robot, gains, DT)
kin = Kinematics(robot)

# Stand-in for the real robot: a 3 N push on y from t = 1 s.
plant = PaperPlant(robot, dt=DT, disturbance=Disturbance.step(1.0, [0.0, 3.0, 0.0]))

# Reference: the paper's S-curve (cubic time scaling) to the upper left in 2 s.
move = profiles.cubic(start=[0.0, 0.0, 0.0], goal=[-0.3, 0.3, 0.0], duration=2.0)

plant.reset([0.0, 0.0, 0.0])
ctrl.reset(y0=plant.pose)
for k in range(3000):
    ref = move.sample(k * DT)  # position, velocity, acceleration at t_k
    y = plant.pose  # your measurement (m, m, rad)
    tau = ctrl.step(y, ref.position, ref.velocity, ref.acceleration)  # N, N, N m (world)
    wheel_torques = kin.wheel_torques(tau, theta=y[2])  # N m: FL, FR, RL, RR
    plant.advance(kin.generalized_force(wheel_torques, theta=y[2]))  # your motor driver here

print("final pose (m, m, rad):", np.round(plant.pose, 6))
print("disturbance estimate (N, N, N m):", np.round(ctrl.disturbance, 3))
print("wheel torques (N m):", np.round(wheel_torques, 4))
