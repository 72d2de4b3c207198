"""Input validation of the whole public API, table-driven.

Every entry of :data:`CASES` is one public callable called with *one* argument replaced by a
member of an invalid class (NaN, +inf, -inf, zero or negative where positivity is required, wrong
length or dimension, wrong type, bool for a number, ...) or by an equivalent spelling that must be
accepted (an int for a float, a non-contiguous array). Expected outcomes:

- ``VALUE`` / ``SHAPE``: a :class:`MecanumAdrcError` of the ``ValueError`` family (values and
  shapes);
- ``TYPE``: an :class:`InvalidTypeError` (``MecanumAdrcError`` and ``TypeError``);
- ``SAME``: accepted, with a result equal (bit for bit) to the one of the reference spelling
  (the float, the contiguous copy);
- ``HOLD``: a measurement fault of ``Controller.step``: accepted, the previous output is returned
  and ``status`` is non-zero.

Every error message must name the argument. A pyo3 ``PanicException`` (a ``BaseException``) or a
builtin exception instead of the package's fails the case. The last test checks that every public
callable of ``mecanum_adrc``, ``mecanum_adrc.profiles`` and ``mecanum_adrc.metrics`` has cases.
"""

from __future__ import annotations

import collections
import dataclasses
import math
import os
import re
import tempfile
import warnings
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np
import pytest

import mecanum_adrc
from mecanum_adrc import (
    Butterworth,
    Contact,
    Controller,
    Disturbance,
    Gains,
    InvalidTypeError,
    Kinematics,
    MecanumAdrcError,
    Motor,
    Multipliers,
    PaperPlant,
    Robot,
    Sensors,
    SimulationResult,
    WheeledPlant,
    config,
    experiments,
    metrics,
    montecarlo,
    profiles,
)

NAN, INF = math.nan, math.inf

VALUE, SHAPE, TYPE, SAME, HOLD = "value", "shape", "type", "same", "hold"


@dataclasses.dataclass(frozen=True)
class Case:
    """One call of ``callable_id`` with argument ``arg`` replaced by a member of ``cls``."""

    callable_id: str
    cls: str
    arg: str | tuple[str, ...]  # name(s) of which one must appear in the error message
    call: Callable[[], Any]
    expect: str
    reference: Callable[[], Any] | None = None

    @property
    def arg_label(self) -> str:
        return self.arg if isinstance(self.arg, str) else self.arg[0]


CASES: list[Case] = []


def _emit(cid: str, arg: str | tuple[str, ...], build: Callable[[Any], Any], table, **over):
    """Add one case per entry ``cls -> (value, expect[, reference value])`` of ``table``;
    ``over`` replaces the expected outcome of some classes."""
    for cls, entry in table.items():
        expect = over.get(cls, entry[1])
        ref = partial(build, entry[2]) if expect == SAME else None
        CASES.append(Case(cid, cls, arg, partial(build, entry[0]), expect, ref))


# --------------------------------------------------------------------------------------------
# Invalid classes per kind of argument
# --------------------------------------------------------------------------------------------


def _scalar_table(valid, domain, required, skip=()):
    t: dict[str, tuple] = {"nan": (NAN, VALUE), "+inf": (INF, VALUE), "-inf": (-INF, VALUE)}
    if domain == "positive":
        t["zero"] = (0.0, VALUE)
        t["negative"] = (-1.0, VALUE)
    elif domain == "nonneg":
        t["negative"] = (-1.0, VALUE)
    t.update(
        {
            "str": ("abc", TYPE),
            "str_number": ("1.0", TYPE),
            "complex": (1.0 + 2.0j, TYPE),
            "object": (object(), TYPE),
            "dict": ({"value": 1.0}, TYPE),
            "bool": (True, TYPE),
        }
    )
    if required:
        t["None"] = (None, TYPE)
    if valid is not None and float(valid).is_integer():
        t["int"] = (int(valid), SAME, float(valid))
        t["numpy_int"] = (np.int64(int(valid)), SAME, float(valid))
    for k in skip:
        t.pop(k, None)
    return t


def _vector_table(valid, domain, required, n=3, skip=()):
    valid = [float(x) for x in valid]
    assert len(valid) == n

    def at(i, x):
        v = list(valid)
        v[i] = x
        return v

    t: dict[str, tuple] = {
        "nan_element": (at(n - 1, NAN), VALUE),
        "+inf_element": (at(n - 1, INF), VALUE),
        "-inf_element": (at(0, -INF), VALUE),
    }
    if domain == "positive":
        t["zero_element"] = (at(n - 1, 0.0), VALUE)
    if domain in ("positive", "nonneg"):
        t["negative_element"] = (at(n - 1, -1.0), VALUE)
    bools = [bool(k % 2 == 0) for k in range(n)]
    t.update(
        {
            f"length{n - 1}": (valid[:-1], SHAPE),
            f"length{n + 1}": (valid + [1.0], SHAPE),
            "2d": (np.array([valid]), SHAPE),
            "str": ("abcd"[:n], TYPE),
            "bytes": (b"abcd"[:n], TYPE),
            "complex_array": (np.array(valid) + 1j, TYPE),
            "object": (object(), TYPE),
            "dict_indexed": ({i: x for i, x in enumerate(valid)}, TYPE),
            "bool": (True, TYPE),
            "bool_list": (bools, TYPE),
            "bool_array": (np.array(bools), TYPE),
            "noncontig": (np.repeat(valid, 2)[::2], SAME, np.array(valid)),
        }
    )
    if required:
        t["None"] = (None, TYPE)
    if all(x.is_integer() for x in valid):
        ints = [int(x) for x in valid]
        t["int_list"] = (ints, SAME, valid)
        t["int_array"] = (np.array(ints, dtype=np.int64), SAME, np.array(valid))
    for k in skip:
        t.pop(k, None)
    return t


def scalar(cid, arg, build, *, valid=None, domain="finite", required=False, skip=(), extra=None):
    """A float argument: finite (``domain="finite"``), ``"positive"`` or ``"nonneg"``."""
    _emit(cid, arg, build, _scalar_table(valid, domain, required, skip))
    _emit(cid, arg, build, extra or {})


def vector(cid, arg, build, *, valid, n=3, domain="finite", required=False, skip=(), **over):
    """A sequence of ``n`` floats."""
    _emit(cid, arg, build, _vector_table(valid, domain, required, n, skip), **over)


def per_axis(cid, arg, build, *, valid, domain="finite", required=False, skip=(), extra=None):
    """A float (same on every axis) or a sequence of 3."""
    table = _scalar_table(valid[0], domain, required, skip)
    vec = _vector_table(valid, domain, required, 3, skip)
    table.update({k: v for k, v in vec.items() if k not in table})
    _emit(cid, arg, build, table)
    _emit(cid, arg, build, extra or {})


def rows(cid, arg, build, *, valid, required=True, skip=(), extra=None, **over):
    """An array of shape (N, 3)."""
    v = np.asarray(valid, dtype=np.float64)

    def at(i, j, x):
        a = v.copy()
        a[i, j] = x
        return a

    big = np.zeros((v.shape[0], 6))
    big[:, ::2] = v
    t: dict[str, tuple] = {
        "nan_element": (at(-1, 2, NAN), VALUE),
        "+inf_element": (at(-1, 0, INF), VALUE),
        "-inf_element": (at(0, 1, -INF), VALUE),
        "shape(N,2)": (v[:, :2].copy(), SHAPE),
        "shape(N,4)": (np.column_stack([v, v[:, :1]]), SHAPE),
        "1d": (v[:, 0].copy(), SHAPE),
        "3d": (v[:, :, None].copy(), SHAPE),
        "empty": (np.zeros((0, 3)), SHAPE),
        "str": ("abc", TYPE),
        "complex_array": (v + 1j, TYPE),
        "object": (object(), TYPE),
        "dict": ({"x": 1.0}, TYPE),
        "bool_array": (v != 0.0, TYPE),
        "noncontig": (big[:, ::2], SAME, v.copy()),
        "int_array": (v.astype(np.int64), SAME, v.copy()),
    }
    if required:
        t["None"] = (None, TYPE)
    for k in skip:
        t.pop(k, None)
    _emit(cid, arg, build, t, **over)
    _emit(cid, arg, build, extra or {})


def signal(cid, arg, build, *, valid, skip=(), extra=None):
    """A metrics signal: shape (N,) or (N, m), finite."""
    v = np.asarray(valid, dtype=np.float64)
    flat = v.reshape(-1)
    idx = np.unravel_index(flat.size - 1, v.shape)

    def at(x):
        a = v.copy()
        a[idx] = x
        return a

    big = np.zeros((v.shape[0] * 2,) + v.shape[1:])
    big[::2] = v
    t: dict[str, tuple] = {
        "nan_element": (at(NAN), VALUE),
        "+inf_element": (at(INF), VALUE),
        "-inf_element": (at(-INF), VALUE),
        "3d": (v.reshape(v.shape[0], -1)[:, :, None], SHAPE),
        "wrong_length": (v[:-1].copy(), SHAPE),
        "str": ("abc", TYPE),
        "complex_array": (v + 1j, TYPE),
        "object": (object(), TYPE),
        "dict": ({"x": 1.0}, TYPE),
        "None": (None, TYPE),
        "bool_array": (v != 0.0, TYPE),
        "noncontig": (big[::2], SAME, v.copy()),
        "int_array": (v.astype(np.int64), SAME, v.copy()),
    }
    for k in skip:
        t.pop(k, None)
    _emit(cid, arg, build, t)
    _emit(cid, arg, build, extra or {})


def flag(cid, arg, build, *, required=False):
    """A ``bool`` argument: numbers and strings are rejected (swapped arguments)."""
    t = {"int": (1, TYPE), "float": (1.0, TYPE), "str": ("yes", TYPE)}
    if required:
        t["None"] = (None, TYPE)
    _emit(cid, arg, build, t)


def count(cid, arg, build, *, valid, minimum, required=False, skip=(), extra=None):
    """An ``int`` argument >= ``minimum``."""
    t: dict[str, tuple] = {"negative": (-1, VALUE)}
    if minimum >= 1:
        t["zero"] = (0, VALUE)
    t.update(
        {
            "huge": (2**70, VALUE),
            "float": (valid + 0.5, TYPE),
            "integral_float": (float(valid), TYPE),
            "str": (str(valid), TYPE),
            "bool": (True, TYPE),
            "complex": (1j, TYPE),
            "numpy_int": (np.int64(valid), SAME, valid),
        }
    )
    if required:
        t["None"] = (None, TYPE)
    for k in skip:
        t.pop(k, None)
    _emit(cid, arg, build, t)
    _emit(cid, arg, build, extra or {})


def instance(cid, arg, build, *, wrong, required=False):
    """An instance of one of the package's classes."""
    t = {"int": (1, TYPE), "str": ("abc", TYPE), "wrong_class": (wrong, TYPE)}
    if required:
        t["None"] = (None, TYPE)
    _emit(cid, arg, build, t)


def option(cid, arg, build, *, required=False):
    """A string naming one of a fixed set of options."""
    t = {"unknown": ("no_such_option", VALUE), "int": (1, TYPE), "bytes": (b"abc", TYPE)}
    if required:
        t["None"] = (None, TYPE)
    _emit(cid, arg, build, t)


def extra(cid, arg, build, table):
    """Out-of-range values specific to one argument: ``{cls: (value, expect)}``."""
    _emit(cid, arg, build, table)


# --------------------------------------------------------------------------------------------
# Fixtures of the table (built once; every call builds its own fresh objects)
# --------------------------------------------------------------------------------------------

ZERO3 = [0.0, 0.0, 0.0]
POS = [1.0, -1.0, 0.0]
#: Gains with a cut-off low enough that integer periods (1 s, 2 s) are below Nyquist.
G05 = Gains(cutoff=0.5)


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
SIM_N = 20
SIM_POS = np.zeros((SIM_N, 3))
SIM_POS[5:] = [1.0, -1.0, 0.0]
SIM_ZERO = np.zeros((SIM_N, 3))


S0, G1 = [0.0, 0.0, 0.0], [2.0, -1.0, 1.0]


def _sample_times(duration: float) -> np.ndarray:
    return np.linspace(0.0, 1.5 * duration + 1.0, 9)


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

_MC_BASE = config.default_config()
MC_CFG = dataclasses.replace(
    _MC_BASE, experiment=dataclasses.replace(_MC_BASE.experiment, duration=0.1, settle=0.02)
)


def _mc(**kw):
    args: dict[str, Any] = {"profile": "cubic", "trials": 2, "seed": 0, "threads": 1}
    args.update(kw)
    cfg = args.pop("config", MC_CFG)
    return montecarlo.monte_carlo(cfg, **args)


def _load_toml(text: str):
    fd, path = tempfile.mkstemp(suffix=".toml")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        return config.load_config(path)
    finally:
        os.unlink(path)


# --------------------------------------------------------------------------------------------
# The table
# --------------------------------------------------------------------------------------------

# Robot ------------------------------------------------------------------------------------
for _k, _dom in [
    ("mass", "positive"),
    ("wheel_radius", "positive"),
    ("d1", "nonneg"),
    ("d2", "nonneg"),
    ("platform_inertia", "positive"),
    ("wheel_inertia", "positive"),
]:
    scalar("Robot", _k, lambda v, k=_k: Robot(**{k: v}), valid=1.0, domain=_dom)
vector("Robot", "friction", lambda v: Robot(friction=v), valid=[2, 2, 1], domain="nonneg")
extra("Robot", "d1", lambda v: Robot(d1=v, d2=0.0), {"d1_plus_d2_zero": (0.0, VALUE)})

# Gains, Gains.from_bandwidth --------------------------------------------------------------
_GAIN_VALID = {
    "c1": ([250, 250, 250], "nonneg"),
    "c2": ([15, 15, 15], "nonneg"),
    "c3": ([2, 3, 2], "nonneg"),
    "cutoff": ([17, 25, 20], "positive"),
    "k1": ([25, 25, 25], "nonneg"),
    "k2": ([10, 10, 10], "nonneg"),
}
for _k, (_v, _dom) in _GAIN_VALID.items():
    per_axis("Gains", _k, lambda v, k=_k: Gains(**{k: v}), valid=_v, domain=_dom)
per_axis(
    "Gains.from_bandwidth",
    "wn",
    lambda v: Gains.from_bandwidth(v),
    valid=[5, 4, 3],
    domain="positive",
    extra={"overflow": (1e200, VALUE)},
)
per_axis(
    "Gains.from_bandwidth",
    "zeta",
    lambda v: Gains.from_bandwidth(5.0, v),
    valid=[1, 2, 1],
    domain="nonneg",
)
for _k, (_v, _dom) in _GAIN_VALID.items():
    if _k in ("c1", "cutoff"):
        per_axis(
            "Gains.from_bandwidth",
            _k,
            lambda v, k=_k: Gains.from_bandwidth(**{k: v}),
            valid=_v,
            domain=_dom,
        )

# Controller -------------------------------------------------------------------------------
instance("Controller", "robot", lambda v: Controller(v), wrong=Gains())
instance("Controller", "gains", lambda v: Controller(None, v), wrong=Robot())
scalar("Controller", "dt", lambda v: Controller(None, G05, v), valid=1.0, domain="positive")
extra("Controller", "dt", lambda v: Controller(dt=v), {"above_nyquist": (0.5, VALUE)})
extra(
    "Controller",
    "cutoff",
    lambda v: Controller(gains=Gains(cutoff=v)),
    {"above_nyquist": (4000.0, VALUE)},
)
option("Controller", "observer", lambda v: Controller(observer=v))
flag("Controller", "rejection", lambda v: Controller(rejection=v))
flag("Controller", "strict", lambda v: Controller(strict=v))
scalar(
    "Controller",
    "dt_min",
    lambda v: Controller(None, G05, 2.0, dt_min=v),
    valid=1.0,
    domain="positive",
    extra={"above_dt": (3.0, VALUE)},
)
scalar(
    "Controller",
    "dt_max",
    lambda v: Controller(None, G05, 1.0, dt_max=v),
    valid=2.0,
    domain="positive",
    extra={"below_dt": (0.5, VALUE), "above_nyquist": (7.0, VALUE)},
)
scalar(
    "Controller",
    "innovation_gate",
    lambda v: Controller(innovation_gate=v),
    valid=1.0,
    domain="positive",
    skip=("+inf",),
)

# Controller.step: y is a measurement (faults are held), the reference must be valid
vector(
    "Controller.step",
    "y",
    lambda v: _held(v),
    valid=[0, 0, 0],
    **{"nan_element": HOLD, "+inf_element": HOLD, "-inf_element": HOLD},
)
extra("Controller.step", "y", lambda v: _held(v), {"None": (None, HOLD)})
extra(
    "Controller.step",
    "y",
    lambda v: _held(v, make=partial(_ctrl, strict=True)),
    {"None_strict": (None, VALUE), "nan_strict": ([NAN, 0.0, 0.0], VALUE)},
)
extra(
    "Controller.step",
    "y",
    lambda v: _held(v, make=partial(_ctrl, innovation_gate=0.01)),
    {"gated": ([5.0, 0.0, 0.0], HOLD)},
)
extra(
    "Controller.step",
    "y",
    lambda v: _held(v, make=partial(_ctrl, strict=True, innovation_gate=0.01)),
    {"gated_strict": ([5.0, 0.0, 0.0], VALUE)},
)
vector("Controller.step", "pos_ref", lambda v: _stepped(ZERO3, v), valid=POS, required=True)
vector("Controller.step", "vel_ref", lambda v: _stepped(ZERO3, POS, v), valid=[1, 0, -1])
vector("Controller.step", "acc_ref", lambda v: _stepped(ZERO3, POS, None, v), valid=[0, 2, 1])
scalar("Controller.step", "t", lambda v: _stepped(ZERO3, POS, t=v), valid=3.0)
extra(
    "Controller.step",
    "t",
    lambda v: _stamped(5.0, v),
    {"equal": (5.0, VALUE), "backwards": (4.0, VALUE)},
)

# Controller.step_into
_emit(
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
vector(
    "Controller.step_into",
    "y",
    lambda v: _held(v, into=True),
    valid=[0, 0, 0],
    **{"nan_element": HOLD, "+inf_element": HOLD, "-inf_element": HOLD},
)
extra("Controller.step_into", "y", lambda v: _held(v, into=True), {"None": (None, HOLD)})
vector("Controller.step_into", "pos_ref", lambda v: _step_into(ZERO3, v), valid=POS, required=True)
vector("Controller.step_into", "vel_ref", lambda v: _step_into(ZERO3, POS, v), valid=[1, 0, -1])
vector(
    "Controller.step_into", "acc_ref", lambda v: _step_into(ZERO3, POS, None, v), valid=[0, 2, 1]
)
scalar("Controller.step_into", "t", lambda v: _step_into(ZERO3, POS, t=v), valid=3.0)

# Controller.step_batch: y rows are measurements (held like step), the reference must be valid
rows(
    "Controller.step_batch",
    "y",
    lambda v: _batch(y=v),
    valid=np.zeros((6, 3)),
    skip=("nan_element", "+inf_element", "-inf_element"),
)
extra(
    "Controller.step_batch",
    "y",
    _batch_held,
    {
        "nan_row": ([NAN, 0.0, 0.0], HOLD),
        "inf_row": ([0.0, INF, 0.0], HOLD),
    },
)
rows(
    "Controller.step_batch",
    "pos_ref",
    lambda v: _batch(pos=v),
    valid=BATCH_ROWS,
    extra={"fewer_rows": (BATCH_ROWS[:-1], SHAPE)},
)
rows(
    "Controller.step_batch",
    "vel_ref",
    lambda v: _batch(vel=v),
    valid=BATCH_ROWS,
    required=False,
    extra={"more_rows": (np.tile(POS, (7, 1)), SHAPE)},
)
rows("Controller.step_batch", "acc_ref", lambda v: _batch(acc=v), valid=BATCH_ROWS, required=False)

# Controller.reset, set_gains, set_policy
vector("Controller.reset", "y0", lambda v: _after("reset", v), valid=[1, 2, 0])
vector("Controller.reset", "v0", lambda v: _after("reset", ZERO3, v), valid=[1, 0, 1])
vector(
    "Controller.reset",
    "v0",
    lambda v: _after("reset", ZERO3, v, full=True),
    valid=[0, 1, 1],
    skip=("str", "object", "bool", "2d", "length2", "length4", "bytes"),
)
flag("Controller.reset", "full", lambda v: _after("reset", ZERO3, full=v))
instance(
    "Controller.set_gains", "gains", lambda v: _after("set_gains", v), wrong=Robot(), required=True
)
extra(
    "Controller.set_gains",
    "cutoff",
    lambda v: _after("set_gains", Gains(cutoff=v)),
    {"above_nyquist_at_dt_max": (3000.0, VALUE)},
)
flag("Controller.set_policy", "strict", lambda v: _after("set_policy", strict=v))
scalar(
    "Controller.set_policy",
    "dt_min",
    lambda v: _policy({"gains": G05, "dt": 2.0}, dt_min=v),
    valid=1.0,
    domain="positive",
    extra={"above_dt": (3.0, VALUE)},
)
scalar(
    "Controller.set_policy",
    "dt_max",
    lambda v: _policy({"gains": G05, "dt": 1.0}, dt_max=v),
    valid=2.0,
    domain="positive",
    extra={"below_dt": (0.5, VALUE)},
)
scalar(
    "Controller.set_policy",
    "innovation_gate",
    lambda v: _after("set_policy", innovation_gate=v),
    valid=1.0,
    domain="positive",
    skip=("+inf",),
)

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
_emit("Controller.restore", _STATE_FIELDS, _restored, _STATE_TABLE)
_emit(
    "Controller.from_state",
    _STATE_FIELDS,
    lambda v: Controller.from_state(v).snapshot(),
    _STATE_TABLE,
)

# Kinematics -------------------------------------------------------------------------------
instance("Kinematics", "robot", lambda v: Kinematics(v), wrong=Gains())
_KIN = Kinematics()
vector("Kinematics.wheel_rates", "body_twist", _KIN.wheel_rates, valid=[1, -2, 1], required=True)
vector(
    "Kinematics.body_twist", "wheel_rates", _KIN.body_twist, valid=[1, 2, 3, 4], n=4, required=True
)
vector("Kinematics.wheel_torques", "tau", _KIN.wheel_torques, valid=[3, -1, 1], required=True)
scalar(
    "Kinematics.wheel_torques", "theta", lambda v: _KIN.wheel_torques([1.0, 2.0, 0.0], v), valid=1.0
)
vector(
    "Kinematics.generalized_force",
    "wheel_torques",
    _KIN.generalized_force,
    valid=[1, -1, 2, 0],
    n=4,
    required=True,
)
scalar(
    "Kinematics.generalized_force",
    "theta",
    lambda v: _KIN.generalized_force([1.0, 0.0, 0.0, 1.0], v),
    valid=2.0,
)
for _m in ("world_to_body", "body_to_world"):
    vector(
        f"Kinematics.{_m}",
        "v",
        lambda v, m=_m: getattr(Kinematics, m)(v, 0.5),
        valid=[1, 2, 3],
        required=True,
    )
    scalar(
        f"Kinematics.{_m}",
        "theta",
        lambda v, m=_m: getattr(Kinematics, m)([1.0, 2.0, 0.0], v),
        valid=1.0,
        required=True,
    )
scalar("Kinematics.rotation", "theta", Kinematics.rotation, valid=1.0, required=True)

# Butterworth ------------------------------------------------------------------------------
per_axis(
    "Butterworth",
    "cutoff",
    lambda v: Butterworth(v, 1e-3),
    valid=[10, 20, 30],
    domain="positive",
    required=True,
    extra={"above_nyquist": (4000.0, VALUE)},
)
scalar(
    "Butterworth",
    "dt",
    lambda v: Butterworth(1.0, v),
    valid=1.0,
    domain="positive",
    required=True,
    extra={"above_nyquist": (10.0, VALUE)},
)
vector(
    "Butterworth.step",
    "u",
    lambda v: Butterworth([10.0, 20.0, 30.0], 1e-3).step(v),
    valid=[1, -1, 2],
    required=True,
)

# Disturbance ------------------------------------------------------------------------------
per_axis("Disturbance.constant", "value", Disturbance.constant, valid=[1, -2, 3], required=True)
scalar("Disturbance.step", "time", lambda v: Disturbance.step(v, 1.0), valid=2.0, required=True)
per_axis(
    "Disturbance.step", "value", lambda v: Disturbance.step(1.0, v), valid=[1, 2, 3], required=True
)
per_axis(
    "Disturbance.sine",
    "amplitude",
    lambda v: Disturbance.sine(v, 1.0),
    valid=[1, 2, 3],
    required=True,
)
per_axis(
    "Disturbance.sine", "omega", lambda v: Disturbance.sine(1.0, v), valid=[2, 3, 4], required=True
)
per_axis("Disturbance.sine", "phase", lambda v: Disturbance.sine(1.0, 2.0, v), valid=[0, 1, 2])
rows("Disturbance.samples", "values", Disturbance.samples, valid=[[1, 2, 3], [4, 5, 6]])
scalar("Disturbance.at", "t", lambda v: Disturbance.sine(1.0, 2.0).at(v), valid=1.0, required=True)
count(
    "Disturbance.at",
    "k",
    lambda v: Disturbance.samples([[1.0, 2.0, 3.0]] * 3).at(0.0, v),
    valid=1,
    minimum=0,
)

# PaperPlant and its methods ---------------------------------------------------------------
instance("PaperPlant", "robot", lambda v: PaperPlant(v), wrong=Gains())
scalar("PaperPlant", "dt", lambda v: PaperPlant(dt=v), valid=1.0, domain="positive", required=True)
vector("PaperPlant", "mass_error", lambda v: PaperPlant(mass_error=v), valid=[1, 1, 0])
extra(
    "PaperPlant",
    "mass_error",
    lambda v: PaperPlant(mass_error=v),
    {"total_mass_not_positive": ([-100.0, 0.0, 0.0], VALUE)},
)
vector("PaperPlant", "friction_error", lambda v: PaperPlant(friction_error=v), valid=[1, 0, 0])
extra(
    "PaperPlant",
    "friction_error",
    lambda v: PaperPlant(friction_error=v),
    {"total_friction_negative": ([-100.0, 0.0, 0.0], VALUE)},
)
instance("PaperPlant", "disturbance", lambda v: PaperPlant(disturbance=v), wrong=Robot())
option("PaperPlant", "integrator", lambda v: PaperPlant(integrator=v), required=True)
count(
    "PaperPlant", "substeps", lambda v: PaperPlant(substeps=v), valid=10, minimum=1, required=True
)


def _pp_method(name, *args):
    p = PaperPlant()
    p.advance([1.0, -1.0, 0.5])
    r = getattr(p, name)(*args)
    return r, p.pose, p.velocity, p.time


vector("PaperPlant.reset", "q0", lambda v: _pp_method("reset", v), valid=[1, 2, 3])
vector("PaperPlant.reset", "v0", lambda v: _pp_method("reset", None, v), valid=[1, 0, 2])
vector(
    "PaperPlant.advance", "tau", lambda v: _pp_method("advance", v), valid=[1, 2, 3], required=True
)
vector(
    "PaperPlant.lumped_disturbance",
    "tau",
    lambda v: _pp_method("lumped_disturbance", v),
    valid=[1, 2, 3],
    required=True,
)

# Motor, Contact, Sensors, Multipliers -----------------------------------------------------
for _k, _v, _dom in [
    ("resistance", 2.0, "positive"),
    ("torque_constant", 1.0, "positive"),
    ("back_emf_constant", 1.0, "positive"),
    ("gear_ratio", 47.0, "positive"),
    ("efficiency", 1.0, "positive"),
    ("coulomb_friction", 0.0, "nonneg"),
    ("viscous_friction", 0.0, "nonneg"),
    ("rotor_inertia", 0.0, "nonneg"),
    ("friction_smoothing", 1.0, "positive"),
]:
    scalar("Motor", _k, lambda v, k=_k: Motor(**{k: v}), valid=_v, domain=_dom)
extra("Motor", "efficiency", lambda v: Motor(efficiency=v), {"above_one": (1.5, VALUE)})
for _k, _v, _dom in [
    ("voltage", 12.0, "positive"),
    ("no_load_speed", 23.0, "positive"),
    ("no_load_current", None, "positive"),
    ("stall_current", 5.0, "positive"),
    ("stall_torque", 2.0, "positive"),
    ("gear_ratio", 47.0, "positive"),
    ("efficiency", 1.0, "positive"),
    ("viscous_fraction", 1.0, "nonneg"),
    ("rotor_inertia", 0.0, "nonneg"),
    ("friction_smoothing", 1.0, "positive"),
]:
    scalar(
        "Motor.from_datasheet",
        _k,
        lambda v, k=_k: Motor.from_datasheet(**{k: v}),
        valid=_v,
        domain=_dom,
    )
extra(
    "Motor.from_datasheet",
    "viscous_fraction",
    lambda v: Motor.from_datasheet(viscous_fraction=v),
    {"above_one": (1.5, VALUE)},
)
_MOTOR = Motor()
scalar("Motor.no_load_wheel_rate", "voltage", _MOTOR.no_load_wheel_rate, valid=12.0, required=True)
scalar("Motor.stall_wheel_torque", "voltage", _MOTOR.stall_wheel_torque, valid=12.0, required=True)
scalar(
    "Motor.wheel_torque",
    "voltage",
    lambda v: _MOTOR.wheel_torque(v, 1.0),
    valid=12.0,
    required=True,
)
scalar(
    "Motor.wheel_torque",
    "wheel_rate",
    lambda v: _MOTOR.wheel_torque(12.0, v),
    valid=3.0,
    required=True,
)
for _k, _v, _dom in [
    ("friction", 1.0, "positive"),
    ("slip_velocity", 1.0, "positive"),
    ("roller_damping", 0.0, "nonneg"),
    ("gravity", 10.0, "positive"),
]:
    scalar("Contact", _k, lambda v, k=_k: Contact(**{k: v}), valid=_v, domain=_dom)
option("Sensors", "source", lambda v: Sensors(source=v), required=True)
for _k, _v, _dom in [
    ("tracker_noise", 0.0, "nonneg"),
    ("imu_noise", 0.0, "nonneg"),
    ("imu_bias", 1.0, "finite"),
]:
    scalar("Sensors", _k, lambda v, k=_k: Sensors(**{k: v}), valid=_v, domain=_dom)
count("Sensors", "encoder_counts", lambda v: Sensors(encoder_counts=v), valid=1000, minimum=1)
count("Sensors", "speed_window", lambda v: Sensors(speed_window=v), valid=5, minimum=1)
count("Sensors", "delay", lambda v: Sensors(delay=v), valid=2, minimum=0)
for _k in (
    "mass",
    "yaw_inertia",
    "wheel_inertia",
    "rotor_inertia",
    "contact_friction",
    "roller_damping",
    "resistance",
    "torque_constant",
    "back_emf_constant",
    "motor_friction",
    "efficiency",
):
    scalar(
        "Multipliers",
        _k,
        lambda v, k=_k: Multipliers(**{k: v}),
        valid=1.0,
        domain="positive",
        required=True,
    )

# WheeledPlant and its methods -------------------------------------------------------------
instance("WheeledPlant", "robot", lambda v: WheeledPlant(v), wrong=Gains())
scalar(
    "WheeledPlant",
    "dt",
    lambda v: WheeledPlant(dt=v, substeps=3000),
    valid=1.0,
    domain="positive",
    required=True,
)
for _k, _wrong in [
    ("motor", Contact()),
    ("contact", Motor()),
    ("sensors", Robot()),
    ("multipliers", Sensors()),
]:
    instance("WheeledPlant", _k, lambda v, k=_k: WheeledPlant(**{k: v}), wrong=_wrong)
scalar(
    "WheeledPlant",
    "battery_voltage",
    lambda v: WheeledPlant(battery_voltage=v),
    valid=12.0,
    domain="positive",
)
flag(
    "WheeledPlant",
    "friction_compensation",
    lambda v: WheeledPlant(friction_compensation=v),
    required=True,
)
count(
    "WheeledPlant",
    "substeps",
    lambda v: WheeledPlant(substeps=v),
    valid=20,
    minimum=1,
    extra={"too_few_for_stiffness": (1, VALUE)},
)
count(
    "WheeledPlant",
    "seed",
    lambda v: WheeledPlant(seed=v),
    valid=7,
    minimum=0,
    extra={"2**64": (2**64, VALUE)},
)
extra(
    "WheeledPlant",
    "efficiency",
    lambda v: WheeledPlant(multipliers=Multipliers(efficiency=v)),
    {"true_efficiency_above_one": (2.0, VALUE)},
)


def _wp_method(name, *args):
    p = WheeledPlant(sensors=Sensors.ideal())
    p.advance([1.0, -1.0, 0.5])
    r = getattr(p, name)(*args)
    return r, p.pose, p.velocity, p.time, p.wheel_rate


vector("WheeledPlant.reset", "q0", lambda v: _wp_method("reset", v), valid=[1, 2, 3])
vector("WheeledPlant.reset", "v0", lambda v: _wp_method("reset", None, v), valid=[0, 0, 1])
vector(
    "WheeledPlant.advance",
    "tau",
    lambda v: _wp_method("advance", v),
    valid=[1, 2, 0],
    required=True,
)
vector(
    "WheeledPlant.advance_voltages",
    "voltages",
    lambda v: _wp_method("advance_voltages", v),
    valid=[1, 2, 3, 4],
    n=4,
    required=True,
)
vector(
    "WheeledPlant.lumped_disturbance",
    "tau",
    lambda v: _wp_method("lumped_disturbance", v),
    valid=[1, 2, 0],
    required=True,
)

# simulate ---------------------------------------------------------------------------------


def _sim(controller=None, plant=None, pos=SIM_POS, vel=None, acc=None, q0=None):
    c = Controller() if controller is None else controller
    p = PaperPlant() if plant is None else plant
    return mecanum_adrc.simulate(c, p, pos, vel, acc, q0=q0)


instance(
    "simulate",
    "controller",
    lambda v: mecanum_adrc.simulate(v, PaperPlant(), SIM_POS),
    wrong=Robot(),
    required=True,
)
instance(
    "simulate",
    "plant",
    lambda v: mecanum_adrc.simulate(Controller(), v, SIM_POS),
    wrong=Disturbance.none(),
    required=True,
)
extra(
    "simulate", "dt", lambda v: _sim(plant=PaperPlant(dt=v)), {"plant_dt_mismatch": (2e-3, VALUE)}
)
rows("simulate", "pos", lambda v: _sim(pos=v), valid=SIM_POS)
rows(
    "simulate",
    "vel",
    lambda v: _sim(vel=v),
    valid=SIM_ZERO + [1.0, 0.0, 0.0],
    required=False,
    extra={"fewer_rows": (SIM_ZERO[:-1], SHAPE)},
)
rows(
    "simulate",
    "acc",
    lambda v: _sim(acc=v),
    valid=SIM_ZERO + [0.0, 1.0, 0.0],
    required=False,
    extra={"more_rows": (np.zeros((SIM_N + 1, 3)), SHAPE)},
)
vector("simulate", "q0", lambda v: _sim(q0=v), valid=[1, 0, 0])
rows(
    "simulate",
    "pos",
    lambda v: _sim(plant=WheeledPlant(sensors=Sensors.ideal()), pos=v),
    valid=SIM_POS,
    skip=("3d", "empty", "dict", "object", "bool_array", "int_array"),
)

# profiles ---------------------------------------------------------------------------------
for _name in ("step", "cubic", "quintic"):
    _fn = getattr(profiles, _name)
    _args = () if _name == "step" else (2.0,)
    vector(
        f"profiles.{_name}",
        "start",
        lambda v, f=_fn, a=_args: f(v, G1, *a),
        valid=S0,
        required=True,
    )
    vector(
        f"profiles.{_name}", "goal", lambda v, f=_fn, a=_args: f(S0, v, *a), valid=G1, required=True
    )
    if _name != "step":
        scalar(
            f"profiles.{_name}",
            "duration",
            lambda v, f=_fn: f(S0, G1, v),
            valid=2.0,
            domain="positive",
            required=True,
        )
vector(
    "profiles.trapezoid",
    "start",
    lambda v: profiles.trapezoid(v, G1, v_max=1.0, a_max=2.0),
    valid=S0,
    required=True,
)
per_axis(
    "profiles.trapezoid",
    "v_max",
    lambda v: profiles.trapezoid(S0, G1, v_max=v, a_max=2.0),
    valid=[1, 2, 1],
    domain="positive",
)
per_axis(
    "profiles.trapezoid",
    "a_max",
    lambda v: profiles.trapezoid(S0, G1, v_max=1.0, a_max=v),
    valid=[2, 2, 3],
    domain="positive",
)
scalar(
    "profiles.trapezoid",
    "duration",
    lambda v: profiles.trapezoid(S0, G1, duration=v, accel_fraction=0.25),
    valid=4.0,
    domain="positive",
)
scalar(
    "profiles.trapezoid",
    "accel_fraction",
    lambda v: profiles.trapezoid(S0, G1, duration=4.0, accel_fraction=v),
    domain="positive",
    extra={"above_half": (0.75, VALUE)},
)
extra(
    "profiles.trapezoid",
    "v_max",
    lambda v: profiles.trapezoid(S0, G1, a_max=v),
    {"missing_limit": (2.0, VALUE)},
)
vector(
    "profiles.jerk_limited",
    "start",
    lambda v: profiles.jerk_limited(v, G1, v_max=1.0, a_max=2.0, j_max=4.0),
    valid=S0,
    required=True,
)
for _k in ("v_max", "a_max", "j_max"):
    per_axis(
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
instance(
    "profiles.from_scaling",
    "scaling",
    lambda v: profiles.from_scaling(S0, G1, v, 1.0),
    wrong=Robot(),
    required=True,
)
scalar(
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
vector(
    "profiles.from_scaling",
    "start",
    lambda v: profiles.from_scaling(v, G1, profiles.CubicScaling(1.0)),
    valid=S0,
    required=True,
)
option("profiles.make", "kind", lambda v: profiles.make(v, S0, G1, duration=1.0), required=True)
extra(
    "profiles.make",
    "bogus",
    lambda v: profiles.make("cubic", S0, G1, duration=1.0, bogus=v),
    {"unknown_option": (1.0, VALUE)},
)
scalar(
    "profiles.make",
    "duration",
    lambda v: profiles.make("quintic", S0, G1, duration=v),
    valid=3.0,
    domain="positive",
    required=True,
)
_CUBIC = profiles.cubic(S0, G1, 2.0)
instance("profiles.grid", "profile", lambda v: profiles.grid(v, 0.5), wrong=Robot(), required=True)
scalar(
    "profiles.grid",
    "dt",
    lambda v: profiles.grid(_CUBIC, v),
    valid=1.0,
    domain="positive",
    required=True,
)
scalar(
    "profiles.grid", "t_end", lambda v: profiles.grid(_CUBIC, 0.5, v), valid=3.0, domain="nonneg"
)
scalar(
    "Profile.sample", "t", _CUBIC.sample, valid=1.0, domain="nonneg", required=True, skip=("+inf",)
)
extra(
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
vector(
    "profiles.Profile",
    "start",
    lambda v: profiles.Profile(v, G1, profiles.StepScaling()),
    valid=S0,
    required=True,
)
instance(
    "profiles.Profile",
    "scaling",
    lambda v: profiles.Profile(S0, G1, v),
    wrong=_CALLABLE,
    required=True,
)
scalar(
    "profiles.StepScaling",
    "t",
    lambda v: profiles.StepScaling()(v),
    valid=1.0,
    domain="nonneg",
    required=True,
    skip=("+inf",),
)
for _k in ("v_max", "a_max"):
    scalar(
        "profiles.TrapezoidalScaling",
        _k,
        lambda v, k=_k: profiles.TrapezoidalScaling(**{"v_max": 1.0, "a_max": 2.0, k: v}),
        valid=1.0,
        domain="positive",
        required=True,
    )
scalar(
    "profiles.TrapezoidalScaling.from_duration",
    "duration",
    lambda v: profiles.TrapezoidalScaling.from_duration(v, accel_fraction=0.25),
    valid=4.0,
    domain="positive",
    required=True,
)
for _name in ("CubicScaling", "QuinticScaling"):
    scalar(
        f"profiles.{_name}",
        "duration",
        lambda v, n=_name: getattr(profiles, n)(v),
        valid=2.0,
        domain="positive",
        required=True,
    )
    scalar(
        f"profiles.{_name}",
        "t",
        lambda v, n=_name: getattr(profiles, n)(2.0)(v),
        valid=1.0,
        domain="nonneg",
        required=True,
        skip=("+inf",),
    )
for _k in ("v_max", "a_max", "j_max"):
    scalar(
        "profiles.JerkLimitedScaling",
        _k,
        lambda v, k=_k: profiles.JerkLimitedScaling(
            **{"v_max": 1.0, "a_max": 2.0, "j_max": 4.0, k: v}
        ),
        valid=2.0,
        domain="positive",
        required=True,
    )
instance(
    "profiles.CallableScaling",
    "func",
    lambda v: profiles.CallableScaling(v, 1.0),
    wrong=Robot(),
    required=True,
)
scalar(
    "profiles.CallableScaling",
    "duration",
    lambda v: profiles.CallableScaling(_CALLABLE, v),
    valid=1.0,
    domain="positive",
    required=True,
)
scalar(
    "profiles.jerk_limited_times",
    "distance",
    lambda v: profiles.jerk_limited_times(v, 1.0, 2.0, 4.0),
    valid=3.0,
    domain="nonneg",
    required=True,
)
for _i, _k in enumerate(("v_max", "a_max", "j_max")):
    scalar(
        "profiles.jerk_limited_times",
        _k,
        lambda v, i=_i: profiles.jerk_limited_times(3.0, *[v if j == i else 2.0 for j in range(3)]),
        valid=2.0,
        domain="positive",
        required=True,
    )
scalar(
    "profiles.jerk_limited_trajectory",
    "t",
    lambda v: profiles.jerk_limited_trajectory(v, 3.0, 1.0, 2.0, 4.0),
    valid=1.0,
    domain="nonneg",
    required=True,
    skip=("+inf",),
)
scalar(
    "profiles.jerk_limited_trajectory",
    "distance",
    lambda v: profiles.jerk_limited_trajectory(1.0, v, 1.0, 2.0, 4.0),
    valid=3.0,
    domain="nonneg",
    required=True,
)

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
    t = _vector_table(valid, "finite", True)
    t["bool"] = (True, TYPE)
    t["scalar_nan"] = (NAN, VALUE)
    _emit(cid, arg, build, t)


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
    _emit(f"metrics.{_name}", "t", lambda v, f=_fn: f(t=v), _time_table())
    signal(f"metrics.{_name}", "y", lambda v, f=_fn: f(y=v), valid=M_Q)
    _setpoint(f"metrics.{_name}", "start", lambda v, f=_fn: f(s=v), M_START)
    _setpoint(f"metrics.{_name}", "goal", lambda v, f=_fn: f(g=v), M_GOAL)
    scalar(f"metrics.{_name}", "atol", lambda v, f=_fn: f(atol=v), valid=0.0, domain="nonneg")
for _name in ("overshoot", "settling_time"):
    # entries of moving axes (x, y) are ignored and may be anything: invalid ones on theta
    per_axis(
        f"metrics.{_name}",
        "scale",
        lambda v, f=_M_SIG[_name]: f(scale=v),
        valid=[10, 10, 10],
        domain="positive",
        skip=("-inf_element",),
    )
for _k in ("low", "high"):
    scalar(
        "metrics.rise_time",
        _k,
        lambda v, k=_k: _M_SIG["rise_time"](**{k: v}),
        domain="positive",
        extra={"one": (1.0, VALUE)},
    )
extra(
    "metrics.rise_time",
    "low",
    lambda v: _M_SIG["rise_time"](low=v, high=0.5),
    {"not_below_high": (0.6, VALUE)},
)
scalar(
    "metrics.settling_time",
    "band",
    lambda v: _M_SIG["settling_time"](band=v),
    domain="positive",
    extra={"one": (1.0, VALUE)},
)

for _name in ("rmse", "max_abs_error"):
    _fn = getattr(metrics, _name)
    signal(f"metrics.{_name}", "y", lambda v, f=_fn: f(v, M_REF), valid=M_Q)
    signal(
        f"metrics.{_name}",
        "ref",
        lambda v, f=_fn: f(M_Q, v),
        valid=M_REF,
        extra={"fewer_columns": (M_REF[:, :2].copy(), SHAPE)},
    )
_emit(
    "metrics.rmse",
    "t",
    lambda v: metrics.rmse(M_Q, M_REF, t=v),
    {k: v for k, v in _time_table().items() if k != "None"},
)  # t=None: sample RMSE
for _name in ("iae", "ise", "itae"):
    _fn = getattr(metrics, _name)
    _emit(f"metrics.{_name}", "t", lambda v, f=_fn: f(v, M_E), _time_table())
    signal(f"metrics.{_name}", "e", lambda v, f=_fn: f(M_T, v), valid=M_E)
_emit(
    "metrics.steady_state_error",
    "t",
    lambda v: metrics.steady_state_error(v, M_Q, M_GOAL),
    _time_table(),
)
signal(
    "metrics.steady_state_error",
    "y",
    lambda v: metrics.steady_state_error(M_T, v, M_GOAL),
    valid=M_Q,
)
_setpoint(
    "metrics.steady_state_error", "goal", lambda v: metrics.steady_state_error(M_T, M_Q, v), M_GOAL
)
scalar(
    "metrics.steady_state_error",
    "window",
    lambda v: metrics.steady_state_error(M_T, M_Q, M_GOAL, window=v),
    valid=5.0,
    domain="positive",
    extra={"longer_than_record": (100.0, VALUE)},
)
signal(
    "metrics.peak_abs",
    "tau",
    metrics.peak_abs,
    valid=M_TAU,
    skip=("wrong_length",),
    extra={"scalar": (1.0, SHAPE), "empty": (np.zeros(0), SHAPE)},
)
_emit("metrics.control_energy", "t", lambda v: metrics.control_energy(v, M_TAU), _time_table())
signal("metrics.control_energy", "tau", lambda v: metrics.control_energy(M_T, v), valid=M_TAU)
_emit(
    "metrics.mechanical_work",
    "t",
    lambda v: metrics.mechanical_work(v, M_TAU, M_QDOT),
    _time_table(),
)
signal(
    "metrics.mechanical_work", "tau", lambda v: metrics.mechanical_work(M_T, v, M_QDOT), valid=M_TAU
)
signal(
    "metrics.mechanical_work",
    "qdot",
    lambda v: metrics.mechanical_work(M_T, M_TAU, v),
    valid=M_QDOT,
    extra={"fewer_columns": (M_QDOT[:, :2].copy(), SHAPE)},
)
flag(
    "metrics.mechanical_work",
    "per_axis",
    lambda v: metrics.mechanical_work(M_T, M_TAU, M_QDOT, per_axis=v),
)
for _name in ("jerk", "peak_jerk"):
    _fn = getattr(metrics, _name)
    _emit(f"metrics.{_name}", "t", lambda v, f=_fn: f(v, M_Q), _time_table())
    signal(f"metrics.{_name}", "q", lambda v, f=_fn: f(M_T, v), valid=M_Q)
    extra(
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
scalar(
    "metrics.held_axis_scale",
    "lever_arm",
    lambda v: metrics.held_axis_scale(M_START, M_GOAL, v),
    valid=2.0,
    domain="positive",
    required=True,
)
extra(
    "metrics.held_axis_scale",
    "goal",
    lambda v: metrics.held_axis_scale(M_START, v, 1.0),
    {"no_move": (M_START, VALUE)},
)


def _summary(t=M_T, q=M_Q, ref=M_REF, start=M_START, goal=M_GOAL, **kw):
    kw = {"tau": M_TAU, "qdot": M_QDOT, "scale": M_SCALE, **kw}
    return metrics.summary(t, q, ref, start, goal, **kw)


_emit("metrics.summary", "t", lambda v: _summary(t=v), _time_table())
signal("metrics.summary", "q", lambda v: _summary(q=v), valid=M_Q)
signal(
    "metrics.summary",
    "ref",
    lambda v: _summary(ref=v),
    valid=M_REF,
    extra={"fewer_columns": (M_REF[:, :2].copy(), SHAPE)},
)
_setpoint("metrics.summary", "start", lambda v: _summary(start=v), M_START)
_setpoint("metrics.summary", "goal", lambda v: _summary(goal=v), M_GOAL)
signal(
    "metrics.summary",
    "tau",
    lambda v: _summary(tau=v),
    valid=M_TAU,
    skip=("None",),
    extra={"fewer_columns": (M_TAU[:, :2].copy(), SHAPE)},
)
signal("metrics.summary", "qdot", lambda v: _summary(qdot=v), valid=M_QDOT, skip=("None",))
per_axis(
    "metrics.summary",
    "scale",
    lambda v: _summary(scale=v),
    valid=[10, 10, 10],
    domain="positive",
    skip=("-inf_element",),
    extra={"missing_for_held_axis": (None, VALUE)},
)
scalar(
    "metrics.summary",
    "band",
    lambda v: _summary(band=v),
    domain="positive",
    extra={"one": (1.0, VALUE)},
)
scalar("metrics.summary", "window", lambda v: _summary(window=v), valid=4.0, domain="positive")
scalar("metrics.summary", "atol", lambda v: _summary(atol=v), valid=0.0, domain="nonneg")

# config -----------------------------------------------------------------------------------
_emit(
    "config.from_dict",
    "data",
    config.from_dict,
    {
        "None": (None, TYPE),
        "int": (1, TYPE),
        "list": ([], TYPE),
        "str": ("robot", TYPE),
    },
)
_emit(
    "config.from_dict",
    ("robot",),
    lambda v: config.from_dict({"robot": v}),
    {"section_not_table": (1.0, TYPE), "section_list": ([1.0], TYPE)},
)
_emit(
    "config.from_dict",
    ("bogus",),
    lambda v: config.from_dict(v),
    {
        "unknown_section": ({"bogus": {}}, VALUE),
        "unknown_key": ({"robot": {"bogus": 1.0}}, VALUE),
    },
)
_TOML_SKIP = ("bytes", "complex_array", "bool_array", "noncontig", "int_array", "object")
scalar(
    "config.from_dict",
    "mass",
    lambda v: config.from_dict({"robot": {"mass": v}}),
    valid=5.0,
    domain="positive",
)
vector(
    "config.from_dict",
    "friction",
    lambda v: config.from_dict({"robot": {"friction": v}}),
    valid=[2, 2, 1],
    domain="nonneg",
    skip=_TOML_SKIP,
)
per_axis(
    "config.from_dict",
    "cutoff",
    lambda v: config.from_dict({"gains": {"cutoff": v}}),
    valid=[10, 20, 30],
    domain="positive",
    skip=_TOML_SKIP,
)
scalar(
    "config.from_dict",
    "dt",
    lambda v: config.from_dict({"controller": {"dt": v}, "gains": {"cutoff": 0.5}}),
    valid=1.0,
    domain="positive",
)
option("config.from_dict", "observer", lambda v: config.from_dict({"controller": {"observer": v}}))
flag("config.from_dict", "rejection", lambda v: config.from_dict({"controller": {"rejection": v}}))
for _k, _v, _dom in [("duration", 4.0, "positive"), ("settle", 1.0, "nonneg")]:
    scalar(
        "config.from_dict",
        _k,
        lambda v, k=_k: config.from_dict({"experiment": {k: v}}),
        valid=_v,
        domain=_dom,
    )
scalar(
    "config.from_dict",
    "accel_fraction",
    lambda v: config.from_dict({"experiment": {"accel_fraction": v}}),
    domain="positive",
    extra={"above_half": (0.75, VALUE)},
)
for _k, _v in [("start", [0, 0, 0]), ("goal", [1, -1, 0])]:
    vector(
        "config.from_dict",
        _k,
        lambda v, k=_k: config.from_dict({"experiment": {k: v}}),
        valid=_v,
        skip=_TOML_SKIP,
    )
option("config.from_dict", "plant", lambda v: config.from_dict({"experiment": {"plant": v}}))
_emit(
    "config.from_dict",
    "profiles",
    lambda v: config.from_dict({"experiment": {"profiles": v}}),
    {
        "empty": ([], VALUE),
        "unknown": (["cubic", "bogus"], VALUE),
        "int": (1, TYPE),
        "int_item": ([1], TYPE),
        "str_not_list": ("cubic", TYPE),
    },
)
extra(
    "config.from_dict",
    "goal",
    lambda v: config.from_dict({"experiment": {"start": [0, 0, 0], "goal": v}}),
    {"goal_equals_start": ([0, 0, 0], VALUE)},
)

_emit(
    "config.load_config",
    "path",
    config.load_config,
    {
        "None": (None, TYPE),
        "float": (1.5, TYPE),
    },
)
extra(
    "config.load_config",
    (".toml",),
    _load_toml,
    {
        "invalid_toml": ("robot = [", VALUE),
        "nul_bytes": ("\x00\x01", VALUE),
    },
)
_emit(
    "config.load_config",
    "mass",
    lambda v: _load_toml(f"[robot]\nmass = {v}\n"),
    {
        "nan": ("nan", VALUE),
        "+inf": ("inf", VALUE),
        "zero": ("0.0", VALUE),
        "negative": ("-1.0", VALUE),
        "str": ("'abc'", TYPE),
        "bool": ("true", TYPE),
        "int": ("5", SAME, "5.0"),
    },
)

# montecarlo, experiments ------------------------------------------------------------------
instance("montecarlo.monte_carlo", "config", lambda v: _mc(config=v), wrong=Robot())
option("montecarlo.monte_carlo", "profile", lambda v: _mc(profile=v), required=True)
count(
    "montecarlo.monte_carlo", "trials", lambda v: _mc(trials=v), valid=2, minimum=1, required=True
)
count(
    "montecarlo.monte_carlo",
    "seed",
    lambda v: _mc(seed=v),
    valid=3,
    minimum=0,
    required=True,
    extra={"2**64": (2**64, VALUE)},
)
count("montecarlo.monte_carlo", "threads", lambda v: _mc(threads=v), valid=2, minimum=1)
count(
    "montecarlo.monte_carlo", "chunk", lambda v: _mc(chunk=v), valid=1, minimum=1, skip=("huge",)
)  # a chunk larger than the run is harmless
instance("montecarlo.monte_carlo", "randomization", lambda v: _mc(randomization=v), wrong=Robot())
_emit(
    "montecarlo.monte_carlo",
    "progress",
    lambda v: _mc(progress=v),
    {"int": (1, TYPE), "str": ("abc", TYPE)},
)
for _k in ("mass", "inertia", "friction"):
    scalar(
        "montecarlo.Randomization",
        _k,
        lambda v, k=_k: _mc(randomization=montecarlo.Randomization(**{k: v})),
        valid=0.0,
        domain="nonneg",
        extra={"one": (1.0, VALUE)},
    )
for _k in ("disturbance", "noise"):
    _emit(
        "montecarlo.Randomization",
        _k,
        lambda v, k=_k: _mc(randomization=montecarlo.Randomization(**{k: v})),
        {
            "nan_element": ((NAN, 0.0, 0.0), VALUE),
            "length2": ((1.0, 1.0), SHAPE),
            "negative_element": ((0.0, 0.0, -1.0), VALUE),
            "str": ("abc", TYPE),
        },
    )
option(
    "experiments.make_plant",
    ("kind", "plant"),
    lambda v: experiments.make_plant(v, MC_CFG),
    required=True,
)
option(
    "experiments.make_profile",
    ("kind", "profile"),
    lambda v: experiments.make_profile(v, MC_CFG.experiment),
    required=True,
)


# --------------------------------------------------------------------------------------------
# Running one case
# --------------------------------------------------------------------------------------------


def _canon(x: Any) -> Any:
    """A comparable, bit-exact summary of a result (arrays by bytes, objects by their state)."""
    if isinstance(x, np.ndarray):
        return ("array", x.shape, x.dtype.str, x.tobytes())
    if isinstance(x, (bool, np.bool_)):
        return ("bool", bool(x))
    if isinstance(x, (int, float, np.integer, np.floating)):
        return ("real", float(x).hex())
    if x is None or isinstance(x, str):
        return x
    if isinstance(x, dict):
        return ("dict", tuple(sorted((k, _canon(v)) for k, v in x.items())))
    if isinstance(x, (tuple, list)):
        return (type(x).__name__, tuple(_canon(v) for v in x))
    if isinstance(x, Controller):
        return ("Controller", _canon(x.snapshot()))
    if isinstance(x, (PaperPlant, WheeledPlant)):
        trace = []
        for k in range(3):
            x.advance([1.0, -0.5, 0.1 * k])
            trace.append((x.pose, x.velocity))
        return (type(x).__name__, x.dt, x.substeps, _canon(trace))
    if isinstance(x, Disturbance):
        return ("Disturbance", x.kind, _canon([x.at(t, k) for t, k in [(0, 0), (1.5, 1), (9, 7)]]))
    if isinstance(x, Kinematics):
        return ("Kinematics", _canon(x.jacobian), _canon(x.pseudo_inverse))
    if isinstance(x, Butterworth):
        return ("Butterworth", _canon(x.coefficients))
    if isinstance(x, profiles.Profile):
        return ("Profile", repr(x), _canon(x.sample(_sample_times(x.duration))))
    if isinstance(x, profiles.TimeScaling):
        return (repr(x), _canon(x(_sample_times(x.duration))))
    if isinstance(x, SimulationResult):
        return ("SimulationResult", _canon(x.to_dict()))
    if isinstance(x, config.Config):
        return ("Config", _canon(x.to_dict()))
    if isinstance(x, montecarlo.MonteCarloResult):
        return ("MonteCarloResult", x.profile, x.seed, _canon(x.metrics))
    return (type(x).__name__, repr(x))  # Robot, Gains, Motor, ...: exact reprs of their values


def _is_fatal(exc: BaseException) -> bool:
    return isinstance(exc, (KeyboardInterrupt, SystemExit))


def _run(call: Callable[[], Any]) -> tuple[Any, BaseException | None, list[str]]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            return call(), None, [str(w.message) for w in caught]
        except BaseException as exc:  # a PanicException is a BaseException
            if _is_fatal(exc):
                raise
            return None, exc, [str(w.message) for w in caught]


def _describe(case: Case) -> str:
    return f"{case.callable_id}: {case.arg_label} <- {case.cls}"


def _error_problem(case: Case, exc: BaseException) -> str | None:
    """What is wrong with ``exc`` as the answer to ``case`` (None: nothing)."""
    kind = f"{type(exc).__module__}.{type(exc).__name__}: {exc}"
    if type(exc).__name__ == "PanicException" or not isinstance(exc, Exception):
        return f"Rust panic or BaseException {kind}"
    if not isinstance(exc, MecanumAdrcError):
        return f"raised {kind}, not a MecanumAdrcError"
    if case.expect == TYPE and not isinstance(exc, InvalidTypeError):
        return f"expected InvalidTypeError (TypeError family), got {kind}"
    if case.expect != TYPE and not (isinstance(exc, ValueError) and not isinstance(exc, TypeError)):
        return f"expected the ValueError family ({case.expect}), got {kind}"
    names = (case.arg,) if isinstance(case.arg, str) else case.arg
    if not any(_names(n, str(exc)) for n in names):
        return f"the message does not name {' or '.join(map(repr, names))}: {kind}"
    return None


def _names(name: str, message: str) -> bool:
    """``name`` appears in ``message`` as a whole word (``t`` does not match ``must``)."""
    before = r"(?<![A-Za-z0-9_])" if name[0].isalnum() or name[0] == "_" else ""
    after = r"(?![A-Za-z0-9_])" if name[-1].isalnum() or name[-1] == "_" else ""
    return re.search(before + re.escape(name) + after, message) is not None


def _test_id(case: Case, seen: collections.Counter) -> str:
    base = f"{case.callable_id}-{case.arg_label}-{case.cls}"
    seen[base] += 1
    return base if seen[base] == 1 else f"{base}#{seen[base]}"


_SEEN: collections.Counter = collections.Counter()
_IDS = [_test_id(c, _SEEN) for c in CASES]


def _problem(case: Case) -> str | None:
    result, exc, caught = _run(case.call)
    if case.expect == SAME:
        if exc is not None:
            return f"rejected with {type(exc).__module__}.{type(exc).__name__}: {exc}"
        ref, ref_exc, _ = _run(case.reference)
        if ref_exc is not None:
            return f"the reference call failed: {ref_exc!r}"
        if _canon(result) != _canon(ref):
            return "accepted, but the result differs from the reference spelling"
        return None
    if case.expect == HOLD:
        if exc is not None:
            return f"a sensor fault raised {type(exc).__name__}: {exc}"
        prev, out, status = result
        if not np.array_equal(out, prev):
            return f"output {out} is not the previous output {prev}"
        if not isinstance(status, int) or status == 0:
            return f"status {status!r} does not flag the fault"
        return None
    if exc is None:
        note = f" (warnings: {caught})" if caught else ""
        return f"accepted (returned {type(result).__name__}), expected a {case.expect} error{note}"
    return _error_problem(case, exc)


@pytest.mark.parametrize("case", CASES, ids=_IDS)
def test_invalid_input(case: Case) -> None:
    problem = _problem(case)
    if problem is not None:
        pytest.fail(f"{_describe(case)}: {problem}", pytrace=False)


# --------------------------------------------------------------------------------------------
# Completeness of the table
# --------------------------------------------------------------------------------------------

#: Public callables that take no value to validate: exceptions, result containers, the status
#: flags, the abstract scaling base (its ``__call__`` is covered through every subclass).
EXEMPT = {
    "mecanum_adrc": {
        "InvalidParameterError",
        "InvalidTypeError",
        "MecanumAdrcError",
        "ShapeError",
        "SimulationResult",
        "Status",
    },
    "profiles": {"ScalingSample", "ProfileSample", "JerkLimitedTimes", "TimeScaling"},
    "metrics": set(),
}


def test_the_table_fixtures_are_valid() -> None:
    """The valid spellings the cases start from are accepted (else every case is moot)."""
    np.testing.assert_array_equal(Controller.from_state(MARKED).snapshot(), MARKED)
    assert _canon(Controller.from_state(SNAP)) == _canon(Controller.from_state(SNAP.tolist()))
    prev, out, status = _held([0.0, 0.0, 0.0])
    assert status == 0 and np.all(np.isfinite(out))
    assert _batch()[0].shape == (6, 3)
    assert _sim().tau.shape == (SIM_N, 3)
    assert set(_summary()) == set(metrics.SUMMARY_KEYS)
    assert _mc().trials == 2


def test_every_public_callable_has_validation_cases() -> None:
    per_callable = collections.Counter(c.callable_id for c in CASES)
    per_class = collections.Counter((c.callable_id, c.cls) for c in CASES)
    assert all(n >= 1 for n in per_class.values())
    missing = []
    for module, prefix in [(mecanum_adrc, ""), (profiles, "profiles."), (metrics, "metrics.")]:
        key = module.__name__.rpartition(".")[2]
        for name in module.__all__:
            obj = getattr(module, name)
            if not callable(obj) or name in EXEMPT[key]:
                continue
            full = prefix + name
            if not any(i == full or i.startswith(full + ".") for i in per_callable):
                missing.append(prefix + name)
    assert not missing, f"public callables without validation cases: {missing}"
    # every invalid class that exists for a kind of argument is exercised somewhere
    classes = {c.cls for c in CASES}
    for cls in (
        "nan",
        "+inf",
        "-inf",
        "zero",
        "negative",
        "length2",
        "length4",
        "2d",
        "shape(N,2)",
        "str",
        "complex",
        "object",
        "dict",
        "None",
        "bool",
        "noncontig",
        "int",
    ):
        assert cls in classes, cls
