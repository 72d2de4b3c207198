//! Measurement-latency compensation (`docs/model.md`, section 6.1): the observer runs on the
//! delayed measurement with the force held over the interval it spans, and a predictor carries
//! its estimate forward over the delay with the nominal model and the forces sent since.
//!
//! A latency `L = (d + f) dt` is d whole periods and a fraction `0 <= f < 1`. The prediction
//! over the d whole periods is linear in their d forces with fixed weights, so it is computed
//! from three running weighted sums of the window (`Sums`), each updated per step by the force
//! entering and the one leaving: O(1) per step whatever d. Rounding in running sums with
//! removal would random-walk for ever (and the position sum integrates the plain sum's error),
//! so a second set of sums (`shadow`) is built from empty over each stretch of d steps, adding
//! only, and replaces the running one when it holds exactly the window: the error is that of at
//! most 2 d updates, bounded over any run length, and every step costs the same.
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
/// Relative tolerance within which a latency given in seconds is a whole number of periods
/// (`|L / dt - round(L / dt)| <= WHOLE_PERIODS * max(1, L / dt)`): `0.003 / 0.001` is
/// 2.9999999999999996 in floating point, and means 3 periods.
pub const WHOLE_PERIODS: f64 = 1e-9;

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

/// The error of a latency declared twice, in periods (`latency`) and in seconds (`latency_time`
/// = `seconds`).
pub fn both_given(seconds: f64) -> AdrcError {
    AdrcError::OutOfRange {
        name: "latency_time",
        expected: "left out when latency (periods) is given: declare one of the two".into(),
        value: seconds,
    }
}

/// A latency of `seconds` at the period `dt` (s) as `(d, f)`, `seconds = (d + f) dt` with d
/// whole periods and `0 <= f < 1` (`f = 0` within [`WHOLE_PERIODS`]).
///
/// # Errors
/// [`AdrcError`] naming `latency_time`: not finite, negative, or more than [`MAX_LATENCY`]
/// periods.
pub fn latency_time(seconds: f64, dt: f64) -> Result<(usize, f64)> {
    crate::error::finite("latency_time", seconds)?;
    if seconds < 0.0 {
        return Err(AdrcError::Negative {
            name: "latency_time",
            value: seconds,
        });
    }
    let periods = seconds / dt;
    let whole = periods.round();
    if (periods - whole).abs() <= WHOLE_PERIODS * periods.max(1.0) {
        return latency(whole as usize)
            .map(|d| (d, 0.0))
            .map_err(|_| too_long(seconds, dt));
    }
    if periods > MAX_LATENCY as f64 {
        return Err(too_long(seconds, dt));
    }
    let d = periods.floor();
    Ok((d as usize, periods - d))
}

fn too_long(seconds: f64, dt: f64) -> AdrcError {
    AdrcError::OutOfRange {
        name: "latency_time",
        expected: format!(
            "at most {MAX_LATENCY} control periods ({:e} s at dt = {dt:e} s)",
            MAX_LATENCY as f64 * dt
        ),
        value: seconds,
    }
}

/// The declared latency of a controller's options as `(d, f)` (see [`latency_time`]).
///
/// # Errors
/// As [`latency`] and [`latency_time`]; both given (even `periods = Some(0)`):
/// [`both_given`].
pub fn declared(periods: Option<usize>, seconds: Option<f64>, dt: f64) -> Result<(usize, f64)> {
    match (periods, seconds) {
        (Some(_), Some(s)) => Err(both_given(s)),
        (None, Some(s)) => latency_time(s, dt),
        (p, None) => latency(p.unwrap_or(0)).map(|d| (d, 0.0)),
    }
}

/// Weighted sums over the newest forces of the ring, by age `a` (0: the newest), with
/// `S_a = 1 + phi + ... + phi^(a-1)` (`S_0 = 0`): `p = sum tau_a`, `b = sum S_a tau_a`,
/// `a1 = sum_{a >= 1} phi^(a-1) tau_a`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Sums {
    pub p: Lanes,
    pub b: Lanes,
    pub a1: Lanes,
}

/// The predictor's constants, the ring of sent forces and the window sums.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Delay {
    /// Declared latency `(d + f) dt`: d whole periods and the fraction f in [0, 1).
    pub periods: usize,
    pub fraction: f64,
    on: bool,
    /// Sent forces (N, N, N m); `sent[head]` is the last one.
    pub sent: [Lanes; SLOTS],
    pub head: usize,
    /// The sums over the d newest forces (the window), and over the `count` newest (the
    /// shadow being built, `count < d`).
    pub sums: Sums,
    pub shadow: Sums,
    pub count: usize,
    /// Exact zero-order hold of the nominal `M qdd + mu qd = f` over one period:
    /// `q' = q + alpha v + beta f`, `v' = phi v + gamma f` (0 on the padding lane).
    phi: Lanes,
    /// `S_d` and `phi^(d-1)` (in the updates of `b` and `a1`).
    s_d: Lanes,
    phi_d1: Lanes,
    /// The prediction folded into two affine maps (built in `Delay::new`, section 6.1): the pose at
    /// `t_k` and the mean velocity over the last period from the estimate, the forces
    /// `tau_(k-d-1)`, `tau_(k-d-2)`, the window sums, the newest force and the disturbance.
    q_of: Fold,
    v_of: Fold,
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

/// Coefficients of an affine map of the prediction's inputs per lane: the estimate's mean
/// velocity `vbar`, the forces `t1 = tau_(k-d-1)` and `t2 = tau_(k-d-2)`, the window sums `p`,
/// `b`, `a1`, the newest force and the disturbance estimate `e` held over the delay (the pose
/// does not depend on `a1` and the newest force, the mean velocity not on `p` and `b`: zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Fold {
    vbar: Lanes,
    t1: Lanes,
    t2: Lanes,
    p: Lanes,
    b: Lanes,
    a1: Lanes,
    newest: Lanes,
    e: Lanes,
}

/// `(S_(n-1), S_n, sum_{a<n} S_a, phi^(n-1))` for `n >= 1` (`S_a = sum_{m<a} phi^m`).
fn geometric(phi: f64, n: usize) -> (f64, f64, f64, f64) {
    let (mut s, mut total, mut power) = (0.0, 0.0, 1.0);
    let (mut s_prev, mut power_prev) = (0.0, 1.0);
    for _ in 0..n {
        total += s;
        s_prev = s;
        power_prev = power;
        s = 1.0 + phi * s;
        power *= phi;
    }
    (s_prev, s, total, power_prev)
}

impl Delay {
    /// The predictor of `robot`'s nominal model at period `dt` (s) for a latency of
    /// `(periods + fraction) dt`.
    pub(super) fn new(robot: &Robot, dt: f64, periods: usize, fraction: f64) -> Self {
        let (m, mu) = (robot.inertia(), robot.friction());
        let (mut q_of, mut v_of) = (Fold::default(), Fold::default());
        let (mut phi, mut s_d, mut phi_d1) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let whole = periods > 0;
        for i in 0..3 {
            // Over one period, over f dt (`_f`) and over (1 - f) dt (`_g`).
            let (ph, alpha, beta, gamma) = zoh(m[i], mu[i], dt);
            let (phi_f, alpha_f, beta_f, gamma_f) = zoh(m[i], mu[i], fraction * dt);
            let (phi_g, alpha_g, beta_g, gamma_g) = zoh(m[i], mu[i], (1.0 - fraction) * dt);
            let (s_prev, s, total, power_prev) = geometric(ph, periods.max(1));
            phi[i] = ph;
            if whole {
                (s_d[i], phi_d1[i]) = (s, power_prev);
            }
            // Each quantity of the chain as (coefficient of vbar, of f1, of f2), f1 = t1 + e,
            // f2 = t2 + e. The velocity v_s at the start of the sample interval, from
            // dt vbar = alpha v_s + (beta_f + alpha_g gamma_f) f2 + beta_g f1:
            let vs = [
                dt / alpha,
                -beta_g / alpha,
                -(beta_f + alpha_g * gamma_f) / alpha,
            ];
            // At the period boundary t_(k-d-1) inside it (f dt under f2):
            let vb = [phi_f * vs[0], phi_f * vs[1], phi_f * vs[2] + gamma_f];
            // At the sample time t_k - L ((1 - f) dt under f1):
            let vk = [phi_g * vb[0], phi_g * vb[1] + gamma_g, phi_g * vb[2]];
            // Pose at t_(k-d) (f dt under f1, from the sample: x1 + ...) and velocity there:
            let q0 = [alpha_f * vk[0], alpha_f * vk[1] + beta_f, alpha_f * vk[2]];
            let v0 = [ph * vb[0], ph * vb[1] + gamma, ph * vb[2]];
            // The d whole periods: q = q0 + alpha S_d v0 + beta (p + d e) + alpha gamma
            // (b + e sum_{a<d} S_a); the velocity at t_(k-1): phi^(d-1) v0 + gamma (a1 +
            // S_(d-1) e), or vb when d = 0.
            let (w_v, w_e) = if whole {
                (alpha * s, beta * periods as f64 + alpha * gamma * total)
            } else {
                (0.0, 0.0)
            };
            let q = [0, 1, 2].map(|j| q0[j] + w_v * v0[j]);
            let (v_last, v_e, v_a1) = if whole {
                ([0, 1, 2].map(|j| power_prev * v0[j]), gamma * s_prev, gamma)
            } else {
                (vb, 0.0, 0.0)
            };
            q_of.vbar[i] = q[0];
            q_of.t1[i] = q[1];
            q_of.t2[i] = q[2];
            q_of.p[i] = if whole { beta } else { 0.0 };
            q_of.b[i] = if whole { alpha * gamma } else { 0.0 };
            q_of.e[i] = q[1] + q[2] + w_e;
            // Mean velocity over the last period: (alpha v_last + beta (newest + e)) / dt.
            let (a, b) = (alpha / dt, beta / dt);
            v_of.vbar[i] = a * v_last[0];
            v_of.t1[i] = a * v_last[1];
            v_of.t2[i] = a * v_last[2];
            v_of.a1[i] = a * v_a1;
            v_of.newest[i] = b;
            v_of.e[i] = a * (v_last[1] + v_last[2] + v_e) + b;
        }
        Self {
            periods,
            fraction,
            on: periods > 0 || fraction > 0.0,
            sent: [[0.0; LANES]; SLOTS],
            head: 0,
            sums: Sums::default(),
            shadow: Sums::default(),
            count: 0,
            phi,
            s_d,
            phi_d1,
            q_of,
            v_of,
            q: [0.0; LANES],
            v: [0.0; LANES],
        }
    }

    /// Whether a latency is declared.
    #[inline]
    pub(super) fn is_on(&self) -> bool {
        self.on
    }

    /// The declared latency in periods, `d + f`.
    pub(super) fn total(&self) -> f64 {
        self.periods as f64 + self.fraction
    }

    /// No force sent yet (a full reset): the robot was at rest under no force before.
    pub(super) fn clear(&mut self) {
        self.sent = [[0.0; LANES]; SLOTS];
        self.head = 0;
        self.sums = Sums::default();
        self.shadow = Sums::default();
        self.count = 0;
    }

    /// The force sent `j` periods before the last one (`j = 0`: the last).
    #[inline]
    pub(super) fn ago(&self, j: usize) -> Lanes {
        // head < SLOTS and j <= SLOTS: one conditional subtraction instead of a division.
        let at = self.head + SLOTS - j;
        self.sent[if at >= SLOTS { at - SLOTS } else { at }]
    }

    /// The force the observer takes as held over its last sample interval
    /// `[t_(k-1) - L, t_k - L]`: `tau_(k-d-1)`, and with a fraction f its time average
    /// `(1 - f) tau_(k-d-1) + f tau_(k-d-2)` (the interval holds the one for `(1 - f) dt`, the
    /// other for `f dt`).
    #[inline]
    pub(super) fn observer_force(&self) -> Lanes {
        let last = self.ago(self.periods);
        if self.fraction == 0.0 {
            return last;
        }
        let before = self.ago(self.periods + 1);
        let f = self.fraction;
        let mut out = [0.0; LANES];
        for i in 0..LANES {
            out[i] = (1.0 - f) * last[i] + f * before[i];
        }
        out
    }

    /// Records the force sent this period and moves the window sums on by one period (the
    /// force of age d - 1 leaves, this one enters).
    #[inline]
    pub(super) fn push(&mut self, tau: &Lanes) {
        let d = self.periods;
        if d > 0 {
            let (old, newest) = (self.ago(d - 1), self.ago(0));
            let has = if self.count > 0 { 1.0 } else { 0.0 };
            let (w, sh) = (&mut self.sums, &mut self.shadow);
            for i in 0..LANES {
                // Every age grows by one: S_(a+1) = 1 + phi S_a, phi^a = phi phi^(a-1).
                w.b[i] = self.phi[i] * w.b[i] + w.p[i] - self.s_d[i] * old[i];
                w.a1[i] = self.phi[i] * w.a1[i] + newest[i] - self.phi_d1[i] * old[i];
                w.p[i] = w.p[i] - old[i] + tau[i];
                sh.b[i] = self.phi[i] * sh.b[i] + sh.p[i];
                sh.a1[i] = self.phi[i] * sh.a1[i] + has * newest[i];
                sh.p[i] += tau[i];
            }
            self.count += 1;
            if self.count == d {
                // The shadow holds exactly the window, with the rounding of d additions only.
                self.sums = self.shadow;
                self.shadow = Sums::default();
                self.count = 0;
            }
        }
        self.head = if self.head + 1 == SLOTS {
            0
        } else {
            self.head + 1
        };
        self.sent[self.head] = *tau;
    }

    /// Replaces the last sent force by the one actually applied (its weight is 1 in `p` only).
    #[inline]
    pub(super) fn replace_last(&mut self, tau: &Lanes) {
        if self.periods > 0 {
            let last = self.sent[self.head];
            for i in 0..LANES {
                let change = tau[i] - last[i];
                self.sums.p[i] += change;
                if self.count > 0 {
                    self.shadow.p[i] += change;
                }
            }
        }
        self.sent[self.head] = *tau;
    }

    /// The sums over the `n` newest forces by their definition (O(n), for the tests), and the
    /// same sums of `|tau|` (their scale).
    #[cfg(test)]
    pub(super) fn direct_sums(&self, n: usize) -> (Sums, Sums) {
        let (mut s, mut scale) = (Sums::default(), Sums::default());
        for i in 0..LANES {
            let (mut s_a, mut power) = (0.0, 1.0); // S_a, and phi^(a-1) for a >= 1
            for a in 0..n {
                let t = self.ago(a)[i];
                s.p[i] += t;
                s.b[i] += s_a * t;
                scale.p[i] += t.abs();
                scale.b[i] += s_a * t.abs();
                if a >= 1 {
                    s.a1[i] += power * t;
                    scale.a1[i] += power * t.abs();
                    power *= self.phi[i];
                }
                s_a = 1.0 + self.phi[i] * s_a;
            }
        }
        (s, scale)
    }

    /// The estimate at the measurement's time `t_k - L` (position `x1`, mean velocity `vbar`
    /// over the sample interval before it) carried to `t_k` with the forces sent since plus
    /// `extra` (the disturbance estimate with rejection on): over the partial period
    /// `[t_k - L, t_(k-d)]` under `tau_(k-d-1)`, then the d whole periods from the window sums.
    /// Call before pushing `tau_k`. Stores and returns `(q, v)`: the pose at `t_k` and the mean
    /// velocity over `[t_(k-1), t_k]`.
    #[inline]
    pub(super) fn predict(&mut self, x1: &Lanes, vbar: &Lanes, extra: &Lanes) -> (Lanes, Lanes) {
        let d = self.periods;
        // Forces over [t_(k-d-1), t_(k-d)] and [t_(k-d-2), t_(k-d-1)] (the latter weighs only
        // with a fraction, when d < MAX_LATENCY), and over the last period.
        let (t1, t2) = (self.ago(d), self.ago((d + 1).min(MAX_LATENCY)));
        let newest = self.ago(0);
        let (w, a, b) = (&self.sums, &self.q_of, &self.v_of);
        let mut q = [0.0; LANES];
        let mut mean = [0.0; LANES];
        for i in 0..LANES {
            q[i] = x1[i]
                + a.vbar[i] * vbar[i]
                + a.t1[i] * t1[i]
                + a.t2[i] * t2[i]
                + a.p[i] * w.p[i]
                + a.b[i] * w.b[i]
                + a.e[i] * extra[i];
            mean[i] = b.vbar[i] * vbar[i]
                + b.t1[i] * t1[i]
                + b.t2[i] * t2[i]
                + b.a1[i] * w.a1[i]
                + b.newest[i] * newest[i]
                + b.e[i] * extra[i];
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

    /// Restores the ring (rows oldest first), the window sums, the shadow and its count from a
    /// snapshot. The sums are derived state stored exactly, so that the restored controller
    /// continues bit-identically (like the observer's carried prediction); they are not
    /// checked against the ring, whose recomputation differs from them by the rounding of
    /// forces that have left it (large ones before a window of zeros would make any tolerance
    /// refuse a real snapshot). A wrong one would be replaced by the shadow within 2 d steps.
    ///
    /// # Errors
    /// Non-finite forces or sums, or a count that is not a whole number below d.
    pub(super) fn restore(
        &mut self,
        rows: &[Vector3<f64>; SLOTS],
        sums: Sums,
        shadow: Sums,
        count: f64,
    ) -> Result<()> {
        let bad = |what: &str, value: f64| AdrcError::OutOfRange {
            name: "state",
            expected: format!("{what} (latency compensation)"),
            value,
        };
        let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        let lanes_finite = |s: &Sums| {
            [s.p, s.b, s.a1]
                .iter()
                .all(|l| l.iter().all(|x| x.is_finite()))
        };
        if !(rows.iter().all(finite) && lanes_finite(&sums) && lanes_finite(&shadow)) {
            return Err(bad("finite sent forces and window sums", f64::NAN));
        }
        let limit = self.periods.max(1) as f64;
        if !(count.fract() == 0.0 && (0.0..limit).contains(&count)) {
            return Err(bad("a shadow count below the whole periods", count));
        }
        for (j, r) in rows.iter().enumerate() {
            self.sent[j] = [r[0], r[1], r[2], 0.0];
        }
        self.head = SLOTS - 1;
        self.count = count as usize;
        self.sums = sums;
        self.shadow = shadow;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The prediction by its definition, O(d): the zero-order hold over each sub-interval in
    /// turn (computed here from `zoh`, not from the predictor's folded constants): the velocity
    /// `v_s` at the start of the sample interval `[s_(k-1), s_k]` solved from its mean
    /// (`f dt` under `tau_(k-d-2)`, then `(1 - f) dt` under `tau_(k-d-1)`), then `f dt` to
    /// `t_(k-d)` under `tau_(k-d-1)`, then the d periods one by one.
    fn predict_direct(
        robot: &Robot,
        dt: f64,
        dl: &Delay,
        x1: &Lanes,
        vbar: &Lanes,
        extra: &Lanes,
    ) -> (Lanes, Lanes) {
        let (d, f) = (dl.periods, dl.fraction);
        let (m, mu) = (robot.inertia(), robot.friction());
        let mut q = *x1;
        let mut mean = [0.0; LANES];
        for i in 0..3 {
            let (phi, alpha, beta, gamma) = zoh(m[i], mu[i], dt);
            let (pf, af, bf, gf) = zoh(m[i], mu[i], f * dt);
            let (pg, ag, bg, gg) = zoh(m[i], mu[i], (1.0 - f) * dt);
            let f1 = dl.ago(d)[i] + extra[i];
            let f2 = if f > 0.0 {
                dl.ago(d + 1)[i] + extra[i]
            } else {
                0.0
            };
            // dt vbar = (af vs + bf f2) + (ag (pf vs + gf f2) + bg f1), solved for vs.
            let vs = (dt * vbar[i] - bf * f2 - ag * gf * f2 - bg * f1) / (af + ag * pf);
            let vb = pf * vs + gf * f2; // at the period boundary inside the sample interval
            let vk = pg * vb + gg * f1; // at the sample time
            q[i] += af * vk + bf * f1; // to t_(k-d)
            let mut v = pf * vk + gf * f1;
            let mut v_last = vb;
            for j in (0..d).rev() {
                let fj = dl.ago(j)[i] + extra[i];
                v_last = v;
                q[i] += alpha * v + beta * fj;
                v = phi * v + gamma * fj;
            }
            mean[i] = (alpha * v_last + beta * (dl.ago(0)[i] + extra[i])) / dt;
        }
        (q, mean)
    }

    fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (scale + a.abs().max(b.abs()))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The O(1) predictor (window sums kept by adding and removing) equals the direct O(d)
        /// sum, for every d in 0..=64, a fraction or none, friction or none, random forces
        /// (with replaced last forces) and a random estimate.
        #[test]
        fn window_sums_equal_the_direct_prediction(
            d in 0usize..=MAX_LATENCY,
            frac in prop_oneof![Just(0.0), 0.001f64..0.999],
            friction in prop_oneof![Just(0.0), 0.01f64..50.0],
            dt in 1e-4f64..5e-3,
            forces in proptest::collection::vec(proptest::array::uniform3(-50.0f64..50.0), 1..300),
            replace in proptest::collection::vec(any::<bool>(), 300),
            x1 in proptest::array::uniform3(-2.0f64..2.0),
            vbar in proptest::array::uniform3(-2.0f64..2.0),
            extra in proptest::array::uniform3(-5.0f64..5.0),
        ) {
            let frac = if d == MAX_LATENCY { 0.0 } else { frac };
            let robot = Robot::new(4.7, 0.03, 0.255, 0.085, 0.1573, 6.75e-5, [friction; 3]).unwrap();
            let mut dl = Delay::new(&robot, dt, d, frac);
            for (k, f) in forces.iter().enumerate() {
                dl.push(&[f[0], f[1], f[2], 0.0]);
                if replace[k] {
                    dl.replace_last(&[0.5 * f[1], f[0], -f[2], 0.0]);
                }
            }
            let lane = |v: [f64; 3]| [v[0], v[1], v[2], 0.0];
            let (x1, vbar, extra) = (lane(x1), lane(vbar), lane(extra));
            let (want_q, want_v) = predict_direct(&robot, dt, &dl, &x1, &vbar, &extra);
            let (q, v) = dl.predict(&x1, &vbar, &extra);
            // Scale: what the terms are made of (forces over the window times their weights).
            let fmax = 55.0 / robot.inertia().min();
            let span = (d as f64 + 2.0) * dt;
            for i in 0..3 {
                let sq = 2.0 + 2.0 * span + fmax * span * span;
                let sv = 2.0 + fmax * span;
                prop_assert!(close(q[i], want_q[i], sq, 1e-13), "q {i}: {} {}", q[i], want_q[i]);
                prop_assert!(close(v[i], want_v[i], sv, 1e-13), "v {i}: {} {}", v[i], want_v[i]);
            }
            let (direct, scale) = dl.direct_sums(d);
            for (g, w, s) in [(dl.sums.p, direct.p, scale.p), (dl.sums.b, direct.b, scale.b), (dl.sums.a1, direct.a1, scale.a1)] {
                for i in 0..LANES {
                    prop_assert!((g[i] - w[i]).abs() <= 1e-13 * s[i] + 1e-300);
                }
            }
        }
    }

    /// Over 10^7 steps (frictionless, phi = 1: nothing decays, the worst case for running sums)
    /// the window sums stay within rounding of their recomputation: the error does not grow.
    #[test]
    fn window_sums_stay_exact_over_ten_million_steps() {
        let frictionless = Robot::new(4.7, 0.03, 0.255, 0.085, 0.1573, 6.75e-5, [0.0; 3]).unwrap();
        let mut worst_early: f64 = 0.0;
        let mut worst: f64 = 0.0;
        for (robot, d, steps) in [
            (frictionless, MAX_LATENCY, 10_000_000usize),
            (frictionless, 37, 2_000_000),
            (Robot::paper(), 20, 2_000_000),
        ] {
            let mut dl = Delay::new(&robot, 1e-3, d, 0.0);
            let mut rng = crate::rng::Rng::new(7);
            let mut offset = 0.0;
            for k in 0..steps {
                // A force with a large slowly varying offset: removal cancels most of it.
                if k % 1000 == 0 {
                    offset = 200.0 * (rng.uniform() - 0.5);
                }
                let t = [
                    offset + rng.uniform() - 0.5,
                    1e-3 * rng.uniform(),
                    -offset,
                    0.0,
                ];
                dl.push(&t);
                if k % 99_991 == 0 || k + 1 == steps {
                    let (want, scale) = dl.direct_sums(d);
                    for (g, w, s) in [
                        (dl.sums.p, want.p, scale.p),
                        (dl.sums.b, want.b, scale.b),
                        (dl.sums.a1, want.a1, scale.a1),
                    ] {
                        for i in 0..3 {
                            let rel = (g[i] - w[i]).abs() / s[i];
                            if k < 200_000 {
                                worst_early = worst_early.max(rel);
                            }
                            worst = worst.max(rel);
                        }
                    }
                }
            }
        }
        eprintln!(
            "window sums: worst relative error {worst:.2e} (first 2e5 steps {worst_early:.2e})"
        );
        assert!(worst < 1e-13, "{worst}");
    }

    #[test]
    fn latency_time_splits_into_periods_and_a_fraction() {
        assert_eq!(latency_time(0.003, 1e-3).unwrap(), (3, 0.0));
        assert_eq!(latency_time(0.0, 1e-3).unwrap(), (0, 0.0));
        assert_eq!(latency_time(0.064, 1e-3).unwrap(), (MAX_LATENCY, 0.0));
        let (d, f) = latency_time(2.5e-3, 1e-3).unwrap();
        assert_eq!(d, 2);
        assert!((f - 0.5).abs() < 1e-12);
        let (d, f) = latency_time(0.4e-3, 1e-3).unwrap();
        assert_eq!(d, 0);
        assert!((f - 0.4).abs() < 1e-12);
        for (bad, what) in [
            (f64::NAN, "finite"),
            (-1e-3, ">= 0"),
            (0.0645, "at most 64"),
            (f64::INFINITY, "finite"),
        ] {
            let e = latency_time(bad, 1e-3).unwrap_err().to_string();
            assert!(e.starts_with("latency_time") && e.contains(what), "{e}");
        }
        for periods in [2, 0] {
            // Declared twice, even as Some(0): refused by name.
            let e = declared(Some(periods), Some(2e-3), 1e-3)
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with("latency_time") && e.contains("latency (periods)"),
                "{e}"
            );
        }
        assert_eq!(declared(None, None, 1e-3).unwrap(), (0, 0.0));
        assert_eq!(declared(Some(0), None, 1e-3).unwrap(), (0, 0.0));
    }
}
