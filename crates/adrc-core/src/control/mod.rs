//! Controllers: what the closed loop and the Monte-Carlo runs drive, through the [`Control`]
//! trait. The paper's ADRC ([`Controller`]) is built from the extended state observer
//! ([`observer`], eq. 13), the Butterworth disturbance filter ([`butterworth`], eq. 15) and the
//! corrected law of eq. 17, fused into one per-period kernel; with its fault policy, actuator
//! shaping and snapshots. The baselines are one file each: a linear ADRC ([`ladrc`], current-form
//! linear ESO) and a PID ([`pid`]). A new controller is one file here implementing [`Control`].

pub mod butterworth;
pub mod controller;
pub mod faults;
pub mod gains;
mod kernel;
pub mod ladrc;
pub mod observer;
pub mod pid;
pub mod shaping;
pub mod snapshot;
pub mod stability;

use nalgebra::Vector3;

pub use butterworth::{Biquad, Butterworth3};
pub use controller::Controller;
pub use faults::{status, FaultPolicy};
pub use gains::{ControllerOptions, Gains};
pub use ladrc::{LinearAdrc, LinearGains};
pub use observer::{Observer, ObserverGains, ObserverKind};
pub use pid::{Pid, PidGains};
pub use shaping::Shaper;

/// A controller the closed loop can drive: measured pose and reference in, generalized force out,
/// one control period at a time. `step` never allocates and cannot fail.
pub trait Control {
    /// Control period (s).
    fn dt(&self) -> f64;
    /// Starts from pose `y0` (m, m, rad) moving at `v0` (m/s, m/s, rad/s), with no memory of
    /// earlier periods.
    fn reset(&mut self, y0: &Vector3<f64>, v0: &Vector3<f64>);
    /// One control period: measured pose `y` (m, m, rad), reference position, velocity and
    /// acceleration; returns the generalized force `tau` (N, N, N m), world frame.
    fn step(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
    ) -> Vector3<f64>;
    /// The force actually applied over the period the last `step` started (N, N, N m), when it
    /// differs from the one returned (actuator saturation): anti-windup.
    fn set_applied_force(&mut self, tau: &Vector3<f64>);
    /// Position estimate (m, m, rad).
    fn position_estimate(&self) -> Vector3<f64>;
    /// Velocity estimate (m/s, m/s, rad/s).
    fn velocity_estimate(&self) -> Vector3<f64>;
    /// Disturbance estimate (N, N, N m) of the last step; zero for controllers without one.
    fn disturbance(&self) -> Vector3<f64>;
    /// The controller's innovation signal of the last step (the ADRC's sign term, in [-1, 1]).
    fn observer_input(&self) -> Vector3<f64>;
}

impl Control for Controller {
    #[inline]
    fn dt(&self) -> f64 {
        self.options().dt
    }
    #[inline]
    fn reset(&mut self, y0: &Vector3<f64>, v0: &Vector3<f64>) {
        Controller::reset(self, y0, v0);
    }
    #[inline]
    fn step(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
    ) -> Vector3<f64> {
        Controller::step(self, y, pos_ref, vel_ref, acc_ref)
    }
    #[inline]
    fn set_applied_force(&mut self, tau: &Vector3<f64>) {
        Controller::set_applied_force(self, tau);
    }
    #[inline]
    fn position_estimate(&self) -> Vector3<f64> {
        Controller::position_estimate(self)
    }
    #[inline]
    fn velocity_estimate(&self) -> Vector3<f64> {
        Controller::velocity_estimate(self)
    }
    #[inline]
    fn disturbance(&self) -> Vector3<f64> {
        Controller::disturbance(self)
    }
    #[inline]
    fn observer_input(&self) -> Vector3<f64> {
        self.sign_term()
    }
}
