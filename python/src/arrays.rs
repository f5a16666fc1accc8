//! Reading NumPy arrays: in place when the layout allows, converted once otherwise.

use numpy::{
    PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray1, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;

/// A signal as the Rust code reads it: the caller's float64 buffer, or a converted copy.
pub enum Signal<'py> {
    /// A C-contiguous float64 array, read in place; `converted` when NumPy made it from
    /// the caller's object (a list, say), which is then a copy.
    Borrowed {
        /// The array.
        array: PyReadonlyArray1<'py, f64>,
        /// Whether NumPy converted the argument to make it.
        converted: bool,
    },
    /// Anything else, converted to float64 once.
    Owned(Vec<f64>),
}

impl Signal<'_> {
    /// The samples.
    pub fn as_slice(&self) -> &[f64] {
        match self {
            // A contiguous array (checked when it was borrowed).
            Signal::Borrowed { array, .. } => array.as_slice().unwrap_or(&[]),
            Signal::Owned(v) => v,
        }
    }

    fn layout(&self) -> &'static str {
        match self {
            Signal::Borrowed {
                converted: false, ..
            } => "borrowed",
            Signal::Borrowed {
                converted: true, ..
            }
            | Signal::Owned(_) => "copied",
        }
    }
}

/// Reads `x` (named `name` in messages) as a one-dimensional real signal.
///
/// float64 C-contiguous arrays are borrowed; float32, other real numeric dtypes,
/// non-contiguous arrays and sequences are converted. Complex, object and string data raise
/// `TypeError`; more than one dimension raises `ValueError`.
pub fn signal<'py>(x: &Bound<'py, PyAny>, name: &str) -> PyResult<Signal<'py>> {
    let py = x.py();
    let converted = x.cast::<PyUntypedArray>().is_err();
    let array: Bound<'py, PyAny> = if !converted {
        x.clone()
    } else {
        let np = py.import("numpy")?;
        np.call_method1("asarray", (x,)).map_err(|e| {
            PyTypeError::new_err(format!(
                "{name} must be a one-dimensional array of numbers: {e}"
            ))
        })?
    };
    let untyped = array.cast::<PyUntypedArray>().map_err(|_| {
        PyTypeError::new_err(format!("{name} must be a one-dimensional array of numbers"))
    })?;
    let dtype = untyped.dtype();
    let kind = dtype.kind();
    if !matches!(kind, b'f' | b'i' | b'u' | b'b') {
        let what = match kind {
            b'c' => "complex samples (pass x.real or abs(x))".to_string(),
            _ => format!("dtype {dtype}"),
        };
        return Err(PyTypeError::new_err(format!(
            "{name} must hold real numbers (float64 or float32), got {what}"
        )));
    }
    if untyped.ndim() != 1 {
        return Err(PyValueError::new_err(format!(
            "{name} must be one-dimensional, got shape {:?} (pass one channel, e.g. x[:, 0])",
            untyped.shape()
        )));
    }
    if let Ok(a) = array.cast::<numpy::PyArray1<f64>>() {
        let ro = a.readonly();
        if ro.as_slice().is_ok() {
            return Ok(Signal::Borrowed {
                array: ro,
                converted,
            });
        }
        return Ok(Signal::Owned(ro.as_array().iter().copied().collect()));
    }
    if let Ok(a) = array.cast::<numpy::PyArray1<f32>>() {
        let ro = a.readonly();
        return Ok(Signal::Owned(
            ro.as_array().iter().map(|&v| f64::from(v)).collect(),
        ));
    }
    // Integers, booleans, float16 or long double: numpy converts.
    let converted = array.call_method1("astype", ("float64",))?;
    let a = converted.cast::<numpy::PyArray1<f64>>()?;
    Ok(Signal::Owned(
        a.readonly().as_array().iter().copied().collect(),
    ))
}

/// How an array reaches the Rust code: `"borrowed"` (read in place, no copy) or
/// `"copied"` (converted once). For tests and for users checking their arrays' layout.
#[pyfunction]
pub fn input_layout(x: &Bound<'_, PyAny>) -> PyResult<&'static str> {
    Ok(signal(x, "x")?.layout())
}

/// A `ValueError` carrying a library error's message (what the CLI prints after `error: `).
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A JSON document as Python objects (dicts, lists, floats), by the standard library's
/// `json.loads`: the same objects a Python user gets from the command line's `--json`.
pub fn to_python<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// Issues `message` as a `UserWarning` (an error if the caller turned warnings into errors).
pub fn user_warning(py: Python<'_>, message: &str) -> PyResult<()> {
    let message = std::ffi::CString::new(message).unwrap_or_default();
    PyErr::warn(py, &py.get_type::<PyUserWarning>(), &message, 1)
}
