//! Shaft-speed refinement from the signal.
//!
//! The speed a user gives is nominal: CWRU's stored rpm sits 0.2–0.3 % above the speed its
//! fault lines show, and induction motors slip with load. The shaft's own harmonics k·f_r
//! (unbalance, misalignment, looseness) are in almost every machine's spectrum; the speed
//! whose comb of harmonics 1..K carries the most evidence, measured as in
//! [`crate::methods::envelope`] (bits against a local median floor) on the Hann-windowed
//! amplitude spectrum of the signal, is the estimate.
//!
//! What identifies the shaft is the comb's *regularity*, many harmonics present, not the
//! strength of a few lines: each harmonic adds at most [`SPEED_LINE_CAP_BITS`]. Without
//! that cap one strong non-shaft line decides: the CWRU recordings carry lines of
//! thousands of bits at 5.41 f_r ± f_r and near 120 Hz (electrical), and the uncapped comb
//! locked on 23.9, 26.9 or 47.9 Hz instead of 29.9 Hz whenever the range allowed it, and
//! 1.1 % low within 1700–1850 rpm (docs/REPRODUCTION.md, `cwru_tacholess`). A comb must
//! also have its first harmonic (every rotor's residual unbalance puts a line at 1 × f_r);
//! among combs whose harmonics all reach the cap the one with the stronger first harmonic
//! wins; and the octave is checked: the best comb within 1 % of f/2 or f/3, with its own
//! first harmonic and lines between f's harmonics, is the shaft, f its multiple (on a
//! four-pole motor at 60 Hz the shaft turns just below 30 Hz, beside the mains harmonics
//! k · 60 Hz).
//!
//! The estimate is called confident when its evidence, less the look-elsewhere cost of the
//! candidates tried, reaches [`SPEED_CONFIDENCE_BITS`] (at least four harmonics at the
//! cap); a caller decides what to do with it ([`crate::pipeline`] reports it, and with
//! only a speed range given searches the fault lines around a confident estimate).

use rustfft::num_complex::Complex64;

use crate::error::FeatureError;
use crate::methods::envelope::{running_median, EnvelopeSpectrum, FLOOR_HALF_WIDTH};

/// Evidence (bits) a shaft-harmonic comb needs to be called confident:
/// [`SPEED_LINE_CAP_BITS`] for each of four harmonics (a random comb reaches it with
/// probability below 2⁻⁴⁰ once the look-elsewhere cost is paid).
pub const SPEED_CONFIDENCE_BITS: f64 = 40.0;

/// The most evidence one harmonic adds to a speed candidate (bits): a line this clear
/// (a chance of 2⁻¹⁰ in its window under noise) is present; a stronger one is no more
/// present, and letting it count more hands the estimate to whichever candidate's comb
/// meets the strongest non-shaft lines.
pub const SPEED_LINE_CAP_BITS: f64 = 10.0;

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
    let [e] = refine_shaft_speeds_with(planner, signal, fs, [(low_hz, high_hz)])?;
    Ok(e)
}

/// [`refine_shaft_speed`] over several ranges `(low_hz, high_hz)` of one signal, its
/// spectrum computed once.
///
/// # Errors
///
/// As [`refine_shaft_speed`], for any of the ranges.
pub fn refine_shaft_speeds_with<const R: usize>(
    planner: &mut rustfft::FftPlanner<f64>,
    signal: &[f64],
    fs: f64,
    ranges: [(f64, f64); R],
) -> Result<[SpeedEstimate; R], FeatureError> {
    FeatureError::check_signal(signal, fs, 64)?;
    let n = signal.len();
    for &(low_hz, high_hz) in &ranges {
        if !(low_hz > 0.0 && high_hz >= low_hz && high_hz < fs / 2.0) {
            return Err(FeatureError::InvalidBand { low_hz, high_hz });
        }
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
    let harmonics_of = |high_hz: f64| {
        SPEED_HARMONICS
            .min(((fs / 2.0) / high_hz).floor() as usize)
            .max(1)
    };
    let floor_bins = (FLOOR_HALF_WIDTH).ceil() as usize;
    let keep = ranges
        .iter()
        .map(|&(_, high_hz)| {
            ((harmonics_of(high_hz) as f64 + 1.0) * high_hz / resolution).ceil() as usize + 1
        })
        .max()
        .unwrap_or(1)
        .min(n / 2 + 1);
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
    Ok(ranges.map(|(low_hz, high_hz)| estimate(&spectrum, low_hz, high_hz, harmonics_of(high_hz))))
}

/// The estimate over `[low_hz, high_hz]` from the amplitude spectrum, with `harmonics`
/// harmonics per comb.
fn estimate(
    spectrum: &EnvelopeSpectrum,
    low_hz: f64,
    high_hz: f64,
    harmonics: usize,
) -> SpeedEstimate {
    let resolution = spectrum.resolution_hz;
    // The Hann window's main lobe is two bins wide: windows of ±1 bin around each harmonic.
    let comb = |f: f64| {
        let mut c = Comb {
            hz: f,
            capped: [0.0; SPEED_HARMONICS],
            first_raw: 0.0,
        };
        for k in 1..=harmonics {
            let bits = spectrum
                .measure(k as f64 * f, resolution, &[])
                .map_or(0.0, |m| m.bits.max(0.0));
            c.capped[k - 1] = bits.min(SPEED_LINE_CAP_BITS);
            if k == 1 {
                c.first_raw = bits;
            }
        }
        c
    };
    let step = 0.5 * resolution / harmonics as f64;
    // The best comb over the grid from `lo` to `hi`: the middle of the first run of
    // candidates with the best key (near the true speed every harmonic's window holds the
    // same line, over a plateau 2 bins / K wide).
    let scan = |lo: f64, hi: f64| {
        let count = ((hi - lo) / step).ceil() as usize + 1;
        let at = |i: usize| (lo + i as f64 * step).min(hi);
        // The best key, where its first run starts, how long that run is, and whether it
        // is still running.
        let mut top = (false, f64::NEG_INFINITY, f64::NEG_INFINITY);
        let (mut first, mut run, mut open) = (0usize, 0usize, false);
        for i in 0..count {
            let key = comb(at(i)).key();
            if key > top {
                (top, first, run, open) = (key, i, 1, true);
            } else if open && key == top {
                run += 1;
            } else {
                open = false;
            }
        }
        comb((at(first) + 0.5 * (run.max(1) - 1) as f64 * step).min(hi))
    };
    // A shaft whose first harmonic lies within two resolutions of DC, in the skirt of the
    // mean's leakage, cannot be told from it: such speeds are not candidates.
    let lowest = low_hz.max(2.0 * resolution);
    if lowest > high_hz {
        return SpeedEstimate {
            range_hz: (low_hz, high_hz),
            estimated_hz: 0.5 * (low_hz + high_hz),
            evidence_bits: 0.0,
            confident: false,
        };
    }
    let mut best = scan(lowest, high_hz);
    // The octave: the best comb within 1 % of f/m is the shaft, f its m-th harmonic (or a
    // comb of other lines near it, such as the mains harmonics k · 60 Hz beside a
    // four-pole motor's 2 f_r), when it has its own first harmonic and, on average, half
    // the cap on its harmonics between f's.
    while best.has_first() {
        let lower = [2usize, 3].into_iter().find_map(|m| {
            let centre = best.hz / m as f64;
            let (lo, hi) = ((centre * 0.99).max(lowest), (centre * 1.01).min(high_hz));
            if lo > hi {
                return None;
            }
            let c = scan(lo, hi);
            let (sum, count) = (1..=harmonics)
                .filter(|k| k % m != 0)
                .fold((0.0, 0usize), |(s, n), k| (s + c.capped[k - 1], n + 1));
            let mean = sum / count as f64;
            (c.has_first() && mean >= 0.5 * SPEED_LINE_CAP_BITS).then_some(c)
        });
        let Some(c) = lower else { break };
        best = c;
    }
    let independent = ((high_hz - lowest) / (resolution / harmonics as f64)).max(1.0);
    let evidence = (best.capped_sum() - independent.log2()).max(0.0);
    SpeedEstimate {
        range_hz: (low_hz, high_hz),
        estimated_hz: best.hz,
        evidence_bits: evidence,
        confident: best.has_first() && evidence >= SPEED_CONFIDENCE_BITS,
    }
}

/// One speed candidate's comb of shaft harmonics.
struct Comb {
    /// The candidate (Hz).
    hz: f64,
    /// Each harmonic's evidence (bits), capped at [`SPEED_LINE_CAP_BITS`] (0 beyond the
    /// harmonics the range allows).
    capped: [f64; SPEED_HARMONICS],
    /// The first harmonic's evidence uncapped (bits): the tie-break between candidates whose
    /// harmonics all reach the cap. The unbalance line 1 × f_r is the strongest of a shaft's
    /// comb on most machines, while a comb that fits the electrical lines (on the CWRU rig,
    /// 23.9 Hz: 5 × 23.9 ≈ 120 Hz, 7 × 23.9 ≈ 167.5 Hz, 8 × 23.9 ≈ 191.7 Hz) has at its
    /// first harmonic a line of no such strength.
    first_raw: f64,
}

impl Comb {
    /// Whether the first harmonic is a line (every rotor's residual unbalance puts one at
    /// 1 × f_r).
    fn has_first(&self) -> bool {
        self.capped[0] >= SPEED_LINE_CAP_BITS
    }

    fn capped_sum(&self) -> f64 {
        self.capped.iter().sum()
    }

    /// The order of candidates: a first harmonic, then the capped evidence, then the first
    /// harmonic's uncapped evidence.
    fn key(&self) -> (bool, f64, f64) {
        (self.has_first(), self.capped_sum(), self.first_raw)
    }
}
