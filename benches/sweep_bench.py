"""Sweep and Monte-Carlo throughput: trials per second on the local backend and on Dask
LocalClusters of 1 and 2 worker processes (docs/benchmarks.md, "Sweeps").

    python benches/sweep_bench.py [--plant wheeled] [--points 4] [--trials 40] [--chunk 10]
    python benches/sweep_bench.py --what montecarlo --plant paper --trials 400 --chunk 50

``--what sweep`` (default) runs the same grid design (``--points`` values of ``gains.wn``,
``--trials`` Monte-Carlo trials each, ``--chunk`` trials per task); ``--what montecarlo`` runs
``monte_carlo`` of the cubic profile (``--points`` x ``--trials`` trials, ``--chunk`` per task).
Each on: local threads (1 and 2), a ``LocalCluster`` of 1 and of 2 single-threaded worker
processes. The cluster start-up is timed apart (not in trials/s); each configuration runs
``--repeats`` times after one warm-up. Reported per configuration: the median wall time and
trials/s, the CPU time the working processes spent (this process for the local threads; the
sum over the workers, read with ``client.run(time.process_time)``, plus this process, for
Dask), the CPU utilisation (CPU time / wall time: how many cores the run actually got) and the
load average before and after. Every run's results are checked equal to the first's (the
backends agree bit for bit).

The machine may be shared: a speed-up from 1 to 2 workers is only meaningful when the
utilisation of the 2-worker run is near 2; otherwise the CPU seconds per trial (which stay
about constant if the work itself scales) and the utilisation show what was measured.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np

import mecanum_adrc
from mecanum_adrc.config import default_config
from mecanum_adrc.montecarlo import monte_carlo
from mecanum_adrc.sweep import Design, sweep


def _load() -> str:
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--what", choices=("sweep", "montecarlo"), default="sweep")
    ap.add_argument("--plant", choices=("paper", "wheeled"), default="wheeled")
    ap.add_argument("--points", type=int, default=4)
    ap.add_argument("--trials", type=int, default=40)
    ap.add_argument("--chunk", type=int, default=10)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-local", action="store_true", help="only the Dask rows")
    args = ap.parse_args()

    cfg = default_config()
    cfg = dataclasses.replace(cfg, experiment=dataclasses.replace(cfg.experiment, plant=args.plant))
    n = args.points * args.trials
    if args.what == "sweep":
        wn = np.linspace(3.0, 8.0, args.points).tolist()
        design = Design(config=cfg, grid={"gains.wn": wn}, trials=args.trials, chunk=args.chunk)

        def run(**kw: Any) -> dict[str, np.ndarray]:
            return sweep(design, progress=False, **kw).columns

        local = {1: {"workers": 1}, 2: {"workers": 2}}
        dask_kw: dict[str, Any] = {"backend": "dask"}
    else:

        def run(**kw: Any) -> dict[str, np.ndarray]:
            return monte_carlo(cfg, trials=n, seed=0, chunk=args.chunk, **kw).metrics

        local = {1: {"threads": 1}, 2: {"threads": 2}}
        dask_kw = {}
    print(
        f"mecanum-adrc {mecanum_adrc.__version__}, Python {platform.python_version()}, "
        f"{os.cpu_count()} CPUs; {args.what}, {args.plant} plant, {n} trials "
        f"({args.points} x {args.trials}), {args.chunk} per chunk; median of {args.repeats}"
    )
    print(
        f"{'':<28} {'wall':>8} {'trials/s':>9} {'CPU':>8} {'CPU/trial':>10} {'util':>5}  "
        "load before / after"
    )
    reference: dict[str, np.ndarray] | None = None

    def timed(label: str, cpu: Callable[[], float], **kw: Any) -> None:
        nonlocal reference
        run(**kw)  # warm-up
        walls, cpus = [], []
        before = _load()
        for _ in range(args.repeats):
            c0, t0 = cpu(), time.perf_counter()
            res = run(**kw)
            walls.append(time.perf_counter() - t0)
            cpus.append(cpu() - c0)
            if reference is None:
                reference = res
            for k, v in reference.items():
                assert np.array_equal(v, res[k], equal_nan=True), (label, k)
        wall, used = statistics.median(walls), statistics.median(cpus)
        print(
            f"{label:<28} {wall:7.3f}s {n / wall:9.1f} {used:7.3f}s {1e3 * used / n:8.2f}ms "
            f"{used / wall:5.2f}  {before} / {_load()}  (wall {min(walls):.3f}-{max(walls):.3f})"
        )

    if not args.no_local:
        for t, kw in local.items():
            timed(f"local, {t} thread{'s' if t > 1 else ''}", time.process_time, **kw)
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

        def cpu(client: Any = client) -> float:
            return time.process_time() + sum(client.run(time.process_time).values())

        try:
            timed(f"dask, {w} worker process{'es' if w > 1 else ''}", cpu, client=client, **dask_kw)
        finally:
            client.close()
            cluster.close()
        print(f"{'':<28} (cluster start-up {start:.2f} s, not counted)")


if __name__ == "__main__":
    main()
