"""Piecewise-cubic engine of the trapezoidal and jerk-limited scalings (and trajectories).

A motion is a table of segments, each a cubic in Taylor form about its own anchor time
(:class:`Pieces`); evaluation looks up each sample's segment and applies the Horner form in
place, vectorized over the samples (and over batched tables).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np


class Pieces(NamedTuple):
    """A piecewise cubic in Taylor form about one anchor time per segment.

    Segment ``k`` covers ``breaks[k-1] <= t < breaks[k]`` (right-continuous; the last one also
    takes ``t = T``). On it, with ``tau = t - anchor[k]``,
    ``x = c0 + c1 tau + c2 tau^2/2 + c3 tau^3/6``. A segment of the first half is anchored at its
    start, one of the second half at its *end*: the end state of the motion (``x = D``, rest) is
    then exact, and the state near the end is computed without cancellation. All tables have a
    last axis of length n (n - 1 for ``breaks``) and broadcast over leading axes.
    """

    breaks: np.ndarray
    anchor: np.ndarray
    c0: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    c3: np.ndarray


def taylor_into(t: np.ndarray, coef: tuple[np.ndarray, ...], top: Any, out: np.ndarray) -> None:
    """Evaluate the cubic Taylor form with per-sample coefficients, in place, into ``out``.

    ``coef = (anchor, c0, c1, c2, c3)``, one entry per sample (shaped like ``out[0]``), or
    ``(anchor, c0, c1, c2)`` if ``c3`` is zero everywhere (a piecewise quadratic). With
    ``tau = t - anchor``, ``out[0..3]`` receive ``x = c0 + c1 tau + c2 tau^2/2 + c3 tau^3/6``
    clipped to ``[0, top]`` and its three derivatives, in Horner form:
    ``x3 = c3``, ``x2 = c2 + tau c3``, ``x1 = c1 + tau (c2 + tau c3/2)``,
    ``x0 = c0 + tau (c1 + tau (c2/2 + tau c3/6))``. The coefficient arrays are overwritten.
    """
    anchor, c0, c1, c2 = coef[:4]
    tau = np.subtract(t, anchor, out=anchor)
    if len(coef) == 4:  # c3 = 0
        out[3] = 0.0
        out[2] = c2
        np.multiply(tau, c2, out=out[1])
        np.add(out[1], c1, out=out[1])  # x1 = c1 + tau c2
        w = np.multiply(c2, 0.5, out=c2)  # c2/2
    else:
        c3 = coef[4]
        w = np.multiply(tau, c3)
        np.add(c2, w, out=out[2])  # x2 = c2 + tau c3
        np.multiply(w, 0.5, out=w)
        np.add(w, c2, out=w)
        np.multiply(w, tau, out=w)
        np.add(w, c1, out=out[1])  # x1 = c1 + tau (c2 + tau c3/2)
        np.divide(c3, 6.0, out=w)
        np.multiply(w, tau, out=w)
        np.multiply(c2, 0.5, out=c2)
        np.add(w, c2, out=w)  # c2/2 + tau c3/6
        out[3] = c3
    np.multiply(w, tau, out=w)
    np.add(w, c1, out=w)
    np.multiply(w, tau, out=w)
    np.add(w, c0, out=w)  # x0 = c0 + tau (c1 + tau w)
    np.minimum(w, top, out=w)
    np.maximum(w, 0.0, out=out[0])


def pieces_coef(t: np.ndarray, pc: Pieces, ordered: bool) -> tuple[np.ndarray, ...]:
    """Per-sample ``(anchor, c0, c1, c2, c3)`` of 1-D tables: each sample's segment entries
    (``c3`` left out if it is zero everywhere; see :func:`taylor_into`).

    Segment ``k`` of a sample is the number of breakpoints ``<= t``. For ``ordered`` (1-D,
    non-decreasing) times the samples of a segment form a run, segment ``k`` starting at the
    first sample ``>= breaks[k-1]``: the entries are repeated by run length. Otherwise they are
    gathered by the segment index. Either way one pass per table.
    """
    tables = pc[1:] if pc.c3.any() else pc[1:5]  # without c3 if it is zero (quadratic)
    if ordered:
        starts = [0, *np.searchsorted(t, pc.breaks, side="left").tolist(), t.size]
        runs = [b - a for a, b in zip(starts[:-1], starts[1:], strict=True)]
        return tuple(np.repeat(c, runs) for c in tables)
    k = np.searchsorted(pc.breaks, t.ravel(), side="right")
    return tuple(np.take(c, k).reshape(t.shape) for c in tables)


def pieces_into(t: np.ndarray, pc: Pieces, out: np.ndarray, ordered: bool) -> None:
    """A scaling (value clipped to ``[0, 1]``) from 1-D tables, into ``out`` (4, ...)."""
    taylor_into(t, pieces_coef(t, pc, ordered), 1.0, out)


def pieces_eval(t: np.ndarray, pc: Pieces, top: Any) -> tuple[Any, Any, Any, Any]:
    """Value and three derivatives at ``t`` (inside ``[0, T]``); the value is clipped to
    ``[0, top]``. Vectorized over samples and over batched tables (leading axes of the tables
    broadcast against ``t``)."""
    if pc.breaks.ndim == 1:  # flat, so that the rows are arrays also for a scalar t
        flat = t.reshape(-1)
        out = np.empty((4, flat.size))
        taylor_into(flat, pieces_coef(flat, pc, False), top, out)
        out = out.reshape((4,) + t.shape)
    else:  # batched tables: gather along the last axis, broadcasting the leading ones
        shape = np.broadcast_shapes(t.shape, pc.breaks.shape[:-1])
        k = np.zeros(shape, dtype=np.intp)
        for i in range(pc.breaks.shape[-1]):
            k += t >= pc.breaks[..., i]
        lead = (1,) * (k.ndim - (pc.anchor.ndim - 1))
        kk = k[..., None]
        coef = tuple(
            np.take_along_axis(c.reshape(lead + c.shape), kk, axis=-1)[..., 0] for c in pc[1:]
        )
        out = np.empty((4,) + shape)
        taylor_into(t, coef, top, out)
    return out[0, ...], out[1, ...], out[2, ...], out[3, ...]
