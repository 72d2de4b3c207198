//! Measurement-latency compensation (`docs/model.md`, section 6.1): the observer runs on the
//! delayed measurement with the force sent that many periods earlier, and a predictor carries
//! its estimate forward over the delay with the nominal model and the forces sent since.
//!
//! The forces are kept in a fixed ring of [`MAX_LATENCY`]` + 1` slots inside the controller:
//! nothing is allocated per step.

use nalgebra::Vector3;

use super::kernel::{Lanes, LANES};
use crate::error::{AdrcError, Result};
use crate::model::Robot;

/// Largest declared latency (periods).
pub const MAX_LATENCY: usize = 64;
/// Ring slots: the forces of the last `MAX_LATENCY + 1` periods.
pub(super) const SLOTS: usize = MAX_LATENCY + 1;

/// Checked latency (periods): at most [`MAX_LATENCY`].
///
/// # Errors
/// [`AdrcError::OutOfRange`] naming `latency`.
pub fn latency(periods: usize) -> Result<usize> {
    if periods <= MAX_LATENCY {
        Ok(periods)
    } else {
        Err(AdrcError::OutOfRange {
            name: "latency",
            expected: format!("a whole number of control periods in [0, {MAX_LATENCY}]"),
            value: periods as f64,
        })
    }
}

/// The predictor's constants and the ring of sent forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Delay {
    /// Declared latency d (periods); 0: off.
    pub periods: usize,
    /// Sent forces (N, N, N m); `sent[head]` is the last one.
    pub sent: [Lanes; SLOTS],
    pub head: usize,
    /// Exact zero-order hold of the nominal `M qdd + mu qd = f` over one period:
    /// `q' = q + alpha v + beta f`, `v' = phi v + gamma f`.
    phi: Lanes,
    alpha: Lanes,
    beta: Lanes,
    gamma: Lanes,
    inv_dt: f64,
    /// Prediction of the last step: pose now (m, m, rad) and mean velocity over the last
    /// period (m/s, m/s, rad/s).
    pub q: Lanes,
    pub v: Lanes,
}

/// Exact zero-order hold of `M qdd + mu qd = f` over `dt`: `(phi, alpha, beta, gamma)` with
/// `x = a dt`, `phi = exp(-x)`, `alpha = dt s1`, `beta = dt² s2 / M`, `gamma = dt s1 / M`,
/// `s1 = (1 - exp(-x)) / x`, `s2 = (x - 1 + exp(-x)) / x²`: with `expm1` for `x >= 0.01`, by
/// their Taylor series to the `x^5` term below (truncation below 1e-16 relative; the closed
/// forms lose digits to cancellation for small x, and are 0 / 0 at x = 0).
pub(super) fn zoh(m: f64, mu: f64, dt: f64) -> (f64, f64, f64, f64) {
    let x = mu / m * dt;
    let (s1, s2) = if x < 1e-2 {
        let series = |c: [f64; 6]| c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci);
        (
            series([
                1.0,
                -1.0 / 2.0,
                1.0 / 6.0,
                -1.0 / 24.0,
                1.0 / 120.0,
                -1.0 / 720.0,
            ]),
            series([
                1.0 / 2.0,
                -1.0 / 6.0,
                1.0 / 24.0,
                -1.0 / 120.0,
                1.0 / 720.0,
                -1.0 / 5040.0,
            ]),
        )
    } else {
        let em1 = (-x).exp_m1();
        (-em1 / x, (x + em1) / (x * x))
    };
    ((-x).exp(), dt * s1, dt * dt * s2 / m, dt * s1 / m)
}

impl Delay {
    /// The predictor of `robot`'s nominal model at period `dt` (s) for `periods` of latency.
    pub(super) fn new(robot: &Robot, dt: f64, periods: usize) -> Self {
        let (m, mu) = (robot.inertia(), robot.friction());
        let z = [0, 1, 2].map(|i| zoh(m[i], mu[i], dt));
        let lane = |f: fn(&(f64, f64, f64, f64)) -> f64| [f(&z[0]), f(&z[1]), f(&z[2]), 0.0];
        Self {
            periods,
            sent: [[0.0; LANES]; SLOTS],
            head: 0,
            phi: lane(|c| c.0),
            alpha: lane(|c| c.1),
            beta: lane(|c| c.2),
            gamma: lane(|c| c.3),
            inv_dt: 1.0 / dt,
            q: [0.0; LANES],
            v: [0.0; LANES],
        }
    }

    /// Whether a latency is declared.
    #[inline]
    pub(super) fn is_on(&self) -> bool {
        self.periods > 0
    }

    /// No force sent yet (a full reset): the robot was at rest under no force before.
    pub(super) fn clear(&mut self) {
        self.sent = [[0.0; LANES]; SLOTS];
        self.head = 0;
    }

    /// The force sent `j` periods before the last one (`j = 0`: the last).
    #[inline]
    pub(super) fn ago(&self, j: usize) -> Lanes {
        self.sent[(self.head + SLOTS - j) % SLOTS]
    }

    /// Records the force sent this period.
    #[inline]
    pub(super) fn push(&mut self, tau: &Lanes) {
        self.head = (self.head + 1) % SLOTS;
        self.sent[self.head] = *tau;
    }

    /// Replaces the last sent force by the one actually applied.
    #[inline]
    pub(super) fn replace_last(&mut self, tau: &Lanes) {
        self.sent[self.head] = *tau;
    }

    /// The observer's estimate at the measurement's time `t_{k-d}` (position `x1`, mean
    /// velocity `vbar` over the period before it), carried to `t_k` with the forces sent since
    /// plus `extra` (the disturbance estimate with rejection on). Call before pushing `tau_k`.
    /// Stores and returns `(q, v)`: the pose at `t_k` and the mean velocity over
    /// `[t_{k-1}, t_k]`.
    #[inline]
    pub(super) fn predict(&mut self, x1: &Lanes, vbar: &Lanes, extra: &Lanes) -> (Lanes, Lanes) {
        let d = self.periods;
        let f0 = self.ago(d);
        let mut q = *x1;
        let mut v = [0.0; LANES];
        let mut mean = *vbar;
        for i in 0..LANES {
            // The end-of-period velocity from the mean one: dt vbar = alpha v_prev + beta f.
            let f = f0[i] + extra[i];
            let v_prev = if self.alpha[i] > 0.0 {
                (vbar[i] / self.inv_dt - self.beta[i] * f) / self.alpha[i]
            } else {
                0.0
            };
            v[i] = self.phi[i] * v_prev + self.gamma[i] * f;
        }
        // The forces sent since, oldest first: from slot head - (d - 1) up to head.
        let mut at = (self.head + SLOTS + 1 - d) % SLOTS;
        for _ in 0..d {
            let fj = self.sent[at];
            at = if at + 1 == SLOTS { 0 } else { at + 1 };
            for i in 0..LANES {
                let f = fj[i] + extra[i];
                let dq = self.alpha[i] * v[i] + self.beta[i] * f;
                q[i] += dq;
                mean[i] = dq * self.inv_dt;
                v[i] = self.phi[i] * v[i] + self.gamma[i] * f;
            }
        }
        self.q = q;
        self.v = mean;
        (q, mean)
    }

    /// The sent forces as rows, oldest first (for snapshots).
    pub(super) fn rows(&self) -> impl Iterator<Item = Vector3<f64>> + '_ {
        (0..SLOTS)
            .rev()
            .map(|j| self.ago(j))
            .map(|l| Vector3::new(l[0], l[1], l[2]))
    }
}
