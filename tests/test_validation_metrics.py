"""Validation of the public API, table-driven: ``mecanum_adrc.metrics``.

The case builders, the invalid classes and the check of one case are in ``validation_cases.py``;
``test_validation_coverage.py`` checks that every public callable has cases.
"""

from __future__ import annotations

import numpy as np
import pytest
from validation_cases import (
    INF,
    NAN,
    SAME,
    SHAPE,
    TYPE,
    VALUE,
    Case,
    Cases,
    case_ids,
    check,
    vector_table,
)

from mecanum_adrc import (
    metrics,
)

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


def _time_table():
    t = M_T
    big = np.zeros(2 * t.size)
    big[::2] = t
    return {
        "nan_element": (np.r_[t[:-1], NAN], VALUE),
        "+inf_element": (np.r_[t[:-1], INF], VALUE),
        "-inf_element": (np.r_[-INF, t[1:]], VALUE),
        "decreasing": (t[::-1].copy(), VALUE),
        "repeated": (np.r_[t[:1], t[:-1]], VALUE),
        "2d": (t[None, :].copy(), SHAPE),
        "wrong_length": (t[:-1].copy(), SHAPE),
        "str": ("abc", TYPE),
        "complex_array": (t + 1j, TYPE),
        "object": (object(), TYPE),
        "dict": ({"t": 1.0}, TYPE),
        "None": (None, TYPE),
        "bool_array": (t > 3, TYPE),
        "noncontig": (big[::2], SAME, t.copy()),
        "int_array": (t.astype(np.int64), SAME, t.copy()),
    }


def _setpoint(cid, arg, build, valid):
    """start/goal of the metrics: a scalar or one value per axis."""
    t = vector_table(valid, "finite", True)
    t["bool"] = (True, TYPE)
    t["scalar_nan"] = (NAN, VALUE)
    CASES.emit(cid, arg, build, t)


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
    CASES.emit(f"metrics.{_name}", "t", lambda v, f=_fn: f(t=v), _time_table())
    CASES.signal(f"metrics.{_name}", "y", lambda v, f=_fn: f(y=v), valid=M_Q)
    _setpoint(f"metrics.{_name}", "start", lambda v, f=_fn: f(s=v), M_START)
    _setpoint(f"metrics.{_name}", "goal", lambda v, f=_fn: f(g=v), M_GOAL)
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
        extra={"fewer_columns": (M_REF[:, :2].copy(), SHAPE)},
    )
CASES.emit(
    "metrics.rmse",
    "t",
    lambda v: metrics.rmse(M_Q, M_REF, t=v),
    {k: v for k, v in _time_table().items() if k != "None"},
)  # t=None: sample RMSE
for _name in ("iae", "ise", "itae"):
    _fn = getattr(metrics, _name)
    CASES.emit(f"metrics.{_name}", "t", lambda v, f=_fn: f(v, M_E), _time_table())
    CASES.signal(f"metrics.{_name}", "e", lambda v, f=_fn: f(M_T, v), valid=M_E)
CASES.emit(
    "metrics.steady_state_error",
    "t",
    lambda v: metrics.steady_state_error(v, M_Q, M_GOAL),
    _time_table(),
)
CASES.signal(
    "metrics.steady_state_error",
    "y",
    lambda v: metrics.steady_state_error(M_T, v, M_GOAL),
    valid=M_Q,
)
_setpoint(
    "metrics.steady_state_error", "goal", lambda v: metrics.steady_state_error(M_T, M_Q, v), M_GOAL
)
CASES.scalar(
    "metrics.steady_state_error",
    "window",
    lambda v: metrics.steady_state_error(M_T, M_Q, M_GOAL, window=v),
    valid=5.0,
    domain="positive",
    extra={"longer_than_record": (100.0, VALUE)},
)
CASES.signal(
    "metrics.peak_abs",
    "tau",
    metrics.peak_abs,
    valid=M_TAU,
    skip=("wrong_length",),
    extra={"scalar": (1.0, SHAPE), "empty": (np.zeros(0), SHAPE)},
)
CASES.emit("metrics.control_energy", "t", lambda v: metrics.control_energy(v, M_TAU), _time_table())
CASES.signal("metrics.control_energy", "tau", lambda v: metrics.control_energy(M_T, v), valid=M_TAU)
CASES.emit(
    "metrics.mechanical_work",
    "t",
    lambda v: metrics.mechanical_work(v, M_TAU, M_QDOT),
    _time_table(),
)
CASES.signal(
    "metrics.mechanical_work", "tau", lambda v: metrics.mechanical_work(M_T, v, M_QDOT), valid=M_TAU
)
CASES.signal(
    "metrics.mechanical_work",
    "qdot",
    lambda v: metrics.mechanical_work(M_T, M_TAU, v),
    valid=M_QDOT,
    extra={"fewer_columns": (M_QDOT[:, :2].copy(), SHAPE)},
)
CASES.flag(
    "metrics.mechanical_work",
    "per_axis",
    lambda v: metrics.mechanical_work(M_T, M_TAU, M_QDOT, per_axis=v),
)
for _name in ("jerk", "peak_jerk"):
    _fn = getattr(metrics, _name)
    CASES.emit(f"metrics.{_name}", "t", lambda v, f=_fn: f(v, M_Q), _time_table())
    CASES.signal(f"metrics.{_name}", "q", lambda v, f=_fn: f(M_T, v), valid=M_Q)
    CASES.extra(
        f"metrics.{_name}",
        "t",
        lambda v, f=_fn: f(v, M_Q[:3]),
        {"three_samples": (M_T[:3].copy(), SHAPE)},
    )
_setpoint(
    "metrics.held_axis_scale", "start", lambda v: metrics.held_axis_scale(v, M_GOAL, 1.0), M_START
)
_setpoint(
    "metrics.held_axis_scale", "goal", lambda v: metrics.held_axis_scale(M_START, v, 1.0), M_GOAL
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


def _summary(t=M_T, q=M_Q, ref=M_REF, start=M_START, goal=M_GOAL, **kw):
    kw = {"tau": M_TAU, "qdot": M_QDOT, "scale": M_SCALE, **kw}
    return metrics.summary(t, q, ref, start, goal, **kw)


CASES.emit("metrics.summary", "t", lambda v: _summary(t=v), _time_table())
CASES.signal("metrics.summary", "q", lambda v: _summary(q=v), valid=M_Q)
CASES.signal(
    "metrics.summary",
    "ref",
    lambda v: _summary(ref=v),
    valid=M_REF,
    extra={"fewer_columns": (M_REF[:, :2].copy(), SHAPE)},
)
_setpoint("metrics.summary", "start", lambda v: _summary(start=v), M_START)
_setpoint("metrics.summary", "goal", lambda v: _summary(goal=v), M_GOAL)
CASES.signal(
    "metrics.summary",
    "tau",
    lambda v: _summary(tau=v),
    valid=M_TAU,
    skip=("None",),
    extra={"fewer_columns": (M_TAU[:, :2].copy(), SHAPE)},
)
CASES.signal("metrics.summary", "qdot", lambda v: _summary(qdot=v), valid=M_QDOT, skip=("None",))
CASES.per_axis(
    "metrics.summary",
    "scale",
    lambda v: _summary(scale=v),
    valid=[10, 10, 10],
    domain="positive",
    skip=("-inf_element",),
    extra={"missing_for_held_axis": (None, VALUE)},
)
CASES.scalar(
    "metrics.summary",
    "band",
    lambda v: _summary(band=v),
    domain="positive",
    extra={"one": (1.0, VALUE)},
)
CASES.scalar(
    "metrics.summary", "window", lambda v: _summary(window=v), valid=4.0, domain="positive"
)
CASES.scalar("metrics.summary", "atol", lambda v: _summary(atol=v), valid=0.0, domain="nonneg")


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_invalid_input(case: Case) -> None:
    check(case)
