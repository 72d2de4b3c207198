//! Gaussian measurement noise around any plant's measurement, optionally delayed.

use nalgebra::Vector3;

use super::{Plant, WheelSignals};
use crate::error::{non_negative, AdrcError, Result};
use crate::rng::Rng;

/// Gaussian measurement noise around any plant's measurement (m, m, rad, standard deviations),
/// and optionally a delay of whole periods ([`Noisy::with_delay`]): the measurement of period `k`
/// is the inner plant's of period `k - delay`, plus the noise.
#[derive(Debug, Clone)]
pub struct Noisy<P> {
    pub inner: P,
    sigma: Vector3<f64>,
    rng: Rng,
    /// Ring of the inner plant's last `delay + 1` measurements (empty: no delay); `head` is the
    /// newest, taken at the period `sampled`.
    line: Vec<Vector3<f64>>,
    head: usize,
    sampled: Option<u64>,
}

/// Largest delay [`Noisy::with_delay`] accepts (periods), the sensors' own bound.
pub const MAX_DELAY: usize = super::Sensors::MAX_PERIODS;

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
            line: Vec::new(),
            head: 0,
            sampled: None,
        })
    }

    /// With the measurement delayed by `delay` whole periods (0: none, the measurement as it
    /// is). The inner plant is measured once per period, at the first `measure` of the period
    /// (its `periods()` count); the line starts filled with the first measurement after a reset,
    /// as the sensors' delay line does.
    ///
    /// # Errors
    /// `delay > MAX_DELAY`.
    pub fn with_delay(mut self, delay: usize) -> Result<Self> {
        if delay > MAX_DELAY {
            return Err(AdrcError::OutOfRange {
                name: "delay",
                expected: format!("an integer in [0, {MAX_DELAY}] periods"),
                value: delay as f64,
            });
        }
        self.line = if delay == 0 {
            Vec::new()
        } else {
            vec![Vector3::zeros(); delay + 1]
        };
        self.head = 0;
        self.sampled = None;
        Ok(self)
    }

    /// The inner measurement `delay` periods ago (a new sample pushed once per period).
    fn delayed(&mut self) -> Vector3<f64> {
        let k = self.inner.periods();
        if self.sampled != Some(k) {
            let y = self.inner.measure();
            if self.sampled.is_none() {
                self.line.fill(y);
            } else {
                self.head = (self.head + 1) % self.line.len();
                self.line[self.head] = y;
            }
            self.sampled = Some(k);
        }
        // The slot after the newest is the oldest of the full ring of delay + 1 samples.
        self.line[(self.head + 1) % self.line.len()]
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
        self.sampled = None;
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
        let y = if self.line.is_empty() {
            self.inner.measure()
        } else {
            self.delayed()
        };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Robot;
    use crate::plant::{PaperPlant, PaperPlantConfig};

    fn plant() -> PaperPlant {
        PaperPlant::new(&Robot::default(), PaperPlantConfig::default(), 1e-3).unwrap()
    }

    /// Drives the plant with a constant force, measuring once per period: (poses, measurements).
    fn run(noisy: &mut Noisy<PaperPlant>, steps: usize) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
        noisy.reset(&Vector3::zeros(), &Vector3::zeros());
        let tau = Vector3::new(10.0, -5.0, 1.0);
        let (mut poses, mut ys) = (Vec::new(), Vec::new());
        for _ in 0..steps {
            poses.push(noisy.pose());
            ys.push(noisy.measure());
            noisy.advance(&tau);
        }
        (poses, ys)
    }

    #[test]
    fn delay_returns_the_pose_of_delay_periods_ago_first_sample_held() {
        for d in [1usize, 2, 7] {
            let mut n = Noisy::new(plant(), [0.0; 3], 1)
                .unwrap()
                .with_delay(d)
                .unwrap();
            for _ in 0..2 {
                // twice: a reset refills the line
                let (poses, ys) = run(&mut n, 40);
                for (k, y) in ys.iter().enumerate() {
                    assert_eq!(*y, poses[k.saturating_sub(d)], "d {d}, period {k}");
                }
            }
            // measured twice in a period: the same sample
            n.reset(&Vector3::zeros(), &Vector3::zeros());
            n.advance(&Vector3::new(1.0, 0.0, 0.0));
            assert_eq!(n.measure(), n.measure());
        }
    }

    #[test]
    fn zero_delay_is_the_undelayed_noise_bit_for_bit() {
        let sigma = [1e-4, 2e-4, 3e-4];
        let mut a = Noisy::new(plant(), sigma, 9).unwrap();
        let mut b = Noisy::new(plant(), sigma, 9)
            .unwrap()
            .with_delay(0)
            .unwrap();
        assert_eq!(run(&mut a, 50), run(&mut b, 50));
        // the noise is drawn after the delay, from the same stream
        let mut a = Noisy::new(plant(), sigma, 9).unwrap();
        let mut c = Noisy::new(plant(), sigma, 9)
            .unwrap()
            .with_delay(3)
            .unwrap();
        let (pa, ya) = run(&mut a, 50);
        let (pc, yc) = run(&mut c, 50);
        for k in 3..50 {
            let (na, nc) = (ya[k] - pa[k], yc[k] - pc[k - 3]);
            assert!((na - nc).norm() < 1e-12, "period {k}");
        }
    }

    #[test]
    fn a_delay_beyond_the_bound_is_refused() {
        let e = Noisy::new(plant(), [0.0; 3], 1)
            .unwrap()
            .with_delay(MAX_DELAY + 1);
        assert!(matches!(
            e,
            Err(AdrcError::OutOfRange { name: "delay", .. })
        ));
    }
}
