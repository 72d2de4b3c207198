"""Parameter sweeps: a design (grid or seeded random sample) of configurations, each run as
Monte-Carlo trials in Rust, on local threads or on a Dask cluster, into one Parquet file.

A design (:class:`Design`, or a TOML file read by :func:`load_design`) expands into *chunks*:
``chunk`` consecutive Monte-Carlo trials of one design point, one call of
``_core.monte_carlo_trials`` (GIL released). Trial ``i`` of a point depends on ``(seed, i)`` and
the point alone, so the results are bit-identical whatever the backend, the worker count, the
chunking, the order the chunks finish in, or a worker lost and its chunk rerun.

Backends:

* ``"local"`` (default): a pool of in-process threads (``workers``, default one per core);
* ``"dask"``: ``dask.distributed`` (the optional extra ``mecanum-adrc[dask]``): an existing
  ``Client``, a scheduler address, or ``workers=N`` for a ``LocalCluster`` of N single-threaded
  worker processes started and closed by the call. Each chunk is a task with ``retries``.

With ``out``, each finished chunk is written at once to ``<out>.parts/chunk-NNNNNN.parquet``
(with a ``manifest.json`` holding the design's fingerprint); a run stopped by a crash or Ctrl-C
and started again with the same design skips the chunks already written. When every chunk is
there, the rows (ordered by point, then trial) go to ``out`` with the design, the configuration
and the package version as file metadata, and the parts are removed.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import math
import os
import shutil
import sys
import uuid
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core, _validate
from ._dask import client_for, run_tasks
from ._io import strict_dumps
from ._sweep_design import FIELDS, Design, apply_point, design_from_dict, load_design
from .config import from_dict
from .exceptions import InvalidParameterError
from .labels import AXES
from .montecarlo import PER_AXIS, PYTHON_PLANTS, SCALARS, Randomization, progress_bar, run_trials

__all__ = [
    "FIELDS",
    "Design",
    "SweepResult",
    "design_from_dict",
    "evaluate_points",
    "load_design",
    "read_results",
    "run_chunk",
    "sweep",
]

#: Metric columns of a row, in order.
METRIC_COLUMNS: tuple[str, ...] = tuple(
    [f"{k}_{a}" for k in PER_AXIS for a in AXES] + list(SCALARS)
)
_SCHEMA = "mecanum-adrc/sweep/1"


# -------------------------------------------------------------------------------------------
# Tasks
# -------------------------------------------------------------------------------------------


def _chunks(design: Design) -> list[tuple[int, int, int]]:
    """(point, first trial, number of trials) of every chunk, in order."""
    out = []
    for p in range(len(design.points())):
        for first in range(0, design.trials, design.chunk):
            out.append((p, first, min(design.chunk, design.trials - first)))
    return out


def _task(
    design: Design,
    point: Mapping[str, Any],
    first: int,
    n: int,
) -> dict[str, Any]:
    """The plain-data description of one chunk (picklable, small)."""
    rnd = dataclasses.asdict(design.randomization)
    rnd["disturbance"] = tuple(rnd["disturbance"])
    rnd["noise"] = tuple(rnd["noise"])
    return {
        "config": design.config.to_dict(),
        "profile": design.profile,
        "randomization": rnd,
        "point": dict(point),
        "seed": design.seed,
        "first": first,
        "trials": n,
    }


def run_chunk(task: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """Run one chunk (see :func:`_task`): in Rust, one thread, on a core plant; one trial after
    another in this process on a plant written in Python (``plant = "mujoco"``, the trials of
    :func:`mecanum_adrc.montecarlo.monte_carlo`). The metric columns (:data:`METRIC_COLUMNS`,
    float64, one entry per trial). Runs on a worker."""
    base = Design(
        config=from_dict(task["config"]),
        profile=task["profile"],
        randomization=Randomization(**task["randomization"]),
    )
    cfg, profile, rnd = apply_point(base, task["point"])
    res = run_trials(
        {
            "config": cfg,
            "profile": profile,
            "controller": "adrc",
            "randomization": rnd,
            "seed": task["seed"],
            "first": task["first"],
            "trials": task["trials"],
        }
    )
    cols: dict[str, np.ndarray] = {}
    for k in PER_AXIS:
        for i, a in enumerate(AXES):
            cols[f"{k}_{a}"] = np.ascontiguousarray(res[k][:, i])
    for k in SCALARS:
        cols[k] = np.asarray(res[k])
    return cols


def _rows(
    design: Design, point: Mapping[str, Any], point_index: int, first: int, cols: dict
) -> dict[str, Any]:
    """The rows of a chunk: point, the point's parameters, trial, seed, metrics, failed."""
    n = len(cols[METRIC_COLUMNS[0]])
    rows: dict[str, Any] = {"point": np.full(n, point_index, dtype=np.int64)}
    for name in design.varied:
        rows[name] = [point[name]] * n
    rows["trial"] = np.arange(first, first + n, dtype=np.int64)
    rows["seed"] = np.full(n, design.seed, dtype=np.int64)
    failed = np.zeros(n, dtype=bool)
    for c in METRIC_COLUMNS:
        rows[c] = cols[c]
        failed |= ~np.isfinite(cols[c])
    for metric, limit in design.failure.items():
        for a in AXES:
            failed |= np.abs(cols[f"{metric}_{a}"]) > limit
    rows["failed"] = failed
    return rows


# -------------------------------------------------------------------------------------------
# Parquet
# -------------------------------------------------------------------------------------------


def _pyarrow() -> Any:
    try:
        import pyarrow  # type: ignore[import-untyped]
        import pyarrow.parquet  # type: ignore[import-untyped]
    except ImportError:  # pragma: no cover - depends on the environment
        raise InvalidParameterError(
            "out: writing Parquet needs pyarrow (pip install 'mecanum-adrc[dask]')"
        ) from None
    return pyarrow


def _table(pa: Any, design: Design, rows: dict) -> Any:
    arrays, names = [], []
    for name, values in rows.items():
        if name in FIELDS:
            kind = FIELDS[name]
            typ = pa.bool_() if kind == "flag" else pa.string() if "," in kind else pa.float64()
            arrays.append(pa.array(values, type=typ))
        else:
            arrays.append(pa.array(values))
        names.append(name)
    return pa.table(arrays, names=names)


def _metadata(design: Design) -> dict[bytes, bytes]:
    return {
        b"mecanum_adrc.schema": _SCHEMA.encode(),
        b"mecanum_adrc.version": _core.__version__.encode(),
        b"mecanum_adrc.design": json.dumps(design.to_dict()).encode(),
        b"mecanum_adrc.fingerprint": design.fingerprint().encode(),
    }


def _atomic_write(pa: Any, table: Any, path: Path) -> None:
    tmp = path.with_name(path.name + ".tmp")
    pa.parquet.write_table(table, tmp)
    os.replace(tmp, path)


class _Parts:
    """The part files of a resumable run: ``<out>.parts/`` with ``manifest.json``."""

    def __init__(self, out: Path, design: Design, n_chunks: int) -> None:
        self.dir = out.with_name(out.name + ".parts")
        self.fingerprint = design.fingerprint()
        manifest = self.dir / "manifest.json"
        if manifest.exists():
            old = json.loads(manifest.read_text())
            if old.get("fingerprint") != self.fingerprint:
                raise InvalidParameterError(
                    f"out: {self.dir} holds the parts of another design; remove it or choose "
                    "another --out"
                )
        else:
            self.dir.mkdir(parents=True, exist_ok=True)
            doc = {
                "schema": _SCHEMA,
                "fingerprint": self.fingerprint,
                "version": _core.__version__,
                "chunks": n_chunks,
                "design": design.to_dict(),
            }
            tmp = manifest.with_name("manifest.json.tmp")
            tmp.write_text(json.dumps(doc, indent=1))
            os.replace(tmp, manifest)

    def path(self, cid: int) -> Path:
        return self.dir / f"chunk-{cid:06d}.parquet"

    def done(self, cid: int) -> bool:
        return self.path(cid).exists()


# -------------------------------------------------------------------------------------------
# Result and summary
# -------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SweepResult:
    """The rows of a sweep (one per trial) and the per-point summary.

    Attributes
    ----------
    design : Design
    columns : dict of str to ndarray
        ``point``, the varied fields, ``trial``, ``seed``, :data:`METRIC_COLUMNS` (units as in
        :data:`mecanum_adrc.montecarlo.UNITS`), ``failed``; ordered by point then trial.
    path : Path or None
        The Parquet file written, if any.
    skipped : int
        Chunks found already written (a resumed run).
    """

    design: Design
    columns: dict[str, np.ndarray] = field(repr=False)
    path: Path | None = None
    skipped: int = 0

    def summary(self) -> list[dict[str, Any]]:
        """Per design point: its parameters, trials, failures, and per metric column the mean,
        p5, p50 and p95 over the trials whose value is finite (NaN if none)."""
        pts = self.design.points()
        point = self.columns["point"]
        out = []
        for p, params in enumerate(pts):
            sel = point == p
            entry: dict[str, Any] = {
                "point": p,
                "params": dict(params),
                "trials": int(sel.sum()),
                "failures": int(self.columns["failed"][sel].sum()),
                "metrics": {},
            }
            for c in METRIC_COLUMNS:
                v = self.columns[c][sel]
                v = v[np.isfinite(v)]
                if v.size:
                    q = np.percentile(v, [5, 50, 95])
                    st = {"mean": float(v.mean()), "p5": q[0], "p50": q[1], "p95": q[2]}
                    st = {k: float(x) for k, x in st.items()}
                else:
                    st = dict.fromkeys(("mean", "p5", "p50", "p95"), math.nan)
                entry["metrics"][c] = st
            out.append(entry)
        return out

    def summary_json(self) -> str:
        """:meth:`summary` with the design, as a JSON document (non-finite values as null)."""
        doc = {
            "schema": _SCHEMA,
            "version": _core.__version__,
            "design": self.design.to_dict(),
            "points": self.summary(),
        }
        return strict_dumps(doc)

    def format_summary(self, columns: tuple[str, ...] = ("rmse_x", "overshoot_pct_x")) -> str:
        """A text table: one line per point, its parameters, failures, and ``mean [p5, p50,
        p95]`` of ``columns``."""
        head = ["point", *self.design.varied, "trials", "failed"] + list(columns)
        lines = [head]
        for e in self.summary():
            cells = [str(e["point"])] + [_cell(e["params"][n]) for n in self.design.varied]
            cells += [str(e["trials"]), str(e["failures"])]
            for c in columns:
                s = e["metrics"][c]
                cells.append(
                    f"{_cell(s['mean'])} [{_cell(s['p5'])}, {_cell(s['p50'])}, {_cell(s['p95'])}]"
                )
            lines.append(cells)
        widths = [max(len(r[i]) for r in lines) for i in range(len(head))]
        text = ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in lines]
        text.insert(1, "-" * len(text[0]))
        return "\n".join(text)


def _cell(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}" if math.isfinite(v) else "-"
    return str(v)


def read_results(path: str | os.PathLike[str]) -> tuple[Any, dict[str, Any]]:
    """A sweep's Parquet file: the pyarrow table and its metadata (``version``, ``design``)."""
    pa = _pyarrow()
    table = pa.parquet.read_table(path)
    meta = table.schema.metadata or {}
    info = {
        "version": meta.get(b"mecanum_adrc.version", b"").decode(),
        "design": json.loads(meta.get(b"mecanum_adrc.design", b"null")),
    }
    return table, info


# -------------------------------------------------------------------------------------------
# Backends
# -------------------------------------------------------------------------------------------


def _run_local(
    tasks: dict[int, dict[str, Any]], finished: Callable[[int, Any], None], threads: int
) -> None:
    """Run the chunks on a pool of ``threads`` threads (each chunk one Rust thread), or of
    ``threads`` worker processes when a chunk's plant is written in Python (its trials hold the
    GIL; as :func:`mecanum_adrc.montecarlo.monte_carlo` runs them); one process: in this one."""
    python = any(t["config"]["experiment"]["plant"] in PYTHON_PLANTS for t in tasks.values())
    if python and threads == 1:
        for cid, task in tasks.items():
            finished(cid, run_chunk(task))
        return
    pool: concurrent.futures.Executor
    if python:
        pool = concurrent.futures.ProcessPoolExecutor(max_workers=threads)
    else:
        pool = concurrent.futures.ThreadPoolExecutor(max_workers=threads)
    try:
        futs = {pool.submit(run_chunk, task): cid for cid, task in tasks.items()}
        for f in concurrent.futures.as_completed(futs):
            finished(futs[f], f.result())
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def evaluate_points(
    design: Design,
    points: list[Mapping[str, Any]],
    *,
    backend: str = "local",
    workers: int | None = None,
    client: Any = None,
) -> list[dict[str, np.ndarray]]:
    """The metric columns (:data:`METRIC_COLUMNS`, one entry per trial) of ``design.trials``
    trials at each of ``points`` (field to value, as :meth:`Design.points` gives them), on the
    backends of :func:`sweep`, in memory; the caller checks the points (``point_objects``).
    Trial ``i`` of every point is seeded from ``(design.seed, i)``, so the result depends on the
    points alone (used by :mod:`mecanum_adrc.tuning` to evaluate a generation of candidates).
    A plant written in Python (MuJoCo) runs its chunks in ``workers`` processes locally (default
    one per core)."""
    _validate.option(backend, "backend", ("local", "dask"))
    if not points:
        return []
    chunks = [
        (p, first, min(design.chunk, design.trials - first))
        for p in range(len(points))
        for first in range(0, design.trials, design.chunk)
    ]
    tasks = {cid: _task(design, points[p], first, n) for cid, (p, first, n) in enumerate(chunks)}
    parts: dict[int, dict[str, np.ndarray]] = {}

    def finished(cid: int, cols: dict[str, np.ndarray]) -> None:
        parts[cid] = cols

    dclient, owned = client_for(client, None, workers) if backend == "dask" else (None, ())
    try:
        if dclient is None:
            _run_local(tasks, finished, workers or os.cpu_count() or 1)
        else:
            run_tasks(dclient, run_chunk, tasks, finished, 0, f"tune-{uuid.uuid4().hex[:12]}")
    finally:
        for obj in owned:
            obj.close()
    out = []
    for p in range(len(points)):
        mine = [parts[cid] for cid, c in enumerate(chunks) if c[0] == p]
        out.append({k: np.concatenate([m[k] for m in mine]) for k in METRIC_COLUMNS})
    return out


def sweep(
    design: Design,
    *,
    out: str | os.PathLike[str] | None = None,
    backend: str = "local",
    workers: int | None = None,
    client: Any = None,
    scheduler: str | None = None,
    retries: int = 3,
    progress: Callable[[int, int], None] | bool | None = None,
    keep_parts: bool = False,
) -> SweepResult:
    """Run every trial of ``design``; rows to ``out`` (Parquet) if given.

    Parameters
    ----------
    design : Design
        What to run (checked again here, before any trial runs).
    out : path, optional
        Parquet file of the rows; the run is resumable through ``<out>.parts/``.
    backend : {"local", "dask"}
        In-process threads, or ``dask.distributed``.
    workers : int, optional
        Local: threads (default one per core). Dask: worker processes of a ``LocalCluster``
        started for this call (when neither ``client`` nor ``scheduler`` is given; default 2).
    client : distributed.Client, optional
        An existing Dask client (dask backend).
    scheduler : str, optional
        Address of a running Dask scheduler (dask backend), e.g. ``"tcp://10.0.0.1:8786"``.
    retries : int
        Dask: times a chunk is retried after a worker failure (default 3).
    progress : callable or bool, optional
        ``progress(done, total)`` after each chunk (total: chunks); True for a bar on standard
        error; default: the bar only when standard error is a terminal.
    keep_parts : bool
        Keep ``<out>.parts/`` after the final file is written.

    Returns
    -------
    SweepResult

    Raises
    ------
    InvalidParameterError
        A bad backend, worker count, scheduler (unreachable), or a part directory of another
        design; one line, naming the argument.
    """
    _validate.instance(design, "design", Design, "a Design")
    design.validate()
    _validate.option(backend, "backend", ("local", "dask"))
    if workers is not None:
        workers = _validate.count(workers, "workers", 1)
    retries = _validate.count(retries, "retries")
    if backend == "local" and (client is not None or scheduler is not None):
        raise InvalidParameterError("client/scheduler: only with backend='dask'")
    if progress is None:
        progress = sys.stderr.isatty()
    if progress is True:
        progress = progress_bar("sweep")
    elif progress is False:
        progress = None
    else:
        _validate.function(progress, "progress", "callable as progress(done, total)")
    chunks = _chunks(design)
    points = design.points()
    pa = _pyarrow() if out is not None else None
    # connect first: a bad scheduler fails before anything is written or run
    dclient, owned = client_for(client, scheduler, workers) if backend == "dask" else (None, ())
    try:
        parts = _Parts(Path(out), design, len(chunks)) if out is not None else None
        results: dict[int, dict[str, Any]] = {}
        todo = [cid for cid in range(len(chunks)) if parts is None or not parts.done(cid)]
        skipped = len(chunks) - len(todo)
        done = skipped

        def finished(cid: int, cols: dict[str, np.ndarray]) -> None:
            nonlocal done
            p, first, _ = chunks[cid]
            rows = _rows(design, points[p], p, first, cols)
            if parts is not None:
                _atomic_write(pa, _table(pa, design, rows), parts.path(cid))
            else:
                results[cid] = rows
            done += 1
            if progress is not None:
                progress(done, len(chunks))

        tasks = {cid: _task(design, points[chunks[cid][0]], *chunks[cid][1:]) for cid in todo}
        if dclient is None:
            _run_local(tasks, finished, workers or os.cpu_count() or 1)
        else:
            # a key of this call's own: never the stored result of an earlier call's task
            key = f"sweep-{design.fingerprint()[:12]}-{uuid.uuid4().hex[:8]}"
            run_tasks(dclient, run_chunk, tasks, finished, retries, key)
    finally:
        for obj in owned:
            obj.close()
    if parts is not None:
        assert pa is not None
        tables = [pa.parquet.read_table(parts.path(cid)) for cid in range(len(chunks))]
        table = pa.concat_tables(tables)
        table = table.replace_schema_metadata(_metadata(design))
        path = Path(out)  # type: ignore[arg-type]
        _atomic_write(pa, table, path)
        if not keep_parts:
            shutil.rmtree(parts.dir)
        columns = {name: table.column(name).to_numpy() for name in table.column_names}
    else:
        path = None
        merged = [results[cid] for cid in range(len(chunks))]
        columns = {k: np.concatenate([np.asarray(r[k]) for r in merged]) for k in merged[0]}
    return SweepResult(design, columns, path, skipped)
