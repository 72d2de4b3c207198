//! Conversions between Python values and the core's fixed-size vectors and flat arrays.
//! Every conversion validates shape, type and finiteness and names the argument in its error.

use numpy::{PyArray1, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::{core, shape, type_error, InvalidParameterError};

pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// A float from a Python number (bool and str rejected); may be NaN or infinite.
pub fn real(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<f64> {
    if obj.is_instance_of::<PyFloat>() && !obj.is_instance_of::<pyo3::types::PyBool>() {
        return obj.extract();
    }
    // Python and numpy integers and floats; not bool (numpy's either), complex, str, bytes.
    let tname = type_name(obj);
    let numeric = obj.is_instance_of::<PyInt>() || obj.hasattr("__float__").unwrap_or(false);
    let refused = obj.is_instance_of::<pyo3::types::PyBool>()
        || tname == "bool"
        || tname == "bool_"
        || tname.contains("complex")
        || obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.cast::<PyUntypedArray>().is_ok();
    if !numeric || refused {
        return Err(type_error(name, "a real number", tname));
    }
    obj.extract::<f64>().map_err(|e| {
        let py = obj.py();
        if !e.is_instance_of::<pyo3::exceptions::PyTypeError>(py)
            && !e.is_instance_of::<pyo3::exceptions::PyOverflowError>(py)
        {
            // Raised by the object's own `__float__` (a BusyError from a callback): as is.
            return e;
        }
        if obj.is_instance_of::<PyInt>() {
            crate::errors::InvalidParameterError::new_err(format!(
                "{name} is out of range, got {obj}"
            ))
        } else {
            type_error(name, "a real number", type_name(obj))
        }
    })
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

/// `N` finite floats from a 1-D numpy array or a sequence of numbers.
pub fn vec_n<const N: usize>(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; N]> {
    let out = vec_n_any::<N>(obj, name)?;
    if out.iter().all(|x| x.is_finite()) {
        return Ok(out);
    }
    for x in out {
        core(adrc_core::error::finite(name, x))?;
    }
    Ok(out)
}

/// The common case read straight from the numpy object: a 1-D float64 array of length `N` in
/// native byte order, any stride. `None` for anything else (the general path then decides).
/// Costs a few dozen instructions, against a few hundred for rust-numpy's checked cast.
fn raw_f64_vector<const N: usize>(obj: &Bound<'_, PyAny>) -> Option<[f64; N]> {
    use numpy::npyffi::{PyArrayObject, NPY_TYPES};
    let py = obj.py();
    // SAFETY: `PyArray_Check` tells that `obj` is a numpy array, so its object is a
    // `PyArrayObject` whose `dimensions` and `strides` hold `nd` entries and whose `data`
    // holds the elements at those strides; the GIL is held and no Python code runs while the
    // `N` values are copied out, so nothing can resize or free them meanwhile. Unaligned
    // data is read with `read_unaligned`.
    unsafe {
        // Exact ndarrays only: subclasses (a masked array) take the general path.
        if numpy::npyffi::PyArray_CheckExact(py, obj.as_ptr()) == 0 {
            return None;
        }
        let a = obj.as_ptr().cast::<PyArrayObject>();
        if (*a).nd != 1 || *(*a).dimensions != N as isize {
            return None;
        }
        let d = (*a).descr;
        let native = (*d).byteorder == b'=' as std::ffi::c_char
            || (cfg!(target_endian = "little") && (*d).byteorder == b'<' as std::ffi::c_char);
        if (*d).type_num != NPY_TYPES::NPY_DOUBLE as std::ffi::c_int || !native {
            return None;
        }
        let stride = *(*a).strides;
        let data = (*a).data;
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = data
                .offset(i as isize * stride)
                .cast::<f64>()
                .read_unaligned();
        }
        Some(out)
    }
}

/// The common case of a sequence: an exact `tuple` or `list` of `N` exact Python floats.
fn raw_float_sequence<'py, const N: usize>(obj: &Bound<'py, PyAny>) -> Option<[f64; N]> {
    let read = |len: usize, item: &dyn Fn(usize) -> PyResult<Bound<'py, PyAny>>| {
        if len != N {
            return None;
        }
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = item(i).ok()?.cast_exact::<PyFloat>().ok()?.value();
        }
        Some(out)
    };
    if let Ok(t) = obj.cast_exact::<PyTuple>() {
        return read(t.len(), &|i| t.get_item(i));
    }
    let l = obj.cast_exact::<PyList>().ok()?;
    read(l.len(), &|i| l.get_item(i))
}

/// `N` floats (NaN and infinities allowed) from a 1-D numpy array or a sequence of numbers.
pub fn vec_n_any<const N: usize>(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; N]> {
    if let Some(v) = raw_f64_vector::<N>(obj).or_else(|| raw_float_sequence::<N>(obj)) {
        return Ok(v);
    }
    refuse_masked(obj, name)?;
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
        if arr.is_contiguous() && is_aligned(arr) {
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
        return Ok(out);
    }
    let expected = format!("a sequence of {N} real numbers");
    if let Ok(arr) = obj.cast::<PyUntypedArray>() {
        check_real_dtype(arr, name, &expected)?;
        if arr.ndim() != 1 || arr.len() != N {
            return Err(shape(
                name,
                &format!("shape ({N},)"),
                format!("shape {:?}", arr.shape()),
            ));
        }
    } else if !(obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>()) {
        return Err(type_error(name, &expected, type_name(obj)));
    }
    let len = obj
        .len()
        .map_err(|_| type_error(name, &expected, type_name(obj)))?;
    if len != N {
        return Err(shape(name, &format!("length {N}"), format!("length {len}")));
    }
    for (i, o) in out.iter_mut().enumerate() {
        *o = real(&obj.get_item(i)?, name)?;
    }
    Ok(out)
}

/// A 3-vector from a number (repeated on every axis) or a sequence of 3.
pub fn per_axis(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; 3]> {
    if is_sequence_like(obj) {
        vec_n::<3>(obj, name)
    } else {
        let x = scalar(obj, name)?;
        Ok([x; 3])
    }
}

/// Lists, tuples and numpy arrays (of any rank) are vectors; anything else is a scalar candidate.
fn is_sequence_like(obj: &Bound<'_, PyAny>) -> bool {
    obj.is_instance_of::<PyList>()
        || obj.is_instance_of::<PyTuple>()
        || obj.cast::<PyUntypedArray>().is_ok()
}

/// [`per_axis`] allowing infinities and NaN (for limits that may be "off"; the core checks).
pub fn per_axis_any(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; 3]> {
    if is_sequence_like(obj) {
        vec_n_any::<3>(obj, name)
    } else {
        let x = real(obj, name)?;
        Ok([x; 3])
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
    let expected = "an array of real numbers of shape (N, 3)";
    if obj.is_none() || obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBytes>() {
        return Err(type_error(name, expected, type_name(obj)));
    }
    refuse_masked(obj, name)?;
    let np = py.import("numpy")?;
    let raw = np
        .call_method1("asarray", (obj,))
        .map_err(|e| type_error(name, expected, e.value(py).to_string()))?;
    let raw = raw.cast_into::<PyUntypedArray>()?;
    check_real_dtype(&raw, name, expected)?;
    // C-contiguous and aligned (a copy when the data is not): the slice below needs both.
    let arr = np.call_method1("require", (raw, "float64", "CA"))?;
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
        .map_err(|e| shape(name, "contiguous data", e))?;
    // A user-sized copy: allocated fallibly, a MemoryError instead of an abort.
    let mut out = Vec::new();
    out.try_reserve_exact(data.len()).map_err(|_| {
        pyo3::exceptions::PyMemoryError::new_err(format!(
            "{name}: {} bytes do not fit in memory",
            data.len() * 8
        ))
    })?;
    out.extend_from_slice(data);
    Ok(out)
}

/// Integer or floating-point dtypes only: bool, complex, object and string arrays are refused.
pub fn check_real_dtype(
    arr: &Bound<'_, PyUntypedArray>,
    name: &'static str,
    expected: &str,
) -> PyResult<()> {
    let kind = arr.dtype().kind();
    if matches!(kind, b'f' | b'i' | b'u') {
        Ok(())
    } else {
        Err(type_error(
            name,
            expected,
            format!("an array of dtype kind {:?}", kind as char),
        ))
    }
}

/// Writes three values into a preallocated writeable float64 array of shape (3,).
pub fn write3(out: &Bound<'_, PyAny>, name: &'static str, v: &[f64]) -> PyResult<()> {
    let arr = out3(out, name)?;
    // SAFETY: as in `vec_n`: the GIL is held, no Python code runs during the write, and no
    // other borrow of the array is held by this crate.
    let data = unsafe { arr.as_slice_mut() }.map_err(|e| shape(name, "contiguous data", e))?;
    data.copy_from_slice(v);
    Ok(())
}

/// Checks that `out` is a contiguous, writeable float64 array of shape (3,), without writing.
pub fn out3<'a, 'py>(
    out: &'a Bound<'py, PyAny>,
    name: &'static str,
) -> PyResult<&'a Bound<'py, PyArray1<f64>>> {
    if let Ok(u) = out.cast::<PyUntypedArray>() {
        if u.ndim() != 1 || u.len() != 3 {
            return Err(shape(name, "shape (3,)", format!("shape {:?}", u.shape())));
        }
    }
    let arr = out
        .cast::<PyArray1<f64>>()
        .map_err(|_| type_error(name, "a float64 numpy array of shape (3,)", type_name(out)))?;
    // SAFETY: reading the flags of a live array object (the GIL is held).
    let writeable =
        unsafe { (*arr.as_array_ptr()).flags & numpy::npyffi::NPY_ARRAY_WRITEABLE != 0 };
    if !arr.is_contiguous() || !writeable || !is_aligned(arr) {
        return Err(type_error(
            name,
            "a contiguous, aligned, writeable array",
            "a view that is not",
        ));
    }
    Ok(arr)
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

/// A Python `int` or numpy integer scalar (not a bool) as a Python `int`, else `None`.
pub fn as_int<'py>(o: &Bound<'py, PyAny>) -> PyResult<Option<Bound<'py, PyAny>>> {
    if o.is_instance_of::<PyBool>() {
        return Ok(None);
    }
    if o.is_instance_of::<PyInt>() {
        return Ok(Some(o.clone()));
    }
    let integer = o.py().import("numpy")?.getattr("integer")?;
    if o.is_instance(&integer)? {
        return Ok(Some(o.call_method0("__index__")?));
    }
    Ok(None)
}

/// A non-negative integer argument no larger than `max`; `None` gives `default`.
pub fn count_or(
    obj: Option<&Bound<'_, PyAny>>,
    name: &'static str,
    default: u64,
    max: u64,
) -> PyResult<u64> {
    let Some(o) = obj.filter(|o| !o.is_none()) else {
        return Ok(default);
    };
    let Some(i) = as_int(o)? else {
        let got = o.get_type().name()?;
        return Err(type_error(name, "an integer", got));
    };
    match i.extract::<u64>() {
        Ok(x) if x <= max => Ok(x),
        _ => Err(InvalidParameterError::new_err(format!(
            "{name} must be an integer in [0, {max}], got {i}"
        ))),
    }
}

/// A non-negative integer argument (Python or numpy int, not bool) that fits in 64 bits.
pub fn count(o: &Bound<'_, PyAny>, name: &'static str) -> PyResult<u64> {
    let Some(i) = as_int(o)? else {
        return Err(type_error(name, "an integer", type_name(o)));
    };
    i.extract::<u64>().map_err(|_| {
        InvalidParameterError::new_err(format!(
            "{name} must be an integer in [0, {}], got {i}",
            u64::MAX
        ))
    })
}

/// The array's data pointer is aligned for `f64` (numpy arrays over foreign buffers need not
/// be; a slice over unaligned data would be undefined behaviour).
fn is_aligned(arr: &Bound<'_, PyArray1<f64>>) -> bool {
    // SAFETY: reading the data pointer of a live array object (the GIL is held).
    let data = unsafe { (*arr.as_array_ptr()).data };
    (data as usize) % std::mem::align_of::<f64>() == 0
}

/// A numpy masked array is refused: its hidden entries are never read, and a mask is not a
/// dropout policy the caller chose (pass None for a lost measurement).
fn refuse_masked(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<()> {
    if obj.cast::<PyUntypedArray>().is_ok() && obj.hasattr("mask").unwrap_or(false) {
        return Err(type_error(
            name,
            "an array without a mask (masked entries are never read; pass None for a lost measurement)",
            "a masked array",
        ));
    }
    Ok(())
}
