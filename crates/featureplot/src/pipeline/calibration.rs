//! Thresholds calibrated on a healthy recording of the machine.
//!
//! The default envelope threshold, 20 bits, holds for any machine: a nominal false alarm
//! of 10⁻⁶ per method and fault. An engineer with a healthy recording of *this* machine can
//! spend that reserve on sensitivity, which matters most for short records (a 0.1 s record
//! holds a hundredth of the evidence of 10 s). The healthy recording is cut into n pieces
//! as long as the record to be diagnosed and each piece is scored by the same pipeline; per
//! envelope method and fault the threshold is
//!
//! T = min(20, max(0, S_max) + log₂(K / (α (n + 1)))),
//!
//! with S_max the pieces' largest score, K = 6 the envelope thresholds (two methods, three
//! faults) and α the false-alarm probability wanted per record. Why: the largest of n
//! healthy scores is exceeded by a new healthy record with probability 1/(n + 1), and the
//! scores are −log₂ of tail probabilities, so each bit beyond it halves that chance; the
//! K thresholds share α (Bonferroni). The feature plot keeps its threshold 3 (its
//! indicator is not a log-probability, so no tail law extends its healthy maximum).
//!
//! `cargo run --release --example cwru_evaluation -- --seconds 0.1` measures it on the CWRU
//! subset, with the thresholds from half of the healthy record's pieces and the other half
//! diagnosed as unseen healthy data (docs/REPRODUCTION.md).

use crate::diagnosis::FaultKind;
use crate::error::FeatureError;
use crate::pipeline::decision::{fault_index, Thresholds, CALIBRATED};
use crate::pipeline::evidence::Method;
use crate::pipeline::BearingDiagnosis;

/// The envelope thresholds the false-alarm probability is shared by.
pub const ENVELOPE_THRESHOLDS: usize = 6;

/// Thresholds from a healthy recording, with what they came from.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HealthyCalibration {
    /// The thresholds to diagnose with.
    pub thresholds: Thresholds,
    /// Per envelope method and fault, the pieces' largest score (bits; the feature plot's
    /// entry holds its largest indicator, reported only).
    pub healthy_max: Thresholds,
    /// Pieces the recording was cut into.
    pub pieces: usize,
    /// Samples per piece.
    pub piece_len: usize,
    /// The false-alarm probability per record asked for.
    pub false_alarm: f64,
    /// log₂(K / (α (n + 1))): the bits added to each healthy maximum.
    pub extra_bits: f64,
}

impl BearingDiagnosis {
    /// Thresholds for records of `record_len` samples from the healthy recording `healthy`
    /// at `fs` (Hz), for a false alarm `false_alarm` per record (see the [module](self)
    /// docs). The pipeline's bearing and speed are those of the healthy recording; set the
    /// result's [`HealthyCalibration::thresholds`] on the pipeline that diagnoses.
    ///
    /// The recording is cut into ⌊len / record_len⌋ non-overlapping pieces; one shorter
    /// than `record_len` is used whole as one piece.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] for a false alarm outside (0, 1) or a zero
    /// `record_len`; the pipeline's errors on the healthy pieces (too short, non-finite, a
    /// constant recording).
    pub fn calibrate_on_healthy(
        &self,
        healthy: &[f64],
        fs: f64,
        record_len: usize,
        false_alarm: f64,
    ) -> Result<HealthyCalibration, FeatureError> {
        if !(false_alarm > 0.0 && false_alarm < 1.0) {
            return Err(FeatureError::InvalidSetting {
                name: "false-alarm probability",
                value: false_alarm,
                range: "(0, 1)",
            });
        }
        if record_len == 0 {
            return Err(FeatureError::InvalidSetting {
                name: "record length (samples)",
                value: 0.0,
                range: "[1, ∞)",
            });
        }
        if Self::no_signal(healthy).is_some() {
            return Err(FeatureError::InvalidSetting {
                name: "healthy recording's standard deviation (a constant signal)",
                value: 0.0,
                range: "(0, ∞)",
            });
        }
        let piece_len = record_len.min(healthy.len());
        let mut max = Thresholds {
            envelope_whitened: [f64::NEG_INFINITY; 3],
            envelope_bands: [f64::NEG_INFINITY; 3],
            feature_plot: f64::NEG_INFINITY,
        };
        let mut pieces = 0;
        for piece in healthy.chunks_exact(piece_len) {
            let report = self.run(piece, fs)?;
            for ev in &report.methods {
                for f in &ev.faults {
                    let slot = match ev.method {
                        Method::EnvelopeWhitened => &mut max.envelope_whitened[fault_index(f.kind)],
                        Method::EnvelopeBands => &mut max.envelope_bands[fault_index(f.kind)],
                        Method::FeaturePlot => &mut max.feature_plot,
                    };
                    *slot = slot.max(f.score);
                }
            }
            pieces += 1;
        }
        let extra_bits =
            (ENVELOPE_THRESHOLDS as f64 / (false_alarm * (pieces as f64 + 1.0))).log2();
        let threshold = |m: Method, kind: FaultKind, healthy_max: f64| {
            // A method that gave no score for a fault (never here) keeps the default.
            if healthy_max.is_finite() {
                (healthy_max.max(0.0) + extra_bits).min(CALIBRATED.get(m, kind))
            } else {
                CALIBRATED.get(m, kind)
            }
        };
        // Thresholds' arrays are indexed as `fault_index`: inner race, outer race, ball.
        let kinds = FaultKind::ALL;
        let thresholds = Thresholds {
            envelope_whitened: std::array::from_fn(|i| {
                threshold(Method::EnvelopeWhitened, kinds[i], max.envelope_whitened[i])
            }),
            envelope_bands: std::array::from_fn(|i| {
                threshold(Method::EnvelopeBands, kinds[i], max.envelope_bands[i])
            }),
            feature_plot: CALIBRATED.feature_plot,
        };
        Ok(HealthyCalibration {
            thresholds,
            healthy_max: max,
            pieces,
            piece_len,
            false_alarm,
            extra_bits,
        })
    }
}

impl HealthyCalibration {
    /// Whether the healthy recording was shorter than the record: its one piece's scores
    /// then understate a longer healthy record's (a periodic component's evidence grows
    /// with the record's length), and the false alarm can exceed the one asked for.
    pub fn shorter_than(&self, record_len: usize) -> bool {
        self.piece_len < record_len
    }
}

#[cfg(test)]
mod tests {
    use crate::pipeline::{BearingDiagnosis, ShaftSpeed};
    use crate::{BearingKinematics, Verdict};

    use crate::test_signals::gaussian;

    /// On white noise the calibrated thresholds flag about α of new noise records: 400
    /// records of 0.25 s at 12 kHz with α = 0.05 expect about 20 (binomial σ 4.4); the test
    /// allows 36 (3.6 σ). The thresholds are random too, so the test also pools ten
    /// calibration draws of 100 records each. Measured when written (`cargo test --release
    /// -p featureplot calibrated_thresholds -- --nocapture` prints them): 26 of 400, and 56
    /// of 1,000 over the draws (1–12 per draw); the healthy maxima themselves as thresholds
    /// flagged 67 of 400, thresholds the extra bits below them (a sign error) 125.
    #[test]
    fn calibrated_thresholds_flag_about_the_false_alarm_asked_for() {
        let fs = 12_000.0;
        let len = 3_000;
        let pipeline =
            BearingDiagnosis::new(BearingKinematics::skf_6205(), ShaftSpeed::nominal(29.95));
        let healthy = gaussian(40 * len, 11);
        let cal = pipeline
            .calibrate_on_healthy(&healthy, fs, len, 0.05)
            .unwrap();
        assert_eq!(cal.pieces, 40);
        assert!((cal.extra_bits - (6.0f64 / (0.05 * 41.0)).log2()).abs() < 1e-12);
        let mut calibrated = pipeline.clone();
        calibrated.thresholds = cal.thresholds;
        calibrated.feature_plot = false;
        let flagged = (0..400)
            .filter(|&i| {
                let x = gaussian(len, 1_000 + i);
                calibrated.run(&x, fs).unwrap().decision.verdict != Verdict::Healthy
            })
            .count();
        assert!(flagged <= 36, "{flagged} of 400 noise records flagged");
        assert!(
            cal.thresholds.envelope_bands.iter().all(|&t| t < 20.0),
            "{:?}",
            cal.thresholds
        );
        // Averaged over calibration draws: ten healthy recordings, 100 new records each;
        // 1,000 records expect about 50 (σ 6.9), the test allows 75 (3.6 σ).
        let per_draw: Vec<usize> = (0..10)
            .map(|draw| {
                let healthy = gaussian(40 * len, 100 + draw);
                let mut p = calibrated.clone();
                p.thresholds = pipeline
                    .calibrate_on_healthy(&healthy, fs, len, 0.05)
                    .unwrap()
                    .thresholds;
                (0..100)
                    .filter(|&i| {
                        let x = gaussian(len, 50_000 + 1_000 * draw + i);
                        p.run(&x, fs).unwrap().decision.verdict != Verdict::Healthy
                    })
                    .count()
            })
            .collect();
        let pooled: usize = per_draw.iter().sum();
        eprintln!("one draw: {flagged} of 400; ten draws: {pooled} of 1000 {per_draw:?}");
        assert!(pooled <= 75, "{pooled} of 1000 ({per_draw:?})");
    }

    #[test]
    fn bad_calibration_inputs_are_errors() {
        let pipeline =
            BearingDiagnosis::new(BearingKinematics::skf_6205(), ShaftSpeed::nominal(29.95));
        let x = gaussian(12_000, 3);
        assert!(pipeline
            .calibrate_on_healthy(&x, 12_000.0, 3_000, 0.0)
            .is_err());
        assert!(pipeline
            .calibrate_on_healthy(&x, 12_000.0, 3_000, 1.0)
            .is_err());
        assert!(pipeline
            .calibrate_on_healthy(&x, 12_000.0, 0, 0.01)
            .is_err());
        assert!(pipeline
            .calibrate_on_healthy(&[0.5; 12_000], 12_000.0, 3_000, 0.01)
            .is_err());
        // A recording shorter than the record: one piece.
        let one = pipeline
            .calibrate_on_healthy(&x, 12_000.0, 24_000, 0.01)
            .unwrap();
        assert_eq!((one.pieces, one.piece_len), (1, 12_000));
    }
}
