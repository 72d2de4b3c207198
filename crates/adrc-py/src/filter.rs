//! `Butterworth`: the disturbance filter of eq. 15 on its own, for analysis and tests.

use adrc_core::Butterworth3;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::args::{n, PerAxis, Real, Vec3};
use crate::convert::array;
use crate::errors::core;

/// Three second-order Butterworth low-pass filters (pre-warped Tustin), one per axis.
#[pyclass(name = "Butterworth", module = "mecanum_adrc._core")]
#[derive(Clone)]
pub struct PyButterworth {
    inner: Butterworth3,
}

#[pymethods]
impl PyButterworth {
    #[new]
    fn new(cutoff: PerAxis<n::cutoff>, dt: Real<n::dt>) -> PyResult<Self> {
        Ok(Self {
            inner: core(Butterworth3::new(cutoff.0, dt.0))?,
        })
    }

    /// One sample: output for input `u` (3 values), state advanced.
    fn step<'py>(&mut self, py: Python<'py>, u: Vec3<n::u>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let u = core(adrc_core::error::force3("u", &u.0))?;
        Ok(array(py, self.inner.step(&u).as_slice()))
    }

    /// `Butterworth(cutoff=(wx, wy, wt), dt=...)`: cut-offs (rad/s) and period (s).
    fn __repr__(&self) -> String {
        let c = self.inner.cutoff();
        format!(
            "Butterworth(cutoff=({}, {}, {}), dt={})",
            c[0],
            c[1],
            c[2],
            self.inner.dt()
        )
    }

    /// State back to rest.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// Coefficients, shape (3, 5): one row (b0, b1, b2, a1, a2) per axis, a0 = 1.
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = (0..3)
            .map(|i| {
                let c = self.inner.coefficients(i);
                vec![c.b0, c.b1, c.b2, c.a1, c.a2]
            })
            .collect();
        Ok(PyArray2::from_vec2(py, &rows)?)
    }
}
