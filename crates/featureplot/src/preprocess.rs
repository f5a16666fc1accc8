//! Preprocessing before the feature plot: decimation with an anti-alias filter, cepstral
//! pre-whitening, an optional band-pass, derivatives (for rough-surface faults), mean
//! removal and rectification.
//!
//! Averaging a raw vibration signal cancels it (its mean is near zero), so the default is
//! to remove the mean and rectify, |x − x̄| (the dissertation's plot). The order of
//! operations is fixed: decimate → whiten → band-pass → derivative → remove mean → rectify.
//!
//! # Why whitening
//!
//! A discrete line at f_l (a shaft harmonic, a gear mesh, an electrical component) makes
//! |x| periodic with 1/(2 f_l), and segment averaging is then coherent at every
//! n = k/(2 f_l): the rectified line puts a comb of full-strength peaks at 2 f_l / k into
//! the frequency feature plot, and some tooth of that comb falls into any fault region.
//! Cepstral pre-whitening, X(f) → X(f)/|X(f)| (Borghesani et al., MSSP 36, 2013), flattens
//! the magnitude spectrum, so a line keeps only its own bin, while bearing impulses, whose
//! information is in the phase alignment across frequencies, remain impulses.
//! [`crate::BearingAnalysis`] whitens by default; the plain dissertation preprocessing is
//! `Preprocessing::default()`.

use std::sync::Arc;

use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use crate::error::FeatureError;

/// What is done to a signal before its feature plot.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Preprocessing {
    /// Integer decimation factor (1: none), with a Kaiser-windowed FIR anti-alias filter.
    pub decimation: usize,
    /// Cepstral pre-whitening X(f) → X(f)/|X(f)| (removes discrete lines).
    pub whiten: bool,
    /// Keep only `[low, high]` Hz (FFT band-pass with raised-cosine edges), if set.
    pub band_pass_hz: Option<(f64, f64)>,
    /// 0: the signal itself; 1, 2: first or second derivative (backward differences × f_s).
    pub derivative: u8,
    /// Subtract the mean.
    pub remove_mean: bool,
    /// Take absolute values.
    pub rectify: bool,
}

impl Default for Preprocessing {
    /// |x − x̄|: mean removed and rectified, no decimation, no band-pass, no derivative.
    fn default() -> Self {
        Self {
            decimation: 1,
            whiten: false,
            band_pass_hz: None,
            derivative: 0,
            remove_mean: true,
            rectify: true,
        }
    }
}

impl Preprocessing {
    /// Sets the decimation factor.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] for 0.
    pub fn with_decimation(mut self, factor: usize) -> Result<Self, FeatureError> {
        if factor == 0 {
            return Err(FeatureError::InvalidSetting {
                name: "decimation factor",
                value: 0.0,
                range: "[1, ∞)",
            });
        }
        self.decimation = factor;
        Ok(self)
    }

    /// Switches cepstral pre-whitening ([`whiten`]: the record's ends tapered, then X/|X|) on
    /// or off.
    pub fn with_whitening(mut self, whiten: bool) -> Self {
        self.whiten = whiten;
        self
    }

    /// Sets the derivative order.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] above 2.
    pub fn with_derivative(mut self, order: u8) -> Result<Self, FeatureError> {
        if order > 2 {
            return Err(FeatureError::InvalidSetting {
                name: "derivative order",
                value: order as f64,
                range: "0, 1 or 2",
            });
        }
        self.derivative = order;
        Ok(self)
    }

    /// Sets a band-pass (checked against the sampling rate when applied).
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidBand`] unless `0 ≤ low < high` and both finite.
    pub fn with_band_pass(mut self, low_hz: f64, high_hz: f64) -> Result<Self, FeatureError> {
        if !(low_hz >= 0.0 && high_hz > low_hz && high_hz.is_finite()) {
            return Err(FeatureError::InvalidBand { low_hz, high_hz });
        }
        self.band_pass_hz = Some((low_hz, high_hz));
        Ok(self)
    }

    /// Applies the preprocessing to `signal` sampled at `fs`; returns the new signal and
    /// its sampling rate.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSamplingRate`], [`FeatureError::NonFiniteSample`],
    /// [`FeatureError::SignalTooShort`] when too few samples remain, and
    /// [`FeatureError::AboveNyquist`] for a band-pass above the (decimated) Nyquist rate.
    pub fn apply(&self, signal: &[f64], fs: f64) -> Result<(Vec<f64>, f64), FeatureError> {
        FeatureError::check_fs(fs)?;
        FeatureError::check_finite(signal)?;
        let min = 4 * self.decimation + self.derivative as usize;
        if signal.len() < min {
            return Err(FeatureError::SignalTooShort {
                len: signal.len(),
                min,
            });
        }
        let (mut x, fs) = if self.decimation > 1 {
            (
                decimate(signal, self.decimation)?,
                fs / self.decimation as f64,
            )
        } else {
            (signal.to_vec(), fs)
        };
        if self.whiten {
            x = whiten(&x);
        }
        if let Some((lo, hi)) = self.band_pass_hz {
            x = band_pass(&x, fs, lo, hi)?;
        }
        for _ in 0..self.derivative {
            x = x.windows(2).map(|w| (w[1] - w[0]) * fs).collect();
        }
        if self.remove_mean {
            let mean = x.iter().sum::<f64>() / x.len() as f64;
            x.iter_mut().for_each(|v| *v -= mean);
        }
        if self.rectify {
            x.iter_mut().for_each(|v| *v = v.abs());
        }
        Ok((x, fs))
    }
}

/// Kaiser-window design parameters of the decimation filter: 80 dB stopband attenuation,
/// passband up to 80 % of the new Nyquist frequency, stopband from the new Nyquist frequency
/// (so nothing that aliases into the kept band survives).
const STOPBAND_DB: f64 = 80.0;
const PASSBAND_FRACTION: f64 = 0.8;

/// The anti-alias low-pass FIR for decimation by `factor`: a Kaiser-windowed sinc with
/// cutoff midway between 0.8 and 1.0 of the new Nyquist frequency, odd length, unit DC gain.
///
/// # Errors
///
/// [`FeatureError::InvalidSetting`] for a factor of 0.
pub fn decimation_filter(factor: usize) -> Result<Vec<f64>, FeatureError> {
    if factor == 0 {
        return Err(FeatureError::InvalidSetting {
            name: "decimation factor",
            value: 0.0,
            range: "[1, ∞)",
        });
    }
    let new_nyquist = 0.5 / factor as f64; // cycles/sample of the input
    let pass = PASSBAND_FRACTION * new_nyquist;
    let stop = new_nyquist;
    let cutoff = 0.5 * (pass + stop);
    let transition = stop - pass;
    // Kaiser's formulas (Oppenheim & Schafer, eq. 7.62–7.63).
    let a = STOPBAND_DB;
    let beta = 0.1102 * (a - 8.7);
    let mut taps = ((a - 7.95) / (14.36 * transition)).ceil() as usize + 1;
    if taps % 2 == 0 {
        taps += 1;
    }
    let mid = (taps / 2) as f64;
    let i0_beta = bessel_i0(beta);
    let mut h: Vec<f64> = (0..taps)
        .map(|k| {
            let m = k as f64 - mid;
            let sinc = if m == 0.0 {
                2.0 * cutoff
            } else {
                (2.0 * std::f64::consts::PI * cutoff * m).sin() / (std::f64::consts::PI * m)
            };
            let r = m / mid;
            sinc * bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0_beta
        })
        .collect();
    let dc: f64 = h.iter().sum();
    h.iter_mut().for_each(|v| *v /= dc);
    Ok(h)
}

/// Modified Bessel function of the first kind, order 0 (power series; converges fast for
/// the Kaiser β range used here).
fn bessel_i0(x: f64) -> f64 {
    let q = 0.25 * x * x;
    let (mut term, mut sum) = (1.0, 1.0);
    for k in 1..200 {
        term *= q / (k * k) as f64;
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// The factor k ≥ 2 by which a recording at `from_hz` is decimated to `to_hz`, when
/// `from_hz` is an integer multiple of it (to 10⁻⁹ relative); `None` otherwise (equal rates
/// included).
pub fn decimation_factor(from_hz: f64, to_hz: f64) -> Option<usize> {
    let ratio = from_hz / to_hz;
    let factor = ratio.round();
    (factor >= 2.0 && (ratio - factor).abs() < 1e-9 * ratio).then_some(factor as usize)
}

/// Decimates by an integer factor: zero-phase FIR anti-alias filter ([`decimation_filter`],
/// centred so there is no delay; the signal is mirrored at both ends to avoid edge
/// transients), then every `factor`-th sample.
///
/// # Errors
///
/// [`FeatureError::InvalidSetting`] for factor 0, [`FeatureError::SignalTooShort`] when
/// fewer than `factor` samples are given.
pub fn decimate(signal: &[f64], factor: usize) -> Result<Vec<f64>, FeatureError> {
    if factor == 0 {
        return Err(FeatureError::InvalidSetting {
            name: "decimation factor",
            value: 0.0,
            range: "[1, ∞)",
        });
    }
    if signal.len() < factor {
        return Err(FeatureError::SignalTooShort {
            len: signal.len(),
            min: factor,
        });
    }
    if factor == 1 {
        return Ok(signal.to_vec());
    }
    let h = decimation_filter(factor)?;
    let half = h.len() / 2;
    let len = signal.len() as isize;
    // Even (mirror) extension without repeating the edge sample.
    let at = |i: isize| -> f64 {
        let mut j = i;
        while j < 0 || j >= len {
            if j < 0 {
                j = -j;
            }
            if j >= len {
                j = 2 * (len - 1) - j;
            }
            if len == 1 {
                j = 0;
            }
        }
        signal[j as usize]
    };
    let out_len = signal.len().div_ceil(factor);
    let mut out = Vec::with_capacity(out_len);
    for m in 0..out_len {
        let c = (m * factor) as isize;
        let (lo, hi) = (c - half as isize, c + half as isize);
        let acc = if lo >= 0 && hi < len {
            let window = &signal[lo as usize..=hi as usize];
            window.iter().zip(h.iter().rev()).map(|(x, w)| x * w).sum()
        } else {
            (0..h.len())
                .map(|k| h[k] * at(c + half as isize - k as isize))
                .sum()
        };
        out.push(acc);
    }
    Ok(out)
}

/// A forward/inverse FFT pair of one length.
pub(crate) struct FftPair {
    pub(crate) forward: Arc<dyn Fft<f64>>,
    pub(crate) inverse: Arc<dyn Fft<f64>>,
}

impl FftPair {
    pub(crate) fn new(len: usize) -> Self {
        let mut planner = FftPlanner::new();
        Self {
            forward: planner.plan_fft_forward(len),
            inverse: planner.plan_fft_inverse(len),
        }
    }
}

/// Spectrum of a real signal (full complex FFT, unnormalised).
pub(crate) fn spectrum(signal: &[f64], fft: &FftPair) -> Vec<Complex64> {
    let mut buf: Vec<Complex64> = signal.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    fft.forward.process(&mut buf);
    buf
}

/// Gain of the band-pass at frequency `f` (Hz): 1 inside `[lo, hi]`, raised-cosine edges of
/// width `edge` outside, 0 beyond.
pub(crate) fn band_gain(f: f64, lo: f64, hi: f64, edge: f64) -> f64 {
    let taper = |d: f64| 0.5 * (1.0 + (std::f64::consts::PI * d / edge).cos());
    if f >= lo && f <= hi {
        1.0
    } else if f < lo && lo - f < edge {
        taper(lo - f)
    } else if f > hi && f - hi < edge {
        taper(f - hi)
    } else {
        0.0
    }
}

/// X(f) → `scale`·X(f)/|X(f)|, the bins below 1e-12 of the largest magnitude set to zero
/// (the cepstral pre-whitening of a spectrum).
pub(crate) fn unit_magnitude(spec: &mut [Complex64], scale: f64) {
    // Each magnitude once (`hypot`, a tenth of a whitening's time at 48 kHz).
    let norms: Vec<f64> = spec.iter().map(|c| c.norm()).collect();
    let peak = norms.iter().copied().fold(0.0, f64::max);
    let floor = 1e-12 * peak;
    for (c, &m) in spec.iter_mut().zip(&norms) {
        *c = if m > floor {
            *c * (scale / m)
        } else {
            Complex64::new(0.0, 0.0)
        };
    }
}

/// Fraction of a record tapered at each end before whitening ([`taper_ends`]).
pub const END_TAPER: f64 = 0.01;

/// `signal` with its mean removed and its first and last [`END_TAPER`] of the samples
/// (at least 4) brought smoothly to zero by half-Hann ramps (a Tukey window).
///
/// The FFT treats a record as periodic, so a record whose ends do not meet holds a step at
/// its wrap; its spectrum falls only as 1/f, and whitening, which gives every frequency the
/// same weight, turns it into the largest impulse of the whitened record (on the CWRU
/// recordings 1.2–4 × the largest fault impact, 2–9 % of the whitened energy in the first
/// and last 50 samples). In a squared envelope that impulse is broadband and raises the
/// floor under every line. The tapered record meets itself with value and slope.
pub fn taper_ends(signal: &[f64]) -> Vec<f64> {
    let n = signal.len();
    let mean = signal.iter().sum::<f64>() / n.max(1) as f64;
    signal
        .iter()
        .enumerate()
        .map(|(i, &v)| (v - mean) * end_taper(i as f64, n))
        .collect()
}

/// The weight [`taper_ends`] gives the sample at position `t` (in samples, fractional
/// allowed) of a record of `n` samples.
pub fn end_taper(t: f64, n: usize) -> f64 {
    let m = ((END_TAPER * n as f64).round())
        .max(4.0)
        .min((n / 2) as f64);
    let k = t.min(n as f64 - 1.0 - t).max(0.0);
    if k < m {
        0.5 * (1.0 - (std::f64::consts::PI * (k + 0.5) / m).cos())
    } else {
        1.0
    }
}

/// Cepstral pre-whitening: the inverse FFT of X(f)/|X(f)| (bins below 1e-12 of the
/// largest magnitude are left at zero), real part, X the spectrum of the record with its
/// ends tapered ([`taper_ends`]: otherwise the step at the record's wrap becomes its
/// largest whitened impulse). The result has unit spectral magnitude
/// at every bin; its scale is that of a unit-variance white signal times 1/sqrt(N).
pub fn whiten(signal: &[f64]) -> Vec<f64> {
    let n = signal.len();
    if n < 2 {
        return signal.to_vec();
    }
    let fft = FftPair::new(n);
    let tapered = taper_ends(signal);
    let mut spec = spectrum(&tapered, &fft);
    unit_magnitude(&mut spec, 1.0 / n as f64);
    fft.inverse.process(&mut spec);
    spec.iter().map(|c| c.re).collect()
}

/// Band-pass by FFT: keeps `[low_hz, high_hz]`, with raised-cosine edges 5 % of the band
/// width wide (avoids the ringing of a brick wall), zero phase.
///
/// # Errors
///
/// [`FeatureError::InvalidSamplingRate`], [`FeatureError::InvalidBand`],
/// [`FeatureError::AboveNyquist`] when `low_hz` is at or above f_s/2.
pub fn band_pass(
    signal: &[f64],
    fs: f64,
    low_hz: f64,
    high_hz: f64,
) -> Result<Vec<f64>, FeatureError> {
    FeatureError::check_fs(fs)?;
    if !(low_hz >= 0.0 && high_hz > low_hz && high_hz.is_finite()) {
        return Err(FeatureError::InvalidBand { low_hz, high_hz });
    }
    if low_hz >= fs / 2.0 {
        return Err(FeatureError::AboveNyquist {
            what: "band-pass lower edge".into(),
            frequency_hz: low_hz,
            nyquist_hz: fs / 2.0,
        });
    }
    let n = signal.len();
    if n < 2 {
        return Err(FeatureError::SignalTooShort { len: n, min: 2 });
    }
    let fft = FftPair::new(n);
    let mut spec = spectrum(signal, &fft);
    let edge = 0.05 * (high_hz - low_hz);
    for (k, c) in spec.iter_mut().enumerate() {
        let bin = if k <= n / 2 { k } else { n - k };
        let f = bin as f64 * fs / n as f64;
        *c *= band_gain(f, low_hz, high_hz, edge) / n as f64;
    }
    fft.inverse.process(&mut spec);
    Ok(spec.iter().map(|c| c.re).collect())
}
