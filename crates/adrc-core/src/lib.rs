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

//! ## Layout
//!
//! Layers, each using only those above it: [`error`], [`num`] and [`rng`] (shared helpers);
//! [`model`] (the robot, kinematics); [`control`] (controllers, behind [`Control`]) and
//! [`plant`] (plants, behind [`Plant`]), which do not use each other; [`sim`] (closed loop and
//! Monte-Carlo, generic over both). `docs/architecture.md` has the map.

pub mod control;
pub mod error;
pub mod model;
pub mod num;
pub mod plant;
pub mod rng;
pub mod sim;

pub use control::{
    status, AnyController, Biquad, Butterworth3, Control, Controller, ControllerOptions,
    FaultPolicy, Gains, LinearAdrc, LinearGains, Observer, ObserverGains, ObserverKind, Pid,
    PidGains, Shaper, TuneSpec, Tuning,
};
pub use error::{AdrcError, Result};
pub use model::{
    body_to_world, rotation, world_to_body, Kinematics, Robot, Uncertainty, WHEEL_NAMES,
};
pub use num::sign;
pub use plant::{
    AnyPlant, Contact, Disturbance, EquivalentModel, Integrator, Motor, MotorDatasheet,
    Multipliers, Noisy, PaperPlant, PaperPlantConfig, Plant, PoseSource, SensorState, Sensors,
    WheelGeometry, WheelSignals, WheeledIntegrator, WheeledPlant, WheeledPlantConfig,
};
pub use rng::{Rng, SplitMix64};
pub use sim::{
    monte_carlo, monte_carlo_randomized, run_trial, simulate, simulate_with, trial_seed, Move,
    Randomization, Reference, SimResult, TrialMetrics,
};
