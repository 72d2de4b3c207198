//! `monte_carlo`: seeded trials in parallel in the core, GIL released.

use adrc_core::{
    monte_carlo, Controller, Move, Noisy, PaperPlant, Randomization, Reference, WheeledPlant,
};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::control::PyController;
use crate::convert::{per_axis, rows3, vec_n};
use crate::errors::{core, type_error};
use crate::plant::{check_dt, PyPaperPlant};
use crate::wheeled::PyWheeledPlant;

/// Runs trials `first .. first + trials`; returns a dict of per-trial metric arrays.
#[pyfunction]
#[pyo3(signature = (controller, plant, pos, vel, acc, *, start, goal, held_scale, trials,
    seed=0, first=0, threads=None, mass=0.0, inertia=0.0, friction=0.0, motor=0.0,
    disturbance=None, noise=None))]
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo_trials<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    plant: &Bound<'py, PyAny>,
    pos: &Bound<'py, PyAny>,
    vel: &Bound<'py, PyAny>,
    acc: &Bound<'py, PyAny>,
    start: &Bound<'py, PyAny>,
    goal: &Bound<'py, PyAny>,
    held_scale: &Bound<'py, PyAny>,
    trials: usize,
    seed: u64,
    first: usize,
    threads: Option<usize>,
    mass: f64,
    inertia: f64,
    friction: f64,
    motor: f64,
    disturbance: Option<&Bound<'py, PyAny>>,
    noise: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let ctrl: Controller =
        crate::convert::class_arg::<PyController>(Some(controller), "controller", "a Controller")?
            .ok_or_else(|| type_error("controller", "a Controller", "None"))?
            .inner;
    let (p, v, a) = (
        rows3(py, pos, "pos")?,
        rows3(py, vel, "vel")?,
        rows3(py, acc, "acc")?,
    );
    let mv = core(Move::new(
        vec_n::<3>(start, "start")?,
        vec_n::<3>(goal, "goal")?,
        per_axis(held_scale, "held_scale")?,
    ))?;
    let axis_or_zero = |o: Option<&Bound<'py, PyAny>>, name| match o {
        Some(o) if !o.is_none() => per_axis(o, name),
        _ => Ok([0.0; 3]),
    };
    let rnd = core(Randomization::new(
        mass,
        inertia,
        friction,
        motor,
        axis_or_zero(disturbance, "disturbance")?,
        axis_or_zero(noise, "noise")?,
    ))?;
    let noise = rnd.noise;
    let result = if let Ok(pp) = plant.cast::<PyPaperPlant>() {
        let pp = pp.borrow();
        check_dt(&ctrl, pp.dt)?;
        let (robot, base, dt) = (pp.robot, pp.inner.config().clone(), pp.dt);
        py.detach(|| {
            let reference = Reference::new(&p, &v, &a)?;
            monte_carlo(first, trials, seed, threads, &reference, &mv, |rng, _| {
                let (cfg, noise_seed) = rnd.draw_paper(&robot, &base, rng)?;
                let plant =
                    Noisy::new(PaperPlant::new(&robot, cfg, dt)?, noise.into(), noise_seed)?;
                Ok((ctrl, plant))
            })
        })
    } else if let Ok(wp) = plant.cast::<PyWheeledPlant>() {
        let wp = wp.borrow();
        check_dt(&ctrl, wp.dt)?;
        let (robot, base, dt) = (*wp.inner.robot(), *wp.inner.config(), wp.dt);
        py.detach(|| {
            let reference = Reference::new(&p, &v, &a)?;
            monte_carlo(first, trials, seed, threads, &reference, &mv, |rng, _| {
                let cfg = rnd.draw_wheeled(&base, rng);
                let noise_seed = rng.next_u64();
                let plant = Noisy::new(
                    WheeledPlant::new(&robot, cfg, dt)?,
                    noise.into(),
                    noise_seed,
                )?;
                Ok((ctrl, plant))
            })
        })
    } else {
        return Err(type_error(
            "plant",
            "a PaperPlant or a WheeledPlant",
            plant.get_type().name()?,
        ));
    };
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
    Ok(out)
}
