//! Signal methods on arrays: feature plot, preprocessing, Welch PSD, squared envelope
//! spectrum, fast kurtogram, spectral kurtosis.

use machdiag::featureplot::methods::kurtogram as kg;
use machdiag::featureplot::spectral::{squared_envelope_spectrum, welch_psd};
use machdiag::featureplot::{feature_plot as fp, Feature, FeatureSet, Preprocessing, SegmentRange};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{signal, value_error};

/// Two arrays, as SciPy returns `(f, values)`.
type Pair<'py> = PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)>;

/// `feature=`: one name, a list of names, or `"all"` (the ten features).
fn feature_set(feature: &Bound<'_, PyAny>) -> PyResult<FeatureSet> {
    let parse = |name: &str| {
        Feature::from_name(name).ok_or_else(|| {
            value_error(format!(
                "unknown feature '{name}' ({})",
                Feature::ALL.map(Feature::name).join(", ")
            ))
        })
    };
    if let Ok(name) = feature.extract::<String>() {
        if name.eq_ignore_ascii_case("all") {
            return Ok(FeatureSet::all());
        }
        return Ok(parse(&name)?.into());
    }
    let names: Vec<String> = feature.extract().map_err(|_| {
        PyTypeError::new_err("feature must be a feature name, a list of names, or \"all\"")
    })?;
    if names.is_empty() {
        return Err(value_error("feature: give at least one feature name"));
    }
    names.iter().map(|n| parse(n)).collect()
}

/// The feature plot of `x` as given (no rectification or other preprocessing: see
/// `preprocess`): for every segment size n from `n_min` to `n_max` (default N/2) the
/// signal is averaged over its ⌊N/n⌋ consecutive segments of n samples and the feature of
/// that average computed. `band_hz=(lo, hi)` instead selects every n with f_s/n in the band.
///
/// Returns a dict of arrays: `n` (segment sizes, ascending), `frequency_hz` (f_s/n),
/// `time_s` (n/f_s) and one array per feature (`shape_factor`, ...).
#[pyfunction]
#[pyo3(signature = (x, fs, feature = None, n_min = 2, n_max = None, band_hz = None))]
pub fn feature_plot<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    feature: Option<&Bound<'py, PyAny>>,
    n_min: usize,
    n_max: Option<usize>,
    band_hz: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let set = match feature {
        Some(f) => feature_set(f)?,
        None => Feature::ShapeFactor.into(),
    };
    let x = signal(x, "x")?;
    let samples = x.as_slice();
    let range = match band_hz {
        Some((low_hz, high_hz)) => SegmentRange::Band { low_hz, high_hz },
        None => SegmentRange::Samples {
            min: n_min,
            max: n_max.unwrap_or(samples.len() / 2),
        },
    };
    let plot = py
        .detach(|| fp(samples, fs, range, set))
        .map_err(value_error)?;
    let out = PyDict::new(py);
    let n: Vec<i64> = plot.segment_sizes().iter().map(|&n| n as i64).collect();
    out.set_item("n", PyArray1::from_vec(py, n))?;
    out.set_item(
        "frequency_hz",
        PyArray1::from_vec(py, plot.frequencies_hz()),
    )?;
    out.set_item("time_s", PyArray1::from_vec(py, plot.times_s()))?;
    for &f in plot.features() {
        if let Some(v) = plot.values(f) {
            out.set_item(f.name(), PyArray1::from_slice(py, v))?;
        }
    }
    Ok(out)
}

/// The dissertation's preprocessing, in this order: decimation by an integer `decimate`
/// (Kaiser-windowed FIR anti-alias filter), cepstral prewhitening (`whiten`; the record's
/// first and last 1 % tapered first, so that its wrap leaves no impulse), FFT band-pass
/// `band_hz=(lo, hi)`, `derivative` backward differences × f_s (0, 1 or 2), mean removal,
/// rectification |x|. Returns `(y, fs_out)`; the defaults give |x − mean(x)|.
#[pyfunction]
#[pyo3(signature = (x, fs, *, decimate = 1, whiten = false, band_hz = None, derivative = 0, remove_mean = true, rectify = true))]
pub fn preprocess<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    decimate: usize,
    whiten: bool,
    band_hz: Option<(f64, f64)>,
    derivative: u8,
    remove_mean: bool,
    rectify: bool,
) -> PyResult<(Bound<'py, PyArray1<f64>>, f64)> {
    let mut p = Preprocessing::default()
        .with_decimation(decimate)
        .and_then(|p| p.with_derivative(derivative))
        .map_err(value_error)?
        .with_whitening(whiten);
    if let Some((lo, hi)) = band_hz {
        p = p.with_band_pass(lo, hi).map_err(value_error)?;
    }
    p.remove_mean = remove_mean;
    p.rectify = rectify;
    let x = signal(x, "x")?;
    let samples = x.as_slice();
    let (y, fs_out) = py.detach(|| p.apply(samples, fs)).map_err(value_error)?;
    Ok((PyArray1::from_vec(py, y), fs_out))
}

/// Welch's PSD (units²/Hz) as `scipy.signal.welch(x, fs, window="hann", nperseg=nperseg)`
/// computes it: periodic Hann segments, 50 % overlap, each detrended by its mean,
/// one-sided. Returns `(f, psd)`.
#[pyfunction]
#[pyo3(signature = (x, fs, nperseg = 256))]
pub fn welch<'py>(py: Python<'py>, x: &Bound<'py, PyAny>, fs: f64, nperseg: usize) -> Pair<'py> {
    let x = signal(x, "x")?;
    let samples = x.as_slice();
    let s = py
        .detach(|| welch_psd(samples, fs, nperseg))
        .map_err(value_error)?;
    Ok((
        PyArray1::from_vec(py, s.frequencies_hz),
        PyArray1::from_vec(py, s.values),
    ))
}

/// The squared envelope spectrum of `x` band-passed to `band_hz=(lo, hi)` (default the
/// whole band): FFT band-pass with raised-cosine edges 5 % of the band wide, analytic
/// signal, |a|² less its mean, |FFT|/N at k·f_s/N up to `max_hz` (default f_s/2). Returns
/// `(f, ses)` in the signal's units squared.
#[pyfunction]
#[pyo3(signature = (x, fs, band_hz = None, max_hz = None))]
pub fn envelope_spectrum<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    band_hz: Option<(f64, f64)>,
    max_hz: Option<f64>,
) -> Pair<'py> {
    let x = signal(x, "x")?;
    let samples = x.as_slice();
    let (lo, hi) = band_hz.unwrap_or((0.0, fs / 2.0));
    let max_hz = max_hz.unwrap_or(fs / 2.0);
    let s = py
        .detach(|| squared_envelope_spectrum(samples, fs, lo, hi, max_hz))
        .map_err(value_error)?;
    Ok((
        PyArray1::from_vec(py, s.frequencies_hz),
        PyArray1::from_vec(py, s.values),
    ))
}

/// The fast kurtogram (Antoni 2007, the 1/3-binary filter-bank tree) down to `levels`
/// (default log₂(N) − 7): the kurtosis of each band's complex envelope.
///
/// Returns a dict: `level` (array, 0, 1, 1.6, 2, ...), `bandwidth_hz` (array),
/// `kurtosis` (2-D array, one row per level, padded with NaN beyond that level's
/// 2^level bands), `center_hz` (2-D, likewise), and `best`: the band of largest kurtosis
/// (`center_hz`, `bandwidth_hz`, `level`, `kurtosis`, like MATLAB `kurtogram`'s fc and BW).
#[pyfunction]
#[pyo3(signature = (x, fs, levels = None))]
pub fn kurtogram<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    levels: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let x = signal(x, "x")?;
    let samples = x.as_slice();
    let levels = levels.unwrap_or_else(|| kg::max_level(samples.len()));
    let k = py
        .detach(|| kg::kurtogram(samples, fs, levels))
        .map_err(value_error)?;
    let width = k.levels.iter().map(|r| r.kurtosis.len()).max().unwrap_or(0);
    let pad = |row: Vec<f64>| {
        let mut r = row;
        r.resize(width, f64::NAN);
        r
    };
    let kurt: Vec<Vec<f64>> = k.levels.iter().map(|r| pad(r.kurtosis.clone())).collect();
    let centres: Vec<Vec<f64>> = k
        .levels
        .iter()
        .map(|r| pad((0..r.kurtosis.len()).map(|i| r.center_hz(i)).collect()))
        .collect();
    let out = PyDict::new(py);
    out.set_item(
        "level",
        PyArray1::from_vec(py, k.levels.iter().map(|r| r.level).collect()),
    )?;
    out.set_item(
        "bandwidth_hz",
        PyArray1::from_vec(py, k.levels.iter().map(|r| r.bandwidth_hz).collect()),
    )?;
    out.set_item(
        "kurtosis",
        PyArray2::from_vec2(py, &kurt).map_err(value_error)?,
    )?;
    out.set_item(
        "center_hz",
        PyArray2::from_vec2(py, &centres).map_err(value_error)?,
    )?;
    match k.best(0.0) {
        Some(b) => {
            let best = PyDict::new(py);
            best.set_item("center_hz", b.center_hz)?;
            best.set_item("bandwidth_hz", b.bandwidth_hz)?;
            best.set_item("level", b.level)?;
            best.set_item("kurtosis", b.kurtosis)?;
            out.set_item("best", best)?;
        }
        None => out.set_item("best", py.None())?,
    }
    Ok(out)
}

/// Spectral kurtosis by the short-time Fourier transform: periodic Hann windows of
/// `nperseg` samples, hop nperseg/4, SK(f) = ⟨|X|⁴⟩/⟨|X|²⟩² − 2. Returns `(f, sk)`.
#[pyfunction]
#[pyo3(signature = (x, fs, nperseg = 256))]
pub fn spectral_kurtosis<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    nperseg: usize,
) -> Pair<'py> {
    let x = signal(x, "x")?;
    let samples = x.as_slice();
    let (f, sk) = py
        .detach(|| kg::spectral_kurtosis_stft(samples, fs, nperseg))
        .map_err(value_error)?;
    Ok((PyArray1::from_vec(py, f), PyArray1::from_vec(py, sk)))
}
