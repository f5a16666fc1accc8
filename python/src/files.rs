//! Recordings from files, read as `machdiag diagnose FILE` reads them.

use std::path::PathBuf;

use machdiag::input::{self, Format, Selection};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arrays::value_error;

/// Reads a recording as the command line does: CSV (any of its dialects: `,` `;` tab or
/// space separators, decimal commas, a header; `column` by 0-based index or header name,
/// default the last), WAV (`channel`, its own rate), MATLAB v5 .mat (`variable`, default the
/// only one, the `*_DE_time` one or the only vector; a struct's field by its path,
/// `bearing.gs`; the rate from an `fs` or `sr` scalar beside it), raw little-endian
/// float32/float64 (`.f32`, `.f64`).
/// `format` (`csv`, `wav`, `mat`, `f32`, `f64`) overrides the extension.
///
/// Returns `(samples, fs)`: a float64 array and the sampling rate the file stores (Hz), or
/// None when it stores none (give it to `diagnose`). With `return_rpm=True`,
/// `(samples, fs, rpm)`: also the shaft speed the file stores for the record (rpm; a .mat
/// file's `X105RPM` beside `X105_DE_time`, the CWRU convention, or `bearing.rate` in Hz
/// beside `bearing.gs`, the MFPT one), or None.
#[pyfunction]
#[pyo3(signature = (path, *, format = None, column = None, variable = None, channel = 0,
    return_rpm = false))]
pub fn read_recording<'py>(
    py: Python<'py>,
    path: PathBuf,
    format: Option<String>,
    column: Option<String>,
    variable: Option<String>,
    channel: usize,
    return_rpm: bool,
) -> PyResult<Bound<'py, PyTuple>> {
    let format = match format {
        Some(name) => Format::from_name(&name).ok_or_else(|| {
            value_error(format!("unknown format '{name}' (csv, wav, mat, f32, f64)"))
        })?,
        None => Format::from_path(&path).map_err(value_error)?,
    };
    let selection = Selection {
        column,
        variable,
        channel,
    };
    let rec = py
        .detach(|| input::read(&path, format, &selection))
        .map_err(value_error)?;
    let samples = PyArray1::from_vec(py, rec.samples);
    if return_rpm {
        let rpm = rec.stored_speed.map(|s| s.rpm);
        (samples, rec.sampling_hz, rpm).into_pyobject(py)
    } else {
        (samples, rec.sampling_hz).into_pyobject(py)
    }
}
