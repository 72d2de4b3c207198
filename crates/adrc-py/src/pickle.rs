//! Pickling of the frozen parameter classes: one reduction for all of them.

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A `functools.partial(type(self), **kwargs)` reduction, for pickling frozen classes.
pub fn reduce_kw<'py, T: pyo3::PyClass>(
    slf: &Bound<'py, T>,
    kw: Bound<'py, PyDict>,
) -> PyResult<(Bound<'py, PyAny>, (), Bound<'py, PyAny>)> {
    let py = slf.py();
    let partial = py
        .import("functools")?
        .getattr("partial")?
        .call((slf.as_any().get_type(),), Some(&kw))?;
    Ok((partial, (), py.None().into_bound(py)))
}
