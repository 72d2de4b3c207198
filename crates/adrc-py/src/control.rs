//! `Controller`: the ADRC loop for a user's own control loop.

use adrc_core::{Controller, ControllerOptions, FaultPolicy, Gains, ObserverKind, Robot};
use nalgebra::Vector3;
use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::args::{
    n, Count, Flag, Limit, Obj, PerAxis, PerAxisLimit, Real, Rows3, Rows3Any, Text, Vec3, Vec3Any,
};
use crate::convert::{array, array_n3, check_real_dtype, out3, real, write3};
use crate::errors::{core, in_use};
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
fn measurement(y: Option<Vec3Any<n::y>>) -> Vector3<f64> {
    y.map_or(Vector3::repeat(f64::NAN), |y| y.0.into())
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
    strict: Option<Flag<n::strict>>,
    dt_min: Option<Real<n::dt_min>>,
    dt_max: Option<Real<n::dt_max>>,
    innovation_gate: Option<Limit<n::innovation_gate>>,
) -> FaultPolicy {
    if let Some(s) = strict {
        p.strict = s.0;
    }
    if let Some(x) = dt_min {
        p.dt_min = x.0;
    }
    if let Some(x) = dt_max {
        p.dt_max = x.0;
    }
    if let Some(x) = innovation_gate {
        p.innovation_gate = x.0;
    }
    p
}

impl PyController {
    fn guarded(
        &mut self,
        y: Option<Vec3Any<n::y>>,
        pos_ref: Vec3Any<n::pos_ref>,
        vel_ref: Option<Vec3Any<n::vel_ref>>,
        acc_ref: Option<Vec3Any<n::acc_ref>>,
        t: Option<Limit<n::t>>,
    ) -> PyResult<Vector3<f64>> {
        let y = measurement(y);
        let p = pos_ref.0.into();
        let v = vel_ref.map_or([0.0; 3], |v| v.0).into();
        let a = acc_ref.map_or([0.0; 3], |a| a.0).into();
        core(self.inner.step_at(&y, &p, &v, &a, t.map(|t| t.0)))
    }
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (robot=None, gains=None, dt=None, *, observer=None, rejection=None,
        strict=None, dt_min=None, dt_max=None, innovation_gate=None, shaping_rate=None,
        shaping_jerk=None, noise=None, latency=None, latency_time=None, torque_limit=None,
        braking=None),
        text_signature = "(robot=None, gains=None, dt=0.001, *, observer='implicit', \
        rejection=True, strict=False, dt_min=None, dt_max=None, innovation_gate=None, \
        shaping_rate=None, shaping_jerk=None, noise=None, latency=None, latency_time=None, \
        torque_limit=None, braking=None)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        robot: Option<Obj<PyRobot, n::robot>>,
        gains: Option<Obj<PyGains, n::gains>>,
        dt: Option<Real<n::dt>>,
        observer: Option<Text<n::observer>>,
        rejection: Option<Flag<n::rejection>>,
        strict: Option<Flag<n::strict>>,
        dt_min: Option<Real<n::dt_min>>,
        dt_max: Option<Real<n::dt_max>>,
        innovation_gate: Option<Limit<n::innovation_gate>>,
        shaping_rate: Option<PerAxisLimit<n::shaping_rate>>,
        shaping_jerk: Option<PerAxisLimit<n::shaping_jerk>>,
        noise: Option<PerAxis<n::noise>>,
        latency: Option<Count<n::latency>>,
        latency_time: Option<Limit<n::latency_time>>,
        torque_limit: Option<Limit<n::torque_limit>>,
        braking: Option<PerAxis<n::braking>>,
    ) -> PyResult<Self> {
        let robot = robot.map_or_else(Robot::paper, |r| r.0);
        let gains = gains.map_or_else(Gains::default, |g| g.0);
        let options = ControllerOptions {
            dt: dt.map_or(ControllerOptions::DEFAULT_DT, |d| d.0),
            observer: observer.map_or(Ok(ObserverKind::DEFAULT), |o| core(o.0.parse()))?,
            rejection: rejection.is_none_or(|r| r.0),
            noise: noise.map_or([0.0; 3], |x| x.0).into(),
            // A count beyond usize is beyond the core's limit too: it refuses it by name.
            latency: latency.map(|x| usize::try_from(x.0).unwrap_or(usize::MAX)),
            latency_time: latency_time.map(|x| x.0),
            torque_limit: torque_limit.map_or(f64::INFINITY, |x| x.0),
            braking: braking.map(|b| b.0.into()),
        };
        let mut inner = core(Controller::new(robot, gains, options))?;
        let policy = policy_from(*inner.policy(), strict, dt_min, dt_max, innovation_gate);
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
        rate: Option<PerAxisLimit<n::shaping_rate>>,
        jerk: Option<PerAxisLimit<n::shaping_jerk>>,
    ) -> PyResult<()> {
        let off = [f64::INFINITY; 3];
        let (r, j) = (rate.map_or(off, |r| r.0), jerk.map_or(off, |j| j.0));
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
        strict: Option<Flag<n::strict>>,
        dt_min: Option<Real<n::dt_min>>,
        dt_max: Option<Real<n::dt_max>>,
        innovation_gate: Option<Limit<n::innovation_gate>>,
    ) -> PyResult<()> {
        let policy = policy_from(
            *self.inner.policy(),
            strict,
            dt_min,
            dt_max,
            innovation_gate,
        );
        core(self.inner.set_policy(policy))
    }

    /// Tells the observer the force actually applied over the period the last step started
    /// (after actuator saturation): anti-windup. Call after `step`, before the next one.
    fn set_applied_force(&mut self, tau: Vec3<n::tau>) -> PyResult<()> {
        let tau = core(adrc_core::error::force3("tau", &tau.0))?;
        self.inner.set_applied_force(&tau);
        Ok(())
    }

    /// Changes the gains while running, without a jump in the disturbance estimate.
    fn set_gains(&mut self, gains: Obj<PyGains, n::gains>) -> PyResult<()> {
        core(self.inner.set_gains(gains.0))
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
        let state = slf
            .try_borrow()
            .map_err(|_| in_use("controller"))?
            .inner
            .to_flat();
        Ok((ctor, (state,)))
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
    /// Raise instead of holding on an invalid or gated measurement.
    #[getter]
    fn strict(&self) -> bool {
        self.inner.policy().strict
    }
    /// Smallest sample interval used (s), default dt / 2.
    #[getter]
    fn dt_min(&self) -> f64 {
        self.inner.policy().dt_min
    }
    /// Largest sample interval used (s), default 2 dt.
    #[getter]
    fn dt_max(&self) -> f64 {
        self.inner.policy().dt_max
    }
    /// Largest accepted |y - prediction| per axis (m, m, rad); inf: off (default).
    #[getter]
    fn innovation_gate(&self) -> f64 {
        self.inner.policy().innovation_gate
    }

    /// One control period. Returns tau (N, N, N m), world frame.
    #[pyo3(signature = (y, pos_ref, vel_ref=None, acc_ref=None, *, t=None),
        text_signature = "($self, y, pos_ref, vel_ref=(0.0, 0.0, 0.0), acc_ref=(0.0, 0.0, 0.0), \
        *, t=None)")]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        y: Option<Vec3Any<n::y>>,
        pos_ref: Vec3Any<n::pos_ref>,
        vel_ref: Option<Vec3Any<n::vel_ref>>,
        acc_ref: Option<Vec3Any<n::acc_ref>>,
        t: Option<Limit<n::t>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let tau = self.guarded(y, pos_ref, vel_ref, acc_ref, t)?;
        Ok(array(py, tau.as_slice()))
    }

    /// `step` writing tau into `out` (float64, shape (3,)) instead of a new array.
    #[pyo3(signature = (out, y, pos_ref, vel_ref=None, acc_ref=None, *, t=None),
        text_signature = "($self, out, y, pos_ref, vel_ref=(0.0, 0.0, 0.0), \
        acc_ref=(0.0, 0.0, 0.0), *, t=None)")]
    fn step_into(
        &mut self,
        out: &Bound<'_, PyAny>,
        y: Option<Vec3Any<n::y>>,
        pos_ref: Vec3Any<n::pos_ref>,
        vel_ref: Option<Vec3Any<n::vel_ref>>,
        acc_ref: Option<Vec3Any<n::acc_ref>>,
        t: Option<Limit<n::t>>,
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
        y: Rows3Any<n::y>,
        pos_ref: Rows3<n::pos_ref>,
        vel_ref: Option<Rows3<n::vel_ref>>,
        acc_ref: Option<Rows3<n::acc_ref>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (y, p) = (y.0, pos_ref.0);
        let (v, a) = (vel_ref.map(|v| v.0), acc_ref.map(|a| a.0));
        let ctrl = &mut self.inner;
        let tau = core(py.detach(|| ctrl.step_batch(&y, &p, v.as_deref(), a.as_deref())))?;
        array_n3(py, tau)
    }

    /// Bumpless reset at pose y0 (the disturbance estimate is kept); `full=True` goes back to
    /// the constructed state at y0, v0.
    #[pyo3(signature = (y0=None, v0=None, *, full=None),
        text_signature = "($self, y0=(0.0, 0.0, 0.0), v0=None, *, full=False)")]
    fn reset(
        &mut self,
        y0: Option<Vec3<n::y0>>,
        v0: Option<Vec3<n::v0>>,
        full: Option<Flag<n::full>>,
    ) -> PyResult<()> {
        let y0 = core(adrc_core::error::signal3(
            "y0",
            &y0.map_or([0.0; 3], |y| y.0),
        ))?;
        let full = full.is_some_and(|f| f.0);
        let v0 = v0
            .map(|v| core(adrc_core::error::signal3("v0", &v.0)))
            .transpose()?;
        if full {
            self.inner.reset(&y0, &v0.unwrap_or_else(Vector3::zeros));
        } else {
            self.inner.rebase(&y0, v0.as_ref());
        }
        Ok(())
    }

    /// The nominal robot the controller uses (M and mu of eq. 7).
    #[getter]
    fn robot(&self) -> PyRobot {
        PyRobot {
            inner: *self.inner.robot(),
        }
    }
    /// The gains in use (observer C1-C3, filter cut-offs, K1, K2).
    #[getter]
    fn gains(&self) -> PyGains {
        PyGains {
            inner: *self.inner.gains(),
        }
    }
    /// Control period (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.options().dt
    }
    /// "implicit", "explicit" or "boundary".
    #[getter]
    fn observer(&self) -> &'static str {
        self.inner.options().observer.name()
    }
    /// Declared measurement-noise standard deviation (m, m, rad); zero unless declared.
    #[getter]
    fn noise<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.options().noise.as_slice())
    }
    /// Per-wheel torque limit known to the controller (N m); inf: none.
    #[getter]
    fn torque_limit(&self) -> f64 {
        self.inner.torque_limit()
    }
    /// Braking deceleration of the torque limit's conditioning (m/s^2, m/s^2, rad/s^2).
    #[getter]
    fn braking_deceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.braking_deceleration().as_slice())
    }
    /// Declared measurement latency, whole control periods (0: none; with a latency_time of
    /// (d + f) dt, 0 <= f < 1, the d).
    #[getter]
    fn latency(&self) -> usize {
        self.inner.latency()
    }
    /// Declared measurement latency (s): latency_time as given, or latency times dt.
    #[getter]
    fn latency_time(&self) -> f64 {
        self.inner.latency_time()
    }
    /// Pose predicted for now from the delayed estimate (m, m, rad): what the law uses with a
    /// declared latency; x1_hat without one.
    #[getter]
    fn predicted_pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.predicted_pose().as_slice())
    }
    /// Boundary-layer width of the boundary observer, 3 x noise (m, m, rad); zero otherwise.
    #[getter]
    fn boundary_width<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.boundary_width().as_slice())
    }
    /// Whether the disturbance estimate is subtracted in the law (eq. 17).
    #[getter]
    fn rejection(&self) -> bool {
        self.inner.options().rejection
    }
    /// Observer position estimate (m, m, rad).
    #[getter]
    fn x1_hat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.position_estimate().as_slice())
    }
    /// Observer velocity estimate (m/s, m/s, rad/s).
    #[getter]
    fn x2_hat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.velocity_estimate().as_slice())
    }
    /// Disturbance estimate Gamma_hat = M C3 LPF(s) of the last step (N, N, N m).
    #[getter]
    fn disturbance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.disturbance().as_slice())
    }
    /// Sign term s of the last step, the filter input (dimensionless, in [-1, 1]).
    #[getter]
    fn observer_input<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.sign_term().as_slice())
    }
    /// Butterworth output of the last step (dimensionless).
    #[getter]
    fn filter_output<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.filter_output().as_slice())
    }
    /// tau returned by the last step (N, N, N m).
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
            "Controller(robot={}, gains={}, dt={}, observer={:?}, rejection={})",
            crate::types::robot_repr(self.inner.robot()),
            crate::types::gains_repr(self.inner.gains()),
            o.dt,
            o.observer.name(),
            if o.rejection { "True" } else { "False" }
        )
    }
}
