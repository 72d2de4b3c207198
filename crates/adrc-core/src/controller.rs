//! The ADRC controller of eq. 17 (corrected, see `docs/model.md`, section 6): observer, disturbance
//! filter and control law with feedforward of the reference acceleration.

use nalgebra::Vector3;

use crate::butterworth::Butterworth3;
use crate::error::{each3, finite, non_negative, positive, Result};
use crate::model::Robot;
use crate::observer::{Observer, ObserverGains, ObserverKind};

/// Every gain of the scheme, per axis (x, y, theta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Observer gains C1, C2, C3.
    pub observer: ObserverGains,
    /// Butterworth cut-offs w_c (rad/s).
    pub cutoff: Vector3<f64>,
    /// Position gain K1 (1/s²).
    pub k1: Vector3<f64>,
    /// Velocity gain K2 (1/s).
    pub k2: Vector3<f64>,
}

impl Gains {
    /// Paper cut-offs (17.5, 25, 20) rad/s.
    pub const PAPER_CUTOFF: [f64; 3] = [17.5, 25.0, 20.0];
    /// Default closed-loop natural frequency (rad/s), not in the paper.
    pub const DEFAULT_WN: f64 = 5.0;
    /// Default closed-loop damping ratio, not in the paper (critically damped).
    pub const DEFAULT_ZETA: f64 = 1.0;

    /// Validated gains. C1, C2, C3, K1, K2 finite and >= 0; cut-offs finite and > 0.
    ///
    /// # Errors
    /// [`AdrcError`] naming the gain.
    pub fn new(
        c1: [f64; 3],
        c2: [f64; 3],
        c3: [f64; 3],
        cutoff: [f64; 3],
        k1: [f64; 3],
        k2: [f64; 3],
    ) -> Result<Self> {
        Ok(Self {
            observer: ObserverGains::new(c1, c2, c3)?,
            cutoff: each3("cutoff", cutoff, positive)?.into(),
            k1: each3("k1", k1, non_negative)?.into(),
            k2: each3("k2", k2, non_negative)?.into(),
        })
    }

    /// `K1 = wn²`, `K2 = 2 zeta wn` per axis, with the paper's observer gains and cut-offs.
    ///
    /// # Errors
    /// `wn` not finite and positive, `zeta` negative or non-finite.
    pub fn from_bandwidth(wn: [f64; 3], zeta: [f64; 3]) -> Result<Self> {
        each3("wn", wn, positive)?;
        each3("zeta", zeta, non_negative)?;
        let wn = Vector3::from(wn);
        let zeta = Vector3::from(zeta);
        Ok(Self {
            observer: ObserverGains::paper(),
            cutoff: Self::PAPER_CUTOFF.into(),
            k1: wn.component_mul(&wn),
            k2: 2.0 * zeta.component_mul(&wn),
        })
    }

    /// The paper's observer gains and cut-offs with the default wn = 5 rad/s, zeta = 1.
    pub fn paper() -> Self {
        let k = Self::DEFAULT_WN;
        Self {
            observer: ObserverGains::paper(),
            cutoff: Self::PAPER_CUTOFF.into(),
            k1: Vector3::repeat(k * k),
            k2: Vector3::repeat(2.0 * Self::DEFAULT_ZETA * k),
        }
    }
}

impl Default for Gains {
    fn default() -> Self {
        Self::paper()
    }
}

/// Options of a controller besides the gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOptions {
    /// Control period (s).
    pub dt: f64,
    /// Observer discretization.
    pub observer: ObserverKind,
    /// Subtract the disturbance estimate (the ADRC term) from the control law.
    pub rejection: bool,
}

impl ControllerOptions {
    /// Default control period: 1 ms (1 kHz).
    pub const DEFAULT_DT: f64 = 1e-3;
}

impl Default for ControllerOptions {
    fn default() -> Self {
        Self {
            dt: Self::DEFAULT_DT,
            observer: ObserverKind::Implicit,
            rejection: true,
        }
    }
}

/// The full ADRC loop for the three axes. `step` never allocates and cannot fail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    robot: Robot,
    gains: Gains,
    options: ControllerOptions,
    m: Vector3<f64>,
    mu: Vector3<f64>,
    m_c3: Vector3<f64>,
    observer: Observer,
    filter: Butterworth3,
    tau_prev: Vector3<f64>,
    gamma_hat: Vector3<f64>,
    filter_output: Vector3<f64>,
}

impl Controller {
    /// A controller for `robot` with `gains`, at rest at the origin.
    ///
    /// # Errors
    /// `dt` not finite and positive, or a cut-off at or above the Nyquist frequency `pi / dt`.
    pub fn new(robot: Robot, gains: Gains, options: ControllerOptions) -> Result<Self> {
        let dt = positive("dt", options.dt)?;
        Ok(Self {
            robot,
            gains,
            options,
            m: robot.inertia(),
            mu: robot.friction(),
            m_c3: robot.inertia().component_mul(&gains.observer.c3),
            observer: Observer::new(&robot, gains.observer, dt, options.observer)?,
            filter: Butterworth3::new(gains.cutoff.into(), dt)?,
            tau_prev: Vector3::zeros(),
            gamma_hat: Vector3::zeros(),
            filter_output: Vector3::zeros(),
        })
    }

    /// Observer at `y0` (m, m, rad) moving at `v0` (m/s, m/s, rad/s), filter at rest, no previous
    /// force: the next `step` continues from there without a jump in the estimate.
    pub fn reset(&mut self, y0: &Vector3<f64>, v0: &Vector3<f64>) {
        self.observer.reset(y0, v0);
        self.filter.reset();
        self.tau_prev = Vector3::zeros();
        self.gamma_hat = Vector3::zeros();
        self.filter_output = Vector3::zeros();
    }

    /// One control period: measured pose `y` (m, m, rad), reference position, velocity and
    /// acceleration; returns the generalized force `tau` (N, N, N m), world frame.
    #[inline]
    pub fn step(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
    ) -> Vector3<f64> {
        let s = self.observer.update(y, &self.tau_prev);
        let z = self.filter.step(&s);
        self.filter_output = z;
        self.gamma_hat = self.m_c3.component_mul(&z);
        let x2 = self.observer.x2();
        let e1 = y - pos_ref;
        let e2 = x2 - vel_ref;
        let v = acc_ref - self.gains.k1.component_mul(&e1) - self.gains.k2.component_mul(&e2);
        let mut tau = self.mu.component_mul(&x2) + self.m.component_mul(&v);
        if self.options.rejection {
            tau -= self.gamma_hat;
        }
        self.tau_prev = tau;
        tau
    }

    /// [`Self::step`] that first checks that every input is finite.
    ///
    /// # Errors
    /// [`AdrcError::NonFinite`] naming the first non-finite input; the state is left untouched.
    pub fn step_checked(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
    ) -> Result<Vector3<f64>> {
        for (name, v) in [
            ("y", y),
            ("pos_ref", pos_ref),
            ("vel_ref", vel_ref),
            ("acc_ref", acc_ref),
        ] {
            for x in v.iter() {
                finite(name, *x)?;
            }
        }
        Ok(self.step(y, pos_ref, vel_ref, acc_ref))
    }

    /// Steps once per row of flat row-major `N x 3` slices (equal lengths, a multiple of 3);
    /// returns the forces, `N x 3` row-major. Rows beyond the shortest slice are ignored.
    pub fn step_batch(&mut self, y: &[f64], pos: &[f64], vel: &[f64], acc: &[f64]) -> Vec<f64> {
        let n = y.len().min(pos.len()).min(vel.len()).min(acc.len()) / 3;
        let row = |a: &[f64], k: usize| Vector3::new(a[3 * k], a[3 * k + 1], a[3 * k + 2]);
        let mut out = Vec::with_capacity(3 * n);
        for k in 0..n {
            let tau = self.step(&row(y, k), &row(pos, k), &row(vel, k), &row(acc, k));
            out.extend_from_slice(tau.as_slice());
        }
        out
    }

    /// Tells the observer which force was actually applied over the period that the last `step`
    /// started, when it differs from the one returned (actuator saturation, rate limits):
    /// anti-windup. Call it after `step` and before the next one.
    #[inline]
    pub fn set_applied_force(&mut self, tau: &Vector3<f64>) {
        self.tau_prev = *tau;
    }

    /// The robot model in use.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    /// The gains in use.
    pub fn gains(&self) -> &Gains {
        &self.gains
    }
    /// The options in use.
    pub fn options(&self) -> &ControllerOptions {
        &self.options
    }
    /// The observer (state and gains).
    pub fn observer(&self) -> &Observer {
        &self.observer
    }
    /// Disturbance estimate Gamma_hat of the last step (N, N, N m).
    pub fn disturbance(&self) -> Vector3<f64> {
        self.gamma_hat
    }
    /// Butterworth output of the last step (dimensionless).
    pub fn filter_output(&self) -> Vector3<f64> {
        self.filter_output
    }
    /// Force the observer takes as applied over the current period (N, N, N m): the last `step`'s
    /// output, or what [`Self::set_applied_force`] set.
    pub fn last_force(&self) -> Vector3<f64> {
        self.tau_prev
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::AdrcError;

    #[test]
    fn gains_from_bandwidth() {
        let g = Gains::from_bandwidth([5.0, 4.0, 2.0], [1.0, 0.5, 0.7]).unwrap();
        assert_eq!(g.k1, Vector3::new(25.0, 16.0, 4.0));
        assert_eq!(g.k2, Vector3::new(10.0, 4.0, 2.8));
        assert_eq!(
            Gains::paper(),
            Gains::from_bandwidth([5.0; 3], [1.0; 3]).unwrap()
        );
        assert!(Gains::from_bandwidth([0.0, 1.0, 1.0], [1.0; 3]).is_err());
        assert!(Gains::new(
            [250.0; 3],
            [15.0; 3],
            [2.5; 3],
            [17.5, 25.0, f64::NAN],
            [1.0; 3],
            [1.0; 3]
        )
        .is_err());
    }

    #[test]
    fn at_rest_on_target_outputs_zero() {
        let mut c =
            Controller::new(Robot::paper(), Gains::paper(), ControllerOptions::default()).unwrap();
        let q = Vector3::new(0.5, -0.5, 0.1);
        c.reset(&q, &Vector3::zeros());
        for _ in 0..10 {
            let tau = c.step(&q, &q, &Vector3::zeros(), &Vector3::zeros());
            assert_eq!(tau, Vector3::zeros());
        }
    }

    #[test]
    fn feedforward_is_m_times_acceleration() {
        let robot = Robot::paper();
        let mut c = Controller::new(robot, Gains::paper(), ControllerOptions::default()).unwrap();
        c.reset(&Vector3::zeros(), &Vector3::zeros());
        let a = Vector3::new(1.0, -2.0, 0.5);
        let tau = c.step(&Vector3::zeros(), &Vector3::zeros(), &Vector3::zeros(), &a);
        assert!((tau - robot.inertia().component_mul(&a)).norm() < 1e-12);
    }

    #[test]
    fn rejects_nyquist_and_non_finite_measurements() {
        let opts = ControllerOptions {
            dt: 0.2,
            ..Default::default()
        };
        assert!(Controller::new(Robot::paper(), Gains::paper(), opts).is_err());
        let mut c =
            Controller::new(Robot::paper(), Gains::paper(), ControllerOptions::default()).unwrap();
        let z = Vector3::zeros();
        let err = c
            .step_checked(&Vector3::new(f64::NAN, 0.0, 0.0), &z, &z, &z)
            .unwrap_err();
        assert!(matches!(err, AdrcError::NonFinite { name: "y", .. }));
    }
}
