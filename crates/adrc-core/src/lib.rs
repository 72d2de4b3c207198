//! # adrc-core
//!
//! Active Disturbance Rejection Control for four-wheel Mecanum robots, after Ortiz Hernández and
//! Rosas Almeida, "Peak Response Mitigation in a Mecanum-Wheeled Mobile Robot Using ADRC with
//! S-Curve Motion Profiles", with the paper's printed errors corrected (see `docs/model.md`).
//!
//! Pure Rust, `f64`, no allocation in any per-step method. Constructors validate and return
//! [`AdrcError`]; once built, [`Controller::step`] cannot fail.
//!
//! ```
//! use adrc_core::{Controller, ControllerOptions, Gains, Robot};
//! use nalgebra::Vector3;
//!
//! let mut ctrl = Controller::new(Robot::paper(), Gains::paper(), ControllerOptions::default())?;
//! ctrl.reset(&Vector3::zeros(), &Vector3::zeros());
//! let y = Vector3::zeros(); // measured pose (m, m, rad)
//! let target = Vector3::new(-0.1, 0.1, 0.0);
//! let tau = ctrl.step(&y, &target, &Vector3::zeros(), &Vector3::zeros());
//! assert!(tau[0] < 0.0 && tau[1] > 0.0); // pushes towards the upper-left target (N)
//! # Ok::<(), adrc_core::AdrcError>(())
//! ```

pub mod butterworth;
pub mod contact;
pub mod controller;
pub mod error;
pub mod faults;
pub mod integrator;
mod kernel;
pub mod kinematics;
pub mod model;
pub mod montecarlo;
pub mod motor;
pub mod observer;
pub mod plant;
pub mod rng;
pub mod sensors;
pub mod shaping;
pub mod sim;
pub mod snapshot;
pub mod wheeled;

pub use butterworth::{Biquad, Butterworth3};
pub use contact::{Contact, WheelGeometry};
pub use controller::{Controller, ControllerOptions, Gains};
pub use error::{AdrcError, Result};
pub use faults::{status, FaultPolicy};
pub use integrator::Integrator;
pub use kinematics::{body_to_world, rotation, world_to_body, Kinematics, WHEEL_NAMES};
pub use model::{Robot, Uncertainty};
pub use montecarlo::{
    monte_carlo, run_trial, trial_seed, Move, Noisy, Randomization, TrialMetrics,
};
pub use motor::{Motor, MotorDatasheet};
pub use observer::{sign, Observer, ObserverGains, ObserverKind};
pub use plant::{Disturbance, PaperPlant, PaperPlantConfig, Plant, WheelSignals};
pub use rng::{Rng, SplitMix64};
pub use sensors::{PoseSource, SensorState, Sensors};
pub use shaping::Shaper;
pub use sim::{simulate, simulate_with, Reference, SimResult};
pub use wheeled::{EquivalentModel, Multipliers, WheeledPlant, WheeledPlantConfig};
