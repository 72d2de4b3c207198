"""Validation of the public API, table-driven: ``mecanum_adrc.profiles``.

The profile factories, Profile, the time scalings and the jerk-limited solver.

Builders and checks: ``validation_cases.py``; completeness: ``test_validation_coverage.py``.
"""

from __future__ import annotations

import numpy as np
import pytest
from validation_cases import NAN, SAME, TYPE, VALUE, Case, Cases, case_ids, check

from mecanum_adrc import Robot, profiles

CASES = Cases()


S0, G1 = [0.0, 0.0, 0.0], [2.0, -1.0, 1.0]


# profiles ---------------------------------------------------------------------------------
for _name in ("step", "cubic", "quintic"):
    _fn = getattr(profiles, _name)
    _args = () if _name == "step" else (2.0,)
    CASES.vector(
        f"profiles.{_name}",
        "start",
        lambda v, f=_fn, a=_args: f(v, G1, *a),
        valid=S0,
        required=True,
    )
    CASES.vector(
        f"profiles.{_name}", "goal", lambda v, f=_fn, a=_args: f(S0, v, *a), valid=G1, required=True
    )
    if _name != "step":
        CASES.scalar(
            f"profiles.{_name}",
            "duration",
            lambda v, f=_fn: f(S0, G1, v),
            valid=2.0,
            domain="positive",
            required=True,
        )
CASES.vector(
    "profiles.trapezoid",
    "start",
    lambda v: profiles.trapezoid(v, G1, v_max=1.0, a_max=2.0),
    valid=S0,
    required=True,
)
CASES.per_axis(
    "profiles.trapezoid",
    "v_max",
    lambda v: profiles.trapezoid(S0, G1, v_max=v, a_max=2.0),
    valid=[1, 2, 1],
    domain="positive",
)
CASES.per_axis(
    "profiles.trapezoid",
    "a_max",
    lambda v: profiles.trapezoid(S0, G1, v_max=1.0, a_max=v),
    valid=[2, 2, 3],
    domain="positive",
)
CASES.scalar(
    "profiles.trapezoid",
    "duration",
    lambda v: profiles.trapezoid(S0, G1, duration=v, accel_fraction=0.25),
    valid=4.0,
    domain="positive",
)
CASES.scalar(
    "profiles.trapezoid",
    "accel_fraction",
    lambda v: profiles.trapezoid(S0, G1, duration=4.0, accel_fraction=v),
    domain="positive",
    extra={"above_half": (0.75, VALUE)},
)
CASES.extra(
    "profiles.trapezoid",
    "v_max",
    lambda v: profiles.trapezoid(S0, G1, a_max=v),
    {"missing_limit": (2.0, VALUE)},
)
CASES.vector(
    "profiles.jerk_limited",
    "start",
    lambda v: profiles.jerk_limited(v, G1, v_max=1.0, a_max=2.0, j_max=4.0),
    valid=S0,
    required=True,
)
for _k in ("v_max", "a_max", "j_max"):
    CASES.per_axis(
        "profiles.jerk_limited",
        _k,
        lambda v, k=_k: profiles.jerk_limited(
            S0, G1, **{"v_max": 1.0, "a_max": 2.0, "j_max": 4.0, k: v}
        ),
        valid=[4, 4, 3],
        domain="positive",
        required=True,
    )
_CALLABLE = lambda t: (t, np.ones_like(t), np.zeros_like(t), np.zeros_like(t))  # noqa: E731
CASES.instance(
    "profiles.from_scaling",
    "scaling",
    lambda v: profiles.from_scaling(S0, G1, v, 1.0),
    wrong=Robot(),
    required=True,
)
CASES.scalar(
    "profiles.from_scaling",
    "duration",
    lambda v: profiles.from_scaling(S0, G1, _CALLABLE, v),
    valid=1.0,
    domain="positive",
    required=True,
    # None is the documented default ("the scaling's own duration"); for a bare callable it is
    # a missing value, InvalidParameterError, tested in test_profiles.py.
    skip=("None",),
)
CASES.vector(
    "profiles.from_scaling",
    "start",
    lambda v: profiles.from_scaling(v, G1, profiles.CubicScaling(1.0)),
    valid=S0,
    required=True,
)
CASES.option(
    "profiles.make", "kind", lambda v: profiles.make(v, S0, G1, duration=1.0), required=True
)
CASES.extra(
    "profiles.make",
    "bogus",
    lambda v: profiles.make("cubic", S0, G1, duration=1.0, bogus=v),
    {"unknown_option": (1.0, VALUE)},
)
CASES.scalar(
    "profiles.make",
    "duration",
    lambda v: profiles.make("quintic", S0, G1, duration=v),
    valid=3.0,
    domain="positive",
    required=True,
)
_CUBIC = profiles.cubic(S0, G1, 2.0)
CASES.instance(
    "profiles.grid", "profile", lambda v: profiles.grid(v, 0.5), wrong=Robot(), required=True
)
CASES.scalar(
    "profiles.grid",
    "dt",
    lambda v: profiles.grid(_CUBIC, v),
    valid=1.0,
    domain="positive",
    required=True,
)
CASES.scalar(
    "profiles.grid", "t_end", lambda v: profiles.grid(_CUBIC, 0.5, v), valid=3.0, domain="nonneg"
)
CASES.scalar(
    "Profile.sample", "t", _CUBIC.sample, valid=1.0, domain="nonneg", required=True, skip=("+inf",)
)
CASES.extra(
    "Profile.sample",
    "t",
    _CUBIC.sample,
    {
        "nan_in_array": ([0.0, NAN, 1.0], VALUE),
        "negative_in_array": ([0.0, -0.5, 1.0], VALUE),
        "noncontig": (np.repeat([0.0, 0.5, 3.0], 2)[::2], SAME, np.array([0.0, 0.5, 3.0])),
        "int_array": (np.array([0, 1, 3]), SAME, np.array([0.0, 1.0, 3.0])),
        "complex_array": (np.array([0.0, 1.0]) + 1j, TYPE),
        "bool_array": (np.array([True, False]), TYPE),
    },
)
CASES.vector(
    "profiles.Profile",
    "start",
    lambda v: profiles.Profile(v, G1, profiles.StepScaling()),
    valid=S0,
    required=True,
)
CASES.instance(
    "profiles.Profile",
    "scaling",
    lambda v: profiles.Profile(S0, G1, v),
    wrong=_CALLABLE,
    required=True,
)
CASES.scalar(
    "profiles.StepScaling",
    "t",
    lambda v: profiles.StepScaling()(v),
    valid=1.0,
    domain="nonneg",
    required=True,
    skip=("+inf",),
)
for _k in ("v_max", "a_max"):
    CASES.scalar(
        "profiles.TrapezoidalScaling",
        _k,
        lambda v, k=_k: profiles.TrapezoidalScaling(**{"v_max": 1.0, "a_max": 2.0, k: v}),
        valid=1.0,
        domain="positive",
        required=True,
    )
CASES.scalar(
    "profiles.TrapezoidalScaling.from_duration",
    "duration",
    lambda v: profiles.TrapezoidalScaling.from_duration(v, accel_fraction=0.25),
    valid=4.0,
    domain="positive",
    required=True,
)
for _name in ("CubicScaling", "QuinticScaling"):
    CASES.scalar(
        f"profiles.{_name}",
        "duration",
        lambda v, n=_name: getattr(profiles, n)(v),
        valid=2.0,
        domain="positive",
        required=True,
    )
    CASES.scalar(
        f"profiles.{_name}",
        "t",
        lambda v, n=_name: getattr(profiles, n)(2.0)(v),
        valid=1.0,
        domain="nonneg",
        required=True,
        skip=("+inf",),
    )
for _k in ("v_max", "a_max", "j_max"):
    CASES.scalar(
        "profiles.JerkLimitedScaling",
        _k,
        lambda v, k=_k: profiles.JerkLimitedScaling(
            **{"v_max": 1.0, "a_max": 2.0, "j_max": 4.0, k: v}
        ),
        valid=2.0,
        domain="positive",
        required=True,
    )
CASES.instance(
    "profiles.CallableScaling",
    "func",
    lambda v: profiles.CallableScaling(v, 1.0),
    wrong=Robot(),
    required=True,
)
CASES.scalar(
    "profiles.CallableScaling",
    "duration",
    lambda v: profiles.CallableScaling(_CALLABLE, v),
    valid=1.0,
    domain="positive",
    required=True,
)
CASES.scalar(
    "profiles.jerk_limited_times",
    "distance",
    lambda v: profiles.jerk_limited_times(v, 1.0, 2.0, 4.0),
    valid=3.0,
    domain="nonneg",
    required=True,
)
for _i, _k in enumerate(("v_max", "a_max", "j_max")):
    CASES.scalar(
        "profiles.jerk_limited_times",
        _k,
        lambda v, i=_i: profiles.jerk_limited_times(3.0, *[v if j == i else 2.0 for j in range(3)]),
        valid=2.0,
        domain="positive",
        required=True,
    )
CASES.scalar(
    "profiles.jerk_limited_trajectory",
    "t",
    lambda v: profiles.jerk_limited_trajectory(v, 3.0, 1.0, 2.0, 4.0),
    valid=1.0,
    domain="nonneg",
    required=True,
    skip=("+inf",),
)
CASES.scalar(
    "profiles.jerk_limited_trajectory",
    "distance",
    lambda v: profiles.jerk_limited_trajectory(1.0, v, 1.0, 2.0, 4.0),
    valid=3.0,
    domain="nonneg",
    required=True,
)


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_invalid_input(case: Case) -> None:
    check(case)
