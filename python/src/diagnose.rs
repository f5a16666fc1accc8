//! `diagnose`: the fused decision of `machdiag diagnose` on an array.

use std::path::PathBuf;
use std::sync::OnceLock;

use machdiag::featureplot::pipeline::checks::signal_warnings;
use machdiag::featureplot::pipeline::{
    BearingDiagnosis, DiagnosisReport, HealthyCalibration, ShaftSpeed,
};
use machdiag::featureplot::FeatureError;
use machdiag::figures::fused_figure;
use machdiag::report::{
    calibration_json, figure_title, fused_json, no_signal_json, shorter_healthy_warning,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{signal, to_python, user_warning, value_error};
use crate::bearing;

/// The result of `diagnose`: the verdict, each fault's margin and the evidence behind them.
///
/// `verdict` is one of `healthy`, `inner_race`, `outer_race`, `ball`, `multiple`, or
/// `no_signal` for a constant record. `to_dict()` holds what `machdiag diagnose --json`
/// prints (schema `machdiag.diagnosis/2`); `plot(path)` writes the command line's figure.
#[pyclass(frozen, module = "machdiag")]
pub struct Diagnosis {
    /// The `--json` document, built on first use (the verdict does not need it).
    json: OnceLock<String>,
    source: String,
    verdict: String,
    margin: Option<f64>,
    indicators: Vec<(String, f64)>,
    warnings: Vec<String>,
    fs: f64,
    /// What the figure and the document are built from; `None` for a constant record and
    /// for an unpickled result (whose document came with it).
    analysis: Option<Analysis>,
}

/// The record, the pipeline's settings and its report.
struct Analysis {
    samples: Vec<f64>,
    pipeline: BearingDiagnosis,
    report: DiagnosisReport,
    /// The healthy recording's calibration, when `healthy=` was given.
    calibration: Option<HealthyCalibration>,
}

impl Diagnosis {
    /// The `--json` document as text (schema 2), built once.
    fn json_text(&self) -> &str {
        self.json.get_or_init(|| match &self.analysis {
            Some(a) => {
                let mut v = fused_json(
                    &self.source,
                    a.samples.len(),
                    self.fs,
                    &a.pipeline,
                    &a.report,
                );
                v["warnings"] = self.warnings.iter().cloned().collect();
                if let Some(c) = &a.calibration {
                    v["calibration"] = calibration_json("healthy", c);
                }
                v.to_string()
            }
            None => String::new(),
        })
    }
}

#[pymethods]
impl Diagnosis {
    /// The verdict (str).
    #[getter]
    fn verdict(&self) -> &str {
        &self.verdict
    }

    /// The verdict's margin: its fault's score over its threshold (≥ 1 detects); for
    /// `healthy`, the largest margin, below 1. None for `no_signal`.
    #[getter]
    fn margin(&self) -> Option<f64> {
        self.margin
    }

    /// Each fault's margin (dict: `inner_race`, `outer_race`, `ball` → float; ≥ 1 detects),
    /// its best method's score over that method's threshold.
    #[getter]
    fn indicators<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.indicators {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The faults reported (list of str; two or more for `multiple`).
    #[getter]
    fn faults<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.to_dict(py)?.get_item("faults") {
            Ok(v) => Ok(v),
            Err(_) => Ok(PyList::empty(py).into_any()),
        }
    }

    /// The evidence behind the verdict: each fault's decision (margin, method,
    /// `detected_by`, `own_margin` after the lines other faults explain are removed,
    /// `own_band_margin` in a band where it then outscores them, `reported`) —
    /// `to_dict()["decision"]`. Every method's lines are in
    /// `to_dict()["methods"]`, each with its window's `band_metrics` (MATLAB
    /// `faultBandMetrics`: peak amplitude and frequency, band power) and each fault's
    /// `total_band_power`.
    #[getter]
    fn evidence<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = self.to_dict(py)?;
        match d.get_item("decision") {
            Ok(v) => Ok(v),
            Err(_) => Ok(PyList::empty(py).into_any()),
        }
    }

    /// Warnings about the record (clipping, few distinct levels), also issued as
    /// `UserWarning`s.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// The whole result as the command line's `--json` prints it (a new dict each call).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, self.json_text())
    }

    /// The same as a JSON string.
    fn to_json(&self) -> &str {
        self.json_text()
    }

    /// Writes the figure of `machdiag diagnose --plot` (SVG): the squared envelope spectrum
    /// of the verdict's band with the fault lines marked, the kurtogram, the feature plot,
    /// every method's margins with the threshold, and the signal. `unit` labels the signal
    /// axis (e.g. "g", "m/s²").
    #[pyo3(signature = (path, unit = None))]
    fn plot(&self, py: Python<'_>, path: PathBuf, unit: Option<String>) -> PyResult<()> {
        let Some(a) = &self.analysis else {
            return Err(PyValueError::new_err(if self.verdict == "no_signal" {
                "no figure for a constant record (verdict no_signal)"
            } else {
                "no figure: this result was unpickled, and the record behind the figure stays where it was diagnosed"
            }));
        };
        if !path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
        {
            return Err(value_error(format!(
                "{}: the figure is SVG; give a file name ending in .svg",
                path.display()
            )));
        }
        let unit = unit.unwrap_or_else(|| "input units".into());
        let title = figure_title(&self.source, &a.pipeline, self.fs);
        py.detach(|| fused_figure(&path, &title, &a.samples, self.fs, &a.report, &unit))
            .map_err(value_error)
    }

    /// Pickling (Dask, multiprocessing) keeps the result and its `--json` document; the
    /// record and the spectra behind `plot()` stay where the diagnosis ran.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let rebuild = py
            .import("machdiag._core")?
            .getattr("_diagnosis_from_json")?;
        Ok((rebuild, (self.json_text().to_string(),)))
    }

    fn __repr__(&self) -> String {
        match self.margin {
            Some(m) => format!("<Diagnosis {} (margin {m:.2})>", self.verdict),
            None => format!("<Diagnosis {}>", self.verdict),
        }
    }
}

/// Diagnoses a bearing from the vibration record `x` sampled at `fs` Hz: the fused decision
/// of `machdiag diagnose` (cepstrum prewhitening, squared envelope spectra of the whole band
/// and of the kurtogram tree's bands scored in calibrated bits per fault, the dissertation's
/// feature plot, one decision; docs/CLI.md explains the rule).
///
/// The speed: `rpm` or `shaft_hz` (with `speed_uncertainty`, default 0.02), or
/// `rpm_range=(min, max)` when only a range is known. `bearing` is required: a catalog
/// name (`machdiag.catalog()`) or a `Bearing`. `source` names the record in the result.
/// `kurtogram=True` (as the command line) also computes the fast kurtogram for the report
/// and the figure; it does not enter the decision, and `False` saves its time (a quarter of
/// the pipeline's at 12 kHz, 40 % at 48 kHz).
///
/// `healthy=` (a healthy recording of the same machine and sensor, at `fs`) calibrates the
/// envelope thresholds on it, as `diagnose --calibrate-on`: cut into pieces as long as `x`,
/// each threshold the pieces' largest score plus log₂(6 / (false_alarm · (n + 1))) bits, at
/// most 20; `healthy_rpm=` its speed if it differs from `rpm` (the same uncertainty).
#[pyfunction]
#[pyo3(signature = (x, fs, *, bearing = None, rpm = None, shaft_hz = None, rpm_range = None, speed_uncertainty = 0.02, source = None, kurtogram = true, healthy = None, healthy_rpm = None, false_alarm = 0.01))]
pub fn diagnose(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    fs: f64,
    bearing: Option<&Bound<'_, PyAny>>,
    rpm: Option<f64>,
    shaft_hz: Option<f64>,
    rpm_range: Option<(f64, f64)>,
    speed_uncertainty: f64,
    source: Option<String>,
    kurtogram: bool,
    healthy: Option<&Bound<'_, PyAny>>,
    healthy_rpm: Option<f64>,
    false_alarm: f64,
) -> PyResult<Diagnosis> {
    let b = bearing::resolve(bearing)?;
    let speed = match (shaft_hz, rpm, rpm_range) {
        (Some(h), None, None) => ShaftSpeed::Nominal {
            hz: h,
            uncertainty: speed_uncertainty,
        },
        (None, Some(r), None) => ShaftSpeed::Nominal {
            hz: r / 60.0,
            uncertainty: speed_uncertainty,
        },
        (None, None, Some((lo, hi))) => {
            if !(lo > 0.0 && hi > lo && hi.is_finite()) {
                return Err(value_error(format!(
                    "rpm_range must be (MIN, MAX) with 0 < MIN < MAX, got ({lo}, {hi})"
                )));
            }
            ShaftSpeed::Range {
                low_hz: lo / 60.0,
                high_hz: hi / 60.0,
            }
        }
        (None, None, None) => {
            return Err(value_error(
                "give the shaft speed with shaft_hz= or rpm= (or rpm_range=(MIN, MAX))",
            ))
        }
        _ => {
            return Err(value_error(
                "give one of shaft_hz=, rpm= and rpm_range=, not several",
            ))
        }
    };
    if let ShaftSpeed::Nominal { hz, .. } = speed {
        if !(hz > 0.0 && hz.is_finite()) {
            return Err(value_error(format!(
                "the shaft speed must be positive, got {} rpm",
                hz * 60.0
            )));
        }
    }
    if !(0.0..0.5).contains(&speed_uncertainty) {
        return Err(value_error(format!(
            "speed_uncertainty must be in [0, 0.5), got {speed_uncertainty}"
        )));
    }
    let x = signal(x, "x")?;
    let samples = x.as_slice();
    let source = source.unwrap_or_else(|| "array".into());
    if !(fs > 0.0 && fs.is_finite()) {
        return Err(value_error(FeatureError::InvalidSamplingRate { fs }));
    }
    if let Some(dead) = BearingDiagnosis::no_signal(samples) {
        let json =
            OnceLock::from(no_signal_json(&source, samples.len(), fs, dead.mean).to_string());
        return Ok(Diagnosis {
            json,
            verdict: "no_signal".into(),
            margin: None,
            indicators: Vec::new(),
            warnings: Vec::new(),
            fs,
            analysis: None,
            source,
        });
    }
    let mut pipeline = BearingDiagnosis::new(b.kinematics, speed);
    let calibration = match healthy {
        None => None,
        Some(h) => {
            let h = signal(h, "healthy")?;
            let healthy_samples = h.as_slice();
            let mut healthy_pipeline = pipeline.clone();
            if let Some(rpm) = healthy_rpm {
                if !(rpm > 0.0 && rpm.is_finite()) {
                    return Err(value_error(format!(
                        "healthy_rpm must be positive, got {rpm}"
                    )));
                }
                healthy_pipeline.speed = ShaftSpeed::Nominal {
                    hz: rpm / 60.0,
                    uncertainty: speed_uncertainty,
                };
            }
            let c = py
                .detach(|| {
                    healthy_pipeline.calibrate_on_healthy(
                        healthy_samples,
                        fs,
                        samples.len(),
                        false_alarm,
                    )
                })
                .map_err(value_error)?;
            if let Some(w) = shorter_healthy_warning(&c, samples.len(), fs, "x", "false_alarm") {
                user_warning(py, &w)?;
            }
            pipeline.thresholds = c.thresholds;
            Some(c)
        }
    };
    pipeline.kurtogram = kurtogram;
    let (report, warnings) = py
        .detach(|| {
            let mut warnings: Vec<String> = signal_warnings(samples)
                .iter()
                .map(|w| w.to_string())
                .collect();
            pipeline.run(samples, fs).map(|r| {
                warnings.extend(r.speed_warning());
                warnings.extend(r.shaft_lines_warning());
                (r, warnings)
            })
        })
        .map_err(value_error)?;
    for w in &warnings {
        user_warning(py, w)?;
    }
    let d = &report.decision;
    Ok(Diagnosis {
        json: OnceLock::new(),
        verdict: d.verdict.name().to_string(),
        margin: Some(d.margin),
        indicators: d
            .faults
            .iter()
            .map(|f| (f.kind.name().to_string(), f.margin))
            .collect(),
        warnings,
        fs,
        source,
        analysis: Some(Analysis {
            samples: samples.to_vec(),
            pipeline,
            report,
            calibration,
        }),
    })
}

/// For benchmarks: the best of `repeat` wall times (s) of the Rust work of `diagnose` (the
/// dead-sensor check, the record's warnings, `BearingDiagnosis::run`, its report dropped),
/// measured inside this extension, so
/// that `python/benches/bench_python.py` can tell the binding's own cost from the work.
#[pyfunction]
#[pyo3(signature = (x, fs, shaft_hz, bearing, kurtogram = true, repeat = 5))]
pub fn _time_pipeline(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    fs: f64,
    shaft_hz: f64,
    bearing: &Bound<'_, PyAny>,
    kurtogram: bool,
    repeat: usize,
) -> PyResult<f64> {
    let b = bearing::resolve(Some(bearing))?;
    let x = signal(x, "x")?;
    let samples = x.as_slice();
    let mut pipeline = BearingDiagnosis::new(b.kinematics, ShaftSpeed::nominal(shaft_hz));
    pipeline.kurtogram = kurtogram;
    py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeat.max(1) {
            // What `diagnose` runs in Rust: the dead-sensor check, the record's warnings and
            // the pipeline, its report dropped inside the timing as a discarded Python
            // result is.
            let start = std::time::Instant::now();
            if BearingDiagnosis::no_signal(samples).is_none() {
                std::hint::black_box(signal_warnings(samples));
                pipeline.run(samples, fs)?;
            }
            best = best.min(start.elapsed().as_secs_f64());
        }
        Ok(best)
    })
    .map_err(|e: FeatureError| value_error(e))
}

/// Rebuilds a `Diagnosis` from its `--json` document (what pickling keeps): verdict,
/// margin, indicators, warnings and the document itself; no figure.
#[pyfunction]
pub fn _diagnosis_from_json(json: String) -> PyResult<Diagnosis> {
    let v: serde_json::Value = serde_json::from_str(&json).map_err(value_error)?;
    let text = |key: &str| v[key].as_str().unwrap_or_default().to_string();
    let indicators = v["decision"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|f| Some((f["kind"].as_str()?.to_string(), f["margin"].as_f64()?)))
                .collect()
        })
        .unwrap_or_default();
    let warnings = v["warnings"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|w| w.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    Ok(Diagnosis {
        verdict: text("verdict"),
        margin: v["margin"].as_f64(),
        indicators,
        warnings,
        fs: v["sampling_hz"].as_f64().unwrap_or(f64::NAN),
        analysis: None,
        source: text("source"),
        json: OnceLock::from(json),
    })
}
