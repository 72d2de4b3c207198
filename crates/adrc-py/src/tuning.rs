//! `tuning_report` and `Gains.tune`: the closed-form tuning of the core (`control/tuning.rs`).

use adrc_core::control::tuning::{self, TuneSpec};
use adrc_core::{ControllerOptions, Robot};
use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{n, Obj, PerAxis, Real};
use crate::convert::array;
use crate::errors::core;
use crate::types::{PyGains, PyRobot};

/// The arguments of both entry points, read into the core's types.
pub struct Args {
    /// The robot (default: the paper's).
    pub robot: Robot,
    /// Control period (s).
    pub dt: f64,
    /// The declared conditions.
    pub spec: TuneSpec,
}

#[allow(clippy::too_many_arguments)]
pub fn args(
    robot: Option<Obj<PyRobot, n::robot>>,
    dt: Real<n::dt>,
    noise: PerAxis<n::noise>,
    latency: Real<n::latency>,
    torque_limit: Real<n::torque_limit>,
    ratio: Real<n::ratio>,
    zeta: Real<n::zeta>,
    noise_fraction: Real<n::noise_fraction>,
) -> Args {
    Args {
        robot: robot.map_or_else(Robot::paper, |r| r.0),
        dt: dt.0,
        spec: TuneSpec {
            noise: noise.0,
            latency: latency.0,
            torque_limit: torque_limit.0,
            ratio: ratio.0,
            zeta: zeta.0,
            noise_fraction: noise_fraction.0,
        },
    }
}

fn vec<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    array(py, v.as_slice())
}

/// The closed-form tuning with its derivation's quantities (docs/tuning.md): a dict with
/// `gains` (Gains), `wn`, `wo` (rad/s), `limit` (per axis "discrete", "latency" or "noise"),
/// `force_limit` (N, N, N m), `tau_noise` (predicted force std, N, N, N m), `linear`
/// (keyword arguments of LinearAdrc) and `pid` (of Pid).
#[pyfunction]
#[pyo3(signature = (robot=None, dt=Real::of(ControllerOptions::DEFAULT_DT), *,
    noise=PerAxis::of([0.0; 3]), latency=Real::of(0.0),
    torque_limit=Real::of(TuneSpec::DEFAULT_TORQUE_LIMIT),
    ratio=Real::of(TuneSpec::DEFAULT_RATIO), zeta=Real::of(TuneSpec::DEFAULT_ZETA),
    noise_fraction=Real::of(TuneSpec::DEFAULT_NOISE_FRACTION)),
    text_signature = "(robot=None, dt=0.001, *, noise=0.0, latency=0.0, \
    torque_limit=1.5, ratio=5.0, zeta=1.0, noise_fraction=0.05)")]
#[allow(clippy::too_many_arguments)]
pub fn tuning_report<'py>(
    py: Python<'py>,
    robot: Option<Obj<PyRobot, n::robot>>,
    dt: Real<n::dt>,
    noise: PerAxis<n::noise>,
    latency: Real<n::latency>,
    torque_limit: Real<n::torque_limit>,
    ratio: Real<n::ratio>,
    zeta: Real<n::zeta>,
    noise_fraction: Real<n::noise_fraction>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = args(
        robot,
        dt,
        noise,
        latency,
        torque_limit,
        ratio,
        zeta,
        noise_fraction,
    );
    let t = core(tuning::tune(&a.robot, a.dt, &a.spec))?;
    let out = PyDict::new(py);
    out.set_item("gains", PyGains { inner: t.gains })?;
    out.set_item("wn", vec(py, &t.wn))?;
    out.set_item("wo", vec(py, &t.wo))?;
    out.set_item("limit", t.limit.map(|l| l.name()).to_vec())?;
    out.set_item("force_limit", vec(py, &t.force_limit))?;
    out.set_item("tau_noise", vec(py, &t.tau_noise))?;
    let linear = PyDict::new(py);
    linear.set_item("observer_bandwidth", vec(py, &t.linear.observer_bandwidth))?;
    linear.set_item(
        "controller_bandwidth",
        vec(py, &t.linear.controller_bandwidth),
    )?;
    out.set_item("linear", linear)?;
    let pid = PyDict::new(py);
    pid.set_item("bandwidth", vec(py, &t.wn))?;
    pid.set_item("filter_ratio", adrc_core::PidGains::DEFAULT_FILTER_RATIO)?;
    out.set_item("pid", pid)?;
    Ok(out)
}
