//! Fault regions, fault indicators and the diagnosis (dissertation section 4.3).
//!
//! A *fault region* is a band centred on the first harmonic of a fault frequency, with a
//! half-width that covers the uncertainty of the fault frequency: the shaft-speed
//! measurement error plus the rolling elements' slip (1–2 % in practice), at least one
//! frequency step of the curve.
//!
//! A *fault indicator* compares the largest value of a curve (frequency feature plot,
//! residual feature plot, spectrum) inside the region with the curve's spread over a
//! *search range* that contains all fault frequencies (by default 0.8 × the lowest to
//! 1.2 × the highest):
//!
//! $$ I = \frac{\max_{f \in \text{region}} P(f) - \operatorname{median}_{\text{search}} P}
//!             {1.4826\, \operatorname{MAD}_{\text{search}} P} . $$
//!
//! The dissertation divides the maximum by the standard deviation of the plot over the
//! search range. We subtract the median and divide by the median absolute deviation (scaled
//! to equal σ for Gaussian data) instead, because (i) a feature plot without a baseline sits
//! on a level near 1 (the shape factor of a rectified signal), which the plain ratio would
//! count as signal, and (ii) a strong fault peak inflates the standard deviation it is
//! divided by, capping the indicator; the median and MAD ignore the peaks. The
//! dissertation's ratio is available as [`IndicatorScale::StandardDeviation`].
//!
//! *Normalised indicators* are the positive indicators as percentages of their sum (fault
//! isolation; the bearing's regions and further watched frequencies each among themselves);
//! the magnitudes measure severity.
//!
//! *Detection and isolation*: a fault is detected when its indicator reaches the threshold
//! ([`DEFAULT_THRESHOLD`], calibrated on healthy signals only). Detected faults are then
//! explained from the strongest down, and a weaker one is reported only if the stronger
//! ones cannot account for it:
//!
//! * *Fractional harmonics.* Segment averaging is coherent not only at n = T (the fault
//!   period) but at every n = (p/q)·T: q consecutive segments then hold the impulses at q
//!   interleaved phases, so the feature plot of a fault at f also peaks at (q/p)·f, with a
//!   share of about 1/q of the variance the fundamental adds. In deep-groove bearings
//!   d/D ≈ 0.2, and then BPFO ≈ (2/3)·BPFI and BF ≈ (4/3)·BPFO: an inner-race fault shows in
//!   the outer-race region and an outer-race fault in the inner-race and ball regions. A
//!   region that lies on a fractional harmonic (q/p)·f_A (p, q ≤ 4) of a stronger reported
//!   fault A is reported only if its indicator exceeds I_A / q.
//! * *Sidebands* (spectral methods). In a spectrum the modulation of a fault by the shaft
//!   or the cage puts sidebands f_A ± m·f_mod (m = 1, 2) beside its line; a weaker region on
//!   such a sideband of a reported fault is attributed to it ([`Isolation::Sidebands`]).
//! * *Dominance.* A detected fault below [`DiagnosisConfig::dominance`] (default 1/4) of the
//!   strongest is attributed to modulation sidebands of the dominant fault.

use crate::error::FeatureError;
use crate::kinematics::FaultFrequencies;

/// The bearing fault types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum FaultKind {
    /// Inner-race fault (BPFI).
    InnerRace,
    /// Outer-race fault (BPFO).
    OuterRace,
    /// Ball fault (2 × BSF).
    Ball,
}

impl FaultKind {
    /// Every fault, in the order the pipeline reports them.
    pub const ALL: [FaultKind; 3] = [FaultKind::InnerRace, FaultKind::OuterRace, FaultKind::Ball];

    /// The snake-case name (`inner_race`, `outer_race`, `ball`).
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::InnerRace => "inner_race",
            FaultKind::OuterRace => "outer_race",
            FaultKind::Ball => "ball",
        }
    }
}

/// A band of the frequency axis where a fault shows.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FaultRegion {
    /// Name (`inner_race`, ..., or a user's name such as `gear_mesh`).
    pub name: String,
    /// The bearing fault this region belongs to (`None` for user frequencies).
    pub kind: Option<FaultKind>,
    /// Centre (Hz).
    pub center_hz: f64,
    /// Half-width (Hz).
    pub half_width_hz: f64,
}

impl FaultRegion {
    /// A region centred on `center_hz` with half-width `relative_tolerance × center_hz`.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] for a non-positive centre or a tolerance outside
    /// (0, 0.5).
    pub fn new(
        name: impl Into<String>,
        kind: Option<FaultKind>,
        center_hz: f64,
        relative_tolerance: f64,
    ) -> Result<Self, FeatureError> {
        if !(center_hz > 0.0 && center_hz.is_finite()) {
            return Err(FeatureError::InvalidSetting {
                name: "fault frequency (Hz)",
                value: center_hz,
                range: "(0, ∞)",
            });
        }
        check_tolerance(relative_tolerance)?;
        Ok(Self {
            name: name.into(),
            kind,
            center_hz,
            half_width_hz: relative_tolerance * center_hz,
        })
    }

    /// The three bearing regions (inner race, outer race, ball) of `frequencies`.
    ///
    /// # Errors
    ///
    /// As [`FaultRegion::new`].
    pub fn bearing_regions(
        frequencies: &FaultFrequencies,
        relative_tolerance: f64,
    ) -> Result<Vec<FaultRegion>, FeatureError> {
        Ok(vec![
            FaultRegion::new(
                "inner_race",
                Some(FaultKind::InnerRace),
                frequencies.bpfi_hz,
                relative_tolerance,
            )?,
            FaultRegion::new(
                "outer_race",
                Some(FaultKind::OuterRace),
                frequencies.bpfo_hz,
                relative_tolerance,
            )?,
            FaultRegion::new(
                "ball",
                Some(FaultKind::Ball),
                frequencies.ball_fault_hz,
                relative_tolerance,
            )?,
        ])
    }

    /// Lower edge (Hz).
    pub fn low_hz(&self) -> f64 {
        self.center_hz - self.half_width_hz
    }

    /// Upper edge (Hz).
    pub fn high_hz(&self) -> f64 {
        self.center_hz + self.half_width_hz
    }
}

fn check_tolerance(t: f64) -> Result<f64, FeatureError> {
    if t > 0.0 && t < 0.5 {
        Ok(t)
    } else {
        Err(FeatureError::InvalidSetting {
            name: "relative tolerance",
            value: t,
            range: "(0, 0.5)",
        })
    }
}

/// The spread an indicator is divided by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum IndicatorScale {
    /// (max − median) / (1.4826 · MAD): robust, the default.
    #[default]
    MedianAbsoluteDeviation,
    /// max / σ, the dissertation's definition.
    StandardDeviation,
}

/// One fault indicator.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Indicator {
    /// Region name.
    pub name: String,
    /// Bearing fault type of the region, if any.
    pub kind: Option<FaultKind>,
    /// Region centre (Hz).
    pub center_hz: f64,
    /// Region half-width (Hz).
    pub half_width_hz: f64,
    /// Indicator value.
    pub value: f64,
    /// Share of the positive indicators' sum of its group (%): the bearing's fault regions
    /// share among themselves, further watched frequencies among themselves.
    pub percent: f64,
    /// Where the region's maximum lies (Hz).
    pub peak_frequency_hz: f64,
    /// Whether the indicator reached the threshold (before the dominance rule).
    pub above_threshold: bool,
}

/// Computes the indicators of `regions` on a curve `values(frequencies_hz)` (any order of
/// the frequency axis), over `search_hz`.
///
/// A region narrower than the curve's frequency step still gets the point nearest to its
/// centre, so coarse plots (few samples per period) are handled.
///
/// # Errors
///
/// [`FeatureError::EmptySelection`] for no regions or fewer than 3 curve points in the
/// search range, [`FeatureError::InvalidBand`] for a malformed search range.
pub fn indicators(
    frequencies_hz: &[f64],
    values: &[f64],
    regions: &[FaultRegion],
    search_hz: (f64, f64),
    scale: IndicatorScale,
    threshold: f64,
) -> Result<Vec<Indicator>, FeatureError> {
    if regions.is_empty() {
        return Err(FeatureError::EmptySelection {
            what: "fault regions",
        });
    }
    let (lo, hi) = search_hz;
    if !(lo >= 0.0 && hi > lo && hi.is_finite()) {
        return Err(FeatureError::InvalidBand {
            low_hz: lo,
            high_hz: hi,
        });
    }
    let inside: Vec<f64> = frequencies_hz
        .iter()
        .zip(values)
        .filter(|(f, v)| **f >= lo && **f <= hi && v.is_finite())
        .map(|(_, v)| *v)
        .collect();
    if inside.len() < 3 {
        return Err(FeatureError::EmptySelection {
            what: "curve points in the search range",
        });
    }
    let (center, spread) = match scale {
        IndicatorScale::MedianAbsoluteDeviation => {
            let med = median(&inside);
            let dev: Vec<f64> = inside.iter().map(|v| (v - med).abs()).collect();
            let mad = 1.4826 * median(&dev);
            let spread = if mad > 0.0 { mad } else { std_dev(&inside) };
            (med, spread)
        }
        IndicatorScale::StandardDeviation => (0.0, std_dev(&inside)),
    };
    let mut out = Vec::with_capacity(regions.len());
    for r in regions {
        let mut best: Option<(f64, f64)> = None;
        for (&f, &v) in frequencies_hz.iter().zip(values) {
            if f >= r.low_hz() && f <= r.high_hz() && v.is_finite() && best.is_none_or(|b| v > b.1)
            {
                best = Some((f, v));
            }
        }
        let (peak_f, peak_v) = best
            .or_else(|| {
                frequencies_hz
                    .iter()
                    .zip(values)
                    .filter(|(_, v)| v.is_finite())
                    .min_by(|a, b| {
                        (a.0 - r.center_hz)
                            .abs()
                            .total_cmp(&(b.0 - r.center_hz).abs())
                    })
                    .map(|(f, v)| (*f, *v))
            })
            .unwrap_or((r.center_hz, f64::NAN));
        let value = if spread > 0.0 {
            (peak_v - center) / spread
        } else {
            0.0
        };
        out.push(Indicator {
            name: r.name.clone(),
            kind: r.kind,
            center_hz: r.center_hz,
            half_width_hz: r.half_width_hz,
            value,
            percent: 0.0,
            peak_frequency_hz: peak_f,
            above_threshold: value >= threshold,
        });
    }
    // Shares within each group (the bearing's faults; further watched frequencies), so a
    // watched line never changes the bearing faults' shares.
    let total = |bearing: bool| -> f64 {
        out.iter()
            .filter(|i| i.kind.is_some() == bearing)
            .map(|i| i.value.max(0.0))
            .sum()
    };
    let (bearing_total, extra_total) = (total(true), total(false));
    for i in &mut out {
        let t = if i.kind.is_some() {
            bearing_total
        } else {
            extra_total
        };
        i.percent = if t > 0.0 {
            100.0 * i.value.max(0.0) / t
        } else {
            0.0
        };
    }
    Ok(out)
}

/// The verdict of a diagnosis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Verdict {
    /// No bearing fault detected.
    Healthy,
    /// Inner-race fault.
    InnerRace,
    /// Outer-race fault.
    OuterRace,
    /// Ball fault.
    Ball,
    /// More than one bearing fault.
    Multiple,
}

impl Verdict {
    /// The snake-case name used in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Healthy => "healthy",
            Verdict::InnerRace => "inner_race",
            Verdict::OuterRace => "outer_race",
            Verdict::Ball => "ball",
            Verdict::Multiple => "multiple",
        }
    }
}

impl From<FaultKind> for Verdict {
    /// The verdict of that fault alone.
    fn from(kind: FaultKind) -> Self {
        match kind {
            FaultKind::InnerRace => Verdict::InnerRace,
            FaultKind::OuterRace => Verdict::OuterRace,
            FaultKind::Ball => Verdict::Ball,
        }
    }
}

/// Threshold on the robust indicator above which a fault is detected.
///
/// Calibrated on healthy signals only: `cargo run --release --example threshold_calibration`
/// diagnoses 600 synthetic healthy records (white noise, shaft harmonics 1–5× and a discrete
/// non-bearing line of random amplitudes, aperiodic background shocks in half of them;
/// shaft speed 10–60 Hz, sampling 12–96 kHz, 0.1–5 s, the three catalog bearings) with the
/// default analysis. Over their 1800 region indicators the 99.5th percentile was 1.61 and
/// the largest 2.66; the threshold is that largest value rounded up to the next integer, so
/// no calibration record raises an alarm. It was not adjusted on any faulty record,
/// synthetic or real, nor on the CWRU normal record (which scores at most 0.8).
pub const DEFAULT_THRESHOLD: f64 = 3.0;

/// Threshold for residual feature plots (against a healthy baseline), calibrated by the same
/// program and rule as [`DEFAULT_THRESHOLD`] on the same 600 healthy records, each diagnosed
/// against a second healthy record of the same machine (other noise, phases and shocks):
/// 99.5th percentile 3.83, largest 4.70, rounded up. The difference of two noisy plots has a
/// wider null distribution than one plot.
pub const RESIDUAL_THRESHOLD: f64 = 5.0;

/// How weaker detected regions are attributed to a stronger reported fault.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Isolation {
    /// Feature plots: fractional harmonics (q/p)·f_A carry about 1/q of A's indicator.
    #[default]
    FractionalHarmonics,
    /// Spectra: sidebands f_A ± m·f_mod (m = 1, 2) of these modulation frequencies (Hz).
    Sidebands {
        /// Modulation frequencies (shaft, cage) in Hz.
        modulation_hz: Vec<f64>,
    },
}

/// Settings of a diagnosis.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DiagnosisConfig {
    /// Half-width of each region relative to its centre (default 0.03: 1 % shaft-speed
    /// uncertainty plus up to 2 % slip of the rolling elements).
    pub relative_tolerance: f64,
    /// Detection threshold on the indicator.
    pub threshold: f64,
    /// Detection threshold when the curve is a residual plot against a baseline.
    pub residual_threshold: f64,
    /// A detected fault whose indicator is below this fraction of the strongest detected
    /// one is not reported (default 0.25).
    pub dominance: f64,
    /// Spread used by the indicator.
    pub scale: IndicatorScale,
    /// Search range (Hz); default 0.8 × lowest to 1.2 × highest region centre.
    pub search_hz: Option<(f64, f64)>,
    /// How weaker regions are attributed to stronger faults.
    pub isolation: Isolation,
}

impl Default for DiagnosisConfig {
    fn default() -> Self {
        Self {
            relative_tolerance: 0.03,
            threshold: DEFAULT_THRESHOLD,
            residual_threshold: RESIDUAL_THRESHOLD,
            dominance: 0.25,
            scale: IndicatorScale::default(),
            search_hz: None,
            isolation: Isolation::default(),
        }
    }
}

impl DiagnosisConfig {
    /// Sets the region half-width.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] outside (0, 0.5).
    pub fn with_relative_tolerance(mut self, t: f64) -> Result<Self, FeatureError> {
        self.relative_tolerance = check_tolerance(t)?;
        Ok(self)
    }

    /// Sets the detection threshold (for plain and residual plots alike).
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidSetting`] unless positive and finite.
    pub fn with_threshold(mut self, threshold: f64) -> Result<Self, FeatureError> {
        if !(threshold > 0.0 && threshold.is_finite()) {
            return Err(FeatureError::InvalidSetting {
                name: "threshold",
                value: threshold,
                range: "(0, ∞)",
            });
        }
        self.threshold = threshold;
        self.residual_threshold = threshold;
        Ok(self)
    }

    /// Sets the search range.
    ///
    /// # Errors
    ///
    /// [`FeatureError::InvalidBand`] for a malformed band.
    pub fn with_search_hz(mut self, low_hz: f64, high_hz: f64) -> Result<Self, FeatureError> {
        if !(low_hz > 0.0 && high_hz > low_hz && high_hz.is_finite()) {
            return Err(FeatureError::InvalidBand { low_hz, high_hz });
        }
        self.search_hz = Some((low_hz, high_hz));
        Ok(self)
    }

    /// The search range for `regions`.
    pub fn search_for(&self, regions: &[FaultRegion]) -> (f64, f64) {
        self.search_hz.unwrap_or_else(|| {
            let lo = regions
                .iter()
                .map(|r| r.center_hz)
                .fold(f64::INFINITY, f64::min);
            let hi = regions.iter().map(|r| r.center_hz).fold(0.0, f64::max);
            (0.8 * lo, 1.2 * hi)
        })
    }
}

/// The outcome of a diagnosis.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Diagnosis {
    /// Healthy, one fault type, or multiple.
    pub verdict: Verdict,
    /// Names of the reported faults, strongest first, then the further watched frequencies
    /// above the threshold (which never change the verdict or the severity).
    pub faults: Vec<String>,
    /// One indicator per region.
    pub indicators: Vec<Indicator>,
    /// Threshold used.
    pub threshold: f64,
    /// Severity: the strongest reported indicator over the threshold (0 when healthy).
    pub severity: f64,
    /// Search range used (Hz).
    pub search_hz: (f64, f64),
}

impl Diagnosis {
    /// The indicator of a bearing fault type, if present.
    pub fn indicator(&self, kind: FaultKind) -> Option<&Indicator> {
        self.indicators.iter().find(|i| i.kind == Some(kind))
    }

    /// The indicator of the region called `name` (`inner_race`, a user region, ...).
    pub fn by_name(&self, name: &str) -> Option<&Indicator> {
        self.indicators.iter().find(|i| i.name == name)
    }

    /// The indicator value of the region called `name`, NaN when there is no such region.
    pub fn value(&self, name: &str) -> f64 {
        self.by_name(name).map_or(f64::NAN, |i| i.value)
    }
}

/// Diagnoses from a curve (frequency feature plot, residual plot or spectrum).
///
/// # Errors
///
/// As [`indicators`].
pub fn diagnose_curve(
    frequencies_hz: &[f64],
    values: &[f64],
    regions: &[FaultRegion],
    config: &DiagnosisConfig,
) -> Result<Diagnosis, FeatureError> {
    let search = config.search_for(regions);
    let ind = indicators(
        frequencies_hz,
        values,
        regions,
        search,
        config.scale,
        config.threshold,
    )?;
    // The bearing's regions decide; further watched frequencies (regions without a fault
    // kind) are reported when above the threshold but never change the bearing's verdict,
    // its severity or which bearing faults are reported.
    let mut candidates: Vec<&Indicator> = ind
        .iter()
        .filter(|i| i.above_threshold && i.kind.is_some())
        .collect();
    candidates.sort_by(|a, b| b.value.total_cmp(&a.value));
    let strongest = candidates.first().map_or(f64::NEG_INFINITY, |i| i.value);
    let mut reported: Vec<&Indicator> = Vec::new();
    for c in candidates {
        if c.value < config.dominance * strongest {
            continue;
        }
        let explained = reported.iter().any(|a| match &config.isolation {
            Isolation::FractionalHarmonics => {
                fractional_harmonic(a, c).is_some_and(|q| c.value <= a.value / q as f64)
            }
            Isolation::Sidebands { modulation_hz } => {
                c.value <= a.value && is_sideband(a, c, modulation_hz)
            }
        });
        if !explained {
            reported.push(c);
        }
    }
    let kinds: Vec<FaultKind> = reported.iter().filter_map(|i| i.kind).collect();
    let verdict = match kinds.as_slice() {
        [] => Verdict::Healthy,
        &[kind] => kind.into(),
        _ => Verdict::Multiple,
    };
    let severity = if reported.is_empty() {
        0.0
    } else {
        strongest / config.threshold
    };
    let mut extra: Vec<&Indicator> = ind
        .iter()
        .filter(|i| i.above_threshold && i.kind.is_none())
        .collect();
    extra.sort_by(|a, b| b.value.total_cmp(&a.value));
    Ok(Diagnosis {
        verdict,
        faults: reported
            .iter()
            .chain(&extra)
            .map(|i| i.name.clone())
            .collect(),
        indicators: ind,
        threshold: config.threshold,
        severity,
        search_hz: search,
    })
}

/// The denominator q when region `b` lies on a fractional harmonic (q/p)·f_a of region `a`
/// (p, q ≤ 4, in lowest terms, not 1/1), within both regions' half-widths.
fn fractional_harmonic(a: &Indicator, b: &Indicator) -> Option<u32> {
    let mut best: Option<u32> = None;
    for p in 1..=4u32 {
        for q in 1..=4u32 {
            if (p, q) == (1, 1) || gcd(p, q) != 1 {
                continue;
            }
            let ratio = q as f64 / p as f64;
            let alias = ratio * a.center_hz;
            if (b.center_hz - alias).abs() <= b.half_width_hz + ratio * a.half_width_hz {
                best = Some(best.map_or(q, |old| old.min(q)));
            }
        }
    }
    best
}

/// Whether region `b` holds a sideband f_a ± m·f_mod (m = 1, 2) of region `a`.
fn is_sideband(a: &Indicator, b: &Indicator, modulation_hz: &[f64]) -> bool {
    modulation_hz.iter().any(|&fm| {
        [-2.0, -1.0, 1.0, 2.0].iter().any(|&m| {
            (b.center_hz - (a.center_hz + m * fm)).abs() <= b.half_width_hz + a.half_width_hz
        })
    })
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

pub(crate) fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn std_dev(values: &[f64]) -> f64 {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt()
}
