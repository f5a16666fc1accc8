//! Recordings from files, read as `machdiag diagnose FILE` reads them.

use std::path::PathBuf;

use machdiag::input::{self, Format, Selection};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::value_error;

/// Reads a recording as the command line does: CSV (any of its dialects: `,` `;` tab or
/// space separators, decimal commas, a header; `column` by 0-based index or header name,
/// default the last), WAV (`channel`, its own rate), MATLAB v5 .mat (`variable`, default the
/// only one or the `*_DE_time` one), raw little-endian float32/float64 (`.f32`, `.f64`).
/// `format` (`csv`, `wav`, `mat`, `f32`, `f64`) overrides the extension.
///
/// Returns `(samples, fs)`: a float64 array and the sampling rate the file stores (Hz), or
/// None when it stores none (give it to `diagnose`).
#[pyfunction]
#[pyo3(signature = (path, *, format = None, column = None, variable = None, channel = 0))]
pub fn read_recording<'py>(
    py: Python<'py>,
    path: PathBuf,
    format: Option<String>,
    column: Option<String>,
    variable: Option<String>,
    channel: usize,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Option<f64>)> {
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
    Ok((PyArray1::from_vec(py, rec.samples), rec.sampling_hz))
}
