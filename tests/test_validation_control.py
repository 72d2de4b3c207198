"""Validation of the public API, table-driven: the controller and its parts.

Robot, Gains (and the closed-form tuning), Controller (its methods, snapshots and restores),
Kinematics, Butterworth.

Builders and checks: ``validation_cases.py``; completeness: ``test_validation_coverage.py``.
"""

from __future__ import annotations

from functools import partial
from typing import Any

import numpy as np
import pytest
from validation_cases import (
    HOLD,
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
    keyword,
)

from mecanum_adrc import (
    Butterworth,
    Controller,
    Gains,
    Kinematics,
    LinearAdrc,
    Pid,
    Robot,
    tuning_report,
)

CASES = Cases()


ZERO3 = [0.0, 0.0, 0.0]
POS = [1.0, -1.0, 0.0]
#: Gains for periods of 1-2 s: a cut-off below Nyquist and a loop inside the discrete stability
# region there (K2 dt < 2, docs/model.md section 10).
G05 = Gains(cutoff=0.5, c1=0.5, c2=0.05, c3=0.5, k1=0.01, k2=0.2)


def _ctrl(**kw) -> Controller:
    """A controller after a few steps (non-trivial state)."""
    c = Controller(**kw)
    c.reset(ZERO3)
    for k in range(3):
        c.step([1e-3 * k, -1e-3 * k, 0.0], [0.1, -0.1, 0.0])
    return c


def _stepped(*args, make=_ctrl, **kw):
    c = make()
    out = c.step(*args, **kw)
    return out, c.status, c.snapshot()


def _held(y, *, make=_ctrl, into=False):
    """(previous output, output, status) of a step with measurement ``y``."""
    c = make()
    prev = c.step(ZERO3, POS)
    if into:
        out = np.zeros(3)
        c.step_into(out, y, POS)
    else:
        out = c.step(y, POS)
    return prev, out, c.status


def _step_into(*args, **kw):
    c = _ctrl()
    out = np.zeros(3)
    c.step_into(out, *args, **kw)
    return out, c.snapshot()


def _step_out(out):
    c = _ctrl()
    c.step_into(out, ZERO3, POS)
    return out


READONLY3 = np.zeros(3)
READONLY3.setflags(write=False)


def _policy(ctrl_kw, **kw):
    c = _ctrl(**ctrl_kw)
    c.set_policy(**kw)
    return c.snapshot()


def _stamped(t1, t2):
    c = _ctrl()
    c.step(ZERO3, POS, t=t1)
    return c.step(ZERO3, POS, t=t2)


def _after(method, *args, **kw):
    c = _ctrl()
    getattr(c, method)(*args, **kw)
    return c.snapshot()


_UNSET: Any = object()


def _batch(y=_UNSET, pos=_UNSET, vel=None, acc=None):
    n = 6
    y = np.zeros((n, 3)) if y is _UNSET else y
    pos = np.tile(POS, (n, 1)) if pos is _UNSET else pos
    c = _ctrl()
    return c.step_batch(y, pos, vel, acc), c.status


def _batch_held(y):
    """(row n-2, row n-1, status) when the last measurement row is ``y``."""
    ys = np.zeros((4, 3))
    ys[-1] = y
    c = _ctrl()
    tau = c.step_batch(ys, np.tile(POS, (4, 1)))
    return tau[-2], tau[-1], c.status


SNAP = _ctrl().snapshot()


def _marked_snapshot() -> tuple[np.ndarray, dict[str, int]]:
    """A snapshot of a controller with distinctive values, and where they are in the layout
    (found by value, so that the cases do not depend on the layout's offsets)."""
    c = Controller(Robot(mass=4.25), None, 1.25e-3, innovation_gate=0.375)
    c.reset([0.125, -0.25, 0.0625])
    for _ in range(7):
        c.step(None, POS)  # seven held steps: fault_count = held_steps = 7
    c.step([0.125, -0.25, 0.0625], POS, t=12.375)
    snap = c.snapshot()

    def where(x: float) -> int:
        hits = np.flatnonzero(snap == x)
        assert hits.size >= 1, x
        return int(hits[0])

    return snap, {
        "mass": where(4.25),
        "gate": where(0.375),
        "x1": where(c.x1_hat[0]),
        "tau": where(c.last_force[0]),
        "t_last": where(12.375),
        "fault_count": where(7.0),
    }


MARKED, AT = _marked_snapshot()


def _snap_with(key: str | int, x: float) -> np.ndarray:
    s = MARKED.copy()
    s[AT[key] if isinstance(key, str) else key] = x
    return s


def _restored(state):
    c = Controller()
    c.restore(state)
    return c.snapshot()


BATCH_ROWS = np.tile(POS, (6, 1))


# Robot ------------------------------------------------------------------------------------
_ROBOT = {"mass": "positive", "wheel_radius": "positive", "d1": "nonneg", "d2": "nonneg"}
_ROBOT.update(platform_inertia="positive", wheel_inertia="positive")
CASES.keywords("scalar", "Robot", Robot, {k: (1.0, dom) for k, dom in _ROBOT.items()})
CASES.vector("Robot", "friction", keyword(Robot, "friction"), valid=[2, 2, 1], domain="nonneg")
CASES.extra("Robot", "d1", lambda v: Robot(d1=v, d2=0.0), {"d1_plus_d2_zero": (0.0, VALUE)})

# Gains, Gains.from_bandwidth --------------------------------------------------------------
_GAIN_VALID = {
    "c1": ([250, 250, 250], "nonneg"),
    "c2": ([15, 15, 15], "nonneg"),
    "c3": ([2, 3, 2], "nonneg"),
    "cutoff": ([17, 25, 20], "positive"),
    "k1": ([25, 25, 25], "nonneg"),
    "k2": ([10, 10, 10], "nonneg"),
}
CASES.keywords("per_axis", "Gains", Gains, _GAIN_VALID)
CASES.per_axis(
    "Gains.from_bandwidth",
    "wn",
    lambda v: Gains.from_bandwidth(v),
    valid=[5, 4, 3],
    domain="positive",
    extra={"overflow": (1e200, VALUE)},
)
CASES.per_axis(
    "Gains.from_bandwidth",
    "zeta",
    lambda v: Gains.from_bandwidth(5.0, v),
    valid=[1, 2, 1],
    domain="nonneg",
)
_BANDWIDTH = {k: _GAIN_VALID[k] for k in ("c1", "cutoff")}
CASES.keywords("per_axis", "Gains.from_bandwidth", Gains.from_bandwidth, _BANDWIDTH)

# Gains.tune, tuning_report (the closed-form tuning, docs/tuning.md) ---------------------------
_TUNE = {
    "latency": (1.0, "nonneg"),
    "torque_limit": (2.0, "positive"),
    "ratio": (5.0, "positive"),
    "zeta": (1.0, "positive"),
    "noise_fraction": (0.5, "positive"),
}
for _f, _cid in ((Gains.tune, "Gains.tune"), (tuning_report, "tuning_report")):
    CASES.instance(_cid, "robot", partial(_f), wrong=Gains())
    CASES.scalar(_cid, "dt", lambda v, f=_f: f(None, v), valid=1.0, domain="positive")
    CASES.per_axis(_cid, "noise", keyword(_f, "noise"), valid=[1e-5, 1e-5, 1e-4], domain="nonneg")
    CASES.keywords("scalar", _cid, _f, _TUNE, required=True)
    CASES.extra(_cid, "ratio", keyword(_f, "ratio"), {"below_one": (0.5, VALUE)})
    CASES.extra(_cid, "noise_fraction", keyword(_f, "noise_fraction"), {"above_one": (2.0, VALUE)})

# Controller -------------------------------------------------------------------------------
CASES.instance("Controller", "robot", lambda v: Controller(v), wrong=Gains())
CASES.instance("Controller", "gains", lambda v: Controller(None, v), wrong=Robot())
CASES.scalar("Controller", "dt", lambda v: Controller(None, G05, v), valid=1.0, domain="positive")
CASES.extra("Controller", "dt", keyword(Controller, "dt"), {"above_nyquist": (0.5, VALUE)})
CASES.extra(
    "Controller",
    "cutoff",
    lambda v: Controller(gains=Gains(cutoff=v)),
    {"above_nyquist": (4000.0, VALUE)},
)
CASES.option("Controller", "observer", keyword(Controller, "observer"))
CASES.flag("Controller", "rejection", keyword(Controller, "rejection"))
CASES.flag("Controller", "strict", keyword(Controller, "strict"))
# the fault policy: the same checks in the constructor and in set_policy
_POLICY = {  # callable -> (build at a period dt, build with the default period, extra cases)
    "Controller": (
        lambda dt, **kw: Controller(None, G05, dt, **kw),
        lambda **kw: Controller(**kw),
        {"above_nyquist": (7.0, VALUE)},
    ),
    "Controller.set_policy": (
        lambda dt, **kw: _policy({"gains": G05, "dt": dt}, **kw),
        lambda **kw: _after("set_policy", **kw),
        {},
    ),
}
for _cid, (_at, _default, _dt_max_extra) in _POLICY.items():
    _above = {"above_dt": (3.0, VALUE)}
    _below = {"below_dt": (0.5, VALUE), **_dt_max_extra}
    _dt_min = partial(_at, 2.0)
    _dt_max = partial(_at, 1.0)
    CASES.keywords("scalar", _cid, _dt_min, {"dt_min": (1.0, "positive")}, extra=_above)
    CASES.keywords("scalar", _cid, _dt_max, {"dt_max": (2.0, "positive")}, extra=_below)
    _gate = {"innovation_gate": (1.0, "positive")}
    CASES.keywords("scalar", _cid, _default, _gate, skip=("+inf",))

# Controller.step: y is a measurement (faults are held), the reference must be valid
CASES.vector(
    "Controller.step",
    "y",
    lambda v: _held(v),
    valid=[0, 0, 0],
    **{"nan_element": HOLD, "+inf_element": HOLD, "-inf_element": HOLD},
)
CASES.extra("Controller.step", "y", lambda v: _held(v), {"None": (None, HOLD)})
CASES.extra(
    "Controller.step",
    "y",
    lambda v: _held(v, make=partial(_ctrl, strict=True)),
    {"None_strict": (None, VALUE), "nan_strict": ([NAN, 0.0, 0.0], VALUE)},
)
CASES.extra(
    "Controller.step",
    "y",
    lambda v: _held(v, make=partial(_ctrl, innovation_gate=0.01)),
    {"gated": ([5.0, 0.0, 0.0], HOLD)},
)
CASES.extra(
    "Controller.step",
    "y",
    lambda v: _held(v, make=partial(_ctrl, strict=True, innovation_gate=0.01)),
    {"gated_strict": ([5.0, 0.0, 0.0], VALUE)},
)
CASES.vector("Controller.step", "pos_ref", lambda v: _stepped(ZERO3, v), valid=POS, required=True)
CASES.vector("Controller.step", "vel_ref", lambda v: _stepped(ZERO3, POS, v), valid=[1, 0, -1])
CASES.vector("Controller.step", "acc_ref", lambda v: _stepped(ZERO3, POS, None, v), valid=[0, 2, 1])
CASES.scalar("Controller.step", "t", lambda v: _stepped(ZERO3, POS, t=v), valid=3.0)
CASES.extra(
    "Controller.step",
    "t",
    lambda v: _stamped(5.0, v),
    {"equal": (5.0, VALUE), "backwards": (4.0, VALUE)},
)

# Controller.step_into
CASES.emit(
    "Controller.step_into",
    "out",
    _step_out,
    {
        "list": ([0.0, 0.0, 0.0], TYPE),
        "int_array": (np.zeros(3, dtype=np.int64), TYPE),
        "float32": (np.zeros(3, dtype=np.float32), TYPE),
        "length4": (np.zeros(4), SHAPE),
        "2d": (np.zeros((1, 3)), SHAPE),
        "noncontig": (np.zeros(6)[::2], TYPE),  # documented: a contiguous, writeable array
        "readonly": (READONLY3, TYPE),
        "None": (None, TYPE),
    },
)
CASES.vector(
    "Controller.step_into",
    "y",
    lambda v: _held(v, into=True),
    valid=[0, 0, 0],
    **{"nan_element": HOLD, "+inf_element": HOLD, "-inf_element": HOLD},
)
CASES.extra("Controller.step_into", "y", lambda v: _held(v, into=True), {"None": (None, HOLD)})
CASES.vector(
    "Controller.step_into", "pos_ref", lambda v: _step_into(ZERO3, v), valid=POS, required=True
)
CASES.vector(
    "Controller.step_into", "vel_ref", lambda v: _step_into(ZERO3, POS, v), valid=[1, 0, -1]
)
CASES.vector(
    "Controller.step_into", "acc_ref", lambda v: _step_into(ZERO3, POS, None, v), valid=[0, 2, 1]
)
CASES.scalar("Controller.step_into", "t", lambda v: _step_into(ZERO3, POS, t=v), valid=3.0)

# Controller.step_batch: y rows are measurements (held like step), the reference must be valid
CASES.rows(
    "Controller.step_batch",
    "y",
    keyword(_batch, "y"),
    valid=np.zeros((6, 3)),
    skip=("nan_element", "+inf_element", "-inf_element"),
)
CASES.extra(
    "Controller.step_batch",
    "y",
    _batch_held,
    {
        "nan_row": ([NAN, 0.0, 0.0], HOLD),
        "inf_row": ([0.0, INF, 0.0], HOLD),
    },
)
CASES.rows(
    "Controller.step_batch",
    "pos_ref",
    keyword(_batch, "pos"),
    valid=BATCH_ROWS,
    extra={"fewer_rows": (BATCH_ROWS[:-1], SHAPE)},
)
CASES.rows(
    "Controller.step_batch",
    "vel_ref",
    keyword(_batch, "vel"),
    valid=BATCH_ROWS,
    required=False,
    extra={"more_rows": (np.tile(POS, (7, 1)), SHAPE)},
)
CASES.rows(
    "Controller.step_batch", "acc_ref", keyword(_batch, "acc"), valid=BATCH_ROWS, required=False
)

# Controller.reset, set_gains, set_policy
CASES.vector("Controller.reset", "y0", lambda v: _after("reset", v), valid=[1, 2, 0])
CASES.vector("Controller.reset", "v0", lambda v: _after("reset", ZERO3, v), valid=[1, 0, 1])
CASES.vector(
    "Controller.reset",
    "v0",
    lambda v: _after("reset", ZERO3, v, full=True),
    valid=[0, 1, 1],
    skip=("str", "object", "bool", "2d", "length2", "length4", "bytes"),
)
CASES.flag("Controller.reset", "full", lambda v: _after("reset", ZERO3, full=v))
CASES.instance(
    "Controller.set_gains", "gains", lambda v: _after("set_gains", v), wrong=Robot(), required=True
)
CASES.extra(
    "Controller.set_gains",
    "cutoff",
    lambda v: _after("set_gains", Gains(cutoff=v)),
    {"above_nyquist_at_dt_max": (3000.0, VALUE)},
)
CASES.flag("Controller.set_policy", "strict", lambda v: _after("set_policy", strict=v))

# Controller.restore, Controller.from_state
_STATE_TABLE: dict[str, tuple] = {
    "one_value_short": (SNAP[:-1].copy(), SHAPE),
    "one_value_long": (np.append(SNAP, 0.0), SHAPE),
    "empty": (np.zeros(0), SHAPE),
    "2d": (SNAP[None, :].copy(), SHAPE),
    "wrong_version": (_snap_with(0, MARKED[0] + 1.0), VALUE),
    "zeros": (np.zeros(SNAP.size), VALUE),
    "all_nan": (np.full(SNAP.size, NAN), VALUE),
    "negative_mass": (_snap_with("mass", -1.0), VALUE),
    "negative_gate": (_snap_with("gate", -1.0), VALUE),
    "nan_observer_state": (_snap_with("x1", NAN), VALUE),
    "inf_last_force": (_snap_with("tau", INF), VALUE),
    "inf_t_last": (_snap_with("t_last", INF), VALUE),
    "fractional_count": (_snap_with("fault_count", 7.5), VALUE),
    "negative_count": (_snap_with("fault_count", -7.0), VALUE),
    "str": ("abc", TYPE),
    "None": (None, TYPE),
    "dict": ({"state": 1.0}, TYPE),
    "object": (object(), TYPE),
    "complex_array": (SNAP + 0j, TYPE),
    "bool_list": ([True] * SNAP.size, TYPE),
    "bool_array": (np.ones(SNAP.size, dtype=bool), TYPE),
    "noncontig": (np.repeat(SNAP, 2)[::2], SAME, SNAP.copy()),
    "list": (SNAP.tolist(), SAME, SNAP.copy()),
}
_STATE_FIELDS = ("state", "mass", "innovation_gate")
CASES.emit("Controller.restore", _STATE_FIELDS, _restored, _STATE_TABLE)
CASES.emit(
    "Controller.from_state",
    _STATE_FIELDS,
    lambda v: Controller.from_state(v).snapshot(),
    _STATE_TABLE,
)

# Kinematics -------------------------------------------------------------------------------
CASES.instance("Kinematics", "robot", lambda v: Kinematics(v), wrong=Gains())
_KIN = Kinematics()
CASES.vector(
    "Kinematics.wheel_rates", "body_twist", _KIN.wheel_rates, valid=[1, -2, 1], required=True
)
CASES.vector(
    "Kinematics.body_twist", "wheel_rates", _KIN.body_twist, valid=[1, 2, 3, 4], n=4, required=True
)
CASES.vector("Kinematics.wheel_torques", "tau", _KIN.wheel_torques, valid=[3, -1, 1], required=True)
CASES.scalar(
    "Kinematics.wheel_torques", "theta", lambda v: _KIN.wheel_torques([1.0, 2.0, 0.0], v), valid=1.0
)
CASES.vector(
    "Kinematics.generalized_force",
    "wheel_torques",
    _KIN.generalized_force,
    valid=[1, -1, 2, 0],
    n=4,
    required=True,
)
CASES.scalar(
    "Kinematics.generalized_force",
    "theta",
    lambda v: _KIN.generalized_force([1.0, 0.0, 0.0, 1.0], v),
    valid=2.0,
)
for _m in ("world_to_body", "body_to_world"):
    CASES.vector(
        f"Kinematics.{_m}",
        "v",
        lambda v, m=_m: getattr(Kinematics, m)(v, 0.5),
        valid=[1, 2, 3],
        required=True,
    )
    CASES.scalar(
        f"Kinematics.{_m}",
        "theta",
        lambda v, m=_m: getattr(Kinematics, m)([1.0, 2.0, 0.0], v),
        valid=1.0,
        required=True,
    )
CASES.scalar("Kinematics.rotation", "theta", Kinematics.rotation, valid=1.0, required=True)

# Butterworth ------------------------------------------------------------------------------
CASES.per_axis(
    "Butterworth",
    "cutoff",
    lambda v: Butterworth(v, 1e-3),
    valid=[10, 20, 30],
    domain="positive",
    required=True,
    extra={"above_nyquist": (4000.0, VALUE)},
)
CASES.scalar(
    "Butterworth",
    "dt",
    lambda v: Butterworth(1.0, v),
    valid=1.0,
    domain="positive",
    required=True,
    extra={"above_nyquist": (10.0, VALUE)},
)
CASES.vector(
    "Butterworth.step",
    "u",
    lambda v: Butterworth([10.0, 20.0, 30.0], 1e-3).step(v),
    valid=[1, -1, 2],
    required=True,
)


# The baselines: LinearAdrc and Pid --------------------------------------------------------
CASES.per_axis(
    "LinearAdrc",
    "observer_bandwidth",
    lambda v: LinearAdrc(observer_bandwidth=v, controller_bandwidth=10.0),
    valid=[100, 150, 200],
    domain="positive",
    required=True,
    extra={"above_nyquist": (4000.0, VALUE)},
)
CASES.per_axis(
    "LinearAdrc",
    "controller_bandwidth",
    lambda v: LinearAdrc(observer_bandwidth=100.0, controller_bandwidth=v),
    valid=[10, 15, 20],
    domain="positive",
    required=True,
)
CASES.scalar(
    "LinearAdrc",
    "dt",
    lambda v: LinearAdrc(observer_bandwidth=0.1, controller_bandwidth=0.1, dt=v),
    valid=1.0,
    domain="positive",
)
CASES.vector(
    "LinearAdrc.step",
    "y",
    lambda v: LinearAdrc(observer_bandwidth=100.0, controller_bandwidth=10.0).step(v, POS),
    valid=[0.1, -0.1, 0.0],
    required=True,
)
CASES.per_axis(
    "Pid",
    "bandwidth",
    lambda v: Pid(bandwidth=v),
    valid=[5, 10, 20],
    domain="positive",
    required=True,
    extra={"kd_above_2_over_dt": (1000.0, VALUE)},
)
CASES.scalar(
    "Pid",
    "filter_ratio",
    lambda v: Pid(bandwidth=10.0, filter_ratio=v),
    valid=8.0,
    domain="positive",
)
CASES.vector(
    "Pid.step",
    "y",
    lambda v: Pid(bandwidth=10.0).step(v, POS),
    valid=[0.1, -0.1, 0.0],
    required=True,
)


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_invalid_input(case: Case) -> None:
    check(case)
