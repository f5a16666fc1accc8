//! The analysis methods of the diagnosis pipeline ([`crate::pipeline`]), each usable on its
//! own: the fast kurtogram and spectral kurtosis ([`kurtogram`](mod@kurtogram)), the squared envelope
//! spectrum with fault-line evidence ([`envelope`]) and the shaft-speed refinement
//! ([`speed`]). The feature plot ([`crate::feature_plot`](mod@crate::feature_plot), [`crate::analysis`]) is the
//! fourth method.

pub mod envelope;
pub mod kurtogram;
pub mod speed;

pub use envelope::{
    fault_comb, score_fault, squared_envelope, CombLine, CombSearch, EnvelopeSpectrum,
    FaultEvidence, LineEvidence, LineMeasurement, LineOffset,
};
pub use kurtogram::{kurtogram, spectral_kurtosis_stft, Kurtogram, KurtogramBand, KurtogramLevel};
pub use speed::{refine_shaft_speed, SpeedEstimate};
