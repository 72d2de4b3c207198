//! `Motor`, `Contact`, `Sensors`, `Multipliers` and the wheel-level `WheeledPlant`.

use adrc_core::{
    Contact, Motor, MotorDatasheet, Multipliers, Plant, PoseSource, Robot, Sensors,
    WheeledIntegrator, WheeledPlant, WheeledPlantConfig,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{n, Count, Flag, Obj, Real, Text, Vec4};
use crate::convert::{array, count_or};
use crate::errors::core;
use crate::pickle::{fields_repr_reduce, reduce_kw};
use crate::plant::plant_class;
use crate::types::PyRobot;
use adrc_core::error::signal;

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
        resistance: Option<Real<n::resistance>>,
        torque_constant: Option<Real<n::torque_constant>>,
        back_emf_constant: Option<Real<n::back_emf_constant>>,
        gear_ratio: Option<Real<n::gear_ratio>>,
        efficiency: Option<Real<n::efficiency>>,
        coulomb_friction: Option<Real<n::coulomb_friction>>,
        viscous_friction: Option<Real<n::viscous_friction>>,
        rotor_inertia: Option<Real<n::rotor_inertia>>,
        friction_smoothing: Option<Real<n::friction_smoothing>>,
    ) -> PyResult<Self> {
        let d = Motor::default();
        let inner = Motor {
            resistance: resistance.map_or(d.resistance, |v| v.0),
            torque_constant: torque_constant.map_or(d.torque_constant, |v| v.0),
            back_emf_constant: back_emf_constant.map_or(d.back_emf_constant, |v| v.0),
            gear_ratio: gear_ratio.map_or(d.gear_ratio, |v| v.0),
            efficiency: efficiency.map_or(d.efficiency, |v| v.0),
            coulomb_friction: coulomb_friction.map_or(d.coulomb_friction, |v| v.0),
            viscous_friction: viscous_friction.map_or(d.viscous_friction, |v| v.0),
            rotor_inertia: rotor_inertia.map_or(d.rotor_inertia, |v| v.0),
            friction_smoothing: friction_smoothing.map_or(d.friction_smoothing, |v| v.0),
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
        voltage: Option<Real<n::voltage>>,
        no_load_speed: Option<Real<n::no_load_speed>>,
        no_load_current: Option<Real<n::no_load_current>>,
        stall_current: Option<Real<n::stall_current>>,
        stall_torque: Option<Real<n::stall_torque>>,
        gear_ratio: Option<Real<n::gear_ratio>>,
        efficiency: Option<Real<n::efficiency>>,
        viscous_fraction: Option<Real<n::viscous_fraction>>,
        rotor_inertia: Option<Real<n::rotor_inertia>>,
        friction_smoothing: Option<Real<n::friction_smoothing>>,
    ) -> PyResult<Self> {
        let d = MotorDatasheet::DEFAULT;
        let sheet = MotorDatasheet {
            voltage: voltage.map_or(d.voltage, |v| v.0),
            no_load_speed: no_load_speed.map_or(d.no_load_speed, |v| v.0),
            no_load_current: no_load_current.map_or(d.no_load_current, |v| v.0),
            stall_current: stall_current.map_or(d.stall_current, |v| v.0),
            stall_torque: stall_torque.map_or(d.stall_torque, |v| v.0),
            gear_ratio: gear_ratio.map_or(d.gear_ratio, |v| v.0),
            efficiency: efficiency.map_or(d.efficiency, |v| v.0),
            viscous_fraction: viscous_fraction.map_or(d.viscous_fraction, |v| v.0),
            rotor_inertia: rotor_inertia.map_or(d.rotor_inertia, |v| v.0),
        };
        let mut inner = core(sheet.motor())?;
        inner.friction_smoothing =
            friction_smoothing.map_or(Motor::DEFAULT_FRICTION_SMOOTHING, |v| v.0);
        core(inner.validate())?;
        Ok(Self { inner })
    }

    /// Armature resistance R (ohm).
    #[getter]
    fn resistance(&self) -> f64 {
        self.inner.resistance
    }
    /// Torque constant Kt (N m/A).
    #[getter]
    fn torque_constant(&self) -> f64 {
        self.inner.torque_constant
    }
    /// Back-EMF constant Ke (V s/rad).
    #[getter]
    fn back_emf_constant(&self) -> f64 {
        self.inner.back_emf_constant
    }
    /// Gear ratio G (dimensionless).
    #[getter]
    fn gear_ratio(&self) -> f64 {
        self.inner.gear_ratio
    }
    /// Gearbox efficiency eta (dimensionless).
    #[getter]
    fn efficiency(&self) -> f64 {
        self.inner.efficiency
    }
    /// Coulomb friction tau_c (N m), motor shaft.
    #[getter]
    fn coulomb_friction(&self) -> f64 {
        self.inner.coulomb_friction
    }
    /// Viscous friction b (N m s/rad), motor shaft.
    #[getter]
    fn viscous_friction(&self) -> f64 {
        self.inner.viscous_friction
    }
    /// Rotor inertia J_r (kg m^2), motor shaft.
    #[getter]
    fn rotor_inertia(&self) -> f64 {
        self.inner.rotor_inertia
    }
    /// Friction smoothing speed w_eps (rad/s), motor shaft.
    #[getter]
    fn friction_smoothing(&self) -> f64 {
        self.inner.friction_smoothing
    }
    /// eta G^2 J_r (kg m^2): the rotor's inertia seen at the wheel.
    #[getter]
    fn reflected_inertia(&self) -> f64 {
        self.inner.reflected_inertia()
    }

    /// Steady no-load wheel rate (rad/s) at `voltage` (V).
    fn no_load_wheel_rate(&self, voltage: Real<n::voltage>) -> PyResult<f64> {
        Ok(self
            .inner
            .no_load_wheel_rate(core(signal("voltage", voltage.0))?))
    }
    /// Wheel torque at stall (N m) at `voltage` (V).
    fn stall_wheel_torque(&self, voltage: Real<n::voltage>) -> PyResult<f64> {
        Ok(self
            .inner
            .stall_wheel_torque(core(signal("voltage", voltage.0))?))
    }
    /// (wheel torque (N m), current (A)) at `voltage` (V) and wheel rate `wheel_rate` (rad/s).
    fn wheel_torque(
        &self,
        voltage: Real<n::voltage>,
        wheel_rate: Real<n::wheel_rate>,
    ) -> PyResult<(f64, f64)> {
        let v = core(signal("voltage", voltage.0))?;
        let w = core(signal("wheel_rate", wheel_rate.0))?;
        Ok(self.inner.wheel_torque(v, w))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        self.fields_repr()
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        Self::fields_reduce(slf)
    }
}

fields_repr_reduce!(PyMotor, "Motor";
    resistance, torque_constant, back_emf_constant, gear_ratio, efficiency, coulomb_friction,
    viscous_friction, rotor_inertia, friction_smoothing,
);

/// Wheel-ground contact parameters.
#[pyclass(name = "Contact", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PyContact {
    pub inner: Contact,
}

#[pymethods]
impl PyContact {
    #[new]
    #[pyo3(signature = (*, friction=None, slip_velocity=None, roller_damping=None, gravity=None,
        rolling_resistance=None, roller_resistance=None, breakaway=None, stribeck_velocity=None,
        presliding=None, rollers=None, ripple=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        friction: Option<Real<n::friction>>,
        slip_velocity: Option<Real<n::slip_velocity>>,
        roller_damping: Option<Real<n::roller_damping>>,
        gravity: Option<Real<n::gravity>>,
        rolling_resistance: Option<Real<n::rolling_resistance>>,
        roller_resistance: Option<Real<n::roller_resistance>>,
        breakaway: Option<Real<n::breakaway>>,
        stribeck_velocity: Option<Real<n::stribeck_velocity>>,
        presliding: Option<Real<n::presliding>>,
        rollers: Option<Count<n::rollers>>,
        ripple: Option<Real<n::ripple>>,
    ) -> PyResult<Self> {
        let d = Contact::default();
        let inner = Contact {
            friction: friction.map_or(d.friction, |v| v.0),
            slip_velocity: slip_velocity.map_or(d.slip_velocity, |v| v.0),
            roller_damping: roller_damping.map_or(d.roller_damping, |v| v.0),
            gravity: gravity.map_or(d.gravity, |v| v.0),
            rolling_resistance: rolling_resistance.map_or(d.rolling_resistance, |v| v.0),
            roller_resistance: roller_resistance.map_or(d.roller_resistance, |v| v.0),
            breakaway: breakaway.map_or(d.breakaway, |v| v.0),
            stribeck_velocity: stribeck_velocity.map_or(d.stribeck_velocity, |v| v.0),
            presliding: presliding.map_or(d.presliding, |v| v.0),
            rollers: rollers.map_or(d.rollers, |v| u32::try_from(v.0).unwrap_or(u32::MAX)),
            ripple: ripple.map_or(d.ripple, |v| v.0),
        };
        core(inner.validate())?;
        Ok(Self { inner })
    }

    /// Contact friction coefficient mu_c (dimensionless).
    #[getter]
    fn friction(&self) -> f64 {
        self.inner.friction
    }
    /// Slip-velocity smoothing v_eps (m/s).
    #[getter]
    fn slip_velocity(&self) -> f64 {
        self.inner.slip_velocity
    }
    /// Roller damping c_r (N s/m).
    #[getter]
    fn roller_damping(&self) -> f64 {
        self.inner.roller_damping
    }
    /// Gravity g (m/s^2).
    #[getter]
    fn gravity(&self) -> f64 {
        self.inner.gravity
    }
    /// Rolling-resistance coefficient c_w of the wheels (N/N).
    #[getter]
    fn rolling_resistance(&self) -> f64 {
        self.inner.rolling_resistance
    }
    /// Rolling-resistance coefficient c_n of the passive rollers (N/N).
    #[getter]
    fn roller_resistance(&self) -> f64 {
        self.inner.roller_resistance
    }
    /// Breakaway ratio b: static over rolling resistance (dimensionless).
    #[getter]
    fn breakaway(&self) -> f64 {
        self.inner.breakaway
    }
    /// Stribeck velocity v_s of the rolling resistance (m/s).
    #[getter]
    fn stribeck_velocity(&self) -> f64 {
        self.inner.stribeck_velocity
    }
    /// Pre-rolling (presliding) distance x_0 of the LuGre rolling resistance (m).
    #[getter]
    fn presliding(&self) -> f64 {
        self.inner.presliding
    }
    /// Rollers per wheel n_r (the ripple repeats n_r times per wheel turn).
    #[getter]
    fn rollers(&self) -> u32 {
        self.inner.rollers
    }
    /// Ripple amplitude a of the rolling radius (fraction of r).
    #[getter]
    fn ripple(&self) -> f64 {
        self.inner.ripple
    }

    /// The contact of the first model: no rolling resistance, no ripple.
    #[staticmethod]
    fn ideal_rollers() -> Self {
        Self {
            inner: Contact::ideal_rollers(),
        }
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        self.fields_repr()
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        Self::fields_reduce(slf)
    }
}

fields_repr_reduce!(PyContact, "Contact";
    friction, slip_velocity, roller_damping, gravity, rolling_resistance, roller_resistance,
    breakaway, stribeck_velocity, presliding, rollers, ripple,
);

/// Sensor configuration.
#[pyclass(name = "Sensors", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PySensors {
    pub inner: Sensors,
}

#[pymethods]
impl PySensors {
    #[new]
    #[pyo3(signature = (*, source=Text::of(Sensors::default().source.name().to_owned()), tracker_noise=None, imu_noise=None,
        imu_bias=None, encoder_counts=None, speed_window=None, delay=None),
        text_signature = "(*, source='odometry_imu', tracker_noise=None, imu_noise=None, \
        imu_bias=None, encoder_counts=None, speed_window=None, delay=None)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        source: Text<n::source>,
        tracker_noise: Option<Real<n::tracker_noise>>,
        imu_noise: Option<Real<n::imu_noise>>,
        imu_bias: Option<Real<n::imu_bias>>,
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
            source: core(source.0.parse::<PoseSource>())?,
            tracker_noise: tracker_noise.map_or(d.tracker_noise, |v| v.0),
            imu_noise: imu_noise.map_or(d.imu_noise, |v| v.0),
            imu_bias: imu_bias.map_or(d.imu_bias, |v| v.0),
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

    /// "tracker", "odometry" or "odometry_imu".
    #[getter]
    fn source(&self) -> &'static str {
        self.inner.source.name()
    }
    /// sigma of x and y (m).
    #[getter]
    fn tracker_noise(&self) -> f64 {
        self.inner.tracker_noise
    }
    /// sigma of the yaw (rad).
    #[getter]
    fn imu_noise(&self) -> f64 {
        self.inner.imu_noise
    }
    /// Yaw bias (rad).
    #[getter]
    fn imu_bias(&self) -> f64 {
        self.inner.imu_bias
    }
    /// Counts per wheel revolution.
    #[getter]
    fn encoder_counts(&self) -> u32 {
        self.inner.encoder_counts
    }
    /// Speed-estimate window (periods).
    #[getter]
    fn speed_window(&self) -> usize {
        self.inner.speed_window
    }
    /// Measurement delay (periods).
    #[getter]
    fn delay(&self) -> usize {
        self.inner.delay
    }
    /// Angle quantization step 2 pi / encoder_counts (rad).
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
    #[pyo3(signature = (*, mass=Real::of(1.0), yaw_inertia=Real::of(1.0), wheel_inertia=Real::of(1.0), rotor_inertia=Real::of(1.0),
        contact_friction=Real::of(1.0), roller_damping=Real::of(1.0), resistance=Real::of(1.0), torque_constant=Real::of(1.0),
        back_emf_constant=Real::of(1.0), motor_friction=Real::of(1.0), efficiency=Real::of(1.0),
        rolling_resistance=Real::of(1.0), ripple=Real::of(1.0)),
        text_signature = "(*, mass=1.0, yaw_inertia=1.0, wheel_inertia=1.0, rotor_inertia=1.0, contact_friction=1.0, roller_damping=1.0, resistance=1.0, torque_constant=1.0, back_emf_constant=1.0, motor_friction=1.0, efficiency=1.0, rolling_resistance=1.0, ripple=1.0)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        mass: Real<n::mass>,
        yaw_inertia: Real<n::yaw_inertia>,
        wheel_inertia: Real<n::wheel_inertia>,
        rotor_inertia: Real<n::rotor_inertia>,
        contact_friction: Real<n::contact_friction>,
        roller_damping: Real<n::roller_damping>,
        resistance: Real<n::resistance>,
        torque_constant: Real<n::torque_constant>,
        back_emf_constant: Real<n::back_emf_constant>,
        motor_friction: Real<n::motor_friction>,
        efficiency: Real<n::efficiency>,
        rolling_resistance: Real<n::rolling_resistance>,
        ripple: Real<n::ripple>,
    ) -> PyResult<Self> {
        let inner = Multipliers {
            rolling_resistance: rolling_resistance.0,
            ripple: ripple.0,
            mass: mass.0,
            yaw_inertia: yaw_inertia.0,
            wheel_inertia: wheel_inertia.0,
            rotor_inertia: rotor_inertia.0,
            contact_friction: contact_friction.0,
            roller_damping: roller_damping.0,
            resistance: resistance.0,
            torque_constant: torque_constant.0,
            back_emf_constant: back_emf_constant.0,
            motor_friction: motor_friction.0,
            efficiency: efficiency.0,
        };
        core(inner.validate())?;
        Ok(Self { inner })
    }

    /// Multiplier of the true mass (dimensionless, 1 = nominal).
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass
    }
    /// Multiplier of the true yaw inertia Ip (dimensionless, 1 = nominal).
    #[getter]
    fn yaw_inertia(&self) -> f64 {
        self.inner.yaw_inertia
    }
    /// Multiplier of the true wheel inertia Iw (dimensionless, 1 = nominal).
    #[getter]
    fn wheel_inertia(&self) -> f64 {
        self.inner.wheel_inertia
    }
    /// Multiplier of the true rotor inertia J_r (dimensionless, 1 = nominal).
    #[getter]
    fn rotor_inertia(&self) -> f64 {
        self.inner.rotor_inertia
    }
    /// Multiplier of the true contact friction mu_c (dimensionless, 1 = nominal).
    #[getter]
    fn contact_friction(&self) -> f64 {
        self.inner.contact_friction
    }
    /// Multiplier of the true roller damping c_r (dimensionless, 1 = nominal).
    #[getter]
    fn roller_damping(&self) -> f64 {
        self.inner.roller_damping
    }
    /// Multiplier of the true armature resistance R (dimensionless, 1 = nominal).
    #[getter]
    fn resistance(&self) -> f64 {
        self.inner.resistance
    }
    /// Multiplier of the true torque constant Kt (dimensionless, 1 = nominal).
    #[getter]
    fn torque_constant(&self) -> f64 {
        self.inner.torque_constant
    }
    /// Multiplier of the true back-EMF constant Ke (dimensionless, 1 = nominal).
    #[getter]
    fn back_emf_constant(&self) -> f64 {
        self.inner.back_emf_constant
    }
    /// Multiplier of the true motor friction (tau_c and b) (dimensionless, 1 = nominal).
    #[getter]
    fn motor_friction(&self) -> f64 {
        self.inner.motor_friction
    }
    /// Multiplier of the true gearbox efficiency eta (dimensionless, 1 = nominal).
    #[getter]
    fn efficiency(&self) -> f64 {
        self.inner.efficiency
    }
    /// Multiplier of the rolling resistance (dimensionless, 1 = nominal).
    #[getter]
    fn rolling_resistance(&self) -> f64 {
        self.inner.rolling_resistance
    }
    /// Multiplier of the roller ripple (dimensionless, 1 = nominal).
    #[getter]
    fn ripple(&self) -> f64 {
        self.inner.ripple
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        self.fields_repr()
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        Self::fields_reduce(slf)
    }
}

fields_repr_reduce!(PyMultipliers, "Multipliers";
    mass, yaw_inertia, wheel_inertia, rotor_inertia, contact_friction, roller_damping, resistance,
    torque_constant, back_emf_constant, motor_friction, efficiency, rolling_resistance, ripple,
);

/// The wheel-level plant (docs/plant.md).
#[pyclass(name = "WheeledPlant", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyWheeledPlant {
    pub inner: WheeledPlant,
}

fn arr4<'py>(py: Python<'py>, v: &[f64; 4]) -> Bound<'py, PyArray1<f64>> {
    array(py, v)
}

plant_class!(PyWheeledPlant {
    #[new]
    #[pyo3(signature = (robot=None, *, dt=Real::of(adrc_core::ControllerOptions::DEFAULT_DT),
        motor=None, contact=None, sensors=None, multipliers=None,
        battery_voltage=None, friction_compensation=Flag::of(true), compensation_fraction=None,
        integrator=None, substeps=None, seed=None),
        text_signature = "(robot=None, *, dt=0.001, motor=None, contact=None, sensors=None, \
        multipliers=None, battery_voltage=12.0, friction_compensation=True, \
        compensation_fraction=0.5, integrator='rosenbrock', substeps=None, seed=0)")]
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
        compensation_fraction: Option<Real<n::compensation_fraction>>,
        integrator: Option<Text<n::integrator>>,
        substeps: Option<Count<n::substeps>>,
        seed: Option<Count<n::seed>>,
    ) -> PyResult<Self> {
        let robot = robot.map_or_else(Robot::paper, |r| r.0);
        let d = WheeledPlantConfig::default();
        let integrator = match integrator {
            Some(t) => core(t.0.parse::<WheeledIntegrator>())?,
            None => d.integrator,
        };
        let config = WheeledPlantConfig {
            motor: motor.map_or(d.motor, |m| m.0),
            contact: contact.map_or(d.contact, |c| c.0),
            sensors: sensors.map_or(d.sensors, |s| s.0),
            multipliers: multipliers.map_or(d.multipliers, |m| m.0),
            battery_voltage: battery_voltage.map_or(d.battery_voltage, |v| v.0),
            friction_compensation: friction_compensation.0,
            compensation_fraction: compensation_fraction.map_or(d.compensation_fraction, |v| v.0),
            integrator,
            substeps: substeps.map_or(integrator.default_substeps(), |s| {
                usize::try_from(s.0).unwrap_or(usize::MAX)
            }),
            seed: seed.map_or(d.seed, |s| s.0),
        };
        let inner = core(WheeledPlant::new(&robot, config, dt.0))?;
        Ok(Self { inner })
    }

    /// One control period with the four armature voltages (V) held, clipped to the battery.
    fn advance_voltages(&mut self, voltages: Vec4<n::voltages>) {
        self.inner.advance_voltages(&voltages.0);
    }

    /// Nominal motor (the driver's model).
    #[getter]
    fn motor(&self) -> PyMotor {
        PyMotor {
            inner: self.inner.config().motor,
        }
    }
    /// The plant's motor: nominal times the multipliers.
    #[getter]
    fn true_motor(&self) -> PyMotor {
        PyMotor {
            inner: *self.inner.true_motor(),
        }
    }
    /// Nominal wheel-ground contact.
    #[getter]
    fn contact(&self) -> PyContact {
        PyContact {
            inner: self.inner.config().contact,
        }
    }
    /// Sensor configuration.
    #[getter]
    fn sensors(&self) -> PySensors {
        PySensors {
            inner: self.inner.config().sensors,
        }
    }
    /// Multipliers of the true plant's parameters (1 = nominal).
    #[getter]
    fn multipliers(&self) -> PyMultipliers {
        PyMultipliers {
            inner: self.inner.config().multipliers,
        }
    }
    /// V_b (V).
    #[getter]
    fn battery_voltage(&self) -> f64 {
        self.inner.config().battery_voltage
    }
    /// Whether the driver compensates the modelled motor friction.
    #[getter]
    fn friction_compensation(&self) -> bool {
        self.inner.config().friction_compensation
    }
    /// The compensated fraction f_c of the nominal motor friction.
    #[getter]
    fn compensation_fraction(&self) -> f64 {
        self.inner.config().compensation_fraction
    }
    /// The integrator: 'rosenbrock' (linearly implicit ROS2) or 'rk4'.
    #[getter]
    fn integrator(&self) -> &'static str {
        self.inner.config().integrator.name()
    }
    /// Sub-steps per control period.
    #[getter]
    fn substeps(&self) -> usize {
        self.inner.config().substeps
    }
    /// The controller's nominal Robot from this plant's no-slip equivalent model, computed from
    /// the nominal parameters (multipliers at 1): wheel_inertia = Iw + eta G^2 J_r + lag
    /// (kg m^2), friction = the equivalent viscous friction; mass, geometry, Ip unchanged.
    fn equivalent_robot(&self) -> PyResult<PyRobot> {
        Ok(PyRobot {
            inner: core(self.inner.equivalent_robot())?,
        })
    }
    /// Seed of the measurement noise.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.config().seed
    }
    /// True wheel angles (rad), shape (4,), order front_left, front_right, rear_left, rear_right.
    #[getter]
    fn wheel_angle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.wheel_angles())
    }
    /// True wheel rates (rad/s), shape (4,).
    #[getter]
    fn wheel_rate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.wheel_rates())
    }
    /// Quantized wheel angles counts * 2 pi / encoder_counts (rad), shape (4,).
    #[getter]
    fn encoder_angle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.sensors().encoder_angles())
    }
    /// Encoder counts floor(angle / step), shape (4,).
    #[getter]
    fn encoder_counts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_slice(py, &self.inner.sensors().counts())
    }
    /// The driver's wheel speed estimate (rad/s), shape (4,).
    #[getter]
    fn wheel_speed_estimate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.sensors().wheel_speed())
    }
    /// Dead-reckoned pose from the encoders (m, m, rad), whatever the pose source.
    #[getter]
    fn odometry<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.sensors().odometry().as_slice())
    }
    /// Current slip speed along each roller axis ((J nu)_i - r phi'_i) / sqrt 2 (m/s).
    #[getter]
    fn slip<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr4(py, &self.inner.slip())
    }
    /// Armature voltages of the last period (V), shape (4,).
    #[getter]
    fn wheel_voltage<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = self.inner.wheel_signals().unwrap_or_default();
        arr4(py, &s.voltage)
    }
    /// Armature currents, mean over the last period (A), shape (4,).
    #[getter]
    fn wheel_current<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = self.inner.wheel_signals().unwrap_or_default();
        arr4(py, &s.current)
    }
    /// Slip speeds, mean over the last period (m/s), shape (4,).
    #[getter]
    fn wheel_slip<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = self.inner.wheel_signals().unwrap_or_default();
        arr4(py, &s.slip)
    }
    /// Steady speed along x with all motors at the battery voltage (m/s).
    #[getter]
    fn top_speed(&self) -> f64 {
        self.inner.top_speed()
    }
    /// Largest acceleration along x or y without slip, mu_c g / sqrt 2 (m/s^2).
    #[getter]
    fn slip_acceleration(&self) -> f64 {
        self.inner.slip_acceleration()
    }
    /// mu_c N per wheel (N).
    #[getter]
    fn traction_limit(&self) -> f64 {
        self.inner.traction_limit()
    }
    /// No-slip equivalent M of eq. 9 (kg, kg, kg m^2): m + 4 I / r^2, Ip + 4 d^2 I / r^2 with I =
    /// Iw + eta G^2 J_r + the speed-estimate lag term (docs/plant.md, 5).
    #[getter]
    fn equivalent_inertia<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.equivalent_model().inertia.as_slice())
    }
    /// No-slip equivalent viscous friction, body frame (N s/m, N s/m, N m s/rad).
    #[getter]
    fn equivalent_friction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.equivalent_model().friction.as_slice())
    }
    /// Iw + eta G^2 J_r (kg m^2).
    #[getter]
    fn effective_wheel_inertia(&self) -> f64 {
        self.inner.equivalent_model().wheel_inertia
    }
    /// Apparent extra wheel inertia of the speed-estimate lag (kg m^2).
    #[getter]
    fn lag_inertia(&self) -> f64 {
        self.inner.equivalent_model().lag_inertia
    }

    fn __repr__(&self) -> String {
        let c = self.inner.config();
        format!(
            "WheeledPlant(dt={}, battery_voltage={}, integrator='{}', substeps={}, seed={}, \
             source='{}')",
            self.inner.dt(),
            c.battery_voltage,
            c.integrator.name(),
            c.substeps,
            c.seed,
            c.sensors.source.name()
        )
    }
});
