//! The decision: one verdict from all the evidence.
//!
//! 1. Each method's score for each fault is divided by that method's threshold for that
//!    fault ([`Thresholds`]): a *margin*, ≥ 1 where the method alone would call the fault.
//! 2. A fault's margin is the largest of its methods' margins: one method that sees a fault
//!    clearly suffices (the methods see different things: the whole band, the band where
//!    the fault's lines are clearest, the periodicity of the rectified signal).
//! 3. No margin reaching 1: the bearing is healthy.
//! 4. Several faults reaching 1: each is scored again without every line the others explain
//!    (harmonics 1–5 and their ± 1, 2 shaft sidebands, the ball's and the outer race's cage
//!    sidebands, each widened to the skirt of the line found there:
//!    [`crate::methods::envelope::EnvelopeSpectrum::footprint`]): its *own
//!    margin*, from the envelope methods only: the feature plot cannot take lines away,
//!    and its indicator in one fault's region answers to any periodicity there (on a 6203,
//!    2·BSF lies within 0.4 % of 4 f_r and BPFO within 2 % of 3 f_r, where an inner-race
//!    fault's shaft harmonics are). A strong fault fills its envelope spectrum with
//!    modulation products, and a comb of another fault can find enough of them (BPFO + f_r lies within 3 % of the
//!    ball-fault frequency 2·BSF of a 6205, and so do its harmonics), but the comb that
//!    explains the other's lines keeps its own evidence when the other's lines are taken
//!    away, while the other does not. The verdict is the fault with the largest margin among
//!    those whose own margin reaches 1. When none does, their lines explain one another
//!    (on a 6203 every fault frequency lies near a shaft harmonic: BPFI 4.95, BPFO 3.05,
//!    2·BSF 3.99 f_r); the verdict is then the largest margin among the faults each of whose
//!    harmonics alone reaches the threshold ([`comb_consistency`] ≥ 1: a comb that borrowed
//!    one strong line of another fault has its other harmonics at the noise floor), or the
//!    largest margin when no comb is that complete.
//! 5. A second fault is reported (`multiple`) only when it has support of its own: its own
//!    margin without the reported faults' lines reaches 1 and at least [`DOMINANCE`] of the
//!    first fault's margin, or it has a *band of its own*: a band of the band search where,
//!    without the reported faults' lines, it reaches its threshold and scores at least as
//!    high as each of them does there. A fractional harmonic, a shared harmonic (3·BPFO ≈
//!    2·BPFI in deep-groove bearings) or a sideband of the first fault does not count: a
//!    strong fault's modulation products are weaker than the fault itself wherever they are,
//!    so they fill another comb only in bands where the strong fault is stronger still. Two
//!    faults whose impacts ring different resonances (an outer-race defect strikes the
//!    housing directly, an inner-race or ball defect through the rolling elements) each
//!    lead a band of their own, however unequal their margins over the whole record.

use crate::diagnosis::{FaultKind, Verdict};
use crate::methods::envelope::LineOffset;
use crate::pipeline::evidence::{Method, MethodEvidence};

/// A second fault needs at least this fraction of the strongest fault's margin (the same
/// rule as [`crate::DiagnosisConfig::dominance`]): a strong fault's impacts, modulated by
/// the shaft and the load, fill its envelope spectrum with lines of their own, and evidence
/// weaker than a quarter of it cannot be told from them.
pub const DOMINANCE: f64 = 0.25;

/// One threshold per method and fault (envelope methods: bits; feature plot: robust
/// indicator).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Thresholds {
    /// Whole-band whitened envelope: inner race, outer race, ball.
    pub envelope_whitened: [f64; 3],
    /// Best band of the tree: inner race, outer race, ball.
    pub envelope_bands: [f64; 3],
    /// Feature plot (the same threshold for every fault, [`crate::DEFAULT_THRESHOLD`]).
    pub feature_plot: f64,
}

/// The envelope methods' threshold in bits. Their scores are −log₂ of the chance that a
/// noise envelope scores as high ([`crate::methods::envelope`]), so 20 bits is a nominal
/// false-alarm probability of 10⁻⁶ per fault and method; real healthy machines are not
/// Gaussian noise, and `cargo run --release --example threshold_calibration` checks the
/// threshold against healthy records only (synthetic healthy machines, and the real
/// healthy baseline when `MACHDIAG_CWRU_DIR` is set): it prints, per method and fault, the
/// largest healthy score, which must stay below 1/1.25 of the threshold (docs/CLI.md).
pub const ENVELOPE_BITS: f64 = 20.0;

/// The calibrated thresholds.
pub const CALIBRATED: Thresholds = Thresholds {
    envelope_whitened: [ENVELOPE_BITS; 3],
    envelope_bands: [ENVELOPE_BITS; 3],
    feature_plot: crate::diagnosis::DEFAULT_THRESHOLD,
};

impl Thresholds {
    /// The threshold of `method` for `kind`.
    pub fn get(&self, method: Method, kind: FaultKind) -> f64 {
        let i = fault_index(kind);
        match method {
            Method::EnvelopeWhitened => self.envelope_whitened[i],
            Method::EnvelopeBands => self.envelope_bands[i],
            Method::FeaturePlot => self.feature_plot,
        }
    }
}

impl Default for Thresholds {
    fn default() -> Self {
        CALIBRATED
    }
}

pub(crate) fn fault_index(kind: FaultKind) -> usize {
    match kind {
        FaultKind::InnerRace => 0,
        FaultKind::OuterRace => 1,
        FaultKind::Ball => 2,
    }
}

/// The decision about one fault.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FaultDecision {
    /// The fault.
    pub kind: FaultKind,
    /// Its largest margin over the methods.
    pub margin: f64,
    /// The method that gave it.
    pub method: Method,
    /// Methods whose margin reaches 1.
    pub detected_by: Vec<Method>,
    /// Its margin without the lines a stronger reported fault explains (equal to `margin`
    /// for the strongest fault).
    pub own_margin: f64,
    /// Its margin without those lines in a band of its own: a band of the tree where,
    /// without them, it scores at least as high as each stronger reported fault does there
    /// (0 when no band does; equal to `margin` for the strongest fault).
    pub own_band_margin: f64,
    /// Whether it is part of the verdict.
    pub reported: bool,
}

/// The verdict and why.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Decision {
    /// The verdict.
    pub verdict: Verdict,
    /// The verdict's margin: the strongest reported fault's margin, or for `healthy` the
    /// largest margin of any fault (below 1).
    pub margin: f64,
    /// One entry per fault, strongest first.
    pub faults: Vec<FaultDecision>,
}

/// Decides from the methods' evidence. `own_margin(method, weaker, stronger)` is the
/// margin of `weaker` in `method` once the lines of `stronger` are removed (`None` when the
/// method cannot say: the weaker fault then needs the other methods). `own_band(weaker,
/// stronger)` is the largest margin of `weaker`, without those lines, over the bands of the
/// band search where it then scores at least as high as `stronger` does there (`None` or
/// below 1 when no band does).
pub fn decide(
    methods: &[MethodEvidence],
    own_margin: impl Fn(Method, FaultKind, FaultKind) -> Option<f64>,
    own_band: impl Fn(FaultKind, FaultKind) -> Option<f64>,
) -> Decision {
    let mut faults: Vec<FaultDecision> = FaultKind::ALL
        .into_iter()
        .map(|kind| {
            let mut best = (Method::EnvelopeWhitened, 0.0f64);
            let mut detected_by = Vec::new();
            for m in methods {
                if let Some(f) = m.fault(kind).filter(|f| f.counted()) {
                    if f.margin > best.1 {
                        best = (m.method, f.margin);
                    }
                    if f.margin >= 1.0 {
                        detected_by.push(m.method);
                    }
                }
            }
            FaultDecision {
                kind,
                margin: best.1,
                method: best.0,
                detected_by,
                own_margin: best.1,
                own_band_margin: best.1,
                reported: false,
            }
        })
        .collect();
    faults.sort_by(|a, b| b.margin.total_cmp(&a.margin));
    if faults[0].margin < 1.0 {
        return Decision {
            verdict: Verdict::Healthy,
            margin: faults[0].margin,
            faults,
        };
    }
    // The support of `kind` once the lines of every fault in `others` are taken away: the
    // weakest remaining margin over those faults, the best over the methods.
    let support = |kind: FaultKind, others: &[FaultKind]| -> f64 {
        methods
            .iter()
            .filter_map(|m| {
                others
                    .iter()
                    .map(|&a| own_margin(m.method, kind, a))
                    .try_fold(f64::INFINITY, |acc, v| v.map(|v| acc.min(v)))
            })
            .fold(0.0, f64::max)
    };
    let detected: Vec<FaultKind> = faults
        .iter()
        .filter(|f| f.margin >= 1.0)
        .map(|f| f.kind)
        .collect();
    // The primary fault: the largest margin among the detected faults that keep their own
    // support without the others' lines (faults are sorted by margin).
    let primary = if detected.len() > 1 {
        let own: Vec<f64> = detected
            .iter()
            .map(|&k| {
                let others: Vec<FaultKind> = detected.iter().copied().filter(|&o| o != k).collect();
                support(k, &others)
            })
            .collect();
        own.iter().position(|&v| v >= 1.0).unwrap_or_else(|| {
            // Every detected fault loses its support without the others' lines: their
            // lines explain one another (on a 6203 every fault frequency lies near a shaft
            // harmonic). The largest margin among the faults each of whose own harmonics
            // alone reaches the threshold (a comb that borrows one strong line of another
            // fault has the rest of its harmonics at the noise floor); without such a
            // fault, the largest margin.
            detected
                .iter()
                .position(|&k| comb_consistency(methods, k) >= 1.0)
                .unwrap_or(0)
        })
    } else {
        0
    };
    faults[..=primary].rotate_right(1);
    let strongest = faults[0].clone();
    faults[0].reported = true;
    let mut reported = vec![strongest.kind];
    for i in 1..faults.len() {
        if faults[i].margin < 1.0 {
            continue;
        }
        let kind = faults[i].kind;
        let own = support(kind, &reported);
        // In a band of its own: the weakest over the reported faults.
        let band = reported
            .iter()
            .map(|&a| own_band(kind, a).unwrap_or(0.0))
            .fold(f64::INFINITY, f64::min);
        faults[i].own_margin = own;
        faults[i].own_band_margin = band;
        if (own >= 1.0 && own >= DOMINANCE * strongest.margin) || band >= 1.0 {
            faults[i].reported = true;
            reported.push(kind);
        }
    }
    let verdict = if reported.len() > 1 {
        Verdict::Multiple
    } else {
        strongest.kind.into()
    };
    Decision {
        verdict,
        margin: strongest.margin,
        faults,
    }
}

/// How completely a fault's comb shows its own periodic lines: over the envelope methods,
/// the largest of (the weakest of its comb's harmonics h·f, or h·FTF for the cage comb, in
/// bits) / the method's threshold. A comb whose score comes from one line of another fault
/// (a ball comb whose third harmonic sits on 4·BPFO) has harmonics at the noise floor.
pub fn comb_consistency(methods: &[MethodEvidence], kind: FaultKind) -> f64 {
    methods
        .iter()
        .filter_map(|m| m.fault(kind))
        .filter(|f| !f.lines.is_empty())
        .map(|f| {
            let weakest = f
                .lines
                .iter()
                .filter(|l| matches!(l.offset, LineOffset::Harmonic | LineOffset::Cage))
                .map(|l| l.bits())
                .fold(f64::INFINITY, f64::min);
            if weakest.is_finite() {
                weakest / f.threshold
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::envelope::{LineEvidence, LineMeasurement};
    use crate::pipeline::evidence::MethodFault;

    /// A fault's evidence with harmonics of `bits` each (threshold 20 bits).
    fn fault(kind: FaultKind, harmonic_bits: &[f64]) -> MethodFault {
        let lines: Vec<LineEvidence> = harmonic_bits
            .iter()
            .enumerate()
            .map(|(i, &bits)| LineEvidence {
                harmonic: i as u32 + 1,
                offset: LineOffset::Harmonic,
                line: Some(LineMeasurement {
                    expected_hz: 100.0 * (i + 1) as f64,
                    found_hz: 100.0 * (i + 1) as f64,
                    amplitude: 1.0,
                    floor: 1.0,
                    bits,
                }),
            })
            .collect();
        let score: f64 = harmonic_bits.iter().sum();
        MethodFault {
            kind,
            score,
            threshold: ENVELOPE_BITS,
            margin: score / ENVELOPE_BITS,
            fundamental_hz: 100.0,
            band_metrics: vec![None; lines.len()],
            lines,
            total_band_power: None,
            band_hz: None,
            shaft_order: None,
        }
    }

    fn evidence(faults: Vec<MethodFault>) -> Vec<MethodEvidence> {
        vec![MethodEvidence {
            method: Method::EnvelopeWhitened,
            band_hz: None,
            faults,
        }]
    }

    #[test]
    fn mutually_explained_faults_go_to_the_complete_comb() {
        // One 3000-bit line borrowed by the ball comb against the outer race's three
        // harmonics of 300-1600 bits (a 6203's outer-race fault): every fault loses its
        // support without the other's lines.
        let methods = evidence(vec![
            fault(FaultKind::Ball, &[1.7, 1.3, 3000.0]),
            fault(FaultKind::OuterRace, &[1600.0, 330.0, 940.0]),
        ]);
        assert!((comb_consistency(&methods, FaultKind::Ball) - 1.3 / 20.0).abs() < 1e-12);
        assert!((comb_consistency(&methods, FaultKind::OuterRace) - 330.0 / 20.0).abs() < 1e-12);
        let d = decide(&methods, |_, _, _| Some(0.0), |_, _| None);
        assert_eq!(d.verdict, Verdict::OuterRace);
        // With no complete comb the larger margin stands, as before the rule.
        let methods = evidence(vec![
            fault(FaultKind::Ball, &[1.7, 1.3, 3000.0]),
            fault(FaultKind::OuterRace, &[1600.0, 3.0, 940.0]),
        ]);
        assert_eq!(
            decide(&methods, |_, _, _| Some(0.0), |_, _| None).verdict,
            Verdict::Ball
        );
        // A fault that keeps its support wins whatever the combs.
        assert_eq!(
            decide(
                &methods,
                |_, weak, _| Some(if weak == FaultKind::OuterRace {
                    5.0
                } else {
                    0.0
                }),
                |_, _| None
            )
            .verdict,
            Verdict::OuterRace
        );
    }

    #[test]
    fn a_weaker_fault_in_a_band_of_its_own_is_reported() {
        // Outer race at margin 10, ball at 2 keeping 1.5 of its own without the outer
        // race's lines: below a quarter of 10, so a modulation product by the first rule.
        let methods = evidence(vec![
            fault(FaultKind::OuterRace, &[120.0, 80.0]),
            fault(FaultKind::Ball, &[30.0, 10.0]),
        ]);
        let own = |_, weak, _| Some(if weak == FaultKind::Ball { 1.5 } else { 10.0 });
        let d = decide(&methods, own, |_, _| None);
        assert_eq!(d.verdict, Verdict::OuterRace);
        assert!((d.faults[1].own_margin - 1.5).abs() < 1e-12);
        assert_eq!(d.faults[1].own_band_margin, 0.0);
        // A band where the ball, without the outer race's lines, reaches its threshold and
        // outscores the outer race there: both faults.
        let d = decide(&methods, own, |weak, _| {
            (weak == FaultKind::Ball).then_some(1.2)
        });
        assert_eq!(d.verdict, Verdict::Multiple);
        assert!((d.faults[1].own_band_margin - 1.2).abs() < 1e-12);
        // Such a band below the threshold is no support.
        let d = decide(&methods, own, |weak, _| {
            (weak == FaultKind::Ball).then_some(0.8)
        });
        assert_eq!(d.verdict, Verdict::OuterRace);
    }
}
