//! `machdiag._core`: the Python extension module of machdiag (PyO3 + rust-numpy). The
//! package `machdiag` (python/machdiag/__init__.py) re-exports it; the type stubs are
//! python/machdiag/_core.pyi.
//!
//! Conventions, the same in every function: signals are one-dimensional float64 or float32
//! arrays (a C-contiguous float64 array is read in place, anything else is converted once),
//! frequencies in Hz, lengths in mm as on the command line; the GIL is released while the
//! Rust code runs; every library error is raised as `ValueError` with the message the
//! command line prints after `error: `.

use pyo3::prelude::*;

mod arrays;
mod bearing;
mod diagnose;
mod files;
mod models;
mod signal;

/// machdiag's Rust core: bearing diagnosis, feature plots, spectra, bearing simulation,
/// induction-motor start-up and observability, on NumPy arrays.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<bearing::Bearing>()?;
    m.add_function(wrap_pyfunction!(bearing::fault_frequencies, m)?)?;
    m.add_function(wrap_pyfunction!(bearing::catalog, m)?)?;
    m.add_function(wrap_pyfunction!(signal::feature_plot, m)?)?;
    m.add_function(wrap_pyfunction!(signal::preprocess, m)?)?;
    m.add_function(wrap_pyfunction!(signal::welch, m)?)?;
    m.add_function(wrap_pyfunction!(signal::envelope_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(signal::kurtogram, m)?)?;
    m.add_function(wrap_pyfunction!(signal::spectral_kurtosis, m)?)?;
    m.add_class::<diagnose::Diagnosis>()?;
    m.add_function(wrap_pyfunction!(diagnose::diagnose, m)?)?;
    m.add_function(wrap_pyfunction!(diagnose::_time_pipeline, m)?)?;
    m.add_function(wrap_pyfunction!(diagnose::_diagnosis_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(files::read_recording, m)?)?;
    m.add_function(wrap_pyfunction!(models::simulate_bearing, m)?)?;
    m.add_function(wrap_pyfunction!(models::motor_startup, m)?)?;
    m.add_function(wrap_pyfunction!(models::motor_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(models::observability, m)?)?;
    m.add_function(wrap_pyfunction!(models::ekf_track, m)?)?;
    m.add_function(wrap_pyfunction!(arrays::input_layout, m)?)?;
    Ok(())
}
