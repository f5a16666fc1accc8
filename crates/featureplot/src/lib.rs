//! # featureplot
//!
//! Feature plots (the dissertation's chapter 4): detect and isolate rolling-bearing faults
//! from a vibration signal by averaging it over windows of every length n and plotting a
//! time feature of the average (shape factor, kurtosis, ...) against n or f = f_s/n. A
//! defect that strikes every 1/f_fault seconds adds up coherently when n = f_s/f_fault and
//! raises the feature there, in the *fault region* of its characteristic frequency.
//!
//! This crate depends on nothing else in machdiag: fault frequencies come in as numbers
//! (or from [`BearingKinematics`]), so it serves gears and other periodic faults too.
//!
//! ## The sine example (section 4.2.2)
//!
//! ```
//! use featureplot::{feature_plot, Feature, SegmentRange};
//!
//! // sin(x) for x in [0, 10π), sampled at 3141 Hz: |sin| has a 10 Hz period of 314.1 samples.
//! let fs = 3141.0;
//! let x: Vec<f64> = (0..3141).map(|i| (10.0 * std::f64::consts::PI * i as f64 / 3141.0).sin().abs()).collect();
//! let plot = feature_plot(&x, fs, SegmentRange::Full, Feature::ShapeFactor.into()).unwrap();
//! let sf = plot.values(Feature::ShapeFactor).unwrap();
//! let at = |n: usize| sf[n - 2]; // the full plot starts at n = 2
//! assert!((at(314) - std::f64::consts::PI / (2.0 * 2.0_f64.sqrt())).abs() < 0.005);
//! assert!(at(471) < 1.01); // segments out of phase: ripples at twice the frequency
//! ```
//!
//! ## Diagnosing a bearing
//!
//! ```
//! use featureplot::{BearingAnalysis, BearingKinematics, FaultKind, SyntheticBearing, Verdict};
//!
//! // A synthetic inner-race fault on the dissertation's bearing at 35 Hz, 0.5 s at 76.8 kHz.
//! let bearing = BearingKinematics::mb_er16k();
//! let signal = SyntheticBearing::new(bearing, 35.0, 76_800.0, 0.5)
//!     .with_fault(FaultKind::InnerRace, 3.0)
//!     .with_seed(7)
//!     .generate()
//!     .unwrap();
//! let result = BearingAnalysis::new(bearing, 35.0).unwrap().run(&signal, 76_800.0, None).unwrap();
//! assert_eq!(result.diagnosis.verdict, Verdict::InnerRace);
//! ```
//!
//! ## Modules
//!
//! * [`features`](mod@features): the ten time features, computed together.
//! * [`feature_plot`](mod@feature_plot): the variable-window averaging and the plot.
//! * [`preprocess`]: rectification, derivatives, band-pass, decimation with anti-aliasing.
//! * [`kinematics`]: bearing geometry, catalog and fault frequencies.
//! * [`diagnosis`]: fault regions, indicators, threshold and verdict.
//! * [`analysis`]: the whole algorithm on a signal, plus the spectral reference methods.
//! * [`spectral`]: Welch PSD and squared envelope spectrum.
//! * [`methods`]: the real-data methods: fast kurtogram, squared envelope spectra with
//!   fault-line evidence in calibrated bits, the demodulation band chosen by that evidence,
//!   shaft-speed refinement.
//! * [`pipeline`]: `diagnose`'s fused decision (methods → evidence → decision) for
//!   recordings the tool has never seen: [`pipeline::BearingDiagnosis`].
//! * [`synthetic`]: McFadden–Smith style synthetic bearing signals.

#![warn(missing_docs)]

pub mod analysis;
pub mod diagnosis;
pub mod error;
pub mod feature_plot;
pub mod features;
mod kernel;
pub mod kinematics;
pub mod methods;
pub mod pipeline;
pub mod preprocess;
pub mod spectral;
pub mod synthetic;

pub use analysis::{AnalysisResult, Baseline, BearingAnalysis, SpectralMethod};
pub use diagnosis::{
    diagnose_curve, indicators, Diagnosis, DiagnosisConfig, FaultKind, FaultRegion, Indicator,
    IndicatorScale, Isolation, Verdict, DEFAULT_THRESHOLD, RESIDUAL_THRESHOLD,
};
pub use error::FeatureError;
pub use feature_plot::{feature_plot, FeaturePlot, FeaturePlotter, SegmentRange};
pub use features::{features, Feature, FeatureSet, FeatureValues};
pub use kinematics::{BearingKinematics, FaultFrequencies};
pub use preprocess::Preprocessing;
pub use synthetic::{SyntheticBearing, SyntheticFault};

/// Test signals independent of `rand`, shared by the unit tests.
#[cfg(test)]
pub(crate) mod test_signals {
    /// `n` uniform values in [−0.5, 0.5) from the xorshift64 generator started at `state`.
    pub fn uniform(n: usize, mut state: u64) -> Vec<f64> {
        (0..n)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }

    /// `n` standard Gaussian values (Box–Muller on pairs of [`uniform`] values).
    pub fn gaussian(n: usize, state: u64) -> Vec<f64> {
        let u = uniform(2 * n, state);
        u.chunks_exact(2)
            .map(|p| {
                let (a, b) = ((p[0] + 0.5).max(1e-300), p[1] + 0.5);
                (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
            })
            .collect()
    }
}
