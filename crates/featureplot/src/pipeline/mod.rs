//! The diagnosis of a bearing from a real recording: methods → evidence → decision.
//!
//! 1. *Check the signal*: a constant (or all-zero) record is a dead sensor, `no_signal`;
//!    clipping and a sensor with a few quantisation levels only are warned of
//!    ([`checks`]); of a record made of exact copies of one stretch, one copy is analysed.
//! 2. *Speed* ([`crate::methods::speed`]): the shaft frequency is estimated from the shaft
//!    harmonics and reported. With a nominal speed the fault lines are searched over its
//!    uncertainty widened by the rolling elements' slip (the fault-line comb over a fine
//!    speed grid), not around that estimate: shaft harmonics can be masked or mimicked by
//!    electrical lines near them. With only a range (tacholess), around a confident
//!    estimate ± 2 % ([`BearingDiagnosis::searched_shaft`]), else over the whole range. A
//!    nominal speed the shaft harmonics contradict within ± 5 %, else ± 20 %, is warned
//!    of ([`DiagnosisReport::speed_warning`]); within ± 5 % they also say where the
//!    shaft's own lines are ([`crate::methods::shaft_lines`]).
//! 3. *Prewhitening*: the cepstrum prewhitened signal, X(f)/|X(f)| (Borghesani et al.,
//!    MSSP 36, 2013), removes discrete lines (shaft and electrical harmonics, gear meshes)
//!    and equalises resonances, leaving the impulsive part.
//! 4. *Methods* ([`crate::methods`]): the squared envelope spectrum of the whole
//!    prewhitened band; the squared envelope spectra of every band of the 1/3-binary tree
//!    (at least 4.5 × the highest fault frequency wide, so that three harmonics and their
//!    sidebands pass), each fault keeping the band where its lines are clearest
//!    ([`crate::methods::bands`]); and the dissertation's feature plot of the prewhitened
//!    signal. Each gives a score per fault ([`evidence`]): the envelope scores are −log₂ of
//!    the chance that noise scores as high ([`crate::methods::envelope`]), beside the
//!    shaft's own lines; a feature-plot region that holds an order n/2 of a shaft whose
//!    comb the envelope shows is not counted ([`MethodFault::shaft_order`]). The kurtogram is
//!    computed for the report only when [`BearingDiagnosis::kurtogram`] asks for it.
//! 5. *Decision* ([`decision`]): 20 bits for the envelope methods (checked on healthy
//!    records only), 3 for the feature plot; the primary fault keeps its support without
//!    the other detected faults' lines; `multiple` only with support of its own. With a
//!    healthy recording of the machine the envelope thresholds can be calibrated on it
//!    instead ([`calibration`]).
//!
//! A record longer than [`MAX_PIECE_S`] (10 s) goes through stages 1–4 in equal pieces of
//! at most that length, and the decision takes each envelope score combined over the
//! pieces by Fisher's method ([`pieces`]): a machine's speed drifts, and a fault line
//! smeared over a long record's fine resolution loses the evidence a shorter one keeps.
//!
//! ```
//! use featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
//! use featureplot::{BearingKinematics, FaultKind, SyntheticBearing, Verdict};
//!
//! let bearing = BearingKinematics::skf_6205();
//! let signal = SyntheticBearing::new(bearing, 29.95, 12_000.0, 2.0)
//!     .with_fault(FaultKind::OuterRace, 2.0)
//!     .with_seed(3)
//!     .generate()
//!     .unwrap();
//! // The nominal speed 2 % off: the fault-line search covers it.
//! let d = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(29.95 * 1.02))
//!     .run(&signal, 12_000.0)
//!     .unwrap();
//! assert_eq!(d.decision.verdict, Verdict::OuterRace);
//! assert!(d.decision.margin > 1.0);
//! ```

pub mod calibration;
pub mod checks;
pub mod decision;
pub mod evidence;
pub mod pieces;

use crate::analysis::{AnalysisResult, BearingAnalysis};
use crate::diagnosis::{FaultKind, Verdict};
use crate::error::FeatureError;
use crate::kinematics::{BearingKinematics, FaultFrequencies};
use crate::methods::bands::{
    search_bands_beside_shaft_with, tree_bands, BandSearch, MAX_BAND_LEVEL,
};
use crate::methods::envelope::{
    explained_intervals, line_half_width, CombSearch, EnvelopeSpectrum, FaultEvidence,
    SignalSpectrum,
};
use crate::methods::kurtogram::{kurtogram, max_level, Kurtogram, KurtogramBand};
use crate::methods::shaft_lines::{
    score_fault_beside_shaft, score_shaft_comb, ShaftComb, ShaftSearch, SHAFT_COMB_BITS,
};
use crate::methods::speed::{
    refine_shaft_speed_with, refine_shaft_speeds_with, SpeedEstimate, SPEED_CONFIDENCE_BITS,
};

pub use calibration::HealthyCalibration;
pub use decision::{decide, Decision, FaultDecision, Thresholds, CALIBRATED};
pub use evidence::{Method, MethodEvidence, MethodFault};
pub use pieces::{Pieces, MAX_PIECE_S};

/// Relative slip of the rolling elements searched around each fault frequency (1–2 % in
/// practice: Randall & Antoni 2011).
pub const SLIP: f64 = 0.02;

/// Default relative uncertainty of a nominal speed.
pub const SPEED_UNCERTAINTY: f64 = 0.02;

/// How far from a nominal speed (relative) the shaft harmonics are also searched, to warn of
/// a given speed that is wrong (a motor's rpm given for a belt-driven shaft, a misread
/// nameplate): ± 20 %, less than the octave, whose shaft-harmonic combs share lines.
pub const SPEED_CHECK: f64 = 0.2;

/// How far from a nominal speed (relative) the shaft's own lines are looked for where the
/// raw spectrum's harmonics show the shaft turning: an induction motor's rated slip (2–5 %),
/// by which a nameplate's rated rpm lies below the speed at a lighter load and the
/// synchronous rpm above the speed at full load. Narrower than [`SPEED_CHECK`]: on the
/// CWRU rig a comb at 23.9 Hz, 0.8 × the shaft's 29.9 Hz, carries as much evidence as the
/// shaft's own (`cwru_evaluation --speed-factor 0.97`).
pub const NAMEPLATE_SPEED: f64 = 0.05;

/// Smallest width of a demodulation band relative to the highest fault frequency searched.
pub const MIN_BAND_FACTOR: f64 = 4.5;

/// What is known of the shaft speed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ShaftSpeed {
    /// A nominal speed (Hz) with a relative uncertainty.
    Nominal {
        /// Shaft frequency (Hz).
        hz: f64,
        /// Relative uncertainty (e.g. 0.03).
        uncertainty: f64,
    },
    /// Only a range (Hz): the tacholess case.
    Range {
        /// Lowest shaft frequency (Hz).
        low_hz: f64,
        /// Highest shaft frequency (Hz).
        high_hz: f64,
    },
}

impl ShaftSpeed {
    /// A nominal speed with the default uncertainty ([`SPEED_UNCERTAINTY`]).
    pub fn nominal(hz: f64) -> Self {
        ShaftSpeed::Nominal {
            hz,
            uncertainty: SPEED_UNCERTAINTY,
        }
    }

    /// The range of shaft frequencies (Hz).
    pub fn range_hz(&self) -> (f64, f64) {
        match *self {
            ShaftSpeed::Nominal { hz, uncertainty } => {
                (hz * (1.0 - uncertainty), hz * (1.0 + uncertainty))
            }
            ShaftSpeed::Range { low_hz, high_hz } => (low_hz, high_hz),
        }
    }

    /// The centre of the range (Hz).
    pub fn center_hz(&self) -> f64 {
        match *self {
            ShaftSpeed::Nominal { hz, .. } => hz,
            ShaftSpeed::Range { low_hz, high_hz } => 0.5 * (low_hz + high_hz),
        }
    }

    fn check(&self) -> Result<(), FeatureError> {
        match *self {
            ShaftSpeed::Nominal { hz, uncertainty } => {
                if !(hz > 0.0 && hz.is_finite()) {
                    return Err(FeatureError::InvalidSetting {
                        name: "shaft speed (Hz)",
                        value: hz,
                        range: "(0, ∞)",
                    });
                }
                if !(0.0..0.5).contains(&uncertainty) {
                    return Err(FeatureError::InvalidSetting {
                        name: "speed uncertainty",
                        value: uncertainty,
                        range: "[0, 0.5)",
                    });
                }
            }
            ShaftSpeed::Range { low_hz, high_hz } => {
                if !(low_hz > 0.0 && high_hz >= low_hz && high_hz.is_finite()) {
                    return Err(FeatureError::InvalidBand { low_hz, high_hz });
                }
            }
        }
        Ok(())
    }
}

/// Settings of the pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingDiagnosis {
    /// Bearing geometry.
    pub kinematics: BearingKinematics,
    /// What is known of the speed.
    pub speed: ShaftSpeed,
    /// Relative slip searched around each fault frequency.
    pub slip: f64,
    /// The thresholds.
    pub thresholds: Thresholds,
    /// Whether the feature plot is one of the methods.
    pub feature_plot: bool,
    /// Whether to compute the kurtogram of the whitened signal for the report (it does not
    /// enter the decision; off by default).
    pub kurtogram: bool,
}

/// Everything the pipeline found.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnosisReport {
    /// The speed refinement.
    pub speed: SpeedEstimate,
    /// With a nominal speed: the shaft-harmonic estimate over ± [`NAMEPLATE_SPEED`] of it,
    /// else over ± [`SPEED_CHECK`], when that is confident, outside the speeds searched,
    /// and at least as strong as the estimate within them: the given speed is probably
    /// wrong, and the fault lines were searched at the wrong place
    /// ([`DiagnosisReport::speed_warning`]).
    pub speed_check: Option<SpeedEstimate>,
    /// The shaft frequency the fault frequencies are centred on (Hz).
    pub shaft_hz: f64,
    /// The shaft frequencies the fault lines were searched for (Hz, before the slip): the
    /// given range, or with only a range given and a confident estimate from the shaft
    /// harmonics, that estimate ± [`SPEED_UNCERTAINTY`] within the range.
    pub shaft_range_hz: (f64, f64),
    /// Fault frequencies at that speed.
    pub fault_frequencies: FaultFrequencies,
    /// Each fault's search: the range of fundamentals its combs tried (Hz; the speed range
    /// widened by the slip) and its sideband ratios.
    pub searches: Vec<CombSearch>,
    /// The kurtogram of the prewhitened signal, when [`BearingDiagnosis::kurtogram`] asks
    /// for it (reported only: the bands are chosen by the fault evidence,
    /// [`crate::methods::bands`]).
    pub kurtogram: Option<Kurtogram>,
    /// Its most impulsive band.
    pub band: Option<KurtogramBand>,
    /// The squared envelope spectrum of the strongest fault's best band (the figure's main
    /// panel).
    pub envelope: EnvelopeSpectrum,
    /// The whole-band squared envelope spectrum.
    pub envelope_whitened: EnvelopeSpectrum,
    /// The band search: every band's spectrum and each fault's best band.
    pub bands: BandSearch,
    /// The evidence of each method.
    pub methods: Vec<MethodEvidence>,
    /// The feature plot's own result, when it ran.
    pub feature_plot: Option<AnalysisResult>,
    /// Why the feature plot did not run (a record too short for its regions, ...).
    pub feature_plot_skipped: Option<String>,
    /// The decision.
    pub decision: Decision,
    /// A record longer than [`MAX_PIECE_S`]: how it was cut (the evidence is combined over
    /// the pieces, the spectra are those of the piece shown; [`pieces`]). `None`: the
    /// whole record is one spectrum.
    pub pieces: Option<Pieces>,
    /// The shaft's own comb in the whole-band envelope when it reaches
    /// [`SHAFT_COMB_BITS`] ([`crate::methods::shaft_lines`]): the shaft modulates the
    /// envelope (an inner-race fault carried through the load zone) or something strikes
    /// once a turn (looseness, a rub); a fault's lines on it were not counted
    /// ([`DiagnosisReport::shaft_lines_warning`]).
    pub shaft_lines: Option<ShaftComb>,
}

/// A dead or constant sensor: no diagnosis is possible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoSignal {
    /// The record's standard deviation.
    pub std_dev: f64,
    /// Its mean.
    pub mean: f64,
}

impl BearingDiagnosis {
    /// The pipeline with the calibrated thresholds, [`SLIP`], the feature plot on and the
    /// kurtogram off.
    pub fn new(kinematics: BearingKinematics, speed: ShaftSpeed) -> Self {
        Self {
            kinematics,
            speed,
            slip: SLIP,
            thresholds: CALIBRATED,
            feature_plot: true,
            kurtogram: false,
        }
    }

    /// Whether `signal` carries no vibration (constant within rounding): `Some` with its
    /// statistics for a dead sensor.
    pub fn no_signal(signal: &[f64]) -> Option<NoSignal> {
        if signal.is_empty() {
            return None;
        }
        let n = signal.len() as f64;
        let mean = signal.iter().sum::<f64>() / n;
        let var = signal.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
        let sd = var.sqrt();
        (sd <= 1e-9 * mean.abs().max(f64::MIN_POSITIVE) || sd == 0.0)
            .then_some(NoSignal { std_dev: sd, mean })
    }

    /// The shaft frequency the fault frequencies are centred on and the range of shaft
    /// frequencies their lines are searched for (Hz). A nominal speed: itself and its
    /// uncertainty (the shaft harmonics can sit near electrical lines, and a fault comb over
    /// the whole range finds the speed its lines show). Only a range: a confident
    /// shaft-harmonic estimate ± [`SPEED_UNCERTAINTY`] within it, else the whole range about
    /// its centre. A fault comb free to choose its speed over a wide range meets the
    /// machine's other periodic modulations (on the CWRU rig the ball comb over 1000–2000 rpm
    /// met the 120 Hz electrical lines and called the healthy recording a ball fault), and
    /// every fault of one bearing turns with the same shaft.
    pub fn searched_shaft(&self, estimate: &SpeedEstimate) -> (f64, (f64, f64)) {
        let (lo, hi) = self.speed.range_hz();
        match self.speed {
            ShaftSpeed::Range { .. } if estimate.confident => {
                let f = estimate.estimated_hz;
                let range = (
                    (f * (1.0 - SPEED_UNCERTAINTY)).max(lo),
                    (f * (1.0 + SPEED_UNCERTAINTY)).min(hi),
                );
                (f, range)
            }
            _ => (self.speed.center_hz(), (lo, hi)),
        }
    }

    /// The ranges the shaft harmonics are checked over ([`DiagnosisReport::speed_check`]) and
    /// the shaft's own lines may be looked for: ± [`SPEED_CHECK`] and ± [`NAMEPLATE_SPEED`]
    /// of a nominal speed, below the Nyquist frequency (none for a range).
    fn speed_check_range(&self, fs: f64) -> Option<((f64, f64), (f64, f64))> {
        let ShaftSpeed::Nominal { hz, .. } = self.speed else {
            return None;
        };
        let range = |r: f64| {
            let top = (hz * (1.0 + r)).min(0.999 * fs / 2.0);
            let bottom = hz * (1.0 - r);
            (bottom < top).then_some((bottom, top))
        };
        Some((range(SPEED_CHECK)?, range(NAMEPLATE_SPEED)?))
    }

    /// The wide estimate when it contradicts the speeds `searched`: confident, outside
    /// them, and at least as strong as the estimate `within` them.
    fn contradicts(
        within: &SpeedEstimate,
        wide: SpeedEstimate,
        searched: (f64, f64),
    ) -> Option<SpeedEstimate> {
        let outside = !(searched.0..=searched.1).contains(&wide.estimated_hz);
        let stronger = !within.confident || wide.evidence_bits >= within.evidence_bits;
        (wide.confident && outside && stronger).then_some(wide)
    }

    fn searches(&self, shaft: (f64, f64), f: &FaultFrequencies) -> Vec<CombSearch> {
        let fr = f.shaft_hz;
        [
            (FaultKind::InnerRace, f.bpfi_hz),
            (FaultKind::OuterRace, f.bpfo_hz),
            (FaultKind::Ball, f.ball_fault_hz),
        ]
        .into_iter()
        .map(|(kind, hz)| {
            let order = hz / fr;
            CombSearch {
                kind,
                fundamental_hz: (
                    order * shaft.0 * (1.0 - self.slip),
                    order * shaft.1 * (1.0 + self.slip),
                ),
                shaft_ratio: 1.0 / order,
                cage_ratio: f.ftf_hz / hz,
            }
        })
        .collect()
    }

    /// Runs the pipeline on `signal` sampled at `fs`: on its first copy when it is exact
    /// copies of one stretch ([`checks::repetition_period`]), in pieces of at most
    /// [`MAX_PIECE_S`] with their evidence combined when it is longer ([`pieces`]).
    ///
    /// # Errors
    ///
    /// Input errors (non-finite samples, fs ≤ 0, fewer than 256 samples),
    /// [`FeatureError::InvalidSetting`] for a bad speed or slip, [`FeatureError::AboveNyquist`] when
    /// the fault frequencies do not fit below f_s/2, and [`FeatureError::InvalidSetting`]
    /// named "signal" for a constant signal (check with [`BearingDiagnosis::no_signal`]
    /// first to report it as such).
    pub fn run(&self, signal: &[f64], fs: f64) -> Result<DiagnosisReport, FeatureError> {
        // FFT plans (their twiddle factors cost as much as a transform) are kept per thread
        // for the next record of the same length, and only for that length: a record of
        // another length starts a new planner, so that diagnosing files of many lengths
        // does not accumulate plans. A nested call (rayon may run another diagnosis on this
        // thread while the feature plot waits) gets a planner of its own.
        thread_local! {
            static PLANNER: std::cell::RefCell<(usize, rustfft::FftPlanner<f64>)> =
                std::cell::RefCell::new((0, rustfft::FftPlanner::new()));
        }
        PLANNER.with(|cell| match cell.try_borrow_mut() {
            Ok(mut cached) => {
                if cached.0 != signal.len() {
                    *cached = (signal.len(), rustfft::FftPlanner::new());
                }
                self.run_with(&mut cached.1, signal, fs)
            }
            Err(_) => self.run_with(&mut rustfft::FftPlanner::new(), signal, fs),
        })
    }

    /// [`BearingDiagnosis::run`] with a caller's FFT planner.
    ///
    /// # Errors
    ///
    /// As [`BearingDiagnosis::run`].
    pub fn run_with(
        &self,
        planner: &mut rustfft::FftPlanner<f64>,
        signal: &[f64],
        fs: f64,
    ) -> Result<DiagnosisReport, FeatureError> {
        self.check(signal, fs)?;
        // Pasted copies of one stretch: the first copy ([`checks::repetition_period`]).
        let signal = checks::first_copy(signal);
        let count = pieces::piece_count(signal.len(), fs);
        if count == 1 {
            return self.run_piece(planner, signal, fs, false).map(|(r, _)| r);
        }
        // A long record: the fewest equal pieces of at most MAX_PIECE_S, their evidence
        // combined ([`pieces`]).
        let len = signal.len() / count;
        let parts = signal
            .chunks_exact(len)
            .take(count)
            .map(|piece| {
                // A piece can be dead where the record is not (a sensor that dropped out).
                self.check(piece, fs)?;
                self.run_piece(planner, piece, fs, true)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(pieces::combine(parts, len as f64 / fs))
    }

    /// The checks of the settings and the record that every piece shares.
    fn check(&self, signal: &[f64], fs: f64) -> Result<(), FeatureError> {
        FeatureError::check_signal(signal, fs, 256)?;
        self.speed.check()?;
        if !(0.0..0.5).contains(&self.slip) {
            return Err(FeatureError::InvalidSetting {
                name: "slip",
                value: self.slip,
                range: "[0, 0.5)",
            });
        }
        if let Some(dead) = Self::no_signal(signal) {
            return Err(FeatureError::InvalidSetting {
                name: "signal standard deviation (constant signal: check the sensor)",
                value: dead.std_dev,
                range: "> 0",
            });
        }
        Ok(())
    }

    /// The pipeline on one spectrum's worth of record (checked by [`Self::check`]); with
    /// `own_table`, also every
    /// envelope method's own margin of each fault without each other fault's lines (what
    /// [`pieces::combine`] needs).
    fn run_piece(
        &self,
        planner: &mut rustfft::FftPlanner<f64>,
        signal: &[f64],
        fs: f64,
        own_table: bool,
    ) -> Result<(DiagnosisReport, pieces::OwnTable), FeatureError> {
        let nyquist = fs / 2.0;
        let (lo, hi) = self.speed.range_hz();
        // 2. Speed.
        let within = (lo, hi.min(0.999 * nyquist));
        let (speed, speed_check, near) = match self.speed_check_range(fs) {
            Some((wide, near)) => {
                let [speed, wide, near] =
                    refine_shaft_speeds_with(planner, signal, fs, [within, wide, near])?;
                // A confident estimate within a nameplate's error is the likelier one: on
                // the CWRU rig a comb at 0.8 × the shaft speed is as strong as the shaft's.
                let check = Self::contradicts(&speed, near, (lo, hi))
                    .or_else(|| Self::contradicts(&speed, wide, (lo, hi)));
                (speed, check, Some(near))
            }
            None => (
                refine_shaft_speed_with(planner, signal, fs, within.0, within.1)?,
                None,
                None,
            ),
        };
        let (shaft, shaft_range) = self.searched_shaft(&speed);
        let freqs = self.kinematics.fault_frequencies(shaft)?;
        let searches = self.searches(shaft_range, &freqs);
        let f_max = searches
            .iter()
            .map(|s| s.fundamental_hz.1)
            .fold(0.0, f64::max);
        if f_max >= nyquist {
            return Err(FeatureError::AboveNyquist {
                what: "highest fault frequency searched".into(),
                frequency_hz: f_max,
                nyquist_hz: nyquist,
            });
        }
        let max_hz = (3.0 * f_max + shaft_range.1) * 1.05;
        // 3. Prewhitening: one FFT gives the whitened spectrum the bands are cut from, one
        // inverse FFT the whitened signal of the feature plot (and the kurtogram).
        let (spectrum, white) = SignalSpectrum::whitened_with(planner, signal, fs);
        // 4. Methods: every band of the tree (the whole band, its level 0, among them), the
        // kurtogram (when asked).
        let min_band = (MIN_BAND_FACTOR * f_max).min(nyquist);
        // The shaft's own lines are looked for at the speed its raw harmonics show, beyond
        // the given speed's range too (within ± NAMEPLATE_SPEED) when their comb there
        // carries the evidence the shaft's lines need and more than within it (a nameplate
        // speed a few per cent off: the fault combs' slip allowance still reaches the
        // fault's lines, but the shaft's harmonics lie where the shaft turns).
        let lines_speed = near
            .filter(|w| {
                !(lo..=hi).contains(&w.estimated_hz)
                    && w.evidence_bits >= SPEED_CONFIDENCE_BITS
                    && w.evidence_bits > speed.evidence_bits
            })
            .unwrap_or(speed);
        let shaft_lines = Some(ShaftSearch::from_estimate(&lines_speed, self.slip));
        let bands = search_bands_beside_shaft_with(
            planner,
            &spectrum,
            &tree_bands(fs, min_band, MAX_BAND_LEVEL),
            &searches,
            max_hz,
            shaft_lines,
        )?;
        let whole = bands
            .bands
            .iter()
            .position(|b| b.level == 0.0)
            .map(|i| bands.spectra[i].clone())
            .expect("the tree holds the whole band");
        let kgram = if self.kurtogram {
            let depth = ((nyquist / min_band).log2().floor().max(1.0) as usize)
                .min(max_level(signal.len()));
            let k = kurtogram(&white, fs, depth)?;
            let band = k.best(min_band).unwrap_or(KurtogramBand {
                level: 0.0,
                center_hz: nyquist / 2.0,
                bandwidth_hz: nyquist,
                kurtosis: 0.0,
            });
            Some((k, band))
        } else {
            None
        };
        let mut methods = vec![
            self.envelope_evidence(Method::EnvelopeWhitened, &whole, &searches, shaft_lines),
            MethodEvidence {
                method: Method::EnvelopeBands,
                band_hz: None,
                faults: searches
                    .iter()
                    .enumerate()
                    .map(|(i, s)| {
                        let (b, spectrum, e) = bands.best_of(i);
                        let band = (b.low_hz, b.high_hz);
                        self.method_fault(Method::EnvelopeBands, s, e, spectrum, band)
                    })
                    .collect(),
            },
        ];
        let (plot, skipped) = if self.feature_plot {
            // The feature plot of the whitened signal (its own whitening switched off: the
            // same result without a second pair of FFTs).
            // Centred on the given speed (a contradicting speed-check estimate is not used:
            // on rigid machines at high loads the ball-pass compliance comb can pass for
            // one, and `model_generalization` then lost margins of 11 → 4.8).
            let analysis = BearingAnalysis::new(self.kinematics, shaft).map(|mut a| {
                a.preprocessing.whiten = false;
                a
            });
            match analysis.and_then(|a| a.run(&white, fs, None)) {
                Ok(r) => (Some(r), None),
                Err(e) => (None, Some(e.to_string())),
            }
        } else {
            (None, Some("switched off".to_string()))
        };
        // The shaft's own comb in the whole-band envelope (reported; with the speed the raw
        // spectrum fixes, it also mutes the feature plot's regions that hold a shaft
        // order n/2: `MethodFault::shaft_order`).
        let shaft_comb = shaft_lines
            .and_then(|search| score_shaft_comb(&whole, &search, &[]))
            .filter(|c| c.score >= SHAFT_COMB_BITS);
        let locked_shaft_hz = shaft_comb
            .as_ref()
            .filter(|_| shaft_lines.is_some_and(|s| s.locked()))
            .map(|c| c.shaft_hz);
        if let Some(r) = &plot {
            let t = self.thresholds.feature_plot;
            methods.push(MethodEvidence {
                method: Method::FeaturePlot,
                band_hz: None,
                faults: FaultKind::ALL
                    .into_iter()
                    .filter_map(|k| r.diagnosis.indicator(k).map(|i| (k, i)))
                    .map(|(kind, i)| MethodFault {
                        kind,
                        score: i.value,
                        threshold: t,
                        margin: i.value / t,
                        fundamental_hz: i.peak_frequency_hz,
                        lines: Vec::new(),
                        band_metrics: Vec::new(),
                        total_band_power: None,
                        band_hz: None,
                        shaft_order: locked_shaft_hz.and_then(|f| {
                            shaft_order_within(
                                f,
                                i.center_hz - i.half_width_hz,
                                i.center_hz + i.half_width_hz,
                            )
                        }),
                    })
                    .collect(),
            });
        }
        // 5. Decision.
        let index = |k: FaultKind| searches.iter().position(|s| s.kind == k);
        // The weaker fault in `spec` without the lines the stronger fault explains at the
        // fundamental the stronger fault shows there.
        let without = |spec: &EnvelopeSpectrum, weak: &CombSearch, strong: &CombSearch| {
            let s = score_fault_beside_shaft(spec, strong, shaft_lines, SHAFT_COMB_BITS, &[]);
            let excluded = explained_intervals(spec, strong, s.fundamental_hz, self.slip);
            score_fault_beside_shaft(spec, weak, shaft_lines, SHAFT_COMB_BITS, &excluded)
        };
        let own = |method: Method, weaker: FaultKind, stronger: FaultKind| -> Option<f64> {
            let (spec, cost) = match method {
                Method::EnvelopeWhitened => (&whole, 0.0),
                // The weaker fault in its own best band, the stronger fault's lines at the
                // fundamental the stronger fault shows there taken away.
                Method::EnvelopeBands => (bands.best_of(index(weaker)?).1, bands.cost_bits),
                // The feature plot cannot take the stronger fault's lines away: its
                // indicator in the weaker fault's region answers to any periodicity there,
                // the stronger fault's shaft harmonics and sidebands included (on a 6203,
                // 2·BSF lies within 0.4 % of 4 f_r and BPFO within 2 % of 3 f_r, and an
                // inner-race fault fills the envelope with shaft harmonics). So it gives
                // no support of its own: the weaker fault needs an envelope method.
                Method::FeaturePlot => return None,
            };
            let again = without(spec, &searches[index(weaker)?], &searches[index(stronger)?]);
            Some((again.score - cost) / self.thresholds.get(method, weaker))
        };
        // A band of its own: a band where the weaker fault, without the stronger one's
        // lines, scores at least as high as the stronger one does there.
        let own_band = |weaker: FaultKind, stronger: FaultKind| -> Option<f64> {
            let (w, st) = (index(weaker)?, index(stronger)?);
            let threshold = self.thresholds.get(Method::EnvelopeBands, weaker);
            let (weak_search, strong_search) = (&searches[w], &searches[st]);
            let mut best = 0.0f64;
            for (b, spec) in bands.spectra.iter().enumerate() {
                let strong_here = bands.scores[st][b];
                // Taking lines away only lowers a score: a band where the weaker fault
                // scores below the stronger one, or below the best so far, cannot count.
                let weak_here = bands.scores[w][b];
                if weak_here < strong_here || weak_here - bands.cost_bits <= best * threshold {
                    continue;
                }
                let again = without(spec, weak_search, strong_search);
                if again.score >= strong_here {
                    best = best.max((again.score - bands.cost_bits) / threshold);
                }
            }
            Some(best)
        };
        let decision = decide(&methods, own, own_band);
        let mut table = pieces::OwnTable::default();
        if own_table {
            for weak in FaultKind::ALL {
                for strong in FaultKind::ALL.into_iter().filter(|&k| k != weak) {
                    for m in pieces::ENVELOPE_METHODS {
                        table.margins.push((m, weak, strong, own(m, weak, strong)));
                    }
                    table.bands.push((weak, strong, own_band(weak, strong)));
                }
            }
        }
        // The spectrum of the verdict's fault (the strongest fault's best band).
        let shown = decision
            .faults
            .first()
            .and_then(|f| index(f.kind))
            .map_or_else(|| whole.clone(), |i| bands.best_of(i).1.clone());
        let report = DiagnosisReport {
            speed,
            speed_check,
            shaft_hz: shaft,
            shaft_range_hz: shaft_range,
            fault_frequencies: freqs,
            searches,
            kurtogram: kgram.as_ref().map(|k| k.0.clone()),
            band: kgram.map(|k| k.1),
            envelope: shown,
            envelope_whitened: whole,
            bands,
            methods,
            feature_plot: plot,
            feature_plot_skipped: skipped,
            decision,
            pieces: None,
            shaft_lines: shaft_comb,
        };
        Ok((report, table))
    }

    fn method_fault(
        &self,
        method: Method,
        search: &CombSearch,
        e: &FaultEvidence,
        spectrum: &EnvelopeSpectrum,
        band: (f64, f64),
    ) -> MethodFault {
        let t = self.thresholds.get(method, search.kind);
        // Each measured line's search window, as the comb searched it.
        let windows: Vec<Option<(f64, f64)>> = e
            .lines
            .iter()
            .map(|l| {
                l.line.map(|m| {
                    let w = line_half_width(spectrum, m.expected_hz);
                    (m.expected_hz - w, m.expected_hz + w)
                })
            })
            .collect();
        let measured: Vec<(f64, f64)> = windows.iter().flatten().copied().collect();
        MethodFault {
            kind: search.kind,
            score: e.score,
            threshold: t,
            margin: e.score / t,
            fundamental_hz: e.fundamental_hz,
            lines: e.lines.clone(),
            band_metrics: windows
                .iter()
                .map(|w| w.and_then(|(a, b)| spectrum.band_metrics(a, b)))
                .collect(),
            total_band_power: Some(spectrum.total_band_power(&measured)),
            band_hz: Some(band),
            shaft_order: None,
        }
    }

    fn envelope_evidence(
        &self,
        method: Method,
        spectrum: &EnvelopeSpectrum,
        searches: &[CombSearch],
        shaft: Option<ShaftSearch>,
    ) -> MethodEvidence {
        MethodEvidence {
            method,
            band_hz: Some(spectrum.band_hz),
            faults: searches
                .iter()
                .map(|s| {
                    let e = score_fault_beside_shaft(spectrum, s, shaft, SHAFT_COMB_BITS, &[]);
                    self.method_fault(method, s, &e, spectrum, spectrum.band_hz)
                })
                .collect(),
        }
    }
}

impl DiagnosisReport {
    /// The shaft speed the verdict's fault lines show (Hz): the reported strongest fault's
    /// fundamental times its search's shaft ratio (shaft turns per BPFI, BPFO or 2·BSF);
    /// none for a healthy verdict.
    pub fn fault_line_speed_hz(&self) -> Option<f64> {
        let x = self.decision.faults.first().filter(|x| x.reported)?;
        let found = self.method(x.method)?.fault(x.kind)?.fundamental_hz;
        let search = self.searches.iter().find(|s| s.kind == x.kind)?;
        Some(found * search.shaft_ratio)
    }

    /// The warning of a given speed the shaft harmonics contradict
    /// ([`DiagnosisReport::speed_check`]), in rpm.
    pub fn speed_warning(&self) -> Option<String> {
        let w = self.speed_check?;
        let (lo, hi) = self.shaft_range_hz;
        Some(format!(
            "the shaft harmonics show {:.1} rpm ({:.0} bits), outside the {:.1}-{:.1} rpm \
             searched: the fault lines were looked for at the given speed; check it, or give \
             only a speed range",
            w.estimated_hz * 60.0,
            w.evidence_bits,
            lo * 60.0,
            hi * 60.0
        ))
    }

    /// The warning of the shaft's own lines ([`DiagnosisReport::shaft_lines`]) beside a
    /// healthy verdict: something strikes once a turn. (Beside a fault they can be its
    /// own modulation: an inner-race fault carried through the load zone, an outer-race
    /// fault under a rotating load.)
    pub fn shaft_lines_warning(&self) -> Option<String> {
        let c = self.shaft_lines.as_ref()?;
        (self.decision.verdict == Verdict::Healthy).then(|| {
            format!(
                "the envelope shows the shaft's own harmonics (n × {:.2} Hz, {:.0} bits): \
                 something strikes once a turn (looseness, a rub, a coupling?); fault lines \
                 on them were not counted",
                c.shaft_hz, c.score
            )
        })
    }

    /// The verdict.
    pub fn verdict(&self) -> Verdict {
        self.decision.verdict
    }

    /// The evidence of `method` (`None` for a method that did not run, e.g. the feature plot
    /// of a record too short for its regions).
    pub fn method(&self, method: Method) -> Option<&MethodEvidence> {
        self.methods.iter().find(|e| e.method == method)
    }
}

/// The lowest order n/2 ≥ 1 (n a whole number) of `shaft_hz` from `low_hz` to `high_hz`,
/// if any.
fn shaft_order_within(shaft_hz: f64, low_hz: f64, high_hz: f64) -> Option<f64> {
    let half = 0.5 * shaft_hz;
    let n = (low_hz / half).ceil().max(2.0);
    (n * half <= high_hz).then_some(0.5 * n)
}

#[cfg(test)]
mod tests {
    use super::shaft_order_within;

    #[test]
    fn feature_plot_regions_find_the_shaft_orders_they_hold() {
        // The SKF 6205 at 29.95 Hz, regions ± 3 %: BPFO 3.585 f_r holds 3.5, BPFI 5.415 f_r
        // 5.5, 2·BSF 4.714 f_r (4.57–4.86) no multiple of ½; the 6203's BPFI 4.947 f_r holds 5.
        let fr = 29.95;
        let region = |order: f64| (order * fr * 0.97, order * fr * 1.03);
        let within = |order: f64| {
            let (lo, hi) = region(order);
            shaft_order_within(fr, lo, hi)
        };
        assert_eq!(within(3.585), Some(3.5));
        assert_eq!(within(5.415), Some(5.5));
        assert_eq!(within(4.714), None);
        assert_eq!(within(4.947), Some(5.0));
        // The lowest order counted is 1 (½ f_r is not a once-a-turn event's).
        assert_eq!(shaft_order_within(fr, 0.1 * fr, 0.6 * fr), None);
        assert_eq!(shaft_order_within(fr, 0.1 * fr, 1.1 * fr), Some(1.0));
    }
}
