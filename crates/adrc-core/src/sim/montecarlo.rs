//! Monte-Carlo runs: many seeded closed-loop trials in parallel (rayon), reduced to per-trial
//! metrics as they run (no trajectory is kept).
//!
//! Trial `i` of a run with seed `s` draws everything random from its own generator, seeded with
//! [`trial_seed`]`(s, i)`, and trials are collected in index order: the results are bit-identical
//! whatever the number of threads.

use nalgebra::Vector3;
use rayon::prelude::*;

use super::randomization::Randomization;
use super::{matching_periods, Reference};
use crate::control::Control;
use crate::error::{finite, positive, AdrcError, Result};
use crate::plant::{AnyPlant, Noisy, PaperPlant, Plant, WheeledPlant};
use crate::rng::{Rng, SplitMix64};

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
    /// The trial failed a sanity bound ([`TrialMetrics::fails_sanity`]).
    pub failed: bool,
}

/// Sanity bound on the heading: a trial whose `|theta - theta_ref|` ever exceeds 0.05 rad (2.9
/// degrees, five times the 0.01 rad the wheeled loop is specified to hold) has lost the
/// heading.
pub const FAIL_THETA_ERROR: f64 = 0.05;
/// Sanity bound on the final error per axis: 10 times the move's tolerance (2 mm, 2 mrad:
/// the p95 RMSE the loop is specified to hold).
pub const FAIL_FINAL_ERROR: f64 = 0.02;

impl TrialMetrics {
    /// `max |theta error| > FAIL_THETA_ERROR`, `|final error| > FAIL_FINAL_ERROR` on an
    /// axis, or a metric not finite.
    pub fn fails_sanity(&self) -> bool {
        let finite = self
            .rmse
            .iter()
            .chain(self.max_abs_error.iter())
            .chain(self.final_error.iter())
            .all(|x| x.is_finite());
        !finite
            || self.max_abs_error[2] > FAIL_THETA_ERROR
            || self.final_error.iter().any(|e| e.abs() > FAIL_FINAL_ERROR)
    }
}

/// Trials `first .. first + trials` on `threads` worker threads, as given by a caller (64-bit
/// counts): `trials` in `[1, MAX_TRIALS]`, `first + trials` representable, `threads` in
/// `[1, MAX_THREADS]`.
///
/// # Errors
/// [`AdrcError`] naming `trials`, `first` or `threads`.
pub fn trial_range(
    first: u64,
    trials: u64,
    threads: Option<u64>,
) -> Result<(usize, usize, Option<usize>)> {
    if trials == 0 || trials > MAX_TRIALS as u64 {
        return Err(AdrcError::OutOfRange {
            name: "trials",
            expected: format!("an integer in [1, {MAX_TRIALS}] per call"),
            value: trials as f64,
        });
    }
    let first = usize::try_from(first)
        .ok()
        .filter(|f| f.checked_add(trials as usize).is_some())
        .ok_or(AdrcError::OutOfRange {
            name: "first",
            expected: "such that first + trials fits in 64 bits".into(),
            value: first as f64,
        })?;
    let threads = match threads {
        Some(t) if t == 0 || t > MAX_THREADS as u64 => {
            return Err(AdrcError::OutOfRange {
                name: "threads",
                expected: format!("an integer in [1, {MAX_THREADS}]"),
                value: t as f64,
            })
        }
        Some(t) => Some(t as usize),
        None => None,
    };
    Ok((first, trials as usize, threads))
}

/// Runs one trial (the controller is reset at `mv.start`, the plant too) and reduces it.
pub fn run_trial<C: Control, P: Plant>(
    controller: &mut C,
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
        let y = plant.measure();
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
        let applied = plant.advance(&tau);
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
    m.failed = m.fails_sanity();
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
pub fn monte_carlo<C, P, F>(
    first: usize,
    trials: usize,
    seed: u64,
    threads: Option<usize>,
    reference: &Reference<'_>,
    mv: &Move,
    make: F,
) -> Result<Vec<TrialMetrics>>
where
    C: Control,
    P: Plant,
    F: Fn(&mut Rng, usize) -> Result<(C, P)> + Sync,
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

/// Randomized trials of `controller` on plants drawn around `prototype` by `randomization`
/// (its ranges, then Gaussian measurement noise and the measurement delay): the trial builder
/// of every plant kind, one `match` per run. Trial `i` is the same whatever `first`, `trials` and `threads`.
///
/// # Errors
/// The plant's period differs from the controller's; as [`monte_carlo`].
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo_randomized<C: Control + Clone + Sync>(
    controller: &C,
    prototype: &AnyPlant,
    randomization: &Randomization,
    first: usize,
    trials: usize,
    seed: u64,
    threads: Option<usize>,
    reference: &Reference<'_>,
    mv: &Move,
) -> Result<Vec<TrialMetrics>> {
    matching_periods(controller.dt(), prototype.dt())?;
    let noise: [f64; 3] = randomization.noise.into();
    match prototype {
        AnyPlant::Paper(p) => {
            let (robot, base, dt) = (*p.robot(), p.config().clone(), p.dt());
            monte_carlo(first, trials, seed, threads, reference, mv, |rng, _| {
                let (cfg, noise_seed) = randomization.draw_paper(&robot, &base, rng)?;
                let plant = Noisy::new(PaperPlant::new(&robot, cfg, dt)?, noise, noise_seed)?
                    .with_delay(randomization.delay)?;
                Ok((controller.clone(), plant))
            })
        }
        AnyPlant::Wheeled(p) => {
            let (robot, base, dt) = (*p.robot(), *p.config(), p.dt());
            monte_carlo(first, trials, seed, threads, reference, mv, |rng, _| {
                let (cfg, noise_seed) = randomization.draw_wheeled_trial(&base, rng);
                let plant = Noisy::new(WheeledPlant::new(&robot, cfg, dt)?, noise, noise_seed)?
                    .with_delay(randomization.delay)?;
                Ok((controller.clone(), plant))
            })
        }
    }
}
