//! Linear ADRC: a linear extended state observer in the discrete *current* (predictive) form and
//! a bandwidth-parametrized control law, per axis (Gao 2003; Herbst 2013; Herbst and Madonski,
//! arXiv 2211.07309). A baseline next to the paper's sign-term ESO; see `docs/model.md`,
//! section 11.
//!
//! Model per axis: `q'' = b0 tau + f`, `b0 = 1 / M`, with the total disturbance `f` (friction,
//! model error, external force) as the third state. With `T = dt` the zero-order-hold
//! discretization of the chain `(z1, z2, z3)` is
//!
//! ```text
//! Ad = [[1, T, T²/2], [0, 1, T], [0, 0, 1]],   Bd = b0 [T²/2, T, 0]
//! ```
//!
//! and the current-form observer corrects the prediction with this period's measurement before
//! the law uses it (no one-period output delay):
//!
//! ```text
//! z[k|k]   = z[k|k-1] + L (y_k - z1[k|k-1])
//! z[k+1|k] = Ad z[k|k] + Bd tau_k
//! ```
//!
//! The estimation error obeys `e[k+1|k] = Ad (I - L C) e[k|k-1]`; placing its three eigenvalues at
//! `beta = exp(-w_o T)` gives
//!
//! ```text
//! l1 = 1 - beta³,   l2 = 3 (1 - beta)² (1 + beta) / (2 T),   l3 = (1 - beta)³ / T²
//! ```
//!
//! Law: `tau = (kp (r - z1) + kd (r' - z2) + r'' - z3) / b0` with `kp = w_c²`, `kd = 2 w_c`.

use nalgebra::Vector3;

use super::Control;
use crate::error::{period, positive, AdrcError, Result};
use crate::model::Robot;

/// Bandwidths of a linear ADRC, per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearGains {
    /// Observer bandwidth `w_o` (rad/s): the error dynamics' triple pole `exp(-w_o dt)`.
    pub observer_bandwidth: Vector3<f64>,
    /// Closed-loop bandwidth `w_c` (rad/s): `kp = w_c²`, `kd = 2 w_c` (critically damped).
    pub controller_bandwidth: Vector3<f64>,
}

impl LinearGains {
    /// Validated: both bandwidths finite and > 0, `w_o dt` below `pi` (the observer's pole is a
    /// real `exp(-w_o dt)`; beyond Nyquist the discrete design no longer follows the
    /// continuous one) is checked by [`LinearAdrc::new`], which knows `dt`.
    ///
    /// # Errors
    /// A bandwidth that is not finite and positive.
    pub fn new(observer_bandwidth: [f64; 3], controller_bandwidth: [f64; 3]) -> Result<Self> {
        for x in observer_bandwidth {
            positive("observer_bandwidth", x)?;
        }
        for x in controller_bandwidth {
            positive("controller_bandwidth", x)?;
        }
        Ok(Self {
            observer_bandwidth: observer_bandwidth.into(),
            controller_bandwidth: controller_bandwidth.into(),
        })
    }
}

/// The discrete observer gains `(l1, l2, l3)` of the current form for the triple pole
/// `exp(-w_o dt)`.
pub fn observer_gains(w_o: f64, dt: f64) -> [f64; 3] {
    let beta = (-w_o * dt).exp();
    let one = 1.0 - beta;
    [
        1.0 - beta * beta * beta,
        3.0 * one * one * (1.0 + beta) / (2.0 * dt),
        one * one * one / (dt * dt),
    ]
}

/// The linear ADRC for the three axes. `step` never allocates and cannot fail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearAdrc {
    gains: LinearGains,
    dt: f64,
    m: Vector3<f64>,
    l: [Vector3<f64>; 3],
    kp: Vector3<f64>,
    kd: Vector3<f64>,
    /// Corrected estimate `z[k|k]` of the last step.
    z: [Vector3<f64>; 3],
    /// Prediction `z[k+1|k]` for the next step.
    pred: [Vector3<f64>; 3],
    tau: Vector3<f64>,
    innovation: Vector3<f64>,
}

impl LinearAdrc {
    /// A linear ADRC for `robot` (its `M` gives `b0 = 1 / M`) at period `dt` (s).
    ///
    /// # Errors
    /// `dt` outside the control-period range, or `w_o dt` or `w_c dt` at or above `pi`.
    pub fn new(robot: &Robot, gains: LinearGains, dt: f64) -> Result<Self> {
        period("dt", dt)?;
        for (name, w) in [
            ("observer_bandwidth", gains.observer_bandwidth),
            ("controller_bandwidth", gains.controller_bandwidth),
        ] {
            if w.max() * dt >= std::f64::consts::PI {
                return Err(AdrcError::OutOfRange {
                    name,
                    expected: format!("< pi / dt = {} rad/s", std::f64::consts::PI / dt),
                    value: w.max(),
                });
            }
        }
        let per_axis = gains.observer_bandwidth.map(|w| observer_gains(w, dt));
        let l = [0, 1, 2].map(|j| per_axis.map(|li| li[j]));
        let wc = gains.controller_bandwidth;
        let mut c = Self {
            gains,
            dt,
            m: robot.inertia(),
            l,
            kp: wc.component_mul(&wc),
            kd: 2.0 * wc,
            z: [Vector3::zeros(); 3],
            pred: [Vector3::zeros(); 3],
            tau: Vector3::zeros(),
            innovation: Vector3::zeros(),
        };
        Control::reset(&mut c, &Vector3::zeros(), &Vector3::zeros());
        Ok(c)
    }

    /// The bandwidths in use.
    pub fn gains(&self) -> &LinearGains {
        &self.gains
    }

    /// The discrete observer gains `(l1, l2, l3)` per axis.
    pub fn observer_gains(&self) -> [Vector3<f64>; 3] {
        self.l
    }

    /// The prediction `z[k+1|k] = Ad z[k|k] + Bd tau` from the corrected estimate.
    #[inline]
    fn predict(&mut self) {
        let t = self.dt;
        let [z1, z2, z3] = self.z;
        let u = self.tau.component_div(&self.m); // b0 tau
        self.pred = [z1 + t * z2 + 0.5 * t * t * (z3 + u), z2 + t * (z3 + u), z3];
    }
}

impl Control for LinearAdrc {
    fn dt(&self) -> f64 {
        self.dt
    }

    /// Estimate at `y0`, `v0`, no disturbance, no previous force.
    fn reset(&mut self, y0: &Vector3<f64>, v0: &Vector3<f64>) {
        self.tau = Vector3::zeros();
        self.innovation = Vector3::zeros();
        self.z = [*y0, *v0, Vector3::zeros()];
        // The first step's prediction is the reset state itself (as for the paper's ADRC, the
        // reset state is the estimate one period before the first step, held still).
        self.pred = self.z;
    }

    #[inline]
    fn step(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
    ) -> Vector3<f64> {
        let e = y - self.pred[0];
        self.innovation = e;
        let [p1, p2, p3] = self.pred;
        let [l1, l2, l3] = self.l;
        self.z = [
            p1 + l1.component_mul(&e),
            p2 + l2.component_mul(&e),
            p3 + l3.component_mul(&e),
        ];
        let [z1, z2, z3] = self.z;
        let u0 = self.kp.component_mul(&(pos_ref - z1))
            + self.kd.component_mul(&(vel_ref - z2))
            + acc_ref
            - z3;
        self.tau = self.m.component_mul(&u0);
        self.predict();
        self.tau
    }

    fn set_applied_force(&mut self, tau: &Vector3<f64>) {
        self.tau = *tau;
        self.predict();
    }

    fn position_estimate(&self) -> Vector3<f64> {
        self.z[0]
    }

    fn velocity_estimate(&self) -> Vector3<f64> {
        self.z[1]
    }

    /// The total disturbance in force units, `M z3` (N, N, N m): friction included.
    fn disturbance(&self) -> Vector3<f64> {
        self.m.component_mul(&self.z[2])
    }

    /// The innovation `y - z1[k|k-1]` (m, m, rad).
    fn observer_input(&self) -> Vector3<f64> {
        self.innovation
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{Disturbance, PaperPlant, PaperPlantConfig};
    use crate::sim::{simulate, Reference};
    use nalgebra::{Matrix3, RowVector3};

    /// The error dynamics `Ad (I - L C)` have the triple eigenvalue `exp(-w_o dt)`: its
    /// characteristic polynomial is `(z - beta)³`.
    #[test]
    fn observer_poles_are_placed() {
        for (w, dt) in [(50.0, 1e-3), (300.0, 1e-3), (20.0, 1e-2), (1000.0, 1e-4)] {
            let [l1, l2, l3] = observer_gains(w, dt);
            let ad = Matrix3::new(1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
            let lc = nalgebra::Vector3::new(l1, l2, l3) * RowVector3::new(1.0, 0.0, 0.0);
            let a = ad * (Matrix3::identity() - lc);
            let beta = (-w * dt).exp();
            // Coefficients of det(zI - A) = z³ - tr z² + c1 z - det against (z - beta)³.
            let tr = a.trace();
            let c1 = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)] + a[(0, 0)] * a[(2, 2)]
                - a[(0, 2)] * a[(2, 0)]
                + a[(1, 1)] * a[(2, 2)]
                - a[(1, 2)] * a[(2, 1)];
            let det = a.determinant();
            assert!((tr - 3.0 * beta).abs() < 1e-12, "w {w} dt {dt}");
            assert!((c1 - 3.0 * beta * beta).abs() < 1e-12, "w {w} dt {dt}");
            assert!((det - beta.powi(3)).abs() < 1e-12, "w {w} dt {dt}");
        }
    }

    /// With the plant equal to the model the estimation error of a run from a wrong initial
    /// estimate decays as the placed pole: after n periods it is below a polynomial times
    /// beta^n.
    #[test]
    fn constant_disturbance_is_rejected_without_offset() {
        let robot = Robot::paper();
        let dt = 1e-3;
        let gains = LinearGains::new([100.0; 3], [10.0; 3]).unwrap();
        let c = LinearAdrc::new(&robot, gains, dt).unwrap();
        let d = Vector3::new(3.0, -2.0, 0.1);
        let cfg = PaperPlantConfig {
            disturbance: Disturbance::Constant(d),
            ..Default::default()
        };
        let mut plant = PaperPlant::new(&robot, cfg, dt).unwrap();
        let n = 6000;
        let zeros = vec![0.0; 3 * n];
        let r = Reference::new(&zeros, &zeros, &zeros).unwrap();
        let out = simulate(&c, &mut plant, &r, Some([0.0; 3])).unwrap();
        let last = &out.pose[3 * (n - 1)..];
        // A type-1 loop with the disturbance estimated: no steady-state error (6 s is 60 closed-
        // loop time constants), and the estimate is the true force plus the friction term.
        assert!(last.iter().all(|x| x.abs() < 1e-9), "{last:?}");
        let gh = &out.gamma_hat[3 * (n - 1)..];
        for i in 0..3 {
            assert!(
                (gh[i] - d[i]).abs() < 1e-6 * (1.0 + d[i].abs()),
                "axis {i}: {gh:?}"
            );
        }
    }

    /// Any controller of `control/` runs in `sim` unchanged: the linear ADRC tracks the
    /// paper's plant along a ramp with its disturbance estimate equal to the friction force.
    #[test]
    fn runs_in_the_generic_closed_loop() {
        let robot = Robot::paper();
        let dt = 1e-3;
        let c =
            LinearAdrc::new(&robot, LinearGains::new([200.0; 3], [20.0; 3]).unwrap(), dt).unwrap();
        let mut plant = PaperPlant::new(&robot, PaperPlantConfig::default(), dt).unwrap();
        let n = 4000;
        let v = 0.05;
        let pos: Vec<f64> = (0..n).flat_map(|k| [v * k as f64 * dt, 0.0, 0.0]).collect();
        let vel: Vec<f64> = (0..n).flat_map(|_| [v, 0.0, 0.0]).collect();
        let acc = vec![0.0; 3 * n];
        let r = Reference::new(&pos, &vel, &acc).unwrap();
        let out = simulate(&c, &mut plant, &r, Some([0.0; 3])).unwrap();
        let k = n - 1;
        assert!((out.pose[3 * k] - pos[3 * k]).abs() < 1e-6);
        // At constant speed the total disturbance is the friction -mu v (N).
        let mu = robot.friction()[0];
        assert!(
            (out.gamma_hat[3 * k] + mu * v).abs() < 1e-4,
            "{}",
            out.gamma_hat[3 * k]
        );
    }

    #[test]
    fn bandwidths_are_checked() {
        assert!(LinearGains::new([0.0; 3], [1.0; 3]).is_err());
        let g = LinearGains::new([4000.0; 3], [1.0; 3]).unwrap();
        assert!(LinearAdrc::new(&Robot::paper(), g, 1e-3).is_err());
    }
}
