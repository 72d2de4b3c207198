"""Sweep throughput: trials per second on the local backend and on Dask LocalClusters
(docs/benchmarks.md, "Sweeps").

    python benches/sweep_bench.py [--plant wheeled] [--points 4] [--trials 40] [--chunk 10]

Runs the same grid design (``--points`` values of ``gains.wn``, ``--trials`` Monte-Carlo trials
each, ``--chunk`` trials per task) on: local threads (1 and 2), a ``LocalCluster`` of 1 and of 2
single-threaded worker processes. The cluster start-up is timed apart (not in trials/s); each
configuration runs ``--repeats`` times after one warm-up, and the median wall time is reported.
Every run's rows are checked equal to the first's (the backends agree bit for bit).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import statistics
import time

import numpy as np

import mecanum_adrc
from mecanum_adrc.config import default_config
from mecanum_adrc.sweep import Design, sweep


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plant", choices=("paper", "wheeled"), default="wheeled")
    ap.add_argument("--points", type=int, default=4)
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--chunk", type=int, default=10)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()

    cfg = default_config()
    cfg = dataclasses.replace(cfg, experiment=dataclasses.replace(cfg.experiment, plant=args.plant))
    wn = np.linspace(3.0, 8.0, args.points).tolist()
    design = Design(config=cfg, grid={"gains.wn": wn}, trials=args.trials, chunk=args.chunk)
    n = args.points * args.trials
    print(
        f"mecanum-adrc {mecanum_adrc.__version__}, Python {platform.python_version()}, "
        f"{os.cpu_count()} CPUs; {args.plant} plant, {args.points} points x {args.trials} "
        f"trials = {n} trials, {args.chunk} per chunk; median of {args.repeats}"
    )
    reference = None

    def timed(label: str, **kw: object) -> None:
        nonlocal reference
        sweep(design, progress=False, **kw)  # warm-up
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            res = sweep(design, progress=False, **kw)
            times.append(time.perf_counter() - t0)
            if reference is None:
                reference = res.columns
            for k, v in reference.items():
                assert np.array_equal(v, res.columns[k]), (label, k)
        med = statistics.median(times)
        print(
            f"{label:<34} {med:8.3f} s  {n / med:9.1f} trials/s  (runs {min(times):.3f}-"
            f"{max(times):.3f} s)"
        )

    timed("local, 1 thread", workers=1)
    timed("local, 2 threads", workers=2)
    try:
        import distributed
    except ImportError:
        print("dask.distributed not installed: no cluster rows")
        return
    for w in (1, 2):
        t0 = time.perf_counter()
        cluster = distributed.LocalCluster(
            n_workers=w, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = distributed.Client(cluster)
        start = time.perf_counter() - t0
        try:
            timed(f"dask, {w} worker process{'es' if w > 1 else ''}", backend="dask", client=client)
        finally:
            client.close()
            cluster.close()
        print(f"{'':<34} (cluster start-up {start:.2f} s, not counted)")


if __name__ == "__main__":
    main()
