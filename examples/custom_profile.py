"""A custom time scaling: a cosine ("harmonic") profile, tracked on the paper's plant.

s(t) = (1 - cos(pi t / T)) / 2 has zero velocity at both ends but, like the cubic, a jump in
acceleration (pi^2 / (2 T^2)) at the start and the end.
"""

import numpy as np

from mecanum_adrc import Controller, PaperPlant, metrics, profiles, simulate

T = 2.0


def harmonic(t):
    """s, s', s'', s''' of the cosine time scaling on 0 <= t <= T."""
    w = np.pi / T
    return (
        0.5 * (1 - np.cos(w * t)),
        0.5 * w * np.sin(w * t),
        0.5 * w**2 * np.cos(w * t),
        -0.5 * w**3 * np.sin(w * t),
    )


start, goal = [0.0, 0.0, 0.0], [-0.4, 0.4, 0.0]
prof = profiles.from_scaling(start, goal, profiles.CallableScaling(harmonic, T), kind="harmonic")
ref = profiles.grid(prof, dt=1e-3, t_end=T + 2.0)

res = simulate(Controller(), PaperPlant(), ref.position, ref.velocity, ref.acceleration)
print("RMSE (m, m, rad):", metrics.rmse(res.pose, res.pos_ref))
print("initial reference acceleration (m/s^2):", ref.acceleration[0], "= D pi^2/(2 T^2)")
