//! Bearings: the catalog, explicit geometry, fault frequencies.

use machdiag::featureplot::BearingKinematics;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::value_error;

/// The catalog's names (as `machdiag diagnose --bearing` takes them).
const CATALOG: [&str; 3] = BearingKinematics::CATALOG;

/// A rolling-element bearing's geometry (the part that fixes its fault frequencies).
///
/// `Bearing(balls, ball_diameter_mm, pitch_diameter_mm, contact_angle_deg=0.0)`, or
/// `Bearing.named("skf-6205")` for a catalog bearing. Raises `ValueError` for an
/// impossible geometry (fewer than 3 balls, balls that do not fit the pitch circle, ...).
#[pyclass(frozen, module = "machdiag")]
#[derive(Clone)]
pub struct Bearing {
    pub kinematics: BearingKinematics,
    pub name: Option<String>,
}

#[pymethods]
impl Bearing {
    #[new]
    #[pyo3(signature = (balls, ball_diameter_mm, pitch_diameter_mm, contact_angle_deg = 0.0))]
    fn new(
        balls: usize,
        ball_diameter_mm: f64,
        pitch_diameter_mm: f64,
        contact_angle_deg: f64,
    ) -> PyResult<Self> {
        let kinematics = BearingKinematics::from_mm(
            balls,
            ball_diameter_mm,
            pitch_diameter_mm,
            contact_angle_deg,
        )
        .map_err(value_error)?;
        Ok(Self {
            kinematics,
            name: None,
        })
    }

    /// A catalog bearing: `mb-er16k` (the dissertation's MB ER-16K), `skf-6205` (CWRU drive
    /// end), `skf-6203` (CWRU fan end); case and `_`/`-` do not matter.
    #[staticmethod]
    fn named(name: &str) -> PyResult<Self> {
        lookup(name)
    }

    /// Number of rolling elements.
    #[getter]
    fn balls(&self) -> usize {
        self.kinematics.balls()
    }

    /// Ball diameter (mm).
    #[getter]
    fn ball_diameter_mm(&self) -> f64 {
        mm(self.kinematics.ball_diameter_m())
    }

    /// Pitch diameter (mm).
    #[getter]
    fn pitch_diameter_mm(&self) -> f64 {
        mm(self.kinematics.pitch_diameter_m())
    }

    /// Contact angle (degrees).
    #[getter]
    fn contact_angle_deg(&self) -> f64 {
        self.kinematics.contact_angle_rad().to_degrees()
    }

    /// The catalog name, or None for explicit geometry.
    #[getter]
    fn name(&self) -> Option<String> {
        self.name.clone()
    }

    fn __repr__(&self) -> String {
        match &self.name {
            Some(n) => format!("Bearing.named({n:?})"),
            None => format!(
                "Bearing(balls={}, ball_diameter_mm={}, pitch_diameter_mm={}, contact_angle_deg={})",
                self.balls(),
                self.ball_diameter_mm(),
                self.pitch_diameter_mm(),
                self.contact_angle_deg()
            ),
        }
    }
}

/// Metres to millimetres without the float noise of the conversion (nanometre rounding).
fn mm(m: f64) -> f64 {
    (m * 1e12).round() / 1e9
}

fn lookup(name: &str) -> PyResult<Bearing> {
    let kinematics = BearingKinematics::by_name(name)
        .ok_or_else(|| value_error(format!("unknown bearing '{name}' ({})", CATALOG.join(", "))))?;
    let canonical = CATALOG
        .iter()
        .find(|c| BearingKinematics::by_name(c) == Some(kinematics))
        .map_or(name.to_string(), |c| c.to_string());
    Ok(Bearing {
        kinematics,
        name: Some(canonical),
    })
}

/// A `bearing=` argument: a catalog name or a `Bearing`; `None` is an error listing the
/// catalog (a recording's fault frequencies mean nothing without its bearing).
pub fn resolve(bearing: Option<&Bound<'_, PyAny>>) -> PyResult<Bearing> {
    let Some(b) = bearing else {
        return Err(value_error(format!(
            "which bearing? give bearing=NAME ({}) or bearing=Bearing(balls=, ball_diameter_mm=, pitch_diameter_mm=, contact_angle_deg=)",
            CATALOG.join(", ")
        )));
    };
    if let Ok(name) = b.extract::<String>() {
        return lookup(&name);
    }
    if let Ok(bearing) = b.cast::<Bearing>() {
        return Ok(bearing.get().clone());
    }
    Err(PyTypeError::new_err(format!(
        "bearing must be a catalog name ({}) or a machdiag.Bearing, got {}",
        CATALOG.join(", "),
        b.get_type().name()?
    )))
}

/// The catalog bearings' names.
#[pyfunction]
pub fn catalog() -> Vec<&'static str> {
    CATALOG.to_vec()
}

/// The characteristic fault frequencies (Hz) of `bearing` at shaft frequency `shaft_hz`:
/// a dict with `shaft`, `bpfi`, `bpfo`, `ftf`, `bsf` (ball spin) and `ball_fault`
/// (2 × BSF, a ball defect striking both races). Outer race stationary.
#[pyfunction]
pub fn fault_frequencies<'py>(
    py: Python<'py>,
    bearing: &Bound<'py, PyAny>,
    shaft_hz: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let b = resolve(Some(bearing))?;
    let f = b
        .kinematics
        .fault_frequencies(shaft_hz)
        .map_err(value_error)?;
    let d = PyDict::new(py);
    d.set_item("shaft", f.shaft_hz)?;
    d.set_item("bpfi", f.bpfi_hz)?;
    d.set_item("bpfo", f.bpfo_hz)?;
    d.set_item("ftf", f.ftf_hz)?;
    d.set_item("bsf", f.bsf_hz)?;
    d.set_item("ball_fault", f.ball_fault_hz)?;
    Ok(d)
}
