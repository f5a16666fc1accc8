//! Checks of the sensor before any diagnosis: what in a record says the measurement itself
//! is suspect (a clipped amplifier or converter, a sensor that delivers a few quantisation
//! levels only, a record made of pasted copies of one stretch). They warn; a constant
//! record is refused ([`super::BearingDiagnosis::no_signal`]), and of a record of exact
//! copies the pipeline analyses one copy ([`repetition_period`]).
//!
//! ```
//! use featureplot::pipeline::checks::{signal_warnings, SignalWarning};
//!
//! // A sine clipped at ±0.5: the flat tops are runs of samples at the extreme value.
//! let x: Vec<f64> = (0..4_000)
//!     .map(|k| (0.05 * k as f64).sin().clamp(-0.5, 0.5))
//!     .collect();
//! let w = signal_warnings(&x);
//! assert!(matches!(w[0], SignalWarning::Clipping { level, .. } if level == 0.5));
//! ```

/// Something in the record that makes the measurement suspect.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SignalWarning {
    /// Many samples, or runs of consecutive ones, sit at the record's extreme value: the
    /// amplifier or the converter saturated, and the impacts a bearing fault makes are cut
    /// off.
    Clipping {
        /// The extreme value (input units).
        level: f64,
        /// Samples at ± that value.
        samples: usize,
        /// The longest run of consecutive samples there.
        longest_run: usize,
    },
    /// The record takes very few distinct values: a dead, disconnected or badly scaled
    /// sensor (quantisation noise only).
    FewLevels {
        /// Distinct sample values.
        levels: usize,
    },
    /// The record is exact copies of its first `period` samples (pasted together, or
    /// looped by a player): no measurement repeats itself bit for bit. The copies hold no
    /// new information, and their seams make the whole record periodic at the copy's
    /// length, a comb of lines 1/T apart that every fault's comb finds; the diagnosis
    /// analyses the first copy.
    Repeats {
        /// Samples per copy.
        period: usize,
        /// Copies (the last one possibly cut short).
        copies: f64,
    },
}

impl std::fmt::Display for SignalWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SignalWarning::Clipping {
                level,
                samples,
                longest_run,
            } => write!(
                f,
                "{samples} samples sit at the extreme value ±{level} (runs up to \
                 {longest_run} samples): the sensor or converter clipped; impacts are cut off"
            ),
            SignalWarning::FewLevels { levels } => write!(
                f,
                "the record takes only {levels} distinct values: a dead, disconnected or \
                 badly scaled sensor?"
            ),
            SignalWarning::Repeats { period, copies } => write!(
                f,
                "the record is {copies:.2} exact copies of its first {period} samples (pasted \
                 or looped?): the copies hold no new information, only the first is analysed"
            ),
        }
    }
}

/// Fewest consecutive samples at the extreme value that count as a clipped stretch: an
/// unclipped peak of a signal sampled at least twice per period of its highest frequency
/// meets its maximum in one sample, two when the peak falls between them.
pub const CLIPPING_RUN: usize = 3;

/// Fewest samples at ± the extreme value that count as clipping without a run (a clipped
/// ringing sampled a few times per period is cut for one or two samples at a time): an
/// unclipped record of continuous values meets its extreme once, a finely quantised one a
/// few times. Also at least one sample in 10⁴.
pub const CLIPPING_SAMPLES: usize = 8;

/// Fewer distinct values than this is a sensor delivering quantisation noise only (a 16-bit
/// converter delivers ~65,000 levels; a working accelerometer's noise spans dozens).
pub const FEW_LEVELS: usize = 16;

/// The number of distinct finite values of `signal` (−0 counted as 0) when it is below
/// `limit`, else `None`: one pass that stops at the `limit`-th distinct value (a sound
/// record reaches it within its first samples; sorting every sample to count them cost
/// 6 % of the whole diagnosis).
fn levels_below(signal: &[f64], limit: usize) -> Option<usize> {
    let mut seen: Vec<u64> = Vec::with_capacity(limit);
    for v in signal.iter().filter(|v| v.is_finite()) {
        let bits = (v + 0.0).to_bits();
        if !seen.contains(&bits) {
            if seen.len() + 1 >= limit {
                return None;
            }
            seen.push(bits);
        }
    }
    Some(seen.len())
}

/// Shortest copy [`repetition_period`] looks for (samples; the pipeline's shortest record).
pub const MIN_REPEAT: usize = 256;

/// Candidate periods [`repetition_period`] verifies before it gives up (each whose first
/// samples match; a record of long constant stretches could offer many).
pub const REPEAT_CANDIDATES: usize = 64;

/// The period P (samples, at least [`MIN_REPEAT`]) when `signal` is two or more exact
/// copies of its first P samples (x\[i + P\] = x\[i\] bit for bit for every i, the last copy
/// possibly cut short); `None` for any measured record. One pass over the candidate
/// periods (those where the first 16 samples recur), at most [`REPEAT_CANDIDATES`] of them
/// verified.
pub fn repetition_period(signal: &[f64]) -> Option<usize> {
    let n = signal.len();
    if n < 2 * MIN_REPEAT {
        return None;
    }
    let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    let head = &signal[..16];
    let mut tried = 0;
    for p in MIN_REPEAT..=n / 2 {
        if !same(&signal[p..p + 16], head) {
            continue;
        }
        if same(&signal[p..], signal) {
            return Some(p);
        }
        tried += 1;
        if tried >= REPEAT_CANDIDATES {
            return None;
        }
    }
    None
}

/// `signal`'s first copy when it is exact copies of one stretch ([`repetition_period`]),
/// else all of it: what the diagnosis analyses.
pub fn first_copy(signal: &[f64]) -> &[f64] {
    repetition_period(signal).map_or(signal, |period| &signal[..period])
}

/// The warnings about the record `signal` (empty for a sound measurement).
pub fn signal_warnings(signal: &[f64]) -> Vec<SignalWarning> {
    let mut out = Vec::new();
    if signal.len() >= 4 * FEW_LEVELS {
        if let Some(levels) = levels_below(signal, FEW_LEVELS).filter(|&n| n > 1) {
            // A few levels: the extremes are met often by quantisation, not clipping.
            return vec![SignalWarning::FewLevels { levels }];
        }
    }
    let peak = signal
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if peak > 0.0 {
        let mut samples = 0;
        let mut run = 0;
        let mut longest = 0;
        let mut runs = 0;
        for v in signal {
            if v.abs() == peak {
                samples += 1;
                run += 1;
                if run == CLIPPING_RUN {
                    runs += 1;
                }
                longest = longest.max(run);
            } else {
                run = 0;
            }
        }
        if runs > 0 || samples >= CLIPPING_SAMPLES.max(signal.len() / 10_000) {
            out.push(SignalWarning::Clipping {
                level: peak,
                samples,
                longest_run: longest,
            });
        }
    }
    if let Some(period) = repetition_period(signal) {
        out.push(SignalWarning::Repeats {
            period,
            copies: signal.len() as f64 / period as f64,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sound_noise_gives_no_warning() {
        let x = crate::test_signals::uniform(10_000, 0x9e37_79b9_7f4a_7c15);
        assert!(signal_warnings(&x).is_empty());
        // A sine sampled 8 times per period: its peaks are single samples.
        let y: Vec<f64> = (0..10_000)
            .map(|k| (std::f64::consts::FRAC_PI_4 * k as f64 + 0.3).sin())
            .collect();
        assert!(signal_warnings(&y).is_empty());
    }

    #[test]
    fn clipping_and_few_levels() {
        let x: Vec<f64> = (0..10_000)
            .map(|k| 2.0 * (0.01 * k as f64).sin().clamp(-0.9, 0.9))
            .collect();
        match signal_warnings(&x).as_slice() {
            [SignalWarning::Clipping {
                level, longest_run, ..
            }] => {
                assert_eq!(*level, 1.8);
                // arcsin(0.9) to π − arcsin(0.9) at 0.01 rad per sample: 90 samples.
                assert!((88..=92).contains(longest_run), "{longest_run}");
            }
            w => panic!("{w:?}"),
        }
        let q: Vec<f64> = (0..1_000).map(|k| ((k * 7) % 5) as f64 - 2.0).collect();
        assert_eq!(
            signal_warnings(&q),
            vec![SignalWarning::FewLevels { levels: 5 }]
        );
        // 15 levels (with −0 and 0 one level) are few; 16 are not.
        let r: Vec<f64> = (0..1_000)
            .map(|k| if k == 3 { -0.0 } else { (k % 15) as f64 })
            .collect();
        assert_eq!(
            signal_warnings(&r),
            vec![SignalWarning::FewLevels { levels: 15 }]
        );
        let r16: Vec<f64> = (0..1_000).map(|k| (k % 16) as f64).collect();
        assert!(!signal_warnings(&r16)
            .iter()
            .any(|w| matches!(w, SignalWarning::FewLevels { .. })));
    }

    #[test]
    fn pasted_copies_are_found_and_nothing_else() {
        let x = crate::test_signals::uniform(3_000, 7);
        // Three copies and a part of a fourth.
        let pasted: Vec<f64> = x.iter().cycle().take(3 * 3_000 + 700).copied().collect();
        assert_eq!(repetition_period(&pasted), Some(3_000));
        assert_eq!(
            signal_warnings(&pasted),
            vec![SignalWarning::Repeats {
                period: 3_000,
                copies: 9_700.0 / 3_000.0
            }]
        );
        // One sample of the third copy changed: not copies.
        let mut touched = pasted.clone();
        touched[6_500] += 1e-12;
        assert_eq!(repetition_period(&touched), None);
        // Noise is no copy; copies shorter than MIN_REPEAT are found as their shortest
        // multiple of at least that length.
        assert_eq!(repetition_period(&x), None);
        let short: Vec<f64> = x[..100].iter().cycle().take(5_000).copied().collect();
        assert_eq!(repetition_period(&short), Some(300));
        // Long zero stretches between spikes offer many candidates; the search stops.
        let sparse: Vec<f64> = (0..200_000)
            .map(|k| {
                if k % 997 == 0 || k == 150_001 {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        assert_eq!(repetition_period(&sparse), None);
    }
}
