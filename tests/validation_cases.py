"""Shared machinery of the table-driven validation tests of the public API (``test_validation_*``).

Every area file (``test_validation_control.py``, ``_plants``, ``_profiles``, ``_metrics``,
``_config``) builds its :class:`Cases`: each one public callable called with *one*
argument replaced by a member of an invalid class (NaN, +inf, -inf, zero or negative where
positivity is required, wrong length or dimension, wrong type, bool for a number, ...) or by an
equivalent spelling that must be accepted (an int for a float, a non-contiguous array). Expected
outcomes:

- ``VALUE`` / ``SHAPE``: a :class:`MecanumAdrcError` of the ``ValueError`` family (values and
  shapes);
- ``TYPE``: an :class:`InvalidTypeError` (``MecanumAdrcError`` and ``TypeError``);
- ``SAME``: accepted, with a result equal (bit for bit) to the one of the reference spelling
  (the float, the contiguous copy);
- ``HOLD``: a measurement fault of ``Controller.step``: accepted, the previous output is returned
  and ``status`` is non-zero.

Every error message must name the argument. A pyo3 ``PanicException`` (a ``BaseException``) or a
builtin exception instead of the package's fails the case. ``test_validation_coverage.py`` checks
that every public callable of ``mecanum_adrc``, ``mecanum_adrc.profiles`` and
``mecanum_adrc.metrics`` has cases in one of the area files (:data:`AREAS`).

This module holds what the areas share: the case type and its builders (the invalid classes per
kind of argument), the comparison of results and the check of one case.
"""

from __future__ import annotations

import collections
import dataclasses
import math
import re
import warnings
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np
import pytest

from mecanum_adrc import (
    Butterworth,
    Controller,
    Disturbance,
    InvalidTypeError,
    Kinematics,
    MecanumAdrcError,
    PaperPlant,
    SimulationResult,
    WheeledPlant,
    config,
    montecarlo,
    profiles,
)

NAN, INF = math.nan, math.inf

VALUE, SHAPE, TYPE, SAME, HOLD = "value", "shape", "type", "same", "hold"

#: The area files, ``test_validation_<area>.py``, each with its list ``CASES``.
AREAS = ("control", "plants", "profiles", "metrics", "config")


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


# --------------------------------------------------------------------------------------------
# Invalid classes per kind of argument
# --------------------------------------------------------------------------------------------


def scalar_table(valid, domain, required, skip=()):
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


def vector_table(valid, domain, required, n=3, skip=()):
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


def _array_table(v: np.ndarray, strided: np.ndarray, mask: np.ndarray, key: str) -> dict:
    """The classes every array argument has: wrong types (a ``mask`` of bools, a dict with one
    ``key``) and the accepted spellings (a ``strided`` view of ``v``, integers)."""
    return {
        "str": ("abc", TYPE),
        "complex_array": (v + 1j, TYPE),
        "object": (object(), TYPE),
        "dict": ({key: 1.0}, TYPE),
        "bool_array": (mask, TYPE),
        "noncontig": (strided, SAME, v.copy()),
        "int_array": (v.astype(np.int64), SAME, v.copy()),
    }


def _keyword(make: Callable[..., Any], name: str, value: Any) -> Any:
    return make(**{name: value})


def keyword(make: Callable[..., Any], name: str) -> Callable[[Any], Any]:
    """``v -> make(name=v)``: the build of a case that replaces one keyword argument."""
    return partial(_keyword, make, name)


class Cases(list):
    """The cases of one area, with one builder per kind of argument."""

    def emit(
        self, cid: str, arg: str | tuple[str, ...], build: Callable[[Any], Any], table, **over
    ):
        """Add one case per entry ``cls -> (value, expect[, reference value])`` of ``table``;
        ``over`` replaces the expected outcome of some classes."""
        for cls, entry in table.items():
            expect = over.get(cls, entry[1])
            ref = partial(build, entry[2]) if expect == SAME else None
            self.append(Case(cid, cls, arg, partial(build, entry[0]), expect, ref))

    def keywords(self, kind: str, cid: str, make: Callable[..., Any], table, **common):
        """The builder ``kind`` (``"scalar"``, ``"per_axis"``, ...) for each keyword argument of
        ``make``: ``table`` maps an argument to ``(valid value, domain)``; ``common`` goes to every
        call."""
        for name, (valid, domain) in table.items():
            getattr(self, kind)(
                cid, name, keyword(make, name), valid=valid, domain=domain, **common
            )

    def scalar(
        self, cid, arg, build, *, valid=None, domain="finite", required=False, skip=(), extra=None
    ):
        """A float argument: finite (``domain="finite"``), ``"positive"`` or ``"nonneg"``."""
        self.emit(cid, arg, build, scalar_table(valid, domain, required, skip))
        self.emit(cid, arg, build, extra or {})

    def vector(
        self, cid, arg, build, *, valid, n=3, domain="finite", required=False, skip=(), **over
    ):
        """A sequence of ``n`` floats."""
        self.emit(cid, arg, build, vector_table(valid, domain, required, n, skip), **over)

    def per_axis(
        self, cid, arg, build, *, valid, domain="finite", required=False, skip=(), extra=None
    ):
        """A float (same on every axis) or a sequence of 3."""
        table = scalar_table(valid[0], domain, required, skip)
        vec = vector_table(valid, domain, required, 3, skip)
        table.update({k: v for k, v in vec.items() if k not in table})
        self.emit(cid, arg, build, table)
        self.emit(cid, arg, build, extra or {})

    def rows(self, cid, arg, build, *, valid, required=True, skip=(), extra=None, **over):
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
            **_array_table(v, big[:, ::2], v != 0.0, "x"),
        }
        if required:
            t["None"] = (None, TYPE)
        for k in skip:
            t.pop(k, None)
        self.emit(cid, arg, build, t, **over)
        self.emit(cid, arg, build, extra or {})

    def signal(self, cid, arg, build, *, valid, skip=(), extra=None):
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
            **_array_table(v, big[::2], v != 0.0, "x"),
            "None": (None, TYPE),
        }
        for k in skip:
            t.pop(k, None)
        self.emit(cid, arg, build, t)
        self.emit(cid, arg, build, extra or {})

    def times(self, cid, arg, build, *, valid, skip=()):
        """Sample times of the metrics: shape (N,), finite, strictly increasing."""
        t = np.asarray(valid, dtype=np.float64)
        big = np.zeros(2 * t.size)
        big[::2] = t
        table = {
            "nan_element": (np.r_[t[:-1], NAN], VALUE),
            "+inf_element": (np.r_[t[:-1], INF], VALUE),
            "-inf_element": (np.r_[-INF, t[1:]], VALUE),
            "decreasing": (t[::-1].copy(), VALUE),
            "repeated": (np.r_[t[:1], t[:-1]], VALUE),
            "2d": (t[None, :].copy(), SHAPE),
            "wrong_length": (t[:-1].copy(), SHAPE),
            **_array_table(t, big[::2], t > 3, "t"),
            "None": (None, TYPE),
        }
        self.emit(cid, arg, build, {k: v for k, v in table.items() if k not in skip})

    def setpoint(self, cid, arg, build, *, valid):
        """A set point of the metrics (start, goal): a scalar or one value per axis."""
        t = vector_table(valid, "finite", True)
        t["bool"] = (True, TYPE)
        t["scalar_nan"] = (NAN, VALUE)
        self.emit(cid, arg, build, t)

    def flag(self, cid, arg, build, *, required=False):
        """A ``bool`` argument: numbers and strings are rejected (swapped arguments)."""
        t = {"int": (1, TYPE), "float": (1.0, TYPE), "str": ("yes", TYPE)}
        if required:
            t["None"] = (None, TYPE)
        self.emit(cid, arg, build, t)

    def count(self, cid, arg, build, *, valid, minimum, required=False, skip=(), extra=None):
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
        self.emit(cid, arg, build, t)
        self.emit(cid, arg, build, extra or {})

    def instance(self, cid, arg, build, *, wrong, required=False):
        """An instance of one of the package's classes."""
        t = {"int": (1, TYPE), "str": ("abc", TYPE), "wrong_class": (wrong, TYPE)}
        if required:
            t["None"] = (None, TYPE)
        self.emit(cid, arg, build, t)

    def option(self, cid, arg, build, *, required=False):
        """A string naming one of a fixed set of options."""
        t = {"unknown": ("no_such_option", VALUE), "int": (1, TYPE), "bytes": (b"abc", TYPE)}
        if required:
            t["None"] = (None, TYPE)
        self.emit(cid, arg, build, t)

    def extra(self, cid, arg, build, table):
        """Out-of-range values specific to one argument: ``{cls: (value, expect)}``."""
        self.emit(cid, arg, build, table)


def sample_times(duration: float) -> np.ndarray:
    """The times at which a profile or a scaling is compared (before, at and after its end)."""
    return np.linspace(0.0, 1.5 * duration + 1.0, 9)


# --------------------------------------------------------------------------------------------
# Running one case
# --------------------------------------------------------------------------------------------


def canon(x: Any) -> Any:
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
        return ("dict", tuple(sorted((k, canon(v)) for k, v in x.items())))
    if isinstance(x, (tuple, list)):
        return (type(x).__name__, tuple(canon(v) for v in x))
    if isinstance(x, Controller):
        return ("Controller", canon(x.snapshot()))
    if isinstance(x, (PaperPlant, WheeledPlant)):
        trace = []
        for k in range(3):
            x.advance([1.0, -0.5, 0.1 * k])
            trace.append((x.pose, x.velocity))
        return (type(x).__name__, x.dt, x.substeps, canon(trace))
    if isinstance(x, Disturbance):
        return ("Disturbance", x.kind, canon([x.at(t, k) for t, k in [(0, 0), (1.5, 1), (9, 7)]]))
    if isinstance(x, Kinematics):
        return ("Kinematics", canon(x.jacobian), canon(x.pseudo_inverse))
    if isinstance(x, Butterworth):
        return ("Butterworth", canon(x.coefficients))
    if isinstance(x, profiles.Profile):
        return ("Profile", repr(x), canon(x.sample(sample_times(x.duration))))
    if isinstance(x, profiles.TimeScaling):
        return (repr(x), canon(x(sample_times(x.duration))))
    if isinstance(x, SimulationResult):
        return ("SimulationResult", canon(x.to_dict()))
    if isinstance(x, config.Config):
        return ("Config", canon(x.to_dict()))
    if isinstance(x, montecarlo.MonteCarloResult):
        return ("MonteCarloResult", x.profile, x.seed, canon(x.metrics))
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


def _problem(case: Case) -> str | None:
    result, exc, caught = _run(case.call)
    if case.expect == SAME:
        if exc is not None:
            return f"rejected with {type(exc).__module__}.{type(exc).__name__}: {exc}"
        ref, ref_exc, _ = _run(case.reference)
        if ref_exc is not None:
            return f"the reference call failed: {ref_exc!r}"
        if canon(result) != canon(ref):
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


def case_ids(cases: list[Case]) -> list[str]:
    """The pytest ids of ``cases``: ``callable-arg-class``, numbered where one repeats."""
    seen: collections.Counter = collections.Counter()
    return [_test_id(c, seen) for c in cases]


def check(case: Case) -> None:
    """Fail the running test unless ``case`` has its expected outcome."""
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
        "PlantProtocol",  # a typing.Protocol: not called, tested in test_python_plant.py
        "ShapeError",
        "SimulationResult",
        "Status",
    },
    "profiles": {"ScalingSample", "ProfileSample", "JerkLimitedTimes", "TimeScaling"},
    "metrics": set(),
}
