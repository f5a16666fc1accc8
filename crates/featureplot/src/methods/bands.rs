//! The demodulation band chosen by the fault evidence itself.
//!
//! A localized fault's impacts ring the structure's resonances; the band around the
//! resonance they excite best carries the clearest envelope. The kurtogram picks the band
//! whose signal is most impulsive, but impulsiveness is not periodicity: a few random
//! shocks, or electrical spikes near the anti-alias edge, can win it. Targeted band selection
//! (Smith, Borghesani, Ni, Wang & Peng, "Optimal demodulation-band selection for
//! envelope-based diagnostics", MSSP, 2019) instead scores each candidate band by the
//! fault lines its squared envelope spectrum shows. Here the candidates are the bands of the
//! fast kurtogram's 1/3-binary tree (levels 0, 1, 1.6, 2, 2.6, …: widths f_s/2, f_s/4, f_s/6,
//! f_s/8, …) no narrower than a minimum width, and each fault keeps its best band. Trying
//! B bands is paid for with log₂ B bits (the look-elsewhere effect), so the search's score
//! stays on the scale of [`crate::methods::envelope`]'s: about −log₂ of the chance that noise
//! scores as high. Each band's fault is scored beside the shaft's own lines
//! ([`crate::methods::shaft_lines`]).

use crate::error::FeatureError;
use crate::methods::envelope::{CombSearch, EnvelopeSpectrum, FaultEvidence, SignalSpectrum};
use crate::methods::shaft_lines::{score_fault_beside_shaft, ShaftSearch, SHAFT_COMB_BITS};

/// The deepest level of the band tree searched (bands f_s/32 wide): finer bands hold too few
/// bins of a resonance to carry an envelope, and every level doubles the look-elsewhere
/// cost. The depth is counted in levels, so at 48 kHz the narrowest band (1.5 kHz) is wider
/// than at 12 kHz (1 kHz or 750 Hz, where the minimum width binds first). Setting it in
/// hertz instead was tried (2026-12-18, docs/REPRODUCTION.md, `cwru_48k_emulation`): the
/// verdicts at both rates agreed better, but the deeper trees raised the healthy scores
/// beyond the calibration rule (a 0.1 s piece of the real 48 kHz healthy record to 17.3 bits
/// in an 11–12 kHz band; synthetic 76.8 kHz healthy machines to 140 bits in the 0–800 Hz
/// band, where the shaft harmonics and a discrete line fill a narrow band).
pub const MAX_BAND_LEVEL: u32 = 4;

/// Records up to this many samples (about 44 s at 48 kHz) keep the band search's FFT plans
/// in the caller's planner for the next record of the same length; longer ones plan each
/// level anew, so that the plans never hold more than one level (memory about
/// 32 bytes per sample instead of 80).
pub const KEEP_PLANS_UP_TO: usize = 1 << 21;

/// One candidate band.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DemodulationBand {
    /// Level in the 1/3-binary tree (width f_s / 2^(level + 1)).
    pub level: f64,
    /// Lower edge (Hz).
    pub low_hz: f64,
    /// Upper edge (Hz).
    pub high_hz: f64,
}

/// The bands of the 1/3-binary tree, levels 0 ..= `max_level`, at least `min_width_hz`
/// wide (the whole band [0, f_s/2] always).
pub fn tree_bands(fs: f64, min_width_hz: f64, max_level: u32) -> Vec<DemodulationBand> {
    let nyquist = fs / 2.0;
    let mut out = vec![DemodulationBand {
        level: 0.0,
        low_hz: 0.0,
        high_hz: nyquist,
    }];
    for level in 1..=max_level {
        // The ternary split of the level above, then the binary split of this level.
        for (parts, lev) in [
            (3 * (1u32 << (level - 1)), (level - 1) as f64 + 3f64.log2()),
            (1u32 << level, level as f64),
        ] {
            if lev > max_level as f64 {
                continue;
            }
            let width = nyquist / parts as f64;
            if width < min_width_hz {
                continue;
            }
            out.extend((0..parts).map(|i| DemodulationBand {
                level: lev,
                low_hz: i as f64 * width,
                high_hz: (i + 1) as f64 * width,
            }));
        }
    }
    out.sort_by(|a, b| {
        a.level
            .total_cmp(&b.level)
            .then(a.low_hz.total_cmp(&b.low_hz))
    });
    out
}

/// What the band search found.
#[derive(Debug, Clone, PartialEq)]
pub struct BandSearch {
    /// The candidate bands.
    pub bands: Vec<DemodulationBand>,
    /// Their squared envelope spectra, in the same order.
    pub spectra: Vec<EnvelopeSpectrum>,
    /// Per fault (in the order of the searches): the index of its best band and its
    /// evidence there, the score already reduced by [`BandSearch::cost_bits`].
    pub best: Vec<(usize, FaultEvidence)>,
    /// Per fault (in the order of the searches), its score in every band (in the order of
    /// [`BandSearch::bands`]), not reduced by the cost.
    pub scores: Vec<Vec<f64>>,
    /// log₂ of the number of bands: the look-elsewhere cost of the search.
    pub cost_bits: f64,
}

impl BandSearch {
    /// The best band and evidence of the fault searched by `searches[i]`.
    pub fn best_of(&self, i: usize) -> (&DemodulationBand, &EnvelopeSpectrum, &FaultEvidence) {
        let (b, ref e) = self.best[i];
        (&self.bands[b], &self.spectra[b], e)
    }
}

/// Scores every fault of `searches` in every band of `bands` (squared envelope spectra up to
/// `max_hz` formed from `spectrum`) and keeps each fault's best band.
///
/// # Errors
///
/// [`FeatureError::InvalidBand`] when `bands` is empty or holds a malformed band.
pub fn search_bands(
    spectrum: &SignalSpectrum,
    bands: &[DemodulationBand],
    searches: &[CombSearch],
    max_hz: f64,
) -> Result<BandSearch, FeatureError> {
    search_bands_with(
        &mut rustfft::FftPlanner::new(),
        spectrum,
        bands,
        searches,
        max_hz,
    )
}

/// [`search_bands`] with a caller's FFT planner.
///
/// # Errors
///
/// As [`search_bands`].
pub fn search_bands_with(
    planner: &mut rustfft::FftPlanner<f64>,
    spectrum: &SignalSpectrum,
    bands: &[DemodulationBand],
    searches: &[CombSearch],
    max_hz: f64,
) -> Result<BandSearch, FeatureError> {
    search_bands_beside_shaft_with(planner, spectrum, bands, searches, max_hz, None)
}

/// [`search_bands_with`], each band's faults scored beside the shaft's own lines, looked for
/// as `shaft` says ([`crate::methods::shaft_lines::score_fault_beside_shaft`]; `None`: as
/// [`search_bands_with`]).
///
/// # Errors
///
/// As [`search_bands`].
pub fn search_bands_beside_shaft_with(
    planner: &mut rustfft::FftPlanner<f64>,
    spectrum: &SignalSpectrum,
    bands: &[DemodulationBand],
    searches: &[CombSearch],
    max_hz: f64,
    shaft: Option<ShaftSearch>,
) -> Result<BandSearch, FeatureError> {
    let keep = spectrum.len() <= KEEP_PLANS_UP_TO;
    search_bands_planned(planner, keep, spectrum, bands, searches, max_hz, shaft)
}

/// [`search_bands_with`], keeping every level's FFT plans in `planner` or (`keep` false)
/// planning each level in a planner of its own.
fn search_bands_planned(
    planner: &mut rustfft::FftPlanner<f64>,
    keep: bool,
    spectrum: &SignalSpectrum,
    bands: &[DemodulationBand],
    searches: &[CombSearch],
    max_hz: f64,
    shaft: Option<ShaftSearch>,
) -> Result<BandSearch, FeatureError> {
    if bands.is_empty() {
        return Err(FeatureError::InvalidBand {
            low_hz: f64::NAN,
            high_hz: f64::NAN,
        });
    }
    // Each level's bands share their FFT sizes. The plans (twiddle factors as large as the
    // transforms) of a long record's levels together hold about five times the record's
    // samples in complex numbers, so beyond `KEEP_PLANS_UP_TO` samples each level's plans
    // are dropped when the level is done (planning again costs about one transform).
    let mut spectra = Vec::with_capacity(bands.len());
    let mut buf = crate::methods::envelope::EnvelopeBuffers::default();
    let mut local = rustfft::FftPlanner::new();
    let mut level = f64::NAN;
    for b in bands {
        if !keep && b.level != level {
            local = rustfft::FftPlanner::new();
            level = b.level;
        }
        let p = if keep { &mut *planner } else { &mut local };
        spectra.push(spectrum.squared_envelope_in(p, &mut buf, (b.low_hz, b.high_hz), max_hz)?);
    }
    drop(local);
    let cost = (bands.len() as f64).log2();
    let mut scores = Vec::with_capacity(searches.len());
    let best = searches
        .iter()
        .map(|s| {
            let mut all = Vec::with_capacity(spectra.len());
            let best = spectra
                .iter()
                .enumerate()
                .map(|(i, spec)| {
                    let e = score_fault_beside_shaft(spec, s, shaft, SHAFT_COMB_BITS, &[]);
                    all.push(e.score);
                    (i, e)
                })
                .max_by(|a, b| a.1.score.total_cmp(&b.1.score))
                .map(|(i, mut e)| {
                    e.score -= cost;
                    (i, e)
                })
                .expect("at least one band");
            scores.push(all);
            best
        })
        .collect();
    Ok(BandSearch {
        bands: bands.to_vec(),
        spectra,
        best,
        scores,
        cost_bits: cost,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::envelope::score_fault;

    #[test]
    fn tree_bands_partition_each_level() {
        let b = tree_bands(12_000.0, 700.0, MAX_BAND_LEVEL);
        // Levels 0, 1, 1.6, 2, 2.6, 3 (750 Hz); 500 Hz and 375 Hz bands are too narrow.
        assert_eq!(b.len(), 1 + 2 + 3 + 4 + 6 + 8);
        for level in [0.0, 1.0, 3f64.log2(), 2.0, 1.0 + 3f64.log2(), 3.0] {
            let at: Vec<_> = b.iter().filter(|x| x.level == level).collect();
            let width = 6_000.0 / 2f64.powf(level);
            assert!(at
                .iter()
                .all(|x| (x.high_hz - x.low_hz - width).abs() < 1e-9));
            let total: f64 = at.iter().map(|x| x.high_hz - x.low_hz).sum();
            assert!((total - 6_000.0).abs() < 1e-9, "level {level}");
        }
    }

    #[test]
    fn planning_each_level_anew_gives_the_same_search() {
        // Long records plan each level in a planner of its own (memory); the result must be
        // the one of the shared planner: the same bands, and the same spectra and scores to
        // rounding (rustfft may pick other sub-transforms for a size when a planner has
        // cached others: 5.7e-15 of the spectrum's peak here; the test allows 1e-13).
        let fs = 12_000.0;
        let x = crate::test_signals::uniform(30_000, 0x0123_4567_89ab_cdef);
        let spectrum = SignalSpectrum::new(&x, fs);
        let search = CombSearch {
            kind: crate::FaultKind::InnerRace,
            fundamental_hz: (155.0, 168.0),
            shaft_ratio: 1.0 / 5.415,
            cage_ratio: 0.398 / 5.415,
        };
        let bands = tree_bands(fs, 700.0, MAX_BAND_LEVEL);
        let run = |keep: bool| {
            search_bands_planned(
                &mut rustfft::FftPlanner::new(),
                keep,
                &spectrum,
                &bands,
                &[search],
                600.0,
                None,
            )
            .unwrap()
        };
        let (a, b) = (run(true), run(false));
        assert_eq!(a.bands, b.bands);
        for (x, y) in a.spectra.iter().zip(&b.spectra) {
            assert_eq!(x.values.len(), y.values.len());
            let top = x.values.iter().copied().fold(0.0, f64::max);
            for (u, v) in x.values.iter().zip(&y.values) {
                assert!((u - v).abs() <= 1e-13 * top, "{u} vs {v}");
            }
        }
        for ((i, e), (j, f)) in a.best.iter().zip(&b.best) {
            assert_eq!(i, j);
            assert!(
                (e.score - f.score).abs() < 1e-9,
                "{} vs {}",
                e.score,
                f.score
            );
        }
    }

    #[test]
    fn the_resonance_band_wins() {
        // Impacts at 100 Hz ringing a 3.3 kHz resonance, under white noise ten times stronger
        // elsewhere: the best band holds the resonance and scores far more than the whole
        // band does.
        let fs = 12_000.0;
        let n = 24_000;
        let mut x: Vec<f64> = crate::test_signals::uniform(n, 0x1234_5678_9abc_def1)
            .into_iter()
            .map(|v| 3.0 * v)
            .collect();
        let (f_fault, f_res, zeta) = (100.0, 3_300.0, 0.02);
        let period = (fs / f_fault) as usize;
        for start in (0..n).step_by(period) {
            for (k, v) in x[start..].iter_mut().take(200).enumerate() {
                let t = k as f64 / fs;
                *v += (-zeta * 2.0 * std::f64::consts::PI * f_res * t).exp()
                    * (2.0 * std::f64::consts::PI * f_res * t).sin();
            }
        }
        let spectrum = SignalSpectrum::new(&x, fs);
        let search = CombSearch {
            kind: crate::FaultKind::OuterRace,
            fundamental_hz: (97.0, 103.0),
            shaft_ratio: 0.28,
            cage_ratio: 0.11,
        };
        let bands = tree_bands(fs, 500.0, MAX_BAND_LEVEL);
        let found = search_bands(&spectrum, &bands, &[search], 400.0).unwrap();
        let (band, _, e) = found.best_of(0);
        assert!(band.low_hz <= f_res && band.high_hz >= f_res, "{band:?}");
        assert!(band.level > 0.0);
        let whole = score_fault(&found.spectra[0], &search, &[]).score;
        assert!(
            e.score > whole + 10.0,
            "best {} vs whole band {whole}",
            e.score
        );
        assert!((e.fundamental_hz - f_fault).abs() < 0.5);
    }
}
