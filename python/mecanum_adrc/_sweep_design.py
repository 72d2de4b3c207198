"""Sweep designs: which configuration fields vary, their values, and the trials they expand into.

A *design* is a base configuration (a :class:`~mecanum_adrc.config.Config`, a profile and a
:class:`~mecanum_adrc.montecarlo.Randomization`) and a set of *fields* that vary: a full grid
(every combination of the listed values) or a seeded random sample. Each design point runs
``trials`` Monte-Carlo trials; trial ``i`` of every point is seeded from ``(seed, i)`` (common
random numbers: the points of a grid meet the same draws wherever their plants agree).

Fields (a scalar value each; per-axis gains and randomization widths take a suffix ``_x``,
``_y`` or ``_theta`` to set one axis, none to set all three):

==================================================  ==========================================
``gains.c1``, ``c2``, ``c3``, ``cutoff``, ``k1``,   the gains (1/s, 1/s^2, m/s^2, rad/s, 1/s^2,
``k2``                                              1/s), each > 0
``gains.wn``, ``gains.zeta``                        K1 = wn^2, K2 = 2 zeta wn (rad/s, -); the
                                                    other of the pair keeps the base's value
``controller.observer``, ``controller.rejection``,  "implicit"/"explicit", true/false, the
``controller.dt``                                   period (s)
``experiment.profile``                              one of ``PROFILE_ORDER``
``experiment.plant``, ``experiment.sensors``        ``PLANTS``, ``SENSORS``
``experiment.duration``, ``experiment.settle``      s (> 0, >= 0)
``sensors.tracker_noise``, ``imu_noise``,           m, rad (>= 0); rad; the sensor set's
``imu_bias``, ``encoder_counts``, ``speed_window``,  counts, periods, periods (integers)
``delay``                                           (``[sensors]``, docs/plant.md section 4)
``randomization.mass``, ``inertia``, ``friction``,  relative half-widths in [0, 1)
``motor``
``randomization.disturbance``, ``noise``            N, N, N m; m, m, rad (>= 0)
==================================================  ==========================================
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core, _validate
from .config import (
    PLANTS,
    PROFILE_ORDER,
    SENSORS,
    Config,
    _finite_or_null,
    default_config,
    from_dict,
)
from .exceptions import InvalidParameterError, MecanumAdrcError
from .montecarlo import Randomization

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = ["FIELDS", "Design", "load_design"]

_AXES = ("x", "y", "theta")
_GAINS = ("c1", "c2", "c3", "cutoff", "k1", "k2")
_WIDTHS = ("mass", "inertia", "friction", "motor")


def _fields() -> dict[str, str]:
    """Every field name and its kind: "positive", "non_negative", "width", "flag" or the
    comma-joined choices."""
    out: dict[str, str] = {}
    for g in (*_GAINS, "wn", "zeta"):
        out[f"gains.{g}"] = "positive"
        out.update({f"gains.{g}_{a}": "positive" for a in _AXES})
    out["controller.observer"] = "implicit,explicit"
    out["controller.rejection"] = "flag"
    out["controller.dt"] = "positive"
    out["experiment.profile"] = ",".join(PROFILE_ORDER)
    out["experiment.plant"] = ",".join(PLANTS)
    out["experiment.sensors"] = ",".join(SENSORS)
    out["experiment.duration"] = "positive"
    out["experiment.settle"] = "non_negative"
    out.update({f"sensors.{k}": "non_negative" for k in ("tracker_noise", "imu_noise")})
    out["sensors.imu_bias"] = "real"
    out.update({f"sensors.{k}": "count" for k in ("encoder_counts", "speed_window", "delay")})
    out.update({f"randomization.{w}": "width" for w in _WIDTHS})
    for v in ("disturbance", "noise"):
        out[f"randomization.{v}"] = "non_negative"
        out.update({f"randomization.{v}_{a}": "non_negative" for a in _AXES})
    return out


#: The fields a design may vary, with their kinds.
FIELDS: dict[str, str] = _fields()


def _check_value(name: str, value: Any) -> Any:
    """``value`` of field ``name`` (already known), checked: a one-line error naming it."""
    kind = FIELDS[name]
    if kind == "flag":
        return _validate.flag(value, name)
    if kind == "positive":
        return _validate.positive(value, name)
    if kind == "non_negative":
        return _validate.non_negative(value, name)
    if kind == "real":
        return _validate.finite(value, name)
    if kind == "count":
        return _validate.count(value, name)
    if kind == "width":
        x = _validate.finite(value, name)
        if not 0.0 <= x < 1.0:
            raise _validate.value_error(name, "in [0, 1)", repr(x))
        return x
    return _validate.option(value, name, kind.split(","))


def _known(name: Any, where: str) -> str:
    if not isinstance(name, str) or name not in FIELDS:
        groups = sorted({f.split(".")[0] for f in FIELDS})
        raise InvalidParameterError(
            f"{where}: unknown field {name!r}; known: {', '.join(g + '.*' for g in groups)} "
            "(see mecanum_adrc.sweep.FIELDS)"
        )
    return name


@dataclass(frozen=True)
class Design:
    """A sweep: the base run and what varies.

    Parameters
    ----------
    config : Config, optional
        Base robot, gains, controller and move (default: the embedded configuration).
    profile : str
        Base profile (default "cubic"), a field ``experiment.profile`` overrides it.
    randomization : Randomization, optional
        Base Monte-Carlo widths (default :class:`Randomization()`).
    grid : mapping of str to sequence, optional
        Field name to its values; every combination is a design point (field order as given).
    random : mapping of str to spec, optional
        Field name to ``{"low": a, "high": b}`` (uniform; ``"log": true`` for log-uniform) or a
        sequence of choices; ``samples`` points are drawn from a generator seeded by ``seed``.
        Exclusive with ``grid``.
    samples : int
        Number of random points (``random`` only).
    trials : int
        Monte-Carlo trials per design point (>= 1).
    seed : int
        Seed of the trials (trial ``i`` of every point from ``(seed, i)``) and of the sample.
    chunk : int
        Trials per task (one Rust call, one Parquet part file); a chunk never spans two points.
    failure : mapping of str to float
        Thresholds: a trial fails if any axis of the metric exceeds its threshold (in the
        metric's unit, e.g. ``{"final_error": 0.01}``), or if any metric is not finite.
    """

    config: Config = field(default_factory=default_config)
    profile: str = "cubic"
    randomization: Randomization = field(default_factory=Randomization)
    grid: Mapping[str, Sequence[Any]] | None = None
    random: Mapping[str, Any] | None = None
    samples: int = 0
    trials: int = 100
    seed: int = 0
    chunk: int = 50
    failure: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.validate()

    # ---------------------------------------------------------------------------------
    def validate(self) -> None:
        """Check everything a run needs, before any trial runs; a one-line error naming the
        field (:class:`InvalidParameterError` or :class:`InvalidTypeError`)."""
        _validate.instance(self.config, "config", Config, "a Config")
        _validate.option(self.profile, "profile", PROFILE_ORDER)
        _validate.instance(self.randomization, "randomization", Randomization, "a Randomization")
        _validate.count(self.trials, "trials", 1)
        _validate.count(self.seed, "seed")
        _validate.count(self.chunk, "chunk", 1)
        _validate.instance(self.failure, "failure", Mapping, "a mapping of metric to threshold")
        for k, v in self.failure.items():
            if k not in _METRICS:
                raise InvalidParameterError(
                    f"failure: unknown metric {k!r}; known: {', '.join(_METRICS)}"
                )
            _validate.non_negative(v, f"failure.{k}")
        if self.grid is not None and self.random is not None:
            raise InvalidParameterError("grid and random: give one of them, not both")
        if self.grid is not None:
            _validate.instance(self.grid, "grid", Mapping, "a mapping of field to values")
            if not self.grid:
                raise InvalidParameterError("grid: empty (no field to vary)")
            for name, values in self.grid.items():
                where = f"grid.{name}"
                _known(name, "grid")
                _validate.instance(values, where, (list, tuple), "a list of values")
                if not values:
                    raise InvalidParameterError(f"{where}: empty list of values")
                for v in values:
                    _check_value(name, v)
        if self.random is not None:
            _validate.instance(self.random, "random", Mapping, "a mapping of field to spec")
            if not self.random:
                raise InvalidParameterError("random: empty (no field to vary)")
            _validate.count(self.samples, "samples", 1)
            for name, spec in self.random.items():
                _known(name, "random")
                _random_spec(name, spec)
        elif self.samples:
            raise InvalidParameterError("samples: only for a random design")
        names = set(self.varied)
        if names & {"gains.wn", "gains.zeta"} and names & {"gains.k1", "gains.k2"}:
            raise InvalidParameterError("gains.wn/zeta and gains.k1/k2: vary one pair only")
        for i, point in enumerate(self.points()):
            try:
                point_objects(self, point)
            except MecanumAdrcError as exc:
                raise type(exc)(f"design point {i} {point}: {exc}") from None

    @property
    def varied(self) -> tuple[str, ...]:
        """The names of the fields that vary, in order."""
        src = self.grid if self.grid is not None else (self.random or {})
        return tuple(src)

    def points(self) -> list[dict[str, Any]]:
        """The design points: one dict (field to value) per point, in run order."""
        if self.grid is not None:
            names = list(self.grid)
            values = [[_check_value(n, v) for v in self.grid[n]] for n in names]
            combos = itertools.product(*values)
            return [dict(zip(names, c, strict=True)) for c in combos]
        if self.random is not None:
            rng = np.random.default_rng(self.seed)
            out = []
            for _ in range(self.samples):
                out.append({n: _draw(rng, _random_spec(n, s)) for n, s in self.random.items()})
            return out
        return [{}]

    def to_dict(self) -> dict[str, Any]:
        """Plain data: the full design (base configuration included), for file metadata."""
        doc: dict[str, Any] = {
            "sweep": {
                "profile": self.profile,
                "trials": self.trials,
                "seed": self.seed,
                "chunk": self.chunk,
            },
            "randomization": dataclasses.asdict(self.randomization),
            "failure": dict(self.failure),
            **self.config.to_dict(),
        }
        if self.grid is not None:
            doc["grid"] = {k: list(v) for k, v in self.grid.items()}
        if self.random is not None:
            doc["random"] = {k: _plain_spec(v) for k, v in self.random.items()}
            doc["sweep"]["samples"] = self.samples
        return _finite_or_null(json.loads(json.dumps(doc, default=_json_default)))

    def fingerprint(self) -> str:
        """SHA-256 of the design's content (what a resumed run must match)."""
        text = json.dumps(self.to_dict(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()


def _json_default(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, tuple):
        return list(v)
    raise TypeError(type(v).__name__)


def _plain_spec(spec: Any) -> Any:
    return dict(spec) if isinstance(spec, Mapping) else list(spec)


_METRICS = ("overshoot_pct", "rmse", "max_abs_error", "final_error", "peak_abs_tau")


def _random_spec(name: str, spec: Any) -> tuple[str, Any]:
    """("choices", values) or ("uniform"/"log", (low, high)), checked."""
    where = f"random.{name}"
    if isinstance(spec, (list, tuple)):
        if not spec:
            raise InvalidParameterError(f"{where}: empty list of choices")
        return "choices", [_check_value(name, v) for v in spec]
    _validate.instance(spec, where, Mapping, "a {low, high} table or a list of choices")
    extra = sorted(set(spec) - {"low", "high", "log"})
    if extra or "low" not in spec or "high" not in spec:
        raise InvalidParameterError(f"{where}: needs keys low and high (and optionally log)")
    if FIELDS[name] not in ("positive", "non_negative", "width"):
        raise InvalidParameterError(f"{where}: a {{low, high}} range needs a numeric field")
    lo = _check_value(name, spec["low"])
    hi = _check_value(name, spec["high"])
    if not lo <= hi:
        raise _validate.value_error(f"{where}.high", f">= low ({lo})", repr(hi))
    log = _validate.flag(spec.get("log", False), f"{where}.log")
    if log and not lo > 0:
        raise _validate.value_error(f"{where}.low", "> 0 for a log range", repr(lo))
    return ("log" if log else "uniform"), (lo, hi)


def _draw(rng: np.random.Generator, spec: tuple[str, Any]) -> Any:
    kind, arg = spec
    if kind == "choices":
        return arg[int(rng.integers(len(arg)))]
    lo, hi = arg
    if kind == "log":
        return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
    return float(rng.uniform(lo, hi))


# -------------------------------------------------------------------------------------------
# One design point: its configuration, profile and randomization
# -------------------------------------------------------------------------------------------


def _set_axes(base: Sequence[float], suffix: str, value: float) -> list[float]:
    out = [float(x) for x in base]
    if suffix:
        out[_AXES.index(suffix)] = float(value)
    else:
        out = [float(value)] * 3
    return out


def _split(name: str) -> tuple[str, str, str]:
    """("gains", "k1", "theta") for "gains.k1_theta"; the suffix is "" for all axes."""
    group, key = name.split(".", 1)
    for a in _AXES:
        if key.endswith("_" + a):
            return group, key[: -len(a) - 1], a
    return group, key, ""


def apply_point(design: Design, point: Mapping[str, Any]) -> tuple[Config, str, Randomization]:
    """The configuration, profile and randomization of one design point."""
    cfg = design.config
    g = cfg.gains
    gains = {k: [float(x) for x in getattr(g, k)] for k in _GAINS}
    k1, k2 = np.asarray(gains["k1"]), np.asarray(gains["k2"])
    bw = {"wn": np.sqrt(k1).tolist(), "zeta": (k2 / (2 * np.sqrt(k1))).tolist()}
    use_bw = False
    ctrl: dict[str, Any] = {}
    exp: dict[str, Any] = {}
    sens: dict[str, Any] = {}
    rnd = dataclasses.asdict(design.randomization)
    profile = design.profile
    for name, value in point.items():
        group, key, axis = _split(name)
        if group == "gains" and key in ("wn", "zeta"):
            bw[key] = _set_axes(bw[key], axis, value)
            use_bw = True
        elif group == "gains":
            gains[key] = _set_axes(gains[key], axis, value)
        elif group == "controller":
            ctrl[key] = value
        elif group == "sensors":
            sens[key] = value
        elif key == "profile":
            profile = value
        elif group == "experiment":
            exp[key] = value
        elif key in ("disturbance", "noise"):
            rnd[key] = tuple(_set_axes(rnd[key], axis, value))
        else:
            rnd[key] = value
    if use_bw:
        c = {k: gains[k] for k in ("c1", "c2", "c3", "cutoff")}
        new_gains = _core.Gains.from_bandwidth(bw["wn"], bw["zeta"], **c)
    else:
        new_gains = _core.Gains(**gains)
    new = dataclasses.replace(
        cfg,
        gains=new_gains,
        controller=dataclasses.replace(cfg.controller, **ctrl),
        experiment=dataclasses.replace(cfg.experiment, **exp),
        sensors=dataclasses.replace(cfg.sensors, **sens),
    )
    return new, profile, Randomization(**rnd)


def point_objects(design: Design, point: Mapping[str, Any]) -> tuple[Config, str, Randomization]:
    """:func:`apply_point`, with every value the run uses checked (controller, plant, widths)."""
    cfg, profile, rnd = apply_point(design, point)
    cfg.make_controller()  # dt, observer, cut-offs against Nyquist
    for w in _WIDTHS:
        x = _validate.finite(getattr(rnd, w), f"randomization.{w}")
        if not 0.0 <= x < 1.0:
            raise _validate.value_error(f"randomization.{w}", "in [0, 1)", repr(x))
    for v in ("disturbance", "noise"):
        _validate.non_negative_array(np.asarray(getattr(rnd, v), float), f"randomization.{v}")
    if cfg.experiment.duration <= 0 or cfg.experiment.settle < 0:
        raise InvalidParameterError("experiment.duration must be > 0 and settle >= 0")
    return cfg, profile, rnd


# -------------------------------------------------------------------------------------------
# TOML
# -------------------------------------------------------------------------------------------

_SWEEP_KEYS = ("profile", "trials", "seed", "chunk", "samples", "config")
_TOP = ("sweep", "grid", "random", "randomization", "failure")


def design_from_dict(data: Mapping[str, Any], base_dir: str | Path = ".") -> Design:
    """A :class:`Design` from parsed TOML (see ``docs/scale.md``): ``[sweep]`` (trials, seed,
    chunk, profile, samples, and ``config``: a configuration file relative to the design
    file), ``[grid]`` or ``[random]``, ``[randomization]``, ``[failure]``, and the sections of
    a configuration file (``[robot]``, ``[gains]``, ``[controller]``, ``[experiment]``,
    ``[sensors]``), which override the ``config`` file's."""
    _validate.instance(data, "design", Mapping, "a mapping of sections (parsed TOML)")
    sweep = dict(_validate.instance(data.get("sweep", {}), "[sweep]", Mapping, "a table"))
    unknown = sorted(set(sweep) - set(_SWEEP_KEYS))
    if unknown:
        raise InvalidParameterError(f"[sweep] has unknown keys {unknown}; known: {_SWEEP_KEYS}")
    conf: dict[str, Any] = {}
    if "config" in sweep:
        path = Path(base_dir) / _validate.instance(
            sweep.pop("config"), "sweep.config", str, "a path"
        )
        try:
            with open(path, "rb") as f:
                conf = tomllib.load(f)
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise InvalidParameterError(f"sweep.config: cannot read {path}: {exc}") from None
    config_sections = ("robot", "gains", "controller", "experiment", "sensors")
    for sec in config_sections:
        if sec in data:
            conf[sec] = {**conf.get(sec, {}), **data[sec]}
    bad = sorted(set(data) - set(_TOP) - set(config_sections))
    if bad:
        raise InvalidParameterError(
            f"design: unknown sections {bad}; known: {', '.join(_TOP)}, and the config sections"
        )
    rnd_sec = dict(
        _validate.instance(data.get("randomization", {}), "[randomization]", Mapping, "a table")
    )
    rnd_keys = tuple(f.name for f in dataclasses.fields(Randomization))
    unknown = sorted(set(rnd_sec) - set(rnd_keys))
    if unknown:
        raise InvalidParameterError(
            f"[randomization] has unknown keys {unknown}; known: {rnd_keys}"
        )
    for k in ("disturbance", "noise"):
        if k in rnd_sec:
            rnd_sec[k] = tuple(rnd_sec[k]) if isinstance(rnd_sec[k], list) else rnd_sec[k]
    kw: dict[str, Any] = dict(sweep)
    return Design(
        config=from_dict(conf),
        randomization=Randomization(**rnd_sec),
        grid=data.get("grid"),
        random=data.get("random"),
        failure=data.get("failure", {}),
        **kw,
    )


def load_design(path: str | os.PathLike[str]) -> Design:
    """Read a TOML design file (:func:`design_from_dict`)."""
    _validate.instance(path, "path", (str, os.PathLike), "a str or os.PathLike")
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise InvalidParameterError(f"{path}: not valid TOML: {exc}") from None
    return design_from_dict(data, Path(path).parent)
