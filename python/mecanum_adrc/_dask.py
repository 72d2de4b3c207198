"""The Dask backend shared by :mod:`mecanum_adrc.sweep`, :mod:`mecanum_adrc.montecarlo` and
:mod:`mecanum_adrc.tuning`: a client from what the caller gave (an existing ``Client``, a
scheduler address, or a worker count for a ``LocalCluster`` started here), and tasks run with
retries, handled as they finish; and the command line's flags that ask for it.

``dask.distributed`` is the optional extra ``mecanum-adrc[dask]``; it is imported only when a
Dask backend is asked for.
"""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Callable, Iterator, Mapping
from typing import Any

from . import _validate
from .exceptions import InvalidParameterError

__all__ = ["backend_arguments", "client_for", "dask_requested", "run_tasks", "session"]

#: What to install when dask.distributed is missing.
DASK_EXTRA = "pip install 'mecanum-adrc[dask]'"


def _distributed(what: str) -> Any:
    try:
        import distributed
    except ImportError:
        raise InvalidParameterError(f"{what} needs dask.distributed ({DASK_EXTRA})") from None
    return distributed


def client_for(
    client: Any, scheduler: str | None, workers: int | None, what: str = "backend: 'dask'"
) -> tuple[Any, tuple[Any, ...]]:
    """(client, the objects this call created and the caller must close, client first).

    ``client``: used as it is; ``scheduler``: an address connected to (an error after 3 s,
    naming ``scheduler``); else a ``LocalCluster`` of ``workers`` (default 2) single-threaded
    worker processes.
    """
    distributed = _distributed(what)
    if client is not None:
        return _validate.instance(client, "client", distributed.Client, "a distributed.Client"), ()
    if scheduler is not None:
        _validate.instance(scheduler, "scheduler", str, "an address (tcp://host:port)")
        try:
            new = distributed.Client(scheduler, timeout=3)
            return new, (new,)
        except (OSError, TimeoutError, ValueError) as exc:
            msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise InvalidParameterError(
                f"scheduler: cannot connect to {scheduler!r}: {msg}"
            ) from None
    n = _validate.count(workers if workers is not None else 2, "workers", 1)
    cluster = distributed.LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None
    )
    new = distributed.Client(cluster)
    return new, (new, cluster)


@contextlib.contextmanager
def session(
    client: Any, scheduler: str | None, workers: int | None, what: str = "backend: 'dask'"
) -> Iterator[Any]:
    """:func:`client_for` as a context: yields the client, closes what it created on exit."""
    new, owned = client_for(client, scheduler, workers, what)
    try:
        yield new
    finally:
        for obj in owned:
            obj.close()


def run_tasks(
    client: Any,
    func: Callable[[Mapping[str, Any]], Any],
    tasks: Mapping[int, Mapping[str, Any]],
    finished: Callable[[int, Any], None],
    retries: int,
    key: str,
) -> None:
    """Run ``func(task)`` for every task as a Dask task (``retries`` each, key
    ``<key>-<id>``), calling ``finished(id, result)`` as each result arrives; on any error or
    interrupt the remaining tasks are cancelled."""
    import distributed

    futs = {
        client.submit(func, task, key=f"{key}-{cid}", retries=retries, pure=False): cid
        for cid, task in tasks.items()
    }
    try:
        for f in distributed.as_completed(futs):
            finished(futs[f], f.result())
    except BaseException:
        client.cancel(list(futs))
        raise


def backend_arguments(p: argparse.ArgumentParser) -> None:
    """``--scheduler`` and ``--workers``: the Dask backends of the command line (``sweep``,
    ``montecarlo``, ``tune``)."""
    p.add_argument("--scheduler", metavar="ADDRESS", help="address of a running Dask scheduler")
    p.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="run on a Dask LocalCluster of N single-threaded worker processes",
    )


def dask_requested(args: argparse.Namespace) -> bool:
    """Whether ``--scheduler`` or ``--workers`` asks for Dask; both, or either with
    ``--threads``, is an error naming the flag."""
    if args.scheduler is not None and args.workers is not None:
        raise InvalidParameterError("--workers: a local cluster, not with --scheduler")
    dask = args.workers is not None or args.scheduler is not None
    if dask and args.threads is not None:
        raise InvalidParameterError("--threads: local threads, not with --workers/--scheduler")
    return dask
