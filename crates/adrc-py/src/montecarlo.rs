//! `monte_carlo_trials`: seeded randomized trials in parallel in the core, GIL released.

use adrc_core::{monte_carlo_randomized, Move, Randomization, Reference};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{n, Count, PerAxis, Real, Rows3, Vec3};
use crate::baselines::ControllerArg;
use crate::errors::core;
use crate::plant::PlantArg;

/// Runs trials `first .. first + trials`; returns a dict of per-trial metric arrays.
#[pyfunction]
#[pyo3(signature = (controller, plant, pos, vel, acc, *, start, goal, held_scale, trials,
    seed=Count::of(0), first=Count::of(0), threads=None, mass=Real::of(0.0),
    inertia=Real::of(0.0), friction=Real::of(0.0), motor=Real::of(0.0),
    disturbance=None, noise=None, rolling=Real::of(Randomization::DEFAULT_ROLLING),
    ripple=Real::of(Randomization::DEFAULT_RIPPLE), delay=Count::of(0)),
    text_signature = "(controller, plant, pos, vel, acc, *, start, goal, held_scale, trials, \
    seed=0, first=0, threads=None, mass=0.0, inertia=0.0, friction=0.0, motor=0.0, \
    disturbance=None, noise=None, rolling=0.5, ripple=0.5, delay=0)")]
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo_trials<'py>(
    py: Python<'py>,
    controller: ControllerArg,
    plant: PlantArg,
    pos: Rows3<n::pos>,
    vel: Rows3<n::vel>,
    acc: Rows3<n::acc>,
    start: Vec3<n::start>,
    goal: Vec3<n::goal>,
    held_scale: PerAxis<n::held_scale>,
    trials: Count<n::trials>,
    seed: Count<n::seed>,
    first: Count<n::first>,
    threads: Option<Count<n::threads>>,
    mass: Real<n::mass>,
    inertia: Real<n::inertia>,
    friction: Real<n::friction>,
    motor: Real<n::motor>,
    disturbance: Option<PerAxis<n::disturbance>>,
    noise: Option<PerAxis<n::noise>>,
    rolling: Real<n::rolling>,
    ripple: Real<n::ripple>,
    delay: Count<n::delay>,
) -> PyResult<Bound<'py, PyDict>> {
    let mv = core(Move::new(start.0, goal.0, held_scale.0))?;
    let rnd = core(
        Randomization::new(
            mass.0,
            inertia.0,
            friction.0,
            motor.0,
            disturbance.map_or([0.0; 3], |d| d.0),
            noise.map_or([0.0; 3], |x| x.0),
        )
        .and_then(|r| r.with_rolling(rolling.0, ripple.0))
        .and_then(|r| r.with_delay(delay.0)),
    )?;
    let (ctrl, prototype) = (controller.0, plant.0);
    let (p, v, a) = (pos.0, vel.0, acc.0);
    let range = core(adrc_core::sim::montecarlo::trial_range(
        first.0,
        trials.0,
        threads.map(|t| t.0),
    ))?;
    let result = py.detach(|| {
        let reference = Reference::new(&p, &v, &a)?;
        let (first, trials, threads) = range;
        monte_carlo_randomized(
            &ctrl, &prototype, &rnd, first, trials, seed.0, threads, &reference, &mv,
        )
    });
    let rows = core(result)?;
    let out = PyDict::new(py);
    let n = rows.len();
    let per_axis_field =
        |f: fn(&adrc_core::TrialMetrics) -> [f64; 3]| rows.iter().flat_map(f).collect::<Vec<f64>>();
    for (name, data) in [
        ("overshoot_pct", per_axis_field(|r| r.overshoot_pct)),
        ("rmse", per_axis_field(|r| r.rmse)),
        ("max_abs_error", per_axis_field(|r| r.max_abs_error)),
        ("final_error", per_axis_field(|r| r.final_error)),
        ("peak_abs_tau", per_axis_field(|r| r.peak_abs_tau)),
    ] {
        out.set_item(name, PyArray1::from_vec(py, data).reshape([n, 3])?)?;
    }
    out.set_item(
        "peak_wheel_slip",
        PyArray1::from_vec(py, rows.iter().map(|r| r.peak_wheel_slip).collect()),
    )?;
    out.set_item(
        "peak_voltage",
        PyArray1::from_vec(py, rows.iter().map(|r| r.peak_voltage).collect()),
    )?;
    out.set_item(
        "failed",
        PyArray1::from_vec(py, rows.iter().map(|r| r.failed).collect()),
    )?;
    Ok(out)
}
