//! How a Monte-Carlo trial's plant is drawn around the nominal one.

use nalgebra::Vector3;

use crate::error::{each3, non_negative, AdrcError, Result};
use crate::model::{Robot, Uncertainty};
use crate::plant::{Disturbance, PaperPlantConfig, WheeledPlantConfig};
use crate::rng::Rng;

/// A relative half-width: finite, in [0, 1).
fn half_width(name: &'static str, v: f64) -> Result<()> {
    non_negative(name, v)?;
    if v >= 1.0 {
        return Err(AdrcError::OutOfRange {
            name,
            expected: "a relative half-width in [0, 1)".into(),
            value: v,
        });
    }
    Ok(())
}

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
    /// Delay of the measurement in whole control periods (with the noise: the plant's
    /// measurement `delay` periods ago plus the noise); 0 by default.
    pub delay: usize,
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
            half_width(name, v)?;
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
            delay: 0,
        })
    }

    /// With the measurement delayed by `delay` whole periods (at most
    /// [`crate::plant::noisy::MAX_DELAY`]).
    ///
    /// # Errors
    /// [`AdrcError`] naming `delay`.
    pub fn with_delay(mut self, delay: u64) -> Result<Self> {
        let max = crate::plant::noisy::MAX_DELAY;
        match usize::try_from(delay) {
            Ok(d) if d <= max => {
                self.delay = d;
                Ok(self)
            }
            _ => Err(AdrcError::OutOfRange {
                name: "delay",
                expected: format!("an integer in [0, {max}] periods"),
                value: delay as f64,
            }),
        }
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
        half_width("rolling", rolling)?;
        half_width("ripple", ripple)?;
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

    /// Draws one trial's whole wheeled plant from `base`: [`Self::draw_wheeled`], the seed of
    /// the Gaussian measurement noise, then [`Self::draw_rolling`]. Returns the configuration
    /// and the noise seed (the trial builder of `monte_carlo_randomized`).
    pub fn draw_wheeled_trial(
        &self,
        base: &WheeledPlantConfig,
        rng: &mut Rng,
    ) -> (WheeledPlantConfig, u64) {
        let mut cfg = self.draw_wheeled(base, rng);
        let noise_seed = rng.next_u64();
        self.draw_rolling(&mut cfg, rng);
        (cfg, noise_seed)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn widths(rolling: f64, ripple: f64) -> Randomization {
        Randomization::new(0.2, 0.2, 0.5, 0.1, [0.0; 3], [0.0; 3])
            .and_then(|r| r.with_rolling(rolling, ripple))
            .unwrap()
    }

    /// A width of 0 leaves the multiplier at the base value exactly; a width w draws it in
    /// `[1 - w, 1 + w]` and spreads it over that range; the other draws do not depend on it.
    #[test]
    fn rolling_and_ripple_widths_bound_their_draws() {
        let base = WheeledPlantConfig::default();
        let draw = |r: &Randomization, i: u64| r.draw_wheeled_trial(&base, &mut Rng::new(i));
        for i in 0..200 {
            let (c, _) = draw(&widths(0.0, 0.0), i);
            assert_eq!(c.multipliers.rolling_resistance, 1.0);
            assert_eq!(c.multipliers.ripple, 1.0);
        }
        let (w_roll, w_rip) = (0.3, 0.2);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for i in 0..2000 {
            let (c, seed) = draw(&widths(w_roll, w_rip), i);
            let (c0, seed0) = draw(&widths(0.0, 0.0), i);
            let m = [c.multipliers.rolling_resistance, c.multipliers.ripple];
            for (j, w) in [w_roll, w_rip].into_iter().enumerate() {
                assert!(m[j] >= 1.0 - w && m[j] <= 1.0 + w, "{j}: {}", m[j]);
                lo[j] = lo[j].min(m[j]);
                hi[j] = hi[j].max(m[j]);
            }
            // Drawn last: the rest of the trial is the same as with the widths at 0.
            let restored = without_rolling(&c);
            assert_eq!(restored, c0.multipliers);
            assert_eq!((c.seed, seed), (c0.seed, seed0));
        }
        // 2000 uniform draws: the extremes lie within 1 % of the width of the bounds.
        for (j, w) in [w_roll, w_rip].into_iter().enumerate() {
            assert!(
                lo[j] < 1.0 - 0.99 * w && hi[j] > 1.0 + 0.99 * w,
                "{lo:?} {hi:?}"
            );
        }
        assert!(widths(0.0, 0.0).with_rolling(1.0, 0.0).is_err());
        assert!(widths(0.0, 0.0).with_rolling(0.0, -0.1).is_err());
    }

    fn without_rolling(c: &WheeledPlantConfig) -> crate::plant::Multipliers {
        crate::plant::Multipliers {
            rolling_resistance: 1.0,
            ripple: 1.0,
            ..c.multipliers
        }
    }
}
