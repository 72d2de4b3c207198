//! Closed-form tuning: every gain of the paper's ADRC (and of the two baselines) from the loop
//! period, the robot model, the declared measurement noise and latency, and the wheel-torque
//! limit. The derivation, its rules and its sources are in `docs/tuning.md`; in short, per axis:
//!
//! - Gao's bandwidth parametrization: closed-loop bandwidth `wn` (`K1 = wn²`, `K2 = 2 zeta wn`)
//!   and observer bandwidth `wo = ratio wn` (Gao 2003 suggests 3 to 10), with the sign-ESO's
//!   linear part at `(s + wo)²` (`C1 = 2 wo`, `C2 = wo²`) and the disturbance filter's cut-off
//!   at `wo` (in the sliding regime the filter *is* the disturbance channel);
//! - `wn` is the smallest of three limits: the **discrete** one `wo dt <= WO_DT_MAX`, the
//!   **latency** one `w_max latency <= LATENCY_PHASE` (the delay's phase lag at the fastest loop,
//!   `w_max = max(c(zeta) wn, wo)` with `c(zeta) wn` the position loop's crossover) and the
//!   **noise** one: the standard deviation of the force that white measurement noise of the
//!   declared std produces through K1, K2 and the observer in its sliding regime is at most
//!   `noise_fraction` times the axis's force limit (found by bisection on an exact H2 norm);
//! - `C3` puts the observer's sliding band `h = C3 dt² / g` at `BAND_SIGMAS` standard deviations
//!   of the innovation (`sqrt(6) sigma`, a second difference of the noise), so that the sign
//!   term stays in its linear regime, and is at least the actuators' reach `F_max / M`.
//!
//! The returned gains pass [`super::stability::check`] for every observer form (the boundary
//! layer at the width of the declared noise).

use nalgebra::{Matrix3, Vector3};

use super::butterworth::Biquad;
use super::gains::Gains;
use super::ladrc::LinearGains;
use super::observer::ObserverKind;
use super::pid::PidGains;
use super::stability;
use crate::error::{non_negative, period, positive, within, AdrcError, Result, MAX_GAIN};
use crate::model::Robot;

/// The declared conditions of a tuning (everything besides the robot and the period).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuneSpec {
    /// Standard deviation of white measurement noise per axis (m, m, rad), >= 0.
    pub noise: [f64; 3],
    /// Measurement latency the loop does not compensate (s), >= 0.
    pub latency: f64,
    /// Largest wheel torque (N m), > 0: the axis force limits are `4 T / r` (x, y) and
    /// `4 T d / r` (theta), the single-axis reach of the minimum-norm allocation.
    pub torque_limit: f64,
    /// `wo / wn`, in [1, 100] (Gao: 3 to 10).
    pub ratio: f64,
    /// Closed-loop damping ratio, in (0, 10].
    pub zeta: f64,
    /// Largest noise-induced force std as a fraction of the axis force limit, in (0, 1].
    pub noise_fraction: f64,
}

impl TuneSpec {
    /// Default `wo / wn`.
    pub const DEFAULT_RATIO: f64 = 5.0;
    /// Default damping ratio (critically damped).
    pub const DEFAULT_ZETA: f64 = 1.0;
    /// Default noise budget: 5 % of the force limit.
    pub const DEFAULT_NOISE_FRACTION: f64 = 0.05;
    /// Default wheel-torque limit (N m): the default motor's stall torque at the wheel.
    pub const DEFAULT_TORQUE_LIMIT: f64 = 1.5;

    /// Checked: each field in its documented range.
    ///
    /// # Errors
    /// [`AdrcError`] naming `noise`, `latency`, `torque_limit`, `ratio`, `zeta` or
    /// `noise_fraction`.
    pub fn validate(&self) -> Result<()> {
        for x in self.noise {
            non_negative("noise", x)?;
        }
        non_negative("latency", self.latency)?;
        within("latency", self.latency, 0.0, 1e3, "s")?;
        positive("torque_limit", self.torque_limit)?;
        within("ratio", self.ratio, 1.0, 100.0, "")?;
        positive("zeta", self.zeta)?;
        within("zeta", self.zeta, 0.0, 10.0, "")?;
        positive("noise_fraction", self.noise_fraction)?;
        within("noise_fraction", self.noise_fraction, 0.0, 1.0, "")?;
        Ok(())
    }
}

impl Default for TuneSpec {
    /// No noise, no latency, the default torque limit and ratios.
    fn default() -> Self {
        Self {
            noise: [0.0; 3],
            latency: 0.0,
            torque_limit: Self::DEFAULT_TORQUE_LIMIT,
            ratio: Self::DEFAULT_RATIO,
            zeta: Self::DEFAULT_ZETA,
            noise_fraction: Self::DEFAULT_NOISE_FRACTION,
        }
    }
}

/// The largest `wo dt`: the bilinear cut-off warps by under 0.4 % and `exp(-wo dt)` stays
/// within 2 % of `1 - wo dt` (the discrete design keeps the continuous one's meaning).
pub const WO_DT_MAX: f64 = 0.2;
/// The largest phase lag (rad, 20 degrees) an uncompensated latency may add at the fastest
/// loop's crossover; the critically damped position loop alone has a 76-degree margin.
pub const LATENCY_PHASE: f64 = 0.35;
/// The sliding band in standard deviations of the innovation.
pub const BAND_SIGMAS: f64 = 3.0;
/// Below this `wn` (rad/s) the noise budget is declared infeasible.
pub const WN_MIN: f64 = 1e-3;

/// Which rule set an axis's bandwidth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// `wo dt = WO_DT_MAX`.
    Discrete,
    /// `w_max latency = LATENCY_PHASE`.
    Latency,
    /// The noise-induced force std reached its budget.
    Noise,
}

impl Limit {
    /// `"discrete"`, `"latency"` or `"noise"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Discrete => "discrete",
            Self::Latency => "latency",
            Self::Noise => "noise",
        }
    }
}

/// A tuning: the gains of the three controllers and how they were reached, per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// The paper's ADRC.
    pub gains: Gains,
    /// The linear ADRC: observer bandwidth `wo`, controller bandwidth `wn`.
    pub linear: LinearGains,
    /// The PID: triple pole at `wn`, derivative filter ratio [`PidGains::DEFAULT_FILTER_RATIO`].
    pub pid: PidGains,
    /// Closed-loop bandwidth (rad/s).
    pub wn: Vector3<f64>,
    /// Observer bandwidth (rad/s).
    pub wo: Vector3<f64>,
    /// The rule that set `wn`.
    pub limit: [Limit; 3],
    /// Axis force limits (N, N, N m).
    pub force_limit: Vector3<f64>,
    /// Predicted std of the force due to the noise (N, N, N m), sliding regime.
    pub tau_noise: Vector3<f64>,
}

/// The crossover of `L(s) = (2 zeta wn s + wn²) / s²` over `wn`:
/// `sqrt(2 zeta² + sqrt(4 zeta⁴ + 1))` (2.058 at zeta = 1).
pub fn crossover_factor(zeta: f64) -> f64 {
    let z2 = zeta * zeta;
    (2.0 * z2 + (4.0 * z2 * z2 + 1.0).sqrt()).sqrt()
}

/// `sum_k h_k²` of the impulse response `h` of the map from a measurement sample to `tau / M`
/// in the sliding regime (docs/tuning.md, section 4):
/// `h = K1 d_k + (K2 - a) (d_k - d_{k-1}) / dt + LPF(d_k - 2 d_{k-1} + d_{k-2}) / dt²`.
///
/// The FIR part is summed directly; the filter's tail after five samples is a homogeneous
/// second-order recursion whose energy is a quadratic form in its state, with the observability
/// Gramian `W = c^T c + A^T W A` solved exactly (three unknowns).
pub fn noise_gain_squared(k1: f64, k2: f64, a: f64, f: &Biquad, dt: f64) -> f64 {
    let d2 = dt * dt;
    // Input to the filter: the second difference of the impulse, over dt².
    let u = [1.0 / d2, -2.0 / d2, 1.0 / d2, 0.0, 0.0];
    let mut yf = [0.0; 5];
    let (mut z1, mut z2) = (0.0, 0.0);
    for k in 0..5 {
        let y = f.b0 * u[k] + z1;
        z1 = f.b1 * u[k] - f.a1 * y + z2;
        z2 = f.b2 * u[k] - f.a2 * y;
        yf[k] = y;
    }
    let kv = (k2 - a) / dt;
    let fir = [k1 + kv, -kv, 0.0, 0.0, 0.0];
    let head: f64 = (0..5).map(|k| (fir[k] + yf[k]).powi(2)).sum();
    // Tail: y_k = -a1 y_{k-1} - a2 y_{k-2} for k >= 5 (the input's last sample is u_2 and the
    // numerator has degree two). State s = (y_4, y_3); y_{k+1} = c s_k with
    // c = (-a1, -a2), s_{k+1} = A s_k, A = [[-a1, -a2], [1, 0]].
    let (p, q) = (-f.a1, -f.a2);
    // W = [[w11, w12], [w12, w22]]; W = c^T c + A^T W A, with A^T W A =
    // [[p² w11 + 2 p w12 + w22, p q w11 + q w12], [., q² w11]].
    let m = Matrix3::new(
        1.0 - p * p,
        -2.0 * p,
        -1.0,
        -p * q,
        1.0 - q,
        0.0,
        -q * q,
        0.0,
        1.0,
    );
    let rhs = Vector3::new(p * p, p * q, q * q);
    let tail = match m.lu().solve(&rhs) {
        Some(w) => {
            let (s1, s2) = (yf[4], yf[3]);
            w[0] * s1 * s1 + 2.0 * w[1] * s1 * s2 + w[2] * s2 * s2
        }
        None => f64::INFINITY,
    };
    head + tail.max(0.0)
}

/// The closed-form tuning (module documentation, `docs/tuning.md`).
///
/// # Errors
/// `dt` outside the period range or `spec` invalid ([`TuneSpec::validate`]); `noise` when no
/// bandwidth above [`WN_MIN`] meets the noise budget, or when the sliding band would need a
/// C3 above [`MAX_GAIN`].
pub fn tune(robot: &Robot, dt: f64, spec: &TuneSpec) -> Result<Tuning> {
    period("dt", dt)?;
    spec.validate()?;
    let (m, mu) = (robot.inertia(), robot.friction());
    let reach = 4.0 * spec.torque_limit / robot.wheel_radius();
    let force_limit = Vector3::new(reach, reach, reach * robot.d());
    let rho = spec.ratio;
    let w_fast = rho.max(crossover_factor(spec.zeta));
    let mut wn = Vector3::zeros();
    let mut limit = [Limit::Discrete; 3];
    let mut tau_noise = Vector3::zeros();
    for i in 0..3 {
        let a = mu[i] / m[i];
        let sigma_tau = |w: f64| -> Result<f64> {
            let f = Biquad::butterworth(rho * w, dt)?;
            let k2 = 2.0 * spec.zeta * w;
            Ok(m[i] * spec.noise[i] * noise_gain_squared(w * w, k2, a, &f, dt).sqrt())
        };
        let mut w = WO_DT_MAX / (rho * dt);
        if spec.latency > 0.0 && LATENCY_PHASE / (w_fast * spec.latency) < w {
            w = LATENCY_PHASE / (w_fast * spec.latency);
            limit[i] = Limit::Latency;
        }
        let budget = spec.noise_fraction * force_limit[i];
        if spec.noise[i] > 0.0 && sigma_tau(w)? > budget {
            // Bisection between a feasible lo and an infeasible hi.
            let (mut lo, mut hi) = (0.0, w);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if sigma_tau(mid)? <= budget {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            if lo < WN_MIN {
                return Err(AdrcError::OutOfRange {
                    name: "noise",
                    expected: format!(
                        "small enough that some wn >= {WN_MIN:e} rad/s keeps the force noise on \
                         {} within {} x the force limit {:.4e} (raise torque_limit or \
                         noise_fraction)",
                        ["x", "y", "theta"][i],
                        spec.noise_fraction,
                        force_limit[i]
                    ),
                    value: spec.noise[i],
                });
            }
            w = lo;
            limit[i] = Limit::Noise;
        }
        wn[i] = w;
        tau_noise[i] = sigma_tau(w)?;
    }
    let wo = rho * wn;
    let c3 = Vector3::from_fn(|i, _| {
        let g = 1.0 + mu[i] / m[i] * dt;
        let band = BAND_SIGMAS * 6f64.sqrt() * spec.noise[i] * g / (dt * dt);
        band.max(force_limit[i] / m[i])
    });
    if let Some(i) = (0..3).find(|&i| c3[i] > MAX_GAIN) {
        return Err(AdrcError::OutOfRange {
            name: "noise",
            expected: format!(
                "such that the sliding band needs C3 <= {MAX_GAIN:e} (C3 = 3 sqrt(6) noise / dt²)"
            ),
            value: spec.noise[i],
        });
    }
    let v = |x: Vector3<f64>| -> [f64; 3] { x.into() };
    let k1 = wn.component_mul(&wn);
    let k2 = 2.0 * spec.zeta * wn;
    let gains = Gains::new(
        v(2.0 * wo),
        v(wo.component_mul(&wo)),
        v(c3),
        v(wo),
        v(k1),
        v(k2),
    )?;
    // Stable in every observer form: the sign forms (no layer) and the boundary layer at the
    // width the declared noise gives it (docs/model.md, section 4.2).
    let none = Vector3::zeros();
    let layer = ObserverKind::BOUNDARY_SIGMAS * Vector3::from(spec.noise);
    for (kind, width) in [
        (ObserverKind::Implicit, &none),
        (ObserverKind::Explicit, &none),
        (ObserverKind::Boundary, &layer),
    ] {
        stability::check(robot, &gains, dt, kind, true, width)?;
    }
    Ok(Tuning {
        gains,
        linear: LinearGains::new(v(wo), v(wn))?,
        pid: PidGains::from_bandwidth(v(wn), PidGains::DEFAULT_FILTER_RATIO)?,
        wn,
        wo,
        limit,
        force_limit,
        tau_noise,
    })
}

impl Gains {
    /// The closed-form tuning's gains ([`tune`], `docs/tuning.md`).
    ///
    /// # Errors
    /// As [`tune`].
    pub fn tune(robot: &Robot, dt: f64, spec: &TuneSpec) -> Result<Self> {
        tune(robot, dt, spec).map(|t| t.gains)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn spec() -> TuneSpec {
        TuneSpec::default()
    }

    /// No noise, no latency: the discrete rule sets `wo = 0.2 / dt`; every gain by hand.
    #[test]
    fn closed_form_values_without_noise_or_latency() {
        let r = Robot::paper();
        let t = tune(&r, 1e-3, &spec()).unwrap();
        let (wo, wn) = (200.0, 40.0);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        for i in 0..3 {
            assert_eq!(t.limit[i], Limit::Discrete);
            assert!(close(t.wo[i], wo) && close(t.wn[i], wn), "{t:?}");
            assert!(close(t.gains.k1[i], wn * wn));
            assert!(close(t.gains.k2[i], 2.0 * wn));
            assert!(close(t.gains.observer.c1[i], 2.0 * wo));
            assert!(close(t.gains.observer.c2[i], wo * wo));
            assert!(close(t.gains.cutoff[i], wo));
            assert!(close(t.linear.observer_bandwidth[i], wo));
            assert!(close(t.linear.controller_bandwidth[i], wn));
            assert!(close(t.pid.kp[i], 3.0 * wn * wn));
            assert!(close(t.pid.ki[i], wn * wn * wn));
            assert!(close(t.pid.kd[i], 3.0 * wn));
            assert_eq!(t.tau_noise[i], 0.0);
        }
        // Force limits 4 T / r = 4 x 1.5 / 0.03 = 200 N, and 200 d = 68 N m; C3 = F / M.
        assert!(close(t.force_limit[0], 200.0) && close(t.force_limit[2], 68.0));
        let m = r.inertia();
        assert!(close(t.gains.observer.c3[0], 200.0 / m[0]));
        assert!(close(t.gains.observer.c3[0], 40.0));
        assert!(close(t.gains.observer.c3[2], 68.0 / m[2]));
    }

    /// Latency 10 ms at ratio 5: `wo latency = 0.35`, so `wn = 0.35 / (5 x 0.01) = 7 rad/s`.
    /// At ratio 1 the position loop's crossover `2.058 wn` is the fastest loop instead.
    #[test]
    fn latency_rule_by_hand() {
        let s = TuneSpec {
            latency: 0.01,
            ..spec()
        };
        let t = tune(&Robot::paper(), 1e-3, &s).unwrap();
        assert!((t.wn[0] - 7.0).abs() < 1e-12, "{}", t.wn[0]);
        assert_eq!(t.limit, [Limit::Latency; 3]);
        let s1 = TuneSpec { ratio: 1.0, ..s };
        let t1 = tune(&Robot::paper(), 1e-3, &s1).unwrap();
        let c = (2.0 + 5f64.sqrt()).sqrt();
        assert!((crossover_factor(1.0) - c).abs() < 1e-15);
        assert!((t1.wn[0] - 0.35 / (c * 0.01)).abs() < 1e-12);
    }

    /// The noise gain's closed form (FIR head plus the Gramian of the filter's tail) equals the
    /// brute-force sum of the squared impulse response.
    #[test]
    fn noise_gain_matches_the_summed_impulse_response() {
        for (wc, dt, k1, k2, a) in [
            (200.0, 1e-3, 1600.0, 80.0, 0.4),
            (20.0, 1e-3, 16.0, 8.0, 0.0),
            (50.0, 1e-2, 4.0, 4.0, 1.0),
            (3000.0, 1e-4, 1e4, 200.0, 0.4),
        ] {
            let f = Biquad::butterworth(wc, dt).unwrap();
            let n = (200.0 / (wc * dt)) as usize + 100;
            let (mut z1, mut z2) = (0.0, 0.0);
            let mut sum = 0.0;
            for k in 0..n {
                let u = match k {
                    0 | 2 => 1.0,
                    1 => -2.0,
                    _ => 0.0,
                } / (dt * dt);
                let y = f.b0 * u + z1;
                z1 = f.b1 * u - f.a1 * y + z2;
                z2 = f.b2 * u - f.a2 * y;
                let fir = match k {
                    0 => k1 + (k2 - a) / dt,
                    1 => -(k2 - a) / dt,
                    _ => 0.0,
                };
                sum += (fir + y).powi(2);
            }
            let g = noise_gain_squared(k1, k2, a, &f, dt);
            assert!((g - sum).abs() <= 1e-9 * sum, "wc {wc}: {g} vs {sum}");
        }
    }

    /// At the noise limit the predicted force std is the budget exactly (bisection).
    #[test]
    fn noise_rule_meets_its_budget() {
        let s = TuneSpec {
            noise: [5e-5, 5e-5, 5e-4],
            ..spec()
        };
        let t = tune(&Robot::paper(), 1e-3, &s).unwrap();
        for i in 0..3 {
            assert_eq!(t.limit[i], Limit::Noise, "axis {i}");
            let budget = s.noise_fraction * t.force_limit[i];
            assert!((t.tau_noise[i] - budget).abs() < 1e-9 * budget, "{t:?}");
        }
        // The sliding band covers 3 std of the innovation: C3 dt² / g = 3 sqrt(6) sigma.
        let r = Robot::paper();
        let g = 1.0 + r.friction()[0] / r.inertia()[0] * 1e-3;
        let band = t.gains.observer.c3[0] * 1e-6 / g;
        assert!((band - 3.0 * 6f64.sqrt() * 5e-5).abs() < 1e-15);
    }

    #[test]
    fn bad_inputs_are_named() {
        let r = Robot::paper();
        let name = |s: TuneSpec, dt: f64| match tune(&r, dt, &s).unwrap_err() {
            AdrcError::NonFinite { name, .. }
            | AdrcError::NonPositive { name, .. }
            | AdrcError::Negative { name, .. }
            | AdrcError::OutOfRange { name, .. } => name,
            e => panic!("{e}"),
        };
        assert_eq!(name(spec(), 0.0), "dt");
        let bad = [
            (
                TuneSpec {
                    noise: [-1.0, 0.0, 0.0],
                    ..spec()
                },
                "noise",
            ),
            (
                TuneSpec {
                    noise: [f64::NAN, 0.0, 0.0],
                    ..spec()
                },
                "noise",
            ),
            (
                TuneSpec {
                    latency: -1e-3,
                    ..spec()
                },
                "latency",
            ),
            (
                TuneSpec {
                    torque_limit: 0.0,
                    ..spec()
                },
                "torque_limit",
            ),
            (
                TuneSpec {
                    torque_limit: f64::INFINITY,
                    ..spec()
                },
                "torque_limit",
            ),
            (
                TuneSpec {
                    ratio: 0.5,
                    ..spec()
                },
                "ratio",
            ),
            (
                TuneSpec {
                    zeta: 0.0,
                    ..spec()
                },
                "zeta",
            ),
            (
                TuneSpec {
                    noise_fraction: 2.0,
                    ..spec()
                },
                "noise_fraction",
            ),
            // 1 m of noise against 1 mN m of torque: no bandwidth meets the budget.
            (
                TuneSpec {
                    noise: [1.0; 3],
                    torque_limit: 1e-3,
                    ..spec()
                },
                "noise",
            ),
        ];
        for (s, n) in bad {
            assert_eq!(name(s, 1e-3), n, "{s:?}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Every tuning is inside the discrete stability region (both observer forms, checked
        /// by `tune` itself and again here), and more noise or more latency never raises wn.
        #[test]
        fn stable_and_monotone(
            dt in 1e-4f64..1e-2,
            noise in 0.0f64..1e-3,
            latency in 0.0f64..0.05,
            torque in 0.1f64..10.0,
            ratio in 3.0f64..10.0,
            grow in 1.01f64..4.0,
        ) {
            let r = Robot::paper();
            let s = TuneSpec { noise: [noise, noise, 10.0 * noise], latency, torque_limit: torque,
                ratio, ..TuneSpec::default() };
            // As wn -> 0 the force noise tends to the friction feed-forward's `mu xh2` with
            // a differenced velocity, `M sigma sqrt(2) a / dt`: above the budget, refused.
            let floor = |s: &TuneSpec, i: usize| {
                let (m, mu) = (r.inertia()[i], r.friction()[i]);
                let reach = 4.0 * s.torque_limit / r.wheel_radius() * if i == 2 { r.d() } else { 1.0 };
                m * s.noise[i] * 2f64.sqrt() * (mu / m) / dt > 0.99 * s.noise_fraction * reach
            };
            let infeasible = |s: &TuneSpec| (0..3).any(|i| floor(s, i));
            prop_assume!(!infeasible(&s));
            let t = tune(&r, dt, &s).unwrap();
            let layer = ObserverKind::BOUNDARY_SIGMAS * Vector3::from(s.noise);
            for (kind, width) in [
                (ObserverKind::Implicit, Vector3::zeros()),
                (ObserverKind::Explicit, Vector3::zeros()),
                (ObserverKind::Boundary, layer),
            ] {
                prop_assert!(stability::check(&r, &t.gains, dt, kind, true, &width).is_ok());
            }
            let ns = TuneSpec { noise: s.noise.map(|x| x * grow + 1e-7), ..s };
            prop_assume!(!infeasible(&ns));
            let noisier = tune(&r, dt, &ns).unwrap();
            let later = tune(&r, dt, &TuneSpec { latency: latency * grow + 1e-4, ..s }).unwrap();
            for i in 0..3 {
                prop_assert!(noisier.wn[i] <= t.wn[i] * (1.0 + 1e-12));
                prop_assert!(later.wn[i] <= t.wn[i] * (1.0 + 1e-12));
                if noisier.limit[i] == Limit::Noise {
                    prop_assert!(noisier.wn[i] < t.wn[i]);
                }
                if later.limit[i] == Limit::Latency {
                    prop_assert!(later.wn[i] < t.wn[i]);
                }
            }
        }
    }
}
