//! A wheel-level plant of a Mecanum robot: rigid body in the plane with the world/body rotation,
//! four wheels with their own spin states, DC gear motors behind a voltage-limited driver,
//! friction-limited roller contact, and encoders / tracker / IMU sensors. See `docs/plant.md`.
//!
//! State (14): world pose `(x, y, theta)`, world velocity `(x', y', theta')`, wheel angles
//! `phi_i` and wheel rates `phi'_i`. Per control period the driver turns the world-frame
//! generalized force into four voltages (allocation, inverse motor model, battery limit), which are
//! held while the integrator (`WheeledIntegrator`: the linearly implicit ROS2 by default, or RK4)
//! advances `substeps` sub-steps.

use std::f64::consts::FRAC_1_SQRT_2;

use nalgebra::Vector3;

use super::contact::{Contact, Resistance, WheelGeometry};
use super::integrator::WheeledIntegrator;
use super::motor::{secant_slopes, Motor, MotorCoefficients};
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
    /// Integration scheme (default: the linearly implicit ROS2).
    pub integrator: WheeledIntegrator,
    /// Sub-steps per control period (>= 1; default: the integrator's,
    /// [`WheeledIntegrator::default_substeps`]).
    pub substeps: usize,
    /// Seed of the sensor noise.
    pub seed: u64,
}

impl WheeledPlantConfig {
    /// Default battery: 12 V, the motors' rated voltage.
    pub const DEFAULT_BATTERY_VOLTAGE: f64 = 12.0;
    /// Default sub-steps: those of the default integrator (ROS2: 1).
    pub const DEFAULT_SUBSTEPS: usize = WheeledIntegrator::ROSENBROCK_SUBSTEPS;
    /// Largest RK4 step times the stiffest rate of the model (RK4's real-axis limit is 2.785).
    pub const MAX_STIFFNESS_STEP: f64 = 2.5;
    /// Default compensated friction fraction: 0.5, the lowest true/nominal motor-friction ratio
    /// of the Monte-Carlo range (+-50 %): the driver never compensates more friction than the
    /// least-friction motor has (`docs/heading-loss.md`).
    pub const DEFAULT_COMPENSATION_FRACTION: f64 = 0.5;

    /// The defaults with the first formulation's integrator: RK4 with 10 sub-steps.
    pub fn rk4() -> Self {
        Self {
            integrator: WheeledIntegrator::Rk4,
            substeps: WheeledIntegrator::RK4_SUBSTEPS,
            ..Self::default()
        }
    }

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
            integrator: WheeledIntegrator::default(),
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

/// The stiff forces of one wheel linearized at a state (for the linearly implicit step):
/// traction `-kt` per unit slip `v_s`, free-roller force `-kn` per unit `v_n` and `-fn_r` per
/// unit roller resistance state, motor and wheel-rolling damping `dw` at the wheel, and the
/// resistance states' slopes `dR/dt = rho v - lam R` (linearized).
#[derive(Debug, Clone, Copy, Default)]
struct WheelLin {
    /// Effective rolling radius r_i (m).
    r: f64,
    /// `tanh` of the traction and of the motor's Coulomb law at the state.
    ss_t: f64,
    ss_c: f64,
    kt: f64,
    kn: f64,
    fn_r: f64,
    rho_n: f64,
    lam_n: f64,
    dw: f64,
    fw_r: f64,
    rho_w: f64,
    lam_w: f64,
}

/// `(I - gamma h W)` of the ROS2 step, eliminated onto the body twist: per wheel the wheel
/// rate and the two resistance states, then a 3x3 system (`docs/plant.md`, 6).
#[derive(Debug, Clone, Copy, Default)]
struct Factor {
    gh: f64,
    cos: f64,
    sin: f64,
    /// Inverse of the symmetric 3x3 Schur complement.
    s_inv: [[f64; 3]; 3],
    aww_inv: [f64; 4],
    c: [[f64; 3]; 4],
    /// Wheel component of the free-roller direction, `s_i r_i / sqrt 2`.
    gn_w: [f64; 4],
    rn_gain: [f64; 4],
    rn_back: [f64; 4],
    rn_den: [f64; 4],
    rw_gain: [f64; 4],
    rw_back: [f64; 4],
    rw_den: [f64; 4],
}

/// gamma of ROS2, `1 + 1 / sqrt 2`: L-stable.
const ROS2_GAMMA: f64 = 1.0 + FRAC_1_SQRT_2;

/// Generalized force directions (body twist) of the traction (along u_i) and of the free-roller
/// force (along n_i) of each wheel: `(1, s, s px - py) / sqrt 2`, `(-s, 1, px + s py) / sqrt 2`.
fn directions(g: &WheelGeometry) -> ([[f64; 3]; 4], [[f64; 3]; 4]) {
    let mut gu = [[0.0; 3]; 4];
    let mut gn = [[0.0; 3]; 4];
    for i in 0..4 {
        let (s, px, py) = (g.s[i], g.px[i], g.py[i]);
        gu[i] = [
            FRAC_1_SQRT_2,
            s * FRAC_1_SQRT_2,
            (s * px - py) * FRAC_1_SQRT_2,
        ];
        gn[i] = [
            -s * FRAC_1_SQRT_2,
            FRAC_1_SQRT_2,
            (px + s * py) * FRAC_1_SQRT_2,
        ];
    }
    (gu, gn)
}

/// Inverse of a symmetric positive definite 3x3 matrix (adjugate over determinant).
fn inverse3(a: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c00 = a[1][1] * a[2][2] - a[1][2] * a[1][2];
    let c01 = a[0][2] * a[1][2] - a[0][1] * a[2][2];
    let c02 = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    let c11 = a[0][0] * a[2][2] - a[0][2] * a[0][2];
    let c12 = a[0][1] * a[0][2] - a[0][0] * a[1][2];
    let c22 = a[0][0] * a[1][1] - a[0][1] * a[0][1];
    let inv_det = 1.0 / (a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02);
    [
        [c00 * inv_det, c01 * inv_det, c02 * inv_det],
        [c01 * inv_det, c11 * inv_det, c12 * inv_det],
        [c02 * inv_det, c12 * inv_det, c22 * inv_det],
    ]
}

#[inline]
fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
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
    /// Force directions of traction and free rollers (`directions`).
    gu: [[f64; 3]; 4],
    gn: [[f64; 3]; 4],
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
        // The linearly implicit scheme is L-stable: no step limit.
        if config.integrator == WheeledIntegrator::Rk4
            && rate * h > WheeledPlantConfig::MAX_STIFFNESS_STEP
        {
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
        let geo = WheelGeometry::new(robot);
        let (gu, gn) = directions(&geo);
        let mut plant = Self {
            robot: *robot,
            kin: Kinematics::new(robot),
            geo,
            config,
            dt,
            k: 0,
            h,
            truth,
            gu,
            gn,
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
        let mut lin = [WheelLin::default(); 4];
        self.eval::<false>(x, v, &mut lin)
    }

    /// [`Self::deriv`]; with `LIN` also the per-wheel linearization of the stiff forces.
    #[inline]
    fn eval<const LIN: bool>(
        &self,
        x: &State,
        v: &[f64; 4],
        lin: &mut [WheelLin; 4],
    ) -> (State, Aux) {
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
            let ss = smooth_sign(st * t.inv_v_eps);
            let ft = -t.traction * ss;
            let (tw, cur, damping, ss_c) = if LIN {
                t.coefficients.wheel_torque_damping(v[i], phid)
            } else {
                let (tw, cur) = t.coefficients.wheel_torque(v[i], phid);
                (tw, cur, 0.0, 0.0)
            };
            let (cx, cy, tw) = if t.rolling {
                let (dw, fw) = t.wheel_rolling.force(x[14 + i], r * phid);
                let (dn, fnr) = t.roller_rolling.force(x[18 + i], sl);
                dx[14 + i] = dw;
                dx[18 + i] = dn;
                if LIN {
                    let (rho_w, lam_w) = t.wheel_rolling.slopes(x[14 + i], r * phid);
                    let (rho_n, lam_n) = t.roller_rolling.slopes(x[18 + i], sl);
                    let (tau_w, tau_n) =
                        (t.wheel_rolling.damping_time, t.roller_rolling.damping_time);
                    lin[i] = WheelLin {
                        kn: t.c_r + tau_n * rho_n,
                        fn_r: 1.0 - tau_n * lam_n,
                        rho_n,
                        lam_n,
                        dw: damping + r * r * tau_w * rho_w,
                        fw_r: 1.0 - tau_w * lam_w,
                        rho_w,
                        lam_w,
                        ..WheelLin::default()
                    };
                }
                let (cx, cy) = g.force(i, ft, -t.c_r * sl - fnr);
                (cx, cy, tw - r * fw)
            } else {
                if LIN {
                    lin[i] = WheelLin {
                        kn: t.c_r,
                        dw: damping,
                        ..WheelLin::default()
                    };
                }
                let (cx, cy) = g.force(i, ft, -t.c_r * sl);
                (cx, cy, tw)
            };
            if LIN {
                lin[i].r = r;
                lin[i].ss_t = ss;
                lin[i].ss_c = ss_c;
                lin[i].kt = t.traction * t.inv_v_eps * (1.0 - ss) * (1.0 + ss);
            }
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

    /// The armature currents and slip speeds at `x` under `v` (what [`Self::deriv`] reports,
    /// without the forces).
    fn signals_at(&self, x: &State, v: &[f64; 4]) -> Aux {
        let t = &self.truth;
        let g = &self.geo;
        let (sn, cs) = x[2].sin_cos();
        let (vx, vy, w) = (cs * x[3] + sn * x[4], -sn * x[3] + cs * x[4], x[5]);
        let mut aux = Aux::default();
        for i in 0..4 {
            let phid = x[10 + i];
            aux.slip[i] = if t.ripple != 0.0 {
                let r = g.r * (1.0 + t.ripple * (t.rollers * x[6 + i]).cos());
                g.contact_velocity_rim(i, vx, vy, w, r * phid).0
            } else {
                g.contact_velocity(i, vx, vy, w, phid).0
            };
            aux.current[i] = t.coefficients.wheel_torque_current(v[i], phid);
        }
        aux
    }

    /// `(I - gamma h W)` at the linearization `lin` and heading `theta`, eliminated
    /// ([`Factor`]). The coefficients that a negative Stribeck slope could make negative are
    /// clipped at 0 so that the system stays positive definite (ROS2 keeps its order for any W).
    // Per-wheel and per-axis index arithmetic over several arrays at once.
    #[allow(clippy::needless_range_loop)]
    fn factor(&self, theta: f64, lin: &[WheelLin; 4], gh: f64) -> Factor {
        let t = &self.truth;
        let (sin, cos) = theta.sin_cos();
        let mut f = Factor {
            gh,
            cos,
            sin,
            ..Factor::default()
        };
        let mut a = [[0.0; 3]; 3];
        a[0][0] = t.m;
        a[1][1] = t.m;
        a[2][2] = t.ip;
        let mut down = [[0.0; 3]; 3];
        for i in 0..4 {
            let l = &lin[i];
            let rw = l.r * FRAC_1_SQRT_2;
            let (gu, gn) = (&self.gu[i], &self.gn[i]);
            f.gn_w[i] = self.geo.s[i] * rw;
            let mut kn = l.kn;
            let mut dw = l.dw;
            if t.rolling {
                f.rn_den[i] = 1.0 / (1.0 + gh * l.lam_n);
                f.rw_den[i] = 1.0 / (1.0 + gh * l.lam_w);
                kn += gh * l.fn_r * l.rho_n * f.rn_den[i];
                dw += gh * l.r * l.r * l.fw_r * l.rho_w * f.rw_den[i];
                f.rn_gain[i] = gh * l.fn_r * f.rn_den[i];
                f.rn_back[i] = gh * l.rho_n;
                f.rw_gain[i] = gh * l.r * l.fw_r * f.rw_den[i];
                f.rw_back[i] = gh * l.rho_w * l.r;
            }
            let (kt, kn, dw) = (gh * l.kt, gh * kn.max(0.0), gh * dw.max(0.0));
            let aww = t.iw + dw + (kt + kn) * rw * rw;
            f.aww_inv[i] = 1.0 / aww;
            let (cu, cn) = (-kt * rw, kn * f.gn_w[i]);
            for j in 0..3 {
                f.c[i][j] = cu * gu[j] + cn * gn[j];
            }
            for j in 0..3 {
                for k in j..3 {
                    a[j][k] += kt * gu[j] * gu[k] + kn * gn[j] * gn[k];
                    down[j][k] += f.c[i][j] * f.c[i][k] * f.aww_inv[i];
                }
            }
        }
        for j in 0..3 {
            for k in j..3 {
                a[j][k] -= down[j][k];
                a[k][j] = a[j][k];
            }
        }
        f.s_inv = inverse3(&a);
        f
    }

    /// Solves `(I - gamma h W) k = b` for the 22 states ([`Self::factor`]).
    // Per-wheel and per-axis index arithmetic over several arrays at once.
    #[allow(clippy::needless_range_loop)]
    fn solve(&self, f: &Factor, b: &State) -> State {
        let t = &self.truth;
        let (c, s) = (f.cos, f.sin);
        // Mass times the body-frame right-hand side.
        let mut rb = [
            t.m * (c * b[3] + s * b[4]),
            t.m * (-s * b[3] + c * b[4]),
            t.ip * b[5],
        ];
        let mut rw = [0.0; 4];
        for i in 0..4 {
            rw[i] = t.iw * b[10 + i];
            if t.rolling {
                let en = f.rn_gain[i] * b[18 + i];
                for j in 0..3 {
                    rb[j] -= en * self.gn[i][j];
                }
                rw[i] -= en * f.gn_w[i] + f.rw_gain[i] * b[14 + i];
            }
        }
        let mut rs = rb;
        for i in 0..4 {
            let q = rw[i] * f.aww_inv[i];
            for j in 0..3 {
                rs[j] -= f.c[i][j] * q;
            }
        }
        let nu = [
            dot3(&f.s_inv[0], &rs),
            dot3(&f.s_inv[1], &rs),
            dot3(&f.s_inv[2], &rs),
        ];
        let mut k = [0.0; 22];
        k[3] = c * nu[0] - s * nu[1];
        k[4] = s * nu[0] + c * nu[1];
        k[5] = nu[2];
        for j in 0..3 {
            k[j] = b[j] + f.gh * k[3 + j];
        }
        for i in 0..4 {
            let kw = (rw[i] - dot3(&f.c[i], &nu)) * f.aww_inv[i];
            k[10 + i] = kw;
            k[6 + i] = b[6 + i] + f.gh * kw;
            if t.rolling {
                let sl = dot3(&self.gn[i], &nu) + f.gn_w[i] * kw;
                k[18 + i] = (b[18 + i] + f.rn_back[i] * sl) * f.rn_den[i];
                k[14 + i] = (b[14 + i] + f.rw_back[i] * kw) * f.rw_den[i];
            }
        }
        k
    }

    /// One ROS2 step of length `h` (Verwer et al. 1999): `(I - gamma h W) k1 = f(x)`, `(I -
    /// gamma h W) k2 = f(x + h k1) - 2 k1`, `x + h (3 k1 + k2) / 2`; W linearized at x. Returns
    /// the new state and the signals at x.
    // Per-wheel and per-axis index arithmetic over several arrays at once.
    #[allow(clippy::needless_range_loop)]
    fn ros2_step(&self, x: &State, v: &[f64; 4], h: f64) -> (State, Aux) {
        let mut lin = [WheelLin::default(); 4];
        let (f1, a) = self.eval::<true>(x, v, &mut lin);
        let gh = ROS2_GAMMA * h;
        let fac = self.factor(x[2], &lin, gh);
        // The two tanh laws (traction, motor Coulomb friction) saturate within a few mm/s: a
        // tangent taken at rest would brake a wheel that breaks away within the step. Their
        // slopes in W are the secants over the step that the tangent W predicts.
        let k0 = self.solve(&fac, &f1);
        let (sn, cs) = x[2].sin_cos();
        let nu = [cs * k0[3] + sn * k0[4], -sn * k0[3] + cs * k0[4], k0[5]];
        let t = &self.truth;
        for i in 0..4 {
            let l = &mut lin[i];
            let (w0, w1) = (x[10 + i], x[10 + i] + h * k0[10 + i]);
            let (tan_c, sec_c) = t.coefficients.coulomb_slopes(w0, l.ss_c, w1);
            l.dw += sec_c - tan_c;
            let st1 = a.slip[i] + h * (dot3(&self.gu[i], &nu) - l.r * FRAC_1_SQRT_2 * k0[10 + i]);
            let (_, sec_t) = secant_slopes(t.traction, t.inv_v_eps, a.slip[i], l.ss_t, st1);
            l.kt = sec_t;
        }
        let fac = self.factor(x[2], &lin, gh);
        let k1 = self.solve(&fac, &f1);
        let (mut b2, _) = self.deriv(&axpy(x, h, &k1), v);
        for (b, k) in b2.iter_mut().zip(k1.iter()) {
            *b -= 2.0 * k;
        }
        let k2 = self.solve(&fac, &b2);
        let mut out = *x;
        for s in 0..22 {
            out[s] += h * (1.5 * k1[s] + 0.5 * k2[s]);
        }
        (out, a)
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
        let mut add = |j: usize, a: &Aux| {
            let wgt = if j == 0 { 0.5 } else { 1.0 };
            for i in 0..4 {
                cur[i] += wgt * a.current[i];
                slip[i] += wgt * a.slip[i];
            }
        };
        let end = match self.config.integrator {
            WheeledIntegrator::Rk4 => {
                for j in 0..n {
                    let (k1, a) = self.deriv(&x, v);
                    add(j, &a);
                    let (k2, _) = self.deriv(&axpy(&x, 0.5 * h, &k1), v);
                    let (k3, _) = self.deriv(&axpy(&x, 0.5 * h, &k2), v);
                    let (k4, _) = self.deriv(&axpy(&x, h, &k3), v);
                    for s in 0..22 {
                        x[s] += h / 6.0 * (k1[s] + 2.0 * k2[s] + 2.0 * k3[s] + k4[s]);
                    }
                }
                self.deriv(&x, v).1
            }
            WheeledIntegrator::Rosenbrock => {
                for j in 0..n {
                    let (next, a) = self.ros2_step(&x, v, h);
                    add(j, &a);
                    x = next;
                }
                self.signals_at(&x, v)
            }
        };
        let nf = n as f64;
        for i in 0..4 {
            cur[i] = (cur[i] + 0.5 * end.current[i]) / nf;
            slip[i] = (slip[i] + 0.5 * end.slip[i]) / nf;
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

    /// The controller's nominal model built from this plant's no-slip equivalent (`docs/plant.md`
    /// 5.1), computed from the NOMINAL parameters (the multipliers set to 1, whatever this
    /// plant's are, so that a randomized trial never hands its truth to the controller): the
    /// robot's mass, geometry and yaw inertia, `wheel_inertia = Iw + eta G² J_r + lag` and the
    /// equivalent viscous friction. Its `inertia()` is the equivalent M.
    ///
    /// # Errors
    /// Only if the nominal plant cannot be built (it can whenever this one could).
    pub fn equivalent_robot(&self) -> Result<Robot> {
        let nominal = WheeledPlantConfig {
            multipliers: Multipliers::default(),
            ..self.config
        };
        let eq = Self::new(&self.robot, nominal, self.dt)?.equivalent_model();
        let r = &self.robot;
        Robot::new(
            r.mass(),
            r.wheel_radius(),
            r.d1(),
            r.d2(),
            r.platform_inertia(),
            eq.wheel_inertia + eq.lag_inertia,
            eq.friction.into(),
        )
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The linearly implicit step's matrix is `I - gamma h J` in the velocity and resistance
    /// directions (W leaves out only the pose and wheel-angle dependence): for a perturbation
    /// `d` of those states, `solve((I - gamma h J) d) = d`, with `J d` from central differences
    /// of the dynamics. Checked at a state where every stiff term is active (rolling
    /// resistance, ripple, a yawing diagonal motion with slip).
    #[test]
    fn the_elimination_solves_the_linearized_step() {
        let robot = Robot::paper();
        let mut p = WheeledPlant::new(&robot, WheeledPlantConfig::default(), 1e-3).unwrap();
        for _ in 0..300 {
            p.advance(&Vector3::new(6.0, -4.0, 0.4));
        }
        let x = p.x;
        let v = [3.0, -2.0, 1.0, 4.0];
        let mut lin = [WheelLin::default(); 4];
        let (f0, _) = p.eval::<true>(&x, &v, &mut lin);
        assert!(lin.iter().all(|l| l.kn > 0.0 && l.dw > 0.0 && l.kt > 0.0));
        assert!(f0.iter().all(|y| y.is_finite()));
        let gh = ROS2_GAMMA * 1e-3;
        let fac = p.factor(x[2], &lin, gh);
        for j in (3..6).chain(10..22) {
            let mut d = [0.0; 22];
            d[j] = 1.0;
            let eps = 1e-7;
            let (fp, _) = p.deriv(&axpy(&x, eps, &d), &v);
            let (fm, _) = p.deriv(&axpy(&x, -eps, &d), &v);
            let mut b = d;
            for s in 0..22 {
                b[s] -= gh * (fp[s] - fm[s]) / (2.0 * eps);
            }
            let k = p.solve(&fac, &b);
            let err = k
                .iter()
                .zip(d.iter())
                .fold(0.0f64, |m, (a, e)| m.max((a - e).abs()));
            assert!(err < 1e-5, "state {j}: {err} ({k:?})");
        }
    }
}
