//! The decision: one verdict from all the evidence.
//!
//! 1. Each method's score for each fault is divided by that method's threshold for that
//!    fault ([`Thresholds`], calibrated on healthy records only): a *margin*, ≥ 1 where the
//!    method alone would call the fault.
//! 2. A fault's margin is the largest of its methods' margins: one method that sees a fault
//!    clearly suffices (the methods see different things: the whole band, the most
//!    impulsive band, the periodicity of the rectified signal).
//! 3. The fault with the largest margin is the verdict if its margin reaches 1; otherwise
//!    the bearing is healthy.
//! 4. A second fault is reported (`multiple`) only when it has support of its own: its
//!    envelope scores recomputed without every line the first fault explains (harmonics 1–5
//!    and their ± 1, 2 shaft sidebands) still reach the threshold and at least
//!    [`DOMINANCE`] of the first fault's margin. A fractional harmonic, a shared harmonic
//!    (3·BPFO ≈ 2·BPFI in deep-groove bearings) or a sideband of the first fault does not
//!    count, nor the modulation products a strong fault spreads over its envelope spectrum.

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
    /// Kurtogram-band envelope: inner race, outer race, ball.
    pub envelope_kurtogram: [f64; 3],
    /// Feature plot (the same threshold for every fault, [`crate::DEFAULT_THRESHOLD`]).
    pub feature_plot: f64,
}

/// The calibrated thresholds: `cargo run --release --example threshold_calibration` runs the
/// pipeline on healthy records only (synthetic healthy machines, and the real healthy
/// baseline when `MACHDIAG_CWRU_DIR` is set) and prints, per method and fault, the largest
/// healthy score; each threshold is that value × 1.25, rounded up to an integer (a margin
/// for healthy machines unlike any in the calibration). See docs/CLI.md.
pub const CALIBRATED: Thresholds = Thresholds {
    // Largest healthy scores: 26.66 / 17.33 / 29.05 (synthetic), 17.86 / 13.19 / 22.46 (real).
    envelope_whitened: [34.0, 22.0, 37.0],
    // Largest healthy scores: 26.84 / 16.67 / 29.05 (synthetic), 17.96 / 13.19 / 22.46 (real).
    envelope_kurtogram: [34.0, 21.0, 37.0],
    feature_plot: crate::diagnosis::DEFAULT_THRESHOLD,
};

impl Thresholds {
    /// The threshold of `method` for `kind`.
    pub fn get(&self, method: Method, kind: FaultKind) -> f64 {
        let i = fault_index(kind);
        match method {
            Method::EnvelopeWhitened => self.envelope_whitened[i],
            Method::EnvelopeKurtogram => self.envelope_kurtogram[i],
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
    let strongest = faults[0].clone();
    if strongest.margin < 1.0 {
        return Decision {
            verdict: Verdict::Healthy,
            margin: strongest.margin,
            faults,
        };
    }
    faults[0].reported = true;
    let mut reported = vec![strongest.kind];
    for i in 1..faults.len() {
        if faults[i].margin < 1.0 {
            continue;
        }
        let kind = faults[i].kind;
        // Its support once every reported fault's lines are taken away: the weakest
        // remaining margin over the reported faults, the best over the methods.
        let own = methods
            .iter()
            .filter_map(|m| {
                reported
                    .iter()
                    .map(|&a| own_margin(m.method, kind, a))
                    .try_fold(f64::INFINITY, |acc, v| v.map(|v| acc.min(v)))
            })
            .fold(0.0, f64::max);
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
