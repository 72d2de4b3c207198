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

/// `fields_repr` (`Name(field=value, ...)`) and `fields_reduce` (the reduction with the fields as
/// keywords) of a frozen class whose `inner` is a plain struct, from one list of its fields: the
/// constructor's keywords, in order. Its `__repr__` and `__reduce__` call them (pyo3 does not
/// expand macros inside `#[pymethods]`).
macro_rules! fields_repr_reduce {
    ($ty:ty, $name:literal; $($field:ident),+ $(,)?) => {
        impl $ty {
            fn fields_repr(&self) -> String {
                let m = &self.inner;
                let parts = [$(format!(concat!(stringify!($field), "={}"), m.$field)),+];
                format!(concat!($name, "({})"), parts.join(", "))
            }

            #[allow(clippy::type_complexity)]
            fn fields_reduce<'py>(
                slf: &pyo3::Bound<'py, Self>,
            ) -> pyo3::PyResult<(pyo3::Bound<'py, pyo3::PyAny>, (), pyo3::Bound<'py, pyo3::PyAny>)> {
                let m = slf.get().inner;
                let kw = pyo3::types::PyDict::new(slf.py());
                $(pyo3::types::PyDictMethods::set_item(&kw, stringify!($field), m.$field)?;)+
                $crate::pickle::reduce_kw(slf, kw)
            }
        }
    };
}
pub(crate) use fields_repr_reduce;
