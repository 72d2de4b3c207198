//! How a Monte-Carlo trial's plant is drawn around the nominal one.

use nalgebra::Vector3;

use crate::error::{each3, non_negative, AdrcError, Result};
use crate::model::{Robot, Uncertainty};
use crate::plant::{Disturbance, PaperPlantConfig, WheeledPlantConfig};
use crate::rng::Rng;

/// How the paper's plant is randomized per trial (uniform draws; relative half-widths).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Randomization {
    /// True mass `m (1 + u)`, `u ~ U(-mass, mass)` (x and y share it).
    pub mass: f64,
    /// True yaw inertia `M_theta (1 + u)`, `u ~ U(-inertia, inertia)`.
    pub inertia: f64,
    /// True friction `mu_i (1 + u_i)`, `u_i ~ U(-friction, friction)` per axis.
    pub friction: f64,
    /// Constant external disturbance `U(-d_i, d_i)` per axis (N, N, N m); the paper's plant
    /// only (the wheeled plant has no external force input).
    pub disturbance: Vector3<f64>,
    /// Motor constants R, Kt, Ke times `(1 + u)`, `u ~ U(-motor, motor)` each; the wheeled
    /// plant only.
    pub motor: f64,
    /// Measurement noise standard deviation per axis (m, m, rad).
    pub noise: Vector3<f64>,
    /// Rolling resistance (wheels and rollers together) times `(1 + u)`, `u ~ U(-rolling,
    /// rolling)`; the wheeled plant only.
    pub rolling: f64,
    /// Roller ripple amplitude times `(1 + u)`, `u ~ U(-ripple, ripple)`; the wheeled plant only.
    pub ripple: f64,
}

impl Randomization {
    /// Validated: relative widths in [0, 1), disturbance and noise >= 0, all finite.
    ///
    /// # Errors
    /// [`AdrcError`] naming the field.
    pub fn new(
        mass: f64,
        inertia: f64,
        friction: f64,
        motor: f64,
        disturbance: [f64; 3],
        noise: [f64; 3],
    ) -> Result<Self> {
        let widths = [
            ("mass", mass),
            ("inertia", inertia),
            ("friction", friction),
            ("motor", motor),
        ];
        for (name, v) in widths {
            non_negative(name, v)?;
            if v >= 1.0 {
                return Err(AdrcError::OutOfRange {
                    name,
                    expected: "a relative half-width in [0, 1)".into(),
                    value: v,
                });
            }
        }
        each3("disturbance", disturbance, non_negative)?;
        each3("noise", noise, non_negative)?;
        Ok(Self {
            mass,
            inertia,
            friction,
            disturbance: disturbance.into(),
            motor,
            noise: noise.into(),
            rolling: 0.0,
            ripple: 0.0,
        })
    }

    /// Default half-width of the rolling resistance: 50 % (the measured means vary by more
    /// than that with floor, load and wheel orientation; Sensors 25(16) 5026, 2025).
    pub const DEFAULT_ROLLING: f64 = 0.5;
    /// Default half-width of the ripple amplitude: 50 % (roller wear and manufacturing).
    pub const DEFAULT_RIPPLE: f64 = 0.5;

    /// With the rolling-resistance and ripple half-widths, each in [0, 1).
    ///
    /// # Errors
    /// [`AdrcError`] naming `rolling` or `ripple`.
    pub fn with_rolling(mut self, rolling: f64, ripple: f64) -> Result<Self> {
        for (name, v) in [("rolling", rolling), ("ripple", ripple)] {
            non_negative(name, v)?;
            if v >= 1.0 {
                return Err(AdrcError::OutOfRange {
                    name,
                    expected: "a relative half-width in [0, 1)".into(),
                    value: v,
                });
            }
        }
        self.rolling = rolling;
        self.ripple = ripple;
        Ok(self)
    }

    /// Draws the rolling-resistance and ripple multipliers onto `cfg`, in that order (after
    /// every other draw of the trial, so that the other draws do not depend on them).
    pub fn draw_rolling(&self, cfg: &mut WheeledPlantConfig, rng: &mut Rng) {
        let mut u = |w: f64| 1.0 + rng.uniform_range(-w, w);
        cfg.multipliers.rolling_resistance *= u(self.rolling);
        cfg.multipliers.ripple *= u(self.ripple);
    }

    /// Draws one trial's wheeled plant configuration from `base`: multipliers of mass, yaw
    /// inertia, contact and motor friction, R, Kt, Ke, then the sensor-noise seed, in that order.
    pub fn draw_wheeled(&self, base: &WheeledPlantConfig, rng: &mut Rng) -> WheeledPlantConfig {
        let mut u = |w: f64| 1.0 + rng.uniform_range(-w, w);
        let mut cfg = *base;
        let m = &mut cfg.multipliers;
        m.mass *= u(self.mass);
        m.yaw_inertia *= u(self.inertia);
        m.contact_friction *= u(self.friction);
        m.motor_friction *= u(self.friction);
        m.resistance *= u(self.motor);
        m.torque_constant *= u(self.motor);
        m.back_emf_constant *= u(self.motor);
        cfg.seed = rng.next_u64();
        cfg
    }

    /// Draws one trial's paper plant configuration (uncertainty and disturbance) from `base`,
    /// then the noise seed, in that order.
    pub fn draw_paper(
        &self,
        robot: &Robot,
        base: &PaperPlantConfig,
        rng: &mut Rng,
    ) -> Result<(PaperPlantConfig, u64)> {
        let m = robot.inertia();
        let mu = robot.friction();
        let um = rng.uniform_range(-self.mass, self.mass);
        let ui = rng.uniform_range(-self.inertia, self.inertia);
        let dm = [m[0] * um, m[1] * um, m[2] * ui];
        let mut dmu = [0.0; 3];
        for (i, d) in dmu.iter_mut().enumerate() {
            *d = mu[i] * rng.uniform_range(-self.friction, self.friction);
        }
        let delta =
            Vector3::from_fn(|i, _| rng.uniform_range(-self.disturbance[i], self.disturbance[i]));
        let mut cfg = base.clone();
        cfg.uncertainty = Uncertainty::new(robot, dm, dmu)?;
        cfg.disturbance = Disturbance::Constant(delta);
        Ok((cfg, rng.next_u64()))
    }
}
