"""Descriptions of the parameters the metrics share, written once for their docstrings."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import TypeVar

F = TypeVar("F", bound=Callable[..., object])

#: A field ``{name}`` of a metric's docstring stands for the entry ``name`` (numpydoc).
PARAMETERS: dict[str, str] = {
    "t": "t : array_like, shape (N,)\n        Sample times in s, strictly increasing.",
    "t4": "t : array_like, shape (N,)\n        Sample times in s, strictly increasing, N >= 4.",
    "y": "y : array_like, shape (N,) or (N, m)\n        Actual response (m or rad).",
    "ref": "ref : array_like, same shape as ``y``\n        Reference (m or rad).",
    "e": "e : array_like, shape (N,) or (N, m)\n        Error ``y - ref`` (m or rad).",
    "q": "q : array_like, shape (N,) or (N, m)\n        Position (m or rad).",
    "tau": "tau : array_like, shape (N,) or (N, m)\n        Generalized force (N, N, N m).",
    "start_goal": (
        "start, goal : float or array_like, shape (m,)\n"
        "        Initial and final set point per axis (m or rad)."
    ),
    "atol": (
        "atol : float, optional\n        Held-axis threshold (m or rad), see :func:`overshoot`."
    ),
    "result": "float or ndarray, shape (m,)",  # the Returns entry of a per-axis metric
}


def documented(func: F) -> F:
    """``func`` with the fields ``{name}`` of its docstring filled from :data:`PARAMETERS` (other
    braces, such as ``t_{k+1}``, are left alone)."""
    doc = func.__doc__ or ""
    func.__doc__ = re.sub(r"\{(\w+)\}", lambda m: PARAMETERS.get(m[1], m[0]), doc)
    return func
