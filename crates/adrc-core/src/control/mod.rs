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
pub mod latency;
pub mod observer;
pub mod pid;
pub mod shaping;
pub mod snapshot;
pub mod stability;
pub mod tuning;
pub mod windup;

use nalgebra::Vector3;

pub use butterworth::{Biquad, Butterworth3};
pub use controller::Controller;
pub use faults::{status, FaultPolicy};
pub use gains::{ControllerOptions, Gains};
pub use ladrc::{LinearAdrc, LinearGains};
pub use observer::{Observer, ObserverGains, ObserverKind};
pub use pid::{Pid, PidGains};
pub use shaping::Shaper;
pub use tuning::{TuneSpec, Tuning};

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

/// One checked period of any controller: the measurement and the reference within
/// [`crate::error::MAX_SIGNAL`] (the paper's ADRC has its own fault policy for measurements,
/// [`Controller::step_at`]; the baselines refuse a bad measurement instead).
///
/// # Errors
/// [`crate::AdrcError`] naming `y`, `pos_ref`, `vel_ref` or `acc_ref`.
pub fn checked_step<C: Control>(
    c: &mut C,
    y: &[f64; 3],
    pos_ref: &[f64; 3],
    vel_ref: &[f64; 3],
    acc_ref: &[f64; 3],
) -> crate::Result<Vector3<f64>> {
    use crate::error::signal3;
    let (y, p) = (signal3("y", y)?, signal3("pos_ref", pos_ref)?);
    let (v, a) = (signal3("vel_ref", vel_ref)?, signal3("acc_ref", acc_ref)?);
    Ok(c.step(&y, &p, &v, &a))
}

/// One of the core's controllers, for callers that choose the kind at run time (the bindings).
// One value per run, copied by value into each trial: a box would add an indirection per step.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyController {
    /// The paper's ADRC (sign-term ESO, Butterworth filter).
    Adrc(Controller),
    /// Linear ADRC (current-form linear ESO).
    Linear(LinearAdrc),
    /// PID with feedforward and anti-windup.
    Pid(Pid),
}

macro_rules! dispatch {
    ($self:expr, $c:ident => $e:expr) => {
        match $self {
            AnyController::Adrc($c) => $e,
            AnyController::Linear($c) => $e,
            AnyController::Pid($c) => $e,
        }
    };
}

impl Control for AnyController {
    fn dt(&self) -> f64 {
        dispatch!(self, c => c.dt())
    }
    fn reset(&mut self, y0: &Vector3<f64>, v0: &Vector3<f64>) {
        dispatch!(self, c => Control::reset(c, y0, v0))
    }
    fn step(
        &mut self,
        y: &Vector3<f64>,
        pos_ref: &Vector3<f64>,
        vel_ref: &Vector3<f64>,
        acc_ref: &Vector3<f64>,
    ) -> Vector3<f64> {
        dispatch!(self, c => Control::step(c, y, pos_ref, vel_ref, acc_ref))
    }
    fn set_applied_force(&mut self, tau: &Vector3<f64>) {
        dispatch!(self, c => Control::set_applied_force(c, tau))
    }
    fn position_estimate(&self) -> Vector3<f64> {
        dispatch!(self, c => Control::position_estimate(c))
    }
    fn velocity_estimate(&self) -> Vector3<f64> {
        dispatch!(self, c => Control::velocity_estimate(c))
    }
    fn disturbance(&self) -> Vector3<f64> {
        dispatch!(self, c => Control::disturbance(c))
    }
    fn observer_input(&self) -> Vector3<f64> {
        dispatch!(self, c => Control::observer_input(c))
    }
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
