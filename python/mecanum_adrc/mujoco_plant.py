"""A MuJoCo plant: a rigid-body Mecanum robot with passive rollers on a floor (docs/plant.md).

:class:`MujocoPlant` implements :class:`~mecanum_adrc.simulation.PlantProtocol`, so
``simulate(controller, MujocoPlant(), ...)`` runs it through the Python loop. The MJCF comes from
a :class:`~mecanum_adrc.Robot` (:func:`mjcf`): a chassis on a free joint, four torque-driven hubs
on hinges, and ``rollers`` passive rollers per wheel, each an ellipsoid on a hinge along its
45-degree axis. The roller pattern is the one of the package's kinematics J (docs/plant.md,
section 3.1): the roller axis at the contact lies along ``u_i = (1, s_i) / sqrt 2`` in the body
frame, ``s = (-1, +1, +1, -1)`` for front_left, front_right, rear_left, rear_right (front_left
and rear_right one handedness, front_right and rear_left the other).

MuJoCo is optional (``pip install mecanum-adrc[mujoco]``): it is imported when a plant is built.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _core, _validate
from .exceptions import InvalidParameterError

__all__ = ["MujocoPlant", "mjcf", "roller_shape"]

#: s_i of each wheel (front_left, front_right, rear_left, rear_right): the sign of the y
#: component of the roller axis at the contact, ``u_i = (1, s_i) / sqrt 2``.
ROLLER_SIGNS = (-1.0, 1.0, 1.0, -1.0)
#: Wheel centres in units of (d1, d2).
WHEEL_SIGNS = ((1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0))
WHEELS = ("front_left", "front_right", "rear_left", "rear_right")

#: Chassis box (m): the paper's robot, 578 x 260 mm; the height is a visual choice.
BOX = (0.578, 0.260, 0.06)
#: Mass of one hub (kg) and one roller (kg): part of the robot's mass.
HUB_MASS = 0.10
ROLLER_MASS = 0.008


def roller_shape(wheel_radius: float, minor: float) -> tuple[float, float, float]:
    """Semi-axes of an ellipsoidal roller whose envelope is the wheel's circle to second order.

    A roller centred at ``rho = r - b`` from the hub axis, semi-axes ``a`` (along its axis, at
    45 degrees to the wheel plane) and ``b``, reaches the ground at the height ``rho cos beta +
    sqrt(a^2 sin^2 beta / 2 + b^2 cos^2 beta + b^2 sin^2 beta / 2)`` when the wheel has turned
    by ``beta`` from the roller's centre; its second derivative at ``beta = 0`` vanishes for
    ``a^2 = b (2 r - b)``.

    Parameters
    ----------
    wheel_radius : float
        r (m).
    minor : float
        b (m), ``0 < b < r``.

    Returns
    -------
    tuple of 3 floats
        ``(a, b, rho)`` (m).
    """
    r = _validate.positive(wheel_radius, "wheel_radius", "m")
    b = _validate.positive(minor, "minor", "m")
    if not b < r:
        raise _validate.value_error("minor", f"< wheel_radius = {r} m", b)
    return math.sqrt(b * (2 * r - b)), b, r - b


def _vec(v: Any) -> str:
    return " ".join(f"{float(x):.12g}" for x in v)


def mjcf(
    robot: _core.Robot | None = None,
    *,
    rollers: int = 12,
    friction: float = 0.7,
    torque_limit: float = 1.5,
    timestep: float = 5e-4,
    roller_damping: float = 0.25,
    mass_scale: float = 1.0,
    inertia_scale: float = 1.0,
) -> str:
    """The MJCF of the robot on a floor.

    Parameters
    ----------
    robot : Robot, optional
        Geometry (d1, d2, r), mass m and yaw inertia Ip (wheels included), wheel spin inertia
        Iw; default the paper's.
    rollers : int
        Passive rollers per wheel (>= 6).
    friction : float
        Roller-floor Coulomb friction coefficient (dimensionless).
    torque_limit : float
        Motor torque limit at each hub (N m).
    timestep : float
        Physics time step (s).
    roller_damping : float
        Viscous resistance of the free rollers at the contact (N s/m), as the wheeled plant's
        ``c_r``; the roller hinge gets ``c_r b^2`` (N m s/rad).
    mass_scale, inertia_scale : float
        Multipliers of the true mass and yaw inertia (parameter uncertainty).

    Returns
    -------
    str
        The XML document.
    """
    robot = _core.Robot() if robot is None else robot
    n = _validate.count(rollers, "rollers", 6, 64)
    r, d1, d2 = robot.wheel_radius, robot.d1, robot.d2
    a, b, rho = roller_shape(r, 0.4 * r)
    m_total = robot.mass * mass_scale
    m_wheel = HUB_MASS + n * ROLLER_MASS
    m_chassis = m_total - 4 * m_wheel
    if m_chassis <= 0:
        raise InvalidParameterError("robot.mass is too small for the hubs and rollers")
    i_axis, i_perp = 0.4 * ROLLER_MASS * b * b, 0.2 * ROLLER_MASS * (a * a + b * b)
    # spin inertia of one wheel: hub + rollers (their own inertia about the hub axis, averaged)
    i_rollers = n * (ROLLER_MASS * rho * rho + 0.5 * (i_axis + i_perp))
    i_hub_spin = robot.wheel_inertia - i_rollers
    if i_hub_spin <= 0:
        i_hub_spin = 0.1 * robot.wheel_inertia
    i_hub_side = 0.5 * i_hub_spin
    # yaw inertia: the robot's Ip minus what the wheels carry about the centre
    i_wheel_yaw = m_wheel * (d1 * d1 + d2 * d2) + i_hub_side + n * (0.5 * (i_axis + i_perp))
    i_chassis_yaw = robot.platform_inertia * inertia_scale - 4 * i_wheel_yaw
    if i_chassis_yaw <= 0:
        raise InvalidParameterError("robot.platform_inertia is too small for the wheels")
    lx, ly, lz = BOX
    i_cx = m_chassis * (ly * ly + lz * lz) / 12
    i_cy = m_chassis * (lx * lx + lz * lz) / 12
    # the principal moments must stay physical (each <= the sum of the others)
    i_cx, i_cy = max(i_cx, 0.55 * i_chassis_yaw), max(i_cy, 0.55 * i_chassis_yaw)
    i_cy = min(i_cy, 0.99 * (i_cx + i_chassis_yaw))
    damping = roller_damping * b * b
    lines = [
        '<mujoco model="mecanum">',
        f'  <option timestep="{timestep:.12g}" integrator="implicitfast" cone="elliptic"/>',
        # MuJoCo takes the larger friction of the two geoms: floor and rollers get the same
        '  <default><geom solref="0.004 1" solimp="0.95 0.99 0.001"/></default>',
        "  <worldbody>",
        f'    <geom name="floor" type="plane" size="5 5 0.1" friction="{friction:.12g} 0 0"'
        ' contype="1" conaffinity="1" condim="3"/>',
        f'    <body name="chassis" pos="0 0 {r:.12g}">',
        "      <freejoint/>",
        f'      <inertial pos="0 0 0" mass="{m_chassis:.12g}"'
        f' diaginertia="{_vec((i_cx, i_cy, i_chassis_yaw))}"/>',
        f'      <geom type="box" size="{_vec((lx / 2, ly / 2, lz / 2))}" pos="0 0 {r + 0.01:.6g}"'
        ' contype="0" conaffinity="0" rgba="0.3 0.4 0.6 1" mass="0"/>',
    ]
    for w, (name, (sx, sy), s) in enumerate(zip(WHEELS, WHEEL_SIGNS, ROLLER_SIGNS, strict=True)):
        lines += [
            f'      <body name="{name}" pos="{_vec((sx * d1, sy * d2, 0.0))}">',
            f'        <joint name="{name}" type="hinge" axis="0 1 0"/>',
            f'        <inertial pos="0 0 0" mass="{HUB_MASS:.12g}"'
            f' diaginertia="{_vec((i_hub_side, i_hub_spin, i_hub_side))}"/>',
        ]
        for k in range(n):
            alpha = 2 * math.pi * k / n
            ca, sa = math.cos(alpha), math.sin(alpha)
            # R_y(alpha) applied to the bottom roller: centre (0, 0, -rho), axis (1, s, 0)/sqrt 2
            pos = (-rho * sa, 0.0, -rho * ca)
            axis = (ca / math.sqrt(2), s / math.sqrt(2), -sa / math.sqrt(2))
            lines += [
                f'        <body name="r{w}_{k}" pos="{_vec(pos)}" zaxis="{_vec(axis)}">',
                f'          <joint type="hinge" axis="0 0 1" damping="{damping:.12g}"/>',
                f'          <inertial pos="0 0 0" mass="{ROLLER_MASS:.12g}"'
                f' diaginertia="{_vec((i_perp, i_perp, i_axis))}"/>',
                f'          <geom type="ellipsoid" size="{_vec((b, b, a))}" contype="1"'
                f' conaffinity="2" condim="3" friction="{friction:.12g} 0 0"'
                ' rgba="0.2 0.2 0.2 1"/>',
                "        </body>",
            ]
        lines.append("      </body>")
    lines += ["    </body>", "  </worldbody>", "  <actuator>"]
    for name in WHEELS:
        lines.append(
            f'    <motor name="{name}" joint="{name}" gear="1" ctrllimited="true"'
            f' ctrlrange="{-torque_limit:.12g} {torque_limit:.12g}"/>'
        )
    lines += ["  </actuator>", "</mujoco>"]
    return "\n".join(lines) + "\n"


def _import_mujoco() -> Any:
    try:
        import mujoco  # type: ignore[import-untyped, import-not-found, unused-ignore]
    except ImportError as exc:  # pragma: no cover - exercised only without mujoco
        raise ImportError(
            "MujocoPlant needs the mujoco package: pip install 'mecanum-adrc[mujoco]'"
        ) from exc
    return mujoco


def _yaw(quat: np.ndarray) -> float:
    w, x, y, z = (float(c) for c in quat)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


class _Sensors:
    """The wheeled plant's sensor model (crates/adrc-core/src/plant/sensors.rs) in Python: tracker
    or encoder odometry, IMU yaw with bias and noise, delay. The noise comes from NumPy's PCG64
    seeded by ``seed`` (not the core's xoshiro stream: same statistics, other numbers)."""

    def __init__(self, cfg: _core.Sensors, kin: _core.Kinematics, dt: float, seed: int) -> None:
        self.cfg, self.kin, self.dt, self.seed = cfg, kin, dt, seed
        self.step = cfg.encoder_step
        self.source = cfg.source
        self.noise = np.array([cfg.tracker_noise, cfg.tracker_noise, cfg.imu_noise])
        self.exact = not self.noise.any() and cfg.imu_bias == 0.0

    def _sample(self, q: np.ndarray) -> tuple[np.ndarray, float]:
        n = self.rng.standard_normal(3)
        y = q + self.noise * n
        y[2] += self.cfg.imu_bias
        return y, float(y[2])

    def reset(self, q: np.ndarray, phi: np.ndarray) -> None:
        self.rng = np.random.Generator(np.random.PCG64(self.seed))
        self.counts = np.floor(phi / self.step)
        self.odometry = q.copy()
        y, self.imu = self._sample(q)
        if self.source == "odometry":
            y = q.copy()
        elif self.source == "odometry_imu":
            y = np.array([q[0], q[1], self.imu])
        self.delayed = [y] * (self.cfg.delay + 1)

    def sample(self, q: np.ndarray, phi: np.ndarray) -> None:
        counts = np.floor(phi / self.step)
        dphi = (counts - self.counts) * self.step
        self.counts = counts
        tracker, imu = self._sample(q)
        if self.source != "tracker":
            d = self.kin.body_twist(dphi)  # body displacement over the period (m, m, rad)
            if self.source == "odometry_imu":
                heading = 0.5 * (self.imu + imu)
            else:
                heading = self.odometry[2] + 0.5 * d[2]
            c, s = math.cos(heading), math.sin(heading)
            self.odometry += (c * d[0] - s * d[1], s * d[0] + c * d[1], d[2])
        self.imu = imu
        if self.source == "tracker":
            y = tracker
        elif self.source == "odometry":
            y = self.odometry.copy()
        else:
            y = np.array([self.odometry[0], self.odometry[1], imu])
        self.delayed = self.delayed[1:] + [y]

    def measurement(self) -> np.ndarray:
        return self.delayed[0].copy()


class MujocoPlant:
    """The robot simulated by MuJoCo: chassis, four torque-driven hubs, passive rollers, floor.

    Each control period the driver allocates the world-frame force ``tau`` to wheel torques
    with ``Kinematics.wheel_torques(tau, theta)`` at the *measured* heading, clips them to the
    motor's torque-speed envelope (``torque_limit``, ``no_load_rate``) and holds them over
    ``dt / timestep`` physics steps (implicit-fast integrator, elliptic friction cones; 2 steps
    of 0.5 ms at dt = 1 ms by default). ``advance`` returns the force the clipped torques give
    (``tau`` itself when none clips).

    Parameters
    ----------
    robot : Robot, optional
        Geometry, mass, yaw inertia and wheel inertia (default: the paper's); its nominal M and
        mu define :meth:`lumped_disturbance`.
    dt : float
        Control period (s), default 1e-3.
    timestep : float
        Physics time step (s), default 5e-4; must divide ``dt``.
    rollers : int
        Rollers per wheel, default 12.
    friction : float
        Roller-floor friction coefficient, default 0.7 (the wheeled plant's ``mu_c``).
    torque_limit : float, optional
        Motor torque limit per hub (N m), default the stall torque of ``Motor()`` at 12 V
        (1.5 N m).
    no_load_rate : float, optional
        Wheel rate at which the motor torque reaches zero (rad/s), default the no-load rate of
        ``Motor()`` at 12 V (23.0 rad/s). The torque available to wheel i over a period is
        ``torque_limit (1 - phi'_i / no_load_rate)`` forwards and ``torque_limit (1 + phi'_i /
        no_load_rate)`` backwards (capped at ``torque_limit``), at the period's start rate: the
        torque-speed line of a DC motor at full battery voltage.
    roller_damping : float
        Free-roller resistance at the contact (N s/m), default 0.25 (``Contact().roller_damping``).
    sensors : Sensors, optional
        Pose measurement (the core's sensor model, in Python): default ``Sensors.ideal()``
        (the exact pose); ``Sensors(source="tracker")`` adds the tracker and IMU noise.
    seed : int
        Seed of the sensor noise; ``reset`` restarts the stream.
    mass_scale, inertia_scale : float
        True mass and yaw inertia as multiples of the robot's (the controller keeps the nominal).
    """

    def __init__(
        self,
        robot: _core.Robot | None = None,
        *,
        dt: float = 1e-3,
        timestep: float = 5e-4,
        rollers: int = 12,
        friction: float = 0.7,
        torque_limit: float | None = None,
        no_load_rate: float | None = None,
        roller_damping: float = 0.25,
        sensors: _core.Sensors | None = None,
        seed: int = 0,
        mass_scale: float = 1.0,
        inertia_scale: float = 1.0,
    ) -> None:
        mujoco = _import_mujoco()
        self._mj = mujoco
        self.robot = _core.Robot() if robot is None else robot
        _validate.instance(self.robot, "robot", _core.Robot, "a Robot")
        self._dt = _validate.positive(dt, "dt", "s")
        h = _validate.positive(timestep, "timestep", "s")
        sub = round(self._dt / h)
        if sub < 1 or abs(sub * h - self._dt) > 1e-9 * self._dt:
            raise _validate.value_error("timestep", f"a divisor of dt = {self._dt} s", h)
        self.substeps = sub
        self.timestep = h
        if torque_limit is None:
            torque_limit = _core.Motor().stall_wheel_torque(12.0)
        self.torque_limit = _validate.positive(torque_limit, "torque_limit", "N m")
        if no_load_rate is None:
            no_load_rate = _core.Motor().no_load_wheel_rate(12.0)
        self.no_load_rate = _validate.positive(no_load_rate, "no_load_rate", "rad/s")
        self.friction = _validate.positive(friction, "friction")
        self.rollers = _validate.count(rollers, "rollers", 6, 64)
        self.sensors = _core.Sensors.ideal() if sensors is None else sensors
        _validate.instance(self.sensors, "sensors", _core.Sensors, "a Sensors")
        self.seed = _validate.count(seed, "seed")
        self.xml = mjcf(
            self.robot,
            rollers=self.rollers,
            friction=self.friction,
            torque_limit=self.torque_limit,
            timestep=h,
            roller_damping=_validate.positive(roller_damping, "roller_damping", "N s/m"),
            mass_scale=_validate.positive(mass_scale, "mass_scale"),
            inertia_scale=_validate.positive(inertia_scale, "inertia_scale"),
        )
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        self.kin = _core.Kinematics(self.robot)
        self._jac = self.kin.jacobian
        self._m_nom = self.robot.inertia
        self._mu_nom = self.robot.friction
        self._hub_q = np.array([self.model.joint(n).qposadr[0] for n in WHEELS])
        self._hub_v = np.array([self.model.joint(n).dofadr[0] for n in WHEELS])
        self._sensors = _Sensors(self.sensors, self.kin, self._dt, self.seed)
        self._settle()
        self.reset(np.zeros(3), np.zeros(3))

    def _settle(self) -> None:
        """Let the robot come to rest on the floor once (0.3 s, no torque); ``reset`` starts from
        that contact state moved to the requested pose."""
        mj, d = self._mj, self.data
        mj.mj_resetData(self.model, d)
        for _ in range(int(round(0.3 / self.timestep))):
            mj.mj_step(self.model, d)
        self._rest_qpos = d.qpos.copy()
        self._rest_qpos[0:2] = 0.0
        w = self._rest_qpos[3:7]
        # keep the tilt, remove the yaw
        yaw = _yaw(w)
        self._rest_quat = _quat_mul(_quat_z(-yaw), w)

    # ------------------------------------------------------------------ protocol
    @property
    def dt(self) -> float:
        """Control period (s)."""
        return self._dt

    @property
    def time(self) -> float:
        """Time since the last reset (s): periods advanced times dt."""
        return self._k * self._dt

    @property
    def pose(self) -> np.ndarray:
        """True pose (x, y, theta) (m, m, rad); theta continuous (not wrapped)."""
        return np.array([self.data.qpos[0], self.data.qpos[1], self._theta])

    @property
    def velocity(self) -> np.ndarray:
        """True world velocity (m/s, m/s, rad/s) of the chassis."""
        d = self.data
        wz = float(d.xmat[1].reshape(3, 3)[2] @ d.qvel[3:6])
        return np.array([d.qvel[0], d.qvel[1], wz])

    def reset(self, q0: Any = (0.0, 0.0, 0.0), v0: Any = (0.0, 0.0, 0.0)) -> None:
        """Pose ``q0`` (m, m, rad), velocity ``v0`` (m/s, m/s, rad/s), wheels rolling without
        slip, on the settled contact state; clock and sensor noise back to the start."""
        q = _validate.vector(q0, "q0")
        v = _validate.vector(v0, "v0")
        mj, d = self._mj, self.data
        mj.mj_resetData(self.model, d)
        d.qpos[:] = self._rest_qpos
        d.qpos[0:2] = q[0:2]
        d.qpos[3:7] = _quat_mul(_quat_z(q[2]), self._rest_quat)
        d.qvel[:] = 0.0
        d.qvel[0:2] = v[0:2]
        mj.mj_kinematics(self.model, d)
        rot = d.xmat[1].reshape(3, 3)
        d.qvel[3:6] = rot.T @ np.array([0.0, 0.0, v[2]])
        nu = _core.Kinematics.world_to_body(v, q[2])
        d.qvel[self._hub_v] = self.kin.wheel_rates(nu)
        mj.mj_forward(self.model, d)
        self._theta = float(q[2])
        self._k = 0
        self._torque = np.zeros(4)
        self._forwarded: np.ndarray | None = None
        self._sensors.reset(self.pose, d.qpos[self._hub_q].copy())

    def measure(self) -> np.ndarray:
        """The pose measurement now (m, m, rad), from ``sensors``."""
        return self._sensors.measurement()

    def _torques(self, tau: Any) -> tuple[np.ndarray, np.ndarray]:
        heading = float(self._sensors.measurement()[2])
        t = self.kin.wheel_torques(tau, heading)
        lim = self.torque_limit
        # the DC motor's torque-speed line at the period's start: stall torque at rest, zero at
        # the no-load rate (the battery limit of a voltage-driven motor)
        x = self.data.qvel[self._hub_v] / self.no_load_rate
        clipped = np.clip(t, -lim * np.minimum(1.0, 1.0 + x), lim * np.minimum(1.0, 1.0 - x))
        if np.array_equal(clipped, t):
            return clipped, np.asarray(tau, dtype=np.float64)
        return clipped, self.kin.generalized_force(clipped, heading)

    def advance(self, tau: Any) -> np.ndarray:
        """Hold the wheel torques of ``tau`` (N, N, N m, world frame) over one period; return the
        generalized force the clipped torques give."""
        torque, applied = self._torques(tau)
        mj, m, d = self._mj, self.model, self.data
        before = self._yaw_now()
        if self._forwarded is not None and np.array_equal(self._forwarded, torque):
            # lumped_disturbance has just run mj_forward with these torques at this state: the
            # first step is the integration alone (mj_step = mj_forward + mj_implicit)
            mj.mj_implicit(m, d)
            steps = self.substeps - 1
        else:
            d.ctrl[:] = torque
            steps = self.substeps
        self._forwarded = None
        for _ in range(steps):
            mj.mj_step(m, d)
        after = self._yaw_now()
        self._theta += math.remainder(after - before, 2 * math.pi)
        self._k += 1
        self._torque = torque
        self._sensors.sample(self.pose, d.qpos[self._hub_q].copy())
        return applied

    def lumped_disturbance(self, tau: Any) -> np.ndarray:
        """Gamma = M q'' + mu q' - tau_applied now (N, N, N m), with the robot's nominal M, mu and
        the true world acceleration q'' under the torques of ``tau`` (one ``mj_forward``)."""
        torque, applied = self._torques(tau)
        mj, m, d = self._mj, self.model, self.data
        d.ctrl[:] = torque
        mj.mj_forward(m, d)
        self._forwarded = torque
        rot = d.xmat[1].reshape(3, 3)
        qdd = np.array([d.qacc[0], d.qacc[1], float(rot[2] @ d.qacc[3:6])])
        return self._m_nom * qdd + self._mu_nom * self.velocity - applied

    def _yaw_now(self) -> float:
        return _yaw(self.data.qpos[3:7])

    # ------------------------------------------------------------------ wheels
    @property
    def wheel_angle(self) -> np.ndarray:
        """Hub angles (rad), front_left, front_right, rear_left, rear_right."""
        return self.data.qpos[self._hub_q].copy()

    @property
    def wheel_rate(self) -> np.ndarray:
        """Hub rates (rad/s); positive drives the robot forward (+x body)."""
        return self.data.qvel[self._hub_v].copy()

    @property
    def wheel_torque(self) -> np.ndarray:
        """Motor torques held over the last period (N m), after the limit."""
        return self._torque.copy()

    @property
    def body_twist(self) -> np.ndarray:
        """Chassis twist in its own frame (vx, vy, w) (m/s, m/s, rad/s)."""
        return _core.Kinematics.world_to_body(self.velocity, self._theta)

    @property
    def wheel_slip(self) -> np.ndarray:
        """Slip speed along each roller axis at the contact (m/s): ``((J nu)_i - r phi'_i) /
        sqrt 2``, as the wheeled plant's; negative when the wheel surface runs ahead."""
        r = self.robot.wheel_radius
        return (self._jac @ self.body_twist - r * self.wheel_rate) / math.sqrt(2.0)

    def __reduce__(self) -> tuple[Any, ...]:
        raise TypeError("MujocoPlant is not picklable: build one per process")


def _quat_z(angle: float) -> np.ndarray:
    return np.array([math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)])


def _quat_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )
