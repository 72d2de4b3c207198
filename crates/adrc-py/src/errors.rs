//! Maps the core's [`AdrcError`] to the package's Python exceptions, variant by variant.

use adrc_core::AdrcError;
use pyo3::prelude::*;

pyo3::import_exception!(mecanum_adrc.exceptions, InvalidParameterError);
pyo3::import_exception!(mecanum_adrc.exceptions, ShapeError);
pyo3::import_exception!(mecanum_adrc.exceptions, InvalidTypeError);
pyo3::import_exception!(mecanum_adrc.exceptions, BusyError);

/// Newtype so that `?` turns a core error into the right Python exception.
pub struct PyAdrcError(pub AdrcError);

impl From<AdrcError> for PyAdrcError {
    fn from(e: AdrcError) -> Self {
        Self(e)
    }
}

impl From<PyAdrcError> for PyErr {
    fn from(e: PyAdrcError) -> Self {
        let msg = e.0.to_string();
        match e.0 {
            AdrcError::Shape { .. } => ShapeError::new_err(msg),
            AdrcError::OutOfMemory { .. } => pyo3::exceptions::PyMemoryError::new_err(msg),
            AdrcError::NonFinite { .. }
            | AdrcError::NonPositive { .. }
            | AdrcError::Negative { .. }
            | AdrcError::OutOfRange { .. }
            | AdrcError::UnknownOption { .. }
            | AdrcError::Unstable { .. } => InvalidParameterError::new_err(msg),
        }
    }
}

/// Converts a core result.
pub fn core<T>(r: adrc_core::Result<T>) -> PyResult<T> {
    r.map_err(|e| PyAdrcError(e).into())
}

/// A `ShapeError` naming the argument.
pub fn shape(name: &str, expected: &str, got: impl std::fmt::Display) -> PyErr {
    ShapeError::new_err(format!("{name} must have {expected}, got {got}"))
}

/// An `InvalidTypeError` naming the argument.
pub fn type_error(name: &str, expected: &str, got: impl std::fmt::Display) -> PyErr {
    InvalidTypeError::new_err(format!("{name} must be {expected}, got {got}"))
}

/// A `BusyError` (a `RuntimeError`): the object is in use by another call (a `step_batch` in
/// another thread, or a callback of this very call).
pub fn in_use(name: &str) -> PyErr {
    BusyError::new_err(format!(
        "{name} is in use by another call (a step_batch or simulate in another thread, or a \
         callback of this call); wait for it to return"
    ))
}
