"""Reference generator: straight-line motion profiles for the (x, y, theta) pose.

A reference is a *path* plus a *time scaling* (Lynch and Park, *Modern Robotics*, ch. 9; the
paper's Definition 3.1). The path here is the straight segment from a start pose to a goal pose,

    x_d(t) = start + (goal - start) s(t),        s : [0, T] -> [0, 1],

so all three axes share one time scaling and the robot stays on the segment. The time scalings are

* :class:`StepScaling` -- ``s = 1`` for ``t >= 0`` (duration 0);
* :class:`TrapezoidalScaling` -- constant acceleration, cruise, constant deceleration (triangular
  when the cruise velocity cannot be reached);
* :class:`CubicScaling` -- ``3u^2 - 2u^3``, ``u = t/T`` (the paper's "S-curve", eqs. 10-11);
* :class:`QuinticScaling` -- ``10u^3 - 15u^4 + 6u^5``;
* :class:`JerkLimitedScaling` -- the seven-segment jerk-limited S-curve;
* :class:`CallableScaling` -- any user function, or subclass :class:`TimeScaling`.

End-of-motion policy (eq. 11): the formulas are evaluated on the closed interval ``0 <= t <= T``
(so at ``t = T`` the acceleration and jerk are the left limits of the last segment); for
``t > T`` the goal is held with zero velocity, acceleration and jerk. Negative or NaN times raise
:class:`~mecanum_adrc.exceptions.InvalidParameterError`; ``t = +inf`` is accepted and holds the
goal.

Units: positions m (x, y) and rad (theta); velocities m/s, rad/s; accelerations m/s^2, rad/s^2;
jerks m/s^3, rad/s^3; time s. The time scaling ``s`` is dimensionless, so its limits are in
1/s, 1/s^2, 1/s^3.

Everything is vectorized over the sample times: no Python loop runs per sample point.

Layout: ``scalings`` (the time scalings), ``_profile`` (:class:`Profile` and its factories),
``_jerk`` (the seven-segment jerk-limited solver), ``_pieces`` (the piecewise-polynomial engine)
and ``_samples`` (the result types and the check of sample times). Every public name is
importable from ``mecanum_adrc.profiles``.
"""

from __future__ import annotations

from ..exceptions import (  # noqa: F401  (importable from here, as from the former module)
    InvalidParameterError,
    InvalidTypeError,
    ShapeError,
)
from ._jerk import JerkLimitedTimes, jerk_limited_times, jerk_limited_trajectory
from ._profile import (
    PROFILES,
    Profile,
    cubic,
    from_scaling,
    grid,
    jerk_limited,
    make,
    quintic,
    step,
    trapezoid,
)
from ._samples import ProfileSample, ScalingSample
from .scalings import (
    CallableScaling,
    CubicScaling,
    JerkLimitedScaling,
    QuinticScaling,
    StepScaling,
    TimeScaling,
    TrapezoidalScaling,
)

__all__ = [
    "ScalingSample",
    "ProfileSample",
    "TimeScaling",
    "StepScaling",
    "TrapezoidalScaling",
    "CubicScaling",
    "QuinticScaling",
    "JerkLimitedScaling",
    "CallableScaling",
    "JerkLimitedTimes",
    "jerk_limited_times",
    "jerk_limited_trajectory",
    "Profile",
    "step",
    "trapezoid",
    "cubic",
    "quintic",
    "jerk_limited",
    "from_scaling",
    "make",
    "grid",
    "PROFILES",
]
