"""A stateful fuzz of a controller and a plant together (issue 11): every public method of
``Controller`` (step, step_into, step_batch in a thread, reset, set_gains, set_policy,
set_applied_force, snapshot/restore, from_state, pickle, copy) and of the plant (reset, advance,
measure), interleaved in random order with valid and invalid values.

Invariants after every rule:

* nothing raises outside ``MecanumAdrcError``, ``ValueError``, ``TypeError``, ``RuntimeError``
  and ``MemoryError``;
* every force a step returns (or writes) is finite, whatever the inputs did to the state (a
  controller whose state became non-finite holds its last finite output, ``Status.DIVERGED``);
* any snapshot taken earlier restores, and the restored state is the snapshot, bit for bit;
* a call that fails leaves the controller's state unchanged.
"""

from __future__ import annotations

import copy
import math
import pickle
import threading
from typing import Any

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, precondition, rule

from mecanum_adrc import Controller, Gains, PaperPlant, Status, WheeledPlant
from mecanum_adrc.exceptions import MecanumAdrcError

ALLOWED = (MecanumAdrcError, ValueError, TypeError, RuntimeError, MemoryError)

SPECIAL = st.sampled_from([0.0, -0.0, 1e-300, 5e-324, 1e300, -1e300, math.inf, -math.inf, math.nan])
NUMBER = st.one_of(st.floats(-2.0, 2.0), SPECIAL)
VEC_OK = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)
VEC_ANY = st.one_of(
    VEC_OK,
    st.lists(NUMBER, min_size=3, max_size=3),
    st.lists(st.floats(-1.0, 1.0), min_size=0, max_size=5),  # wrong lengths
    st.sampled_from([None, "abc", 3.0, True, object(), [[0.0, 0.0, 0.0]], {"x": 1.0}]),
    st.builds(np.asarray, VEC_OK),
    st.builds(lambda v: np.asarray(v, dtype=np.float32), VEC_OK),
    st.builds(lambda v: np.ma.array(v, mask=[0, 1, 0]), VEC_OK),
)
REF_ANY = st.one_of(VEC_OK, VEC_OK, VEC_ANY)


def attempt(func, *args: Any, **kwargs: Any) -> tuple[bool, Any]:
    """``(True, result)`` or ``(False, exception)`` for an allowed exception; anything else
    fails the test."""
    try:
        return True, func(*args, **kwargs)
    except ALLOWED as exc:
        return False, exc


def _bits(a: Any) -> bytes:
    return np.asarray(a, dtype=np.float64).tobytes()


class ControllerPlantMachine(RuleBasedStateMachine):
    """One controller and one plant, driven in a random order."""

    @initialize(
        strict=st.booleans(),
        observer=st.sampled_from(["implicit", "explicit"]),
        kind=st.sampled_from(["paper", "wheeled"]),
    )
    def start(self, strict: bool, observer: str, kind: str) -> None:
        self.ctrl = Controller(strict=strict, observer=observer)
        self.plant = PaperPlant(dt=self.ctrl.dt) if kind == "paper" else WheeledPlant()
        self.snapshots: list[np.ndarray] = [self.ctrl.snapshot()]
        self.last: np.ndarray = np.zeros(3)
        self.batch: threading.Thread | None = None
        self.batch_out: list[Any] = []

    # --- helpers ---------------------------------------------------------------------------

    def _call(self, method: str, *args: Any, **kwargs: Any) -> tuple[bool, Any]:
        before = self.ctrl.snapshot() if self.batch is None else None
        ok, out = attempt(getattr(self.ctrl, method), *args, **kwargs)
        if not ok and before is not None and not isinstance(out, MemoryError):
            assert _bits(self.ctrl.snapshot()) == _bits(before), (method, out)
        return ok, out

    def _measurement(self) -> np.ndarray:
        measure = getattr(self.plant, "measure", None)
        return np.asarray(measure() if measure is not None else self.plant.pose)

    def _check_force(self, tau: Any) -> None:
        tau = np.asarray(tau)
        assert tau.shape == (3,)
        assert np.isfinite(tau).all(), tau
        self.last = tau

    # --- controller ------------------------------------------------------------------------

    @rule(
        source=st.sampled_from(["plant", "plant", "random", "none"]),
        y=VEC_ANY,
        p=REF_ANY,
        v=st.one_of(st.none(), REF_ANY),
        a=st.one_of(st.none(), REF_ANY),
        t=st.one_of(st.none(), NUMBER),
    )
    def step(self, source, y, p, v, a, t) -> None:
        meas = {"plant": self._measurement(), "random": y, "none": None}[source]
        kw = {} if t is None else {"t": t}
        ok, tau = self._call("step", meas, p, v, a, **kw)
        if ok:
            self._check_force(tau)

    @rule(
        out_kind=st.sampled_from(["ok", "ok", "float32", "short", "strided", "readonly", "list"]),
        p=REF_ANY,
    )
    def step_into(self, out_kind: str, p) -> None:
        out = {
            "ok": np.full(3, np.nan),
            "float32": np.zeros(3, dtype=np.float32),
            "short": np.zeros(2),
            "strided": np.zeros(6)[::2],
            "readonly": np.zeros(3),
            "list": [0.0, 0.0, 0.0],
        }[out_kind]
        if out_kind == "readonly":
            out.flags.writeable = False
        ok, err = self._call("step_into", out, self._measurement(), p)
        if ok:
            self._check_force(out)

    @precondition(lambda self: self.batch is None)
    @rule(
        n=st.integers(0, 40),
        corrupt=st.sampled_from(["none", "nan", "huge", "shape", "masked"]),
    )
    def start_batch(self, n: int, corrupt: str) -> None:
        y = np.tile(self._measurement(), (n, 1))
        ref = np.zeros((n, 3))
        if n and corrupt == "nan":
            y[n // 2] = np.nan
        elif n and corrupt == "huge":
            ref[n // 2] = 1e300
        elif corrupt == "shape":
            ref = np.zeros((n, 2))
        args: tuple[Any, ...] = (y, ref)
        if corrupt == "masked":
            args = (np.ma.array(y), ref)
        self.batch_out = []

        def work() -> None:
            self.batch_out.append(attempt(self.ctrl.step_batch, *args))

        self.batch = threading.Thread(target=work)
        self.batch.start()

    @precondition(lambda self: self.batch is not None)
    @rule()
    def join_batch(self) -> None:
        assert self.batch is not None
        self.batch.join(60)
        assert not self.batch.is_alive()
        self.batch = None
        ok, out = self.batch_out[0]
        if ok:
            out = np.asarray(out)
            assert out.ndim == 2 and out.shape[1] == 3
            assert np.isfinite(out).all(), Status(self.ctrl.status)
            if out.shape[0]:
                self.last = out[-1]

    @rule(y0=st.one_of(st.none(), VEC_ANY), v0=st.one_of(st.none(), VEC_ANY), full=st.booleans())
    def reset(self, y0, v0, full: bool) -> None:
        ok, _ = self._call("reset", y0, v0, full=full)
        if ok and full:
            assert not self.ctrl.status & Status.DIVERGED

    @rule(
        k=st.one_of(st.floats(1.0, 200.0), SPECIAL),
        scale=st.sampled_from([0.5, 1.0, 2.0]),
    )
    def set_gains(self, k: float, scale: float) -> None:
        got, g = attempt(lambda: self.ctrl.gains)  # a RuntimeError while a batch runs
        if not got:
            g = Gains()
        ok, gains = attempt(
            Gains, c1=g.c1 * scale, c2=g.c2, c3=g.c3, cutoff=g.cutoff, k1=k, k2=g.k2
        )
        if ok:
            self._call("set_gains", gains)
        self._call("set_gains", "not gains")

    @rule(
        strict=st.one_of(st.none(), st.booleans()),
        dt_min=st.one_of(st.none(), st.floats(1e-5, 1e-2), SPECIAL),
        dt_max=st.one_of(st.none(), st.floats(1e-4, 1.0), SPECIAL),
        gate=st.one_of(st.none(), st.floats(1e-3, 10.0), SPECIAL),
    )
    def set_policy(self, strict, dt_min, dt_max, gate) -> None:
        self._call("set_policy", strict=strict, dt_min=dt_min, dt_max=dt_max, innovation_gate=gate)

    @rule(tau=st.one_of(st.just("last"), VEC_ANY))
    def set_applied_force(self, tau) -> None:
        self._call("set_applied_force", self.last if isinstance(tau, str) else tau)

    @precondition(lambda self: self.batch is None)
    @rule()
    def snapshot(self) -> None:
        self.snapshots.append(self.ctrl.snapshot())
        self.snapshots = self.snapshots[-8:]

    @precondition(lambda self: self.batch is None)
    @rule(i=st.integers(0, 7), how=st.sampled_from(["restore", "from_state"]))
    def restore(self, i: int, how: str) -> None:
        snap = self.snapshots[i % len(self.snapshots)]
        if how == "restore":
            self.ctrl.restore(snap)  # never fails: any snapshot restores
        else:
            self.ctrl = Controller.from_state(snap)
        assert _bits(self.ctrl.snapshot()) == _bits(snap)

    @precondition(lambda self: self.batch is None)
    @rule(junk=st.one_of(st.lists(NUMBER, max_size=8), st.just("x"), st.just(None)))
    def restore_junk(self, junk) -> None:
        self._call("restore", junk)

    @precondition(lambda self: self.batch is None)
    @rule(how=st.sampled_from(["pickle", "copy", "deepcopy"]))
    def duplicate(self, how: str) -> None:
        twin = {
            "pickle": lambda c: pickle.loads(pickle.dumps(c)),
            "copy": copy.copy,
            "deepcopy": copy.deepcopy,
        }[how](self.ctrl)
        assert _bits(twin.snapshot()) == _bits(self.ctrl.snapshot())
        # the copy answers the next step exactly like the original
        y, p = self._measurement(), [0.1, -0.1, 0.0]
        other = copy.deepcopy(twin)
        ok1, a = attempt(twin.step, y, p)
        ok2, b = attempt(other.step, y, p)
        assert ok1 == ok2 and (not ok1 or _bits(a) == _bits(b))
        self.ctrl = twin

    # --- plant -----------------------------------------------------------------------------

    @rule(tau=st.one_of(st.just("last"), st.just("last"), VEC_ANY))
    def advance(self, tau) -> None:
        attempt(self.plant.advance, self.last if isinstance(tau, str) else tau)

    @rule(q0=st.one_of(st.none(), VEC_ANY), v0=st.one_of(st.none(), VEC_ANY))
    def plant_reset(self, q0, v0) -> None:
        attempt(self.plant.reset, q0, v0)

    @rule()
    def measure(self) -> None:
        m = self._measurement()
        assert m.shape == (3,)

    # --- invariants ------------------------------------------------------------------------

    @invariant()
    def last_force_is_finite(self) -> None:
        if self.batch is None and hasattr(self, "ctrl"):
            assert np.isfinite(self.ctrl.last_force).all()

    def teardown(self) -> None:
        if getattr(self, "batch", None) is not None:
            self.batch.join(60)


ControllerPlantMachine.TestCase.settings = settings(
    max_examples=60,
    stateful_step_count=30,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
TestControllerPlant = ControllerPlantMachine.TestCase
