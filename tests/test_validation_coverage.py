"""Completeness of the validation tables: every public callable has cases.

The cases are in the area files ``test_validation_<area>.py`` (:data:`validation_cases.AREAS`);
this file gathers them, checks that the fixtures the cases start from are valid, and that every
public callable of ``mecanum_adrc``, ``mecanum_adrc.profiles`` and ``mecanum_adrc.metrics`` (but
the :data:`validation_cases.EXEMPT` ones) and every invalid class has at least one case.
"""

from __future__ import annotations

import collections
import importlib
from pathlib import Path

import numpy as np
from validation_cases import AREAS, EXEMPT, Case, canon

import mecanum_adrc
from mecanum_adrc import Controller, metrics, profiles

AREA = {a: importlib.import_module(f"test_validation_{a}") for a in AREAS}
CASES: list[Case] = [case for module in AREA.values() for case in module.CASES]


def test_the_table_fixtures_are_valid() -> None:
    """The valid spellings the cases start from are accepted (else every case is moot)."""
    control, runs = AREA["control"], AREA["plants"]
    marked, snap = control.MARKED, control.SNAP
    np.testing.assert_array_equal(Controller.from_state(marked).snapshot(), marked)
    assert canon(Controller.from_state(snap)) == canon(Controller.from_state(snap.tolist()))
    prev, out, status = control._held([0.0, 0.0, 0.0])
    assert status == 0 and np.all(np.isfinite(out))
    assert control._batch()[0].shape == (6, 3)
    assert runs._sim().tau.shape == (runs.SIM_N, 3)
    assert set(AREA["metrics"]._summary()) == set(metrics.SUMMARY_KEYS)
    assert runs._mc().trials == 2


def test_every_public_callable_has_validation_cases() -> None:
    # the cases of every area file are gathered here
    files = {p.stem for p in Path(__file__).parent.glob("test_validation_*.py")}
    assert files - {Path(__file__).stem} == {f"test_validation_{a}" for a in AREAS}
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
