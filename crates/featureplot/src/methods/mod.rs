//! The analysis methods of the diagnosis pipeline ([`crate::pipeline`]), each usable on its
//! own: the fast kurtogram and spectral kurtosis ([`kurtogram`](mod@kurtogram)), the squared envelope
//! spectrum ([`envelope`]) with fault-line evidence ([`combs`]) beside the shaft's own lines
//! ([`shaft_lines`]), the demodulation band chosen by that
//! evidence ([`bands`]) and the shaft-speed refinement
//! ([`speed`]); beside them, the comparator they are measured against, the textbook
//! squared-envelope method ([`textbook`]). The feature plot ([`crate::feature_plot`](mod@crate::feature_plot), [`crate::analysis`]) is the
//! fourth method.

pub mod bands;
pub mod combs;
pub mod envelope;
pub mod kurtogram;
pub mod shaft_lines;
pub mod speed;
pub mod textbook;

pub use bands::{
    search_bands, search_bands_beside_shaft_with, search_bands_with, tree_bands, BandSearch,
    DemodulationBand,
};
pub use envelope::{
    fault_comb, fisher_bits, score_fault, squared_envelope, CombLine, CombSearch, EnvelopeSpectrum,
    FaultEvidence, LineEvidence, LineMeasurement, LineOffset, SignalSpectrum,
};
pub use kurtogram::{kurtogram, spectral_kurtosis_stft, Kurtogram, KurtogramBand, KurtogramLevel};
pub use shaft_lines::{score_fault_beside_shaft, score_shaft_comb, ShaftComb, ShaftSearch};
pub use speed::{refine_shaft_speed, refine_shaft_speed_with, SpeedEstimate};
pub use textbook::{TextbookEnvelope, TextbookLines, TextbookThresholds};
