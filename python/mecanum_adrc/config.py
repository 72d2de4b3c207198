"""Configuration files: the robot, the gains, the controller options and the experiment, in TOML.

The embedded defaults are the paper's robot (Table 1 with the documented estimates) and gains
(C1 = 250, C2 = 15, C3 = 2.5, cut-offs 17.5/25/20 rad/s, K1 = 25, K2 = 10: the paper's experiment;
the library's own default gains, ``Gains()``, are faster: docs/tuning.md). ``mecanum-adrc config
--dump`` writes them out; a file may give any subset of the keys, the rest keep their defaults
(the gains: those of ``preset``).

Schema (units in brackets)::

    [robot]       mass [kg], wheel_radius [m], d1 [m], d2 [m], platform_inertia [kg m^2],
                  wheel_inertia [kg m^2],
                  friction = [mu_x, mu_y, mu_theta] [N s/m, N s/m, N m s/rad]
    [gains]       c1 [1/s], c2 [1/s^2], c3 [m/s^2], cutoff [rad/s], k1 [1/s^2], k2 [1/s]
                  (each a number or a list of 3), preset = "paper" | "default" (the gains the
                  keys left out take: the paper's, or the library's defaults Gains())
    [controller]  dt [s], observer = "implicit" | "explicit" | "boundary",
                  rejection = true | false,
                  noise [m, m, rad] (declared pose-noise sigma, a number or a list of 3; sets
                  the boundary observer's layer width 3 sigma; only with "boundary"),
                  latency [periods] (declared measurement latency, 0-64, compensated),
                  latency_time [s] (the same in seconds, fractional periods too; not with
                  latency),
                  torque_limit [N m] (per-wheel limit known to the controller: anti-windup)
    [baselines]   gains of the baseline controllers of ``--controller ladrc,pid`` (optional;
                  left out: derived from [gains], the same closed-loop bandwidth; see
                  :class:`BaselineConfig`): ladrc_controller_bandwidth [rad/s],
                  ladrc_observer_bandwidth [rad/s], pid_bandwidth [rad/s], pid_filter_ratio [-]
    [sensors]     the sensor set's parameters, replacing those of the preset
                  ``experiment.sensors`` (optional; :class:`SensorConfig`): tracker_noise [m],
                  imu_noise [rad], imu_bias [rad], encoder_counts [-], speed_window [periods],
                  delay [periods]
    [experiment]  start, goal [m, m, rad], duration [s], settle [s],
                  plant = "wheeled" | "paper" | "mujoco" (needs mecanum-adrc[mujoco]),
                  sensors = "odometry_imu" | "tracker" | "odometry" | "ideal" (wheeled plant),
                  profiles = [...], accel_fraction (trapezoid) [-],
                  shaping_rate [N/s], shaping_jerk [N/s^2] (inf: no shaped runs),
                  anti_windup = true | false,
                  controller_model = "equivalent" | "nominal"
"""

from __future__ import annotations

import dataclasses
import math
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import _core, _validate
from .exceptions import InvalidParameterError, MecanumAdrcError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = [
    "BaselineConfig",
    "CONTROLLERS",
    "Config",
    "ControllerConfig",
    "CONTROLLER_MODELS",
    "ExperimentConfig",
    "GAIN_PRESETS",
    "PLANTS",
    "PROFILE_ORDER",
    "SENSORS",
    "SENSOR_KEYS",
    "SensorConfig",
    "default_config",
    "dump_config",
    "load_config",
    "make_sensors",
]

#: Profiles of the paper's comparison first, then the extra rows.
PROFILE_ORDER: tuple[str, ...] = ("step", "trapezoid", "cubic", "quintic", "jerk_limited")
#: Plant models the experiment can run on.
PLANTS: tuple[str, ...] = ("wheeled", "paper", "mujoco")
#: Sensor sets of the wheeled plant ("ideal": the exact pose).
SENSORS: tuple[str, ...] = ("odometry_imu", "tracker", "odometry", "ideal")
#: The controller's nominal model: the robot as configured, or the plant's no-slip equivalent.
CONTROLLER_MODELS: tuple[str, ...] = ("nominal", "equivalent")

#: Controllers ``compare`` and ``montecarlo`` run (``--controller``): the paper's ADRC, the
#: linear ADRC and the PID baselines (:class:`mecanum_adrc.LinearAdrc`, :class:`mecanum_adrc.Pid`).
CONTROLLERS: tuple[str, ...] = ("adrc", "ladrc", "pid")

_ROBOT_KEYS = ("mass", "wheel_radius", "d1", "d2", "platform_inertia", "wheel_inertia", "friction")
_GAIN_KEYS = ("c1", "c2", "c3", "cutoff", "k1", "k2")


@dataclass(frozen=True)
class ControllerConfig:
    """Controller options: period ``dt`` (s), observer discretization, rejection switch, and
    the declared pose-noise standard deviation ``noise`` (m, m, rad; a number or 3) of the
    boundary observer (None: not declared), and the declared measurement ``latency`` (whole
    control periods; None: none) or ``latency_time`` (s, fractional periods too; None: none;
    not both), and the per-wheel ``torque_limit`` known to the controller (N m; None:
    none)."""

    dt: float = 1e-3
    observer: str = "implicit"
    rejection: bool = True
    noise: float | tuple[float, ...] | None = None
    latency: int | None = None
    latency_time: float | None = None
    torque_limit: float | None = None


#: The keys of ``[sensors]``: :class:`~mecanum_adrc.Sensors`' parameters besides ``source``.
SENSOR_KEYS = ("tracker_noise", "imu_noise", "imu_bias", "encoder_counts", "speed_window", "delay")


@dataclass(frozen=True)
class SensorConfig:
    """Parameters of the sensor set of the wheeled and MuJoCo plants, replacing those of the
    preset ``experiment.sensors`` (:class:`~mecanum_adrc.Sensors`; None: the preset's).

    Attributes
    ----------
    tracker_noise : m
        Standard deviation of the tracker's x and y noise.
    imu_noise : rad
        Standard deviation of the IMU yaw noise.
    imu_bias : rad
        Constant IMU yaw bias.
    encoder_counts : -
        Encoder counts per wheel revolution.
    speed_window : periods
        Periods over which the driver's speed estimate differences the counts.
    delay : periods
        Delay of the pose measurement (whole control periods).
    """

    tracker_noise: float | None = None
    imu_noise: float | None = None
    imu_bias: float | None = None
    encoder_counts: int | None = None
    speed_window: int | None = None
    delay: int | None = None

    def given(self) -> dict[str, Any]:
        """The parameters that are set (not None)."""
        return {k: v for k, v in dataclasses.asdict(self).items() if v is not None}


def make_sensors(preset: str, sensors: SensorConfig | None = None) -> _core.Sensors:
    """The sensor set ``preset`` (one of :data:`SENSORS`; "ideal": :meth:`Sensors.ideal`, whose
    source is the tracker) with the parameters ``sensors`` sets replacing the preset's.

    Raises
    ------
    InvalidParameterError, InvalidTypeError
        An unknown preset, or a bad parameter (the message names it).
    """
    _validate.option(preset, "sensors", SENSORS)
    base = _core.Sensors.ideal() if preset == "ideal" else _core.Sensors(source=preset)
    given = {} if sensors is None else sensors.given()
    if not given:
        return base
    values = {k: given.get(k, getattr(base, k)) for k in SENSOR_KEYS}
    return _core.Sensors(source=base.source, **values)


@dataclass(frozen=True)
class BaselineConfig:
    """Gains of the baseline controllers; each a number, 3 numbers (x, y, theta) or None.

    None (the default) derives the gain from ``[gains]`` so that every controller has the
    paper's ADRC's closed-loop bandwidth ``w_n = sqrt(K1)`` per axis (docs/experiment.md,
    "Controllers side by side"):

    Attributes
    ----------
    ladrc_controller_bandwidth : rad/s
        w_c of the linear ADRC's law (kp = w_c^2, kd = 2 w_c); default ``sqrt(K1)``, the
        ADRC's law itself when ``K2 = 2 sqrt(K1)`` (zeta = 1, the paper's gains).
    ladrc_observer_bandwidth : rad/s
        w_o of its extended state observer (triple pole); default the ADRC's disturbance-filter
        cut-off, so that both disturbance estimates have the same bandwidth.
    pid_bandwidth : rad/s
        w of the PID's closed loop ``(s + w)^3``; default ``sqrt(K1)``.
    pid_filter_ratio : -
        N of the PID's derivative filter ``T_f = 1 / (N w)``; default the core's (10).
    """

    ladrc_controller_bandwidth: Any = None
    ladrc_observer_bandwidth: Any = None
    pid_bandwidth: Any = None
    pid_filter_ratio: Any = None


@dataclass(frozen=True)
class ExperimentConfig:
    """The paper's comparison: a move along the upper-left diagonal with theta held.

    Attributes
    ----------
    start, goal : tuple of 3 floats
        Start and goal poses (m, m, rad). Default: from the origin to (-0.5, 0.5, 0).
    duration : float
        Duration T (s) of every timed profile (trapezoid, cubic, quintic, jerk-limited). The
        jerk-limited profile gets the limits that make its duration T with the cubic's peak
        velocity 1.5 D/T and acceleration 6 D/T^2 (j = 72 D/T^3); the trapezoid accelerates for
        ``accel_fraction`` T, which with 1/3 also gives the peak velocity 1.5 D/T.
    settle : float
        Time simulated after the end of the move (s).
    plant : str
        "wheeled" (DC motors, battery limit, slip, sensors; docs/plant.md; the default),
        "paper" (the ideal plant of eq. 9) or "mujoco" (rigid bodies with passive rollers in
        MuJoCo, :mod:`mecanum_adrc.mujoco_plant`; the optional ``mujoco`` package).
    sensors : str
        Sensor set of the wheeled and MuJoCo plants: "odometry_imu" (wheel encoders and an IMU, the
        paper's prototype; default), "tracker" (external x, y tracker and IMU), "odometry", or
        "ideal" (the exact pose).
    profiles : tuple of str
        Which profiles to run, in order.
    accel_fraction : float
        Fraction of T the trapezoid spends accelerating (0 < f <= 1/2).
    shaping_rate, shaping_jerk : float
        Actuator-signal shaping (the paper's future work 3): when either is finite, every
        profile also runs with these rate (N/s) and jerk (N/s^2) limits on tau, as the rows
        ``<profile>_shaped``. Default inf (no shaped runs).
    anti_windup : bool
        Feed the force the saturated motors actually deliver back to the observer (default
        True); False models a loop without that feedback.
    controller_model : str
        The controller's nominal model: "equivalent" (default: the plant's no-slip equivalent,
        ``WheeledPlant.equivalent_robot()``, with the rotor and speed-lag inertia and the
        equivalent friction, computed from the nominal plant, never from a randomized trial's;
        docs/plant.md 5.4) or "nominal" (the configured robot: the paper's M and mu). Plants
        without an equivalent model keep the configured robot (the paper plant's model is that
        robot; the MuJoCo plant has none), so the key changes the wheeled plant's runs only.
    """

    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    goal: tuple[float, float, float] = (-0.5, 0.5, 0.0)
    duration: float = 4.0
    settle: float = 3.0
    plant: str = "wheeled"
    sensors: str = "odometry_imu"
    profiles: tuple[str, ...] = PROFILE_ORDER
    accel_fraction: float = 1.0 / 3.0
    shaping_rate: float = math.inf
    shaping_jerk: float = math.inf
    anti_windup: bool = True
    controller_model: str = "equivalent"

    @property
    def shaped(self) -> bool:
        """Whether the shaped runs are on."""
        return math.isfinite(self.shaping_rate) or math.isfinite(self.shaping_jerk)


@dataclass(frozen=True)
class Config:
    """Everything a run needs: robot and gains (the extension's objects) and the options."""

    robot: _core.Robot = field(default_factory=_core.Robot)
    gains: _core.Gains = field(default_factory=_core.Gains.paper)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    experiment: ExperimentConfig = field(default_factory=ExperimentConfig)
    baselines: BaselineConfig = field(default_factory=BaselineConfig)
    sensors: SensorConfig = field(default_factory=SensorConfig)

    def make_sensors(self) -> _core.Sensors:
        """The sensor set of the wheeled and MuJoCo plants: the preset ``experiment.sensors``
        with ``[sensors]``' parameters (:func:`make_sensors`)."""
        return make_sensors(self.experiment.sensors, self.sensors)

    def with_sensors(self, sensors: _core.Sensors) -> Config:
        """This configuration measuring with ``sensors``: its source as the preset
        ``experiment.sensors`` and every parameter in ``[sensors]``, so that
        :meth:`make_sensors` gives ``sensors`` back."""
        _validate.instance(sensors, "sensors", _core.Sensors, "a Sensors")
        return dataclasses.replace(
            self,
            experiment=dataclasses.replace(self.experiment, sensors=sensors.source),
            sensors=SensorConfig(**{k: getattr(sensors, k) for k in SENSOR_KEYS}),
        )

    def controller_robot(self, plant: Any = None) -> _core.Robot:
        """The controllers' nominal model: ``robot``, or with ``experiment.controller_model ==
        "equivalent"`` and a ``plant`` that has an equivalent model (``plant.equivalent_robot()``,
        the wheeled plant) that model."""
        equivalent = getattr(plant, "equivalent_robot", None)
        if self.experiment.controller_model == "equivalent" and callable(equivalent):
            return equivalent()  # type: ignore[no-any-return]
        return self.robot

    def make_controller(self, plant: Any = None) -> _core.Controller:
        """A :class:`~mecanum_adrc.Controller` with this configuration, on
        :meth:`controller_robot` of ``plant``."""
        c = self.controller
        robot = self.controller_robot(plant)
        return _core.Controller(
            robot, self.gains, c.dt, observer=c.observer, rejection=c.rejection,
            noise=c.noise, latency=c.latency, latency_time=c.latency_time,
            torque_limit=c.torque_limit,
        )  # fmt: skip

    def baseline_gains(self, kind: str) -> dict[str, Any]:
        """The gains of controller ``kind`` (one of :data:`CONTROLLERS`) as plain data: the
        ADRC's ``[gains]``, or the baseline's bandwidths (rad/s; per axis) from ``[baselines]``
        or derived (:class:`BaselineConfig`)."""
        kind = _validate.option(kind, "controller", CONTROLLERS)
        g, b = self.gains, self.baselines
        if kind == "adrc":
            return {k: _plain(getattr(g, k)) for k in _GAIN_KEYS}
        wn = [math.sqrt(float(k)) for k in g.k1]  # the ADRC's closed-loop bandwidth (rad/s)

        def given(value: Any, default: Any) -> Any:
            return default if value is None else _plain(value)

        if kind == "ladrc":
            return {
                "controller_bandwidth": given(b.ladrc_controller_bandwidth, wn),
                "observer_bandwidth": given(b.ladrc_observer_bandwidth, _plain(g.cutoff)),
            }
        pid: dict[str, Any] = {"bandwidth": given(b.pid_bandwidth, wn)}
        if b.pid_filter_ratio is not None:  # else the core's default
            pid["filter_ratio"] = _plain(b.pid_filter_ratio)
        return pid

    def controller_for(
        self, kind: str, plant: Any = None
    ) -> _core.Controller | _core.LinearAdrc | _core.Pid:
        """The controller ``kind`` ("adrc": :meth:`make_controller`; "ladrc", "pid": the
        baselines with :meth:`baseline_gains`), with this period, on :meth:`controller_robot`
        of ``plant`` (every kind gets the same nominal model)."""
        gains = self.baseline_gains(kind)
        dt = self.controller.dt
        if kind == "adrc":
            return self.make_controller(plant)
        robot = self.controller_robot(plant)
        if kind == "ladrc":
            return _core.LinearAdrc(robot, dt=dt, **gains)
        return _core.Pid(robot, dt=dt, **gains)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (floats, lists, strings), the TOML document's content; ``baselines`` only
        with the gains that are set (none by default: they are derived)."""
        r, g = self.robot, self.gains
        out = {
            "robot": {k: _plain(getattr(r, k)) for k in _ROBOT_KEYS},
            "gains": {k: _plain(getattr(g, k)) for k in _GAIN_KEYS},
            "controller": {
                k: list(v) if isinstance(v, tuple) else v
                for k, v in dataclasses.asdict(self.controller).items()
                if v is not None  # TOML has no null: an undeclared noise is left out
            },
            "experiment": {k: _plain(v) for k, v in dataclasses.asdict(self.experiment).items()},
        }
        set_ = {
            k: _plain(v) for k, v in dataclasses.asdict(self.baselines).items() if v is not None
        }
        if set_:
            out["baselines"] = set_
        if self.sensors.given():
            out["sensors"] = self.sensors.given()
        return out


def _plain(v: Any) -> Any:
    if hasattr(v, "tolist"):
        return v.tolist()
    if isinstance(v, tuple):
        return list(v)
    return v


def _finite_or_null(value: Any) -> Any:
    """The same nested data with every non-finite float replaced by None (strict JSON)."""
    if isinstance(value, dict):
        return {k: _finite_or_null(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite_or_null(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def default_config() -> Config:
    """The embedded defaults: the paper's robot and gains (:meth:`Gains.paper`, not the
    library's faster ``Gains()``), dt = 1 ms, the diagonal move."""
    return Config()


def dump_config(config: Config | None = None) -> str:
    """The configuration as a TOML document (the defaults if none is given)."""
    import tomli_w

    cfg = default_config() if config is None else config
    header = (
        "# mecanum-adrc configuration. Units: m, rad, s, kg, N; see mecanum_adrc.config.\n"
        "# Any key may be left out: it keeps its default.\n\n"
    )
    return header + tomli_w.dumps(cfg.to_dict())


def _section(data: Mapping[str, Any], name: str, keys: tuple[str, ...]) -> dict[str, Any]:
    sec = _validate.instance(data.get(name, {}), f"[{name}]", Mapping, "a table")
    unknown = sorted(set(sec) - set(keys))
    if unknown:
        raise InvalidParameterError(f"[{name}] has unknown keys {unknown}; known: {list(keys)}")
    return dict(sec)


#: The gain sets ``[gains] preset`` starts from: the paper's (the embedded default) or the
#: library's defaults (:class:`~mecanum_adrc.Gains` ``()``, docs/tuning.md).
GAIN_PRESETS = ("paper", "default")


def _gains(sec: dict[str, Any]) -> _core.Gains:
    """``[gains]``: the preset's gains (the paper's unless ``preset = "default"``) with the keys
    given replacing theirs."""
    preset = _validate.option(sec.pop("preset", "paper"), "[gains] preset", GAIN_PRESETS)
    base = _core.Gains.paper() if preset == "paper" else _core.Gains()
    return _core.Gains(**{k: sec.get(k, getattr(base, k)) for k in _GAIN_KEYS})


def _tuple3(value: Any, name: str) -> tuple[float, float, float]:
    """Three finite real numbers (a pose, m, m, rad) as a tuple of floats."""
    x, y, theta = _validate.vector(value, name, 3, expected="a list of 3 real numbers").tolist()
    return (x, y, theta)


def _profiles(value: Any, name: str) -> tuple[str, ...]:
    """A list (or tuple) of profile names, as a tuple; the names are checked by
    :func:`validate_experiment`."""
    expected = "a list of profile names"
    _validate.instance(value, name, (list, tuple), expected)
    for p in value:
        if not isinstance(p, str):
            raise _validate.type_error(name, expected, f"an item of type {type(p).__name__}")
    return tuple(value)


def _experiment(sec: dict[str, Any]) -> ExperimentConfig:
    base = ExperimentConfig()
    kw: dict[str, Any] = {}
    for key in ("start", "goal"):
        if key in sec:
            kw[key] = _tuple3(sec[key], f"experiment.{key}")
    for key in ("duration", "settle", "accel_fraction"):
        if key in sec:
            kw[key] = _validate.finite(sec[key], f"experiment.{key}")
    for key in ("shaping_rate", "shaping_jerk"):  # inf: no shaping
        if key in sec:
            kw[key] = _validate.real(sec[key], f"experiment.{key}")
    for key, choices in (
        ("plant", PLANTS),
        ("sensors", SENSORS),
        ("controller_model", CONTROLLER_MODELS),
    ):
        if key in sec:
            kw[key] = _validate.option(sec[key], f"experiment.{key}", choices)
    if "anti_windup" in sec:
        kw["anti_windup"] = _validate.flag(sec["anti_windup"], "experiment.anti_windup")
    if "profiles" in sec:
        kw["profiles"] = _profiles(sec["profiles"], "experiment.profiles")
    exp = dataclasses.replace(base, **kw)
    validate_experiment(exp)
    return exp


def validate_experiment(exp: ExperimentConfig) -> None:
    """Raise :class:`InvalidTypeError` for an experiment of the wrong type or with fields of the
    wrong types, :class:`InvalidParameterError` for one that cannot run."""
    _validate.instance(exp, "experiment", ExperimentConfig, "an ExperimentConfig")
    # the types first, then the values
    for key in ("plant", "sensors", "controller_model"):
        _validate.instance(getattr(exp, key), key, str, "a str")
    _profiles(exp.profiles, "profiles")
    for key in ("duration", "settle", "accel_fraction", "shaping_rate", "shaping_jerk"):
        _validate.real(getattr(exp, key), key)
    for key in ("start", "goal"):
        _tuple3(getattr(exp, key), key)
    _validate.option(exp.plant, "plant", PLANTS)
    _validate.option(exp.sensors, "sensors", SENSORS)
    _validate.option(exp.controller_model, "controller_model", CONTROLLER_MODELS)
    for key in ("shaping_rate", "shaping_jerk"):
        v = getattr(exp, key)
        if not v > 0:
            raise _validate.value_error(key, "> 0 (inf: off)", v)
    bad = [p for p in exp.profiles if p not in PROFILE_ORDER]
    if bad or not exp.profiles:
        raise _validate.value_error(
            "profiles", f"a non-empty subset of {list(PROFILE_ORDER)}", list(exp.profiles)
        )
    _validate.positive(exp.duration, "duration", "s")
    _validate.non_negative(exp.settle, "settle", "s")
    _validate.fraction(exp.accel_fraction, "accel_fraction", 0.5, inclusive=True)
    if tuple(exp.start) == tuple(exp.goal):
        raise InvalidParameterError("goal must differ from start: the move has no size")


def from_dict(data: Mapping[str, Any]) -> Config:
    """Build a :class:`Config` from parsed TOML data; missing keys keep their defaults.

    Raises
    ------
    InvalidTypeError
        ``data`` is not a mapping, or a section or value has the wrong type.
    InvalidParameterError
        Unknown sections or keys, or invalid values (the message names them).
    """
    _validate.instance(data, "data", Mapping, "a mapping of sections (parsed TOML)")
    sections = ("robot", "gains", "controller", "experiment", "baselines", "sensors")
    unknown = sorted(set(data) - set(sections))
    if unknown:
        raise InvalidParameterError(f"unknown sections {unknown}; known: {', '.join(sections)}")
    robot = _core.Robot(**_section(data, "robot", _ROBOT_KEYS))
    gains = _gains(_section(data, "gains", ("preset", *_GAIN_KEYS)))
    ctrl_sec = _section(
        data,
        "controller",
        ("dt", "observer", "rejection", "noise", "latency", "latency_time", "torque_limit"),
    )
    if isinstance(ctrl_sec.get("noise"), list):
        ctrl_sec["noise"] = tuple(ctrl_sec["noise"])
    controller = dataclasses.replace(ControllerConfig(), **ctrl_sec)
    exp_keys = tuple(f.name for f in dataclasses.fields(ExperimentConfig))
    experiment = _experiment(_section(data, "experiment", exp_keys))
    base_keys = tuple(f.name for f in dataclasses.fields(BaselineConfig))
    baselines = BaselineConfig(**_section(data, "baselines", base_keys))
    sensors = SensorConfig(**_section(data, "sensors", SENSOR_KEYS))
    cfg = Config(
        robot=robot,
        gains=gains,
        controller=controller,
        experiment=experiment,
        baselines=baselines,
        sensors=sensors,
    )
    cfg.make_controller()  # validates dt, observer and the cut-offs against Nyquist
    if "sensors" in data:  # checked now, the message naming the section
        try:
            cfg.make_sensors()
        except MecanumAdrcError as exc:
            raise type(exc)(f"[sensors]: {exc}") from None
    if "baselines" in data:  # the gains given: checked now, the message naming the section
        for kind in ("ladrc", "pid"):
            try:
                cfg.controller_for(kind)
            except MecanumAdrcError as exc:
                raise type(exc)(f"[baselines] ({kind}): {exc}") from None
    return cfg


def load_config(path: str | Path) -> Config:
    """Read a TOML configuration file (see the module docstring for the schema).

    Raises
    ------
    InvalidTypeError
        ``path`` is not a string or path-like object.
    InvalidParameterError
        The file is not valid TOML (also: nested so deep that the parser runs out of
        recursion) or holds invalid values.
    """
    _validate.instance(path, "path", (str, bytes, os.PathLike), "a str or os.PathLike")
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise InvalidParameterError(f"{path}: not valid TOML: {exc}") from None
    except RecursionError:  # arrays or inline tables nested thousands deep
        raise InvalidParameterError(f"{path}: not valid TOML: nested too deep") from None
    return from_dict(data)
