"""Output files: atomic writes and strict JSON.

Every file the package writes (the ``--json`` documents of ``compare`` and ``montecarlo``, the
figures, ``config --dump PATH``) is first written to a temporary file in the destination's
folder, flushed to disk, then moved over the destination with :func:`os.replace` (atomic on
POSIX and Windows within one file system). A failure at any point (an object that cannot be
serialized, a full disk, a read-only folder, Ctrl-C) leaves an earlier file at the path intact
and removes the temporary file.

JSON is strict (RFC 8259): a non-finite number (NaN, +-inf) is written as ``null``;
``json.dumps(..., allow_nan=False)`` guarantees that no bare ``NaN`` or ``Infinity`` is emitted.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

__all__ = ["atomic_write", "atomic_write_text", "finite_or_null", "strict_dumps"]


def finite_or_null(value: Any) -> Any:
    """The same nested data (mappings, lists, tuples) with every non-finite number replaced by
    ``None``; NumPy scalars and arrays become plain Python numbers and lists."""
    if isinstance(value, Mapping):
        return {k: finite_or_null(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return finite_or_null(value.tolist())
    if isinstance(value, (list, tuple)):
        return [finite_or_null(v) for v in value]
    if isinstance(value, (np.floating, np.integer)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def strict_dumps(value: Any, *, indent: int | None = 2) -> str:
    """``value`` as strict JSON: non-finite numbers are ``null`` (:func:`finite_or_null`), and
    ``allow_nan=False`` refuses anything that would still be non-standard.

    Raises
    ------
    TypeError
        An object that JSON cannot represent.
    """
    return json.dumps(finite_or_null(value), indent=indent, allow_nan=False)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write(path: str | os.PathLike[str], write: Callable[[IO[bytes]], None]) -> Path:
    """Write a file through ``write(f)`` (``f`` a binary file object) atomically.

    Parameters
    ----------
    path : str or os.PathLike
        Destination; its folder is created if needed.
    write : callable
        Called with the open temporary file; whatever it raises propagates, with the temporary
        file removed and an earlier file at ``path`` left as it was.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    dest = Path(path)
    dest.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            os.chmod(tmp, 0o666 & ~_umask())  # the mode open() would give a new file
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, dest)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return dest


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """:func:`atomic_write` of ``text`` encoded as UTF-8."""
    data = text.encode("utf-8")

    def write(f: IO[bytes]) -> None:
        f.write(data)

    return atomic_write(path, write)
