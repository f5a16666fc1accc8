//! Models to arrays: the bearing simulation.

use machdiag::bearing::SimulationOptions;
use machdiag::simulation::{
    fault_site_named, solver_named, structure_named, BearingScenario, FaultSpec, RoughnessSpec,
    DEFAULT_SENSOR_NOISE_M_S2,
};
use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyUserWarning};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::value_error;

/// `fault=` / `rough=`: None, one name, or a list of names.
fn names(v: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Vec<String>> {
    let Some(v) = v else { return Ok(Vec::new()) };
    if v.is_none() {
        return Ok(Vec::new());
    }
    if let Ok(s) = v.extract::<String>() {
        return Ok(vec![s]);
    }
    v.extract::<Vec<String>>()
        .map_err(|_| PyTypeError::new_err(format!("{what} must be a name or a list of names")))
}

/// Simulates a ball bearing with the dynamic multibody model (`machdiag simulate`): balls,
/// rings, Hertzian contacts with EHL damping, localized faults of `width_mm` × `depth_mm`
/// (default the dissertation's sizes) on the `inner`/`outer` race or a `ball`, optionally
/// rough surfaces (`rough=`, with `rough_rms_um` and `rough_correlation_mm`), on the rig's
/// machine structure (`structure="rig"`, or `"none"` for a rigid foundation), with
/// accelerometer noise `noise_m_s2` (RMS, m/s²).
///
/// Returns a dict: `t` (s), every output channel as an array (`accel_v`, `accel_h`: the
/// housing's vertical and horizontal acceleration in m/s², ...), `fs`, and `metadata`
/// (what `simulate` writes beside its output: geometry, fault frequencies, solver
/// statistics, wall time, real-time factor). `fault=None` simulates a healthy bearing.
#[pyfunction]
#[pyo3(signature = (bearing = "mb-er16k", fault = None, *, width_mm = None, depth_mm = None, location_deg = 0.0, speed_hz = 35.0, load_n = 110.0, duration_s = 1.0, fs = 76800.0, settle_s = 0.05, structure = "rig", noise_m_s2 = DEFAULT_SENSOR_NOISE_M_S2, noise_seed = 1, rough = None, rough_rms_um = 1.0, rough_correlation_mm = 0.3, rough_seed = 1, clearance_mm = 0.0, shaft_mass_kg = 0.0, solver = "lawson-ssprk43", rtol = 1e-6, atol_scale = 1.0))]
pub fn simulate_bearing<'py>(
    py: Python<'py>,
    bearing: &str,
    fault: Option<&Bound<'py, PyAny>>,
    width_mm: Option<f64>,
    depth_mm: Option<f64>,
    location_deg: f64,
    speed_hz: f64,
    load_n: f64,
    duration_s: f64,
    fs: f64,
    settle_s: f64,
    structure: &str,
    noise_m_s2: f64,
    noise_seed: u64,
    rough: Option<&Bound<'py, PyAny>>,
    rough_rms_um: f64,
    rough_correlation_mm: f64,
    rough_seed: u64,
    clearance_mm: f64,
    shaft_mass_kg: f64,
    solver: &str,
    rtol: f64,
    atol_scale: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mut faults = Vec::new();
    for name in names(fault, "fault")? {
        if name.eq_ignore_ascii_case("none") {
            continue;
        }
        let site = fault_site_named(&name, "fault").map_err(value_error)?;
        let (w, d) = site.default_size_mm();
        faults.push(FaultSpec {
            site,
            width_mm: width_mm.unwrap_or(w),
            depth_mm: depth_mm.unwrap_or(d),
            location_deg,
        });
    }
    let mut roughness = Vec::new();
    for (i, name) in names(rough, "rough")?.iter().enumerate() {
        roughness.push(RoughnessSpec {
            site: fault_site_named(name, "rough surface").map_err(value_error)?,
            rms_um: rough_rms_um,
            correlation_length_mm: rough_correlation_mm,
            seed: rough_seed.wrapping_add(i as u64),
        });
    }
    let scenario = BearingScenario {
        bearing: bearing.to_string(),
        faults,
        roughness,
        speed_hz,
        load_n,
        clearance_mm,
        shaft_mass_kg,
        options: SimulationOptions {
            duration_s,
            fs,
            settle_s,
            rtol,
            atol_scale,
            solver: solver_named(solver).map_err(value_error)?,
            structure: structure_named(structure).map_err(value_error)?,
            sensor_noise_rms_m_s2: noise_m_s2,
            noise_seed,
        },
    };
    for w in scenario.aliasing_warnings() {
        let message = std::ffi::CString::new(format!("{w} (fs={fs})")).unwrap_or_default();
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &message, 1)?;
    }
    let run = py.detach(|| scenario.run(&mut ())).map_err(value_error)?;
    let meta = scenario.metadata(&run);
    let out = PyDict::new(py);
    let sim = &run.simulation;
    out.set_item("t", PyArray1::from_slice(py, &sim.times))?;
    for name in &sim.names {
        if let Some(ch) = sim.channel(name) {
            out.set_item(name, PyArray1::from_vec(py, ch))?;
        }
    }
    out.set_item("fs", fs)?;
    out.set_item(
        "metadata",
        py.import("json")?.call_method1("loads", (meta.to_string(),))?,
    )?;
    Ok(out)
}
