"""Per-call cost of the controller step from Python, for 3 axes (docs/benchmarks.md).

    python benches/python_bench.py [--calls N]

Compares the call forms of ``mecanum_adrc.Controller`` (numpy arrays, lists, ``step_into``
with a preallocated output, ``step_batch`` per sample), the NumPy reference implementation used
by the tests, a plain-Python scalar implementation of the same equations (below, for comparison
only), and pyadrc's ``StateSpace`` controller (one per axis, three calls) if it is installed.
Also times the vectorized profile sampling per point. Each call form runs in a plain
``for y in rows:`` loop over pre-made inputs, as a user's loop would; the first row is that loop
with nothing in it. Prints a table: medians of 7 runs.
"""

from __future__ import annotations

import argparse
import importlib
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import mecanum_adrc
from mecanum_adrc import Controller, Gains, Robot, profiles

# The NumPy reference is test-only code: it lives in tests/ and does not ship in the wheel.
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
ref_impl = importlib.import_module("reference")


class ScalarADRC:
    """The implicit controller step of docs/model.md on plain floats (no numpy), 3 axes."""

    def __init__(self, robot: Robot, gains: Gains, dt: float) -> None:
        m, mu = robot.inertia.tolist(), robot.friction.tolist()
        c1, c2, c3 = gains.c1.tolist(), gains.c2.tolist(), gains.c3.tolist()
        self.dt = dt
        self.m, self.mu, self.c2, self.c3 = m, mu, c2, c3
        self.k1, self.k2 = gains.k1.tolist(), gains.k2.tolist()
        self.b = [1.0 / x for x in m]
        self.g = [1.0 + mu[i] / m[i] * dt for i in range(3)]
        self.big_a = [1.0 + c1[i] * dt + c2[i] * dt * dt / self.g[i] for i in range(3)]
        self.h = [c3[i] * dt * dt / self.g[i] for i in range(3)]
        self.bq = []
        for wc in gains.cutoff.tolist():
            k = wc / math.tan(0.5 * wc * dt)
            a0 = k * k + math.sqrt(2) * wc * k + wc * wc
            self.bq.append(
                (
                    wc * wc / a0,
                    2 * wc * wc / a0,
                    wc * wc / a0,
                    2 * (wc * wc - k * k) / a0,
                    (k * k - math.sqrt(2) * wc * k + wc * wc) / a0,
                )
            )
        self.z = [[0.0, 0.0] for _ in range(3)]
        self.x1, self.x2, self.tau = [0.0] * 3, [0.0] * 3, [0.0] * 3

    def step(self, y, p, v, a):
        dt = self.dt
        out = [0.0, 0.0, 0.0]
        for i in range(3):
            g, h = self.g[i], self.h[i]
            w = y[i] - self.x1[i] - dt * (self.x2[i] + dt * self.b[i] * self.tau[i]) / g
            if h > 0 and abs(w) <= h:
                e, s = 0.0, w / h
            else:
                s = 1.0 if w > 0 else (-1.0 if w < 0 else 0.0)
                e = (w - h * s) / self.big_a[i]
            self.x2[i] = (
                self.x2[i] + dt * (self.b[i] * self.tau[i] + self.c2[i] * e + self.c3[i] * s)
            ) / g
            self.x1[i] = y[i] - e
            b0, b1, b2, a1, a2 = self.bq[i]
            z = self.z[i]
            yf = b0 * s + z[0]
            z[0] = b1 * s - a1 * yf + z[1]
            z[1] = b2 * s - a2 * yf
            u = a[i] - self.k1[i] * (y[i] - p[i]) - self.k2[i] * (self.x2[i] - v[i])
            t = self.mu[i] * self.x2[i] + self.m[i] * u - self.m[i] * self.c3[i] * yf
            self.tau[i] = t
            out[i] = t
        return out


def per_call(fn, calls: int, repeats: int = 7) -> float:
    """Median seconds per call of ``fn()`` over ``repeats`` runs of ``calls`` calls."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        times.append((time.perf_counter() - t0) / calls)
    return statistics.median(times)


def per_row(stmt: str, names: dict, rows: list, repeats: int = 7) -> float:
    """Median seconds per iteration of ``for y in rows: <stmt>``, a plain loop as a user writes
    it (the loop itself costs a few tens of ns: see the ``pass`` row)."""
    ns = dict(names)
    exec(f"def _run(rows):\n    for y in rows:\n        {stmt}\n", ns)
    run = ns["_run"]
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        run(rows)
        times.append((time.perf_counter() - t0) / len(rows))
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=100_000)
    args = parser.parse_args()
    n = args.calls
    rng = np.random.default_rng(0)
    ys = list(rng.normal(0, 1e-3, (1024, 3)))  # 1-D float64 rows, made once
    p, z = np.array([-0.1, 0.1, 0.0]), np.zeros(3)
    arrays = [ys[k & 1023] for k in range(n)]
    lists = [y.tolist() for y in arrays]
    tuples = [tuple(y) for y in lists]
    names = {
        "c": Controller(),
        "p": p,
        "z": z,
        "pl": p.tolist(),
        "zl": z.tolist(),
        "pt": tuple(p.tolist()),
        "zt": (0.0, 0.0, 0.0),
        "out": np.empty(3),
    }
    rows = [("the loop alone (for y in rows: pass)", per_row("pass", names, arrays))]
    for label, stmt, data in [
        ("Controller.step, numpy arrays (4)", "c.step(y, p, z, z)", arrays),
        ("Controller.step, numpy arrays (y, pos)", "c.step(y, p)", arrays),
        ("Controller.step, lists (4)", "c.step(y, pl, zl, zl)", lists),
        ("Controller.step, tuples of floats (4)", "c.step(y, pt, zt, zt)", tuples),
        ("Controller.step_into, numpy (4)", "c.step_into(out, y, p, z, z)", arrays),
        ("Controller.step_into, numpy (y, pos)", "c.step_into(out, y, p)", arrays),
    ]:
        rows.append((label, per_row(stmt, names, data)))
    c = names["c"]
    big = rng.normal(0, 1e-3, (100_000, 3))
    pos = np.tile(p, (100_000, 1))
    batch = per_call(lambda: c.step_batch(big, pos), 5) / 100_000
    rows.append(("Controller.step_batch, per sample", batch))
    r = ref_impl.ReferenceController(
        {
            "mass": 4.7,
            "wheel_radius": 0.03,
            "d1": 0.255,
            "d2": 0.085,
            "platform_inertia": Robot().platform_inertia,
            "wheel_inertia": Robot().wheel_inertia,
            "friction": (2.0, 2.0, 0.2),
        },
        {
            "c1": (250,) * 3,
            "c2": (15,) * 3,
            "c3": (2.5,) * 3,
            "cutoff": (17.5, 25, 20),
            "k1": (25,) * 3,
            "k2": (10,) * 3,
        },
        1e-3,
    )
    names.update(r=r, s=ScalarADRC(Robot(), Gains(), 1e-3))
    ref_time = per_row("r.step(y, p, z, z)", names, arrays[: n // 10])
    rows.append(("reference (NumPy, tests only)", ref_time))
    rows.append(("plain-Python scalar, 3 axes", per_row("s.step(y, pl, zl, zl)", names, lists)))
    try:
        import pyadrc

        axes = [
            pyadrc.StateSpace(order=2, delta=1e-3, b0=1 / 5.0, w_cl=5.0, k_eso=10.0)
            for _ in range(3)
        ]

        names["axes"] = axes
        stmt = "axes[0](y[0], 0.0, pl[0]); axes[1](y[1], 0.0, pl[1]); axes[2](y[2], 0.0, pl[2])"
        rows.append(("pyadrc StateSpace, 3 axes (3 calls)", per_row(stmt, names, lists[: n // 5])))
    except ImportError:
        rows.append(("pyadrc (not installed)", float("nan")))
    t = np.arange(10_000) * 1e-3
    for kind, prof in [
        ("step", profiles.step([0, 0, 0], [-0.5, 0.5, 0])),
        ("cubic", profiles.cubic([0, 0, 0], [-0.5, 0.5, 0], 4.0)),
        ("quintic", profiles.quintic([0, 0, 0], [-0.5, 0.5, 0], 4.0)),
        (
            "trapezoid",
            profiles.trapezoid([0, 0, 0], [-0.5, 0.5, 0], duration=4.0, accel_fraction=1 / 3),
        ),
        (
            "jerk_limited",
            profiles.jerk_limited([0, 0, 0], [-0.5, 0.5, 0], v_max=0.2, a_max=0.2, j_max=1.0),
        ),
    ]:
        rows.append(
            (
                f"profile {kind}.sample, per point (10^4 grid)",
                per_call(lambda prof=prof: prof.sample(t), 50) / t.size,
            )
        )
    print(
        f"mecanum-adrc {mecanum_adrc.__version__}, Python {platform.python_version()}, "
        f"numpy {np.__version__}, {platform.machine()} {platform.processor() or ''}".rstrip()
    )
    width = max(len(name) for name, _ in rows)
    print(f"{'call':<{width}}  {'median':>10}")
    for name, sec in rows:
        cell = "-" if math.isnan(sec) else f"{sec * 1e9:7.0f} ns"
        print(f"{name:<{width}}  {cell:>10}")


if __name__ == "__main__":
    main()
