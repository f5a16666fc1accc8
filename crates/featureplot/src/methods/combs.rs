//! Fault combs: the lines physics predicts for each fault ([`fault_combs`]), a comb scored
//! in a squared envelope spectrum ([`score_fault`]: each line's evidence in bits against its
//! local floor, the lines combined by Fisher's method, the look-elsewhere cost of the
//! fundamentals tried; [`crate::methods::envelope`] has how a line is scored), and the
//! frequencies a fault's lines occupy ([`explained_intervals`]), which a weaker fault may not
//! use.
//!
//! # Sidebands and their harmonic
//!
//! A fault's sidebands come from a modulation of its strikes that is never negative — the
//! load on the defect as the shaft (inner race) or the cage (ball) carries it round, or a
//! load that turns with the shaft (outer race) — and the squared envelope of strikes
//! weighted by w(θ) ≥ 0 has at h·f + k·f_m the k-th Fourier coefficient of w², which is at
//! most its mean, the harmonic's own line. So no sideband stands above its harmonic, except
//! by the envelope pulse's spectrum (it falls with frequency, at most as 1/f) and a
//! slip-broadened line's lower peak (its width grows with f, its peak falls at most as
//! 1/f): a sideband at f_sb < h·f may reach (h·f / f_sb)² times the harmonic's amplitude,
//! one above it no more than the harmonic. Each sideband is scored at no more than that:
//! a comb whose harmonics sit at the noise floor and whose "sidebands" are another fault's
//! strong lines (a 6203's BPFI − 2 f_r = 2.95 f_r beside BPFO = 3.05 f_r; the ZA-2115's
//! BPFI − 2 f_r beside BPFO) scores only what its harmonics allow.

use crate::diagnosis::FaultKind;

use super::envelope::{fisher_bits, EnvelopeSpectrum, LineMeasurement, LINE_TOLERANCE};

/// Where a line of a fault's comb sits relative to the harmonic h·f.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LineOffset {
    /// The harmonic itself.
    Harmonic,
    /// h·f − f_r (inner race: shaft modulation).
    MinusShaft,
    /// h·f + f_r.
    PlusShaft,
    /// h·f − 2 f_r (inner race: the load zone's second harmonic).
    MinusTwoShaft,
    /// h·f + 2 f_r.
    PlusTwoShaft,
    /// h·f − FTF (ball: cage modulation).
    MinusCage,
    /// h·f + FTF.
    PlusCage,
    /// f/2: the ball spin frequency (a ball fault striking one race harder).
    Half,
    /// h·FTF: the cage frequency's harmonic h (a faulty ball, carried round by the cage,
    /// strikes hardest while it passes the load zone).
    Cage,
}

/// A line of a fault's comb: harmonic number and offset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CombLine {
    /// Harmonic h of the fault frequency.
    pub harmonic: u32,
    /// Offset from the harmonic.
    pub offset: LineOffset,
}

const fn line(harmonic: u32, offset: LineOffset) -> CombLine {
    CombLine { harmonic, offset }
}

/// The lines physics predicts for each fault (harmonics 1–3; inner race with ± f_r
/// sidebands, ball with ± FTF sidebands and the ball spin frequency BSF = f/2; outer race on
/// a stationary load without sidebands).
pub fn fault_comb(kind: FaultKind) -> &'static [CombLine] {
    fault_combs(kind)[0]
}

/// The cage comb of a ball fault: FTF and its harmonics 2 and 3. The faulty ball turns with
/// the cage and strikes hard only while it passes the load zone, so its impacts are
/// amplitude-modulated at the cage frequency (Randall & Antoni 2011, § 2.2), and in many
/// recordings the envelope shows that modulation more clearly than the ball-spin lines.
pub const CAGE_COMB: [CombLine; 3] = [
    line(1, LineOffset::Cage),
    line(2, LineOffset::Cage),
    line(3, LineOffset::Cage),
];

/// The fault frequency's harmonics 1–3 alone: the comb of an outer-race fault, and the
/// second comb of an inner-race or ball fault whose modulation sidebands are weak.
///
/// Sidebands need a modulation: an inner-race fault's at f_r only when the fault turns
/// through a load zone (a radial load; under a pure axial load every ball is equally
/// loaded), a ball fault's at FTF likewise. Fisher's combination spends the evidence of the
/// strong lines on the absent ones (three harmonics at 25, 7 and 7 bits score about 31 bits
/// alone but about 20 bits among six empty sidebands), so each fault with sidebands is also
/// scored on its harmonics alone, and pays one more comb in its look-elsewhere cost.
pub const HARMONIC_COMB: [CombLine; 3] = [
    line(1, LineOffset::Harmonic),
    line(2, LineOffset::Harmonic),
    line(3, LineOffset::Harmonic),
];

/// Every comb of a fault: the fault's own lines ([`fault_comb`]); for an inner-race or ball
/// fault also its harmonics alone ([`HARMONIC_COMB`]); for a ball fault also the cage comb
/// ([`CAGE_COMB`]); for an outer-race fault also its harmonics with ± f_r sidebands. The
/// last is the outer race under a rotating load: the bearing carries the static load plus
/// an unbalance's centrifugal force turning with the shaft, so the load zone swings once a
/// turn and strikes on a fault at the zone's edge or outside it (3:00, 12:00) come in bursts
/// once a turn (the same modulation an inner-race fault has;
/// [`crate::SyntheticBearing::rotating_load`]). An inner-race fault has a third comb, its
/// harmonics with ± f_r and ± 2 f_r: the load zone's second harmonic (for strikes weighted
/// cos^{3/2}(θ) over |θ| < 90°, lines at ± 2 f_r of 0.60 of the harmonic's amplitude, at
/// ± f_r 0.88). A fault's score is its best comb's, less log₂ of the number of combs tried.
pub fn fault_combs(kind: FaultKind) -> &'static [&'static [CombLine]] {
    use LineOffset::*;
    // Harmonics 1–3 with ± f_r: an inner-race fault's lines, and an outer-race fault's under
    // a rotating load.
    const SHAFT_SIDEBANDS: [CombLine; 9] = [
        line(1, Harmonic),
        line(1, MinusShaft),
        line(1, PlusShaft),
        line(2, Harmonic),
        line(2, MinusShaft),
        line(2, PlusShaft),
        line(3, Harmonic),
        line(3, MinusShaft),
        line(3, PlusShaft),
    ];
    // Harmonics 1–3 with ± f_r and ± 2 f_r: an inner-race fault in a load zone. The strikes'
    // squared envelope follows the load's cos^{3/2}(θ) squared over the zone (|θ| < 90° for
    // a bearing without clearance), whose Fourier series gives the ± 2 f_r sidebands 0.60
    // of the harmonic's amplitude (± f_r: 0.88, ± 3 f_r: 0.29).
    const LOAD_ZONE_SIDEBANDS: [CombLine; 15] = [
        line(1, Harmonic),
        line(1, MinusShaft),
        line(1, PlusShaft),
        line(1, MinusTwoShaft),
        line(1, PlusTwoShaft),
        line(2, Harmonic),
        line(2, MinusShaft),
        line(2, PlusShaft),
        line(2, MinusTwoShaft),
        line(2, PlusTwoShaft),
        line(3, Harmonic),
        line(3, MinusShaft),
        line(3, PlusShaft),
        line(3, MinusTwoShaft),
        line(3, PlusTwoShaft),
    ];
    const BALL: [CombLine; 10] = [
        line(1, Harmonic),
        line(1, MinusCage),
        line(1, PlusCage),
        line(2, Harmonic),
        line(2, MinusCage),
        line(2, PlusCage),
        line(3, Harmonic),
        line(3, MinusCage),
        line(3, PlusCage),
        line(1, Half),
    ];
    const OUTER_COMBS: [&[CombLine]; 2] = [&HARMONIC_COMB, &SHAFT_SIDEBANDS];
    const INNER_COMBS: [&[CombLine]; 3] = [&SHAFT_SIDEBANDS, &HARMONIC_COMB, &LOAD_ZONE_SIDEBANDS];
    const BALL_COMBS: [&[CombLine]; 3] = [&BALL, &HARMONIC_COMB, &CAGE_COMB];
    match kind {
        FaultKind::OuterRace => &OUTER_COMBS,
        FaultKind::InnerRace => &INNER_COMBS,
        FaultKind::Ball => &BALL_COMBS,
    }
}

/// The frequency of a comb line for the fundamental `f` (Hz), shaft `fr` and cage `ftf`.
pub fn line_frequency(l: &CombLine, f: f64, fr: f64, ftf: f64) -> f64 {
    let h = l.harmonic as f64 * f;
    match l.offset {
        LineOffset::Harmonic => h,
        LineOffset::MinusShaft => h - fr,
        LineOffset::PlusShaft => h + fr,
        LineOffset::MinusTwoShaft => h - 2.0 * fr,
        LineOffset::PlusTwoShaft => h + 2.0 * fr,
        LineOffset::MinusCage => h - ftf,
        LineOffset::PlusCage => h + ftf,
        LineOffset::Half => 0.5 * f,
        LineOffset::Cage => l.harmonic as f64 * ftf,
    }
}

/// How fast a comb line moves with the fundamental: d(line frequency)/d f.
fn line_rate(l: &CombLine, search: &CombSearch) -> f64 {
    let h = l.harmonic as f64;
    match l.offset {
        LineOffset::Harmonic => h,
        LineOffset::MinusShaft => h - search.shaft_ratio,
        LineOffset::PlusShaft => h + search.shaft_ratio,
        LineOffset::MinusTwoShaft => h - 2.0 * search.shaft_ratio,
        LineOffset::PlusTwoShaft => h + 2.0 * search.shaft_ratio,
        LineOffset::MinusCage => h - search.cage_ratio,
        LineOffset::PlusCage => h + search.cage_ratio,
        LineOffset::Half => 0.5,
        LineOffset::Cage => h * search.cage_ratio,
    }
    .abs()
}

/// The search window's half-width of a line at `f_hz` (Hz).
pub fn line_half_width(spectrum: &EnvelopeSpectrum, f_hz: f64) -> f64 {
    line_half_width_at(spectrum.resolution_hz, f_hz)
}

/// [`line_half_width`] in a spectrum of resolution `resolution_hz`.
pub(crate) fn line_half_width_at(resolution_hz: f64, f_hz: f64) -> f64 {
    (LINE_TOLERANCE * f_hz).max(resolution_hz)
}

/// One line of a fault's evidence.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LineEvidence {
    /// Harmonic number.
    pub harmonic: u32,
    /// Offset from the harmonic.
    pub offset: LineOffset,
    /// The measurement (`None` when the line lies beyond the spectrum or was excluded).
    pub line: Option<LineMeasurement>,
}

impl LineEvidence {
    /// The line's bits (0 when not measured).
    pub fn bits(&self) -> f64 {
        self.line.map_or(0.0, |l| l.bits)
    }
}

/// The evidence of one fault in one spectrum.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FaultEvidence {
    /// The fault.
    pub kind: FaultKind,
    /// Score in bits (see the module documentation): about −log₂ of the probability that
    /// noise scores as high; negative when the comb is weaker than the look-elsewhere cost.
    pub score: f64,
    /// The fundamental where the score is largest (Hz).
    pub fundamental_hz: f64,
    /// The comb's lines at that fundamental.
    pub lines: Vec<LineEvidence>,
}

/// What a fault's comb needs besides the spectrum: the search range of its fundamental and
/// the ratios of the shaft and cage frequencies to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CombSearch {
    /// The fault.
    pub kind: FaultKind,
    /// Lowest and highest fundamental tried (Hz).
    pub fundamental_hz: (f64, f64),
    /// f_r / f (the shaft frequency as a fraction of the fault frequency).
    pub shaft_ratio: f64,
    /// FTF / f.
    pub cage_ratio: f64,
}

/// Sidebands closer to their harmonic than this many resolutions are left out of a comb:
/// the record cannot separate them from the harmonic.
pub const MIN_SIDEBAND_RESOLUTIONS: f64 = 2.0;

/// The best-scoring fundamental of `search` in `spectrum`, with the lines there; bins inside
/// `excluded` (Hz intervals) are not used. The score is Fisher's combination of the lines'
/// p-values in bits, less the look-elsewhere cost of the fundamentals tried (see the
/// module documentation).
pub fn score_fault(
    spectrum: &EnvelopeSpectrum,
    search: &CombSearch,
    excluded: &[(f64, f64)],
) -> FaultEvidence {
    let combs = fault_combs(search.kind);
    let cost = (combs.len() as f64).log2();
    combs
        .iter()
        .filter_map(|comb| score_comb(spectrum, search, comb, excluded, f64::INFINITY))
        .max_by(|a, b| a.score.total_cmp(&b.score))
        .map(|mut e| {
            e.score -= cost;
            e
        })
        .unwrap_or(FaultEvidence {
            kind: search.kind,
            score: 0.0,
            fundamental_hz: 0.5 * (search.fundamental_hz.0 + search.fundamental_hz.1),
            lines: Vec::new(),
        })
}

/// Whether a line is a modulation sideband of its harmonic.
fn is_sideband(offset: LineOffset) -> bool {
    matches!(
        offset,
        LineOffset::MinusShaft
            | LineOffset::PlusShaft
            | LineOffset::MinusTwoShaft
            | LineOffset::PlusTwoShaft
            | LineOffset::MinusCage
            | LineOffset::PlusCage
    )
}

/// Limits each sideband's amplitude by its harmonic's (see the module documentation,
/// "Sidebands and their harmonic"): at most (h·f / f_sb)² times the harmonic's measured
/// amplitude, its bits recomputed against its own floor and window. A harmonic that was
/// not measured because its window is excluded (the shaft's 1× and 2× lines, or another
/// fault's lines in the own-support test) may be hidden under the line there, so that
/// line, measured without the exclusions at `harmonic_hz(h)`, bounds it. A sideband whose
/// harmonic lies beyond the spectrum keeps its bits.
fn cap_sidebands(
    lines: &mut [LineEvidence],
    spectrum: &EnvelopeSpectrum,
    harmonic_hz: impl Fn(u32) -> f64,
) {
    for i in 0..lines.len() {
        let (h, offset) = (lines[i].harmonic, lines[i].offset);
        let Some(sb) = lines[i].line.filter(|_| is_sideband(offset)) else {
            continue;
        };
        let measured = lines
            .iter()
            .find(|c| c.harmonic == h && c.offset == LineOffset::Harmonic)
            .and_then(|c| c.line);
        let Some(carrier) = measured.or_else(|| {
            let fc = harmonic_hz(h);
            (fc > 0.0 && fc < spectrum.max_hz())
                .then(|| spectrum.measure(fc, line_half_width(spectrum, fc), &[]))
                .flatten()
        }) else {
            continue;
        };
        let allowance = (carrier.expected_hz / sb.expected_hz).max(1.0).powi(2);
        let most = allowance * carrier.amplitude;
        if sb.amplitude <= most || sb.floor <= 0.0 {
            continue;
        }
        let half_width = line_half_width(spectrum, sb.expected_hz);
        lines[i].line = Some(LineMeasurement {
            bits: spectrum.line_bits(most, sb.floor, half_width).min(sb.bits),
            ..sb
        });
    }
}

/// One comb's best fundamental; `None` when the record resolves none of its lines. Each
/// line adds at most `cap` bits to the combination (a comb that must be regular rather
/// than carried by a few strong lines; `f64::INFINITY` for a fault's).
pub(crate) fn score_comb(
    spectrum: &EnvelopeSpectrum,
    search: &CombSearch,
    comb: &[CombLine],
    excluded: &[(f64, f64)],
    cap: f64,
) -> Option<FaultEvidence> {
    let (lo, hi) = search.fundamental_hz;
    let res = spectrum.resolution_hz;
    let min_offset = MIN_SIDEBAND_RESOLUTIONS * res;
    let ftf = search.cage_ratio * lo;
    let resolvable = |l: &CombLine| match l.offset {
        LineOffset::MinusShaft
        | LineOffset::PlusShaft
        | LineOffset::MinusTwoShaft
        | LineOffset::PlusTwoShaft => search.shaft_ratio * lo >= min_offset,
        LineOffset::MinusCage | LineOffset::PlusCage => ftf >= min_offset,
        LineOffset::Cage => ftf >= 2.0 * min_offset,
        LineOffset::Harmonic | LineOffset::Half => true,
    };
    let comb: Vec<CombLine> = comb.iter().copied().filter(resolvable).collect();
    if comb.is_empty() {
        return None;
    }
    // The fastest line moves `top` times as fast as the fundamental: the grid is fine
    // enough for it (half a line window), and it sets the number of independent combs.
    let top = comb
        .iter()
        .map(|l| line_rate(l, search))
        .fold(0.0, f64::max)
        .max(1e-9);
    let step = 0.5 * (LINE_TOLERANCE * lo).max(res / top);
    let count = ((hi - lo) / step).ceil() as usize + 1;
    let independent = ((hi - lo) * top / res).max(1.0);
    let mut excluded_at = excluded.to_vec();
    let mut score_at = |f: f64| -> (f64, Vec<LineEvidence>) {
        let fr = search.shaft_ratio * f;
        let ftf = search.cage_ratio * f;
        let excluded = with_shaft_lines(&mut excluded_at, excluded.len(), fr, res);
        let mut lines = Vec::with_capacity(comb.len());
        for l in &comb {
            let fl = line_frequency(l, f, fr, ftf);
            let m = if fl > 0.0 && fl < spectrum.max_hz() {
                spectrum.measure(fl, line_half_width(spectrum, fl), excluded)
            } else {
                None
            };
            lines.push(LineEvidence {
                harmonic: l.harmonic,
                offset: l.offset,
                line: m,
            });
        }
        cap_sidebands(&mut lines, spectrum, |h| {
            line_frequency(&line(h, LineOffset::Harmonic), f, fr, ftf)
        });
        let mut sum_ln = 0.0;
        let mut used = 0usize;
        for m in lines.iter().filter_map(|l| l.line) {
            sum_ln += m.bits.min(cap) * std::f64::consts::LN_2;
            used += 1;
        }
        (fisher_bits(used, sum_ln), lines)
    };
    let mut best_f = lo;
    let mut best_s = f64::NEG_INFINITY;
    for i in 0..count {
        let f = (lo + i as f64 * step).min(hi);
        let (s, _) = score_at(f);
        if s > best_s {
            best_s = s;
            best_f = f;
        }
    }
    let (s, lines) = score_at(best_f);
    Some(FaultEvidence {
        kind: search.kind,
        score: s - independent.log2(),
        fundamental_hz: best_f,
        lines,
    })
}

/// The shaft harmonics every rotating machine shows in its envelope (1× from unbalance,
/// 2× from misalignment) whose main lobes no comb line may use: a fault line the record
/// cannot tell from them is no evidence of the fault.
pub const SHAFT_LINES_EXCLUDED: u32 = 2;

/// `buf[..keep]` (the caller's exclusions) followed by the main lobes (± one resolution
/// `res`) of the shaft harmonics 1..=[`SHAFT_LINES_EXCLUDED`] of `fr`.
fn with_shaft_lines(buf: &mut Vec<(f64, f64)>, keep: usize, fr: f64, res: f64) -> &[(f64, f64)] {
    buf.truncate(keep);
    buf.push((0.0, 2.0 * res));
    for n in 1..=SHAFT_LINES_EXCLUDED {
        let f = f64::from(n) * fr;
        buf.push((f - res, f + res));
    }
    buf
}

/// Highest order of the shaft sidebands a fault explains: an inner-race fault turns with the
/// shaft through the load zone, a window much shorter than a turn, so its impacts are
/// modulated by many shaft harmonics (Randall & Antoni 2011, fig. 4); the outer race and the
/// ball see the shaft only through unbalance and misalignment.
pub fn explained_shaft_orders(kind: FaultKind) -> i32 {
    match kind {
        FaultKind::InnerRace => 4,
        FaultKind::OuterRace | FaultKind::Ball => 2,
    }
}

/// The frequency intervals (Hz) a fault's lines occupy at `fundamental_hz`: harmonics 1–5
/// with their shaft sidebands up to [`explained_shaft_orders`] (an inner-race fault also
/// explains the shaft harmonics themselves, its load-zone modulation), the ball's ± FTF and
/// ± 2 FTF sidebands, BSF and the cage harmonics 1–5, the outer race's cage sidebands up to
/// ± Z/2 (unequal balls repeat once per cage turn; BPFO = Z·FTF): what a stronger fault
/// explains and a weaker one may not use.
/// The fault frequency fixes the harmonics, but the shaft frequency behind a sideband is
/// known only within the rolling elements' `slip` (the fault frequency is
/// f_r × order × (1 ± slip)), so an m-th sideband's interval is widened by m × slip × f_r;
/// and the fundamental is known only within one line window, so each interval is widened
/// by its order times that window too. Each interval is then widened to the footprint of
/// the line found in it ([`EnvelopeSpectrum::footprint`]): a strong line's skirt is its
/// own, not another fault's evidence.
pub fn explained_intervals(
    spectrum: &EnvelopeSpectrum,
    search: &CombSearch,
    fundamental_hz: f64,
    slip: f64,
) -> Vec<(f64, f64)> {
    let fr = search.shaft_ratio * fundamental_hz;
    let ftf = search.cage_ratio * fundamental_hz;
    let orders = explained_shaft_orders(search.kind);
    let first = if search.kind == FaultKind::InnerRace {
        0
    } else {
        1
    };
    let mut centres: Vec<(f64, f64)> = Vec::new();
    for h in first..=5u32 {
        let base = h as f64 * fundamental_hz;
        for m in -orders..=orders {
            if h == 0 && m <= 0 {
                continue;
            }
            centres.push((base + m as f64 * fr, m.unsigned_abs() as f64 * slip * fr));
        }
        if search.kind == FaultKind::Ball && h > 0 {
            for m in [-2.0, -1.0, 1.0, 2.0] {
                centres.push((base + m * ftf, f64::abs(m) * slip * ftf));
            }
        }
        if search.kind == FaultKind::OuterRace && h > 0 {
            // BPFO = Z·FTF, and balls that differ (in load, spacing, size) repeat their
            // pattern of impacts once per cage turn: lines at every multiple of FTF, up to
            // ±Z/2 of them around each harmonic (beyond, the next harmonic's).
            let balls = (1.0 / search.cage_ratio).round().max(1.0);
            let half = (balls / 2.0).floor() as i32;
            for m in (-half..=half).filter(|&m| m != 0) {
                let m = f64::from(m);
                centres.push((base + m * ftf, m.abs() * slip * ftf));
            }
        }
    }
    if search.kind == FaultKind::Ball {
        centres.push((0.5 * fundamental_hz, 0.0));
        for h in 1..=5 {
            centres.push((h as f64 * ftf, h as f64 * slip * ftf));
        }
    }
    centres
        .into_iter()
        .filter(|&(f, _)| f > 0.0)
        .map(|(f, extra)| explained_interval(spectrum, f, extra, fundamental_hz))
        .collect()
}

/// The interval a fault line at `f_hz` of a comb whose fundamental is `fundamental_hz`
/// occupies: its line window, widened by `extra_hz` (its sideband's slip) and by its order
/// f/f₀ times the fundamental's own window (the comb accepts a fundamental that far off),
/// then to the footprint of the line found in it.
pub(crate) fn explained_interval(
    spectrum: &EnvelopeSpectrum,
    f_hz: f64,
    extra_hz: f64,
    fundamental_hz: f64,
) -> (f64, f64) {
    let w = line_half_width(spectrum, f_hz)
        + extra_hz
        + f_hz / fundamental_hz * line_half_width(spectrum, fundamental_hz);
    spectrum.footprint((f_hz - w, f_hz + w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::envelope::{squared_envelope, window_max_bits};
    use crate::test_signals::gaussian;

    #[test]
    fn shaft_lines_are_not_cage_lines() {
        // Noise modulated at 1× and 2× shaft (unbalance, misalignment) and nothing else. In
        // 0.2 s (5 Hz resolution) the 1× line lies within a resolution of the ball's
        // 2·FTF and 3·FTF windows (0.80 and 1.20 f_r); read as the cage comb it scores like
        // a ball fault (209 bits for the first seed without the exclusion). Left out, the score is
        // noise's: below 12 bits (2^−12 under noise), as in the test above.
        let (fs, fr) = (12_000.0, 29.95);
        let (ball, ftf) = (4.714 * fr, 0.398 * fr);
        let search = CombSearch {
            kind: FaultKind::Ball,
            fundamental_hz: (0.96 * ball, 1.04 * ball),
            shaft_ratio: fr / ball,
            cage_ratio: ftf / ball,
        };
        for seed in 0..20u64 {
            let x: Vec<f64> = gaussian(2_400, 0x9e37_79b9_7f4a_7c15 ^ (seed + 1))
                .iter()
                .enumerate()
                .map(|(i, g)| {
                    let w = 2.0 * std::f64::consts::PI * fr * i as f64 / fs;
                    g * (1.0 + 0.6 * w.cos() + 0.3 * (2.0 * w).cos())
                })
                .collect();
            let s = squared_envelope(&x, fs, (0.0, 6_000.0), 800.0).unwrap();
            let e = score_fault(&s, &search, &[]);
            assert!(e.score < 12.0, "seed {seed}: {} {:?}", e.score, e.lines);
        }
    }

    /// Impacts at `f` Hz ringing at 3 kHz, amplitude-modulated by 1 + m·cos(2π f_r t), in
    /// white noise.
    fn impacts(n: usize, fs: f64, f: f64, fr: f64, m: f64, seed: u64) -> Vec<f64> {
        let mut x = gaussian(n, seed);
        let period = fs / f;
        let mut k = 0.0;
        while k < n as f64 {
            let start = k.round() as usize;
            let a = 1.0 + m * (2.0 * std::f64::consts::PI * fr * k / fs).cos();
            for j in 0..200.min(n - start.min(n)) {
                let t = j as f64 / fs;
                x[start + j] +=
                    1.5 * a * (-700.0 * t).exp() * (2.0 * std::f64::consts::PI * 3_000.0 * t).sin();
            }
            k += period;
        }
        x
    }

    #[test]
    fn inner_race_without_sidebands_scores_on_its_harmonics() {
        // Without load-zone modulation an inner-race fault's envelope holds its harmonics
        // only: the harmonic comb wins (three lines), and scores more than the comb with
        // the six empty sidebands. With deep modulation the sideband comb wins.
        let (fs, fr, bpfi) = (12_000.0, 29.95, 162.19);
        let search = CombSearch {
            kind: FaultKind::InnerRace,
            fundamental_hz: (155.0, 168.0),
            shaft_ratio: fr / bpfi,
            cage_ratio: 0.398 * fr / bpfi,
        };
        let plain = impacts(24_000, fs, bpfi, fr, 0.0, 7);
        let s = squared_envelope(&plain, fs, (2_000.0, 4_000.0), 600.0).unwrap();
        let e = score_fault(&s, &search, &[]);
        assert_eq!(e.lines.len(), 3, "{:?}", e.lines);
        assert!(e.lines.iter().all(|l| l.offset == LineOffset::Harmonic));
        let with_sidebands = score_comb(
            &s,
            &search,
            fault_comb(FaultKind::InnerRace),
            &[],
            f64::INFINITY,
        )
        .unwrap()
        .score;
        assert!(
            e.score > with_sidebands + 2.0,
            "{} vs {with_sidebands}",
            e.score
        );

        let modulated = impacts(24_000, fs, bpfi, fr, 0.9, 7);
        let s = squared_envelope(&modulated, fs, (2_000.0, 4_000.0), 600.0).unwrap();
        let e = score_fault(&s, &search, &[]);
        assert_eq!(e.lines.len(), 9, "{:?}", e.lines);
    }

    #[test]
    fn no_sideband_scores_above_its_harmonic() {
        let s = EnvelopeSpectrum {
            band_hz: (0.0, 1.0),
            step_hz: 0.25,
            resolution_hz: 1.0,
            values: vec![1.0; 4000],
            floor: vec![1.0; 4000],
        };
        let measured = |f: f64, amplitude: f64| {
            let widths = 2.0 * line_half_width(&s, f) / s.resolution_hz;
            Some(LineMeasurement {
                expected_hz: f,
                found_hz: f,
                amplitude,
                floor: 1.0,
                bits: window_max_bits(std::f64::consts::LN_2 * amplitude * amplitude, widths),
            })
        };
        let line = |offset, line| LineEvidence {
            harmonic: 1,
            offset,
            line,
        };
        // Harmonic at 500 Hz, twice the floor; sidebands of 100 × the floor at 400 and
        // 600 Hz, and one of 2.2 × at 400 Hz.
        let mut lines = vec![
            line(LineOffset::Harmonic, measured(500.0, 2.0)),
            line(LineOffset::MinusShaft, measured(400.0, 100.0)),
            line(LineOffset::PlusShaft, measured(600.0, 100.0)),
            line(LineOffset::MinusTwoShaft, measured(400.0, 2.2)),
            line(LineOffset::PlusTwoShaft, measured(600.0, 0.5)),
        ];
        let before = lines.clone();
        let at_500 = |h: u32| 500.0 * h as f64;
        cap_sidebands(&mut lines, &s, at_500);
        let bits = |i: usize| lines[i].line.unwrap().bits;
        // Below the harmonic: at most (500/400)² × 2 = 3.125 × the floor.
        assert_eq!(bits(1), measured(400.0, 3.125).unwrap().bits);
        // Above it: at most the harmonic's amplitude.
        assert_eq!(bits(2), measured(600.0, 2.0).unwrap().bits);
        // Within the allowance, or weaker than the harmonic: unchanged.
        assert_eq!(lines[3], before[3]);
        assert_eq!(lines[4], before[4]);
        // A harmonic beyond the spectrum bounds nothing.
        let mut orphan = before[1..].to_vec();
        cap_sidebands(&mut orphan, &s, |_| 1e6);
        assert_eq!(orphan, before[1..].to_vec());
        // An excluded harmonic (not measured) is bounded by what the spectrum holds where
        // it would be: here the floor, 1 × (a local maximum of the flat spectrum), so the
        // sideband at 400 Hz is held to (500/400)² × 1 and the one at 600 Hz to 1 ×.
        let mut hidden = before.clone();
        hidden[0].line = None;
        cap_sidebands(&mut hidden, &s, at_500);
        assert_eq!(
            hidden[1].line.unwrap().bits,
            measured(400.0, 1.5625).unwrap().bits
        );
        assert_eq!(
            hidden[2].line.unwrap().bits,
            measured(600.0, 1.0).unwrap().bits
        );
    }
}
