//! Shaft-speed refinement from the signal.
//!
//! The speed a user gives is nominal: CWRU's stored rpm sits 0.2–0.3 % above the speed its
//! fault lines show, and induction motors slip with load. The shaft's own harmonics k·f_r
//! (unbalance, misalignment, looseness) are in almost every machine's spectrum; the speed
//! whose comb of harmonics 1..K carries the most evidence, measured as in
//! [`crate::methods::envelope`] (bits against a local median floor) on the Hann-windowed
//! amplitude spectrum of the signal, is the estimate. It is called confident when its
//! evidence, less the look-elsewhere cost of the candidates tried, reaches
//! [`SPEED_CONFIDENCE_BITS`]; a caller decides what to do with it ([`crate::pipeline`]
//! reports it and searches the fault lines over the whole given range).

use rustfft::num_complex::Complex64;

use crate::error::FeatureError;
use crate::methods::envelope::{running_median, EnvelopeSpectrum, FLOOR_HALF_WIDTH};

/// Evidence (bits) a shaft-harmonic comb needs to be called confident:
/// 10 bits of surprise per harmonic for the first four harmonics (a random comb reaches it
/// with probability below 2⁻⁴⁰ once the look-elsewhere cost is paid).
pub const SPEED_CONFIDENCE_BITS: f64 = 40.0;

/// Shaft harmonics in the comb.
pub const SPEED_HARMONICS: usize = 8;

/// The outcome of the speed refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SpeedEstimate {
    /// The range searched (Hz).
    pub range_hz: (f64, f64),
    /// The best comb's shaft frequency (Hz).
    pub estimated_hz: f64,
    /// Its evidence (bits, after the look-elsewhere cost).
    pub evidence_bits: f64,
    /// Whether the estimate is confident enough to be used.
    pub confident: bool,
}

/// Searches the shaft frequency in `[low_hz, high_hz]` (see the module documentation).
///
/// # Errors
///
/// Input errors; [`FeatureError::InvalidBand`] for a malformed range or one whose upper end
/// is at or above f_s/2.
pub fn refine_shaft_speed(
    signal: &[f64],
    fs: f64,
    low_hz: f64,
    high_hz: f64,
) -> Result<SpeedEstimate, FeatureError> {
    refine_shaft_speed_with(&mut rustfft::FftPlanner::new(), signal, fs, low_hz, high_hz)
}

/// [`refine_shaft_speed`] with a caller's FFT planner.
///
/// # Errors
///
/// As [`refine_shaft_speed`].
pub fn refine_shaft_speed_with(
    planner: &mut rustfft::FftPlanner<f64>,
    signal: &[f64],
    fs: f64,
    low_hz: f64,
    high_hz: f64,
) -> Result<SpeedEstimate, FeatureError> {
    FeatureError::check_signal(signal, fs, 64)?;
    let n = signal.len();
    if !(low_hz > 0.0 && high_hz >= low_hz && high_hz < fs / 2.0) {
        return Err(FeatureError::InvalidBand { low_hz, high_hz });
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex64> = signal
        .iter()
        .enumerate()
        .map(|(k, &v)| {
            let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos();
            Complex64::new((v - mean) * w, 0.0)
        })
        .collect();
    planner.plan_fft_forward(n).process(&mut buf);
    let resolution = fs / n as f64;
    let harmonics = SPEED_HARMONICS
        .min(((fs / 2.0) / high_hz).floor() as usize)
        .max(1);
    let floor_bins = (FLOOR_HALF_WIDTH).ceil() as usize;
    let keep =
        (((harmonics as f64 + 1.0) * high_hz / resolution).ceil() as usize + 1).min(n / 2 + 1);
    let reach = (keep + floor_bins).min(n / 2 + 1);
    let values: Vec<f64> = buf[..reach].iter().map(|c| c.norm()).collect();
    let floor = running_median(&values, floor_bins, keep, 1);
    let spectrum = EnvelopeSpectrum {
        band_hz: (0.0, fs / 2.0),
        step_hz: resolution,
        resolution_hz: resolution,
        values: values[..keep].to_vec(),
        floor,
    };
    // The Hann window's main lobe is two bins wide: windows of ±1 bin around each harmonic.
    let step = 0.5 * resolution / harmonics as f64;
    let count = ((high_hz - low_hz) / step).ceil() as usize + 1;
    let mut best = (low_hz, f64::NEG_INFINITY);
    for i in 0..count {
        let f = (low_hz + i as f64 * step).min(high_hz);
        let s: f64 = (1..=harmonics)
            .filter_map(|k| spectrum.measure(k as f64 * f, resolution, &[]))
            .map(|m| m.bits.max(0.0))
            .sum();
        if s > best.1 {
            best = (f, s);
        }
    }
    let independent = ((high_hz - low_hz) / (resolution / harmonics as f64)).max(1.0);
    let evidence = (best.1 - independent.log2()).max(0.0);
    Ok(SpeedEstimate {
        range_hz: (low_hz, high_hz),
        estimated_hz: best.0,
        evidence_bits: evidence,
        confident: evidence >= SPEED_CONFIDENCE_BITS,
    })
}
