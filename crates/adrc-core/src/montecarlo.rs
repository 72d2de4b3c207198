//! Monte-Carlo runs: many seeded closed-loop trials in parallel (rayon), reduced to per-trial
//! metrics as they run (no trajectory is kept).
//!
//! Trial `i` of a run with seed `s` draws everything random from its own generator, seeded with
//! [`trial_seed`]`(s, i)`, and trials are collected in index order: the results are bit-identical
//! whatever the number of threads.

use nalgebra::Vector3;
use rayon::prelude::*;

use crate::controller::Controller;
use crate::error::{finite, positive, AdrcError, Result};
use crate::plant::Plant;
use crate::rng::{Rng, SplitMix64};
use crate::sim::Reference;

/// Largest number of trials in one call (results are kept in memory).
pub const MAX_TRIALS: usize = 100_000_000;
/// Largest worker-thread count.
pub const MAX_THREADS: usize = 1024;

/// The seed of trial `index` in a run seeded `seed`.
pub fn trial_seed(seed: u64, index: usize) -> u64 {
    let mut sm = SplitMix64::new(seed ^ (index as u64).wrapping_mul(0xd1b5_4a32_d192_ed03));
    sm.next_u64()
}

/// What the metrics of a trial are measured against: the move from `start` to `goal`
/// (m, m, rad) and the normaliser of held axes (see `mecanum_adrc.metrics.overshoot`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    pub start: Vector3<f64>,
    pub goal: Vector3<f64>,
    /// Normaliser (m or rad) of the overshoot of an axis that does not move.
    pub held_scale: Vector3<f64>,
}

impl Move {
    /// Validated: finite poses, positive finite scales.
    ///
    /// # Errors
    /// [`AdrcError`] naming `start`, `goal` or `held_scale`.
    pub fn new(start: [f64; 3], goal: [f64; 3], held_scale: [f64; 3]) -> Result<Self> {
        for i in 0..3 {
            finite("start", start[i])?;
            finite("goal", goal[i])?;
            positive("held_scale", held_scale[i])?;
        }
        Ok(Self {
            start: start.into(),
            goal: goal.into(),
            held_scale: held_scale.into(),
        })
    }
}

/// Metrics of one trial, per axis (x, y, theta) unless noted.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrialMetrics {
    /// Overshoot Mp (%), the definition of `mecanum_adrc.metrics.overshoot`.
    pub overshoot_pct: [f64; 3],
    /// Root-mean-square of `pose - pos_ref` over the run (m, m, rad).
    pub rmse: [f64; 3],
    /// Largest `|pose - pos_ref|` (m, m, rad).
    pub max_abs_error: [f64; 3],
    /// `pose - goal` at the last step (m, m, rad).
    pub final_error: [f64; 3],
    /// Largest `|tau|` (N, N, N m).
    pub peak_abs_tau: [f64; 3],
    /// Largest wheel slip speed over all wheels (m/s); 0 for plants without wheels.
    pub peak_wheel_slip: f64,
    /// Largest armature voltage magnitude (V); 0 for plants without wheels.
    pub peak_voltage: f64,
}

/// Runs one trial (the controller is reset at `mv.start`, the plant too) and reduces it.
pub fn run_trial<P: Plant>(
    controller: &mut Controller,
    plant: &mut P,
    reference: &Reference<'_>,
    mv: &Move,
) -> TrialMetrics {
    let zero = Vector3::zeros();
    controller.reset(&mv.start, &zero);
    plant.reset(&mv.start, &zero);
    let delta = mv.goal - mv.start;
    let mut beyond = Vector3::<f64>::zeros(); // max (q - goal) sign(delta), or max |q - goal|
    let mut sq = Vector3::<f64>::zeros();
    let mut max_err = Vector3::<f64>::zeros();
    let mut peak_tau = Vector3::<f64>::zeros();
    let (mut slip, mut volt) = (0.0f64, 0.0f64);
    let n = reference.len();
    let mut q = plant.pose();
    for k in 0..n {
        let (p, v, a) = reference.row(k);
        q = plant.pose();
        let y = plant.measure(k);
        let tau = controller.step(&y, &p, &v, &a);
        for i in 0..3 {
            let e = q[i] - p[i];
            sq[i] += e * e;
            max_err[i] = max_err[i].max(e.abs());
            peak_tau[i] = peak_tau[i].max(tau[i].abs());
            let past = if delta[i] != 0.0 {
                (q[i] - mv.goal[i]) * delta[i].signum()
            } else {
                (q[i] - mv.goal[i]).abs()
            };
            beyond[i] = beyond[i].max(past);
        }
        let applied = plant.advance(k, &tau);
        if applied != tau {
            controller.set_applied_force(&applied);
        }
        if let Some(w) = plant.wheel_signals() {
            for j in 0..4 {
                slip = slip.max(w.slip[j].abs());
                volt = volt.max(w.voltage[j].abs());
            }
        }
    }
    let mut m = TrialMetrics {
        peak_wheel_slip: slip,
        peak_voltage: volt,
        ..Default::default()
    };
    for i in 0..3 {
        let denom = if delta[i] != 0.0 {
            delta[i].abs()
        } else {
            mv.held_scale[i]
        };
        m.overshoot_pct[i] = 100.0 * beyond[i].max(0.0) / denom;
        m.rmse[i] = (sq[i] / n as f64).sqrt();
        m.max_abs_error[i] = max_err[i];
        m.final_error[i] = q[i] - mv.goal[i];
        m.peak_abs_tau[i] = peak_tau[i];
    }
    m
}

/// Runs trials `first..first + trials` in parallel on `threads` threads (`None`: rayon's
/// default, the number of cores). `make(rng, index)` builds trial `index`'s controller and
/// plant, drawing its random parameters from `rng` (seeded by [`trial_seed`]); results are in
/// index order. Running a range in several calls (for a progress bar) gives the same trials.
///
/// # Errors
/// `trials == 0`, `threads == Some(0)`, or the first error `make` returns.
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo<P, F>(
    first: usize,
    trials: usize,
    seed: u64,
    threads: Option<usize>,
    reference: &Reference<'_>,
    mv: &Move,
    make: F,
) -> Result<Vec<TrialMetrics>>
where
    P: Plant,
    F: Fn(&mut Rng, usize) -> Result<(Controller, P)> + Sync,
{
    if trials == 0 {
        return Err(AdrcError::NonPositive {
            name: "trials",
            value: 0.0,
        });
    }
    if trials > MAX_TRIALS {
        return Err(AdrcError::OutOfRange {
            name: "trials",
            expected: format!("<= {MAX_TRIALS} per call"),
            value: trials as f64,
        });
    }
    if let Some(t) = threads.filter(|t| *t > MAX_THREADS) {
        return Err(AdrcError::OutOfRange {
            name: "threads",
            expected: format!("<= {MAX_THREADS}"),
            value: t as f64,
        });
    }
    let one = |i: usize| -> Result<TrialMetrics> {
        let mut rng = Rng::new(trial_seed(seed, i));
        let (mut ctrl, mut plant) = make(&mut rng, i)?;
        Ok(run_trial(&mut ctrl, &mut plant, reference, mv))
    };
    let run = || {
        (first..first + trials)
            .into_par_iter()
            .map(one)
            .collect::<Result<Vec<_>>>()
    };
    match threads {
        None => run(),
        Some(0) => Err(AdrcError::NonPositive {
            name: "threads",
            value: 0.0,
        }),
        Some(t) => match rayon::ThreadPoolBuilder::new().num_threads(t).build() {
            Ok(pool) => pool.install(run),
            Err(e) => Err(AdrcError::OutOfRange {
                name: "threads",
                expected: format!("a thread count the system can start ({e})"),
                value: t as f64,
            }),
        },
    }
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
            crate::error::non_negative(name, v)?;
            if v >= 1.0 {
                return Err(AdrcError::OutOfRange {
                    name,
                    expected: "a relative half-width in [0, 1)".into(),
                    value: v,
                });
            }
        }
        crate::error::each3("disturbance", disturbance, crate::error::non_negative)?;
        crate::error::each3("noise", noise, crate::error::non_negative)?;
        Ok(Self {
            mass,
            inertia,
            friction,
            disturbance: disturbance.into(),
            motor,
            noise: noise.into(),
        })
    }

    /// Draws one trial's wheeled plant configuration from `base`: multipliers of mass, yaw
    /// inertia, contact and motor friction, R, Kt, Ke, then the sensor-noise seed, in that order.
    pub fn draw_wheeled(
        &self,
        base: &crate::wheeled::WheeledPlantConfig,
        rng: &mut Rng,
    ) -> crate::wheeled::WheeledPlantConfig {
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
        robot: &crate::model::Robot,
        base: &crate::plant::PaperPlantConfig,
        rng: &mut Rng,
    ) -> Result<(crate::plant::PaperPlantConfig, u64)> {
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
        cfg.uncertainty = crate::model::Uncertainty::new(robot, dm, dmu)?;
        cfg.disturbance = crate::plant::Disturbance::Constant(delta);
        Ok((cfg, rng.next_u64()))
    }
}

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
            crate::error::non_negative("noise", s)?;
        }
        Ok(Self {
            inner,
            sigma: sigma.into(),
            rng: Rng::new(seed),
        })
    }
}

impl<P: Plant> Plant for Noisy<P> {
    fn reset(&mut self, q0: &Vector3<f64>, v0: &Vector3<f64>) {
        self.inner.reset(q0, v0);
    }
    fn pose(&self) -> Vector3<f64> {
        self.inner.pose()
    }
    fn velocity(&self) -> Vector3<f64> {
        self.inner.velocity()
    }
    fn lumped_disturbance(&self, k: usize, tau: &Vector3<f64>) -> Vector3<f64> {
        self.inner.lumped_disturbance(k, tau)
    }
    fn advance(&mut self, k: usize, tau: &Vector3<f64>) -> Vector3<f64> {
        self.inner.advance(k, tau)
    }
    fn measure(&mut self, k: usize) -> Vector3<f64> {
        let y = self.inner.measure(k);
        Vector3::from_fn(|i, _| {
            if self.sigma[i] > 0.0 {
                y[i] + self.sigma[i] * self.rng.normal()
            } else {
                y[i]
            }
        })
    }
    fn wheel_signals(&self) -> Option<crate::plant::WheelSignals> {
        self.inner.wheel_signals()
    }
}
