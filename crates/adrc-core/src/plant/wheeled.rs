//! A wheel-level plant of a Mecanum robot: rigid body in the plane with the world/body rotation,
//! four wheels with their own spin states, DC gear motors behind a voltage-limited driver,
//! friction-limited roller contact, and encoders / tracker / IMU sensors. See `docs/plant.md`.
//!
//! State (14): world pose `(x, y, theta)`, world velocity `(x', y', theta')`, wheel angles
//! `phi_i` and wheel rates `phi'_i`. Per control period the driver turns the world-frame
//! generalized force into four voltages (allocation, inverse motor model, battery limit), which are
//! held while RK4 integrates `substeps` sub-steps.

use nalgebra::Vector3;

use super::contact::{Contact, Resistance, WheelGeometry};
use super::motor::{Motor, MotorCoefficients};
use super::sensors::{SensorState, Sensors};
use super::{Plant, WheelSignals};
use crate::error::{period, positive, within, AdrcError, Result};
use crate::model::kinematics::{body_to_world, world_to_body, Kinematics};
use crate::model::Robot;
use crate::num::smooth_sign;

/// Multipliers on the true plant's parameters (1 = nominal), for robustness runs. The motor
/// driver's inverse model and the controller keep the nominal values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Multipliers {
    /// Robot mass m (also scales the normal loads).
    pub mass: f64,
    /// Platform yaw inertia Ip.
    pub yaw_inertia: f64,
    /// Wheel spin inertia Iw.
    pub wheel_inertia: f64,
    /// Motor rotor inertia J_r.
    pub rotor_inertia: f64,
    /// Contact friction coefficient mu_c.
    pub contact_friction: f64,
    /// Roller damping c_r.
    pub roller_damping: f64,
    /// Armature resistance R.
    pub resistance: f64,
    /// Torque constant Kt.
    pub torque_constant: f64,
    /// Back-EMF constant Ke.
    pub back_emf_constant: f64,
    /// Motor Coulomb and viscous friction.
    pub motor_friction: f64,
    /// Gearbox efficiency eta (the product must stay <= 1).
    pub efficiency: f64,
    /// Rolling resistance of the wheels and of the rollers (c_w and c_n together).
    pub rolling_resistance: f64,
    /// Roller ripple amplitude (the product must stay below `Contact::MAX_RIPPLE`).
    pub ripple: f64,
}

impl Default for Multipliers {
    fn default() -> Self {
        Self {
            mass: 1.0,
            yaw_inertia: 1.0,
            wheel_inertia: 1.0,
            rotor_inertia: 1.0,
            contact_friction: 1.0,
            roller_damping: 1.0,
            resistance: 1.0,
            torque_constant: 1.0,
            back_emf_constant: 1.0,
            motor_friction: 1.0,
            efficiency: 1.0,
            rolling_resistance: 1.0,
            ripple: 1.0,
        }
    }
}

impl Multipliers {
    /// Every multiplier finite and > 0.
    ///
    /// # Errors
    /// [`AdrcError::NonPositive`] or [`AdrcError::NonFinite`] naming the field.
    pub fn validate(&self) -> Result<()> {
        for (name, x) in [
            ("mass", self.mass),
            ("yaw_inertia", self.yaw_inertia),
            ("wheel_inertia", self.wheel_inertia),
            ("rotor_inertia", self.rotor_inertia),
            ("contact_friction", self.contact_friction),
            ("roller_damping", self.roller_damping),
            ("resistance", self.resistance),
            ("torque_constant", self.torque_constant),
            ("back_emf_constant", self.back_emf_constant),
            ("motor_friction", self.motor_friction),
            ("efficiency", self.efficiency),
            ("rolling_resistance", self.rolling_resistance),
            ("ripple", self.ripple),
        ] {
            positive(name, x)?;
        }
        Ok(())
    }
}

/// Configuration of [`WheeledPlant`] besides the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheeledPlantConfig {
    /// Nominal motor (the driver's model; the plant's motors are this times the multipliers).
    pub motor: Motor,
    /// Wheel-ground contact.
    pub contact: Contact,
    /// Sensors.
    pub sensors: Sensors,
    /// Multipliers of the true parameters.
    pub multipliers: Multipliers,
    /// Battery voltage V_b (V): armature voltages are clipped to [-V_b, V_b].
    pub battery_voltage: f64,
    /// The driver adds (a fraction of) the nominal motor friction to the current demand.
    pub friction_compensation: bool,
    /// The fraction f_c in [0, 1] of the nominal motor friction the driver compensates when
    /// `friction_compensation` is on (`docs/plant.md`, 2.2).
    pub compensation_fraction: f64,
    /// RK4 sub-steps per control period (>= 1).
    pub substeps: usize,
    /// Seed of the sensor noise.
    pub seed: u64,
}

impl WheeledPlantConfig {
    /// Default battery: 12 V, the motors' rated voltage.
    pub const DEFAULT_BATTERY_VOLTAGE: f64 = 12.0;
    /// Default sub-steps: 10 (0.1 ms at 1 kHz).
    pub const DEFAULT_SUBSTEPS: usize = 10;
    /// Largest RK4 step times the stiffest rate of the model (RK4's real-axis limit is 2.785).
    pub const MAX_STIFFNESS_STEP: f64 = 2.5;
    /// Default compensated friction fraction: 0.5, the lowest true/nominal motor-friction ratio
    /// of the Monte-Carlo range (+-50 %): the driver never compensates more friction than the
    /// least-friction motor has (`docs/heading-loss.md`).
    pub const DEFAULT_COMPENSATION_FRACTION: f64 = 0.5;

    /// The compensated fraction in effect: `compensation_fraction`, or 0 with compensation off.
    pub fn compensation(&self) -> f64 {
        if self.friction_compensation {
            self.compensation_fraction
        } else {
            0.0
        }
    }
}

impl Default for WheeledPlantConfig {
    fn default() -> Self {
        Self {
            motor: Motor::default(),
            contact: Contact::default(),
            sensors: Sensors::default(),
            multipliers: Multipliers::default(),
            battery_voltage: Self::DEFAULT_BATTERY_VOLTAGE,
            friction_compensation: true,
            compensation_fraction: Self::DEFAULT_COMPENSATION_FRACTION,
            substeps: Self::DEFAULT_SUBSTEPS,
            seed: 0,
        }
    }
}

/// The no-slip equivalent of the wheeled plant as the model of eq. 9 (`docs/plant.md`, 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquivalentModel {
    /// Effective wheel spin inertia `Iw + eta G² J_r` (kg m²), true parameters.
    pub wheel_inertia: f64,
    /// Apparent extra wheel inertia of the speed-estimate lag, `c_emf (W + 1) dt / 2` (kg m²).
    pub lag_inertia: f64,
    /// `diag(m + 4 I / r², m + 4 I / r², Ip + 4 d² I / r²)` with `I = wheel_inertia +
    /// lag_inertia` (kg, kg, kg m²).
    pub inertia: Vector3<f64>,
    /// Body-frame viscous friction: rollers `(0, 8 c_r, 8 c_r d1²)`, plus the share the driver
    /// leaves uncompensated of the motors' viscous friction, `(1 - f_c) 4 eta G² b / r² (1, 1,
    /// d²)`. The rolling resistance (Coulomb-like) is not in it.
    pub friction: Vector3<f64>,
}

/// Parameters of the true plant (nominal times multipliers).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Truth {
    m: f64,
    ip: f64,
    iw: f64,
    motor: Motor,
    coefficients: MotorCoefficients,
    traction: f64,
    v_eps: f64,
    c_r: f64,
    inv_m: f64,
    inv_ip: f64,
    inv_iw: f64,
    inv_v_eps: f64,
    /// Rolling resistance of the wheel (force at the rim) and of the free rollers.
    wheel_rolling: Resistance,
    roller_rolling: Resistance,
    rolling: bool,
    /// Ripple amplitude a and rollers per wheel n_r.
    ripple: f64,
    rollers: f64,
}

/// Per-wheel outputs of one evaluation of the dynamics.
#[derive(Debug, Clone, Copy, Default)]
struct Aux {
    current: [f64; 4],
    slip: [f64; 4],
}

/// Pose, velocity, wheel angles and rates (14), then the rolling resistances of the wheels
/// (14..18) and of the rollers (18..22).
type State = [f64; 22];

#[inline]
fn axpy(x: &State, a: f64, k: &State) -> State {
    let mut out = *x;
    for (o, v) in out.iter_mut().zip(k.iter()) {
        *o += a * v;
    }
    out
}

/// The wheel-level plant (`docs/plant.md`).
#[derive(Debug, Clone, PartialEq)]
pub struct WheeledPlant {
    robot: Robot,
    kin: Kinematics,
    geo: WheelGeometry,
    config: WheeledPlantConfig,
    dt: f64,
    /// Control periods since the last reset: the clock.
    k: u64,
    h: f64,
    truth: Truth,
    m_nom: Vector3<f64>,
    mu_nom: Vector3<f64>,
    x: State,
    sensors: SensorState,
    signals: WheelSignals,
}

impl WheeledPlant {
    /// A plant of `robot` (the nominal model: geometry, m, Ip, Iw; its M and mu define the
    /// lumped disturbance) for control period `dt` (s), at rest at the origin.
    ///
    /// # Errors
    /// `dt` or `battery_voltage` not finite and positive, `substeps` zero or too few for the
    /// stiffness of the contact and motor friction laws, or any invalid motor, contact, sensor
    /// or multiplier parameter (the error names it).
    pub fn new(robot: &Robot, config: WheeledPlantConfig, dt: f64) -> Result<Self> {
        period("dt", dt)?;
        positive("battery_voltage", config.battery_voltage)?;
        config.motor.validate()?;
        config.contact.validate()?;
        config.multipliers.validate()?;
        super::substeps(config.substeps)?;
        within(
            "compensation_fraction",
            config.compensation_fraction,
            0.0,
            1.0,
            "",
        )?;
        let k = &config.multipliers;
        let nominal = &config.motor;
        let motor = Motor {
            resistance: nominal.resistance * k.resistance,
            torque_constant: nominal.torque_constant * k.torque_constant,
            back_emf_constant: nominal.back_emf_constant * k.back_emf_constant,
            efficiency: nominal.efficiency * k.efficiency,
            coulomb_friction: nominal.coulomb_friction * k.motor_friction,
            viscous_friction: nominal.viscous_friction * k.motor_friction,
            rotor_inertia: nominal.rotor_inertia * k.rotor_inertia,
            ..*nominal
        };
        if motor.efficiency > 1.0 {
            return Err(AdrcError::OutOfRange {
                name: "efficiency",
                expected: format!(
                    "<= 1 / motor efficiency = {} (multiplier)",
                    1.0 / nominal.efficiency
                ),
                value: k.efficiency,
            });
        }
        let m = robot.mass() * k.mass;
        let c = &config.contact;
        let ip = robot.platform_inertia() * k.yaw_inertia;
        let iw = robot.wheel_inertia() * k.wheel_inertia + motor.reflected_inertia();
        let ripple = c.ripple * k.ripple;
        if ripple >= Contact::MAX_RIPPLE {
            return Err(AdrcError::OutOfRange {
                name: "ripple",
                expected: format!(
                    "< {} / contact ripple = {} (multiplier)",
                    Contact::MAX_RIPPLE,
                    Contact::MAX_RIPPLE / c.ripple
                ),
                value: k.ripple,
            });
        }
        let load = m * c.gravity / 4.0;
        // Mass carried by one wheel's rolling (its share of the body plus the wheel's own spin
        // inertia at the rim) and by one roller set (the body share): the micro-damping.
        let r2 = robot.wheel_radius() * robot.wheel_radius();
        let wheel_rolling = Resistance::new(
            c.rolling_resistance * k.rolling_resistance * load,
            c,
            m / 4.0 + iw / r2,
        );
        let roller_rolling = Resistance::new(
            c.roller_resistance * k.rolling_resistance * load,
            c,
            m / 4.0,
        );
        let truth = Truth {
            m,
            ip,
            iw,
            motor,
            coefficients: motor.coefficients(),
            traction: c.friction * k.contact_friction * m * c.gravity / 4.0,
            v_eps: c.slip_velocity,
            c_r: c.roller_damping * k.roller_damping,
            inv_m: 1.0 / m,
            inv_ip: 1.0 / ip,
            inv_iw: 1.0 / iw,
            inv_v_eps: 1.0 / c.slip_velocity,
            wheel_rolling,
            roller_rolling,
            rolling: c.has_rolling_resistance(),
            ripple,
            rollers: f64::from(c.rollers),
        };
        let h = dt / config.substeps as f64;
        let rate = Self::stiffest_rate(robot, &truth);
        if rate * h > WheeledPlantConfig::MAX_STIFFNESS_STEP {
            let need = (rate * dt / WheeledPlantConfig::MAX_STIFFNESS_STEP).ceil();
            return Err(AdrcError::OutOfRange {
                name: "substeps",
                expected: format!(
                    ">= {need} for the stiffest rate of this contact and friction ({rate:.0} 1/s; \
                     or raise slip_velocity or friction_smoothing)"
                ),
                value: config.substeps as f64,
            });
        }
        let sensors = SensorState::new(config.sensors, dt, config.seed)?;
        let mut plant = Self {
            robot: *robot,
            kin: Kinematics::new(robot),
            geo: WheelGeometry::new(robot),
            config,
            dt,
            k: 0,
            h,
            truth,
            m_nom: robot.inertia(),
            mu_nom: robot.friction(),
            x: [0.0; 22],
            sensors,
            signals: WheelSignals::default(),
        };
        plant.reset(&Vector3::zeros(), &Vector3::zeros());
        Ok(plant)
    }

    /// An upper bound of the fastest decay rate (1/s) of the linearized wheel dynamics: slip
    /// `(mu N / v_eps + c_r) (r² / (2 I) + max(2 / m, 2 d² / Ip))`, Coulomb `eta G² tau_c /
    /// (w_eps I)` and back-EMF `eta G² (Kt Ke / R + b) / I` (`docs/plant.md`, 6).
    fn stiffest_rate(robot: &Robot, t: &Truth) -> f64 {
        let r = robot.wheel_radius();
        let d = robot.d();
        let mobility = r * r / (2.0 * t.iw) + (2.0 / t.m).max(2.0 * d * d / t.ip);
        let slip = (t.traction / t.v_eps + t.c_r) * mobility;
        let mo = &t.motor;
        let g2 = mo.efficiency * mo.gear_ratio * mo.gear_ratio;
        let coulomb = g2 * mo.coulomb_friction / (mo.friction_smoothing * t.iw);
        // Rolling resistance while rolling relaxes at sigma |v| / g <= |v| / x_0, a mode of its
        // own (the state enters the body only through the slow pre-rolling spring); bounded
        // with |v| <= twice the rim's no-load speed at 14 V.
        let rolling = if t.rolling {
            2.0 * r
                * mo.no_load_wheel_rate(14.0).abs()
                * t.wheel_rolling.sigma.max(t.roller_rolling.sigma)
                / t.wheel_rolling.kinetic.max(t.roller_rolling.kinetic)
        } else {
            0.0
        };
        (slip + coulomb + mo.emf_damping(1.0) / t.iw).max(rolling)
    }

    /// Derivative of the state under the armature voltages `v`, with the per-wheel current and
    /// slip speed.
    #[inline]
    fn deriv(&self, x: &State, v: &[f64; 4]) -> (State, Aux) {
        let t = &self.truth;
        let g = &self.geo;
        let (sn, cs) = x[2].sin_cos();
        let (vx, vy, w) = (cs * x[3] + sn * x[4], -sn * x[3] + cs * x[4], x[5]);
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        let mut dx = [0.0; 22];
        let mut aux = Aux::default();
        for i in 0..4 {
            let phid = x[10 + i];
            let r = if t.ripple != 0.0 {
                g.r * (1.0 + t.ripple * (t.rollers * x[6 + i]).cos())
            } else {
                g.r
            };
            let (st, sl) = if t.ripple != 0.0 {
                g.contact_velocity_rim(i, vx, vy, w, r * phid)
            } else {
                g.contact_velocity(i, vx, vy, w, phid)
            };
            let ft = -t.traction * smooth_sign(st * t.inv_v_eps);
            let (tw, cur) = t.coefficients.wheel_torque(v[i], phid);
            let (cx, cy, tw) = if t.rolling {
                let (dw, fw) = t.wheel_rolling.force(x[14 + i], r * phid);
                let (dn, fnr) = t.roller_rolling.force(x[18 + i], sl);
                dx[14 + i] = dw;
                dx[18 + i] = dn;
                let (cx, cy) = g.force(i, ft, -t.c_r * sl - fnr);
                (cx, cy, tw - r * fw)
            } else {
                let (cx, cy) = g.force(i, ft, -t.c_r * sl);
                (cx, cy, tw)
            };
            dx[6 + i] = phid;
            dx[10 + i] = (tw - r * cx) * t.inv_iw;
            fx += cx;
            fy += cy;
            mz += g.px[i] * cy - g.py[i] * cx;
            aux.current[i] = cur;
            aux.slip[i] = st;
        }
        dx[0] = x[3];
        dx[1] = x[4];
        dx[2] = x[5];
        dx[3] = (cs * fx - sn * fy) * t.inv_m;
        dx[4] = (sn * fx + cs * fy) * t.inv_m;
        dx[5] = mz * t.inv_ip;
        (dx, aux)
    }

    /// The driver: allocation at the measured heading, inverse motor model at the measured wheel
    /// speeds, clipping at the battery voltage. Returns the voltages and the generalized force
    /// (world) the driver's model expects from them: `tau` itself when no wheel saturates.
    #[inline]
    fn drive(&self, tau: &Vector3<f64>) -> ([f64; 4], Vector3<f64>) {
        let theta = self.sensors.measurement()[2];
        let demand = self.kin.wheel_torques_world(tau, theta);
        let speed = self.sensors.wheel_speed();
        let (motor, comp) = (&self.config.motor, self.config.compensation());
        let vb = self.config.battery_voltage;
        let mut v = [0.0; 4];
        let mut delivered = demand;
        let mut saturated = false;
        for i in 0..4 {
            let want = motor.voltage_for(demand[i], speed[i], comp);
            v[i] = want.clamp(-vb, vb);
            if v[i] != want {
                saturated = true;
                delivered[i] = motor.expected_torque(v[i], speed[i], comp);
            }
        }
        if saturated {
            (v, body_to_world(&self.kin.body_force(&delivered), theta))
        } else {
            (v, *tau)
        }
    }

    /// Integrates one control period with the voltages `v` held, records the wheel signals and
    /// samples the sensors at the end.
    fn integrate(&mut self, v: &[f64; 4]) {
        let h = self.h;
        let n = self.config.substeps;
        let mut x = self.x;
        let mut cur = [0.0; 4];
        let mut slip = [0.0; 4];
        for j in 0..n {
            let (k1, a) = self.deriv(&x, v);
            let wgt = if j == 0 { 0.5 } else { 1.0 };
            for i in 0..4 {
                cur[i] += wgt * a.current[i];
                slip[i] += wgt * a.slip[i];
            }
            let (k2, _) = self.deriv(&axpy(&x, 0.5 * h, &k1), v);
            let (k3, _) = self.deriv(&axpy(&x, 0.5 * h, &k2), v);
            let (k4, _) = self.deriv(&axpy(&x, h, &k3), v);
            for s in 0..22 {
                x[s] += h / 6.0 * (k1[s] + 2.0 * k2[s] + 2.0 * k3[s] + k4[s]);
            }
        }
        let (_, a) = self.deriv(&x, v);
        let nf = n as f64;
        for i in 0..4 {
            cur[i] = (cur[i] + 0.5 * a.current[i]) / nf;
            slip[i] = (slip[i] + 0.5 * a.slip[i]) / nf;
        }
        self.x = x;
        self.signals = WheelSignals {
            voltage: *v,
            current: cur,
            slip,
        };
        let phi = [x[6], x[7], x[8], x[9]];
        self.sensors.sample(&self.kin, &self.pose(), &phi);
    }

    /// Advances one control period with the armature voltages `v` (V) held, clipped to the
    /// battery voltage (open loop, bypassing the driver's force allocation).
    pub fn advance_voltages(&mut self, v: &[f64; 4]) {
        let vb = self.config.battery_voltage;
        let v = v.map(|x| x.clamp(-vb, vb));
        self.integrate(&v);
        self.k = self.k.saturating_add(1);
    }

    /// The configuration.
    pub fn config(&self) -> &WheeledPlantConfig {
        &self.config
    }
    /// The nominal robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    /// The true motor (nominal times multipliers).
    pub fn true_motor(&self) -> &Motor {
        &self.truth.motor
    }
    /// Normal load times friction coefficient, `mu_c N` per wheel (N), true parameters.
    pub fn traction_limit(&self) -> f64 {
        self.truth.traction
    }
    /// True wheel angles (rad).
    pub fn wheel_angles(&self) -> [f64; 4] {
        [self.x[6], self.x[7], self.x[8], self.x[9]]
    }
    /// True wheel rates (rad/s).
    pub fn wheel_rates(&self) -> [f64; 4] {
        [self.x[10], self.x[11], self.x[12], self.x[13]]
    }
    /// The sensors' state (encoder counts, speed estimate, odometry).
    pub fn sensors(&self) -> &SensorState {
        &self.sensors
    }
    /// Current slip speed along each roller axis (m/s), `((J nu)_i - r phi'_i) / sqrt 2`.
    pub fn slip(&self) -> [f64; 4] {
        self.deriv(&self.x, &[0.0; 4]).1.slip
    }

    /// Steady top speed (m/s) straight along x with all four motors at the battery voltage:
    /// `r (Kt V_b / R - tau_c) / (G (Kt Ke / R + b))`, true motor (no traction needed: the
    /// rollers do not turn in pure x motion).
    pub fn top_speed(&self) -> f64 {
        self.robot.wheel_radius()
            * self
                .truth
                .motor
                .no_load_wheel_rate(self.config.battery_voltage)
    }

    /// Largest acceleration along x (or y) before the wheels slip, `mu_c g / sqrt 2`: the four
    /// traction forces lie along the 45-degree roller axes (m/s²).
    pub fn slip_acceleration(&self) -> f64 {
        4.0 * self.truth.traction / (self.truth.m * std::f64::consts::SQRT_2)
    }

    /// The no-slip equivalent of eq. 9 (`docs/plant.md`, 5), at theta = 0 (body = world axes).
    pub fn equivalent_model(&self) -> EquivalentModel {
        let t = &self.truth;
        let r2 = self.geo.r * self.geo.r;
        let d = self.robot.d();
        let comp = self.config.compensation();
        let window = self.config.sensors.speed_window as f64;
        let lag = t.motor.emf_damping(comp) * (window + 1.0) * self.dt / 2.0;
        let i = t.iw + lag;
        let d1 = self.robot.d1();
        let mut friction = Vector3::new(0.0, 8.0 * t.c_r, 8.0 * t.c_r * d1 * d1);
        if comp < 1.0 {
            let b = (1.0 - comp)
                * t.motor.efficiency
                * t.motor.gear_ratio.powi(2)
                * t.motor.viscous_friction;
            friction += 4.0 * b / r2 * Vector3::new(1.0, 1.0, d * d);
        }
        EquivalentModel {
            wheel_inertia: t.iw,
            lag_inertia: lag,
            inertia: Vector3::new(
                t.m + 4.0 * i / r2,
                t.m + 4.0 * i / r2,
                t.ip + 4.0 * d * d * i / r2,
            ),
            friction,
        }
    }
}

impl Plant for WheeledPlant {
    fn dt(&self) -> f64 {
        self.dt
    }

    fn periods(&self) -> u64 {
        self.k
    }

    /// Pose `q0`, world velocity `v0`, wheels rolling without slip (`phi' = (1/r) J R^T v0`) at
    /// angle 0; sensors and noise back to their initial state (same seed, same noise).
    fn reset(&mut self, q0: &Vector3<f64>, v0: &Vector3<f64>) {
        let rates = self.kin.wheel_rates(&world_to_body(v0, q0[2]));
        let mut x = [0.0; 22];
        x[..3].copy_from_slice(q0.as_slice());
        x[3..6].copy_from_slice(v0.as_slice());
        x[10..14].copy_from_slice(rates.as_slice());
        self.x = x;
        let rates = [rates[0], rates[1], rates[2], rates[3]];
        self.sensors.reset(q0, &[0.0; 4], &rates);
        self.signals = WheelSignals::default();
        self.k = 0;
    }

    fn pose(&self) -> Vector3<f64> {
        Vector3::new(self.x[0], self.x[1], self.x[2])
    }

    fn velocity(&self) -> Vector3<f64> {
        Vector3::new(self.x[3], self.x[4], self.x[5])
    }

    /// `Gamma = M qdd + mu qd - tau_applied` with the robot's nominal M and mu, the true world
    /// acceleration at the start of the period under the driver's voltages for `tau`, and the
    /// force the driver reports as applied.
    fn lumped_disturbance(&self, tau: &Vector3<f64>) -> Vector3<f64> {
        let (v, applied) = self.drive(tau);
        let (dx, _) = self.deriv(&self.x, &v);
        let qdd = Vector3::new(dx[3], dx[4], dx[5]);
        self.m_nom.component_mul(&qdd) + self.mu_nom.component_mul(&self.velocity()) - applied
    }

    fn advance(&mut self, tau: &Vector3<f64>) -> Vector3<f64> {
        let (v, applied) = self.drive(tau);
        self.integrate(&v);
        self.k = self.k.saturating_add(1);
        applied
    }

    fn measure(&mut self) -> Vector3<f64> {
        self.sensors.measurement()
    }

    fn wheel_signals(&self) -> Option<WheelSignals> {
        Some(self.signals)
    }
}
