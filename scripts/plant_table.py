"""Open-loop responses of the three plants side by side (the table of docs/plant.md, section 10).

Each plant starts at rest at the origin with ideal sensors and gets a constant world-frame force
(no controller):

- forward / lateral push: tau = (5, 0, 0) N or (0, 5, 0) N for 0.5 s: speed at 0.5 s (m/s);
- yaw push: tau = (0, 0, 0.2) N m for 0.5 s: yaw rate at 0.5 s (rad/s);
- coast: the forward push, then tau = 0 for 1 s: speed after the coast / speed before;
- creep: tau = (0.5, 0, 0) N for 1 s from rest: distance (m).

Then, for the MuJoCo plant alone: the body twist against ``Kinematics.body_twist`` of the
measured wheel rates after 0.3 s of a small push (1 N, 1 N, 0.05 N m), and the x acceleration
and slip under a demand of f a* (a* = mu g / sqrt 2, tau = M_eq f a*, M_eq = m + 4 Iw / r^2).

Also the CPU time of one control period (``advance``, and ``lumped_disturbance`` +
``advance`` for the MuJoCo plant). Run: ``PYTHONPATH=python python scripts/plant_table.py``
(needs ``mujoco``).
"""

from __future__ import annotations

import math
import time

import numpy as np

from mecanum_adrc import PaperPlant, Sensors, WheeledPlant
from mecanum_adrc.mujoco_plant import MujocoPlant

DT = 1e-3


def run(plant, tau, seconds):
    for _ in range(int(round(seconds / DT))):
        plant.advance(tau)


def responses(make):
    out = {}
    p = make()
    p.reset([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    run(p, [5.0, 0.0, 0.0], 0.5)
    v_push = p.velocity[0]
    out["forward push: vx at 0.5 s (m/s)"] = v_push
    run(p, [0.0, 0.0, 0.0], 1.0)
    out["coast: vx(1.5 s) / vx(0.5 s)"] = p.velocity[0] / v_push
    p.reset([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    run(p, [0.0, 5.0, 0.0], 0.5)
    out["lateral push: vy at 0.5 s (m/s)"] = p.velocity[1]
    p.reset([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    run(p, [0.0, 0.0, 0.2], 0.5)
    out["yaw push: w at 0.5 s (rad/s)"] = p.velocity[2]
    p.reset([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    run(p, [0.5, 0.0, 0.0], 1.0)
    out["creep: x after 1 s at 0.5 N (m)"] = p.pose[0]
    return out


def cost(plant, with_gamma=False, periods=2000):
    plant.reset([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    tau = np.array([2.0, 1.0, 0.05])
    # CPU time of this process (the machine is shared: wall time would count the others)
    t0 = time.process_time()
    for _ in range(periods):
        if with_gamma:
            plant.lumped_disturbance(tau)
        plant.advance(tau)
    return (time.process_time() - t0) / periods * 1e6


def kinematic_agreement():
    p = MujocoPlant()
    for i, (name, tau) in enumerate(
        (("forward", [1.0, 0.0, 0.0]), ("lateral", [0.0, 1.0, 0.0]), ("yaw", [0.0, 0.0, 0.05]))
    ):
        p.reset([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        run(p, tau, 0.3)
        nu, kin = p.body_twist, p.kin.body_twist(p.wheel_rate)
        off = max(abs(nu[j]) for j in range(3) if j != i) / abs(nu[i])
        print(
            f"| {name} | {nu[i]:.5g} | {kin[i]:.5g} | {100 * (nu[i] / kin[i] - 1):+.2f} % "
            f"| {off:.1e} | {np.max(np.abs(p.wheel_slip)):.2e} |"
        )


def slip_table():
    p = MujocoPlant()
    r = p.robot
    m_eq = r.mass + 4 * r.wheel_inertia / r.wheel_radius**2
    a_star = p.friction * 9.80665 / math.sqrt(2)
    for f in (0.5, 0.9, 1.2, 3.0):
        p.reset([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        run(p, [f * a_star * m_eq, 0.0, 0.0], 0.02)
        v0, t0 = p.velocity[0], p.time
        run(p, [f * a_star * m_eq, 0.0, 0.0], 0.06)
        acc = (p.velocity[0] - v0) / (p.time - t0)
        surf = r.wheel_radius * p.wheel_rate
        print(
            f"| {f} | {acc / a_star:.3f} | {np.max(np.abs(p.wheel_slip)) * 1e3:.3g} "
            f"| {np.min(surf) / p.body_twist[0]:.3f} |"
        )


def main():
    print(
        "| push | body twist | body_twist(wheel rates) | difference | off-axis / on-axis "
        "| max slip (m/s) |"
    )
    print("|---|---|---|---|---|---|")
    kinematic_agreement()
    print("\n| demand f (a*) | acceleration (a*) | max slip (mm/s) | min r phi' / vx |")
    print("|---|---|---|---|")
    slip_table()
    print()

    plants = {
        "PaperPlant": PaperPlant,
        "WheeledPlant": lambda: WheeledPlant(sensors=Sensors.ideal()),
        "MujocoPlant": MujocoPlant,
    }
    rows = {name: responses(make) for name, make in plants.items()}
    keys = list(next(iter(rows.values())))
    print("| response | " + " | ".join(plants) + " |")
    print("|---|" + "---|" * len(plants))
    for k in keys:
        print(f"| {k} | " + " | ".join(f"{rows[n][k]:.4g}" for n in plants) + " |")
    costs = [cost(make()) for make in plants.values()]
    print("| cost of advance (us per period) | " + " | ".join(f"{c:.3g}" for c in costs) + " |")
    print(f"\nMujocoPlant, lumped_disturbance + advance: {cost(MujocoPlant(), True):.3g} us/period")


if __name__ == "__main__":
    main()
