//! Reference spectral methods, for comparison with feature plots on the same regions and
//! with the same indicator: Welch's power spectral density and the squared envelope
//! spectrum of a band-passed signal (the benchmark method of Randall & Antoni).

use rustfft::num_complex::Complex64;

use crate::error::FeatureError;
use crate::features::{features_unchecked, Feature};
use crate::preprocess::{band_gain, spectrum, FftPair};

/// A one-sided spectrum: frequencies (Hz, ascending) and values.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Spectrum {
    /// Frequencies (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Values (units depend on the method).
    pub values: Vec<f64>,
}

impl Spectrum {
    /// The frequency step (Hz).
    pub fn resolution_hz(&self) -> f64 {
        if self.frequencies_hz.len() > 1 {
            self.frequencies_hz[1] - self.frequencies_hz[0]
        } else {
            f64::NAN
        }
    }
}

/// Welch's PSD estimate (units²/Hz): Hann-windowed segments of `segment_len` samples with
/// 50 % overlap, each detrended by its mean, one-sided (doubled except at 0 and f_s/2), as
/// `scipy.signal.welch(x, fs, window='hann', nperseg=segment_len)` computes it.
///
/// # Errors
///
/// [`FeatureError::InvalidSetting`] for a segment shorter than 8 samples,
/// [`FeatureError::SignalTooShort`] when the signal is shorter than one segment, plus the
/// usual input errors.
pub fn welch_psd(signal: &[f64], fs: f64, segment_len: usize) -> Result<Spectrum, FeatureError> {
    if segment_len < 8 {
        return Err(FeatureError::InvalidSetting {
            name: "Welch segment length (samples)",
            value: segment_len as f64,
            range: "[8, N]",
        });
    }
    FeatureError::check_signal(signal, fs, segment_len)?;
    let step = segment_len / 2;
    // Periodic Hann window (scipy's default for spectral estimation).
    let window: Vec<f64> = (0..segment_len)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / segment_len as f64).cos())
        .collect();
    let win_power: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPair::new(segment_len);
    let bins = segment_len / 2 + 1;
    let mut psd = vec![0.0; bins];
    let mut count = 0usize;
    let mut buf = vec![Complex64::new(0.0, 0.0); segment_len];
    let mut start = 0;
    while start + segment_len <= signal.len() {
        let seg = &signal[start..start + segment_len];
        let mean = seg.iter().sum::<f64>() / segment_len as f64;
        for (b, (&x, &w)) in buf.iter_mut().zip(seg.iter().zip(&window)) {
            *b = Complex64::new((x - mean) * w, 0.0);
        }
        fft.forward.process(&mut buf);
        for (p, c) in psd.iter_mut().zip(&buf) {
            *p += c.norm_sqr();
        }
        count += 1;
        start += step;
    }
    let scale = 1.0 / (fs * win_power * count as f64);
    for (k, p) in psd.iter_mut().enumerate() {
        *p *= scale;
        let edge = k == 0 || (segment_len % 2 == 0 && k == bins - 1);
        if !edge {
            *p *= 2.0;
        }
    }
    Ok(Spectrum {
        frequencies_hz: (0..bins)
            .map(|k| k as f64 * fs / segment_len as f64)
            .collect(),
        values: psd,
    })
}

/// Squared envelope spectrum of `signal` band-passed to `[low_hz, high_hz]`: the band is
/// kept by FFT (raised-cosine edges), the analytic signal formed by zeroing the negative
/// frequencies, |a(t)|² taken, its mean removed, and the magnitude of its spectrum divided
/// by N returned up to `max_hz`.
///
/// # Errors
///
/// Input errors, [`FeatureError::InvalidBand`], [`FeatureError::AboveNyquist`],
/// [`FeatureError::InvalidSetting`] for `max_hz` not positive.
pub fn squared_envelope_spectrum(
    signal: &[f64],
    fs: f64,
    low_hz: f64,
    high_hz: f64,
    max_hz: f64,
) -> Result<Spectrum, FeatureError> {
    FeatureError::check_signal(signal, fs, 16)?;
    if !(low_hz >= 0.0 && high_hz > low_hz && high_hz.is_finite()) {
        return Err(FeatureError::InvalidBand { low_hz, high_hz });
    }
    check_max_hz(max_hz)?;
    let nyquist = fs / 2.0;
    if low_hz >= nyquist {
        return Err(FeatureError::AboveNyquist {
            what: "envelope band lower edge".into(),
            frequency_hz: low_hz,
            nyquist_hz: nyquist,
        });
    }
    let n = signal.len();
    let fft = FftPair::new(n);
    let analytic = analytic_band(signal, fs, low_hz, high_hz.min(nyquist), &fft);
    let env: Vec<f64> = analytic.iter().map(|c| c.norm_sqr()).collect();
    let mean = env.iter().sum::<f64>() / n as f64;
    let centred: Vec<f64> = env.iter().map(|v| v - mean).collect();
    let spec = spectrum(&centred, &fft);
    let bins = ((max_hz.min(nyquist) * n as f64 / fs).floor() as usize + 1).min(n / 2 + 1);
    Ok(Spectrum {
        frequencies_hz: (0..bins).map(|k| k as f64 * fs / n as f64).collect(),
        values: spec[..bins].iter().map(|c| c.norm() / n as f64).collect(),
    })
}

/// The highest envelope frequency asked for must be positive (∞: up to f_s/2); a negative
/// or NaN value gave a one-bin spectrum.
pub(crate) fn check_max_hz(max_hz: f64) -> Result<(), FeatureError> {
    if max_hz > 0.0 {
        Ok(())
    } else {
        Err(FeatureError::InvalidSetting {
            name: "highest envelope frequency (Hz)",
            value: max_hz,
            range: "(0, ∞)",
        })
    }
}

/// The analytic signal of the band `[lo, hi]`: positive frequencies doubled, negative ones
/// zeroed (raised-cosine edges 5 % of the band wide), inverse FFT, divided by N.
pub(crate) fn analytic_band(
    signal: &[f64],
    fs: f64,
    lo: f64,
    hi: f64,
    fft: &FftPair,
) -> Vec<Complex64> {
    let n = signal.len();
    let mut spec = spectrum(signal, fft);
    let edge = 0.05 * (hi - lo);
    for (k, c) in spec.iter_mut().enumerate() {
        let gain = if k == 0 {
            0.0
        } else if k < n.div_ceil(2) {
            2.0 * band_gain(k as f64 * fs / n as f64, lo, hi, edge)
        } else if n % 2 == 0 && k == n / 2 {
            band_gain(fs / 2.0, lo, hi, edge)
        } else {
            0.0
        };
        *c *= gain / n as f64;
    }
    fft.inverse.process(&mut spec);
    spec
}

/// Picks the demodulation band for the envelope spectrum by the spectral-kurtosis
/// principle: among bands of width f_s/8 centred on k·f_s/16 (k = 1..7, clipped to the
/// Nyquist band, above `min_hz`), the one whose band-passed signal has the largest kurtosis
/// (impulsive fault signals excite resonances; stationary noise and discrete lines do not
/// raise the kurtosis).
///
/// # Errors
///
/// Input errors; [`FeatureError::InvalidBand`] when no candidate band lies above `min_hz`.
pub fn select_envelope_band(
    signal: &[f64],
    fs: f64,
    min_hz: f64,
) -> Result<(f64, f64), FeatureError> {
    FeatureError::check_signal(signal, fs, 16)?;
    let nyquist = fs / 2.0;
    let fft = FftPair::new(signal.len());
    let mut best: Option<((f64, f64), f64)> = None;
    for k in 1..=7 {
        let center = k as f64 * fs / 16.0;
        let lo = (center - fs / 16.0).max(min_hz);
        let hi = (center + fs / 16.0).min(0.98 * nyquist);
        if hi - lo < fs / 32.0 {
            continue;
        }
        let analytic = analytic_band(signal, fs, lo, hi, &fft);
        let re: Vec<f64> = analytic.iter().map(|c| c.re).collect();
        let kurt = features_unchecked(&re, Feature::Kurtosis.into()).get(Feature::Kurtosis);
        if kurt.is_finite() && best.is_none_or(|b| kurt > b.1) {
            best = Some(((lo, hi), kurt));
        }
    }
    best.map(|b| b.0).ok_or(FeatureError::InvalidBand {
        low_hz: min_hz,
        high_hz: nyquist,
    })
}
