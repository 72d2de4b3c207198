//! Python bindings of `adrc-core` (module `mecanum_adrc._core`). Conversion and validation only:
//! the mathematics lives in the core crate.

use pyo3::prelude::*;

mod args;
mod baselines;
mod control;
mod convert;
mod errors;
mod filter;
mod montecarlo;
mod pickle;
mod plant;
mod tuning;
mod types;
mod wheeled;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "STATUS_MEASUREMENT_INVALID",
        adrc_core::status::MEASUREMENT_INVALID,
    )?;
    m.add(
        "STATUS_INNOVATION_GATED",
        adrc_core::status::INNOVATION_GATED,
    )?;
    m.add("STATUS_DT_CLAMPED", adrc_core::status::DT_CLAMPED)?;
    m.add("STATUS_RECOVERING", adrc_core::status::RECOVERING)?;
    m.add("STATUS_DIVERGED", adrc_core::status::DIVERGED)?;
    // Defaults and bounds of the core, read by the Python layer (config) and shown in the
    // signatures; tests/test_defaults.py checks that the signatures agree with these.
    m.add("DEFAULT_DT", adrc_core::ControllerOptions::DEFAULT_DT)?;
    m.add("DEFAULT_OBSERVER", adrc_core::ObserverKind::DEFAULT.name())?;
    m.add("BOUNDARY_SIGMAS", adrc_core::ObserverKind::BOUNDARY_SIGMAS)?;
    m.add(
        "DEFAULT_SUBSTEPS",
        adrc_core::PaperPlantConfig::DEFAULT_SUBSTEPS,
    )?;
    m.add(
        "DEFAULT_INTEGRATOR",
        adrc_core::PaperPlantConfig::DEFAULT_INTEGRATOR.name(),
    )?;
    m.add(
        "DEFAULT_WHEELED_SUBSTEPS",
        adrc_core::WheeledPlantConfig::DEFAULT_SUBSTEPS,
    )?;
    m.add(
        "DEFAULT_WHEELED_RK4_SUBSTEPS",
        adrc_core::WheeledIntegrator::RK4_SUBSTEPS,
    )?;
    m.add(
        "DEFAULT_BATTERY_VOLTAGE",
        adrc_core::WheeledPlantConfig::DEFAULT_BATTERY_VOLTAGE,
    )?;
    m.add(
        "DEFAULT_RANDOMIZATION_ROLLING",
        adrc_core::Randomization::DEFAULT_ROLLING,
    )?;
    m.add(
        "DEFAULT_RANDOMIZATION_RIPPLE",
        adrc_core::Randomization::DEFAULT_RIPPLE,
    )?;
    m.add(
        "DEFAULT_TORQUE_LIMIT",
        adrc_core::TuneSpec::DEFAULT_TORQUE_LIMIT,
    )?;
    m.add("DEFAULT_TUNE_RATIO", adrc_core::TuneSpec::DEFAULT_RATIO)?;
    m.add("DEFAULT_TUNE_ZETA", adrc_core::TuneSpec::DEFAULT_ZETA)?;
    m.add(
        "DEFAULT_NOISE_FRACTION",
        adrc_core::TuneSpec::DEFAULT_NOISE_FRACTION,
    )?;
    m.add("DT_RANGE", adrc_core::error::DT_RANGE)?;
    m.add("MAX_SIGNAL", adrc_core::error::MAX_SIGNAL)?;
    m.add("MAX_GAIN", adrc_core::error::MAX_GAIN)?;
    m.add("MAX_SUBSTEPS", adrc_core::plant::MAX_SUBSTEPS)?;
    m.add_class::<types::PyRobot>()?;
    m.add_class::<types::PyGains>()?;
    m.add_class::<types::PyKinematics>()?;
    m.add_class::<filter::PyButterworth>()?;
    m.add_class::<control::PyController>()?;
    m.add_class::<baselines::PyLinearAdrc>()?;
    m.add_class::<baselines::PyPid>()?;
    m.add_class::<plant::PyDisturbance>()?;
    m.add_class::<plant::PyPaperPlant>()?;
    m.add_class::<wheeled::PyMotor>()?;
    m.add_class::<wheeled::PyContact>()?;
    m.add_class::<wheeled::PySensors>()?;
    m.add_class::<wheeled::PyMultipliers>()?;
    m.add_class::<wheeled::PyWheeledPlant>()?;
    m.add_function(wrap_pyfunction!(plant::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(tuning::tuning_report, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo::monte_carlo_trials, m)?)?;
    Ok(())
}
