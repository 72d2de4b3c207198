//! `Motor`, `Contact`, `Sensors`, `Multipliers` and the wheel-level `WheeledPlant`.

use adrc_core::{
    Contact, Motor, MotorDatasheet, Multipliers, Plant, PoseSource, Robot, Sensors, WheeledPlant,
    WheeledPlantConfig,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{n, Count, Flag, Obj, Real, Vec4, Wraps};
use crate::convert::{array, count_or, scalar, scalar_or, Given};
use crate::errors::core;
use crate::pickle::reduce_kw;
use crate::plant::plant_class;
use crate::types::PyRobot;

/// Physical constants of one DC gear motor (SI; "motor shaft" before the gearbox).
#[pyclass(name = "Motor", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PyMotor {
    pub inner: Motor,
}

#[pymethods]
impl PyMotor {
    #[new]
    #[pyo3(signature = (*, resistance=None, torque_constant=None, back_emf_constant=None,
        gear_ratio=None, efficiency=None, coulomb_friction=None, viscous_friction=None,
        rotor_inertia=None, friction_smoothing=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        resistance: Option<&Bound<'_, PyAny>>,
        torque_constant: Option<&Bound<'_, PyAny>>,
        back_emf_constant: Option<&Bound<'_, PyAny>>,
        gear_ratio: Option<&Bound<'_, PyAny>>,
        efficiency: Option<&Bound<'_, PyAny>>,
        coulomb_friction: Option<&Bound<'_, PyAny>>,
        viscous_friction: Option<&Bound<'_, PyAny>>,
        rotor_inertia: Option<&Bound<'_, PyAny>>,
        friction_smoothing: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = Motor::default();
        let inner = Motor {
            resistance: scalar_or(resistance, "resistance", d.resistance)?,
            torque_constant: scalar_or(torque_constant, "torque_constant", d.torque_constant)?,
            back_emf_constant: scalar_or(
                back_emf_constant,
                "back_emf_constant",
                d.back_emf_constant,
            )?,
            gear_ratio: scalar_or(gear_ratio, "gear_ratio", d.gear_ratio)?,
            efficiency: scalar_or(efficiency, "efficiency", d.efficiency)?,
            coulomb_friction: scalar_or(coulomb_friction, "coulomb_friction", d.coulomb_friction)?,
            viscous_friction: scalar_or(viscous_friction, "viscous_friction", d.viscous_friction)?,
            rotor_inertia: scalar_or(rotor_inertia, "rotor_inertia", d.rotor_inertia)?,
            friction_smoothing: scalar_or(
                friction_smoothing,
                "friction_smoothing",
                d.friction_smoothing,
            )?,
        };
        core(inner.validate())?;
        Ok(Self { inner })
    }

    /// Derives the constants from datasheet values (see docs/plant.md, 2.1).
    #[staticmethod]
    #[pyo3(signature = (*, voltage=None, no_load_speed=None, no_load_current=None,
        stall_current=None, stall_torque=None, gear_ratio=None, efficiency=None,
        viscous_fraction=None, rotor_inertia=None, friction_smoothing=None))]
    #[allow(clippy::too_many_arguments)]
    fn from_datasheet(
        voltage: Option<&Bound<'_, PyAny>>,
        no_load_speed: Option<&Bound<'_, PyAny>>,
        no_load_current: Option<&Bound<'_, PyAny>>,
        stall_current: Option<&Bound<'_, PyAny>>,
        stall_torque: Option<&Bound<'_, PyAny>>,
        gear_ratio: Option<&Bound<'_, PyAny>>,
        efficiency: Option<&Bound<'_, PyAny>>,
        viscous_fraction: Option<&Bound<'_, PyAny>>,
        rotor_inertia: Option<&Bound<'_, PyAny>>,
        friction_smoothing: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = MotorDatasheet::DEFAULT;
        let sheet = MotorDatasheet {
            voltage: scalar_or(voltage, "voltage", d.voltage)?,
            no_load_speed: scalar_or(no_load_speed, "no_load_speed", d.no_load_speed)?,
            no_load_current: scalar_or(no_load_current, "no_load_current", d.no_load_current)?,
            stall_current: scalar_or(stall_current, "stall_current", d.stall_current)?,
            stall_torque: scalar_or(stall_torque, "stall_torque", d.stall_torque)?,
            gear_ratio: scalar_or(gear_ratio, "gear_ratio", d.gear_ratio)?,
            efficiency: scalar_or(efficiency, "efficiency", d.efficiency)?,
            viscous_fraction: scalar_or(viscous_fraction, "viscous_fraction", d.viscous_fraction)?,
            rotor_inertia: scalar_or(rotor_inertia, "rotor_inertia", d.rotor_inertia)?,
        };
        let mut inner = core(sheet.motor())?;
        inner.friction_smoothing = scalar_or(
            friction_smoothing,
            "friction_smoothing",
            Motor::DEFAULT_FRICTION_SMOOTHING,
        )?;
        core(inner.validate())?;
        Ok(Self { inner })
    }

    #[getter]
    fn resistance(&self) -> f64 {
        self.inner.resistance
    }
    #[getter]
    fn torque_constant(&self) -> f64 {
        self.inner.torque_constant
    }
    #[getter]
    fn back_emf_constant(&self) -> f64 {
        self.inner.back_emf_constant
    }
    #[getter]
    fn gear_ratio(&self) -> f64 {
        self.inner.gear_ratio
    }
    #[getter]
    fn efficiency(&self) -> f64 {
        self.inner.efficiency
    }
    #[getter]
    fn coulomb_friction(&self) -> f64 {
        self.inner.coulomb_friction
    }
    #[getter]
    fn viscous_friction(&self) -> f64 {
        self.inner.viscous_friction
    }
    #[getter]
    fn rotor_inertia(&self) -> f64 {
        self.inner.rotor_inertia
    }
    #[getter]
    fn friction_smoothing(&self) -> f64 {
        self.inner.friction_smoothing
    }
    #[getter]
    fn reflected_inertia(&self) -> f64 {
        self.inner.reflected_inertia()
    }

    /// Steady no-load wheel rate (rad/s) at `voltage` (V).
    fn no_load_wheel_rate(&self, voltage: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.inner.no_load_wheel_rate(scalar(voltage, "voltage")?))
    }
    /// Wheel torque at stall (N m) at `voltage` (V).
    fn stall_wheel_torque(&self, voltage: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.inner.stall_wheel_torque(scalar(voltage, "voltage")?))
    }
    /// (wheel torque (N m), current (A)) at `voltage` (V) and wheel rate `wheel_rate` (rad/s).
    fn wheel_torque(
        &self,
        voltage: &Bound<'_, PyAny>,
        wheel_rate: &Bound<'_, PyAny>,
    ) -> PyResult<(f64, f64)> {
        let voltage = scalar(voltage, "voltage")?;
        let wheel_rate = scalar(wheel_rate, "wheel_rate")?;
        Ok(self.inner.wheel_torque(voltage, wheel_rate))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!(
            "Motor(resistance={}, torque_constant={}, back_emf_constant={}, gear_ratio={}, \
             efficiency={}, coulomb_friction={}, viscous_friction={}, rotor_inertia={}, \
             friction_smoothing={})",
            m.resistance,
            m.torque_constant,
            m.back_emf_constant,
            m.gear_ratio,
            m.efficiency,
            m.coulomb_friction,
            m.viscous_friction,
            m.rotor_inertia,
            m.friction_smoothing
        )
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        let m = slf.get().inner;
        let kw = PyDict::new(slf.py());
        kw.set_item("resistance", m.resistance)?;
        kw.set_item("torque_constant", m.torque_constant)?;
        kw.set_item("back_emf_constant", m.back_emf_constant)?;
        kw.set_item("gear_ratio", m.gear_ratio)?;
        kw.set_item("efficiency", m.efficiency)?;
        kw.set_item("coulomb_friction", m.coulomb_friction)?;
        kw.set_item("viscous_friction", m.viscous_friction)?;
        kw.set_item("rotor_inertia", m.rotor_inertia)?;
        kw.set_item("friction_smoothing", m.friction_smoothing)?;
        reduce_kw(slf, kw)
    }
}

/// Wheel-ground contact parameters.
#[pyclass(name = "Contact", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PyContact {
    pub inner: Contact,
}

#[pymethods]
impl PyContact {
    #[new]
    #[pyo3(signature = (*, friction=None, slip_velocity=None, roller_damping=None, gravity=None))]
    fn new(
        friction: Option<&Bound<'_, PyAny>>,
        slip_velocity: Option<&Bound<'_, PyAny>>,
        roller_damping: Option<&Bound<'_, PyAny>>,
        gravity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = Contact::default();
        let inner = Contact {
            friction: scalar_or(friction, "friction", d.friction)?,
            slip_velocity: scalar_or(slip_velocity, "slip_velocity", d.slip_velocity)?,
            roller_damping: scalar_or(roller_damping, "roller_damping", d.roller_damping)?,
            gravity: scalar_or(gravity, "gravity", d.gravity)?,
        };
        core(inner.validate())?;
        Ok(Self { inner })
    }

    #[getter]
    fn friction(&self) -> f64 {
        self.inner.friction
    }
    #[getter]
    fn slip_velocity(&self) -> f64 {
        self.inner.slip_velocity
    }
    #[getter]
    fn roller_damping(&self) -> f64 {
        self.inner.roller_damping
    }
    #[getter]
    fn gravity(&self) -> f64 {
        self.inner.gravity
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let c = &self.inner;
        format!(
            "Contact(friction={}, slip_velocity={}, roller_damping={}, gravity={})",
            c.friction, c.slip_velocity, c.roller_damping, c.gravity
        )
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        let c = slf.get().inner;
        let kw = PyDict::new(slf.py());
        kw.set_item("friction", c.friction)?;
        kw.set_item("slip_velocity", c.slip_velocity)?;
        kw.set_item("roller_damping", c.roller_damping)?;
        kw.set_item("gravity", c.gravity)?;
        reduce_kw(slf, kw)
    }
}

/// Sensor configuration.
#[pyclass(name = "Sensors", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PySensors {
    pub inner: Sensors,
}

#[pymethods]
impl PySensors {
    #[new]
    #[pyo3(signature = (*, source=Given::Absent, tracker_noise=None, imu_noise=None,
        imu_bias=None, encoder_counts=None, speed_window=None, delay=None),
        text_signature = "(*, source='tracker', tracker_noise=None, imu_noise=None, \
        imu_bias=None, encoder_counts=None, speed_window=None, delay=None)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        source: Given<'_>,
        tracker_noise: Option<&Bound<'_, PyAny>>,
        imu_noise: Option<&Bound<'_, PyAny>>,
        imu_bias: Option<&Bound<'_, PyAny>>,
        encoder_counts: Option<&Bound<'_, PyAny>>,
        speed_window: Option<&Bound<'_, PyAny>>,
        delay: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = Sensors::default();
        let max = Sensors::MAX_PERIODS as u64;
        let counts = count_or(
            encoder_counts,
            "encoder_counts",
            u64::from(d.encoder_counts),
            u64::from(u32::MAX),
        )?;
        let inner = Sensors {
            source: core(
                source
                    .string(
                        "source",
                        "'tracker', 'odometry' or 'odometry_imu'",
                        "tracker",
                    )?
                    .parse::<PoseSource>(),
            )?,
            tracker_noise: scalar_or(tracker_noise, "tracker_noise", d.tracker_noise)?,
            imu_noise: scalar_or(imu_noise, "imu_noise", d.imu_noise)?,
            imu_bias: scalar_or(imu_bias, "imu_bias", d.imu_bias)?,
            encoder_counts: u32::try_from(counts).unwrap_or(u32::MAX),
            speed_window: count_or(speed_window, "speed_window", d.speed_window as u64, max)?
                as usize,
            delay: count_or(delay, "delay", 0, max)? as usize,
        };
        core(inner.validate())?;
        Ok(Self { inner })
    }

    /// Noise-free sensors without delay, 2^30 encoder counts per turn, one-period speed window.
    #[staticmethod]
    fn ideal() -> Self {
        Self {
            inner: Sensors::ideal(),
        }
    }

    #[getter]
    fn source(&self) -> &'static str {
        self.inner.source.name()
    }
    #[getter]
    fn tracker_noise(&self) -> f64 {
        self.inner.tracker_noise
    }
    #[getter]
    fn imu_noise(&self) -> f64 {
        self.inner.imu_noise
    }
    #[getter]
    fn imu_bias(&self) -> f64 {
        self.inner.imu_bias
    }
    #[getter]
    fn encoder_counts(&self) -> u32 {
        self.inner.encoder_counts
    }
    #[getter]
    fn speed_window(&self) -> usize {
        self.inner.speed_window
    }
    #[getter]
    fn delay(&self) -> usize {
        self.inner.delay
    }
    #[getter]
    fn encoder_step(&self) -> f64 {
        self.inner.encoder_step()
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "Sensors(source='{}', tracker_noise={}, imu_noise={}, imu_bias={}, encoder_counts={}, \
             speed_window={}, delay={})",
            s.source.name(),
            s.tracker_noise,
            s.imu_noise,
            s.imu_bias,
            s.encoder_counts,
            s.speed_window,
            s.delay
        )
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        let s = slf.get().inner;
        let kw = PyDict::new(slf.py());
        kw.set_item("source", s.source.name())?;
        kw.set_item("tracker_noise", s.tracker_noise)?;
        kw.set_item("imu_noise", s.imu_noise)?;
        kw.set_item("imu_bias", s.imu_bias)?;
        kw.set_item("encoder_counts", s.encoder_counts)?;
        kw.set_item("speed_window", s.speed_window)?;
        kw.set_item("delay", s.delay)?;
        reduce_kw(slf, kw)
    }
}

/// Multipliers of the true plant's parameters (1 = nominal).
#[pyclass(name = "Multipliers", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PyMultipliers {
    pub inner: Multipliers,
}

#[pymethods]
impl PyMultipliers {
    #[new]
    #[pyo3(signature = (*, mass=Given::Absent, yaw_inertia=Given::Absent, wheel_inertia=Given::Absent, rotor_inertia=Given::Absent, contact_friction=Given::Absent, roller_damping=Given::Absent, resistance=Given::Absent, torque_constant=Given::Absent, back_emf_constant=Given::Absent, motor_friction=Given::Absent, efficiency=Given::Absent),
        text_signature = "(*, mass=1.0, yaw_inertia=1.0, wheel_inertia=1.0, rotor_inertia=1.0, contact_friction=1.0, roller_damping=1.0, resistance=1.0, torque_constant=1.0, back_emf_constant=1.0, motor_friction=1.0, efficiency=1.0)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        mass: Given<'_>,
        yaw_inertia: Given<'_>,
        wheel_inertia: Given<'_>,
        rotor_inertia: Given<'_>,
        contact_friction: Given<'_>,
        roller_damping: Given<'_>,
        resistance: Given<'_>,
        torque_constant: Given<'_>,
        back_emf_constant: Given<'_>,
        motor_friction: Given<'_>,
        efficiency: Given<'_>,
    ) -> PyResult<Self> {
        let inner = Multipliers {
            mass: mass.scalar("mass", 1.0)?,
            yaw_inertia: yaw_inertia.scalar("yaw_inertia", 1.0)?,
            wheel_inertia: wheel_inertia.scalar("wheel_inertia", 1.0)?,
            rotor_inertia: rotor_inertia.scalar("rotor_inertia", 1.0)?,
            contact_friction: contact_friction.scalar("contact_friction", 1.0)?,
            roller_damping: roller_damping.scalar("roller_damping", 1.0)?,
            resistance: resistance.scalar("resistance", 1.0)?,
            torque_constant: torque_constant.scalar("torque_constant", 1.0)?,
            back_emf_constant: back_emf_constant.scalar("back_emf_constant", 1.0)?,
            motor_friction: motor_friction.scalar("motor_friction", 1.0)?,
            efficiency: efficiency.scalar("efficiency", 1.0)?,
        };
        core(inner.validate())?;
        Ok(Self { inner })
    }

    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass
    }
    #[getter]
    fn yaw_inertia(&self) -> f64 {
        self.inner.yaw_inertia
    }
    #[getter]
    fn wheel_inertia(&self) -> f64 {
        self.inner.wheel_inertia
    }
    #[getter]
    fn rotor_inertia(&self) -> f64 {
        self.inner.rotor_inertia
    }
    #[getter]
    fn contact_friction(&self) -> f64 {
        self.inner.contact_friction
    }
    #[getter]
    fn roller_damping(&self) -> f64 {
        self.inner.roller_damping
    }
    #[getter]
    fn resistance(&self) -> f64 {
        self.inner.resistance
    }
    #[getter]
    fn torque_constant(&self) -> f64 {
        self.inner.torque_constant
    }
    #[getter]
    fn back_emf_constant(&self) -> f64 {
        self.inner.back_emf_constant
    }
    #[getter]
    fn motor_friction(&self) -> f64 {
        self.inner.motor_friction
    }
    #[getter]
    fn efficiency(&self) -> f64 {
        self.inner.efficiency
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!("Multipliers(mass={}, yaw_inertia={}, wheel_inertia={}, rotor_inertia={}, contact_friction={}, roller_damping={}, resistance={}, torque_constant={}, back_emf_constant={}, motor_friction={}, efficiency={})", m.mass, m.yaw_inertia, m.wheel_inertia, m.rotor_inertia, m.contact_friction, m.roller_damping, m.resistance, m.torque_constant, m.back_emf_constant, m.motor_friction, m.efficiency)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        let m = slf.get().inner;
        let kw = PyDict::new(slf.py());
        kw.set_item("mass", m.mass)?;
        kw.set_item("yaw_inertia", m.yaw_inertia)?;
        kw.set_item("wheel_inertia", m.wheel_inertia)?;
        kw.set_item("rotor_inertia", m.rotor_inertia)?;
        kw.set_item("contact_friction", m.contact_friction)?;
        kw.set_item("roller_damping", m.roller_damping)?;
        kw.set_item("resistance", m.resistance)?;
        kw.set_item("torque_constant", m.torque_constant)?;
        kw.set_item("back_emf_constant", m.back_emf_constant)?;
        kw.set_item("motor_friction", m.motor_friction)?;
        kw.set_item("efficiency", m.efficiency)?;
        reduce_kw(slf, kw)
    }
}

/// The wheel-level plant (docs/plant.md).
#[pyclass(name = "WheeledPlant", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyWheeledPlant {
    pub inner: WheeledPlant,
}

impl Wraps for PyWheeledPlant {
    type Inner = WheeledPlant;
    const WHAT: &'static str = "a WheeledPlant";
    fn inner(&self) -> &WheeledPlant {
        &self.inner
    }
}

fn arr4<'py>(py: Python<'py>, v: &[f64; 4]) -> Bound<'py, PyArray1<f64>> {
    array(py, v)
}

plant_class!(PyWheeledPlant {
    #[new]
    #[pyo3(signature = (robot=None, *, dt=Real::of(adrc_core::ControllerOptions::DEFAULT_DT),
        motor=None, contact=None, sensors=None, multipliers=None,
        battery_voltage=None, friction_compensation=Flag::of(true), substeps=None, seed=None),
        text_signature = "(robot=None, *, dt=0.001, motor=None, contact=None, sensors=None, \
        multipliers=None, battery_voltage=12.0, friction_compensation=True, substeps=10, \
        seed=0)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        robot: Option<Obj<PyRobot, n::robot>>,
        dt: Real<n::dt>,
        motor: Option<Obj<PyMotor, n::motor>>,
        contact: Option<Obj<PyContact, n::contact>>,
        sensors: Option<Obj<PySensors, n::sensors>>,
        multipliers: Option<Obj<PyMultipliers, n::multipliers>>,
        battery_voltage: Option<Real<n::battery_voltage>>,
        friction_compensation: Flag<n::friction_compensation>,
        substeps: Option<Count<n::substeps>>,
        seed: Option<Count<n::seed>>,
    ) -> PyResult<Self> {
        let robot = robot.map_or_else(Robot::paper, |r| r.0);
        let d = WheeledPlantConfig::default();
        let config = WheeledPlantConfig {
            motor: motor.map_or(d.motor, |m| m.0),
            contact: contact.map_or(d.contact, |c| c.0),
            sensors: sensors.map_or(d.sensors, |s| s.0),
            multipliers: multipliers.map_or(d.multipliers, |m| m.0),
            battery_voltage: battery_voltage.map_or(d.battery_voltage, |v| v.0),
            friction_compensation: friction_compensation.0,
            substeps: substeps.map_or(d.substeps, |s| usize::try_from(s.0).unwrap_or(usize::MAX)),
            seed: seed.map_or(d.seed, |s| s.0),
        };
        let inner = core(WheeledPlant::new(&robot, config, dt.0))?;
        Ok(Self { inner })
    }

    /// One control period with the four armature voltages (V) held, clipped to the battery.
    fn advance_voltages(&mut self, voltages: Vec4<n::voltages>) {
        self.inner.advance_voltages(&voltages.0);
    }

    #[getter]
    fn motor(&self) -> PyMotor {
        PyMotor {
            inner: self.inner.config().motor,
        }
    }
    #[getter]
    fn true_motor(&self) -> PyMotor {
        PyMotor {
            inner: *self.inner.true_motor(),
        }
    }
    #[getter]
    fn contact(&self) -> PyContact {
        PyContact {
            inner: self.inner.config().contact,
        }
    }
    #[getter]
    fn sensors(&self) -> PySensors {
        PySensors {
            inner: self.inner.config().sensors,
        }
    }
    #[getter]
    fn multipliers(&self) -> PyMultipliers {
        PyMultipliers {
            inner: self.inner.config().multipliers,
        }
    }
    #[getter]
    fn battery_voltage(&self) -> f64 {
        self.inner.config().battery_voltage
    }
    #[getter]
    fn friction_compensation(&self) -> bool {
        self.inner.config().friction_compensation
    }
    #[getter]
    fn substeps(&self) -> usize {
        self.inner.config().substeps
    }
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.config().seed
    }
    #[getter]
    fn wheel_angle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.wheel_angles())
    }
    #[getter]
    fn wheel_rate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.wheel_rates())
    }
    #[getter]
    fn encoder_angle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.sensors().encoder_angles())
    }
    #[getter]
    fn encoder_counts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_slice(py, &self.inner.sensors().counts())
    }
    #[getter]
    fn wheel_speed_estimate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.sensors().wheel_speed())
    }
    #[getter]
    fn odometry<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.sensors().odometry().as_slice())
    }
    #[getter]
    fn slip<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.slip())
    }
    #[getter]
    fn wheel_voltage<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = self.inner.wheel_signals().unwrap_or_default();
        arr4(py, &s.voltage)
    }
    #[getter]
    fn wheel_current<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = self.inner.wheel_signals().unwrap_or_default();
        arr4(py, &s.current)
    }
    #[getter]
    fn wheel_slip<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = self.inner.wheel_signals().unwrap_or_default();
        arr4(py, &s.slip)
    }
    #[getter]
    fn top_speed(&self) -> f64 {
        self.inner.top_speed()
    }
    #[getter]
    fn slip_acceleration(&self) -> f64 {
        self.inner.slip_acceleration()
    }
    #[getter]
    fn traction_limit(&self) -> f64 {
        self.inner.traction_limit()
    }
    #[getter]
    fn equivalent_inertia<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.equivalent_model().inertia.as_slice())
    }
    #[getter]
    fn equivalent_friction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.equivalent_model().friction.as_slice())
    }
    #[getter]
    fn effective_wheel_inertia(&self) -> f64 {
        self.inner.equivalent_model().wheel_inertia
    }
    #[getter]
    fn lag_inertia(&self) -> f64 {
        self.inner.equivalent_model().lag_inertia
    }

    fn __repr__(&self) -> String {
        let c = self.inner.config();
        format!(
            "WheeledPlant(dt={}, battery_voltage={}, substeps={}, seed={}, source='{}')",
            self.inner.dt(),
            c.battery_voltage,
            c.substeps,
            c.seed,
            c.sensors.source.name()
        )
    }
});
