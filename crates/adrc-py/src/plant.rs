//! `Disturbance`, `PaperPlant` and the closed-loop `simulate`.

use adrc_core::{
    AnyController, AnyPlant, Disturbance, Integrator, PaperPlant, PaperPlantConfig, Plant,
    Reference, Robot, Uncertainty,
};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::{n, Count, Flag, Obj, PerAxis, Real, Rows3, Text, Vec3};
use crate::baselines::ControllerArg;
use crate::convert::{array, array_n3, type_name};
use crate::errors::{core, in_use, type_error};
use crate::types::PyRobot;
use crate::wheeled::PyWheeledPlant;

/// External disturbance delta(t) (N, N, N m).
#[pyclass(name = "Disturbance", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PyDisturbance {
    pub inner: Disturbance,
}

impl PyDisturbance {
    /// Validated in the core.
    fn checked(inner: Disturbance) -> PyResult<Self> {
        core(inner.validate())?;
        Ok(Self { inner })
    }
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
    fn constant(value: PerAxis<n::value>) -> PyResult<Self> {
        Self::checked(Disturbance::Constant(value.0.into()))
    }
    /// `value` (N, N, N m) from `time` (s) on, zero before.
    #[staticmethod]
    fn step(time: Real<n::time>, value: PerAxis<n::value>) -> PyResult<Self> {
        Self::checked(Disturbance::Step {
            time: time.0,
            value: value.0.into(),
        })
    }
    /// `amplitude * sin(omega t + phase)` per axis (N; rad/s; rad).
    #[staticmethod]
    #[pyo3(signature = (amplitude, omega, phase=None))]
    fn sine(
        amplitude: PerAxis<n::amplitude>,
        omega: PerAxis<n::omega>,
        phase: Option<PerAxis<n::phase>>,
    ) -> PyResult<Self> {
        Self::checked(Disturbance::Sine {
            amplitude: amplitude.0.into(),
            omega: omega.0.into(),
            phase: phase.map_or([0.0; 3], |p| p.0).into(),
        })
    }
    /// Row k of an (N, 3) array held over control period k; the last row after the end.
    #[staticmethod]
    fn samples(values: Rows3<n::values>) -> PyResult<Self> {
        Self::checked(core(Disturbance::samples(&values.0))?)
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
    #[pyo3(signature = (t, k=None), text_signature = "($self, t, k=0)")]
    fn at<'py>(
        &self,
        py: Python<'py>,
        t: Real<n::t>,
        k: Option<Count<n::k>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let k = usize::try_from(k.map_or(0, |k| k.0)).unwrap_or(usize::MAX);
        Ok(array(py, self.inner.at(k, t.0).as_slice()))
    }

    /// The factory call that builds this disturbance, with its parameters (N, s, rad/s, rad).
    fn __repr__(&self) -> String {
        let v = |x: &nalgebra::Vector3<f64>| format!("({}, {}, {})", x[0], x[1], x[2]);
        match &self.inner {
            Disturbance::None => "Disturbance.none()".to_owned(),
            Disturbance::Constant(c) => format!("Disturbance.constant({})", v(c)),
            Disturbance::Step { time, value } => {
                format!("Disturbance.step(time={time}, value={})", v(value))
            }
            Disturbance::Sine {
                amplitude,
                omega,
                phase,
            } => format!(
                "Disturbance.sine(amplitude={}, omega={}, phase={})",
                v(amplitude),
                v(omega),
                v(phase)
            ),
            Disturbance::Samples(rows) => format!("<Disturbance.samples: {} rows>", rows.len()),
        }
    }
}

/// The paper's plant (eq. 8) with parametric uncertainty and a disturbance.
#[pyclass(name = "PaperPlant", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyPaperPlant {
    pub inner: PaperPlant,
}

/// The methods every plant class shares (the core's `Plant` trait), plus the class's own.
macro_rules! plant_class {
    ($ty:ident { $($own:tt)* }) => {
        #[pymethods]
        impl $ty {
            /// Pose q0 (m, m, rad) and velocity v0 (m/s, m/s, rad/s); the clock back to 0.
            #[pyo3(signature = (q0=None, v0=None),
                text_signature = "($self, q0=(0.0, 0.0, 0.0), v0=(0.0, 0.0, 0.0))")]
            fn reset(
                &mut self,
                q0: Option<$crate::args::Vec3<$crate::args::n::q0>>,
                v0: Option<$crate::args::Vec3<$crate::args::n::v0>>,
            ) -> PyResult<()> {
                let zero = [0.0; 3];
                let q0 = $crate::errors::core(adrc_core::error::signal3(
                    "q0",
                    &q0.map_or(zero, |q| q.0),
                ))?;
                let v0 = $crate::errors::core(adrc_core::error::signal3(
                    "v0",
                    &v0.map_or(zero, |v| v.0),
                ))?;
                adrc_core::Plant::reset(&mut self.inner, &q0, &v0);
                Ok(())
            }

            /// One control period with the generalized force `tau` (N, N, N m, world) held;
            /// returns the force the actuators delivered (differs from tau under saturation).
            fn advance<'py>(
                &mut self,
                py: Python<'py>,
                tau: $crate::args::Vec3<$crate::args::n::tau>,
            ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
                let tau = $crate::errors::core(adrc_core::error::force3("tau", &tau.0))?;
                Ok($crate::convert::array(py, adrc_core::Plant::advance(&mut self.inner, &tau).as_slice()))
            }

            /// What the sensors report now (m, m, rad).
            fn measure<'py>(&mut self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
                $crate::convert::array(py, self.inner.measure().as_slice())
            }

            /// True lumped disturbance Gamma (N, N, N m) now, under `tau`.
            fn lumped_disturbance<'py>(
                &self,
                py: Python<'py>,
                tau: $crate::args::Vec3<$crate::args::n::tau>,
            ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
                let tau = $crate::errors::core(adrc_core::error::force3("tau", &tau.0))?;
                Ok($crate::convert::array(py, self.inner.lumped_disturbance(&tau).as_slice()))
            }

            /// Pose (m, m, rad).
            #[getter]
            fn pose<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
                $crate::convert::array(py, self.inner.pose().as_slice())
            }
            /// Velocity (m/s, m/s, rad/s).
            #[getter]
            fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
                $crate::convert::array(py, self.inner.velocity().as_slice())
            }
            /// Time since the last reset (s).
            #[getter]
            fn time(&self) -> f64 {
                self.inner.time()
            }
            /// Control period (s).
            #[getter]
            fn dt(&self) -> f64 {
                self.inner.dt()
            }
            /// The nominal robot.
            #[getter]
            fn robot(&self) -> $crate::types::PyRobot {
                $crate::types::PyRobot {
                    inner: *self.inner.robot(),
                }
            }

            $($own)*
        }
    };
}
pub(crate) use plant_class;

plant_class!(PyPaperPlant {
    #[new]
    #[pyo3(signature = (robot=None, *, dt=Real::of(adrc_core::ControllerOptions::DEFAULT_DT),
        mass_error=None, friction_error=None, disturbance=None,
        integrator=Text::of(PaperPlantConfig::DEFAULT_INTEGRATOR.name().to_owned()),
        substeps=Count::of(PaperPlantConfig::DEFAULT_SUBSTEPS as u64)),
        text_signature = "(robot=None, *, dt=0.001, mass_error=None, friction_error=None, \
        disturbance=None, integrator='rk4', substeps=10)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        robot: Option<Obj<PyRobot, n::robot>>,
        dt: Real<n::dt>,
        mass_error: Option<Vec3<n::mass_error>>,
        friction_error: Option<Vec3<n::friction_error>>,
        disturbance: Option<Obj<PyDisturbance, n::disturbance>>,
        integrator: Text<n::integrator>,
        substeps: Count<n::substeps>,
    ) -> PyResult<Self> {
        let robot = robot.map_or_else(Robot::paper, |r| r.0);
        let config = PaperPlantConfig {
            uncertainty: core(Uncertainty::new(
                &robot,
                mass_error.map_or([0.0; 3], |m| m.0),
                friction_error.map_or([0.0; 3], |f| f.0),
            ))?,
            disturbance: disturbance.map(|d| d.0).unwrap_or_default(),
            integrator: core(integrator.0.parse::<Integrator>())?,
            substeps: usize::try_from(substeps.0).unwrap_or(usize::MAX),
        };
        let inner = core(PaperPlant::new(&robot, config, dt.0))?;
        Ok(Self { inner })
    }

    /// The integrator: 'rk4' or 'semi_implicit_euler'.
    #[getter]
    fn integrator(&self) -> &'static str {
        self.inner.config().integrator.name()
    }
    /// Sub-steps per control period.
    #[getter]
    fn substeps(&self) -> usize {
        self.inner.config().substeps
    }

    fn __repr__(&self) -> String {
        let c = self.inner.config();
        format!(
            "PaperPlant(dt={}, disturbance='{}', integrator='{}', substeps={})",
            self.inner.dt(),
            c.disturbance.name(),
            c.integrator.name(),
            c.substeps
        )
    }
});

/// One of the core's plants, copied out of a `PaperPlant` or a `WheeledPlant`.
pub struct PlantArg(pub AnyPlant);

impl<'a, 'py> FromPyObject<'a, 'py> for PlantArg {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if let Ok(p) = obj.cast::<PyPaperPlant>() {
            let p = p.try_borrow().map_err(|_| in_use("plant"))?;
            return Ok(Self(AnyPlant::Paper(p.inner.clone())));
        }
        if let Ok(p) = obj.cast::<PyWheeledPlant>() {
            let p = p.try_borrow().map_err(|_| in_use("plant"))?;
            return Ok(Self(AnyPlant::Wheeled(p.inner.clone())));
        }
        Err(type_error(
            "plant",
            "a PaperPlant or a WheeledPlant",
            type_name(&obj),
        ))
    }
}

/// Closed-loop simulation (GIL released). Returns a dict of arrays; see `mecanum_adrc.simulate`.
#[pyfunction]
#[pyo3(signature = (controller, plant, pos, vel, acc, q0=None, anti_windup=Flag::of(true)),
    text_signature = "(controller, plant, pos, vel, acc, q0=None, anti_windup=True)")]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    controller: ControllerArg,
    plant: PlantArg,
    pos: Rows3<n::pos>,
    vel: Rows3<n::vel>,
    acc: Rows3<n::acc>,
    q0: Option<Vec3<n::q0>>,
    anti_windup: Flag<n::anti_windup>,
) -> PyResult<Bound<'py, PyDict>> {
    run(
        py,
        &controller.0,
        plant.0,
        [pos.0, vel.0, acc.0],
        q0.map(|q| q.0),
        anti_windup.0,
    )
}

/// Runs the core simulation without the GIL and packs the result.
fn run<'py>(
    py: Python<'py>,
    ctrl: &AnyController,
    mut plant: AnyPlant,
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
