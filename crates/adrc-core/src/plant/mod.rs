//! Plants: what the closed loop drives. The [`Plant`] trait, the paper's rigid body
//! ([`PaperPlant`], eqs. 8-9) with its [`Disturbance`], the wheel-level plant ([`WheeledPlant`]:
//! motors, roller contact, sensors), the integrators, and [`Noisy`] measurements around any plant.
//!
//! A plant owns its control period and its clock: [`Plant::advance`] moves it one period on,
//! [`Plant::reset`] puts the clock back to 0.

pub mod contact;
pub mod disturbance;
pub mod integrator;
pub mod motor;
pub mod noisy;
pub mod paper;
pub mod sensors;
pub mod wheeled;

use nalgebra::Vector3;

use crate::error::{AdrcError, Result};

pub use contact::{Contact, WheelGeometry};
pub use disturbance::Disturbance;
pub use integrator::{Integrator, WheeledIntegrator};
pub use motor::{Motor, MotorDatasheet};
pub use noisy::Noisy;
pub use paper::{PaperPlant, PaperPlantConfig};
pub use sensors::{PoseSource, SensorState, Sensors};
pub use wheeled::{EquivalentModel, Multipliers, WheeledPlant, WheeledPlantConfig};

/// Largest number of integration sub-steps per control period.
pub const MAX_SUBSTEPS: usize = 1_000_000;

/// Sub-steps per period: in `[1, MAX_SUBSTEPS]`.
///
/// # Errors
/// [`AdrcError::OutOfRange`] naming `substeps`.
pub fn substeps(n: usize) -> Result<usize> {
    if (1..=MAX_SUBSTEPS).contains(&n) {
        Ok(n)
    } else {
        Err(AdrcError::OutOfRange {
            name: "substeps",
            expected: format!("an integer in [1, {MAX_SUBSTEPS}]"),
            value: n as f64,
        })
    }
}

/// Wheel-level signals of a plant that models its wheels, over the last control period.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelSignals {
    /// Armature voltage per wheel (V), after saturation.
    pub voltage: [f64; 4],
    /// Armature current per wheel (A).
    pub current: [f64; 4],
    /// Slip speed of the contact patch along the traction direction per wheel (m/s).
    pub slip: [f64; 4],
}

/// A plant the closed loop can drive: measured pose out, generalized force in, one control
/// period at a time.
///
/// Wheel order wherever four values appear: front_left, front_right, rear_left, rear_right.
pub trait Plant {
    /// Control period (s): what one [`Self::advance`] integrates over.
    fn dt(&self) -> f64;
    /// Control periods advanced since construction or the last [`Self::reset`].
    fn periods(&self) -> u64;
    /// Time (s) since construction or the last reset: `periods() * dt()`.
    fn time(&self) -> f64 {
        self.periods() as f64 * self.dt()
    }
    /// Puts the plant at pose `q0` (m, m, rad) with velocity `v0` and its clock at 0.
    fn reset(&mut self, q0: &Vector3<f64>, v0: &Vector3<f64>);
    /// Pose (m, m, rad) at the current time.
    fn pose(&self) -> Vector3<f64>;
    /// Velocity (m/s, m/s, rad/s) at the current time.
    fn velocity(&self) -> Vector3<f64>;
    /// The lumped disturbance Gamma (N, N, N m) of eq. 9 at the current time under `tau`.
    fn lumped_disturbance(&self, tau: &Vector3<f64>) -> Vector3<f64>;
    /// Advances one control period with the commanded force `tau` held; returns the
    /// generalized force (N, N, N m, world frame) the actuators actually delivered, which
    /// differs from `tau` when they saturate (fed back to the observer: anti-windup).
    fn advance(&mut self, tau: &Vector3<f64>) -> Vector3<f64>;
    /// What the sensors report at the current time (m, m, rad). Default: the exact pose.
    fn measure(&mut self) -> Vector3<f64> {
        self.pose()
    }
    /// Wheel-level signals of the last period, for plants that model the wheels.
    fn wheel_signals(&self) -> Option<WheelSignals> {
        None
    }
}

/// One of the core's plants, for callers that choose the kind at run time (the bindings, the
/// Monte-Carlo trial builder). Each call dispatches with one `match`.
// One value per run (never stored in bulk): a box would only add an indirection to every step.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum AnyPlant {
    /// The paper's rigid body.
    Paper(PaperPlant),
    /// The wheel-level plant.
    Wheeled(WheeledPlant),
}

macro_rules! dispatch {
    ($self:expr, $p:ident => $e:expr) => {
        match $self {
            AnyPlant::Paper($p) => $e,
            AnyPlant::Wheeled($p) => $e,
        }
    };
}

impl Plant for AnyPlant {
    fn dt(&self) -> f64 {
        dispatch!(self, p => p.dt())
    }
    fn periods(&self) -> u64 {
        dispatch!(self, p => p.periods())
    }
    fn reset(&mut self, q0: &Vector3<f64>, v0: &Vector3<f64>) {
        dispatch!(self, p => p.reset(q0, v0))
    }
    fn pose(&self) -> Vector3<f64> {
        dispatch!(self, p => p.pose())
    }
    fn velocity(&self) -> Vector3<f64> {
        dispatch!(self, p => p.velocity())
    }
    fn lumped_disturbance(&self, tau: &Vector3<f64>) -> Vector3<f64> {
        dispatch!(self, p => p.lumped_disturbance(tau))
    }
    fn advance(&mut self, tau: &Vector3<f64>) -> Vector3<f64> {
        dispatch!(self, p => p.advance(tau))
    }
    fn measure(&mut self) -> Vector3<f64> {
        dispatch!(self, p => p.measure())
    }
    fn wheel_signals(&self) -> Option<WheelSignals> {
        dispatch!(self, p => p.wheel_signals())
    }
}
