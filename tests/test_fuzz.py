"""Hypothesis fuzzing of the Python API with arbitrary values.

Contract checked everywhere: a call either succeeds or raises a :class:`MecanumAdrcError`; never
a pyo3 ``PanicException`` (a ``BaseException``), never a builtin exception, never a crash. After
a successful construction the object's outputs are finite, and so are the outputs of its methods
for finite inputs.

The tests come in three groups:

- ``*_types``: every argument drawn from a mixture of everything (floats with NaN/inf/huge/
  subnormal values, huge ints, strings, bytes, None, dicts, sets, lists of random length, numpy
  arrays of random shapes, dtypes and strides);
- ``*_values``: arguments of the right type with arbitrary values (the whole float range);
- ``*_physical``: parameters and inputs in physical ranges, where every output must be finite.

A rule-based state machine drives one controller through random steps, resets, gain and policy
changes and snapshot/restore round trips, and compares a restored twin with the original bit for
bit. The number of examples scales with the profile loaded by ``conftest.py``.
"""

from __future__ import annotations

import copy
import math
import pickle
from typing import Any

import numpy as np
from hypothesis import HealthCheck, assume, example, given, note, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from hypothesis.stateful import (
    RuleBasedStateMachine,
    initialize,
    invariant,
    precondition,
    rule,
)

import mecanum_adrc
from mecanum_adrc import (
    Butterworth,
    Controller,
    Disturbance,
    Gains,
    InvalidParameterError,
    Kinematics,
    MecanumAdrcError,
    PaperPlant,
    Robot,
    Status,
)

#: Examples per test in the loaded profile (25 in ``fast``, 500 in ``slow``).
EXAMPLES = settings.default.max_examples
_HEALTH = [HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large]


def scaled(fraction: float = 1.0, minimum: int = 10) -> settings:
    """Settings with ``fraction`` of the profile's examples (at least ``minimum``)."""
    return settings(
        max_examples=max(minimum, int(EXAMPLES * fraction)),
        deadline=None,
        suppress_health_check=_HEALTH,
        report_multiple_bugs=False,
    )


# --------------------------------------------------------------------------------------------
# The contract
# --------------------------------------------------------------------------------------------


class Panic(AssertionError):
    """A Rust panic or another ``BaseException`` reached Python."""


class ForeignException(AssertionError):
    """An exception that is not a ``MecanumAdrcError`` escaped the package."""


class NonFinite(AssertionError):
    """An output is NaN or infinite."""


def _label(fn: Any) -> str:
    return getattr(fn, "__qualname__", None) or repr(fn)


def attempt(fn: Any, *args: Any, **kwargs: Any) -> tuple[bool, Any]:
    """``(True, result)``, or ``(False, exc)`` for a ``MecanumAdrcError``; anything else fails."""
    try:
        return True, fn(*args, **kwargs)
    except MecanumAdrcError as exc:
        return False, exc
    except BaseException as exc:  # a PanicException derives from BaseException
        if isinstance(exc, (KeyboardInterrupt, SystemExit)):
            raise
        if type(exc).__name__ == "PanicException" or not isinstance(exc, Exception):
            raise Panic(f"{_label(fn)} panicked: {type(exc).__name__}: {exc}") from exc
        raise ForeignException(
            f"{_label(fn)} raised {type(exc).__module__}.{type(exc).__name__}: {exc}"
        ) from exc


def _flat(x: Any) -> np.ndarray:
    if isinstance(x, dict):
        parts = [_flat(v) for v in x.values() if v is not None]
        return np.concatenate(parts) if parts else np.zeros(0)
    if isinstance(x, (tuple, list)):
        parts = [_flat(v) for v in x]
        return np.concatenate(parts) if parts else np.zeros(0)
    return np.asarray(x, dtype=np.float64).reshape(-1)


def check_finite(what: str, *values: Any) -> None:
    for v in values:
        a = _flat(v)
        if not np.all(np.isfinite(a)):
            raise NonFinite(f"{what}: non-finite output {a.tolist()}")


def is_bounded_input(*values: Any, bound: float = 1e100) -> bool:
    """Finite real inputs of magnitude <= ``bound`` (overflow-free for the checks)."""
    return is_finite_input(*values) and all(
        np.all(np.abs(_flat(v)) <= bound) for v in values if v is not None
    )


def is_finite_input(*values: Any) -> bool:
    """All values are real numbers (no bool, str, complex, object) and finite."""
    for v in values:
        if v is None:
            continue
        if isinstance(v, (bool, np.bool_, str, bytes, complex)):
            return False
        try:
            a = np.asarray(v)
        except Exception:
            return False
        if a.dtype.kind not in "iuf":
            return False
        with np.errstate(over="ignore"):
            if not np.all(np.isfinite(a.astype(np.float64))):
                return False
    return True


# --------------------------------------------------------------------------------------------
# Strategies
# --------------------------------------------------------------------------------------------

FLOATS = st.floats(allow_nan=True, allow_infinity=True)  # also huge and subnormal values
FINITE = st.floats(allow_nan=False, allow_infinity=False)
BIG_INTS = st.integers(min_value=-(2**100), max_value=2**100)
SMALL_INTS = st.integers(min_value=-3, max_value=5)
DTYPES = st.sampled_from(
    [np.float64, np.float32, np.int64, np.int8, np.uint64, np.bool_, np.complex128]
)


def noncontig(a: np.ndarray) -> np.ndarray:
    """The same values as a strided (non-contiguous) view."""
    if a.ndim == 0:
        return a
    return np.repeat(a, 2, axis=0)[::2]


def _arrays(dtype: Any, shape: Any, elements: Any = None) -> st.SearchStrategy:
    base = hnp.arrays(dtype, shape, elements=elements)
    return st.one_of(base, base.map(noncontig))


ANY_ARRAY = st.one_of(
    _arrays(DTYPES, hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5)),
    hnp.arrays(object, st.integers(0, 4), elements=st.one_of(FLOATS, st.text(max_size=2))),
)
JUNK = st.one_of(
    st.none(),
    st.booleans(),
    st.text(max_size=3),
    st.binary(max_size=3),
    st.complex_numbers(),
    st.builds(object),
    st.dictionaries(st.one_of(st.integers(0, 3), st.text(max_size=1)), FLOATS, max_size=4),
    st.sets(SMALL_INTS, max_size=3),
    st.fractions(),
    st.decimals(allow_nan=False),
)
LISTS = st.lists(
    st.one_of(
        FLOATS, BIG_INTS, st.booleans(), st.none(), st.text(max_size=2), st.complex_numbers()
    ),
    max_size=6,
)
#: Anything at all, in the spirit of ``st.from_type(object)`` but biased to numeric look-alikes.
ANYTHING = st.one_of(FLOATS, BIG_INTS, JUNK, LISTS, ANY_ARRAY, st.tuples(FLOATS, FLOATS, FLOATS))


def number(values: st.SearchStrategy = FLOATS) -> st.SearchStrategy:
    """A real number: a float, or a small int."""
    return st.one_of(values, SMALL_INTS)


def vec(n: int = 3, values: st.SearchStrategy = FLOATS) -> st.SearchStrategy:
    """``n`` real numbers: a list or a float64 array (contiguous or not)."""
    return st.one_of(
        st.lists(number(values), min_size=n, max_size=n),
        _arrays(np.float64, (n,), elements=values),
    )


def per_axis(values: st.SearchStrategy = FLOATS) -> st.SearchStrategy:
    return st.one_of(number(values), vec(3, values))


def rows(values: st.SearchStrategy = FLOATS, n: tuple[int, int] = (1, 6)) -> st.SearchStrategy:
    return _arrays(np.float64, st.tuples(st.integers(*n), st.just(3)), elements=values)


def typed_or_anything(typed: st.SearchStrategy) -> st.SearchStrategy:
    return st.one_of(typed, typed, ANYTHING)


def kwargs(**strategies: st.SearchStrategy) -> st.SearchStrategy:
    """A dict with any subset of the keyword arguments."""
    return st.fixed_dictionaries({}, optional=strategies)


def span(lo: float, hi: float) -> st.SearchStrategy:
    """Floats in [lo, hi]: the ends, log-uniform magnitudes (every decade as likely), and
    for ``lo = 0`` zero and the smallest positive floats (a positive gain is a valid gain)."""
    low = max(lo, 1e-6)
    log_uniform = st.floats(math.log(low), math.log(hi)).map(
        lambda x: min(max(math.exp(x), lo), hi)
    )
    parts = [st.just(lo), st.just(hi), log_uniform, log_uniform]
    if lo == 0.0:
        parts += [st.just(5e-324), st.just(2.2250738585072014e-308)]
    return st.one_of(*parts)


def signed(mag: float) -> st.SearchStrategy:
    return st.floats(-mag, mag)


_ROBOT_KEYS = ("mass", "wheel_radius", "d1", "d2", "platform_inertia", "wheel_inertia")
_GAIN_KEYS = ("c1", "c2", "c3", "cutoff", "k1", "k2")

# physical ranges: every output must be finite there
PHYS_ROBOT = st.fixed_dictionaries(
    {
        "mass": span(1e-2, 1e3),
        "wheel_radius": span(1e-3, 1.0),
        "d1": span(0.0, 10.0),
        "d2": span(1e-3, 10.0),
        "platform_inertia": span(1e-4, 1e3),
        "wheel_inertia": span(1e-9, 1.0),
        "friction": st.lists(span(0.0, 1e2), min_size=3, max_size=3),
    }
)
PHYS_GAINS = st.fixed_dictionaries(
    {
        "c1": span(0.0, 1e3),
        "c2": span(0.0, 1e3),
        "c3": span(0.0, 1e3),
        "cutoff": span(1e-2, 3e2),
        "k1": span(0.0, 1e3),
        "k2": span(0.0, 1e2),
    }
)
PHYS_DT = span(1e-4, 1e-2)
PHYS_POSE = vec(3, signed(1e3))


def robot_properties(r: Robot) -> list[Any]:
    return [
        r.mass,
        r.wheel_radius,
        r.d1,
        r.d2,
        r.d,
        r.platform_inertia,
        r.wheel_inertia,
        r.friction,
        r.inertia,
    ]


def gains_properties(g: Gains) -> list[Any]:
    return [g.c1, g.c2, g.c3, g.cutoff, g.k1, g.k2]


def controller_outputs(c: Controller) -> list[Any]:
    return [
        c.x1_hat,
        c.x2_hat,
        c.disturbance,
        c.observer_input,
        c.filter_output,
        c.last_force,
        c.dt,
        c.dt_min,
        c.dt_max,
    ]


# --------------------------------------------------------------------------------------------
# Robot, Gains
# --------------------------------------------------------------------------------------------

_ROBOT_TYPED = {k: number() for k in _ROBOT_KEYS} | {"friction": vec()}
_GAIN_TYPED = {k: per_axis() for k in _GAIN_KEYS}


@scaled()
@given(kwargs(**{k: typed_or_anything(v) for k, v in _ROBOT_TYPED.items()}))
@example({"friction": {1.0, 2.0, 3.0}})  # a set: TypeError from indexing
@example({"friction": {"x": 1.0, "y": 2.0, "theta": 3.0}})  # KeyError
def test_robot_types(kw):
    ok, r = attempt(Robot, **kw)
    if ok:
        check_finite("Robot", *robot_properties(r))


@scaled()
@given(kwargs(**_ROBOT_TYPED))
@example({"wheel_radius": 1e-200})  # r^2 underflows: inertia = inf
@example({"mass": 1e308, "wheel_inertia": 1e308})  # inertia overflows
def test_robot_values(kw):
    ok, r = attempt(Robot, **kw)
    if ok:
        check_finite(f"Robot(**{kw})", *robot_properties(r))


@scaled()
@given(kwargs(**{k: typed_or_anything(v) for k, v in _GAIN_TYPED.items()}))
@example({"c1": {0: 1.0, 1: 2.0, "2": 3.0}})  # a dict read by index: KeyError
def test_gains_types(kw):
    ok, g = attempt(Gains, **kw)
    if ok:
        check_finite("Gains", *gains_properties(g))


@scaled()
@given(kwargs(**_GAIN_TYPED))
def test_gains_values(kw):
    ok, g = attempt(Gains, **kw)
    if ok:
        check_finite(f"Gains(**{kw})", *gains_properties(g))


@scaled()
@given(
    st.one_of(st.none(), typed_or_anything(per_axis())),
    st.one_of(st.none(), typed_or_anything(per_axis())),
    kwargs(c1=typed_or_anything(per_axis()), cutoff=typed_or_anything(per_axis())),
)
def test_gains_from_bandwidth(wn, zeta, kw):
    ok, g = attempt(Gains.from_bandwidth, wn, zeta, **kw)
    if ok:
        check_finite(f"Gains.from_bandwidth({wn!r}, {zeta!r})", *gains_properties(g))


# --------------------------------------------------------------------------------------------
# Controller: construction, steps
# --------------------------------------------------------------------------------------------

ROBOTS = st.one_of(st.none(), st.builds(lambda kw: Robot(**kw), PHYS_ROBOT))
GAINS = st.one_of(st.none(), st.builds(lambda kw: Gains(**kw), PHYS_GAINS))
_CTRL_TYPED = {
    "dt": number(),
    "observer": st.sampled_from(["implicit", "explicit"]),
    "rejection": st.booleans(),
    "strict": st.booleans(),
    "dt_min": number(),
    "dt_max": number(),
    "innovation_gate": number(),
}


def _valid_robot(kw: dict[str, Any]) -> Robot | None:
    ok, r = attempt(Robot, **kw)
    return r if ok else None


def _valid_gains(kw: dict[str, Any]) -> Gains | None:
    ok, g = attempt(Gains, **kw)
    return g if ok else None


@scaled()
@given(
    typed_or_anything(ROBOTS),
    typed_or_anything(GAINS),
    kwargs(**{k: typed_or_anything(v) for k, v in _CTRL_TYPED.items()}),
)
def test_controller_construction_types(robot, gains, kw):
    dt = kw.pop("dt", None)
    ok, c = attempt(Controller, robot, gains, dt, **kw)
    if ok:
        check_finite("Controller()", *controller_outputs(c))
        assert isinstance(c.status, int) and c.status == 0


@scaled()
@given(
    st.builds(_valid_robot, kwargs(**_ROBOT_TYPED)),
    st.builds(_valid_gains, kwargs(**_GAIN_TYPED)),
    kwargs(**_CTRL_TYPED),
    st.lists(st.tuples(PHYS_POSE, PHYS_POSE), min_size=1, max_size=5),
)
@example(Robot(mass=1e6), None, {}, [([1.0, 0.0, 0.0], [0.0, 0.0, 0.0])])  # largest mass
@example(None, Gains(k1=1e12), {}, [([1.0, 0.0, 0.0], [0.0, 0.0, 0.0])])  # largest gain
@example(None, Gains(c3=1e-310), {}, [([1.0, 0.0, 0.0], [0.0, 0.0, 0.0])])  # NaN on every axis
def test_controller_values(robot, gains, kw, steps):
    """Any validated parameters (the whole float range): finite outputs for ordinary inputs."""
    dt = kw.pop("dt", None)
    ok, c = attempt(Controller, robot, gains, dt, **kw)
    if not ok:
        return
    check_finite("Controller()", *controller_outputs(c))
    c.set_policy(strict=False)  # a gated measurement is held, not raised
    for y, p in steps:
        ok, tau = attempt(c.step, y, p)
        assert ok, tau  # finite measurement and reference: never an error
        check_finite(f"step({y}, {p}) of {c!r} with {robot!r}, {gains!r}, {kw}", tau)


@scaled()
@given(
    st.builds(lambda kw: Robot(**kw), PHYS_ROBOT),
    st.builds(lambda kw: Gains(**kw), PHYS_GAINS),
    PHYS_DT,
    st.sampled_from(["implicit", "explicit"]),
    st.lists(st.tuples(PHYS_POSE, PHYS_POSE, PHYS_POSE, PHYS_POSE), min_size=1, max_size=30),
)
@example(
    Robot(),
    Gains(c3=2.2250738585072014e-308),  # the smallest normal float: C3 dt^2 underflows
    1e-3,
    "implicit",
    [([0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])] * 2,
)
def test_controller_physical(robot, gains, dt, observer, steps):
    ok, c = attempt(Controller, robot, gains, dt, observer=observer)
    assume(ok)  # a cut-off above Nyquist
    for y, p, v, a in steps:
        ok, tau = attempt(c.step, y, p, v, a)
        assert ok, tau
        check_finite("step", tau, *controller_outputs(c))


MEASUREMENTS = st.one_of(
    st.none(),
    vec(3, FLOATS),
    vec(3, signed(10.0)),
    st.builds(
        lambda i, x: [x if j == i else 0.0 for j in range(3)],
        st.integers(0, 2),
        st.sampled_from([math.nan, math.inf, -math.inf]),
    ),
)
STAMPS = st.one_of(st.none(), FLOATS, st.floats(0.0, 10.0))


@scaled()
@given(
    st.lists(
        st.tuples(
            typed_or_anything(MEASUREMENTS),
            typed_or_anything(vec()),
            st.one_of(st.none(), typed_or_anything(vec())),
            st.one_of(st.none(), typed_or_anything(vec())),
            typed_or_anything(STAMPS),
        ),
        min_size=1,
        max_size=6,
    ),
    st.booleans(),
)
def test_controller_step_sequences(steps, strict):
    """Arbitrary steps: an error leaves the state untouched, a fault holds the output."""
    c = Controller(strict=strict)
    for y, p, v, a, t in steps:
        before = c.snapshot()
        held_before = c.last_force
        kw = {} if t is None else {"t": t}
        ok, tau = attempt(c.step, y, p, v, a, **kw)
        if not ok:
            np.testing.assert_array_equal(
                c.snapshot(),
                before,
                err_msg=f"step({y!r}, {p!r}, {v!r}, {a!r}, {kw}) raised "
                f"{tau!r} but changed the state",
            )
            continue
        assert isinstance(c.status, int)
        if c.status & (Status.MEASUREMENT_INVALID | Status.INNOVATION_GATED):
            np.testing.assert_array_equal(tau, held_before)
        elif is_bounded_input(y, p, v, a):
            check_finite(f"step({y!r}, {p!r}, {v!r}, {a!r}, {kw})", tau, c.x1_hat, c.x2_hat)


@scaled()
@given(st.lists(st.tuples(vec(3, FINITE), vec(3, FINITE)), min_size=1, max_size=3))
@example([([1.7e308, 0.0, 0.0], [0.0, 0.0, 0.0])])
def test_controller_step_full_range_finite(steps):
    """The brief's invariant on the whole finite range: finite measurement and reference give a
    finite force (overflow would poison the observer state). References beyond the documented
    bound of 1e9 (m, rad, s) are refused with InvalidParameterError; measurements beyond it are
    held as sensor faults (docs/reliability.md)."""
    c = Controller()
    for y, p in steps:
        ok, tau = attempt(c.step, y, p)
        if not ok:
            assert isinstance(tau, InvalidParameterError), tau
            assert "pos_ref" in str(tau) and np.max(np.abs(p)) > 1e9, tau
            continue
        check_finite(f"Controller().step({y}, {p})", tau, c.x1_hat, c.x2_hat)


@scaled()
@given(
    typed_or_anything(rows(FLOATS)),
    typed_or_anything(rows(FLOATS)),
    st.one_of(st.none(), typed_or_anything(rows(FLOATS))),
    st.one_of(st.none(), typed_or_anything(rows(FLOATS))),
)
def test_controller_step_batch(y, p, v, a):
    c = Controller()
    before = c.snapshot()
    ok, tau = attempt(c.step_batch, y, p, v, a)
    if ok:
        assert tau.shape == (np.shape(y)[0], 3)
        if is_bounded_input(y, p, v, a):
            check_finite("step_batch", tau)
    else:
        np.testing.assert_array_equal(c.snapshot(), before)


@scaled()
@given(
    typed_or_anything(st.one_of(st.none(), vec())),
    typed_or_anything(st.one_of(st.none(), vec())),
    st.booleans(),
    typed_or_anything(st.one_of(st.none(), st.builds(lambda kw: Gains(**kw), PHYS_GAINS))),
    kwargs(
        strict=typed_or_anything(st.booleans()),
        dt_min=typed_or_anything(number()),
        dt_max=typed_or_anything(number()),
        innovation_gate=typed_or_anything(number()),
    ),
)
@example(None, None, False, Gains(c3=5e-324), {})  # subnormal C3: the filter rescale overflows
def test_controller_reset_set_gains_set_policy(y0, v0, full, gains, policy):
    c = Controller()
    c.step([0.01, 0.0, 0.0], [0.1, 0.0, 0.0])
    for call in (
        lambda: c.reset(y0, v0, full=full),
        lambda: c.set_gains(gains),
        lambda: c.set_policy(**policy),
    ):
        before = c.snapshot()
        ok, err = attempt(call)
        if not ok:
            np.testing.assert_array_equal(c.snapshot(), before, err_msg=repr(err))
        check_finite("controller state", *controller_outputs(c))
    ok, tau = attempt(c.step, [0.0, 0.0, 0.0], [0.1, 0.1, 0.0])
    assert ok, tau
    check_finite("step after reset/set_gains/set_policy", tau)


_SNAP = Controller().snapshot()


def _mutated(idx: list[int], vals: list[float]) -> np.ndarray:
    s = _SNAP.copy()
    for i, x in zip(idx, vals, strict=False):
        s[i] = x
    return s


@scaled()
@given(
    st.one_of(
        typed_or_anything(hnp.arrays(np.float64, st.integers(0, 2 * _SNAP.size), elements=FLOATS)),
        st.builds(
            lambda idx, vals: _mutated(idx, vals),
            st.lists(st.integers(0, _SNAP.size - 1), min_size=1, max_size=4),
            st.lists(FLOATS, min_size=4, max_size=4),
        ),
    )
)
@example(Controller(Robot(mass=1e6)).snapshot())
def test_controller_from_state(state):
    ok, c = attempt(Controller.from_state, state)
    if ok:
        check_finite("Controller.from_state", *controller_outputs(c))
        np.testing.assert_array_equal(c.snapshot(), Controller.from_state(c.snapshot()).snapshot())
        ok, tau = attempt(c.step, [0.0, 0.0, 0.0], [0.1, 0.1, 0.0])
        if ok:
            check_finite(f"step of a controller restored from {state!r}", tau)


# --------------------------------------------------------------------------------------------
# Kinematics, Butterworth, Disturbance
# --------------------------------------------------------------------------------------------


@scaled()
@given(
    st.one_of(st.none(), st.builds(_valid_robot, kwargs(**_ROBOT_TYPED))),
    typed_or_anything(vec(3)),
    typed_or_anything(vec(4)),
    typed_or_anything(number()),
)
def test_kinematics(robot, v3, v4, theta):
    ok, k = attempt(Kinematics, robot)
    assert ok, k
    check_finite(f"Kinematics({robot!r})", k.jacobian, k.pseudo_inverse)
    bounded = is_bounded_input(v3, v4, theta)
    for fn, args in [
        (k.wheel_rates, (v3,)),
        (k.body_twist, (v4,)),
        (k.wheel_torques, (v3, theta)),
        (k.generalized_force, (v4, theta)),
        (Kinematics.world_to_body, (v3, theta)),
        (Kinematics.body_to_world, (v3, theta)),
        (Kinematics.rotation, (theta,)),
    ]:
        ok, out = attempt(fn, *args)
        if ok and bounded and robot is None:
            check_finite(f"{_label(fn)}{args}", out)


@scaled()
@given(typed_or_anything(per_axis()), typed_or_anything(number()), typed_or_anything(vec()))
@example(5e-324, 1e-3, [0.0, 0.0, 0.0])  # subnormal cut-off: NaN coefficients
@example(1e-300, 1e300, [0.0, 0.0, 0.0])
def test_butterworth(cutoff, dt, u):
    ok, b = attempt(Butterworth, cutoff, dt)
    if not ok:
        return
    check_finite(f"Butterworth({cutoff!r}, {dt!r}).coefficients", b.coefficients)
    ok, out = attempt(b.step, u)
    if ok and is_bounded_input(u):
        check_finite(f"Butterworth({cutoff!r}, {dt!r}).step({u!r})", out)


DISTURBANCES = st.one_of(
    st.builds(lambda: (Disturbance.none, ())),
    st.builds(lambda v: (Disturbance.constant, (v,)), typed_or_anything(per_axis())),
    st.builds(
        lambda t, v: (Disturbance.step, (t, v)),
        typed_or_anything(number()),
        typed_or_anything(per_axis()),
    ),
    st.builds(
        lambda a, w, p: (Disturbance.sine, (a, w, p)),
        typed_or_anything(per_axis()),
        typed_or_anything(per_axis()),
        st.one_of(st.none(), typed_or_anything(per_axis())),
    ),
    st.builds(lambda v: (Disturbance.samples, (v,)), typed_or_anything(rows())),
)


@scaled()
@given(DISTURBANCES, typed_or_anything(number()), typed_or_anything(st.integers(0, 20)))
@example((Disturbance.sine, (1.0, 2.0)), math.nan, 0)  # NaN time accepted, NaN output
@example((Disturbance.none, ()), 0.0, -1)  # OverflowError
def test_disturbance(ctor, t, k):
    fn, args = ctor
    ok, d = attempt(fn, *args)
    if not ok:
        return
    assert d.kind in ("none", "constant", "step", "sine", "samples")
    ok, out = attempt(d.at, t, k)
    if ok:
        if is_bounded_input(t, bound=1e6):
            check_finite(f"{_label(fn)}{args}.at({t!r}, {k!r})", out)


# --------------------------------------------------------------------------------------------
# PaperPlant, simulate
# --------------------------------------------------------------------------------------------

_PLANT_TYPED = {
    "dt": number(),
    "mass_error": vec(),
    "friction_error": vec(),
    "disturbance": st.builds(lambda: Disturbance.constant([1.0, -1.0, 0.1])),
    "integrator": st.sampled_from(["rk4", "semi_implicit_euler"]),
    "substeps": st.integers(-2, 40),
}


@scaled()
@given(
    typed_or_anything(ROBOTS),
    kwargs(**{k: typed_or_anything(v) for k, v in _PLANT_TYPED.items()}),
    typed_or_anything(vec()),
)
def test_paper_plant_types(robot, kw, tau):
    ok, p = attempt(PaperPlant, robot, **kw)
    if not ok:
        return
    check_finite("PaperPlant()", p.pose, p.velocity, p.time, p.dt)
    for fn, args in [(p.lumped_disturbance, (tau,)), (p.advance, (tau,)), (p.reset, (tau, tau))]:
        attempt(fn, *args)


PHYS_PLANT = st.fixed_dictionaries(
    {
        "dt": PHYS_DT,
        "mass_error": st.lists(span(0.0, 10.0), min_size=3, max_size=3),
        "friction_error": st.lists(span(0.0, 10.0), min_size=3, max_size=3),
        "integrator": st.sampled_from(["rk4", "semi_implicit_euler"]),
        "substeps": st.integers(1, 20),
    }
)


def stiffness(robot: Robot, kw: dict[str, Any]) -> float:
    """Largest |eigenvalue| x sub-step of the plant's velocity dynamics, (mu + dmu)/(M + dM) h;
    explicit integrators need it below about 2 (RK4: 2.78)."""
    m = robot.inertia + np.asarray(kw.get("mass_error", 0.0))
    mu = robot.friction + np.asarray(kw.get("friction_error", 0.0))
    return float(np.max(mu / m)) * kw["dt"] / kw["substeps"]


def _advance_all(robot: Robot, kw: dict[str, Any], taus: list[Any]) -> None:
    """Advance and check the velocity bound of the exact solution: with friction >= 0,
    |v(t)| <= |v0| + int |tau| / M dt. A stable integrator keeps it up to rounding, an unstable
    one grows geometrically (to inf/NaN eventually)."""
    ok, p = attempt(PaperPlant, robot, **kw)
    if not ok:
        return
    v0 = np.array([0.1, -0.1, 0.01])
    p.reset([0.0, 0.0, 0.0], v0)
    m_true = robot.inertia + np.asarray(kw.get("mass_error", 0.0))
    bound = np.abs(v0)
    for k, tau in enumerate(taus):
        p.advance(tau)
        what = f"PaperPlant({robot!r}, **{kw}), stiffness {stiffness(robot, kw):.3g}, period {k}"
        check_finite(what, p.pose, p.velocity)
        bound = bound + kw["dt"] * np.abs(np.asarray(tau, dtype=float)) / m_true
        if np.any(np.abs(p.velocity) > 1.5 * bound + 1e-12):
            raise NonFinite(f"{what}: |velocity| {np.abs(p.velocity)} beyond the bound {bound}")


PLANT_CASE = (
    st.builds(lambda kw: Robot(**kw), PHYS_ROBOT),
    PHYS_PLANT,
    st.lists(vec(3, signed(1e3)), min_size=1, max_size=60),
)


@scaled()
@given(*PLANT_CASE)
def test_paper_plant_physical_stable(robot, kw, taus):
    """Physical plants whose integration is stable (stiffness <= 1) stay finite."""
    assume(stiffness(robot, kw) <= 1.0)
    _advance_all(robot, kw, taus)


@scaled()
@given(*PLANT_CASE)
@example(
    Robot(mass=1e-2, wheel_inertia=1e-9, friction=[100.0, 100.0, 100.0]),
    {
        "dt": 1e-2,
        "mass_error": [0.0] * 3,
        "friction_error": [0.0] * 3,
        "integrator": "rk4",
        "substeps": 1,
    },
    [[1.0, 0.0, 0.0]] * 100,
)  # stiffness 100: RK4 diverges to inf/NaN, yet the plant is accepted
def test_paper_plant_physical(robot, kw, taus):
    """Any validated plant in physical ranges stays finite under bounded forces, or is rejected
    at construction when its integration cannot be stable (as WheeledPlant does)."""
    _advance_all(robot, kw, taus)


@scaled()
@given(st.lists(vec(3, FINITE), min_size=1, max_size=5))
@example([[0.0, 0.0, 1e307]])
def test_paper_plant_full_range_finite(taus):
    """The brief's invariant on the whole finite range: finite forces give a finite state.
    Forces beyond the documented bound of 1e12 (N, N, N m) are refused with
    InvalidParameterError naming tau."""
    p = PaperPlant()
    for tau in taus:
        ok, err = attempt(p.advance, tau)
        if not ok:
            assert isinstance(err, InvalidParameterError), err
            assert "tau" in str(err) and np.max(np.abs(tau)) > 1e12, err
            continue
        check_finite(f"PaperPlant().advance({tau})", p.pose, p.velocity)


def _reference(n: int, values: st.SearchStrategy) -> st.SearchStrategy:
    return hnp.arrays(np.float64, (n, 3), elements=values)


@st.composite
def sim_inputs(draw, values=FLOATS, anything=True):
    n = draw(st.integers(1, 25))
    pick = typed_or_anything if anything else (lambda s: s)
    pos = draw(pick(_reference(n, values)))
    vel = draw(st.one_of(st.none(), pick(_reference(n, values))))
    acc = draw(st.one_of(st.none(), pick(_reference(n, values))))
    q0 = draw(st.one_of(st.none(), pick(vec(3, values))))
    return pos, vel, acc, q0


RESULT_KEYS = ("pose", "velocity", "tau", "gamma", "gamma_hat", "x1_hat", "x2_hat", "measured")


@scaled(0.5)
@given(sim_inputs(), st.sampled_from(["paper", "paper_disturbed", "wheeled"]))
def test_simulate_types(inputs, plant_kind):
    pos, vel, acc, q0 = inputs
    plant = {
        "paper": PaperPlant,
        "paper_disturbed": lambda: PaperPlant(disturbance=Disturbance.sine(1.0, 3.0)),
        "wheeled": mecanum_adrc.WheeledPlant,
    }[plant_kind]()
    ok, res = attempt(mecanum_adrc.simulate, Controller(), plant, pos, vel, acc, q0=q0)
    if ok:
        assert res.pose.shape == (np.shape(pos)[0], 3)
        if is_bounded_input(pos, vel, acc, q0, bound=1e3):
            check_finite("simulate", *(getattr(res, k) for k in RESULT_KEYS))


@scaled(0.5)
@given(
    st.builds(lambda kw: Robot(**kw), PHYS_ROBOT),
    st.builds(lambda kw: Gains(**kw), PHYS_GAINS),
    PHYS_PLANT,
    sim_inputs(values=signed(1e2), anything=False),
)
@example(
    Robot(),
    Gains(c3=2.2250738585072014e-308),  # at rest, C3 dt^2 underflows: NaN
    {
        "dt": 1e-3,
        "mass_error": [0.0] * 3,
        "friction_error": [0.0] * 3,
        "integrator": "rk4",
        "substeps": 10,
    },
    (np.zeros((3, 3)), None, None, None),
)
def test_simulate_physical(robot, gains, plant_kw, inputs):
    pos, vel, acc, q0 = inputs
    ok, c = attempt(Controller, robot, gains, plant_kw["dt"])
    assume(ok)
    ok, p = attempt(PaperPlant, robot, **plant_kw)
    assume(ok and stiffness(robot, plant_kw) <= 1.0)
    ok, res = attempt(mecanum_adrc.simulate, c, p, pos, vel, acc, q0=q0)
    assert ok, res
    note(f"{robot!r} {gains!r} {plant_kw}")
    check_finite("simulate", *(getattr(res, k) for k in RESULT_KEYS))


# --------------------------------------------------------------------------------------------
# Stateful: one controller, random operations, a restored twin compared bit for bit
# --------------------------------------------------------------------------------------------

Y_STEPS = st.one_of(
    vec(3, signed(1.0)),
    st.none(),
    st.builds(
        lambda i, x: [x if j == i else 0.01 for j in range(3)],
        st.integers(0, 2),
        st.sampled_from([math.nan, math.inf, -math.inf]),
    ),
)
POLICY_VALUES = st.one_of(st.none(), FLOATS, span(1e-5, 1e-2))
#: Gains away from the degenerate magnitudes (covered above), so that the machine exercises its
#: own properties: faults, timestamps, resets and restored twins.
ORDINARY_GAINS = st.fixed_dictionaries(
    {
        "c1": span(1.0, 1e3),
        "c2": span(1.0, 1e3),
        "c3": span(1e-2, 1e2),
        "cutoff": span(1e-1, 3e2),
        "k1": span(1e-2, 1e3),
        "k2": span(1e-2, 1e2),
    }
)


def _bits(a: Any) -> bytes:
    return np.asarray(a, dtype=np.float64).tobytes()


class ControllerMachine(RuleBasedStateMachine):
    """Random use of one controller; ``twin`` (when set) is a restored copy that receives the
    same calls and must answer identically, bit for bit."""

    @initialize(strict=st.booleans(), observer=st.sampled_from(["implicit", "explicit"]))
    def start(self, strict, observer):
        self.ctrl = Controller(strict=strict, observer=observer)
        self.twin: Controller | None = None
        self.t = 0.0

    def _both(self, method: str, *args: Any, **kw: Any) -> tuple[bool, Any]:
        before = self.ctrl.snapshot()
        ok, out = attempt(getattr(self.ctrl, method), *args, **kw)
        if not ok:
            np.testing.assert_array_equal(self.ctrl.snapshot(), before, err_msg=repr(out))
        if self.twin is not None:
            ok2, out2 = attempt(getattr(self.twin, method), *args, **kw)
            assert ok2 == ok, (method, args, kw, out, out2)
            if ok:
                assert _bits(out if out is not None else 0.0) == _bits(
                    out2 if out2 is not None else 0.0
                ), (method, args, out, out2)
            else:
                assert type(out2) is type(out) and str(out2) == str(out)
            assert _bits(self.twin.snapshot()) == _bits(self.ctrl.snapshot())
        return ok, out

    @rule(
        y=Y_STEPS,
        p=vec(3, signed(1.0)),
        v=st.one_of(st.none(), vec(3, signed(1.0))),
        stamp=st.sampled_from(["none", "forward", "equal", "backward", "huge_jump", "nan", "inf"]),
        step=st.floats(1e-4, 5e-3),
    )
    def step(self, y, p, v, stamp, step):
        t = {
            "none": None,
            "forward": self.t + step,
            "equal": self.t,
            "backward": self.t - step,
            "huge_jump": self.t + 1e6,
            "nan": math.nan,
            "inf": math.inf,
        }[stamp]
        last = self.ctrl.last_force
        kw = {} if t is None else {"t": t}
        ok, tau = self._both("step", y, p, v, **kw)
        if stamp in ("nan", "inf"):
            assert not ok, "a non-finite timestamp was accepted"
        elif not ok and stamp in ("none", "forward", "huge_jump"):
            assert self.ctrl.strict, tau  # only a sensor fault in strict mode raises here
        if ok:
            if self.ctrl.status & (Status.MEASUREMENT_INVALID | Status.INNOVATION_GATED):
                np.testing.assert_array_equal(tau, last)
            check_finite("step", tau)
            if t is not None:
                self.t = max(self.t, t)

    @rule(
        y0=st.one_of(st.none(), vec(3, signed(1.0))),
        v0=st.one_of(st.none(), vec(3, signed(1.0))),
        full=st.booleans(),
    )
    def reset(self, y0, v0, full):
        ok, err = self._both("reset", y0, v0, full=full)
        assert ok, err

    @rule(g=ORDINARY_GAINS)
    def set_gains(self, g):
        self._both("set_gains", Gains(**g))

    @rule(
        strict=st.one_of(st.none(), st.booleans()),
        dt_min=POLICY_VALUES,
        dt_max=POLICY_VALUES,
        gate=st.one_of(st.none(), FLOATS, span(1e-3, 10.0)),
    )
    def set_policy(self, strict, dt_min, dt_max, gate):
        self._both("set_policy", strict=strict, dt_min=dt_min, dt_max=dt_max, innovation_gate=gate)

    @rule(how=st.sampled_from(["from_state", "restore", "pickle", "copy", "list"]))
    def snapshot_restore(self, how):
        snap = self.ctrl.snapshot()
        if how == "from_state":
            twin = Controller.from_state(snap)
        elif how == "restore":
            twin = Controller()
            twin.restore(snap)
        elif how == "pickle":
            twin = pickle.loads(pickle.dumps(self.ctrl))
        elif how == "copy":
            twin = copy.copy(self.ctrl)
        else:
            twin = Controller.from_state(snap.tolist())
        assert _bits(twin.snapshot()) == _bits(snap)
        self.twin = twin

    @precondition(lambda self: self.twin is not None)
    @rule()
    def swap(self):
        """Continue from the restored one (the original becomes the twin)."""
        self.ctrl, self.twin = self.twin, self.ctrl

    @invariant()
    def outputs_finite_and_status_int(self):
        c = self.ctrl
        assert type(c.status) is int and c.status >= 0
        assert type(c.held_steps) is int and type(c.fault_count) is int
        assert c.held_steps <= c.fault_count
        check_finite("controller state", *controller_outputs(c))
        assert c.dt_min <= c.dt <= c.dt_max


ControllerMachine.TestCase.settings = settings(
    max_examples=max(10, EXAMPLES // 2),
    stateful_step_count=30,
    deadline=None,
    suppress_health_check=_HEALTH,
)
test_controller_state_machine = ControllerMachine.TestCase
