//! `Controller`: the ADRC loop for a user's own control loop.

use adrc_core::{Controller, ControllerOptions, FaultPolicy, Gains, ObserverKind, Robot};
use nalgebra::Vector3;
use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{
    array, array_n3, bool_arg, check_real_dtype, class_arg, out3, per_axis_any, real, rows3,
    rows3_any, scalar_or, str_arg, vec3_or, vec_n, vec_n_any, write3,
};
use crate::errors::core;
use crate::types::{PyGains, PyRobot};

/// ADRC controller: observer (eq. 13), Butterworth filter (eq. 15), control law (eq. 17).
#[pyclass(name = "Controller", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyController {
    pub inner: Controller,
}

// CPython allocates objects with 16-byte alignment; a pyclass holding an over-aligned type
// would be misplaced (aligned vector loads then fault). Keep the core's types at <= 16.
const _: () = assert!(std::mem::align_of::<Controller>() <= 16);

/// A measurement that may be off (None) or non-finite: the fault policy handles those.
fn measurement(y: Option<&Bound<'_, PyAny>>) -> PyResult<Vector3<f64>> {
    match y {
        None => Ok(Vector3::repeat(f64::NAN)),
        Some(o) if o.is_none() => Ok(Vector3::repeat(f64::NAN)),
        Some(o) => Ok(Vector3::from(vec_n_any::<3>(o, "y")?)),
    }
}

fn from_state(py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<Controller> {
    let expected = "a snapshot() array of real numbers";
    let is_vector = state.is_instance_of::<pyo3::types::PyList>()
        || state.is_instance_of::<pyo3::types::PyTuple>()
        || state.cast::<numpy::PyUntypedArray>().is_ok();
    if !is_vector {
        return Err(crate::errors::type_error(
            "state",
            expected,
            state.get_type().name()?,
        ));
    }
    let arr = py.import("numpy")?.call_method1("asarray", (state,))?;
    let arr = arr.cast_into::<numpy::PyUntypedArray>()?;
    check_real_dtype(&arr, "state", expected)?;
    if arr.ndim() != 1 {
        return Err(crate::errors::shape(
            "state",
            "one dimension",
            format!("shape {:?}", arr.shape()),
        ));
    }
    let flat: Vec<f64> = (0..arr.len())
        .map(|i| arr.get_item(i).and_then(|x| real(&x, "state")))
        .collect::<PyResult<_>>()?;
    core(Controller::from_flat(&flat))
}

fn policy_from(
    mut p: FaultPolicy,
    strict: Option<&Bound<'_, PyAny>>,
    dt_min: Option<&Bound<'_, PyAny>>,
    dt_max: Option<&Bound<'_, PyAny>>,
    innovation_gate: Option<&Bound<'_, PyAny>>,
) -> PyResult<FaultPolicy> {
    if let Some(o) = strict.filter(|o| !o.is_none()) {
        p.strict = bool_arg(o, "strict")?;
    }
    p.dt_min = scalar_or(dt_min, "dt_min", p.dt_min)?;
    p.dt_max = scalar_or(dt_max, "dt_max", p.dt_max)?;
    if let Some(o) = innovation_gate.filter(|o| !o.is_none()) {
        p.innovation_gate = real(o, "innovation_gate")?;
    }
    Ok(p)
}

impl PyController {
    fn guarded(
        &mut self,
        y: Option<&Bound<'_, PyAny>>,
        pos_ref: &Bound<'_, PyAny>,
        vel_ref: Option<&Bound<'_, PyAny>>,
        acc_ref: Option<&Bound<'_, PyAny>>,
        t: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vector3<f64>> {
        let y = measurement(y)?;
        let p = Vector3::from(vec_n::<3>(pos_ref, "pos_ref")?);
        let v = vec3_or(vel_ref, "vel_ref", [0.0; 3])?;
        let a = vec3_or(acc_ref, "acc_ref", [0.0; 3])?;
        let t = match t {
            Some(o) if !o.is_none() => {
                if o.is_instance_of::<pyo3::types::PyBool>() {
                    return Err(crate::errors::type_error("t", "a real number (s)", "bool"));
                }
                Some(o.extract::<f64>().map_err(|_| {
                    crate::errors::type_error("t", "a real number (s)", "another object")
                })?)
            }
            _ => None,
        };
        core(self.inner.step_at(&y, &p, &v, &a, t))
    }
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (robot=None, gains=None, dt=None, *, observer=None, rejection=None,
        strict=None, dt_min=None, dt_max=None, innovation_gate=None, shaping_rate=None,
        shaping_jerk=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        robot: Option<&Bound<'_, PyAny>>,
        gains: Option<&Bound<'_, PyAny>>,
        dt: Option<&Bound<'_, PyAny>>,
        observer: Option<&Bound<'_, PyAny>>,
        rejection: Option<&Bound<'_, PyAny>>,
        strict: Option<&Bound<'_, PyAny>>,
        dt_min: Option<&Bound<'_, PyAny>>,
        dt_max: Option<&Bound<'_, PyAny>>,
        innovation_gate: Option<&Bound<'_, PyAny>>,
        shaping_rate: Option<&Bound<'_, PyAny>>,
        shaping_jerk: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let robot =
            class_arg::<PyRobot>(robot, "robot", "a Robot")?.map_or_else(Robot::paper, |r| r.inner);
        let gains =
            class_arg::<PyGains>(gains, "gains", "a Gains")?.map_or_else(Gains::paper, |g| g.inner);
        let dt = scalar_or(dt, "dt", ControllerOptions::DEFAULT_DT)?;
        let observer: ObserverKind = match observer {
            Some(o) if !o.is_none() => {
                core(str_arg(o, "observer", "'implicit' or 'explicit'")?.parse())?
            }
            _ => ObserverKind::Implicit,
        };
        let rejection = match rejection {
            Some(o) if !o.is_none() => bool_arg(o, "rejection")?,
            _ => true,
        };
        let options = ControllerOptions {
            dt,
            observer,
            rejection,
        };
        let mut inner = core(Controller::new(robot, gains, options))?;
        let policy = policy_from(*inner.policy(), strict, dt_min, dt_max, innovation_gate)?;
        core(inner.set_policy(policy))?;
        let mut this = Self { inner };
        this.set_shaping(shaping_rate, shaping_jerk)?;
        Ok(this)
    }

    /// Actuator-signal shaping: rate (N/s) and jerk (N/s^2) limits on tau, per axis (a float
    /// or 3); None or inf: off. The shaped force is returned and fed to the observer.
    #[pyo3(signature = (rate=None, jerk=None))]
    fn set_shaping(
        &mut self,
        rate: Option<&Bound<'_, PyAny>>,
        jerk: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let limit = |o: Option<&Bound<'_, PyAny>>, name| -> PyResult<[f64; 3]> {
            match o {
                Some(o) if !o.is_none() => per_axis_any(o, name),
                _ => Ok([f64::INFINITY; 3]),
            }
        };
        let (r, j) = (limit(rate, "shaping_rate")?, limit(jerk, "shaping_jerk")?);
        core(self.inner.set_shaping(r, j))
    }

    /// Rate limits of the shaping (N/s, N/s, N m/s); inf: off.
    #[getter]
    fn shaping_rate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.shaper().limits().0.as_slice())
    }

    /// Jerk limits of the shaping (N/s^2, N/s^2, N m/s^2); inf: off.
    #[getter]
    fn shaping_jerk<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.shaper().limits().1.as_slice())
    }

    /// Changes the fault policy (arguments left out keep their value).
    #[pyo3(signature = (*, strict=None, dt_min=None, dt_max=None, innovation_gate=None))]
    fn set_policy(
        &mut self,
        strict: Option<&Bound<'_, PyAny>>,
        dt_min: Option<&Bound<'_, PyAny>>,
        dt_max: Option<&Bound<'_, PyAny>>,
        innovation_gate: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let policy = policy_from(
            *self.inner.policy(),
            strict,
            dt_min,
            dt_max,
            innovation_gate,
        )?;
        core(self.inner.set_policy(policy))
    }

    /// Tells the observer the force actually applied over the period the last step started
    /// (after actuator saturation): anti-windup. Call after `step`, before the next one.
    fn set_applied_force(&mut self, tau: &Bound<'_, PyAny>) -> PyResult<()> {
        let tau = Vector3::from(vec_n::<3>(tau, "tau")?);
        self.inner.set_applied_force(&tau);
        Ok(())
    }

    /// Changes the gains while running, without a jump in the disturbance estimate.
    fn set_gains(&mut self, gains: &Bound<'_, PyAny>) -> PyResult<()> {
        let g = class_arg::<PyGains>(Some(gains), "gains", "a Gains")?
            .ok_or_else(|| crate::errors::type_error("gains", "a Gains", "None"))?;
        core(self.inner.set_gains(g.inner))
    }

    /// The full state as a float64 array (versioned layout), for `restore` and pickling.
    fn snapshot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.to_flat())
    }

    /// Restores a state from `snapshot` (also across processes); continues bit-identically.
    fn restore(&mut self, py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner = from_state(py, state)?;
        Ok(())
    }

    /// A controller from a `snapshot` array.
    #[staticmethod]
    fn from_state(py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: from_state(py, state)?,
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Vec<f64>,))> {
        let ctor = slf.get_type().getattr("from_state")?;
        Ok((ctor, (slf.borrow().inner.to_flat(),)))
    }

    /// Status flags of the last step (0: normal). See `mecanum_adrc.Status`.
    #[getter]
    fn status(&self) -> u32 {
        self.inner.status()
    }
    /// Consecutive held steps (0 after an accepted measurement).
    #[getter]
    fn held_steps(&self) -> u32 {
        self.inner.held_steps()
    }
    /// Held steps since construction or the last full reset.
    #[getter]
    fn fault_count(&self) -> u64 {
        self.inner.fault_count()
    }
    #[getter]
    fn strict(&self) -> bool {
        self.inner.policy().strict
    }
    #[getter]
    fn dt_min(&self) -> f64 {
        self.inner.policy().dt_min
    }
    #[getter]
    fn dt_max(&self) -> f64 {
        self.inner.policy().dt_max
    }
    #[getter]
    fn innovation_gate(&self) -> f64 {
        self.inner.policy().innovation_gate
    }

    /// One control period. Returns tau (N, N, N m), world frame.
    #[pyo3(signature = (y, pos_ref, vel_ref=None, acc_ref=None, *, t=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        y: Option<&Bound<'py, PyAny>>,
        pos_ref: &Bound<'py, PyAny>,
        vel_ref: Option<&Bound<'py, PyAny>>,
        acc_ref: Option<&Bound<'py, PyAny>>,
        t: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let tau = self.guarded(y, pos_ref, vel_ref, acc_ref, t)?;
        Ok(array(py, tau.as_slice()))
    }

    /// `step` writing tau into `out` (float64, shape (3,)) instead of a new array.
    #[pyo3(signature = (out, y, pos_ref, vel_ref=None, acc_ref=None, *, t=None))]
    fn step_into(
        &mut self,
        out: &Bound<'_, PyAny>,
        y: Option<&Bound<'_, PyAny>>,
        pos_ref: &Bound<'_, PyAny>,
        vel_ref: Option<&Bound<'_, PyAny>>,
        acc_ref: Option<&Bound<'_, PyAny>>,
        t: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        out3(out, "out")?; // before stepping: a bad `out` must not advance the state
        let tau = self.guarded(y, pos_ref, vel_ref, acc_ref, t)?;
        write3(out, "out", tau.as_slice())
    }

    /// Steps once per row of (N, 3) arrays (a logged run, a batch); returns tau (N, 3).
    #[pyo3(signature = (y, pos_ref, vel_ref=None, acc_ref=None))]
    fn step_batch<'py>(
        &mut self,
        py: Python<'py>,
        y: &Bound<'py, PyAny>,
        pos_ref: &Bound<'py, PyAny>,
        vel_ref: Option<&Bound<'py, PyAny>>,
        acc_ref: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let y = rows3_any(py, y, "y")?;
        let p = rows3(py, pos_ref, "pos_ref")?;
        let n = y.len();
        let zeros = || vec![0.0; n];
        let v = match vel_ref {
            Some(o) if !o.is_none() => rows3(py, o, "vel_ref")?,
            _ => zeros(),
        };
        let a = match acc_ref {
            Some(o) if !o.is_none() => rows3(py, o, "acc_ref")?,
            _ => zeros(),
        };
        for (name, len) in [
            ("pos_ref", p.len()),
            ("vel_ref", v.len()),
            ("acc_ref", a.len()),
        ] {
            if len != n {
                return Err(crate::errors::shape(
                    name,
                    &format!("shape ({}, 3) like y", n / 3),
                    format!("shape ({}, 3)", len / 3),
                ));
            }
        }
        let ctrl = &mut self.inner;
        let tau = core(py.detach(|| ctrl.step_batch(&y, &p, &v, &a)))?;
        array_n3(py, tau)
    }

    /// Bumpless reset at pose y0 (default: keep the disturbance estimate); `full=True` goes back
    /// to the constructed state at y0, v0.
    #[pyo3(signature = (y0=None, v0=None, *, full=None))]
    fn reset(
        &mut self,
        y0: Option<&Bound<'_, PyAny>>,
        v0: Option<&Bound<'_, PyAny>>,
        full: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let full = match full {
            Some(o) if !o.is_none() => bool_arg(o, "full")?,
            _ => false,
        };
        let y0 = vec3_or(y0, "y0", [0.0; 3])?;
        if full {
            let v0 = vec3_or(v0, "v0", [0.0; 3])?;
            self.inner.reset(&y0, &v0);
        } else {
            let v0 = match v0 {
                Some(v) if !v.is_none() => Some(Vector3::from(vec_n::<3>(v, "v0")?)),
                _ => None,
            };
            self.inner.rebase(&y0, v0.as_ref());
        }
        Ok(())
    }

    #[getter]
    fn robot(&self) -> PyRobot {
        PyRobot {
            inner: *self.inner.robot(),
        }
    }
    #[getter]
    fn gains(&self) -> PyGains {
        PyGains {
            inner: *self.inner.gains(),
        }
    }
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.options().dt
    }
    #[getter]
    fn observer(&self) -> &'static str {
        self.inner.options().observer.name()
    }
    #[getter]
    fn rejection(&self) -> bool {
        self.inner.options().rejection
    }
    #[getter]
    fn x1_hat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.position_estimate().as_slice())
    }
    #[getter]
    fn x2_hat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.velocity_estimate().as_slice())
    }
    #[getter]
    fn disturbance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.disturbance().as_slice())
    }
    #[getter]
    fn observer_input<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.sign_term().as_slice())
    }
    #[getter]
    fn filter_output<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.filter_output().as_slice())
    }
    #[getter]
    fn last_force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.last_force().as_slice())
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        let o = self.inner.options();
        format!(
            "Controller(dt={}, observer={:?}, rejection={})",
            o.dt,
            o.observer.name(),
            if o.rejection { "True" } else { "False" }
        )
    }
}
