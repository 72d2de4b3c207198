//! `Robot`, `Gains` and `Kinematics`: validated parameter objects and the kinematic maps.

use adrc_core::{Gains, Kinematics, Robot};
use nalgebra::{Vector3, Vector4};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert::{array, class_arg, per_axis, scalar, scalar_or, vec3_or, vec_n};
use crate::errors::core;
use crate::pickle::reduce_kw;

/// Physical parameters of a four-wheel Mecanum robot (defaults: the paper's robot).
#[pyclass(name = "Robot", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PyRobot {
    pub inner: Robot,
}

#[pymethods]
impl PyRobot {
    #[new]
    #[pyo3(signature = (*, mass=None, wheel_radius=None, d1=None, d2=None, platform_inertia=None,
        wheel_inertia=None, friction=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        mass: Option<&Bound<'_, PyAny>>,
        wheel_radius: Option<&Bound<'_, PyAny>>,
        d1: Option<&Bound<'_, PyAny>>,
        d2: Option<&Bound<'_, PyAny>>,
        platform_inertia: Option<&Bound<'_, PyAny>>,
        wheel_inertia: Option<&Bound<'_, PyAny>>,
        friction: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let friction = vec3_or(friction, "friction", Robot::DEFAULT_FRICTION)?;
        let inner = core(Robot::new(
            scalar_or(mass, "mass", Robot::PAPER_MASS)?,
            scalar_or(wheel_radius, "wheel_radius", Robot::PAPER_WHEEL_RADIUS)?,
            scalar_or(d1, "d1", Robot::PAPER_D1)?,
            scalar_or(d2, "d2", Robot::PAPER_D2)?,
            scalar_or(
                platform_inertia,
                "platform_inertia",
                Robot::DEFAULT_PLATFORM_INERTIA,
            )?,
            scalar_or(wheel_inertia, "wheel_inertia", Robot::DEFAULT_WHEEL_INERTIA)?,
            friction.into(),
        ))?;
        Ok(Self { inner })
    }

    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass()
    }
    #[getter]
    fn wheel_radius(&self) -> f64 {
        self.inner.wheel_radius()
    }
    #[getter]
    fn d1(&self) -> f64 {
        self.inner.d1()
    }
    #[getter]
    fn d2(&self) -> f64 {
        self.inner.d2()
    }
    #[getter]
    fn d(&self) -> f64 {
        self.inner.d()
    }
    #[getter]
    fn platform_inertia(&self) -> f64 {
        self.inner.platform_inertia()
    }
    #[getter]
    fn wheel_inertia(&self) -> f64 {
        self.inner.wheel_inertia()
    }
    #[getter]
    fn friction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.friction().as_slice())
    }
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.inertia().as_slice())
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let r = &self.inner;
        let f = r.friction();
        format!(
            "Robot(mass={}, wheel_radius={}, d1={}, d2={}, platform_inertia={}, wheel_inertia={}, friction=({}, {}, {}))",
            r.mass(), r.wheel_radius(), r.d1(), r.d2(), r.platform_inertia(), r.wheel_inertia(), f[0], f[1], f[2]
        )
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        let py = slf.py();
        let r = slf.get().inner;
        let kw = pyo3::types::PyDict::new(py);
        kw.set_item("mass", r.mass())?;
        kw.set_item("wheel_radius", r.wheel_radius())?;
        kw.set_item("d1", r.d1())?;
        kw.set_item("d2", r.d2())?;
        kw.set_item("platform_inertia", r.platform_inertia())?;
        kw.set_item("wheel_inertia", r.wheel_inertia())?;
        kw.set_item("friction", r.friction().as_slice().to_vec())?;
        reduce_kw(slf, kw)
    }
}

/// Observer, filter and controller gains, per axis (defaults: the paper's, wn = 5 rad/s, zeta = 1).
#[pyclass(name = "Gains", module = "mecanum_adrc._core", frozen)]
#[derive(Clone)]
pub struct PyGains {
    pub inner: Gains,
}

fn gain_or(
    obj: Option<&Bound<'_, PyAny>>,
    name: &'static str,
    default: Vector3<f64>,
) -> PyResult<[f64; 3]> {
    match obj {
        Some(o) if !o.is_none() => per_axis(o, name),
        _ => Ok(default.into()),
    }
}

#[pymethods]
impl PyGains {
    #[new]
    #[pyo3(signature = (*, c1=None, c2=None, c3=None, cutoff=None, k1=None, k2=None))]
    fn new(
        c1: Option<&Bound<'_, PyAny>>,
        c2: Option<&Bound<'_, PyAny>>,
        c3: Option<&Bound<'_, PyAny>>,
        cutoff: Option<&Bound<'_, PyAny>>,
        k1: Option<&Bound<'_, PyAny>>,
        k2: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = Gains::paper();
        let inner = core(Gains::new(
            gain_or(c1, "c1", d.observer.c1)?,
            gain_or(c2, "c2", d.observer.c2)?,
            gain_or(c3, "c3", d.observer.c3)?,
            gain_or(cutoff, "cutoff", d.cutoff)?,
            gain_or(k1, "k1", d.k1)?,
            gain_or(k2, "k2", d.k2)?,
        ))?;
        Ok(Self { inner })
    }

    /// K1 = wn², K2 = 2 zeta wn; observer gains and cut-offs as given or the paper's.
    #[staticmethod]
    #[pyo3(signature = (wn=None, zeta=None, *, c1=None, c2=None, c3=None, cutoff=None))]
    fn from_bandwidth(
        wn: Option<&Bound<'_, PyAny>>,
        zeta: Option<&Bound<'_, PyAny>>,
        c1: Option<&Bound<'_, PyAny>>,
        c2: Option<&Bound<'_, PyAny>>,
        c3: Option<&Bound<'_, PyAny>>,
        cutoff: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let wn = gain_or(wn, "wn", Vector3::repeat(Gains::DEFAULT_WN))?;
        let zeta = gain_or(zeta, "zeta", Vector3::repeat(Gains::DEFAULT_ZETA))?;
        let k = core(Gains::from_bandwidth(wn, zeta))?;
        let d = Gains::paper();
        let inner = core(Gains::new(
            gain_or(c1, "c1", d.observer.c1)?,
            gain_or(c2, "c2", d.observer.c2)?,
            gain_or(c3, "c3", d.observer.c3)?,
            gain_or(cutoff, "cutoff", d.cutoff)?,
            k.k1.into(),
            k.k2.into(),
        ))?;
        Ok(Self { inner })
    }

    #[getter]
    fn c1<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.observer.c1.as_slice())
    }
    #[getter]
    fn c2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.observer.c2.as_slice())
    }
    #[getter]
    fn c3<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.observer.c3.as_slice())
    }
    #[getter]
    fn cutoff<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.cutoff.as_slice())
    }
    #[getter]
    fn k1<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.k1.as_slice())
    }
    #[getter]
    fn k2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.k2.as_slice())
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let g = &self.inner;
        let f = |v: &Vector3<f64>| format!("({}, {}, {})", v[0], v[1], v[2]);
        format!(
            "Gains(c1={}, c2={}, c3={}, cutoff={}, k1={}, k2={})",
            f(&g.observer.c1),
            f(&g.observer.c2),
            f(&g.observer.c3),
            f(&g.cutoff),
            f(&g.k1),
            f(&g.k2)
        )
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
        let py = slf.py();
        let g = slf.get().inner;
        let kw = pyo3::types::PyDict::new(py);
        let v = |x: Vector3<f64>| x.as_slice().to_vec();
        kw.set_item("c1", v(g.observer.c1))?;
        kw.set_item("c2", v(g.observer.c2))?;
        kw.set_item("c3", v(g.observer.c3))?;
        kw.set_item("cutoff", v(g.cutoff))?;
        kw.set_item("k1", v(g.k1))?;
        kw.set_item("k2", v(g.k2))?;
        reduce_kw(slf, kw)
    }
}

/// Kinematics and force allocation of a robot (wheel order: front_left, front_right, rear_left,
/// rear_right).
#[pyclass(name = "Kinematics", module = "mecanum_adrc._core", frozen)]
pub struct PyKinematics {
    inner: Kinematics,
}

fn mat<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &nalgebra::SMatrix<f64, R, C>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect();
    Ok(PyArray2::from_vec2(py, &rows)?)
}

#[pymethods]
impl PyKinematics {
    #[new]
    #[pyo3(signature = (robot=None))]
    fn new(robot: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let r =
            class_arg::<PyRobot>(robot, "robot", "a Robot")?.map_or_else(Robot::paper, |r| r.inner);
        Ok(Self {
            inner: Kinematics::new(&r),
        })
    }

    #[classattr]
    fn wheel_names() -> Vec<&'static str> {
        adrc_core::WHEEL_NAMES.to_vec()
    }

    /// J of eq. 1, 4 x 3, without the factor 1/r.
    #[getter]
    fn jacobian<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        mat(py, &self.inner.jacobian())
    }

    /// J*, 3 x 4, the pseudo-inverse of (1/r) J.
    #[getter]
    fn pseudo_inverse<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        mat(py, &self.inner.pseudo_inverse())
    }

    fn wheel_rates<'py>(
        &self,
        py: Python<'py>,
        body_twist: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = Vector3::from(vec_n::<3>(body_twist, "body_twist")?);
        Ok(array(py, self.inner.wheel_rates(&v).as_slice()))
    }

    fn body_twist<'py>(
        &self,
        py: Python<'py>,
        wheel_rates: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let w = Vector4::from(vec_n::<4>(wheel_rates, "wheel_rates")?);
        Ok(array(py, self.inner.body_twist(&w).as_slice()))
    }

    #[pyo3(signature = (tau, theta=None))]
    fn wheel_torques<'py>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        theta: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = Vector3::from(vec_n::<3>(tau, "tau")?);
        let theta = scalar_or(theta, "theta", 0.0)?;
        Ok(array(
            py,
            self.inner.wheel_torques_world(&t, theta).as_slice(),
        ))
    }

    #[pyo3(signature = (wheel_torques, theta=None))]
    fn generalized_force<'py>(
        &self,
        py: Python<'py>,
        wheel_torques: &Bound<'py, PyAny>,
        theta: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let w = Vector4::from(vec_n::<4>(wheel_torques, "wheel_torques")?);
        let theta = scalar_or(theta, "theta", 0.0)?;
        let f = adrc_core::body_to_world(&self.inner.body_force(&w), theta);
        Ok(array(py, f.as_slice()))
    }

    #[staticmethod]
    fn world_to_body<'py>(
        py: Python<'py>,
        v: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = Vector3::from(vec_n::<3>(v, "v")?);
        let theta = scalar(theta, "theta")?;
        Ok(array(py, adrc_core::world_to_body(&v, theta).as_slice()))
    }

    #[staticmethod]
    fn body_to_world<'py>(
        py: Python<'py>,
        v: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = Vector3::from(vec_n::<3>(v, "v")?);
        let theta = scalar(theta, "theta")?;
        Ok(array(py, adrc_core::body_to_world(&v, theta).as_slice()))
    }

    #[staticmethod]
    fn rotation<'py>(
        py: Python<'py>,
        theta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let theta = scalar(theta, "theta")?;
        mat(py, &adrc_core::rotation(theta))
    }
}
