//! Evidence: what each method found, per fault, on its own calibrated scale.

use crate::diagnosis::FaultKind;
use crate::methods::envelope::{BandMetrics, LineEvidence};

/// The methods that give evidence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Method {
    /// Squared envelope spectrum of the cepstrum-prewhitened signal, whole band.
    EnvelopeWhitened,
    /// Squared envelope spectrum of the prewhitened signal in the band of the 1/3-binary tree
    /// where the fault's lines are clearest ([`crate::methods::bands`]).
    EnvelopeBands,
    /// The dissertation's frequency feature plot of the prewhitened, rectified signal.
    FeaturePlot,
}

impl Method {
    /// The snake-case name used in JSON and tables.
    pub fn name(self) -> &'static str {
        match self {
            Method::EnvelopeWhitened => "envelope_whitened",
            Method::EnvelopeBands => "envelope_bands",
            Method::FeaturePlot => "feature_plot",
        }
    }

    /// Every method, in the order the pipeline runs them.
    pub const ALL: [Method; 3] = [
        Method::EnvelopeWhitened,
        Method::EnvelopeBands,
        Method::FeaturePlot,
    ];
}

/// One fault's evidence from one method.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MethodFault {
    /// The fault.
    pub kind: FaultKind,
    /// The method's score (bits for the envelope methods, the robust indicator for the
    /// feature plot).
    pub score: f64,
    /// The method's threshold for this fault, calibrated on healthy records only.
    pub threshold: f64,
    /// score / threshold: ≥ 1 is a detection.
    pub margin: f64,
    /// Where the fault's fundamental was found (Hz).
    pub fundamental_hz: f64,
    /// The lines behind an envelope score (empty for the feature plot).
    pub lines: Vec<LineEvidence>,
    /// One entry per entry of `lines`, in order: what MATLAB's `faultBandMetrics` reports
    /// for the line's search window in the spectrum that gave the score (its edges, peak
    /// amplitude and frequency, band power: [`crate::methods::envelope::EnvelopeSpectrum::band_metrics`]);
    /// `None` for a line that was not measured (beyond the spectrum, or excluded).
    pub band_metrics: Vec<Option<BandMetrics>>,
    /// The power in the union of the measured lines' windows (the spectrum's units squared;
    /// [`crate::methods::envelope::EnvelopeSpectrum::total_band_power`]); `None` for the
    /// feature plot.
    pub total_band_power: Option<f64>,
    /// The band whose envelope gave the score (Hz), for the envelope methods.
    pub band_hz: Option<(f64, f64)>,
    /// For the feature plot: the order of the shaft speed (a multiple of ½) that lies in
    /// the fault's region while the envelope shows the shaft's own comb at a speed the raw
    /// spectrum fixes ([`crate::pipeline::DiagnosisReport::shaft_lines`]). The plot's
    /// segment averaging at a trial period T folds an event once a turn into one pulse per
    /// segment at T = 1/(n f_r) and into two at T = 2/(n f_r), so the indicator there
    /// answers to the shaft's periodicity as much as to the fault's, and the decision does
    /// not count it. `None` otherwise, and for the envelope methods (which score without
    /// the shaft's lines themselves: [`crate::methods::shaft_lines`]).
    pub shaft_order: Option<f64>,
}

impl MethodFault {
    /// Whether the decision counts this evidence (see [`Self::shaft_order`]).
    pub fn counted(&self) -> bool {
        self.shaft_order.is_none()
    }
}

/// Everything one method found.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MethodEvidence {
    /// The method.
    pub method: Method,
    /// The demodulated band (Hz), for the whole-band envelope method.
    pub band_hz: Option<(f64, f64)>,
    /// One entry per bearing fault.
    pub faults: Vec<MethodFault>,
}

impl MethodEvidence {
    /// The evidence for one fault.
    pub fn fault(&self, kind: FaultKind) -> Option<&MethodFault> {
        self.faults.iter().find(|f| f.kind == kind)
    }
}
