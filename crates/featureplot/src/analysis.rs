//! The diagnostic algorithm of the dissertation's figure 34, end to end: preprocess the
//! vibration signal, compute the frequency feature plot over the band of the fault regions,
//! subtract a healthy baseline when one is given (residual feature plot), and turn the
//! regions' peaks into indicators and a diagnosis. The spectral reference methods run on
//! the same regions with the same indicator.

use crate::diagnosis::{diagnose_curve, Diagnosis, DiagnosisConfig, FaultRegion, Isolation};
use crate::error::FeatureError;
use crate::feature_plot::{FeaturePlot, FeaturePlotter, SegmentRange};
use crate::features::Feature;
use crate::kinematics::{BearingKinematics, FaultFrequencies};
use crate::preprocess::{decimation_factor, Preprocessing};
use crate::spectral::{select_envelope_band, squared_envelope_spectrum, welch_psd, Spectrum};

/// A healthy reference recording.
#[derive(Debug, Clone, Copy)]
pub struct Baseline<'a> {
    /// Samples.
    pub samples: &'a [f64],
    /// Sampling rate (Hz). When it is an integer multiple of the analysed signal's rate,
    /// the baseline is decimated by that factor (with the anti-alias filter) first.
    pub fs: f64,
}

/// Settings of a bearing diagnosis.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingAnalysis {
    /// Bearing geometry.
    pub kinematics: BearingKinematics,
    /// Shaft frequency (Hz).
    pub shaft_hz: f64,
    /// Preprocessing of the signal (and of the baseline).
    pub preprocessing: Preprocessing,
    /// The time feature of the plot (default: shape factor).
    pub feature: Feature,
    /// Regions, threshold, isolation rule.
    pub config: DiagnosisConfig,
    /// Further characteristic frequencies to watch (name, Hz), e.g. a gear mesh.
    pub extra_frequencies: Vec<(String, f64)>,
    /// Length of the windows whose feature plots are averaged (s); `None`: one plot of the
    /// whole record. See [`BearingAnalysis::new`].
    pub window_s: Option<f64>,
}

/// Everything a diagnosis computed.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisResult {
    /// The verdict and the indicators.
    pub diagnosis: Diagnosis,
    /// Fault frequencies at the given speed.
    pub fault_frequencies: FaultFrequencies,
    /// The regions used.
    pub regions: Vec<FaultRegion>,
    /// Feature plot of the preprocessed signal over the search band.
    pub plot: FeaturePlot,
    /// Residual plot against the baseline, if one was given (the diagnosis used it).
    pub residual: Option<FeaturePlot>,
    /// Sampling rate after preprocessing (Hz).
    pub sampling_hz: f64,
}

impl BearingAnalysis {
    /// Default settings for a bearing at a shaft speed: cepstral pre-whitening then |x − x̄|
    /// (see [`crate::preprocess`] for why), shape factor, [`DiagnosisConfig::default`], and
    /// plots of 1 s windows averaged.
    ///
    /// Why windows: segment averaging with a fixed n is coherent only while the fault period
    /// stays put. Over 10 s an inner-race fault at 160 Hz passes 1600 times, and a shaft-speed
    /// drift of 0.1 % shifts the last impulse by 1.6 periods against the first, which
    /// averages the signature away. Within 1 s (the dissertation's record length) the same
    /// drift shifts it by 0.16 periods; averaging the plots of successive windows then
    /// reduces the noise of the plot without needing the speed to hold for the whole record.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] for a non-positive shaft speed.
    pub fn new(kinematics: BearingKinematics, shaft_hz: f64) -> Result<Self, FeatureError> {
        kinematics.fault_frequencies(shaft_hz)?;
        Ok(Self {
            kinematics,
            shaft_hz,
            preprocessing: Preprocessing::default().with_whitening(true),
            feature: Feature::ShapeFactor,
            config: DiagnosisConfig::default(),
            extra_frequencies: Vec::new(),
            window_s: Some(1.0),
        })
    }

    /// The fault regions (bearing regions plus the extra frequencies).
    ///
    /// # Errors
    ///
    /// As [`FaultRegion::new`].
    pub fn regions(&self) -> Result<Vec<FaultRegion>, FeatureError> {
        let freqs = self.kinematics.fault_frequencies(self.shaft_hz)?;
        let mut regions = FaultRegion::bearing_regions(&freqs, self.config.relative_tolerance)?;
        let builtin: Vec<String> = regions.iter().map(|r| r.name.clone()).collect();
        for (k, (name, _)) in self.extra_frequencies.iter().enumerate() {
            if builtin.contains(name) || self.extra_frequencies[..k].iter().any(|(n, _)| n == name)
            {
                return Err(FeatureError::DuplicateRegion {
                    name: name.clone(),
                    builtin: builtin.join(", "),
                });
            }
        }
        for (name, f) in &self.extra_frequencies {
            regions.push(FaultRegion::new(
                name.clone(),
                None,
                *f,
                self.config.relative_tolerance,
            )?);
        }
        Ok(regions)
    }

    /// The bearing's own fault regions (without the extra frequencies).
    fn bearing_regions(&self) -> Result<Vec<FaultRegion>, FeatureError> {
        let freqs = self.kinematics.fault_frequencies(self.shaft_hz)?;
        FaultRegion::bearing_regions(&freqs, self.config.relative_tolerance)
    }

    /// Checks that every region can be seen in a signal of `len` samples at `fs`.
    fn check_resolvable(
        &self,
        regions: &[FaultRegion],
        len: usize,
        fs: f64,
    ) -> Result<(), FeatureError> {
        let nyquist = fs / 2.0;
        let lowest = fs / (len / 2).max(1) as f64;
        for r in regions {
            if r.center_hz >= nyquist {
                return Err(FeatureError::AboveNyquist {
                    what: format!("fault frequency '{}'", r.name),
                    frequency_hz: r.center_hz,
                    nyquist_hz: nyquist,
                });
            }
            if r.center_hz < lowest {
                return Err(FeatureError::Unresolvable {
                    what: format!("fault frequency '{}'", r.name),
                    frequency_hz: r.center_hz,
                    low_hz: lowest,
                    high_hz: nyquist,
                });
            }
        }
        Ok(())
    }

    /// The band plotted: the search range, widened by one region half-width on each side,
    /// clipped to what the signal resolves.
    fn plot_band(&self, regions: &[FaultRegion], len: usize, fs: f64) -> SegmentRange {
        let (lo, hi) = self.config.search_for(regions);
        let lowest = fs / (len / 2) as f64;
        let highest = fs / 2.0;
        SegmentRange::Band {
            low_hz: (lo * (1.0 - self.config.relative_tolerance)).max(lowest),
            high_hz: (hi * (1.0 + self.config.relative_tolerance)).min(highest),
        }
    }

    /// Preprocesses and plots one signal.
    fn plot_signal(
        &self,
        samples: &[f64],
        fs: f64,
        preprocessing: &Preprocessing,
        regions: &[FaultRegion],
    ) -> Result<(FeaturePlot, f64), FeatureError> {
        let (y, fs) = preprocessing.apply(samples, fs)?;
        let window = match self.window_s {
            Some(w) if w > 0.0 && w.is_finite() => ((w * fs).round() as usize).max(4),
            Some(w) => {
                return Err(FeatureError::InvalidSetting {
                    name: "window (s)",
                    value: w,
                    range: "(0, ∞)",
                })
            }
            None => y.len(),
        };
        // Records shorter than two windows are plotted whole.
        let window = if y.len() < 2 * window {
            y.len()
        } else {
            window
        };
        self.check_resolvable(regions, window, fs)?;
        let range = self.plot_band(regions, window, fs);
        let plotter = FeaturePlotter::new(self.feature.into())?;
        let mut windows = y.chunks_exact(window);
        let mut plot = plotter.compute(windows.next().unwrap_or(&y), fs, range)?;
        let mut count = 1.0;
        for w in windows {
            plot.accumulate(&plotter.compute(w, fs, range)?);
            count += 1.0;
        }
        plot.scale(1.0 / count);
        Ok((plot, fs))
    }

    /// Runs the diagnosis of `signal` sampled at `fs`.
    ///
    /// # Errors
    ///
    /// Input errors (empty or non-finite samples, fs ≤ 0), [`FeatureError::AboveNyquist`]
    /// or [`FeatureError::Unresolvable`] when a fault frequency cannot be seen in this
    /// signal, [`FeatureError::ZeroMean`] when the preprocessing leaves a zero-mean signal
    /// (rectification switched off).
    pub fn run(
        &self,
        signal: &[f64],
        fs: f64,
        baseline: Option<Baseline<'_>>,
    ) -> Result<AnalysisResult, FeatureError> {
        let regions = self.regions()?;
        let (plot, fs_used) = self.plot_signal(signal, fs, &self.preprocessing, &regions)?;
        let residual = match baseline {
            None => None,
            Some(b) => {
                FeatureError::check_fs(b.fs)?;
                let mut pre = self.preprocessing.clone();
                pre.decimation = decimation_factor(b.fs, fs_used).unwrap_or(1);
                let (base_plot, _) = self.plot_signal(b.samples, b.fs, &pre, &regions)?;
                Some(plot.residual(&base_plot)?)
            }
        };
        let curve = residual.as_ref().unwrap_or(&plot);
        let values = curve
            .values(self.feature)
            .ok_or(FeatureError::EmptySelection { what: "feature" })?;
        let config = if residual.is_some() {
            DiagnosisConfig {
                threshold: self.config.residual_threshold,
                ..self.config.clone()
            }
        } else {
            self.config.clone()
        };
        // The indicators' statistics come from the bearing's own search range: a further
        // watched frequency widens the plot, never the range the built-in indicators are
        // measured against.
        let config = DiagnosisConfig {
            search_hz: Some(self.config.search_for(&self.bearing_regions()?)),
            ..config
        };
        let diagnosis = diagnose_curve(&curve.frequencies_hz(), values, &regions, &config)?;
        Ok(AnalysisResult {
            diagnosis,
            fault_frequencies: self.kinematics.fault_frequencies(self.shaft_hz)?,
            regions,
            plot,
            residual,
            sampling_hz: fs_used,
        })
    }

    /// The reference diagnosis by a spectral method on the same regions and indicator, with
    /// the method's own calibrated threshold ([`SpectralMethod::threshold`]).
    ///
    /// # Errors
    ///
    /// As [`BearingAnalysis::run`], plus the spectral methods' errors.
    pub fn run_spectral(
        &self,
        signal: &[f64],
        fs: f64,
        method: SpectralMethod,
    ) -> Result<(Diagnosis, Spectrum), FeatureError> {
        let regions = self.regions()?;
        // The spectral methods see the signal itself (decimated, band-passed if asked), not
        // whitened or rectified.
        let mut pre = self.preprocessing.clone();
        pre.rectify = false;
        pre.whiten = false;
        pre.derivative = 0;
        let (y, fs) = pre.apply(signal, fs)?;
        self.check_resolvable(&regions, y.len(), fs)?;
        let search = self.config.search_for(&regions);
        let (spectrum, curve) = match method {
            SpectralMethod::Welch => {
                let seg = welch_segment(y.len());
                let s = welch_psd(&y, fs, seg)?;
                // PSDs span decades: the indicator is taken on the logarithm.
                let curve: Vec<f64> = s.values.iter().map(|v| v.max(1e-300).log10()).collect();
                (s, curve)
            }
            SpectralMethod::Envelope { band_hz } => {
                let (lo, hi) = match band_hz {
                    Some(b) => b,
                    None => select_envelope_band(&y, fs, 10.0 * search.1)?,
                };
                let s = squared_envelope_spectrum(&y, fs, lo, hi, 1.5 * search.1)?;
                let curve = s.values.clone();
                (s, curve)
            }
        };
        let freqs = self.kinematics.fault_frequencies(self.shaft_hz)?;
        let config = DiagnosisConfig {
            threshold: method.threshold(),
            isolation: Isolation::Sidebands {
                modulation_hz: vec![freqs.shaft_hz, freqs.ftf_hz],
            },
            ..self.config.clone()
        };
        let diagnosis = diagnose_curve(&spectrum.frequencies_hz, &curve, &regions, &config)?;
        Ok((diagnosis, spectrum))
    }
}

/// Detection threshold of the squared-envelope-spectrum method's indicator, calibrated on
/// the same healthy records and by the same rule as [`crate::DEFAULT_THRESHOLD`]: the
/// calibration's largest value, 5.43, rounded up (99.5th percentile 4.37).
pub const ENVELOPE_THRESHOLD: f64 = 6.0;

/// Detection threshold of the Welch-PSD method's indicator (on log10 PSD), calibrated on the
/// same healthy records and by the same rule as [`crate::DEFAULT_THRESHOLD`]: the largest
/// value, 24.28, rounded up (99.5th percentile 21.88; shaft harmonics and other discrete
/// lines in the search range give the raw spectrum large robust scores).
pub const WELCH_THRESHOLD: f64 = 25.0;

/// A spectral reference method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpectralMethod {
    /// Welch PSD of the raw signal (segment: the power of two ≥ N/4, capped at N).
    Welch,
    /// Squared envelope spectrum of a band: given, or selected by kurtosis above 10 × the
    /// highest search frequency ([`select_envelope_band`]).
    Envelope {
        /// Demodulation band (Hz), or `None` for automatic selection.
        band_hz: Option<(f64, f64)>,
    },
}

impl SpectralMethod {
    /// The method's calibrated detection threshold.
    pub fn threshold(self) -> f64 {
        match self {
            SpectralMethod::Welch => WELCH_THRESHOLD,
            SpectralMethod::Envelope { .. } => ENVELOPE_THRESHOLD,
        }
    }
}

/// Welch segment length used by [`SpectralMethod::Welch`].
pub fn welch_segment(len: usize) -> usize {
    (len / 4).max(8).next_power_of_two().min(len)
}
