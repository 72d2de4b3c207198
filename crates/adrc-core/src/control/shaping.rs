//! Actuator-signal shaping (the paper's future work 3): rate and jerk limits on the force.
//!
//! Per axis, the shaped force `f` follows the command `c` with `|f'| <= rate` and
//! `|f''| <= jerk`. Each step the rate aims at the braking curve `sign(e) sqrt(2 jerk |e|)`
//! (`e = c - f`), so that the force can stop on the command without overshoot, limited to
//! `rate` and to `e / dt`; the change of rate is then limited to `jerk dt`. An infinite limit
//! turns that limit off.

use nalgebra::Vector3;

use crate::error::{AdrcError, Result};

/// Rate and jerk limiter of the generalized force, per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shaper {
    rate: Vector3<f64>,
    jerk: Vector3<f64>,
    out: Vector3<f64>,
    r: Vector3<f64>,
    on: bool,
}

impl Default for Shaper {
    fn default() -> Self {
        Self::off()
    }
}

impl Shaper {
    /// No shaping.
    pub fn off() -> Self {
        Self {
            rate: Vector3::repeat(f64::INFINITY),
            jerk: Vector3::repeat(f64::INFINITY),
            out: Vector3::zeros(),
            r: Vector3::zeros(),
            on: false,
        }
    }

    /// Limits `rate` (N/s, N m/s on theta) and `jerk` (N/s², N m/s²), each > 0 or infinite.
    ///
    /// # Errors
    /// A limit that is NaN or not positive.
    pub fn new(rate: [f64; 3], jerk: [f64; 3]) -> Result<Self> {
        for (name, v) in [("shaping_rate", rate), ("shaping_jerk", jerk)] {
            for x in v {
                if x.is_nan() || x <= 0.0 {
                    return Err(AdrcError::NonPositive { name, value: x });
                }
            }
        }
        let on = rate.iter().chain(jerk.iter()).any(|x| x.is_finite());
        Ok(Self {
            rate: rate.into(),
            jerk: jerk.into(),
            out: Vector3::zeros(),
            r: Vector3::zeros(),
            on,
        })
    }

    /// Whether any limit is finite.
    pub fn is_on(&self) -> bool {
        self.on
    }

    /// The limits `(rate, jerk)`.
    pub fn limits(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.rate, self.jerk)
    }

    /// State `(force, rate of force)`.
    pub fn state(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.out, self.r)
    }

    /// Sets the state `(force, rate of force)`.
    pub fn set_state(&mut self, out: Vector3<f64>, r: Vector3<f64>) {
        self.out = out;
        self.r = r;
    }

    /// One period of `dt` s towards the command; returns the shaped force.
    #[inline]
    pub fn apply(&mut self, cmd: &Vector3<f64>, dt: f64) -> Vector3<f64> {
        if !self.on {
            self.out = *cmd;
            self.r = Vector3::zeros();
            return *cmd;
        }
        for i in 0..3 {
            let e = cmd[i] - self.out[i];
            let (rate, jerk) = (self.rate[i], self.jerk[i]);
            let brake = if jerk.is_finite() {
                e.signum() * (2.0 * jerk * e.abs()).sqrt()
            } else {
                e / dt
            };
            let reach = e / dt;
            let mut target = brake.clamp(-rate, rate);
            if target.abs() > reach.abs() {
                target = reach;
            }
            let step = jerk * dt;
            let r = if step.is_finite() {
                target.clamp(self.r[i] - step, self.r[i] + step)
            } else {
                target
            };
            self.out[i] += r * dt;
            self.r[i] = r;
        }
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_hold_and_the_command_is_reached() {
        let mut s = Shaper::new([100.0; 3], [2000.0; 3]).unwrap();
        let dt = 1e-3;
        let cmd = Vector3::new(10.0, -5.0, 0.0);
        let (mut prev, mut prev_rate) = (Vector3::zeros(), Vector3::<f64>::zeros());
        for _ in 0..2000 {
            let f = s.apply(&cmd, dt);
            let rate = (f - prev) / dt;
            assert!(rate.amax() <= 100.0 * (1.0 + 1e-12));
            assert!(((rate - prev_rate) / dt).amax() <= 2000.0 * (1.0 + 1e-9));
            prev = f;
            prev_rate = rate;
        }
        assert!((prev - cmd).amax() < 1e-9);
    }

    #[test]
    fn off_passes_through_and_bad_limits_are_rejected() {
        let mut s = Shaper::off();
        assert_eq!(
            s.apply(&Vector3::new(1.0, 2.0, 3.0), 1e-3),
            Vector3::new(1.0, 2.0, 3.0)
        );
        assert!(Shaper::new([0.0; 3], [1.0; 3]).is_err());
        assert!(Shaper::new([1.0; 3], [f64::NAN; 3]).is_err());
        assert!(!Shaper::new([f64::INFINITY; 3], [f64::INFINITY; 3])
            .unwrap()
            .is_on());
    }
}
