#!/usr/bin/env python3
"""Compare two result files of ``mecanum-adrc compare --json`` (or ``montecarlo --json``)
number by number: prints every path where they differ and exits 1 if any does.

    scripts/same_results.py before.json after.json

Used to check that a restructuring changed no result (docs/benchmarks.md, "Architecture").
Floats are compared exactly; ``--rtol`` allows a relative tolerance.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any


def differences(a: Any, b: Any, rtol: float, path: str = "") -> list[str]:
    """Paths (``/key[index]``) where ``a`` and ``b`` differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        out: list[str] = []
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'after' if k in b else 'before'}")
            else:
                out += differences(a[k], b[k], rtol, f"{path}/{k}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: length {len(a)} != {len(b)}"]
        return [
            d
            for i, (x, y) in enumerate(zip(a, b, strict=True))
            for d in differences(x, y, rtol, f"{path}[{i}]")
        ]
    if isinstance(a, float) and isinstance(b, float) and rtol > 0:
        same = math.isclose(a, b, rel_tol=rtol) or (math.isnan(a) and math.isnan(b))
        return [] if same else [f"{path}: {a!r} != {b!r}"]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--rtol", type=float, default=0.0)
    args = p.parse_args(argv)
    with open(args.before) as f, open(args.after) as g:
        diffs = differences(json.load(f), json.load(g), args.rtol)
    for d in diffs:
        print(d)
    print(f"{len(diffs)} differences")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
