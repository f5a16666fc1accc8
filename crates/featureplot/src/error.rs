//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong in featureplot, each variant carrying the offending value.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FeatureError {
    /// The signal has fewer samples than the operation needs.
    #[error("signal has {len} samples, at least {min} are needed")]
    SignalTooShort {
        /// Samples given.
        len: usize,
        /// Samples needed.
        min: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite ({value})")]
    NonFiniteSample {
        /// Index of the first bad sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The sampling rate is not positive and finite.
    #[error("sampling rate must be positive and finite, got {fs} Hz")]
    InvalidSamplingRate {
        /// The rate given (Hz).
        fs: f64,
    },
    /// A segment-size range is empty or outside `[2, N/2]`.
    #[error("segment sizes {min}..={max} are outside the admissible range 2..={limit} (N/2)")]
    InvalidSegmentRange {
        /// Smallest segment size requested.
        min: usize,
        /// Largest segment size requested.
        max: usize,
        /// N/2 for this signal.
        limit: usize,
    },
    /// A frequency band is empty, negative or not finite.
    #[error("invalid frequency band [{low_hz}, {high_hz}] Hz")]
    InvalidBand {
        /// Lower edge (Hz).
        low_hz: f64,
        /// Upper edge (Hz).
        high_hz: f64,
    },
    /// A frequency lies at or above the Nyquist frequency.
    #[error("{what} {frequency_hz} Hz is at or above the Nyquist frequency {nyquist_hz} Hz")]
    AboveNyquist {
        /// What the frequency is (a fault frequency, a band edge).
        what: String,
        /// The frequency (Hz).
        frequency_hz: f64,
        /// fs/2 (Hz).
        nyquist_hz: f64,
    },
    /// A frequency cannot be resolved by a feature plot of this signal: its segment size
    /// `fs/f` is not inside `[2, N/2]`.
    #[error(
        "{what} {frequency_hz} Hz is outside the resolvable band [{low_hz:.3}, {high_hz:.3}] Hz \
         of this signal (segment sizes 2..N/2)"
    )]
    Unresolvable {
        /// What the frequency is.
        what: String,
        /// The frequency (Hz).
        frequency_hz: f64,
        /// Lowest resolvable frequency, 2 fs / N.
        low_hz: f64,
        /// Highest resolvable frequency, fs / 2.
        high_hz: f64,
    },
    /// The averaged segment has zero mean, so a ratio feature (shape, impulse factor) is
    /// undefined: the signal was probably not rectified.
    #[error(
        "the averaged segment of size {segment_size} has zero mean; {feature} is undefined \
         (rectify the signal, the default preprocessing)"
    )]
    ZeroMean {
        /// Segment size n.
        segment_size: usize,
        /// The feature that divides by the mean.
        feature: &'static str,
    },
    /// A setting is outside its admissible range.
    #[error("{name} = {value} is outside its admissible range {range}")]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// Admissible range, in words.
        range: &'static str,
    },
    /// Bearing geometry that cannot exist.
    #[error("impossible bearing geometry: {reason}")]
    InvalidGeometry {
        /// What is wrong.
        reason: String,
    },
    /// A further watched frequency named like a built-in fault region or another one.
    #[error("a watched frequency named '{name}' exists already: names must differ from the built-in {builtin} and from each other")]
    DuplicateRegion {
        /// The repeated name.
        name: String,
        /// The built-in region names.
        builtin: String,
    },
    /// An empty selection (no features, no fault regions).
    #[error("no {what} selected")]
    EmptySelection {
        /// What is missing.
        what: &'static str,
    },
}

impl FeatureError {
    pub(crate) fn check_fs(fs: f64) -> Result<f64, FeatureError> {
        if fs > 0.0 && fs.is_finite() {
            Ok(fs)
        } else {
            Err(FeatureError::InvalidSamplingRate { fs })
        }
    }

    /// A sampling rate, at least `min` samples, all finite (checked in that order).
    pub(crate) fn check_signal(signal: &[f64], fs: f64, min: usize) -> Result<(), FeatureError> {
        FeatureError::check_fs(fs)?;
        if signal.len() < min {
            return Err(FeatureError::SignalTooShort {
                len: signal.len(),
                min,
            });
        }
        FeatureError::check_finite(signal)
    }

    pub(crate) fn check_finite(samples: &[f64]) -> Result<(), FeatureError> {
        match samples.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(index) => Err(FeatureError::NonFiniteSample {
                index,
                value: samples[index],
            }),
        }
    }
}
