"""The tables of docs/experiment.md, generated from the compare JSON (mecanum-adrc/compare/1).

Each table sits between ``<!-- BEGIN GENERATED <name> -->`` and ``<!-- END GENERATED <name> -->``
markers in the page; this script writes them (``--write``), or checks that the committed page
matches (``--check``, exit status 1 and the differing tables otherwise). The numbers are this
repository's simulation on the embedded defaults, never hardware numbers; the paper's own Tables
2-3 (hardware) appear in brackets, quoted from ``mecanum_adrc.experiments.PAPER_TABLES``.

The tables and the comparisons they come from:

- ``paper``: ``mecanum-adrc compare --plant paper``;
- ``wheeled``: ``mecanum-adrc compare`` (the default plant and sensors);
- ``shaping``: ``mecanum-adrc compare --profiles step,cubic --shaping 100 5000``.

Run: ``PYTHONPATH=python python scripts/experiment_tables.py --write`` (or give the JSON files of
those commands with ``--json NAME=PATH`` instead of running them).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import re
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from mecanum_adrc.config import default_config
from mecanum_adrc.experiments import run_comparison
from mecanum_adrc.labels import LABELS

DOC = Path(__file__).resolve().parent.parent / "docs" / "experiment.md"
PROFILES = ("step", "trapezoid", "cubic", "quintic", "jerk_limited")
_HEAD = {"cubic": "S-curve (cubic)"}


def compare_json(name: str) -> dict[str, Any]:
    """The compare JSON of table ``name`` (the command in the module docstring), computed."""
    cfg = default_config()
    exp = cfg.experiment
    if name == "paper":
        exp = dataclasses.replace(exp, plant="paper")
    elif name == "shaping":
        exp = dataclasses.replace(
            exp, profiles=("step", "cubic"), shaping_rate=100.0, shaping_jerk=5000.0
        )
    elif name != "wheeled":
        raise ValueError(f"unknown table {name!r}")
    return run_comparison(dataclasses.replace(cfg, experiment=exp)).to_json()


def fmt(x: float | None) -> str:
    """Three significant digits; exponent form below 0.01 (``8.97e-4``); 0 as ``0``."""
    if x is None or not math.isfinite(x):
        return "-"
    if x == 0.0:
        return "0"
    if abs(x) < 1e-2:
        m, e = f"{x:.2e}".split("e")
        return f"{m}e{int(e)}"
    return f"{x:.3g}"


def _paper(doc: Mapping[str, Any], key: str, kind: str, axis: str) -> str:
    v = doc["paper"].get(key, {}).get(kind, {}).get(axis)
    if v is None:
        return ""
    return f" [{v:.2f}]" if key == "overshoot_pct" else f" [{fmt(v)}]"


def _table(head: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def _metric(doc: Mapping[str, Any], kind: str, key: str, axis: str) -> float | None:
    return doc["profiles"][kind]["metrics"][key][axis]


def _extra(doc: Mapping[str, Any], kind: str, key: str) -> float | None:
    return doc["profiles"][kind]["extra"].get(key)


def paper_table(doc: Mapping[str, Any]) -> str:
    kinds = [k for k in PROFILES if k in doc["profiles"]]
    mp = [
        ", ".join(fmt(_metric(doc, k, "overshoot_pct", a)) for a in ("x", "y", "theta"))
        for k in kinds
    ]
    rows = [["Mp x, y, theta (%)", *mp]]
    for label, key, axis in (
        ("RMSE x (m)", "rmse", "x"),
        ("RMSE y (m)", "rmse", "y"),
        ("max abs error x (m)", "max_abs_error", "x"),
        ("peak jerk of the motion x (m/s³)", "peak_jerk", "x"),
    ):
        rows.append([label, *(fmt(_metric(doc, k, key, axis)) for k in kinds)])
    return _table(["metric", *(_HEAD.get(k, LABELS[k]) for k in kinds)], rows)


def _voltage(v: float | None, limit: float = 12.0) -> str:
    return "12 (limit)" if v is not None and v >= limit - 1e-6 else fmt(v)


_EXTRA_ROWS: tuple[tuple[str, str, Callable[[float | None], str]], ...] = (
    ("peak wheel slip (m/s)", "peak_wheel_slip", fmt),
    ("peak voltage (V)", "peak_voltage", _voltage),
    ("peak current (A)", "peak_current", fmt),
    ("peak electrical power (W)", "peak_power", fmt),
    ("electrical energy per move (J)", "electrical_energy", fmt),
)


def wheeled_table(doc: Mapping[str, Any]) -> str:
    kinds = [k for k in PROFILES if k in doc["profiles"]]
    rows = []
    for key, label, unit, axes in (
        ("overshoot_pct", "Mp", "%", ("x", "y", "theta")),
        ("rmse", "RMSE", None, ("x", "y", "theta")),
    ):
        for a in axes:
            u = unit or ("rad" if a == "theta" else "m")
            cells = [fmt(_metric(doc, k, key, a)) + _paper(doc, key, k, a) for k in kinds]
            rows.append([f"{label} {a} ({u})", *cells])
    rows.append(
        ["max abs error x (m)", *(fmt(_metric(doc, k, "max_abs_error", "x")) for k in kinds)]
    )
    rows.append(
        [
            "final (steady-state) error x (m)",
            *(fmt(_metric(doc, k, "steady_state_error", "x")) for k in kinds),
        ]
    )
    for label, key, f in _EXTRA_ROWS:
        rows.append([label, *(f(_extra(doc, k, key)) for k in kinds)])
    rows.append(
        [
            "peak jerk of the motion x (m/s³)",
            *(fmt(_metric(doc, k, "peak_jerk", "x")) for k in kinds),
        ]
    )
    return _table(["metric", *(_HEAD.get(k, LABELS[k]) for k in kinds)], rows)


def shaping_table(doc: Mapping[str, Any]) -> str:
    kinds = ["step", "cubic", "step_shaped", "cubic_shaped"]
    head = ["metric", "step", "S-curve", "step + shaping", "S-curve + shaping"]
    rows = [
        ["peak current (A)", *(fmt(_extra(doc, k, "peak_current")) for k in kinds)],
        ["peak electrical power (W)", *(fmt(_extra(doc, k, "peak_power")) for k in kinds)],
        ["electrical energy (J)", *(fmt(_extra(doc, k, "electrical_energy")) for k in kinds)],
        ["RMSE x (m)", *(fmt(_metric(doc, k, "rmse", "x")) for k in kinds)],
        ["Mp x (%)", *(fmt(_metric(doc, k, "overshoot_pct", "x")) for k in kinds)],
    ]
    return _table(head, rows)


TABLES: dict[str, Callable[[Mapping[str, Any]], str]] = {
    "paper": paper_table,
    "wheeled": wheeled_table,
    "shaping": shaping_table,
}


def _block(name: str) -> re.Pattern[str]:
    return re.compile(
        rf"(<!-- BEGIN GENERATED {name} -->\n)(.*?)(<!-- END GENERATED {name} -->)", re.S
    )


def generate(docs: Mapping[str, Mapping[str, Any]] | None = None) -> dict[str, str]:
    """Every table's Markdown, from the given compare JSON documents (by table name) or by
    running the comparisons."""
    docs = dict(docs or {})
    return {n: f(docs[n] if n in docs else compare_json(n)) for n, f in TABLES.items()}


def committed_table(text: str, name: str) -> str:
    """The table ``name`` between its markers in the page ``text``."""
    m = _block(name).search(text)
    if m is None:
        raise ValueError(f"docs/experiment.md: no markers for the table {name!r}")
    return m.group(2).rstrip("\n")


def replace_table(text: str, name: str, table: str) -> str:
    """``text`` with the table ``name`` between its markers replaced by ``table``."""
    committed_table(text, name)  # the markers are there
    return _block(name).sub(lambda m: m.group(1) + table + "\n" + m.group(3), text)


def committed(text: str) -> dict[str, str]:
    """The tables between the markers of the page ``text``."""
    return {name: committed_table(text, name) for name in TABLES}


def replace(text: str, tables: Mapping[str, str]) -> str:
    """``text`` with each table between its markers replaced."""
    committed(text)  # every marker is there
    for name, table in tables.items():
        text = replace_table(text, name, table)
    return text


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true", help="rewrite the tables in docs/experiment.md")
    g.add_argument("--check", action="store_true", help="exit 1 if the committed tables differ")
    p.add_argument(
        "--json",
        action="append",
        default=[],
        metavar="NAME=PATH",
        help="read table NAME's compare JSON from PATH instead of running it",
    )
    args = p.parse_args(argv)
    docs = {}
    for item in args.json:
        name, _, path = item.partition("=")
        docs[name] = json.loads(Path(path).read_text())
    tables = generate(docs)
    text = DOC.read_text()
    if args.write:
        DOC.write_text(replace(text, tables))
        return 0
    old = committed(text)
    bad = [n for n in tables if tables[n] != old[n]]
    for n in bad:
        print(f"table {n!r} differs:\n--- committed\n{old[n]}\n--- generated\n{tables[n]}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
