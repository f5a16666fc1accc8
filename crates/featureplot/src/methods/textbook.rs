//! The textbook squared-envelope method, kept as the comparator of the fused diagnosis: the
//! signal band-passed to a fixed 2–8 kHz band (a fixed high band where bearing impacts
//! excite structural resonances on many machines, chosen without looking at the record;
//! clipped at the Nyquist frequency), its squared envelope spectrum, and for each fault the largest line within the fault frequency's first
//! harmonic window (speed uncertainty widened by the rolling elements' slip). No whitening,
//! no harmonics, no sidebands, no band search.
//!
//! Each fault's indicator is that line over the spectrum's median between 0 and 3 × the
//! highest fault frequency (a scale-free ratio: the sensor's gain and units drop out), and
//! its threshold is the largest indicator the healthy recording of the same channel shows,
//! in pieces as long as the record diagnosed. The verdict is the fault with the largest
//! indicator / threshold above 1, else healthy: calibrated on one healthy recording of the
//! machine, the way an engineer sets an alarm on a baseline.
//!
//! ```
//! use featureplot::methods::textbook::TextbookEnvelope;
//! use featureplot::{BearingKinematics, Verdict};
//!
//! let fs = 12_000.0;
//! let shaft_hz = 29.95;
//! let method = TextbookEnvelope::new(BearingKinematics::skf_6205());
//! let bpfo = BearingKinematics::skf_6205().fault_frequencies(shaft_hz)?.bpfo_hz;
//! // Healthy: a 4 kHz carrier in noise; faulty: the carrier amplitude-modulated at BPFO.
//! let mut state = 1_u64;
//! let mut noise = move || {
//!     state ^= state << 13;
//!     state ^= state >> 7;
//!     state ^= state << 17;
//!     (state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5
//! };
//! let carrier = |t: f64| (2.0 * std::f64::consts::PI * 4_000.0 * t).cos();
//! let modulation = |t: f64| 1.0 + 0.5 * (2.0 * std::f64::consts::PI * bpfo * t).cos();
//! let times: Vec<f64> = (0..24_000).map(|i| i as f64 / fs).collect();
//! let healthy: Vec<f64> = times.iter().map(|&t| carrier(t) + noise()).collect();
//! let faulty: Vec<f64> = times.iter().map(|&t| modulation(t) * carrier(t) + noise()).collect();
//! let thresholds = method.calibrate(&[&healthy[..]], fs, shaft_hz)?;
//! let lines = method.indicators(&faulty, fs, shaft_hz)?;
//! assert_eq!(thresholds.verdict(&lines).0, Verdict::OuterRace);
//! # Ok::<(), featureplot::FeatureError>(())
//! ```

use crate::diagnosis::{median, FaultKind, Verdict};
use crate::error::FeatureError;
use crate::kinematics::BearingKinematics;
use crate::pipeline::SLIP;
use crate::spectral::squared_envelope_spectrum;

/// The textbook demodulation band (Hz).
pub const TEXTBOOK_BAND_HZ: (f64, f64) = (2_000.0, 8_000.0);

/// The faults in the order of [`TextbookLines::lines`].
pub const FAULTS: [FaultKind; 3] = FaultKind::ALL;

/// The textbook squared-envelope method for one bearing (see the [module](self) docs).
#[derive(Debug, Clone, PartialEq)]
pub struct TextbookEnvelope {
    kinematics: BearingKinematics,
    band_hz: (f64, f64),
    speed_uncertainty: f64,
    slip: f64,
}

/// One fault's first-harmonic line in the squared envelope spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextbookLine {
    /// The fault.
    pub kind: FaultKind,
    /// Its fundamental at the given speed (Hz).
    pub expected_hz: f64,
    /// Where the largest line of the window is (Hz).
    pub found_hz: f64,
    /// That line's amplitude (the signal's units squared).
    pub amplitude: f64,
    /// The line over the spectrum's median (dimensionless): the indicator.
    pub indicator: f64,
}

/// The three faults' lines of one record, in the order of [`FAULTS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextbookLines {
    /// Inner race, outer race, ball.
    pub lines: [TextbookLine; 3],
    /// The spectrum's median the indicators divide by (the signal's units squared).
    pub floor: f64,
}

/// Thresholds calibrated on a healthy recording: per fault, the largest indicator it showed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextbookThresholds {
    /// Inner race, outer race, ball (dimensionless, as [`TextbookLine::indicator`]).
    pub thresholds: [f64; 3],
}

impl TextbookEnvelope {
    /// The method with the 2–8 kHz band (clipped at the Nyquist frequency), the speed known
    /// to ±2 % and the pipeline's slip [`SLIP`].
    pub fn new(kinematics: BearingKinematics) -> Self {
        Self {
            kinematics,
            band_hz: TEXTBOOK_BAND_HZ,
            speed_uncertainty: 0.02,
            slip: SLIP,
        }
    }

    /// The same method with another relative speed uncertainty.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] outside [0, 0.5).
    pub fn with_speed_uncertainty(mut self, uncertainty: f64) -> Result<Self, FeatureError> {
        if !(0.0..0.5).contains(&uncertainty) {
            return Err(FeatureError::InvalidSetting {
                name: "speed uncertainty",
                value: uncertainty,
                range: "[0, 0.5)",
            });
        }
        self.speed_uncertainty = uncertainty;
        Ok(self)
    }

    /// Each fault's first-harmonic line and indicator for a record at `fs` (Hz) and shaft
    /// speed `shaft_hz`.
    ///
    /// # Errors
    ///
    /// Input errors of [`squared_envelope_spectrum`] (too short, non-finite, band above
    /// the Nyquist frequency), [`FeatureError::InvalidSetting`] for the speed, and
    /// [`FeatureError::InvalidSetting`] when the spectrum is zero (a constant record).
    pub fn indicators(
        &self,
        signal: &[f64],
        fs: f64,
        shaft_hz: f64,
    ) -> Result<TextbookLines, FeatureError> {
        let ff = self.kinematics.fault_frequencies(shaft_hz)?;
        let expected = [ff.bpfi_hz, ff.bpfo_hz, ff.ball_fault_hz];
        let highest = expected.iter().cloned().fold(0.0, f64::max);
        let (lo, hi) = self.band_hz;
        let spectrum = squared_envelope_spectrum(signal, fs, lo, hi, 3.0 * highest)?;
        let values = &spectrum.values;
        // NaN for a spectrum of the DC bin alone (a record far too short).
        let floor = median(&values[1..]);
        if floor.is_nan() || floor <= 0.0 {
            return Err(FeatureError::InvalidSetting {
                name: "squared envelope spectrum median (a constant record?)",
                value: floor,
                range: "(0, ∞)",
            });
        }
        let width = self.speed_uncertainty + self.slip;
        let df = spectrum.resolution_hz();
        let lines = std::array::from_fn(|i| {
            let f = expected[i];
            // The window's bins (at least one), within the spectrum.
            let last = values.len() - 1;
            let a = ((f * (1.0 - width) / df).floor() as usize).clamp(1, last);
            let b = ((f * (1.0 + width) / df).ceil() as usize).clamp(a, last);
            let (k, amplitude) =
                (a..=b)
                    .map(|k| (k, values[k]))
                    .fold(
                        (a, f64::NEG_INFINITY),
                        |best, x| if x.1 > best.1 { x } else { best },
                    );
            TextbookLine {
                kind: FAULTS[i],
                expected_hz: f,
                found_hz: spectrum.frequencies_hz[k],
                amplitude,
                indicator: amplitude / floor,
            }
        });
        Ok(TextbookLines { lines, floor })
    }

    /// Thresholds from healthy pieces of the machine's recording (each as long as the
    /// records to be diagnosed): per fault, the largest indicator over the pieces.
    ///
    /// # Errors
    ///
    /// As [`TextbookEnvelope::indicators`]; [`FeatureError::InvalidSetting`] without pieces.
    pub fn calibrate(
        &self,
        healthy: &[&[f64]],
        fs: f64,
        shaft_hz: f64,
    ) -> Result<TextbookThresholds, FeatureError> {
        if healthy.is_empty() {
            return Err(FeatureError::InvalidSetting {
                name: "healthy pieces for the calibration",
                value: 0.0,
                range: "[1, ∞)",
            });
        }
        let mut thresholds = [0.0_f64; 3];
        for piece in healthy {
            let lines = self.indicators(piece, fs, shaft_hz)?;
            for (t, l) in thresholds.iter_mut().zip(lines.lines.iter()) {
                *t = t.max(l.indicator);
            }
        }
        Ok(TextbookThresholds { thresholds })
    }
}

impl TextbookThresholds {
    /// The verdict (the fault with the largest indicator / threshold above 1, else healthy)
    /// and the three margins (indicator / threshold).
    pub fn verdict(&self, lines: &TextbookLines) -> (Verdict, [f64; 3]) {
        let margins: [f64; 3] =
            std::array::from_fn(|i| lines.lines[i].indicator / self.thresholds[i]);
        let best = (0..3).max_by(|&a, &b| margins[a].total_cmp(&margins[b]));
        let verdict = match best {
            Some(i) if margins[i] > 1.0 => FAULTS[i].into(),
            _ => Verdict::Healthy,
        };
        (verdict, margins)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// (1 + m cos 2π f_m t) cos 2π f_c t has the squared envelope (1 + m cos)², whose line
    /// at f_m has amplitude m (|X(f_m)|/N of 2m cos 2π f_m t); with f_m and f_c on bins the
    /// measured line is m to rounding.
    #[test]
    fn the_line_of_an_amplitude_modulated_carrier_is_the_modulation_depth() {
        let fs = 12_000.0;
        let n = 12_000; // 1 Hz bins
        let kin = BearingKinematics::skf_6205();
        let shaft_hz = 30.0;
        let bpfo = kin.fault_frequencies(shaft_hz).unwrap().bpfo_hz;
        let fm = bpfo.round(); // on a bin, within the window
        let m = 0.3;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                (1.0 + m * (2.0 * PI * fm * t).cos()) * (2.0 * PI * 4_000.0 * t).cos()
            })
            .collect();
        let lines = TextbookEnvelope::new(kin)
            .indicators(&x, fs, shaft_hz)
            .unwrap();
        let outer = lines.lines[1];
        assert_eq!(outer.found_hz, fm);
        // The envelope of a band-limited AM carrier, by the FFT: exact to rounding.
        assert!((outer.amplitude - m).abs() < 1e-12, "{}", outer.amplitude);
    }

    #[test]
    fn a_record_of_the_calibration_is_healthy_and_a_constant_is_an_error() {
        let fs = 12_000.0;
        let kin = BearingKinematics::skf_6205();
        let method = TextbookEnvelope::new(kin);
        let noise = crate::test_signals::uniform(12_000, 7);
        let t = method.calibrate(&[&noise[..]], fs, 30.0).unwrap();
        let lines = method.indicators(&noise, fs, 30.0).unwrap();
        let (verdict, margins) = t.verdict(&lines);
        assert_eq!(verdict, Verdict::Healthy);
        assert!(margins.iter().all(|&m| (m - 1.0).abs() < 1e-15));
        assert!(method.indicators(&[1.0; 4096], fs, 30.0).is_err());
        // Too short for a single envelope line beyond DC: an error, not a panic.
        assert!(method.indicators(&noise[..16], fs, 30.0).is_err());
        assert!(method.calibrate(&[], fs, 30.0).is_err());
    }
}
