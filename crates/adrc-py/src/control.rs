//! `Controller`: the ADRC loop for a user's own control loop.

use adrc_core::{Controller, ControllerOptions, Gains, ObserverKind, Robot};
use nalgebra::Vector3;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::{array, array_n3, rows3, vec3_or, vec_n, write3};
use crate::errors::core;
use crate::types::{PyGains, PyRobot};

/// ADRC controller: observer (eq. 13), Butterworth filter (eq. 15), control law (eq. 17).
#[pyclass(name = "Controller", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyController {
    pub inner: Controller,
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (robot=None, gains=None, dt=1e-3, *, observer="implicit", rejection=true))]
    fn new(
        robot: Option<PyRef<'_, PyRobot>>,
        gains: Option<PyRef<'_, PyGains>>,
        dt: f64,
        observer: &str,
        rejection: bool,
    ) -> PyResult<Self> {
        let robot = robot.map(|r| r.inner).unwrap_or_else(Robot::paper);
        let gains = gains.map(|g| g.inner).unwrap_or_else(Gains::paper);
        let observer: ObserverKind = core(observer.parse())?;
        let options = ControllerOptions {
            dt,
            observer,
            rejection,
        };
        Ok(Self {
            inner: core(Controller::new(robot, gains, options))?,
        })
    }

    /// One control period. Returns tau (N, N, N m), world frame.
    #[pyo3(signature = (y, pos_ref, vel_ref=None, acc_ref=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        y: &Bound<'py, PyAny>,
        pos_ref: &Bound<'py, PyAny>,
        vel_ref: Option<&Bound<'py, PyAny>>,
        acc_ref: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let y = Vector3::from(vec_n::<3>(y, "y")?);
        let p = Vector3::from(vec_n::<3>(pos_ref, "pos_ref")?);
        let v = vec3_or(vel_ref, "vel_ref", [0.0; 3])?;
        let a = vec3_or(acc_ref, "acc_ref", [0.0; 3])?;
        let tau = self.inner.step(&y, &p, &v, &a);
        Ok(array(py, tau.as_slice()))
    }

    /// `step` writing tau into `out` (float64, shape (3,)) instead of a new array.
    #[pyo3(signature = (out, y, pos_ref, vel_ref=None, acc_ref=None))]
    fn step_into(
        &mut self,
        out: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
        pos_ref: &Bound<'_, PyAny>,
        vel_ref: Option<&Bound<'_, PyAny>>,
        acc_ref: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let y = Vector3::from(vec_n::<3>(y, "y")?);
        let p = Vector3::from(vec_n::<3>(pos_ref, "pos_ref")?);
        let v = vec3_or(vel_ref, "vel_ref", [0.0; 3])?;
        let a = vec3_or(acc_ref, "acc_ref", [0.0; 3])?;
        let tau = self.inner.step(&y, &p, &v, &a);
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
        let y = rows3(py, y, "y")?;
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
        let tau = py.detach(|| ctrl.step_batch(&y, &p, &v, &a));
        array_n3(py, tau)
    }

    /// Observer at y0 (m, m, rad) with velocity v0 (default 0), filter at rest.
    #[pyo3(signature = (y0=None, v0=None))]
    fn reset(
        &mut self,
        y0: Option<&Bound<'_, PyAny>>,
        v0: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let y0 = vec3_or(y0, "y0", [0.0; 3])?;
        let v0 = vec3_or(v0, "v0", [0.0; 3])?;
        self.inner.reset(&y0, &v0);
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
        array(py, self.inner.observer().x1().as_slice())
    }
    #[getter]
    fn x2_hat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.observer().x2().as_slice())
    }
    #[getter]
    fn disturbance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.disturbance().as_slice())
    }
    #[getter]
    fn observer_input<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.observer().sign_term().as_slice())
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
