//! Second-order Butterworth low-pass filter of eq. 15, one per axis, discretized by the bilinear
//! transform pre-warped at the cut-off (see `docs/model.md`, section 5).

use nalgebra::Vector3;

use crate::error::{period, positive, AdrcError, Result};
use crate::num::flush;

/// Coefficients of one discrete biquad `(b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    pub b0: f64,
    pub b1: f64,
    pub b2: f64,
    pub a1: f64,
    pub a2: f64,
}

impl Biquad {
    /// Pre-warped Tustin discretization of `wc² / (s² + sqrt(2) wc s + wc²)` at period `dt`.
    ///
    /// # Errors
    /// `cutoff` or `dt` not finite and positive, or `cutoff >= pi / dt` (at or above Nyquist).
    pub fn butterworth(cutoff: f64, dt: f64) -> Result<Self> {
        positive("cutoff", cutoff)?;
        positive("dt", dt)?;
        let nyquist = std::f64::consts::PI / dt;
        if cutoff >= nyquist {
            return Err(AdrcError::OutOfRange {
                name: "cutoff",
                expected: format!("< pi / dt = {nyquist} rad/s (Nyquist)"),
                value: cutoff,
            });
        }
        let k = cutoff / (0.5 * cutoff * dt).tan();
        let w2 = cutoff * cutoff;
        let sq = std::f64::consts::SQRT_2 * cutoff * k;
        let a0 = k * k + sq + w2;
        let c = Self {
            b0: w2 / a0,
            b1: 2.0 * w2 / a0,
            b2: w2 / a0,
            a1: 2.0 * (w2 - k * k) / a0,
            a2: (k * k - sq + w2) / a0,
        };
        // wc dt below ~1e-150 underflows: the coefficients are not representable.
        if [c.b0, c.b1, c.b2, c.a1, c.a2].iter().all(|x| x.is_finite()) && c.b0 > 0.0 {
            Ok(c)
        } else {
            Err(AdrcError::OutOfRange {
                name: "cutoff",
                expected: format!(
                    "with dt = {dt} s giving representable coefficients (cutoff * dt > 1e-150)"
                ),
                value: cutoff,
            })
        }
    }
}

impl Biquad {
    /// The state `(z1, z2)` of the transposed direct form II in which a constant input `y`
    /// gives the output `y` (DC gain 1): `z1 = (1 - b0) y`, `z2 = (b2 - a2) y`.
    pub fn steady_state(&self, y: f64) -> (f64, f64) {
        ((1.0 - self.b0) * y, (self.b2 - self.a2) * y)
    }
}

/// Three independent Butterworth filters (x, y, theta) in transposed direct form II.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth3 {
    cutoff: Vector3<f64>,
    dt: f64,
    b0: Vector3<f64>,
    b1: Vector3<f64>,
    b2: Vector3<f64>,
    a1: Vector3<f64>,
    a2: Vector3<f64>,
    z1: Vector3<f64>,
    z2: Vector3<f64>,
}

impl Butterworth3 {
    /// Filters with cut-offs `cutoff` (rad/s) at period `dt` (s), state at rest.
    ///
    /// # Errors
    /// `dt` outside the control-period range, or as [`Biquad::butterworth`] for any axis.
    pub fn new(cutoff: [f64; 3], dt: f64) -> Result<Self> {
        period("dt", dt)?;
        let q = [
            Biquad::butterworth(cutoff[0], dt)?,
            Biquad::butterworth(cutoff[1], dt)?,
            Biquad::butterworth(cutoff[2], dt)?,
        ];
        let pick = |f: fn(&Biquad) -> f64| Vector3::new(f(&q[0]), f(&q[1]), f(&q[2]));
        Ok(Self {
            cutoff: cutoff.into(),
            dt,
            b0: pick(|c| c.b0),
            b1: pick(|c| c.b1),
            b2: pick(|c| c.b2),
            a1: pick(|c| c.a1),
            a2: pick(|c| c.a2),
            z1: Vector3::zeros(),
            z2: Vector3::zeros(),
        })
    }

    /// One sample: returns the output for input `u` and advances the state (a state that decays
    /// into subnormal numbers is flushed to zero).
    #[inline]
    pub fn step(&mut self, u: &Vector3<f64>) -> Vector3<f64> {
        let y = self.b0.component_mul(u) + self.z1;
        self.z1 = (self.b1.component_mul(u) - self.a1.component_mul(&y) + self.z2).map(flush);
        self.z2 = (self.b2.component_mul(u) - self.a2.component_mul(&y)).map(flush);
        y
    }

    /// One sample after an interval of `dt` seconds instead of the nominal period: the
    /// coefficients are those of `dt` (recomputed unless `dt` is the nominal period), the state
    /// carries over. Falls back to the nominal coefficients when `dt` puts a cut-off at or above
    /// Nyquist (callers keep `dt` in a validated range).
    #[inline]
    pub fn step_dt(&mut self, u: &Vector3<f64>, dt: f64) -> Vector3<f64> {
        if dt == self.dt {
            return self.step(u);
        }
        let mut other = match Self::new(self.cutoff.into(), dt) {
            Ok(f) => f,
            Err(_) => *self,
        };
        other.z1 = self.z1;
        other.z2 = self.z2;
        let y = other.step(u);
        self.z1 = other.z1;
        self.z2 = other.z2;
        y
    }

    /// Sets the state to the steady state of a constant input `y`, so that the output is `y`
    /// and stays `y` while the input does (bumpless start at a known output).
    pub fn settle_at(&mut self, y: &Vector3<f64>) {
        for i in 0..3 {
            (self.z1[i], self.z2[i]) = self.coefficients(i).steady_state(y[i]);
        }
    }

    /// Cut-offs (rad/s).
    pub fn cutoff(&self) -> Vector3<f64> {
        self.cutoff
    }

    /// Nominal sample period (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Puts the filter at rest (zero state).
    pub fn reset(&mut self) {
        self.z1 = Vector3::zeros();
        self.z2 = Vector3::zeros();
    }

    /// Internal state `(z1, z2)` of the transposed direct form II.
    pub fn state(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.z1, self.z2)
    }

    /// Sets the internal state `(z1, z2)`.
    pub fn set_state(&mut self, z1: Vector3<f64>, z2: Vector3<f64>) {
        self.z1 = z1;
        self.z2 = z2;
    }

    /// Coefficients of axis `i` (0, 1, 2).
    pub fn coefficients(&self, i: usize) -> Biquad {
        Biquad {
            b0: self.b0[i],
            b1: self.b1[i],
            b2: self.b2[i],
            a1: self.a1[i],
            a2: self.a2[i],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gain(c: &Biquad, w: f64, dt: f64) -> f64 {
        // |H(e^{j w dt})| with complex arithmetic by hand.
        let (s1, c1) = (w * dt).sin_cos();
        let (s2, c2) = (2.0 * w * dt).sin_cos();
        let num = (c.b0 + c.b1 * c1 + c.b2 * c2, -(c.b1 * s1 + c.b2 * s2));
        let den = (1.0 + c.a1 * c1 + c.a2 * c2, -(c.a1 * s1 + c.a2 * s2));
        (num.0.hypot(num.1)) / (den.0.hypot(den.1))
    }

    #[test]
    fn dc_gain_one_and_half_power_at_cutoff() {
        for &(wc, dt) in &[(17.5, 1e-3), (25.0, 1e-3), (20.0, 1e-4), (300.0, 1e-3)] {
            let c = Biquad::butterworth(wc, dt).unwrap();
            // 1 + a1 + a2 = 4 wc² / a0 is a difference of O(1) numbers: rounding ~1e-16 / (wc dt)².
            let dc = (c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2);
            assert!((dc - 1.0).abs() < 1e-9, "{dc}");
            assert!((gain(&c, wc, dt) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        }
    }

    #[test]
    fn step_response_converges_to_one() {
        let mut f = Butterworth3::new([17.5, 25.0, 20.0], 1e-3).unwrap();
        let u = Vector3::new(1.0, -0.5, 0.25);
        let mut y = Vector3::zeros();
        for _ in 0..5000 {
            y = f.step(&u);
        }
        assert!((y - u).norm() < 1e-12);
    }

    #[test]
    fn rejects_cutoff_above_nyquist() {
        assert!(Biquad::butterworth(3200.0, 1e-3).is_err());
        assert!(Biquad::butterworth(0.0, 1e-3).is_err());
        assert!(Biquad::butterworth(10.0, f64::NAN).is_err());
    }
}
