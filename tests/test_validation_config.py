"""Validation of the public API, table-driven: ``mecanum_adrc.config``.

``from_dict`` (the sections and keys of a parsed TOML document) and ``load_config``.

Builders and checks: ``validation_cases.py``; completeness: ``test_validation_coverage.py``.
"""

from __future__ import annotations

import os
import tempfile
from typing import Any

import pytest
from validation_cases import SAME, TYPE, VALUE, Case, Cases, case_ids, check

from mecanum_adrc import config

CASES = Cases()


def _load_toml(text: str):
    fd, path = tempfile.mkstemp(suffix=".toml")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        return config.load_config(path)
    finally:
        os.unlink(path)


# config -----------------------------------------------------------------------------------
_FROM_DICT = "config.from_dict"
_NOT_DATA = {"None": (None, TYPE), "int": (1, TYPE), "list": ([], TYPE), "str": ("robot", TYPE)}
CASES.emit(_FROM_DICT, "data", config.from_dict, _NOT_DATA)
CASES.emit(
    _FROM_DICT,
    ("robot",),
    lambda v: config.from_dict({"robot": v}),
    {"section_not_table": (1.0, TYPE), "section_list": ([1.0], TYPE)},
)
CASES.emit(
    "config.from_dict",
    ("bogus",),
    lambda v: config.from_dict(v),
    {
        "unknown_section": ({"bogus": {}}, VALUE),
        "unknown_key": ({"robot": {"bogus": 1.0}}, VALUE),
    },
)
_TOML_SKIP = ("bytes", "complex_array", "bool_array", "noncontig", "int_array", "object")


def _toml(section: str, key: str, **others: Any):
    """``v -> config.from_dict({section: {key: v}, **others})``: one value of a parsed document."""
    return lambda v: config.from_dict({section: {key: v}, **others})


CASES.scalar(_FROM_DICT, "mass", _toml("robot", "mass"), valid=5.0, domain="positive")
_friction = _toml("robot", "friction")
CASES.vector(_FROM_DICT, "friction", _friction, valid=[2, 2, 1], domain="nonneg", skip=_TOML_SKIP)
_cutoff = _toml("gains", "cutoff")
_positive = {"domain": "positive", "skip": _TOML_SKIP}
CASES.per_axis(_FROM_DICT, "cutoff", _cutoff, valid=[10, 20, 30], **_positive)
_slow = {"cutoff": 0.5, "c1": 0.5, "c2": 0.05, "c3": 0.5, "k1": 0.01, "k2": 0.2}  # stable at 1 s
_dt = _toml("controller", "dt", gains=_slow)
CASES.scalar(_FROM_DICT, "dt", _dt, valid=1.0, domain="positive")
CASES.option(_FROM_DICT, "observer", _toml("controller", "observer"))
CASES.flag(_FROM_DICT, "rejection", _toml("controller", "rejection"))
for _k, _v, _dom in [("duration", 4.0, "positive"), ("settle", 1.0, "nonneg")]:
    CASES.scalar(_FROM_DICT, _k, _toml("experiment", _k), valid=_v, domain=_dom)
_above_half = {"above_half": (0.75, VALUE)}
_fraction = _toml("experiment", "accel_fraction")
CASES.scalar(_FROM_DICT, "accel_fraction", _fraction, domain="positive", extra=_above_half)
for _k, _v in [("start", [0, 0, 0]), ("goal", [1, -1, 0])]:
    CASES.vector(_FROM_DICT, _k, _toml("experiment", _k), valid=_v, skip=_TOML_SKIP)
CASES.option(_FROM_DICT, "plant", _toml("experiment", "plant"))
CASES.emit(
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
CASES.extra(
    "config.from_dict",
    "goal",
    lambda v: config.from_dict({"experiment": {"start": [0, 0, 0], "goal": v}}),
    {"goal_equals_start": ([0, 0, 0], VALUE)},
)

CASES.emit(
    "config.load_config", "path", config.load_config, {"None": (None, TYPE), "float": (1.5, TYPE)}
)
CASES.extra(
    "config.load_config",
    (".toml",),
    _load_toml,
    {
        "invalid_toml": ("robot = [", VALUE),
        "nul_bytes": ("\x00\x01", VALUE),
    },
)
CASES.emit(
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


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_invalid_input(case: Case) -> None:
    check(case)
