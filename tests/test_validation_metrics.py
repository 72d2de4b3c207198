"""Validation of the public API, table-driven: ``mecanum_adrc.metrics``.

Builders and checks: ``validation_cases.py``; completeness: ``test_validation_coverage.py``.
"""

from __future__ import annotations

import numpy as np
import pytest
from validation_cases import SHAPE, VALUE, Case, Cases, case_ids, check, keyword

from mecanum_adrc import metrics

CASES = Cases()

# metrics: integral-valued data, so that int arrays are valid spellings of the same input
M_T = np.arange(21.0)
_MX = np.array([0, 2, 4, 6, 8, 9, 10, 11, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10.0])
M_Q = np.column_stack([_MX, -_MX, np.r_[0.0, 1.0, 0.0, -1.0, np.zeros(17)]])
M_REF = np.column_stack([np.r_[0.0, np.full(20, 10.0)], np.r_[0.0, np.full(20, -10.0)], 0 * _MX])
M_E = M_Q - M_REF
M_TAU = np.column_stack([_MX - 5.0, 5.0 - _MX, np.r_[np.tile([1.0, -1.0], 10), 0.0]])
M_QDOT = np.diff(M_Q, axis=0, prepend=M_Q[:1])
M_START, M_GOAL = [0.0, 0.0, 0.0], [10.0, -10.0, 0.0]
M_SCALE = 10.0


# metrics ----------------------------------------------------------------------------------


def _fewer_columns(a: np.ndarray) -> dict:
    """The class of a second signal with fewer axes than the first."""
    return {"fewer_columns": (a[:, :2].copy(), SHAPE)}


_M_SIG = {
    "overshoot": lambda t=M_T, y=M_Q, s=M_START, g=M_GOAL, **k: metrics.overshoot(
        t, y, s, g, **{"scale": M_SCALE, **k}
    ),
    "peak_time": lambda t=M_T, y=M_Q, s=M_START, g=M_GOAL, **k: metrics.peak_time(t, y, s, g, **k),
    "rise_time": lambda t=M_T, y=M_Q, s=M_START, g=M_GOAL, **k: metrics.rise_time(t, y, s, g, **k),
    "settling_time": lambda t=M_T, y=M_Q, s=M_START, g=M_GOAL, **k: metrics.settling_time(
        t, y, s, g, **{"scale": M_SCALE, **k}
    ),
}
for _name, _fn in _M_SIG.items():
    CASES.times(f"metrics.{_name}", "t", lambda v, f=_fn: f(t=v), valid=M_T)
    CASES.signal(f"metrics.{_name}", "y", lambda v, f=_fn: f(y=v), valid=M_Q)
    CASES.setpoint(f"metrics.{_name}", "start", lambda v, f=_fn: f(s=v), valid=M_START)
    CASES.setpoint(f"metrics.{_name}", "goal", lambda v, f=_fn: f(g=v), valid=M_GOAL)
    CASES.scalar(f"metrics.{_name}", "atol", lambda v, f=_fn: f(atol=v), valid=0.0, domain="nonneg")
for _name in ("overshoot", "settling_time"):
    # entries of moving axes (x, y) are ignored and may be anything: invalid ones on theta
    CASES.per_axis(
        f"metrics.{_name}",
        "scale",
        lambda v, f=_M_SIG[_name]: f(scale=v),
        valid=[10, 10, 10],
        domain="positive",
        skip=("-inf_element",),
    )
for _k in ("low", "high"):
    CASES.scalar(
        "metrics.rise_time",
        _k,
        lambda v, k=_k: _M_SIG["rise_time"](**{k: v}),
        domain="positive",
        extra={"one": (1.0, VALUE)},
    )
CASES.extra(
    "metrics.rise_time",
    "low",
    lambda v: _M_SIG["rise_time"](low=v, high=0.5),
    {"not_below_high": (0.6, VALUE)},
)
CASES.scalar(
    "metrics.settling_time",
    "band",
    lambda v: _M_SIG["settling_time"](band=v),
    domain="positive",
    extra={"one": (1.0, VALUE)},
)

for _name in ("rmse", "max_abs_error"):
    _fn = getattr(metrics, _name)
    CASES.signal(f"metrics.{_name}", "y", lambda v, f=_fn: f(v, M_REF), valid=M_Q)
    CASES.signal(
        f"metrics.{_name}",
        "ref",
        lambda v, f=_fn: f(M_Q, v),
        valid=M_REF,
        extra=_fewer_columns(M_REF),
    )
CASES.times(
    "metrics.rmse",
    "t",
    lambda v: metrics.rmse(M_Q, M_REF, t=v),
    valid=M_T,
    skip=("None",),  # t=None: the sample RMSE
)
for _name in ("iae", "ise", "itae"):
    _fn = getattr(metrics, _name)
    CASES.times(f"metrics.{_name}", "t", lambda v, f=_fn: f(v, M_E), valid=M_T)
    CASES.signal(f"metrics.{_name}", "e", lambda v, f=_fn: f(M_T, v), valid=M_E)
_SSE = "metrics.steady_state_error"


def _sse(t=M_T, y=M_Q, goal=M_GOAL, **kw):
    return metrics.steady_state_error(t, y, goal, **kw)


CASES.times(_SSE, "t", keyword(_sse, "t"), valid=M_T)
CASES.signal(_SSE, "y", keyword(_sse, "y"), valid=M_Q)
CASES.setpoint(_SSE, "goal", keyword(_sse, "goal"), valid=M_GOAL)
_longer = {"longer_than_record": (100.0, VALUE)}
CASES.scalar(_SSE, "window", keyword(_sse, "window"), valid=5.0, domain="positive", extra=_longer)
CASES.signal(
    "metrics.peak_abs",
    "tau",
    metrics.peak_abs,
    valid=M_TAU,
    skip=("wrong_length",),
    extra={"scalar": (1.0, SHAPE), "empty": (np.zeros(0), SHAPE)},
)
CASES.times("metrics.control_energy", "t", lambda v: metrics.control_energy(v, M_TAU), valid=M_T)
CASES.signal("metrics.control_energy", "tau", lambda v: metrics.control_energy(M_T, v), valid=M_TAU)
CASES.times(
    "metrics.mechanical_work", "t", lambda v: metrics.mechanical_work(v, M_TAU, M_QDOT), valid=M_T
)
CASES.signal(
    "metrics.mechanical_work", "tau", lambda v: metrics.mechanical_work(M_T, v, M_QDOT), valid=M_TAU
)
CASES.signal(
    "metrics.mechanical_work",
    "qdot",
    lambda v: metrics.mechanical_work(M_T, M_TAU, v),
    valid=M_QDOT,
    extra=_fewer_columns(M_QDOT),
)
CASES.flag(
    "metrics.mechanical_work",
    "per_axis",
    lambda v: metrics.mechanical_work(M_T, M_TAU, M_QDOT, per_axis=v),
)
for _name in ("jerk", "peak_jerk"):
    _fn = getattr(metrics, _name)
    CASES.times(f"metrics.{_name}", "t", lambda v, f=_fn: f(v, M_Q), valid=M_T)
    CASES.signal(f"metrics.{_name}", "q", lambda v, f=_fn: f(M_T, v), valid=M_Q)
    CASES.extra(
        f"metrics.{_name}",
        "t",
        lambda v, f=_fn: f(v, M_Q[:3]),
        {"three_samples": (M_T[:3].copy(), SHAPE)},
    )
CASES.setpoint(
    "metrics.held_axis_scale",
    "start",
    lambda v: metrics.held_axis_scale(v, M_GOAL, 1.0),
    valid=M_START,
)

CASES.setpoint(
    "metrics.held_axis_scale",
    "goal",
    lambda v: metrics.held_axis_scale(M_START, v, 1.0),
    valid=M_GOAL,
)

CASES.scalar(
    "metrics.held_axis_scale",
    "lever_arm",
    lambda v: metrics.held_axis_scale(M_START, M_GOAL, v),
    valid=2.0,
    domain="positive",
    required=True,
)
CASES.extra(
    "metrics.held_axis_scale",
    "goal",
    lambda v: metrics.held_axis_scale(M_START, v, 1.0),
    {"no_move": (M_START, VALUE)},
)


_SUMMARY = "metrics.summary"


def _summary(t=M_T, q=M_Q, ref=M_REF, start=M_START, goal=M_GOAL, **kw):
    kw = {"tau": M_TAU, "qdot": M_QDOT, "scale": M_SCALE, **kw}
    return metrics.summary(t, q, ref, start, goal, **kw)


CASES.times(_SUMMARY, "t", keyword(_summary, "t"), valid=M_T)
CASES.signal(_SUMMARY, "q", keyword(_summary, "q"), valid=M_Q)
CASES.signal(_SUMMARY, "ref", keyword(_summary, "ref"), valid=M_REF, extra=_fewer_columns(M_REF))
CASES.setpoint(_SUMMARY, "start", keyword(_summary, "start"), valid=M_START)
CASES.setpoint(_SUMMARY, "goal", keyword(_summary, "goal"), valid=M_GOAL)
CASES.signal(
    _SUMMARY,
    "tau",
    keyword(_summary, "tau"),
    valid=M_TAU,
    skip=("None",),
    extra=_fewer_columns(M_TAU),
)
CASES.signal(_SUMMARY, "qdot", keyword(_summary, "qdot"), valid=M_QDOT, skip=("None",))
CASES.per_axis(
    _SUMMARY,
    "scale",
    keyword(_summary, "scale"),
    valid=[10, 10, 10],
    domain="positive",
    skip=("-inf_element",),
    extra={"missing_for_held_axis": (None, VALUE)},
)
CASES.scalar(
    _SUMMARY, "band", keyword(_summary, "band"), domain="positive", extra={"one": (1.0, VALUE)}
)
CASES.scalar(_SUMMARY, "window", keyword(_summary, "window"), valid=4.0, domain="positive")
CASES.scalar(_SUMMARY, "atol", keyword(_summary, "atol"), valid=0.0, domain="nonneg")


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_invalid_input(case: Case) -> None:
    check(case)
