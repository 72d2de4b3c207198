"""Faster gains on a robot whose pose comes from a noisy, delayed tracker: tell the controller.

The wheeled plant (DC motors, roller contact with rolling resistance and ripple) measures its
pose with an external tracker of 50 um noise, an IMU of 0.5 mrad noise, two control periods
late. The candidate gains of examples/tuned.toml (K1 = 400, K2 = 40, cut-offs 200 rad/s) run it
twice along the paper's diagonal S-curve: once as if the pose were exact, once with the noise and
the delay declared (the boundary-layer observer, docs/model.md 4.2; latency compensation, 6.1).
The errors are those of the TRUE pose, which a real robot does not see.
"""

import numpy as np

from mecanum_adrc import Controller, Gains, Sensors, WheeledPlant, profiles, simulate

DT = 1e-3  # control period (s)
NOISE = (5e-5, 5e-5, 5e-4)  # pose noise, standard deviation (m, m, rad)
DELAY = 2  # measurement latency (control periods)

sensors = Sensors(
    source="tracker", tracker_noise=NOISE[0], imu_noise=NOISE[2], imu_bias=0.0, delay=DELAY
)
plant = WheeledPlant(sensors=sensors, seed=3)
robot = plant.equivalent_robot()  # the controller's model: the plant's equivalent (docs/plant.md)
gains = Gains.from_bandwidth(wn=20.0, zeta=1.0, cutoff=200.0)  # K1 = 400 1/s^2, K2 = 40 1/s
gains = Gains(c1=gains.c1, c2=gains.c2, c3=(5.0, 5.0, 2.5), cutoff=gains.cutoff, k1=gains.k1,
              k2=gains.k2)  # fmt: skip
move = profiles.cubic(start=[0.0, 0.0, 0.0], goal=[-0.3, 0.3, 0.0], duration=2.0)

undeclared = Controller(robot, gains, DT)
declared = Controller(robot, gains, DT, observer="boundary", noise=NOISE, latency=DELAY)

print("true-pose tracking error, diagonal S-curve, 50 um / 0.5 mrad noise, 2 ms late:")
for name, ctrl in (("undeclared", undeclared), ("declared", declared)):
    run = simulate(ctrl, plant, move, t_end=3.0)
    err = run.pose - run.pos_ref  # true pose against the reference
    rmse = np.sqrt(np.mean(err**2, axis=0))
    print(
        f"  {name:10s}  RMSE x {rmse[0]:.2e} m, y {rmse[1]:.2e} m, "
        f"max |theta| {np.max(np.abs(err[:, 2])):.2e} rad"
    )
