//! Conversions between Python values and the core's fixed-size vectors and flat arrays.
//! Every conversion validates shape, type and finiteness and names the argument in its error.

use nalgebra::Vector3;
use numpy::{PyArray1, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyString};

use crate::errors::{core, shape, type_error};

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// A float from a Python number (bool and str rejected); may be NaN or infinite.
pub fn real(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<f64> {
    if obj.is_instance_of::<pyo3::types::PyBool>() || obj.is_instance_of::<PyString>() {
        return Err(type_error(name, "a real number", type_name(obj)));
    }
    obj.extract()
        .map_err(|_| type_error(name, "a real number", type_name(obj)))
}

/// A finite float from a Python number (bool and str rejected).
pub fn scalar(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<f64> {
    core(adrc_core::error::finite(name, real(obj, name)?))
}

/// A `str` argument.
pub fn str_arg(obj: &Bound<'_, PyAny>, name: &'static str, expected: &str) -> PyResult<String> {
    obj.cast::<PyString>()
        .map(|s| s.to_string())
        .map_err(|_| type_error(name, expected, type_name(obj)))
}

/// A `bool` argument (numbers are not accepted, to catch swapped arguments).
pub fn bool_arg(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<bool> {
    obj.cast::<pyo3::types::PyBool>()
        .map(|b| b.is_true())
        .map_err(|_| type_error(name, "True or False", type_name(obj)))
}

/// A whole-number argument (bool and float rejected).
#[allow(dead_code)] // used by the plant bindings
pub fn int_arg(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<i64> {
    if obj.is_instance_of::<pyo3::types::PyBool>() || !obj.is_instance_of::<PyInt>() {
        return Err(type_error(name, "an integer", type_name(obj)));
    }
    obj.extract::<i64>().map_err(|_| {
        crate::errors::InvalidParameterError::new_err(format!("{name} is out of range"))
    })
}

/// An instance of a class of this module, copied out (`None` or absent gives `None`).
pub fn class_arg<T>(
    obj: Option<&Bound<'_, PyAny>>,
    name: &'static str,
    expected: &str,
) -> PyResult<Option<T>>
where
    T: pyo3::PyClass + Clone,
{
    match obj {
        Some(o) if !o.is_none() => o
            .cast::<T>()
            .map(|b| Some(b.borrow().clone()))
            .map_err(|_| type_error(name, expected, type_name(o))),
        _ => Ok(None),
    }
}

/// A finite float; `None` gives `default`.
pub fn scalar_or(
    obj: Option<&Bound<'_, PyAny>>,
    name: &'static str,
    default: f64,
) -> PyResult<f64> {
    match obj {
        Some(o) if !o.is_none() => scalar(o, name),
        _ => Ok(default),
    }
}

/// `N` finite floats from a 1-D numpy array or a sequence of numbers.
pub fn vec_n<const N: usize>(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; N]> {
    let out = vec_n_any::<N>(obj, name)?;
    for x in out {
        core(adrc_core::error::finite(name, x))?;
    }
    Ok(out)
}

/// `N` floats (NaN and infinities allowed) from a 1-D numpy array or a sequence of numbers.
pub fn vec_n_any<const N: usize>(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; N]> {
    let mut out = [0.0; N];
    if let Ok(arr) = obj.cast::<PyArray1<f64>>() {
        // Fast path: a float64 vector, read element by element (any stride) without taking a
        // rust-numpy borrow, whose bookkeeping costs more than the whole control step.
        if arr.len() != N {
            return Err(shape(
                name,
                &format!("shape ({N},)"),
                format!("shape ({},)", arr.len()),
            ));
        }
        if arr.is_contiguous() {
            // SAFETY: the GIL is held, no Python code runs while the slice lives (three values
            // are copied out at once), and this crate keeps no mutable borrow of any array
            // across calls, so nothing can write the data meanwhile.
            let data = unsafe { arr.as_slice() }.map_err(|e| shape(name, "contiguous data", e))?;
            out.copy_from_slice(data);
        } else {
            for (i, o) in out.iter_mut().enumerate() {
                *o = arr.get_owned([i]).unwrap_or(f64::NAN);
            }
        }
    } else {
        if let Ok(arr) = obj.cast::<PyUntypedArray>() {
            if arr.ndim() != 1 || arr.len() != N {
                return Err(shape(
                    name,
                    &format!("shape ({N},)"),
                    format!("shape {:?}", arr.shape()),
                ));
            }
        }
        if obj.is_instance_of::<PyString>()
            || obj.is_instance_of::<PyFloat>()
            || obj.is_instance_of::<PyInt>()
        {
            return Err(type_error(
                name,
                &format!("a sequence of {N} numbers"),
                type_name(obj),
            ));
        }
        let len = obj
            .len()
            .map_err(|_| type_error(name, &format!("a sequence of {N} numbers"), type_name(obj)))?;
        if len != N {
            return Err(shape(name, &format!("length {N}"), format!("length {len}")));
        }
        for (i, o) in out.iter_mut().enumerate() {
            *o = real(&obj.get_item(i)?, name)?;
        }
    }
    Ok(out)
}

/// A 3-vector; `None` gives `default`.
pub fn vec3_or(
    obj: Option<&Bound<'_, PyAny>>,
    name: &'static str,
    default: [f64; 3],
) -> PyResult<Vector3<f64>> {
    match obj {
        None => Ok(Vector3::from(default)),
        Some(o) if o.is_none() => Ok(Vector3::from(default)),
        Some(o) => Ok(Vector3::from(vec_n::<3>(o, name)?)),
    }
}

/// A 3-vector from a number (repeated on every axis) or a sequence of 3.
pub fn per_axis(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; 3]> {
    if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
        let x = scalar(obj, name)?;
        Ok([x; 3])
    } else {
        vec_n::<3>(obj, name)
    }
}

/// [`per_axis`] allowing infinities and NaN (for limits that may be "off"; the core checks).
pub fn per_axis_any(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; 3]> {
    if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
        let x = real(obj, name)?;
        Ok([x; 3])
    } else {
        vec_n_any::<3>(obj, name)
    }
}

/// An `(N, 3)` float64 array, row-major, validated (numpy converts lists and other dtypes).
pub fn rows3(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<f64>> {
    let data = rows3_any(py, obj, name)?;
    for &x in &data {
        core(adrc_core::error::finite(name, x))?;
    }
    Ok(data)
}

/// [`rows3`] without the finiteness check (measurements, which the fault policy handles).
pub fn rows3_any(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<f64>> {
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("ascontiguousarray", (obj, "float64"))
        .map_err(|e| {
            type_error(
                name,
                "an array of numbers of shape (N, 3)",
                e.value(py).to_string(),
            )
        })?;
    let arr = arr.cast_into::<PyUntypedArray>()?;
    let sh = arr.shape().to_vec();
    if sh.len() != 2 || sh[1] != 3 || sh[0] == 0 {
        return Err(shape(
            name,
            "shape (N, 3) with N >= 1",
            format!("shape {sh:?}"),
        ));
    }
    let arr = arr.cast_into::<numpy::PyArray2<f64>>()?;
    let ro = arr.readonly();
    let data = ro
        .as_slice()
        .map(<[f64]>::to_vec)
        .map_err(|e| shape(name, "contiguous data", e))?;
    for &x in &data {
        core(adrc_core::error::finite(name, x))?;
    }
    Ok(data)
}

/// Writes three values into a preallocated writeable float64 array of shape (3,).
pub fn write3(out: &Bound<'_, PyAny>, name: &'static str, v: &[f64]) -> PyResult<()> {
    let arr = out
        .cast::<PyArray1<f64>>()
        .map_err(|_| type_error(name, "a float64 numpy array of shape (3,)", type_name(out)))?;
    if arr.len() != 3 {
        return Err(shape(name, "shape (3,)", format!("shape ({},)", arr.len())));
    }
    // SAFETY: reading the flags of a live array object (the GIL is held).
    let writeable =
        unsafe { (*arr.as_array_ptr()).flags & numpy::npyffi::NPY_ARRAY_WRITEABLE != 0 };
    if !arr.is_contiguous() || !writeable {
        return Err(type_error(
            name,
            "a contiguous, writeable array",
            "a view that is not",
        ));
    }
    // SAFETY: as in `vec_n`: the GIL is held, no Python code runs during the write, and no
    // other borrow of the array is held by this crate.
    let data = unsafe { arr.as_slice_mut() }.map_err(|e| shape(name, "contiguous data", e))?;
    data.copy_from_slice(v);
    Ok(())
}

/// A new 1-D float64 array.
pub fn array<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A flat row-major vector as a new `(N, 3)` array (moves the data).
pub fn array_n3(py: Python<'_>, v: Vec<f64>) -> PyResult<Bound<'_, PyAny>> {
    let n = v.len() / 3;
    Ok(PyArray1::from_vec(py, v).reshape([n, 3])?.into_any())
}
