//! `Robot`, `Gains` and `Kinematics`: validated parameter objects and the kinematic maps.

use adrc_core::{Gains, Kinematics, Robot};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use adrc_core::error::{force3, force4, signal3, signal4, MAX_SIGNAL};

use crate::args::{n, Obj, PerAxis, Real, Vec3, Vec4};
use crate::convert::array;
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
        mass: Option<Real<n::mass>>,
        wheel_radius: Option<Real<n::wheel_radius>>,
        d1: Option<Real<n::d1>>,
        d2: Option<Real<n::d2>>,
        platform_inertia: Option<Real<n::platform_inertia>>,
        wheel_inertia: Option<Real<n::wheel_inertia>>,
        friction: Option<Vec3<n::friction>>,
    ) -> PyResult<Self> {
        let or = |x: Option<f64>, d: f64| x.unwrap_or(d);
        let inner = core(Robot::new(
            or(mass.map(|x| x.0), Robot::PAPER_MASS),
            or(wheel_radius.map(|x| x.0), Robot::PAPER_WHEEL_RADIUS),
            or(d1.map(|x| x.0), Robot::PAPER_D1),
            or(d2.map(|x| x.0), Robot::PAPER_D2),
            or(
                platform_inertia.map(|x| x.0),
                Robot::DEFAULT_PLATFORM_INERTIA,
            ),
            or(wheel_inertia.map(|x| x.0), Robot::DEFAULT_WHEEL_INERTIA),
            friction.map_or(Robot::DEFAULT_FRICTION, |f| f.0),
        ))?;
        Ok(Self { inner })
    }

    /// Mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass()
    }
    /// Wheel radius r (m).
    #[getter]
    fn wheel_radius(&self) -> f64 {
        self.inner.wheel_radius()
    }
    /// d1: distance from the centre to the wheel axes along x (m).
    #[getter]
    fn d1(&self) -> f64 {
        self.inner.d1()
    }
    /// d2: distance from the centre to the wheel axes along y (m).
    #[getter]
    fn d2(&self) -> f64 {
        self.inner.d2()
    }
    /// Lever arm d = d1 + d2 (m).
    #[getter]
    fn d(&self) -> f64 {
        self.inner.d()
    }
    /// Yaw inertia Ip of the platform (kg m^2).
    #[getter]
    fn platform_inertia(&self) -> f64 {
        self.inner.platform_inertia()
    }
    /// Wheel spin inertia Iw (kg m^2).
    #[getter]
    fn wheel_inertia(&self) -> f64 {
        self.inner.wheel_inertia()
    }
    /// (mu_x, mu_y, mu_theta) in N s/m, N s/m, N m s/rad.
    #[getter]
    fn friction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.friction().as_slice())
    }
    /// Diagonal of M (eq. 7): m + 4 Iw/r^2 twice, Ip + 4 d^2 Iw/r^2 (kg, kg, kg m^2).
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.inertia().as_slice())
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        robot_repr(&self.inner)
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

/// A per-axis gain, or the default's.
fn gain_or<N>(given: Option<PerAxis<N>>, default: Vector3<f64>) -> [f64; 3] {
    given.map_or(default.into(), |g| g.0)
}

#[pymethods]
impl PyGains {
    #[new]
    #[pyo3(signature = (*, c1=None, c2=None, c3=None, cutoff=None, k1=None, k2=None))]
    fn new(
        c1: Option<PerAxis<n::c1>>,
        c2: Option<PerAxis<n::c2>>,
        c3: Option<PerAxis<n::c3>>,
        cutoff: Option<PerAxis<n::cutoff>>,
        k1: Option<PerAxis<n::k1>>,
        k2: Option<PerAxis<n::k2>>,
    ) -> PyResult<Self> {
        let d = Gains::default();
        let inner = core(Gains::new(
            gain_or(c1, d.observer.c1),
            gain_or(c2, d.observer.c2),
            gain_or(c3, d.observer.c3),
            gain_or(cutoff, d.cutoff),
            gain_or(k1, d.k1),
            gain_or(k2, d.k2),
        ))?;
        Ok(Self { inner })
    }

    /// The paper's gains: C1 = 250, C2 = 15, C3 = 2.5, cut-offs (17.5, 25, 20) rad/s, and
    /// K1 = 25, K2 = 10 (wn = 5 rad/s, zeta = 1; not in the paper).
    #[staticmethod]
    fn paper() -> Self {
        Self {
            inner: Gains::paper(),
        }
    }

    /// K1 = wn², K2 = 2 zeta wn; observer gains and cut-offs as given or the paper's.
    #[staticmethod]
    #[pyo3(signature = (wn=None, zeta=None, *, c1=None, c2=None, c3=None, cutoff=None))]
    fn from_bandwidth(
        wn: Option<PerAxis<n::wn>>,
        zeta: Option<PerAxis<n::zeta>>,
        c1: Option<PerAxis<n::c1>>,
        c2: Option<PerAxis<n::c2>>,
        c3: Option<PerAxis<n::c3>>,
        cutoff: Option<PerAxis<n::cutoff>>,
    ) -> PyResult<Self> {
        let wn = gain_or(wn, Vector3::repeat(Gains::DEFAULT_WN));
        let zeta = gain_or(zeta, Vector3::repeat(Gains::DEFAULT_ZETA));
        let k = core(Gains::from_bandwidth(wn, zeta))?;
        let d = Gains::paper();
        let inner = core(Gains::new(
            gain_or(c1, d.observer.c1),
            gain_or(c2, d.observer.c2),
            gain_or(c3, d.observer.c3),
            gain_or(cutoff, d.cutoff),
            k.k1.into(),
            k.k2.into(),
        ))?;
        Ok(Self { inner })
    }

    /// The closed-form tuning's gains (docs/tuning.md): `wn` from the period `dt` (s), the
    /// robot, the measurement noise std (m, m, rad), the uncompensated latency (s) and the
    /// wheel-torque limit (N m); `wo = ratio wn`, C1 = 2 wo, C2 = wo^2, cut-off wo, C3 from the
    /// noise and the force limit, K1 = wn^2, K2 = 2 zeta wn.
    #[staticmethod]
    #[pyo3(signature = (robot=None, dt=Real::of(adrc_core::ControllerOptions::DEFAULT_DT), *,
        noise=PerAxis::of([0.0; 3]), latency=Real::of(0.0),
        torque_limit=Real::of(adrc_core::TuneSpec::DEFAULT_TORQUE_LIMIT),
        ratio=Real::of(adrc_core::TuneSpec::DEFAULT_RATIO), zeta=Real::of(adrc_core::TuneSpec::DEFAULT_ZETA),
        noise_fraction=Real::of(adrc_core::TuneSpec::DEFAULT_NOISE_FRACTION)),
        text_signature = "(robot=None, dt=0.001, *, noise=0.0, latency=0.0, \
        torque_limit=1.5, ratio=5.0, zeta=1.0, noise_fraction=0.05)")]
    #[allow(clippy::too_many_arguments)]
    fn tune(
        robot: Option<Obj<PyRobot, n::robot>>,
        dt: Real<n::dt>,
        noise: PerAxis<n::noise>,
        latency: Real<n::latency>,
        torque_limit: Real<n::torque_limit>,
        ratio: Real<n::ratio>,
        zeta: Real<n::zeta>,
        noise_fraction: Real<n::noise_fraction>,
    ) -> PyResult<Self> {
        let a = crate::tuning::args(
            robot,
            dt,
            noise,
            latency,
            torque_limit,
            ratio,
            zeta,
            noise_fraction,
        );
        Ok(Self {
            inner: core(adrc_core::Gains::tune(&a.robot, a.dt, &a.spec))?,
        })
    }

    /// C1 (1/s).
    #[getter]
    fn c1<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.observer.c1.as_slice())
    }
    /// C2 (1/s^2).
    #[getter]
    fn c2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.observer.c2.as_slice())
    }
    /// C3 (m/s^2 on x, y; rad/s^2 on theta): the largest |M^-1 Gamma| the observer tracks.
    #[getter]
    fn c3<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.observer.c3.as_slice())
    }
    /// Butterworth cut-offs (rad/s).
    #[getter]
    fn cutoff<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.cutoff.as_slice())
    }
    /// K1 (1/s^2).
    #[getter]
    fn k1<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.k1.as_slice())
    }
    /// K2 (1/s).
    #[getter]
    fn k2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.k2.as_slice())
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        gains_repr(&self.inner)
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
    fn new(robot: Option<Obj<PyRobot, n::robot>>) -> Self {
        let r = robot.map_or_else(Robot::paper, |r| r.0);
        Self {
            inner: Kinematics::new(&r),
        }
    }

    /// `Kinematics(wheel_radius=r, d=d1 + d2)`: the two lengths (m) the maps depend on.
    fn __repr__(&self) -> String {
        // r and d read back from J* (first entry r/4) and J (first row's last entry -d).
        let r = 4.0 * self.inner.pseudo_inverse()[(0, 0)];
        let d = -self.inner.jacobian()[(0, 2)];
        format!("Kinematics(wheel_radius={r}, d={d})")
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

    /// Wheel rates (rad/s, FL, FR, RL, RR) of a body twist (m/s, m/s, rad/s): (1/r) J v.
    fn wheel_rates<'py>(
        &self,
        py: Python<'py>,
        body_twist: Vec3<n::body_twist>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = core(signal3("body_twist", &body_twist.0))?;
        Ok(array(py, self.inner.wheel_rates(&v).as_slice()))
    }

    /// Body twist (m/s, m/s, rad/s) of four wheel rates (rad/s): J* w (least squares).
    fn body_twist<'py>(
        &self,
        py: Python<'py>,
        wheel_rates: Vec4<n::wheel_rates>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let w = core(signal4("wheel_rates", &wheel_rates.0))?;
        Ok(array(py, self.inner.body_twist(&w).as_slice()))
    }

    /// Minimum-norm wheel torques (N m) for the world-frame force `tau` (N, N, N m) at heading
    /// `theta` (rad).
    #[pyo3(signature = (tau, theta=None), text_signature = "($self, tau, theta=0.0)")]
    fn wheel_torques<'py>(
        &self,
        py: Python<'py>,
        tau: Vec3<n::tau>,
        theta: Option<Real<n::theta>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = core(force3("tau", &tau.0))?;
        let theta = core(heading(theta))?;
        Ok(array(
            py,
            self.inner.wheel_torques_world(&t, theta).as_slice(),
        ))
    }

    /// The world-frame generalized force (N, N, N m) of four wheel torques (N m) at `theta`.
    #[pyo3(signature = (wheel_torques, theta=None), text_signature = "($self, wheel_torques, theta=0.0)")]
    fn generalized_force<'py>(
        &self,
        py: Python<'py>,
        wheel_torques: Vec4<n::wheel_torques>,
        theta: Option<Real<n::theta>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let w = core(force4("wheel_torques", &wheel_torques.0))?;
        let theta = core(heading(theta))?;
        let f = adrc_core::body_to_world(&self.inner.body_force(&w), theta);
        Ok(array(py, f.as_slice()))
    }

    /// Body components of world-frame `v` at heading `theta` (rad): R(theta)^T v.
    #[staticmethod]
    fn world_to_body<'py>(
        py: Python<'py>,
        v: Vec3<n::v>,
        theta: Real<n::theta>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = core(signal3("v", &v.0))?;
        let theta = core(heading(Some(theta)))?;
        Ok(array(py, adrc_core::world_to_body(&v, theta).as_slice()))
    }

    /// World components of body-frame `v` at heading `theta` (rad): R(theta) v.
    #[staticmethod]
    fn body_to_world<'py>(
        py: Python<'py>,
        v: Vec3<n::v>,
        theta: Real<n::theta>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = core(signal3("v", &v.0))?;
        let theta = core(heading(Some(theta)))?;
        Ok(array(py, adrc_core::body_to_world(&v, theta).as_slice()))
    }

    /// The 3 x 3 world-from-body rotation R(theta) (rad).
    #[staticmethod]
    fn rotation<'py>(
        py: Python<'py>,
        theta: Real<n::theta>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let theta = core(heading(Some(theta)))?;
        mat(py, &adrc_core::rotation(theta))
    }
}

/// A heading (rad) within `MAX_SIGNAL`; 0 when left out.
fn heading(theta: Option<Real<n::theta>>) -> adrc_core::Result<f64> {
    let t = theta.map_or(0.0, |t| t.0);
    adrc_core::error::within("theta", t, -MAX_SIGNAL, MAX_SIGNAL, "rad")
}

/// `Robot(...)` as Python would construct it (also used inside `Controller`'s repr).
pub(crate) fn robot_repr(r: &Robot) -> String {
    let f = r.friction();
    format!(
        "Robot(mass={}, wheel_radius={}, d1={}, d2={}, platform_inertia={}, wheel_inertia={}, friction=({}, {}, {}))",
        r.mass(), r.wheel_radius(), r.d1(), r.d2(), r.platform_inertia(), r.wheel_inertia(), f[0], f[1], f[2]
    )
}

/// `Gains(...)` as Python would construct it (also used inside `Controller`'s repr).
pub(crate) fn gains_repr(g: &Gains) -> String {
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
