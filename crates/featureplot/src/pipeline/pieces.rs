//! Records longer than [`MAX_PIECE_S`]: analysed in pieces, their evidence combined.
//!
//! A fault line's power over the noise floor grows with the record's length only while the
//! line stays within a resolution 1/T: a machine whose speed drifts (a varying load moves an
//! induction motor's slip) spreads each line over ± w·f, and once that exceeds the line's
//! search window (± [`crate::methods::envelope::LINE_TOLERANCE`]) a longer record adds
//! bins to the smear instead of power to the peak. Measured with
//! `cargo run --release --example long_records`: weak inner- and outer-race faults that
//! every record of 2–10 s names right were missed in records of 20–40 s when the speed
//! wandered by ± 0.3–1 % over 20 s (docs/REPRODUCTION.md).
//!
//! So a record longer than [`MAX_PIECE_S`] is cut into the fewest equal pieces no longer
//! than that (the last few samples, fewer than the number of pieces, are left out), each
//! piece is diagnosed on its own, and each envelope score is combined over the pieces by
//! Fisher's method: under noise each piece's score s_i is −log₂ of a p-value, so
//! −Σ ln p_i is Gamma(M, 1) distributed and the combined score −log₂ Q(M, ln 2 · Σ s_i)
//! keeps the meaning of the threshold (negative scores count as p = 1). The pieces are
//! independent stretches of the record, so their noise is independent. For a line that
//! stays sharp the combination loses little against one long spectrum (a score grows with
//! the record's length either way; a few bits for a line near the threshold), and for a
//! drifting speed each piece finds the line where it is. The feature plot's indicator is
//! averaged over the pieces; the own support of a weaker fault is combined like the
//! scores. The report shows the piece where the verdict's fault (or, for a healthy
//! verdict, the largest margin) scores highest.

use std::f64::consts::LN_2;

use super::{decide, DiagnosisReport, Method, MethodEvidence};
use crate::diagnosis::FaultKind;
use crate::methods::envelope::fisher_bits;

/// The longest record analysed as one spectrum (s): ten seconds, the CWRU data set's record
/// length, whose fault lines stay within the line window of 0.2 % (its faults are found
/// with that window, `cwru_evaluation`), and a resolution of 0.1 Hz, far finer than any
/// sideband spacing (the cage frequency, a few Hz). Longer, a drift of the speed can move a
/// line by more than its window; shorter pieces would give up resolution and evidence a
/// steady machine keeps.
pub const MAX_PIECE_S: f64 = 10.0;

/// How a long record was cut.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Pieces {
    /// Number of pieces.
    pub count: usize,
    /// Length of each (s).
    pub seconds: f64,
    /// The piece whose spectra the report shows (1-based).
    pub shown: usize,
}

/// One piece's own margins, for every ordered pair of faults.
#[derive(Debug, Clone, Default)]
pub(crate) struct OwnTable {
    /// (method, weaker, stronger, margin of the weaker without the stronger's lines), for
    /// the envelope methods.
    pub margins: Vec<(Method, FaultKind, FaultKind, Option<f64>)>,
    /// (weaker, stronger, margin of the weaker in a band of its own: `decide`'s `own_band`).
    pub bands: Vec<(FaultKind, FaultKind, Option<f64>)>,
}

/// The envelope methods, whose scores combine.
pub(crate) const ENVELOPE_METHODS: [Method; 2] = [Method::EnvelopeWhitened, Method::EnvelopeBands];

/// The number of pieces a record of `len` samples at `fs` is analysed in.
pub fn piece_count(len: usize, fs: f64) -> usize {
    let seconds = len as f64 / fs;
    if seconds <= MAX_PIECE_S {
        1
    } else {
        (seconds / MAX_PIECE_S).ceil() as usize
    }
}

/// Fisher's combination of scores in bits (a negative score counts as a p-value of 1).
pub fn combined_bits(scores: &[f64]) -> f64 {
    let x: f64 = scores.iter().map(|s| LN_2 * s.max(0.0)).sum();
    fisher_bits(scores.len(), x)
}

/// One report from the pieces' reports and own-margin tables (at least one piece).
pub(crate) fn combine(pieces: Vec<(DiagnosisReport, OwnTable)>, seconds: f64) -> DiagnosisReport {
    let first = &pieces[0].0;
    // Each method and fault: the combined score, the lines of the piece that scored highest.
    let methods: Vec<MethodEvidence> = first
        .methods
        .iter()
        .map(|m| MethodEvidence {
            method: m.method,
            band_hz: m.band_hz,
            faults: m
                .faults
                .iter()
                .map(|f| {
                    let of_pieces: Vec<_> = pieces
                        .iter()
                        .filter_map(|(r, _)| r.method(m.method)?.fault(f.kind))
                        .collect();
                    let scores: Vec<f64> = of_pieces.iter().map(|x| x.score).collect();
                    let score = if m.method == Method::FeaturePlot {
                        scores.iter().sum::<f64>() / scores.len() as f64
                    } else {
                        combined_bits(&scores)
                    };
                    let best = of_pieces
                        .iter()
                        .max_by(|a, b| a.score.total_cmp(&b.score))
                        .expect("the first piece has it");
                    let mut out = (*best).clone();
                    out.score = score;
                    out.margin = score / out.threshold;
                    // A feature-plot region on the shaft's harmonic in any piece.
                    out.shaft_order = of_pieces.iter().find_map(|x| x.shaft_order);
                    out
                })
                .collect(),
        })
        .collect();
    let threshold = |method: Method, kind: FaultKind| {
        methods
            .iter()
            .find(|m| m.method == method)
            .and_then(|m| m.fault(kind))
            .map(|f| f.threshold)
    };
    let own = |method: Method, weaker: FaultKind, stronger: FaultKind| -> Option<f64> {
        let t = threshold(method, weaker)?;
        let bits = pieces
            .iter()
            .map(|(_, table)| {
                table
                    .margins
                    .iter()
                    .find(|e| e.0 == method && e.1 == weaker && e.2 == stronger)
                    .and_then(|e| e.3)
                    .map(|margin| margin * t)
            })
            .collect::<Option<Vec<f64>>>()?;
        Some(combined_bits(&bits) / t)
    };
    // A band of its own in each piece (none: no evidence there, a p-value of 1).
    let own_band = |weaker: FaultKind, stronger: FaultKind| -> Option<f64> {
        let t = threshold(Method::EnvelopeBands, weaker)?;
        let bits: Vec<f64> = pieces
            .iter()
            .map(|(_, table)| {
                table
                    .bands
                    .iter()
                    .find(|e| e.0 == weaker && e.1 == stronger)
                    .and_then(|e| e.2)
                    .map_or(0.0, |margin| margin * t)
            })
            .collect();
        Some(combined_bits(&bits) / t)
    };
    let decision = decide(&methods, own, own_band);
    // The piece to show: where the decision's first fault scores highest in its method.
    let lead = decision.faults.first().map(|f| (f.method, f.kind));
    let score_in = |r: &DiagnosisReport| {
        lead.and_then(|(method, kind)| r.method(method)?.fault(kind))
            .map_or(f64::NEG_INFINITY, |f| f.score)
    };
    let count = pieces.len();
    let (shown, (mut report, _)) = pieces
        .into_iter()
        .enumerate()
        .max_by(|a, b| {
            score_in(&a.1 .0)
                .total_cmp(&score_in(&b.1 .0))
                .then(b.0.cmp(&a.0))
        })
        .expect("at least one piece");
    report.methods = methods;
    report.decision = decision;
    report.pieces = Some(Pieces {
        count,
        seconds,
        shown: shown + 1,
    });
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_up_to_ten_seconds_are_one_piece() {
        assert_eq!(piece_count(120_000, 12_000.0), 1);
        assert_eq!(piece_count(120_001, 12_000.0), 2);
        assert_eq!(piece_count(300_000, 12_000.0), 3);
        assert_eq!(piece_count(5_859_360, 97_656.0), 6);
    }

    #[test]
    fn combined_scores_are_fishers_method() {
        // SciPy: -log2(chi2.sf(2 ln2 (20 + 5 + 0), 6)) for the scores 20, 5, -3
        // (scipy.stats.chi2.sf(2*np.log(2)*25, 6) = 5.0208e-6 → 17.60365 bits).
        let bits = combined_bits(&[20.0, 5.0, -3.0]);
        assert!((bits - 17.60365).abs() < 1e-4, "{bits}");
        // One piece: its own score.
        assert!((combined_bits(&[12.5]) - 12.5).abs() < 1e-9);
    }
}
