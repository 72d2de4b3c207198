"""Run logs: a :class:`~mecanum_adrc.SimulationResult` as Parquet, CSV or MCAP (Foxglove).

Every signal of the result becomes columns named ``<signal>_<axis>``: ``_x``, ``_y``, ``_theta``
for the (N, 3) signals (pose, velocity, the reference, tau, gamma and its estimate gamma_hat,
the observer's estimates, measured, applied), ``_front_left`` ... ``_rear_right`` for the (N, 4)
wheel signals, ``_0``, ``_1``, ... for any other width; (N,) signals (``time``, a status word)
keep their name. Units are those of :class:`~mecanum_adrc.SimulationResult`; signals a plant
does not have (None) are left out.

* Parquet (``pyarrow``, extra ``mecanum-adrc[logs]``): one column per signal axis, float64 (or
  the signal's integer dtype), the package version and the column units as file metadata.
* CSV: a header line, then one line per step, every float written with ``repr`` (exact).
* MCAP (``mcap``, extra ``mecanum-adrc[logs]``): one channel per signal (topic ``/<signal>``,
  JSON messages, a JSON schema of the axes), log and publish times ``round(time * 1e9)`` ns;
  each message also holds ``time`` (s). Non-finite values (a dropout's NaN) are written as null.
"""

from __future__ import annotations

import csv
import importlib
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from . import _core, _validate
from .exceptions import InvalidParameterError

__all__ = ["FORMATS", "columns", "format_of", "read_csv", "read_mcap", "require", "write"]

#: File formats by extension.
FORMATS: dict[str, str] = {".parquet": "parquet", ".csv": "csv", ".mcap": "mcap"}
#: The module each format imports (None: the standard library only).
_NEEDS: dict[str, str | None] = {"parquet": "pyarrow.parquet", "csv": None, "mcap": "mcap.writer"}

_WHEELS = ("front_left", "front_right", "rear_left", "rear_right")
_AXES = ("x", "y", "theta")


def _suffixes(width: int) -> tuple[str, ...]:
    if width == 3:
        return _AXES
    if width == 4:
        return _WHEELS
    return tuple(str(i) for i in range(width))


def _signals(result: Any) -> dict[str, np.ndarray]:
    to_dict = getattr(result, "to_dict", None)
    if not callable(to_dict):
        raise _validate.type_error("result", "a SimulationResult", type(result).__name__)
    out = {k: np.asarray(v) for k, v in to_dict().items() if v is not None}
    if "time" not in out:
        raise _validate.type_error("result", "a SimulationResult (with time)", "no time")
    return out


def columns(result: Any) -> dict[str, np.ndarray]:
    """The flat columns of ``result``: ``time`` first, then ``<signal>_<axis>`` (one-dimensional
    arrays of length N, views of the result's arrays)."""
    out: dict[str, np.ndarray] = {}
    for name, arr in _signals(result).items():
        if arr.ndim == 1:
            out[name] = arr
        else:
            for i, s in enumerate(_suffixes(arr.shape[1])):
                out[f"{name}_{s}"] = arr[:, i]
    return out


def format_of(path: str | os.PathLike[str], format: str | None = None, name: str = "path") -> str:
    """The log format of ``path``: ``format`` if given (checked), else by extension
    (:data:`FORMATS`); an :class:`InvalidParameterError` naming ``name`` otherwise."""
    _validate.instance(path, name, (str, os.PathLike), "a str or os.PathLike")
    if format is not None:
        return _validate.option(format, "format", tuple(FORMATS.values()))
    suffix = Path(path).suffix.lower()
    fmt = FORMATS.get(suffix)
    if fmt is None:
        raise InvalidParameterError(
            f"{name}: unknown log format {suffix!r}; known: {', '.join(FORMATS)}"
        )
    return fmt


def require(fmt: str, what: str = "path") -> None:
    """Raise :class:`InvalidParameterError` (one line naming ``what`` and the ``logs`` extra)
    unless the package format ``fmt`` needs (pyarrow for Parquet, mcap for MCAP) imports; for
    checking before a run instead of after it."""
    module = _NEEDS[_validate.option(fmt, "format", tuple(_NEEDS))]
    if module is None:
        return
    try:
        importlib.import_module(module)
    except ImportError:
        package = module.split(".")[0]
        raise InvalidParameterError(
            f"{what}: {fmt} logs need {package}, which is not installed: "
            "pip install 'mecanum-adrc[logs]'"
        ) from None


def write(result: Any, path: str | os.PathLike[str], *, format: str | None = None) -> Path:
    """Write the run log of ``result`` to ``path``; the format by extension (``.parquet``,
    ``.csv``, ``.mcap``) unless ``format`` is given.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InvalidParameterError
        An unknown extension or format, or the format's package (pyarrow, mcap) is missing.
    InvalidTypeError
        ``result`` is not a :class:`~mecanum_adrc.SimulationResult`.
    """
    fmt = format_of(path, format)
    require(fmt)
    p = Path(path)
    cols = columns(result)
    p.parent.mkdir(parents=True, exist_ok=True)
    if fmt == "parquet":
        _write_parquet(cols, p)
    elif fmt == "csv":
        _write_csv(cols, p)
    else:
        _write_mcap(_signals(result), p)
    return p


def _write_parquet(cols: dict[str, np.ndarray], path: Path) -> None:
    import pyarrow  # type: ignore[import-untyped]  # present: checked by require
    import pyarrow.parquet  # type: ignore[import-untyped]

    table = pyarrow.table({k: np.ascontiguousarray(v) for k, v in cols.items()})
    meta = {
        b"mecanum_adrc.version": _core.__version__.encode(),
        b"mecanum_adrc.schema": b"mecanum-adrc/log/1",
    }
    pyarrow.parquet.write_table(table.replace_schema_metadata(meta), path)


def _cell(x: Any) -> str:
    return repr(float(x)) if isinstance(x, float) else str(x)


def _write_csv(cols: dict[str, np.ndarray], path: Path) -> None:
    names = list(cols)
    lists = [cols[n].tolist() for n in names]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*lists, strict=True):
            w.writerow([_cell(x) for x in row])


def read_csv(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """The columns of a CSV run log (float64, or int64 for integer columns)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names, body = rows[0], rows[1:]
    out = {}
    for i, n in enumerate(names):
        cells = [r[i] for r in body]
        try:
            out[n] = np.array([int(c) for c in cells], dtype=np.int64)
        except ValueError:
            out[n] = np.array([float(c) for c in cells], dtype=np.float64)
    return out


def _json_value(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _write_mcap(signals: dict[str, np.ndarray], path: Path) -> None:
    from mcap.writer import Writer  # present: checked by require

    time = signals["time"].tolist()
    stamps = [int(round(t * 1e9)) for t in time]
    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="", library=f"mecanum-adrc {_core.__version__}")
        channels = []
        for name, arr in signals.items():
            if name == "time":
                continue
            keys = ("value",) if arr.ndim == 1 else _suffixes(arr.shape[1])
            number = "integer" if arr.dtype.kind in "iu" else "number"
            props: dict[str, Any] = {"time": {"type": "number", "description": "s"}}
            props |= {k: {"type": [number, "null"]} for k in keys}
            schema = {"title": name, "type": "object", "properties": props}
            sid = w.register_schema(
                name=name, encoding="jsonschema", data=json.dumps(schema).encode()
            )
            cid = w.register_channel(topic=f"/{name}", message_encoding="json", schema_id=sid)
            rows = arr.reshape(len(time), -1).tolist()
            channels.append((cid, keys, rows))
        for k, (t, ns) in enumerate(zip(time, stamps, strict=True)):
            for cid, keys, rows in channels:
                msg = {"time": t} | {
                    key: _json_value(v) for key, v in zip(keys, rows[k], strict=True)
                }
                w.add_message(
                    channel_id=cid,
                    log_time=ns,
                    publish_time=ns,
                    sequence=k,
                    data=json.dumps(msg).encode(),
                )
        w.finish()


def read_mcap(path: str | os.PathLike[str]) -> dict[str, dict[str, np.ndarray]]:
    """The channels of an MCAP run log: topic to ``{"log_time": ns, "time": s, <axis>: ...}``
    (float64 arrays, null read back as NaN; ``log_time`` int64)."""
    from mcap.reader import make_reader

    acc: dict[str, dict[str, list[Any]]] = {}
    with open(path, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(log_time_order=False):
            d = acc.setdefault(channel.topic, {"log_time": []})
            d["log_time"].append(message.log_time)
            for key, v in json.loads(message.data).items():
                d.setdefault(key, []).append(math.nan if v is None else v)
    return {
        topic: {k: np.asarray(v, dtype=np.int64 if k == "log_time" else None) for k, v in d.items()}
        for topic, d in acc.items()
    }
