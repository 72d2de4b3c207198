//! `LinearAdrc` and `Pid`: the baseline controllers of the core (`control/ladrc.rs`,
//! `control/pid.rs`), and `ControllerArg`, any of the three controllers as an argument.

use adrc_core::{
    control::checked_step, AnyController, Control, LinearAdrc, LinearGains, Pid, PidGains, Robot,
};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::args::{n, Obj, PerAxis, Real, Vec3};
use crate::control::PyController;
use crate::convert::{array, type_name};
use crate::errors::{core, in_use, type_error};
use crate::types::PyRobot;

/// The methods the baseline classes share (the core's `Control` trait), plus the class's own.
macro_rules! baseline_class {
    ($ty:ident { $($own:tt)* }) => {
        #[pymethods]
        impl $ty {
            /// One control period: measured pose `y` (m, m, rad), reference position, velocity
            /// and acceleration (default 0); returns tau (N, N, N m), world frame. A
            /// non-finite or out-of-range measurement is refused (no fault policy here).
            #[pyo3(signature = (y, pos_ref, vel_ref=None, acc_ref=None),
                text_signature = "($self, y, pos_ref, vel_ref=(0.0, 0.0, 0.0), acc_ref=(0.0, 0.0, 0.0))")]
            fn step<'py>(
                &mut self,
                py: Python<'py>,
                y: crate::args::Vec3Any<n::y>,
                pos_ref: crate::args::Vec3Any<n::pos_ref>,
                vel_ref: Option<crate::args::Vec3Any<n::vel_ref>>,
                acc_ref: Option<crate::args::Vec3Any<n::acc_ref>>,
            ) -> PyResult<Bound<'py, PyArray1<f64>>> {
                let zero = [0.0; 3];
                let tau = core(checked_step(
                    &mut self.inner,
                    &y.0,
                    &pos_ref.0,
                    &vel_ref.map_or(zero, |v| v.0),
                    &acc_ref.map_or(zero, |a| a.0),
                ))?;
                Ok(array(py, tau.as_slice()))
            }

            /// Starts from pose y0 (m, m, rad) moving at v0 (m/s, m/s, rad/s); default 0.
            #[pyo3(signature = (y0=None, v0=None),
                text_signature = "($self, y0=(0.0, 0.0, 0.0), v0=(0.0, 0.0, 0.0))")]
            fn reset(&mut self, y0: Option<Vec3<n::y0>>, v0: Option<Vec3<n::v0>>) -> PyResult<()> {
                let zero = [0.0; 3];
                let y0 = core(adrc_core::error::signal3("y0", &y0.map_or(zero, |y| y.0)))?;
                let v0 = core(adrc_core::error::signal3("v0", &v0.map_or(zero, |v| v.0)))?;
                Control::reset(&mut self.inner, &y0, &v0);
                Ok(())
            }

            /// The force actually applied over the period the last step started (N, N, N m):
            /// anti-windup.
            fn set_applied_force(&mut self, tau: Vec3<n::tau>) -> PyResult<()> {
                let tau = core(adrc_core::error::force3("tau", &tau.0))?;
                Control::set_applied_force(&mut self.inner, &tau);
                Ok(())
            }

            /// Control period (s).
            #[getter]
            fn dt(&self) -> f64 {
                Control::dt(&self.inner)
            }
            /// Position estimate (m, m, rad).
            #[getter]
            fn x1_hat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                array(py, Control::position_estimate(&self.inner).as_slice())
            }
            /// Velocity estimate (m/s, m/s, rad/s).
            #[getter]
            fn x2_hat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                array(py, Control::velocity_estimate(&self.inner).as_slice())
            }
            /// Disturbance estimate (N, N, N m).
            #[getter]
            fn disturbance<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                array(py, Control::disturbance(&self.inner).as_slice())
            }
            /// The controller's innovation of the last step (m, m, rad): the linear ESO's
            /// `y - z1[k|k-1]`, the PID's tracking error.
            #[getter]
            fn observer_input<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                array(py, Control::observer_input(&self.inner).as_slice())
            }

            fn __copy__(&self) -> Self {
                self.clone()
            }

            $($own)*
        }
    };
}

/// Linear ADRC: current-form linear extended state observer and a bandwidth-parametrized law
/// (docs/model.md section 11).
#[pyclass(name = "LinearAdrc", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyLinearAdrc {
    inner: LinearAdrc,
}

baseline_class!(PyLinearAdrc {
    #[new]
    #[pyo3(signature = (robot=None, *, observer_bandwidth, controller_bandwidth, dt=None),
        text_signature = "(robot=None, *, observer_bandwidth, controller_bandwidth, dt=0.001)")]
    fn new(
        robot: Option<Obj<PyRobot, n::robot>>,
        observer_bandwidth: PerAxis<n::observer_bandwidth>,
        controller_bandwidth: PerAxis<n::controller_bandwidth>,
        dt: Option<Real<n::dt>>,
    ) -> PyResult<Self> {
        let robot = robot.map_or_else(Robot::paper, |r| r.0);
        let gains = core(LinearGains::new(observer_bandwidth.0, controller_bandwidth.0))?;
        let dt = dt.map_or(adrc_core::ControllerOptions::DEFAULT_DT, |d| d.0);
        Ok(Self {
            inner: core(LinearAdrc::new(&robot, gains, dt))?,
        })
    }

    /// Observer bandwidth w_o (rad/s).
    #[getter]
    fn observer_bandwidth<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.gains().observer_bandwidth.as_slice())
    }
    /// Closed-loop bandwidth w_c (rad/s).
    #[getter]
    fn controller_bandwidth<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.gains().controller_bandwidth.as_slice())
    }

    fn __repr__(&self) -> String {
        let g = self.inner.gains();
        format!(
            "LinearAdrc(observer_bandwidth={:?}, controller_bandwidth={:?}, dt={})",
            g.observer_bandwidth.as_slice(),
            g.controller_bandwidth.as_slice(),
            Control::dt(&self.inner)
        )
    }
});

/// PID with reference feedforward, filtered derivative and back-calculation anti-windup
/// (docs/model.md section 11).
#[pyclass(name = "Pid", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyPid {
    inner: Pid,
}

baseline_class!(PyPid {
    #[new]
    #[pyo3(signature = (robot=None, *, bandwidth, filter_ratio=None, dt=None),
        text_signature = "(robot=None, *, bandwidth, filter_ratio=10.0, dt=0.001)")]
    fn new(
        robot: Option<Obj<PyRobot, n::robot>>,
        bandwidth: PerAxis<n::bandwidth>,
        filter_ratio: Option<Real<n::filter_ratio>>,
        dt: Option<Real<n::dt>>,
    ) -> PyResult<Self> {
        let robot = robot.map_or_else(Robot::paper, |r| r.0);
        let ratio = filter_ratio.map_or(PidGains::DEFAULT_FILTER_RATIO, |r| r.0);
        let gains = core(PidGains::from_bandwidth(bandwidth.0, ratio))?;
        let dt = dt.map_or(adrc_core::ControllerOptions::DEFAULT_DT, |d| d.0);
        Ok(Self {
            inner: core(Pid::new(&robot, gains, dt))?,
        })
    }

    /// Gains (kp 1/s², ki 1/s³, kd 1/s) as a dict of arrays.
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let g = self.inner.gains();
        let d = pyo3::types::PyDict::new(py);
        d.set_item("kp", array(py, g.kp.as_slice()))?;
        d.set_item("ki", array(py, g.ki.as_slice()))?;
        d.set_item("kd", array(py, g.kd.as_slice()))?;
        d.set_item("derivative_filter", array(py, g.derivative_filter.as_slice()))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let g = self.inner.gains();
        format!(
            "Pid(kp={:?}, ki={:?}, kd={:?}, dt={})",
            g.kp.as_slice(),
            g.ki.as_slice(),
            g.kd.as_slice(),
            Control::dt(&self.inner)
        )
    }
});

/// Any of the controllers (Controller, LinearAdrc, Pid), copied out.
pub struct ControllerArg(pub AnyController);

impl<'a, 'py> FromPyObject<'a, 'py> for ControllerArg {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if let Ok(c) = obj.cast::<PyController>() {
            let c = c.try_borrow().map_err(|_| in_use("controller"))?;
            return Ok(Self(AnyController::Adrc(c.inner)));
        }
        if let Ok(c) = obj.cast::<PyLinearAdrc>() {
            let c = c.try_borrow().map_err(|_| in_use("controller"))?;
            return Ok(Self(AnyController::Linear(c.inner)));
        }
        if let Ok(c) = obj.cast::<PyPid>() {
            let c = c.try_borrow().map_err(|_| in_use("controller"))?;
            return Ok(Self(AnyController::Pid(c.inner)));
        }
        Err(type_error(
            "controller",
            "a Controller, LinearAdrc or Pid",
            type_name(&obj),
        ))
    }
}
