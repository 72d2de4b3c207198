//! Running controllers against plants: the closed loop over a reference ([`simulate`]) and many
//! seeded randomized trials in parallel ([`monte_carlo`], [`monte_carlo_randomized`]). Generic
//! over [`crate::control::Control`] and [`crate::plant::Plant`]: a new controller or plant needs
//! nothing here.

pub mod closed_loop;
pub mod montecarlo;
pub mod randomization;

pub use closed_loop::{simulate, simulate_with, Reference, SimResult};
pub use montecarlo::{
    monte_carlo, monte_carlo_randomized, run_trial, trial_seed, Move, TrialMetrics, MAX_THREADS,
    MAX_TRIALS,
};
pub use randomization::Randomization;

use crate::error::{period, AdrcError, Result};

/// The plant must advance by the controller's period (both valid periods, equal to 1e-12
/// relative).
///
/// # Errors
/// [`AdrcError::OutOfRange`] naming `plant.dt`, or an invalid period.
pub fn matching_periods(controller_dt: f64, plant_dt: f64) -> Result<()> {
    let dt = period("dt", controller_dt)?;
    period("plant.dt", plant_dt)?;
    if (plant_dt - dt).abs() > 1e-12 * dt {
        return Err(AdrcError::OutOfRange {
            name: "plant.dt",
            expected: format!("equal to the controller's dt = {dt} s"),
            value: plant_dt,
        });
    }
    Ok(())
}
