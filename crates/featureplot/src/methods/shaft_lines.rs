//! The shaft's own lines in a squared envelope spectrum, and fault evidence beside them.
//!
//! Something that strikes once a turn — looseness, a rub, a knocking coupling — puts a comb
//! at every harmonic n·f_r of the shaft speed into the envelope, and a bearing's combs meet
//! it: from a fundamental 2 % off its own, an inner race's comb on a 6205 (BPFI = 5.415 f_r)
//! at 5.5 f_r finds 2·BPFI on 11 f_r and 2·BPFI ± f_r on 10 and 12 f_r, an outer race's
//! (3.585 f_r) at 3.5 f_r finds 6, 7 and 8 f_r, and on a 6203 (BPFI 4.95, BPFO 3.05 f_r)
//! every line of both. Such lines are the shaft's, not the bearing's: a bearing's lines lie at
//! the fault frequency's harmonics, which the rolling elements' slip keeps off the shaft's
//! harmonics, while a once-a-turn event is locked to the shaft.
//!
//! [`score_shaft_comb`] scores the shaft's harmonics from the third up (1× and 2×, which
//! every machine's unbalance and misalignment show, no fault comb uses anyway) as a fault's
//! comb is scored: Fisher's combination of the lines' p-values in bits, less the
//! look-elsewhere cost of the speeds tried ([`crate::methods::envelope`]), at the speed the
//! raw spectrum's shaft harmonics show ([`ShaftSearch`]).
//! [`score_fault_beside_shaft`] scores a fault as [`score_fault`] does, except where the
//! spectrum holds the shaft's comb — at least `shaft_bits` — and the comb keeps that support
//! without every line the fault explains (the shaft's comb is then not made of the fault's
//! lines: an outer-race fault at exactly 3 f_r on a 6203 fills 3, 6 and 9 f_r and their
//! sidebands, and the shaft's comb without them is noise): the fault is then scored without
//! the bins of the shaft's harmonics. An inner-race fault modulated by the shaft puts shaft harmonics into
//! the envelope too, but its own lines lie between them and keep their score.
//!
//! Where the raw spectrum fixes the speed ([`ShaftSearch::locked`]), the shaft's harmonics
//! are known to the lines' tolerance and a fault's lines only to its slip. So where the
//! fault's slip-free frequency and the nearest shaft harmonic are resolved
//! ([`SHAFT_APART_RESOLUTIONS`]), a line on a shaft harmonic is the shaft's without the
//! test above: on a 6203 (BPFI 4.947 f_r) a race's comb with its ± 2 f_r sidebands, read
//! from a fundamental 1 % off (BPFI as 5 f_r), is every harmonic in the spectrum, and the
//! test never let the shaft have them. And an outer race or a ball, which the shaft
//! modulates only through unbalance, lets the shaft's comb be tested without its
//! harmonics alone: knocks fill the harmonics between, a fault does not.

use crate::diagnosis::FaultKind;
use crate::methods::speed::{SpeedEstimate, SPEED_CONFIDENCE_BITS, SPEED_LINE_CAP_BITS};

use super::combs::{explained_interval, line_half_width_at};
use super::envelope::{
    explained_intervals, line_half_width, score_comb, score_fault, CombLine, CombSearch,
    EnvelopeSpectrum, FaultEvidence, LineEvidence, LineOffset,
};

/// The score from which the shaft's comb counts (bits): the fused decision's threshold
/// ([`crate::pipeline::decision::ENVELOPE_BITS`]), a nominal false alarm of 10⁻⁶ per
/// spectrum.
pub const SHAFT_COMB_BITS: f64 = 20.0;

/// The lowest shaft harmonic of the shaft's comb (no comb line uses 1× and 2×:
/// [`crate::methods::envelope::SHAFT_LINES_EXCLUDED`]).
pub const SHAFT_COMB_FIRST: u32 = 3;

/// The shaft's comb in one spectrum.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ShaftComb {
    /// Score in bits, as a fault comb's.
    pub score: f64,
    /// The shaft frequency where the score is largest (Hz).
    pub shaft_hz: f64,
    /// Its harmonics [`SHAFT_COMB_FIRST`].. up to the spectrum's top.
    pub lines: Vec<LineEvidence>,
}

impl ShaftComb {
    /// The bins its harmonics 1.. occupy (Hz intervals, each harmonic's line window).
    pub fn intervals(&self, spectrum: &EnvelopeSpectrum) -> Vec<(f64, f64)> {
        let top = spectrum.max_hz();
        (1..)
            .map(|n| f64::from(n) * self.shaft_hz)
            .take_while(|&f| f < top)
            .map(|f| {
                let w = line_half_width(spectrum, f);
                (f - w, f + w)
            })
            .collect()
    }
}

/// The shaft's comb in `spectrum` as `shaft` says, bins inside `excluded` not used; `None`
/// when the spectrum holds none of its harmonics.
pub fn score_shaft_comb(
    spectrum: &EnvelopeSpectrum,
    shaft: &ShaftSearch,
    excluded: &[(f64, f64)],
) -> Option<ShaftComb> {
    let top = spectrum.max_hz();
    let count = (top / shaft.range_hz.0).floor() as u32;
    let comb: Vec<CombLine> = (SHAFT_COMB_FIRST..=count)
        .map(|harmonic| CombLine {
            harmonic,
            offset: LineOffset::Harmonic,
        })
        .collect();
    if comb.is_empty() {
        return None;
    }
    // The shaft as a "fault" at the shaft speed: its comb is its harmonics (the kind is
    // only a label here; the shaft frequency of the 1×/2× exclusion is the fundamental).
    let search = CombSearch {
        kind: FaultKind::OuterRace,
        fundamental_hz: shaft.range_hz,
        shaft_ratio: 1.0,
        cage_ratio: 0.0,
    };
    let e = score_comb(spectrum, &search, &comb, excluded, shaft.cap_bits)?;
    Some(ShaftComb {
        score: e.score,
        shaft_hz: e.fundamental_hz,
        lines: e.lines,
    })
}

/// Where the shaft's comb is looked for: the shaft speeds (Hz) and the most bits one line
/// adds.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ShaftSearch {
    /// Lowest and highest shaft speed tried (Hz).
    pub range_hz: (f64, f64),
    /// The most bits one harmonic adds to the comb.
    pub cap_bits: f64,
    /// The rolling elements' slip (a fraction) by which a fault's lines are uncertain
    /// ([`crate::methods::envelope::explained_intervals`]).
    pub slip: f64,
}

impl ShaftSearch {
    /// Whether the raw spectrum's shaft harmonics fix the speed: the comb is then looked
    /// for at one speed ± the lines' tolerance with every line counting in full
    /// ([`Self::from_estimate`]), and the shaft's harmonics are known to that tolerance, a
    /// fault's lines only to its slip.
    pub fn locked(&self) -> bool {
        self.cap_bits.is_infinite()
    }

    /// From the speed refinement's estimate ([`crate::methods::speed`]). A once-a-turn event
    /// is locked to the shaft, so where the raw spectrum's shaft harmonics show the speed
    /// (evidence ≥ [`SPEED_CONFIDENCE_BITS`]; the first harmonic is not needed here, as it is
    /// for the fault frequencies: harmonics locked to twice the shaft speed, or to the mains,
    /// are no bearing's evidence either), the comb is looked for at that speed ± the lines'
    /// tolerance ([`crate::methods::envelope::LINE_TOLERANCE`]), every line counting in
    /// full. Without such an estimate, over the speeds the estimate searched, each
    /// harmonic adding at most [`SPEED_LINE_CAP_BITS`]: a comb free to pick its speed over a
    /// few per cent assembles itself from another periodicity's strongest lines (an outer
    /// race's 2·BPFO and 4·BPFO on 7 and 14 × a speed 2.4 % high), so it must show many
    /// harmonics, the regularity of a shaft, as the speed refinement's comb must.
    pub fn from_estimate(estimate: &SpeedEstimate, slip: f64) -> Self {
        let f = estimate.estimated_hz;
        let tolerance = super::envelope::LINE_TOLERANCE;
        if estimate.evidence_bits >= SPEED_CONFIDENCE_BITS {
            Self {
                range_hz: (f * (1.0 - tolerance), f * (1.0 + tolerance)),
                cap_bits: f64::INFINITY,
                slip,
            }
        } else {
            Self {
                range_hz: estimate.range_hz,
                cap_bits: SPEED_LINE_CAP_BITS,
                slip,
            }
        }
    }
}

/// [`score_fault`], except that where `spectrum` holds the shaft's comb (looked for as
/// `shaft` says) of at least `shaft_bits`, also without the lines the fault explains, the
/// fault is scored without the bins of the shaft's harmonics (see the module
/// documentation). Without `shaft`, [`score_fault`].
pub fn score_fault_beside_shaft(
    spectrum: &EnvelopeSpectrum,
    search: &CombSearch,
    shaft: Option<ShaftSearch>,
    shaft_bits: f64,
    excluded: &[(f64, f64)],
) -> FaultEvidence {
    let plain = score_fault(spectrum, search, excluded);
    // Taking lines away only lowers a score: a comb without evidence has none to lose.
    let Some(shaft_search) = shaft.filter(|_| plain.score > 0.0) else {
        return plain;
    };
    let Some(shaft) = score_shaft_comb(spectrum, &shaft_search, excluded) else {
        return plain;
    };
    if shaft.score < shaft_bits {
        return plain;
    }
    // Where the speed is locked and the fault's own frequency (slip-free, at that speed)
    // lies apart from every shaft harmonic, a line on a shaft harmonic is the shaft's: the
    // shaft puts it there to the lines' tolerance, the fault only by a slip just so (a
    // healthy 6203 beside knocks: BPFI 4.947 f_r, read 1.1 % fast as 5 f_r with its
    // sidebands on the other harmonics, every line of it the shaft's).
    if shaft_search.locked()
        && fault_apart_from_shaft(spectrum.resolution_hz, search.shaft_ratio, shaft.shaft_hz)
    {
        let mut without_shaft = excluded.to_vec();
        without_shaft.extend(shaft.intervals(spectrum));
        return score_fault(spectrum, search, &without_shaft);
    }
    // The shaft's comb found without every line the fault explains (its harmonics 1–5 with
    // their sidebands: `explained_intervals`): where the shaft's own harmonics are. With
    // them, a comb a little off the shaft speed can be made of the fault's own lines: on
    // the IMS rig's ZA-2115 (BPFI = 8.91 f_r) BPFI ± m·f_r lie within their windows of
    // (9 ± m) × BPFI/9, a speed 1 % low, and on a 6205 an inner race's 3·BPFI ± f_r of
    // 15–17 × a speed 1.3 % high.
    let mut without_fault = excluded.to_vec();
    if shaft_search.locked() && search.kind != FaultKind::InnerRace {
        without_fault.extend(harmonic_intervals(spectrum, plain.fundamental_hz));
    } else {
        without_fault.extend(explained_intervals(
            spectrum,
            search,
            plain.fundamental_hz,
            shaft_search.slip,
        ));
    }
    let Some(own) = score_shaft_comb(spectrum, &shaft_search, &without_fault) else {
        return plain;
    };
    if own.score < shaft_bits {
        return plain;
    }
    let mut without_shaft = excluded.to_vec();
    without_shaft.extend(own.intervals(spectrum));
    score_fault(spectrum, search, &without_shaft)
}

/// Resolutions by which a fault's slip-free frequency and the nearest shaft harmonic must
/// lie apart beyond their line windows to be told apart: a line's main lobe spreads a
/// resolution either side of its bin (the Hann-free squared envelope's sinc), and a short
/// record's raw-spectrum speed is itself uncertain by about a resolution over the
/// harmonic's order, so a fault comb of a 1 s record on the IMS rig's ZA-2115 (BPFI =
/// 8.91 f_r, 2.7 Hz from 9 f_r at 29.95 Hz) fixes a "shaft" at BPFI/9 that its own lines
/// make (`synthetic_isolation -- --seconds 1`).
pub const SHAFT_APART_RESOLUTIONS: f64 = 2.0;

/// Whether the fault's slip-free frequency at the shaft speed `shaft_hz` (`shaft_ratio` =
/// f_r / f) and the nearest shaft harmonic are resolved in a spectrum of resolution
/// `resolution_hz`: their line windows lie [`SHAFT_APART_RESOLUTIONS`] apart.
fn fault_apart_from_shaft(resolution_hz: f64, shaft_ratio: f64, shaft_hz: f64) -> bool {
    let window = |f: f64| line_half_width_at(resolution_hz, f);
    let fault_hz = shaft_hz / shaft_ratio;
    let harmonic_hz = (fault_hz / shaft_hz).round().max(1.0) * shaft_hz;
    (fault_hz - harmonic_hz).abs()
        > window(fault_hz) + window(harmonic_hz) + SHAFT_APART_RESOLUTIONS * resolution_hz
}

/// The intervals of the harmonics 1–5 of `fundamental_hz`, as
/// [`explained_intervals`] takes them (without their sidebands).
fn harmonic_intervals(spectrum: &EnvelopeSpectrum, fundamental_hz: f64) -> Vec<(f64, f64)> {
    (1..=5)
        .map(|h| explained_interval(spectrum, f64::from(h) * fundamental_hz, 0.0, fundamental_hz))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BearingKinematics;

    /// f_r / f of each fault of a bearing, from its published kinematics.
    fn ratios(k: BearingKinematics) -> [f64; 3] {
        let f = k.fault_frequencies(1.0).unwrap();
        [1.0 / f.bpfi_hz, 1.0 / f.bpfo_hz, 1.0 / f.ball_fault_hz]
    }

    #[test]
    fn a_6203s_races_part_from_the_shaft_harmonics_in_long_records_only() {
        // SKF 6203 at 29.95 Hz: BPFI 4.947 f_r is 1.59 Hz below 5 f_r, BPFO 3.053 f_r 1.59 Hz
        // above 3 f_r, 2·BSF 3.987 f_r 0.39 Hz below 4 f_r. At 4 s (0.25 Hz) the races'
        // windows (0.30 + 0.30 Hz, 0.25 + 0.25 Hz) and two resolutions (0.5 Hz) fit
        // between; the ball's do not; at 1 s (1 Hz) none.
        let [ir, or, ball] = ratios(BearingKinematics::skf_6203());
        let fr = 29.95;
        assert!(fault_apart_from_shaft(0.25, ir, fr));
        assert!(fault_apart_from_shaft(0.25, or, fr));
        assert!(!fault_apart_from_shaft(0.25, ball, fr));
        for r in [ir, or, ball] {
            assert!(!fault_apart_from_shaft(1.0, r, fr));
        }
        // SKF 6205: BPFI 5.415, BPFO 3.585, 2·BSF 4.714 f_r, 8.6–17.5 Hz from the nearest
        // harmonic: apart at 1 s too.
        for r in ratios(BearingKinematics::skf_6205()) {
            assert!(fault_apart_from_shaft(1.0, r, fr));
        }
    }
}
