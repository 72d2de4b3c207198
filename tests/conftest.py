"""Shared pytest configuration: Hypothesis profiles, and a real Dask cluster.

Two profiles, chosen by the environment variable ``MECANUM_ADRC_HYPOTHESIS_PROFILE``:

- ``fast`` (default): few examples, derandomized, so that local runs and CI are quick and
  reproducible;
- ``slow``: many random examples, for a thorough (nightly or manual) run.

Tests that are expensive per example scale their own ``max_examples`` from
``hypothesis.settings.default.max_examples``.
"""

from __future__ import annotations

import os

import pytest
from hypothesis import settings

settings.register_profile("fast", max_examples=25, deadline=None, derandomize=True, print_blob=True)
settings.register_profile("slow", max_examples=500, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("MECANUM_ADRC_HYPOTHESIS_PROFILE", "fast"))


@pytest.fixture(scope="module")
def client():
    """A client of a real ``dask.distributed.LocalCluster`` of 2 single-threaded worker
    processes (one per test module that uses it); skipped without the dask extra."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()
