//! PID with reference feedforward, a filtered derivative and back-calculation anti-windup, per
//! axis: the classical baseline next to the ADRCs (`docs/model.md`, section 11).
//!
//! ```text
//! e = r - y,   v_f: first-order filtered difference of y (time constant T_f)
//! tau = M (r'' + kp e + kd (r' - v_f) + ki I),   I <- I + dt e
//! ```
//!
//! Gains from one bandwidth `w` for the double integrator `M q'' = tau`: the closed loop
//! `s³ + kd s² + kp s + ki` is `(s + w)³`, so `kp = 3 w²`, `ki = w³`, `kd = 3 w`; `T_f = 1 / (N w)`.
//! Anti-windup by back-calculation: when the actuators deliver `tau_a` instead of `tau`,
//! `I <- I + (dt / T_t) (tau_a - tau) / (M ki)` with `T_t = sqrt(T_i T_d)`, `T_i = kp / ki`,
//! `T_d = kd / kp` (Astrom and Hagglund).

use nalgebra::Vector3;

use super::Control;
use crate::error::{period, positive, AdrcError, Result};
use crate::model::Robot;

/// Gains of the PID, per axis, in acceleration units (the law multiplies by M).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain kp (1/s²).
    pub kp: Vector3<f64>,
    /// Integral gain ki (1/s³).
    pub ki: Vector3<f64>,
    /// Derivative gain kd (1/s).
    pub kd: Vector3<f64>,
    /// Derivative filter time constant T_f (s).
    pub derivative_filter: Vector3<f64>,
}

impl PidGains {
    /// Default ratio `N` of the derivative filter: `T_f = 1 / (N w)`.
    pub const DEFAULT_FILTER_RATIO: f64 = 10.0;

    /// `kp = 3 w²`, `ki = w³`, `kd = 3 w`, `T_f = 1 / (N w)`: a triple closed-loop pole at `-w`.
    ///
    /// # Errors
    /// `w` or `n` not finite and positive.
    pub fn from_bandwidth(w: [f64; 3], n: f64) -> Result<Self> {
        positive("filter_ratio", n)?;
        for x in w {
            positive("bandwidth", x)?;
        }
        let w = Vector3::from(w);
        Ok(Self {
            kp: 3.0 * w.component_mul(&w),
            ki: w.component_mul(&w).component_mul(&w),
            kd: 3.0 * w,
            derivative_filter: w.map(|x| 1.0 / (n * x)),
        })
    }
}

/// The PID for the three axes. `step` never allocates and cannot fail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    gains: PidGains,
    dt: f64,
    m: Vector3<f64>,
    /// `exp(-dt / T_f)` of the derivative filter.
    alpha: Vector3<f64>,
    /// Back-calculation step `dt / (T_t M ki)` (0 where ki = 0).
    track: Vector3<f64>,
    integral: Vector3<f64>,
    y_prev: Vector3<f64>,
    v_f: Vector3<f64>,
    error: Vector3<f64>,
    tau: Vector3<f64>,
}

impl Pid {
    /// A PID for `robot` (its `M` scales the law) at period `dt` (s).
    ///
    /// # Errors
    /// `dt` outside the control-period range; a negative or non-finite gain; a filter time
    /// constant that is not positive.
    pub fn new(robot: &Robot, gains: PidGains, dt: f64) -> Result<Self> {
        period("dt", dt)?;
        for (name, v) in [("kp", gains.kp), ("ki", gains.ki), ("kd", gains.kd)] {
            for x in v.iter() {
                crate::error::non_negative(name, *x)?;
            }
        }
        for x in gains.derivative_filter.iter() {
            positive("derivative_filter", *x)?;
        }
        // The discrete velocity loop needs kd dt < 2, as K2 of the ADRC (docs/model.md 10).
        if let Some(kd) = gains.kd.iter().find(|k| **k * dt >= 2.0) {
            return Err(AdrcError::OutOfRange {
                name: "kd",
                expected: format!(
                    "< 2 / dt = {} 1/s (discrete stability; from a bandwidth w, kd = 3 w, so \
                     bandwidth < {} rad/s)",
                    2.0 / dt,
                    2.0 / (3.0 * dt)
                ),
                value: *kd,
            });
        }
        let m = robot.inertia();
        let track = Vector3::from_fn(|i, _| {
            let (kp, ki, kd) = (gains.kp[i], gains.ki[i], gains.kd[i]);
            if ki > 0.0 && kp > 0.0 && kd > 0.0 {
                let tt = ((kp / ki) * (kd / kp)).sqrt();
                dt / (tt * m[i] * ki)
            } else {
                0.0
            }
        });
        let mut c = Self {
            gains,
            dt,
            m,
            alpha: gains.derivative_filter.map(|tf| (-dt / tf).exp()),
            track,
            integral: Vector3::zeros(),
            y_prev: Vector3::zeros(),
            v_f: Vector3::zeros(),
            error: Vector3::zeros(),
            tau: Vector3::zeros(),
        };
        Control::reset(&mut c, &Vector3::zeros(), &Vector3::zeros());
        Ok(c)
    }

    /// The gains in use.
    pub fn gains(&self) -> &PidGains {
        &self.gains
    }

    /// The integral state `I` (m s, m s, rad s).
    pub fn integral(&self) -> Vector3<f64> {
        self.integral
    }
}

impl Control for Pid {
    fn dt(&self) -> f64 {
        self.dt
    }

    fn reset(&mut self, y0: &Vector3<f64>, v0: &Vector3<f64>) {
        self.integral = Vector3::zeros();
        self.y_prev = *y0;
        self.v_f = *v0;
        self.error = Vector3::zeros();
        self.tau = Vector3::zeros();
    }

    #[inline]
    fn step(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
    ) -> Vector3<f64> {
        let raw = (y - self.y_prev) / self.dt;
        self.v_f = self.alpha.component_mul(&self.v_f)
            + (Vector3::repeat(1.0) - self.alpha).component_mul(&raw);
        self.y_prev = *y;
        let e = pos_ref - y;
        self.error = e;
        let g = &self.gains;
        let u = acc_ref
            + g.kp.component_mul(&e)
            + g.kd.component_mul(&(vel_ref - self.v_f))
            + g.ki.component_mul(&self.integral);
        self.tau = self.m.component_mul(&u);
        self.integral += self.dt * e;
        self.tau
    }

    /// Back-calculation: the integral moves by `(dt / T_t) (tau_a - tau) / (M ki)`.
    fn set_applied_force(&mut self, tau: &Vector3<f64>) {
        self.integral += self.track.component_mul(&(tau - self.tau));
        self.tau = *tau;
    }

    /// The measurement itself (m, m, rad).
    fn position_estimate(&self) -> Vector3<f64> {
        self.y_prev
    }

    /// The filtered velocity (m/s, m/s, rad/s).
    fn velocity_estimate(&self) -> Vector3<f64> {
        self.v_f
    }

    /// What the integral term compensates, `-M ki I` (N, N, N m).
    fn disturbance(&self) -> Vector3<f64> {
        -self
            .m
            .component_mul(&self.gains.ki.component_mul(&self.integral))
    }

    /// The tracking error `r - y` (m, m, rad).
    fn observer_input(&self) -> Vector3<f64> {
        self.error
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{Disturbance, PaperPlant, PaperPlantConfig};
    use crate::sim::{simulate, Reference};

    fn pid(w: f64) -> Pid {
        Pid::new(
            &Robot::paper(),
            PidGains::from_bandwidth([w; 3], 10.0).unwrap(),
            1e-3,
        )
        .unwrap()
    }

    /// The integral removes a constant disturbance: zero steady-state error, and what the
    /// integral compensates is the disturbance.
    #[test]
    fn integral_rejects_a_constant_disturbance() {
        let robot = Robot::paper();
        let d = Vector3::new(2.0, -1.0, 0.05);
        let cfg = PaperPlantConfig {
            disturbance: Disturbance::Constant(d),
            ..Default::default()
        };
        let mut plant = PaperPlant::new(&robot, cfg, 1e-3).unwrap();
        let n = 8000;
        let z = vec![0.0; 3 * n];
        let r = Reference::new(&z, &z, &z).unwrap();
        let out = simulate(&pid(10.0), &mut plant, &r, Some([0.0; 3])).unwrap();
        let k = n - 1;
        for i in 0..3 {
            assert!(out.pose[3 * k + i].abs() < 1e-6, "axis {i}");
            assert!((out.gamma_hat[3 * k + i] - d[i]).abs() < 1e-3 * (1.0 + d[i].abs()));
        }
    }

    /// `kp, ki, kd` place the triple pole: `(s + w)³ = s³ + 3 w s² + 3 w² s + w³`.
    #[test]
    fn bandwidth_places_a_triple_pole() {
        let g = PidGains::from_bandwidth([2.0, 5.0, 10.0], 8.0).unwrap();
        for (i, w) in [2.0, 5.0, 10.0].into_iter().enumerate() {
            assert_eq!(g.kd[i], 3.0 * w);
            assert_eq!(g.kp[i], 3.0 * w * w);
            assert_eq!(g.ki[i], w * w * w);
            assert_eq!(g.derivative_filter[i], 1.0 / (8.0 * w));
        }
    }

    /// Back-calculation moves the integral against the saturation by the stated step.
    #[test]
    fn back_calculation_unwinds_the_integral() {
        let mut c = pid(10.0);
        let z = Vector3::zeros();
        let tau = c.step(&z, &Vector3::new(1.0, 0.0, 0.0), &z, &z);
        let before = c.integral();
        let applied = Vector3::new(0.5 * tau[0], 0.0, 0.0);
        c.set_applied_force(&applied);
        let g = c.gains;
        let tt = ((g.kp[0] / g.ki[0]) * (g.kd[0] / g.kp[0])).sqrt();
        let m = Robot::paper().inertia()[0];
        let expected = 1e-3 / tt * (applied[0] - tau[0]) / (m * g.ki[0]);
        assert!((c.integral()[0] - before[0] - expected).abs() < 1e-15);
        assert!(c.integral()[0] < before[0]);
    }

    #[test]
    fn gains_are_checked() {
        assert!(PidGains::from_bandwidth([0.0; 3], 10.0).is_err());
        let mut g = PidGains::from_bandwidth([1.0; 3], 10.0).unwrap();
        g.kd = Vector3::repeat(2500.0);
        assert!(Pid::new(&Robot::paper(), g, 1e-3).is_err());
    }
}
