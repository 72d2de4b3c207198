//! `Disturbance`, `PaperPlant` and the closed-loop `simulate`.

use adrc_core::{
    Controller, Disturbance, Integrator, PaperPlant, PaperPlantConfig, Plant, Reference, Robot,
    Uncertainty,
};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::control::PyController;
use crate::convert::{
    array, array_n3, class_arg, count_or, per_axis, rows3, scalar, vec3_or, vec_n, Given,
};
use crate::errors::{core, InvalidParameterError};
use crate::types::PyRobot;

/// External disturbance delta(t) (N, N, N m).
#[pyclass(name = "Disturbance", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PyDisturbance {
    pub inner: Disturbance,
}

#[pymethods]
impl PyDisturbance {
    /// No disturbance.
    #[staticmethod]
    fn none() -> Self {
        Self {
            inner: Disturbance::None,
        }
    }
    /// A constant force `value` (N, N, N m).
    #[staticmethod]
    fn constant(value: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: Disturbance::Constant(per_axis(value, "value")?.into()),
        })
    }
    /// `value` (N, N, N m) from `time` (s) on, zero before.
    #[staticmethod]
    fn step(time: &Bound<'_, PyAny>, value: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: Disturbance::Step {
                time: scalar(time, "time")?,
                value: per_axis(value, "value")?.into(),
            },
        })
    }
    /// `amplitude * sin(omega t + phase)` per axis (N; rad/s; rad).
    #[staticmethod]
    #[pyo3(signature = (amplitude, omega, phase=None))]
    fn sine(
        amplitude: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
        phase: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let phase = match phase {
            Some(p) if !p.is_none() => per_axis(p, "phase")?,
            _ => [0.0; 3],
        };
        Ok(Self {
            inner: Disturbance::Sine {
                amplitude: per_axis(amplitude, "amplitude")?.into(),
                omega: per_axis(omega, "omega")?.into(),
                phase: phase.into(),
            },
        })
    }
    /// Row k of an (N, 3) array held over control period k; the last row after the end.
    #[staticmethod]
    fn samples(py: Python<'_>, values: &Bound<'_, PyAny>) -> PyResult<Self> {
        let flat = rows3(py, values, "values")?;
        let rows = flat
            .chunks_exact(3)
            .map(|c| Vector3::new(c[0], c[1], c[2]))
            .collect();
        Ok(Self {
            inner: Disturbance::Samples(rows),
        })
    }

    /// Kind name: none, constant, step, sine or samples.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            Disturbance::None => "none",
            Disturbance::Constant(_) => "constant",
            Disturbance::Step { .. } => "step",
            Disturbance::Sine { .. } => "sine",
            Disturbance::Samples(_) => "samples",
        }
    }

    /// delta (N, N, N m) at time `t` (s) in control period `k`.
    #[pyo3(signature = (t, k=None))]
    fn at<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        k: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = scalar(t, "t")?;
        let k = count_or(k, "k", 0, u32::MAX as u64)? as usize;
        Ok(array(py, self.inner.at(k, t).as_slice()))
    }

    fn __repr__(&self) -> String {
        format!("Disturbance.{}(...)", self.kind())
    }
}

/// The paper's plant (eq. 8) with parametric uncertainty and a disturbance.
#[pyclass(name = "PaperPlant", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyPaperPlant {
    pub(crate) robot: Robot,
    pub(crate) inner: PaperPlant,
    pub(crate) dt: f64,
    k: usize,
}

#[pymethods]
impl PyPaperPlant {
    #[new]
    #[pyo3(signature = (robot=None, *, dt=Given::Absent, mass_error=None, friction_error=None,
        disturbance=None, integrator=Given::Absent, substeps=Given::Absent),
        text_signature = "(robot=None, *, dt=0.001, mass_error=None, friction_error=None, \
        disturbance=None, integrator='rk4', substeps=10)")]
    fn new(
        robot: Option<&Bound<'_, PyAny>>,
        dt: Given<'_>,
        mass_error: Option<&Bound<'_, PyAny>>,
        friction_error: Option<&Bound<'_, PyAny>>,
        disturbance: Option<&Bound<'_, PyAny>>,
        integrator: Given<'_>,
        substeps: Given<'_>,
    ) -> PyResult<Self> {
        let robot =
            class_arg::<PyRobot>(robot, "robot", "a Robot")?.map_or_else(Robot::paper, |r| r.inner);
        let dt = dt.scalar("dt", 1e-3)?;
        let dm = vec3_or(mass_error, "mass_error", [0.0; 3])?;
        let dmu = vec3_or(friction_error, "friction_error", [0.0; 3])?;
        let disturbance = class_arg::<PyDisturbance>(disturbance, "disturbance", "a Disturbance")?;
        let integrator =
            integrator.string("integrator", "'rk4' or 'semi_implicit_euler'", "rk4")?;
        let substeps = match substeps {
            Given::Absent => 10,
            Given::Obj(o) if o.is_none() => {
                return Err(crate::errors::type_error("substeps", "an integer", "None"))
            }
            Given::Obj(o) => count_or(Some(&o), "substeps", 10, 1_000_000)?,
        };
        if substeps < 1 {
            return Err(InvalidParameterError::new_err(
                "substeps must be >= 1, got 0",
            ));
        }
        let config = PaperPlantConfig {
            uncertainty: core(Uncertainty::new(&robot, dm.into(), dmu.into()))?,
            disturbance: disturbance.map(|d| d.inner).unwrap_or_default(),
            integrator: core(integrator.parse::<Integrator>())?,
            substeps: substeps as usize,
        };
        let inner = core(PaperPlant::new(&robot, config, dt))?;
        Ok(Self {
            robot,
            inner,
            dt,
            k: 0,
        })
    }

    /// Pose q0 (m, m, rad) and velocity v0 (default 0); time back to 0.
    #[pyo3(signature = (q0=None, v0=None))]
    fn reset(
        &mut self,
        q0: Option<&Bound<'_, PyAny>>,
        v0: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let q0 = vec3_or(q0, "q0", [0.0; 3])?;
        let v0 = vec3_or(v0, "v0", [0.0; 3])?;
        self.inner.reset(&q0, &v0);
        self.k = 0;
        Ok(())
    }

    /// Advances one control period with `tau` (N, N, N m) held.
    fn advance(&mut self, tau: &Bound<'_, PyAny>) -> PyResult<()> {
        let tau = crate::convert::force3(tau, "tau")?;
        self.inner.advance(self.k, &tau);
        self.k += 1;
        Ok(())
    }

    /// True lumped disturbance Gamma (N, N, N m) at the current time under `tau`.
    fn lumped_disturbance<'py>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let tau = crate::convert::force3(tau, "tau")?;
        Ok(array(
            py,
            self.inner.lumped_disturbance(self.k, &tau).as_slice(),
        ))
    }

    #[getter]
    fn pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.pose().as_slice())
    }
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.velocity().as_slice())
    }
    #[getter]
    fn time(&self) -> f64 {
        self.k as f64 * self.dt
    }
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }
    #[getter]
    fn robot(&self) -> PyRobot {
        PyRobot { inner: self.robot }
    }
    #[getter]
    fn integrator(&self) -> &'static str {
        self.inner.config().integrator.name()
    }
    #[getter]
    fn substeps(&self) -> usize {
        self.inner.config().substeps
    }
}

/// Closed-loop simulation (GIL released). Returns a dict of arrays; see `mecanum_adrc.simulate`.
#[pyfunction]
#[pyo3(signature = (controller, plant, pos, vel, acc, q0=None, anti_windup=Given::Absent),
    text_signature = "(controller, plant, pos, vel, acc, q0=None, anti_windup=True)")]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    plant: &Bound<'py, PyAny>,
    pos: &Bound<'py, PyAny>,
    vel: &Bound<'py, PyAny>,
    acc: &Bound<'py, PyAny>,
    q0: Option<&Bound<'py, PyAny>>,
    anti_windup: Given<'py>,
) -> PyResult<Bound<'py, PyDict>> {
    let ctrl = class_arg::<PyController>(Some(controller), "controller", "a Controller")?
        .ok_or_else(|| crate::errors::type_error("controller", "a Controller", "None"))?
        .inner;
    let anti_windup = anti_windup.flag("anti_windup", true)?;
    let reference = [
        rows3(py, pos, "pos")?,
        rows3(py, vel, "vel")?,
        rows3(py, acc, "acc")?,
    ];
    let q0 = match q0 {
        Some(q) if !q.is_none() => Some(vec_n::<3>(q, "q0")?),
        _ => None,
    };
    if let Ok(p) = plant.cast::<PyPaperPlant>() {
        let p = p.borrow();
        check_dt(&ctrl, p.dt)?;
        return run(py, &ctrl, p.inner.clone(), reference, q0, anti_windup);
    }
    if let Ok(p) = plant.cast::<crate::wheeled::PyWheeledPlant>() {
        let p = p.borrow();
        check_dt(&ctrl, p.dt)?;
        return run(py, &ctrl, p.inner.clone(), reference, q0, anti_windup);
    }
    Err(crate::errors::type_error(
        "plant",
        "a PaperPlant or a WheeledPlant",
        plant.get_type().name()?,
    ))
}

/// The plant must sample at the controller's period.
pub fn check_dt(ctrl: &Controller, plant_dt: f64) -> PyResult<()> {
    let dt = ctrl.options().dt;
    if (plant_dt - dt).abs() > 1e-12 * dt {
        return Err(InvalidParameterError::new_err(format!(
            "plant.dt must equal controller.dt = {dt}, got {plant_dt}"
        )));
    }
    Ok(())
}

/// Runs the core simulation without the GIL and packs the result.
pub fn run<'py, P: Plant + Send>(
    py: Python<'py>,
    ctrl: &Controller,
    mut plant: P,
    reference: [Vec<f64>; 3],
    q0: Option<[f64; 3]>,
    anti_windup: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let [p, v, a] = reference;
    let result = py.detach(|| -> adrc_core::Result<_> {
        let r = Reference::new(&p, &v, &a)?;
        adrc_core::simulate_with(ctrl, &mut plant, &r, q0, anti_windup)
    });
    let r = core(result)?;
    let out = PyDict::new(py);
    out.set_item("time", PyArray1::from_vec(py, r.time))?;
    for (name, data) in [
        ("pose", r.pose),
        ("velocity", r.velocity),
        ("measured", r.measured),
        ("tau", r.tau),
        ("applied", r.applied),
        ("gamma", r.gamma),
        ("gamma_hat", r.gamma_hat),
        ("x1_hat", r.x1_hat),
        ("x2_hat", r.x2_hat),
        ("observer_input", r.observer_input),
        ("pos_ref", p),
        ("vel_ref", v),
        ("acc_ref", a),
    ] {
        out.set_item(name, array_n3(py, data)?)?;
    }
    for (name, data) in [
        ("wheel_voltage", r.wheel_voltage),
        ("wheel_current", r.wheel_current),
        ("wheel_slip", r.wheel_slip),
    ] {
        if !data.is_empty() {
            let n = data.len() / 4;
            out.set_item(name, PyArray1::from_vec(py, data).reshape([n, 4])?)?;
        }
    }
    Ok(out)
}
