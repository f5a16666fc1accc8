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
//!    sidebands): its *own
//!    margin*. A strong fault fills its envelope spectrum with modulation products, and a
//!    comb of another fault can find enough of them (BPFO + f_r lies within 3 % of the
//!    ball-fault frequency 2·BSF of a 6205, and so do its harmonics), but the comb that
//!    explains the other's lines keeps its own evidence when the other's lines are taken
//!    away, while the other does not. The verdict is the fault with the largest margin among
//!    those whose own margin reaches 1 (or, when none does, the largest margin).
//! 5. A second fault is reported (`multiple`) only when it has support of its own: its own
//!    margin without the reported faults' lines reaches 1 and at least [`DOMINANCE`] of the
//!    first fault's margin. A fractional harmonic, a shared harmonic (3·BPFO ≈ 2·BPFI in
//!    deep-groove bearings) or a sideband of the first fault does not count.

use crate::diagnosis::{FaultKind, Verdict};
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
/// method cannot say: the weaker fault then needs the other methods).
pub fn decide(
    methods: &[MethodEvidence],
    own_margin: impl Fn(Method, FaultKind, FaultKind) -> Option<f64>,
) -> Decision {
    let mut faults: Vec<FaultDecision> =
        [FaultKind::InnerRace, FaultKind::OuterRace, FaultKind::Ball]
            .into_iter()
            .map(|kind| {
                let mut best = (Method::EnvelopeWhitened, 0.0f64);
                let mut detected_by = Vec::new();
                for m in methods {
                    if let Some(f) = m.fault(kind) {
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
        own.iter().position(|&v| v >= 1.0).unwrap_or(0)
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
        faults[i].own_margin = own;
        if own >= 1.0 && own >= DOMINANCE * strongest.margin {
            faults[i].reported = true;
            reported.push(kind);
        }
    }
    let verdict = if reported.len() > 1 {
        Verdict::Multiple
    } else {
        match strongest.kind {
            FaultKind::InnerRace => Verdict::InnerRace,
            FaultKind::OuterRace => Verdict::OuterRace,
            FaultKind::Ball => Verdict::Ball,
        }
    };
    Decision {
        verdict,
        margin: strongest.margin,
        faults,
    }
}
