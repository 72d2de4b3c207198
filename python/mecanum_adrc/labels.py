"""Names shared by the experiment, the Monte-Carlo runs, the command line and the figures."""

from __future__ import annotations

__all__ = ["AXES", "LABELS"]

#: The axes of the pose, in the order of every (.., 3) array: (m, m, rad).
AXES: tuple[str, str, str] = ("x", "y", "theta")

#: Display names of the profiles (and of their shaped runs); the paper calls the cubic time
#: scaling "S-Curve".
LABELS: dict[str, str] = {
    "step": "step",
    "trapezoid": "trapezoid",
    "cubic": "S-curve (cubic)",
    "quintic": "quintic",
    "jerk_limited": "jerk-limited",
}
LABELS.update({f"{k}_shaped": f"{v} +shaping" for k, v in list(LABELS.items())})
