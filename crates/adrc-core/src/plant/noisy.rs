//! Gaussian measurement noise around any plant's measurement.

use nalgebra::Vector3;

use super::{Plant, WheelSignals};
use crate::error::{non_negative, Result};
use crate::rng::Rng;

/// Gaussian measurement noise around any plant's measurement (m, m, rad, standard deviations).
#[derive(Debug, Clone)]
pub struct Noisy<P> {
    pub inner: P,
    sigma: Vector3<f64>,
    rng: Rng,
}

impl<P: Plant> Noisy<P> {
    /// Wraps `inner`; `sigma` >= 0 per axis, noise drawn from a generator seeded with `seed`.
    ///
    /// # Errors
    /// A negative or non-finite sigma.
    pub fn new(inner: P, sigma: [f64; 3], seed: u64) -> Result<Self> {
        for s in sigma {
            non_negative("noise", s)?;
        }
        Ok(Self {
            inner,
            sigma: sigma.into(),
            rng: Rng::new(seed),
        })
    }
}

impl<P: Plant> Plant for Noisy<P> {
    fn dt(&self) -> f64 {
        self.inner.dt()
    }
    fn periods(&self) -> u64 {
        self.inner.periods()
    }
    fn reset(&mut self, q0: &Vector3<f64>, v0: &Vector3<f64>) {
        self.inner.reset(q0, v0);
    }
    fn pose(&self) -> Vector3<f64> {
        self.inner.pose()
    }
    fn velocity(&self) -> Vector3<f64> {
        self.inner.velocity()
    }
    fn lumped_disturbance(&self, tau: &Vector3<f64>) -> Vector3<f64> {
        self.inner.lumped_disturbance(tau)
    }
    fn advance(&mut self, tau: &Vector3<f64>) -> Vector3<f64> {
        self.inner.advance(tau)
    }
    fn measure(&mut self) -> Vector3<f64> {
        let y = self.inner.measure();
        Vector3::from_fn(|i, _| {
            if self.sigma[i] > 0.0 {
                y[i] + self.sigma[i] * self.rng.normal()
            } else {
                y[i]
            }
        })
    }
    fn wheel_signals(&self) -> Option<WheelSignals> {
        self.inner.wheel_signals()
    }
}
