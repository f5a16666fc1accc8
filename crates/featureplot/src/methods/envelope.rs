//! The squared envelope spectrum of a band and the fault-line evidence read from it
//! (Randall & Antoni, "Rolling element bearing diagnostics — a tutorial", MSSP 25, 2011).
//!
//! A localized fault strikes once per fault period; each strike rings a resonance. The
//! squared envelope |a(t)|² of the band around that resonance (a the analytic signal of the
//! band) is a pulse train at the fault frequency, so its spectrum has lines at the fault
//! frequency's harmonics, with sidebands where the strikes are modulated (inner race: the
//! shaft carries the fault through the load zone, ± f_r; ball: the cage carries the ball,
//! ± FTF).
//!
//! # How a line is scored
//!
//! Each line is measured against a *local noise floor*: the median of the spectrum within
//! ±25 frequency resolutions (f_s/N) of it. Where the envelope is noise, the spectrum's
//! magnitude is Rayleigh distributed, and a bin exceeds r times its median with
//! probability 2^(−r²); a line of ratio r therefore carries r² bits of evidence, less
//! log₂ k for the k independent bins of its search window (the look-elsewhere effect).
//! [`LineEvidence::bits`] is that number; a fault's score ([`FaultEvidence::score`]) is the
//! weighted sum of its lines' positive bits at the best fundamental inside the search range,
//! less log₂ of the number of independent fundamentals tried.

use rustfft::num_complex::Complex64;

use crate::diagnosis::FaultKind;
use crate::error::FeatureError;
use crate::preprocess::FftPair;
use crate::spectral::analytic_band;

/// Half-width of the local noise floor's window, in frequency resolutions f_s/N.
pub const FLOOR_HALF_WIDTH: f64 = 25.0;

/// Relative half-width of a line's search window (speed fluctuation within the record);
/// at least one frequency resolution.
pub const LINE_TOLERANCE: f64 = 0.002;

/// A squared envelope spectrum with its local noise floor.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct EnvelopeSpectrum {
    /// The demodulated band (Hz).
    pub band_hz: (f64, f64),
    /// Bin spacing (Hz), after zero padding.
    pub step_hz: f64,
    /// Frequency resolution f_s/N of the record (Hz).
    pub resolution_hz: f64,
    /// |FFT(|a|² − mean)|/N at k·step_hz.
    pub values: Vec<f64>,
    /// Local median of `values` (the noise floor).
    pub floor: Vec<f64>,
}

impl EnvelopeSpectrum {
    /// The frequency of bin `k` (Hz).
    pub fn frequency_hz(&self, k: usize) -> f64 {
        k as f64 * self.step_hz
    }

    /// The highest frequency held (Hz).
    pub fn max_hz(&self) -> f64 {
        self.values.len().saturating_sub(1) as f64 * self.step_hz
    }

    /// Measures the line nearest `expected_hz` within ±`half_width_hz`, skipping bins inside
    /// the `excluded` intervals (Hz). `None` when the window holds no usable bin.
    pub fn measure(
        &self,
        expected_hz: f64,
        half_width_hz: f64,
        excluded: &[(f64, f64)],
    ) -> Option<LineMeasurement> {
        let lo = ((expected_hz - half_width_hz) / self.step_hz)
            .ceil()
            .max(1.0) as usize;
        let hi = ((expected_hz + half_width_hz) / self.step_hz).floor() as usize;
        let hi = hi.min(self.values.len().saturating_sub(1));
        if hi < lo {
            // A window narrower than a bin: the nearest bin.
            let k = (expected_hz / self.step_hz).round() as usize;
            if k == 0 || k >= self.values.len() {
                return None;
            }
            return self.line_at(k, expected_hz, half_width_hz, excluded);
        }
        let mut best: Option<usize> = None;
        for k in lo..=hi {
            let f = self.frequency_hz(k);
            if excluded.iter().any(|&(a, b)| f >= a && f <= b) {
                continue;
            }
            if best.is_none_or(|b| self.values[k] > self.values[b]) {
                best = Some(k);
            }
        }
        best.and_then(|k| self.line_at(k, expected_hz, half_width_hz, &[]))
    }

    fn line_at(
        &self,
        k: usize,
        expected_hz: f64,
        half_width_hz: f64,
        excluded: &[(f64, f64)],
    ) -> Option<LineMeasurement> {
        let f = self.frequency_hz(k);
        if excluded.iter().any(|&(a, b)| f >= a && f <= b) {
            return None;
        }
        let floor = self.floor[k];
        let ratio = if floor > 0.0 {
            self.values[k] / floor
        } else {
            0.0
        };
        let independent = (2.0 * half_width_hz / self.resolution_hz).max(1.0);
        Some(LineMeasurement {
            expected_hz,
            found_hz: f,
            amplitude: self.values[k],
            floor,
            bits: ratio * ratio - independent.log2(),
        })
    }
}

/// One measured line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LineMeasurement {
    /// Where the line was expected (Hz).
    pub expected_hz: f64,
    /// Where the window's peak lies (Hz).
    pub found_hz: f64,
    /// Peak amplitude (the spectrum's units).
    pub amplitude: f64,
    /// Local noise floor at the peak (median).
    pub floor: f64,
    /// Evidence in bits: (amplitude/floor)² − log₂(independent bins searched).
    pub bits: f64,
}

/// The squared envelope spectrum of `signal` band-passed to `band_hz` (FFT band-pass with
/// raised-cosine edges 5 % of the band wide, analytic signal by zeroing the negative
/// frequencies), |a|² with its mean removed, zero-padded so that the bins are at most
/// 0.25 Hz apart (padding at most 8×), magnitude divided by N, up to `max_hz`; with its local
/// noise floor.
///
/// # Errors
///
/// Input errors, [`FeatureError::InvalidBand`] for a malformed band or one above f_s/2,
/// [`FeatureError::SignalTooShort`] below 64 samples.
pub fn squared_envelope(
    signal: &[f64],
    fs: f64,
    band_hz: (f64, f64),
    max_hz: f64,
) -> Result<EnvelopeSpectrum, FeatureError> {
    FeatureError::check_signal(signal, fs, 64)?;
    let n = signal.len();
    let nyquist = fs / 2.0;
    let (lo, hi) = band_hz;
    if !(lo >= 0.0 && hi > lo && lo < nyquist && hi.is_finite()) {
        return Err(FeatureError::InvalidBand {
            low_hz: lo,
            high_hz: hi,
        });
    }
    let hi = hi.min(nyquist);
    let spec = analytic_band(signal, fs, lo, hi, &FftPair::new(n));
    let resolution = fs / n as f64;
    let mut pad = 1usize;
    while pad < 8 && resolution / pad as f64 > 0.25 {
        pad *= 2;
    }
    let m = n * pad;
    let mean = spec.iter().map(|c| c.norm_sqr()).sum::<f64>() / n as f64;
    let mut env = vec![Complex64::new(0.0, 0.0); m];
    for (e, c) in env.iter_mut().zip(&spec) {
        *e = Complex64::new(c.norm_sqr() - mean, 0.0);
    }
    let mut planner = rustfft::FftPlanner::new();
    planner.plan_fft_forward(m).process(&mut env);
    let step = fs / m as f64;
    let floor_bins = (FLOOR_HALF_WIDTH * resolution / step).ceil() as usize;
    let keep = (((max_hz.min(nyquist)) / step).ceil() as usize + 1).min(m / 2 + 1);
    let reach = (keep + floor_bins).min(m / 2 + 1);
    let all: Vec<f64> = env[..reach].iter().map(|c| c.norm() / n as f64).collect();
    let floor = running_median(&all, floor_bins, keep);
    Ok(EnvelopeSpectrum {
        band_hz: (lo, hi),
        step_hz: step,
        resolution_hz: resolution,
        values: all[..keep].to_vec(),
        floor,
    })
}

/// The median of `v[k − w ..= k + w]` (clipped to the data, bin 0 left out) for k < `count`.
pub(crate) fn running_median(v: &[f64], w: usize, count: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(count);
    let mut buf = Vec::with_capacity(2 * w + 1);
    for k in 0..count {
        let a = k.saturating_sub(w).max(1);
        let b = (k + w).min(v.len() - 1);
        buf.clear();
        if a <= b {
            buf.extend_from_slice(&v[a..=b]);
        } else {
            buf.push(v[k]);
        }
        let mid = buf.len() / 2;
        let (_, m, _) = buf.select_nth_unstable_by(mid, f64::total_cmp);
        out.push(*m);
    }
    out
}

/// Where a line of a fault's comb sits relative to the harmonic h·f.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LineOffset {
    /// The harmonic itself.
    Harmonic,
    /// h·f − f_r (inner race: shaft modulation).
    MinusShaft,
    /// h·f + f_r.
    PlusShaft,
    /// h·f − FTF (ball: cage modulation).
    MinusCage,
    /// h·f + FTF.
    PlusCage,
    /// f/2: the ball spin frequency (a ball fault striking one race harder).
    Half,
}

/// A line of a fault's comb: harmonic number, offset and weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CombLine {
    /// Harmonic h of the fault frequency.
    pub harmonic: u32,
    /// Offset from the harmonic.
    pub offset: LineOffset,
    /// Weight of its bits in the fault's score.
    pub weight: f64,
}

const fn line(harmonic: u32, offset: LineOffset, weight: f64) -> CombLine {
    CombLine {
        harmonic,
        offset,
        weight,
    }
}

/// The lines physics predicts for each fault (harmonics 1–3; inner race with ± f_r
/// sidebands, ball with ± FTF sidebands and the ball spin frequency BSF = f/2; outer race on
/// a stationary load without sidebands). Sidebands weigh half a harmonic.
pub fn fault_comb(kind: FaultKind) -> &'static [CombLine] {
    use LineOffset::*;
    const OUTER: [CombLine; 3] = [
        line(1, Harmonic, 1.0),
        line(2, Harmonic, 1.0),
        line(3, Harmonic, 1.0),
    ];
    const INNER: [CombLine; 9] = [
        line(1, Harmonic, 1.0),
        line(1, MinusShaft, 0.5),
        line(1, PlusShaft, 0.5),
        line(2, Harmonic, 1.0),
        line(2, MinusShaft, 0.5),
        line(2, PlusShaft, 0.5),
        line(3, Harmonic, 1.0),
        line(3, MinusShaft, 0.5),
        line(3, PlusShaft, 0.5),
    ];
    const BALL: [CombLine; 10] = [
        line(1, Harmonic, 1.0),
        line(1, MinusCage, 0.5),
        line(1, PlusCage, 0.5),
        line(2, Harmonic, 1.0),
        line(2, MinusCage, 0.5),
        line(2, PlusCage, 0.5),
        line(3, Harmonic, 1.0),
        line(3, MinusCage, 0.5),
        line(3, PlusCage, 0.5),
        line(1, Half, 0.5),
    ];
    match kind {
        FaultKind::OuterRace => &OUTER,
        FaultKind::InnerRace => &INNER,
        FaultKind::Ball => &BALL,
    }
}

/// The frequency of a comb line for the fundamental `f` (Hz), shaft `fr` and cage `ftf`.
pub fn line_frequency(l: &CombLine, f: f64, fr: f64, ftf: f64) -> f64 {
    let h = l.harmonic as f64 * f;
    match l.offset {
        LineOffset::Harmonic => h,
        LineOffset::MinusShaft => h - fr,
        LineOffset::PlusShaft => h + fr,
        LineOffset::MinusCage => h - ftf,
        LineOffset::PlusCage => h + ftf,
        LineOffset::Half => 0.5 * f,
    }
}

/// The search window's half-width of a line at `f_hz` (Hz).
pub fn line_half_width(spectrum: &EnvelopeSpectrum, f_hz: f64) -> f64 {
    (LINE_TOLERANCE * f_hz).max(spectrum.resolution_hz)
}

/// One line of a fault's evidence.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LineEvidence {
    /// Harmonic number.
    pub harmonic: u32,
    /// Offset from the harmonic.
    pub offset: LineOffset,
    /// The measurement (`None` when the line lies beyond the spectrum or was excluded).
    pub line: Option<LineMeasurement>,
}

impl LineEvidence {
    /// The line's bits (0 when not measured).
    pub fn bits(&self) -> f64 {
        self.line.map_or(0.0, |l| l.bits)
    }
}

/// The evidence of one fault in one spectrum.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FaultEvidence {
    /// The fault.
    pub kind: FaultKind,
    /// Score in bits (see the module documentation), ≥ 0.
    pub score: f64,
    /// The fundamental where the score is largest (Hz).
    pub fundamental_hz: f64,
    /// The comb's lines at that fundamental.
    pub lines: Vec<LineEvidence>,
}

/// What a fault's comb needs besides the spectrum: the search range of its fundamental and
/// the ratios of the shaft and cage frequencies to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CombSearch {
    /// The fault.
    pub kind: FaultKind,
    /// Lowest and highest fundamental tried (Hz).
    pub fundamental_hz: (f64, f64),
    /// f_r / f (the shaft frequency as a fraction of the fault frequency).
    pub shaft_ratio: f64,
    /// FTF / f.
    pub cage_ratio: f64,
}

/// The best-scoring fundamental of `search` in `spectrum`, with the lines there; bins inside
/// `excluded` (Hz intervals) are not used.
pub fn score_fault(
    spectrum: &EnvelopeSpectrum,
    search: &CombSearch,
    excluded: &[(f64, f64)],
) -> FaultEvidence {
    let comb = fault_comb(search.kind);
    let (lo, hi) = search.fundamental_hz;
    let step = 0.5 * (LINE_TOLERANCE * lo).max(spectrum.resolution_hz / 3.0);
    let count = ((hi - lo) / step).ceil() as usize + 1;
    let independent = ((hi - lo) / (spectrum.resolution_hz / 3.0)).max(1.0);
    let score_at = |f: f64| -> (f64, Vec<LineEvidence>) {
        let fr = search.shaft_ratio * f;
        let ftf = search.cage_ratio * f;
        let mut total = 0.0;
        let mut lines = Vec::with_capacity(comb.len());
        for l in comb {
            let fl = line_frequency(l, f, fr, ftf);
            let m = if fl > 0.0 && fl < spectrum.max_hz() {
                spectrum.measure(fl, line_half_width(spectrum, fl), excluded)
            } else {
                None
            };
            if let Some(m) = m {
                total += l.weight * m.bits.max(0.0);
            }
            lines.push(LineEvidence {
                harmonic: l.harmonic,
                offset: l.offset,
                line: m,
            });
        }
        (total, lines)
    };
    let mut best_f = lo;
    let mut best_s = f64::NEG_INFINITY;
    for i in 0..count {
        let f = (lo + i as f64 * step).min(hi);
        let (s, _) = score_at(f);
        if s > best_s {
            best_s = s;
            best_f = f;
        }
    }
    let (s, lines) = score_at(best_f);
    FaultEvidence {
        kind: search.kind,
        score: (s - independent.log2()).max(0.0),
        fundamental_hz: best_f,
        lines,
    }
}

/// The frequency intervals (Hz) a fault's lines occupy at `fundamental_hz`: harmonics 1–5
/// with ± 1 and ± 2 shaft-frequency sidebands (real loads modulate every fault with the
/// shaft, through unbalance and misalignment), the ball's ± FTF sidebands and BSF: what a
/// stronger fault explains and a weaker one may not use. The fault frequency fixes the
/// harmonics, but the shaft frequency behind a sideband is known only within the rolling
/// elements' `slip` (the fault frequency is f_r × order × (1 ± slip)), so an m-th sideband's
/// interval is widened by m × slip × f_r.
pub fn explained_intervals(
    spectrum: &EnvelopeSpectrum,
    search: &CombSearch,
    fundamental_hz: f64,
    slip: f64,
) -> Vec<(f64, f64)> {
    let fr = search.shaft_ratio * fundamental_hz;
    let ftf = search.cage_ratio * fundamental_hz;
    let mut centres: Vec<(f64, f64)> = Vec::new();
    for h in 1..=5u32 {
        let base = h as f64 * fundamental_hz;
        for m in -2i32..=2 {
            centres.push((base + m as f64 * fr, m.unsigned_abs() as f64 * slip * fr));
        }
        if search.kind == FaultKind::Ball {
            centres.push((base - ftf, slip * ftf));
            centres.push((base + ftf, slip * ftf));
        }
    }
    if search.kind == FaultKind::Ball {
        centres.push((0.5 * fundamental_hz, 0.0));
    }
    centres
        .into_iter()
        .filter(|&(f, _)| f > 0.0)
        .map(|(f, extra)| {
            let w = line_half_width(spectrum, f) + extra;
            (f - w, f + w)
        })
        .collect()
}
