//! The shaft-speed estimate from the shaft harmonics (`featureplot::methods::speed`) and its
//! use when only a speed range is known, on signals whose speed is known by construction:
//! sums of sines in white noise, and synthetic bearing records.

mod common;

use featureplot::methods::speed::{refine_shaft_speed, SPEED_CONFIDENCE_BITS};
use featureplot::pipeline::{BearingDiagnosis, ShaftSpeed, SPEED_UNCERTAINTY};
use featureplot::{BearingKinematics, FaultKind, SyntheticBearing, Verdict};

const FS: f64 = 12_000.0;

/// Sines (frequency Hz, amplitude) in uniform noise of standard deviation `noise`.
fn sines(lines: &[(f64, f64)], seconds: f64, noise: f64, seed: u64) -> Vec<f64> {
    let n = (seconds * FS) as usize;
    let u = common::lcg(seed, n);
    (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            let s: f64 = lines
                .iter()
                .enumerate()
                .map(|(k, &(f, a))| a * (2.0 * std::f64::consts::PI * f * t + k as f64).sin())
                .sum();
            s + noise * 12f64.sqrt() * (u[i] - 0.5)
        })
        .collect()
}

/// Harmonics 1..=8 of `f` with amplitude `a`, except those `skip` names.
fn harmonics(f: f64, a: f64, skip: &[usize]) -> Vec<(f64, f64)> {
    (1..=8)
        .filter(|k| !skip.contains(k))
        .map(|k| (k as f64 * f, a))
        .collect()
}

#[test]
fn strong_lines_off_the_shaft_harmonics_do_not_set_the_speed() {
    // The shaft at 29.9 Hz with eight weak harmonics, and three lines 50 times stronger at
    // 4, 6 and 8 × 26.9 Hz (as on the CWRU rig, whose strongest lines, 107.6, 161.7 and
    // 215.3 Hz, are not shaft harmonics): the comb at 26.9 Hz meets three huge lines, the
    // one at 29.9 Hz eight small ones. Searched over 1000-2000 rpm.
    let shaft = 29.9;
    let mut lines = harmonics(shaft, 0.02, &[]);
    lines.extend([(4.0 * 26.9, 1.0), (6.0 * 26.9, 1.0), (8.0 * 26.9, 1.0)]);
    let x = sines(&lines, 10.0, 0.1, 1);
    let e = refine_shaft_speed(&x, FS, 1000.0 / 60.0, 2000.0 / 60.0).unwrap();
    // The estimate's grid step is 0.5 / (8 × 10 s) = 6 mHz.
    assert!((e.estimated_hz - shaft).abs() < 0.01, "{e:?}");
    assert!(e.confident, "{e:?}");
}

#[test]
fn the_octave_is_the_one_with_lines_between_the_harmonics() {
    // Shaft 29.9 Hz with harmonics 1-6 and 8 (the 7th absent) and strong even harmonics up
    // to the 16th: the comb at 2 f_r has all eight of its harmonics, the one at f_r seven of
    // eight, but f_r's odd harmonics lie between 2 f_r's: the shaft is f_r.
    let shaft = 29.9;
    let mut lines = harmonics(shaft, 0.02, &[7]);
    lines.extend((5..=8).map(|k| (2.0 * k as f64 * shaft, 0.05)));
    let x = sines(&lines, 10.0, 0.1, 2);
    let e = refine_shaft_speed(&x, FS, 20.0, 70.0).unwrap();
    assert!((e.estimated_hz - shaft).abs() < 0.01, "{e:?}");
    // And no shaft at half the speed: the comb at f_r / 2 has no first harmonic, although
    // its even harmonics are all of f_r's.
    let e = refine_shaft_speed(&x, FS, 10.0, 40.0).unwrap();
    assert!((e.estimated_hz - shaft).abs() < 0.01, "{e:?}");
}

#[test]
fn speeds_in_the_skirt_of_dc_are_not_estimated() {
    // 10 s at 0.1 Hz resolution: a shaft below 0.2 Hz has its first harmonic within two
    // resolutions of DC. The signal's 29.9 Hz comb is outside the range searched.
    let x = sines(&harmonics(29.9, 0.02, &[]), 10.0, 0.1, 3);
    let e = refine_shaft_speed(&x, FS, 1.0 / 60.0, 10.0 / 60.0).unwrap();
    assert!(!e.confident && e.evidence_bits == 0.0, "{e:?}");
    // A range reaching above it searches only there.
    let e = refine_shaft_speed(&x, FS, 1.0 / 60.0, 35.0).unwrap();
    assert!((e.estimated_hz - 29.9).abs() < 0.01 && e.confident, "{e:?}");
}

#[test]
fn noise_gives_no_confident_speed() {
    for seed in 0..5 {
        let x = sines(&[], 2.0, 1.0, 10 + seed);
        let e = refine_shaft_speed(&x, FS, 10.0, 60.0).unwrap();
        assert!(
            !e.confident && e.evidence_bits < SPEED_CONFIDENCE_BITS,
            "seed {seed}: {e:?}"
        );
    }
}

const SHAFT: f64 = 29.95;

/// 4 s of an SKF 6205 at [`SHAFT`] with `fault` and shaft harmonics 1-8.
fn machine(fault: FaultKind, seed: u64) -> SyntheticBearing {
    let mut s = SyntheticBearing::new(BearingKinematics::skf_6205(), SHAFT, FS, 4.0)
        .with_fault(fault, 1.0)
        .with_seed(seed);
    s.shaft_harmonics = vec![0.2, 0.1, 0.08, 0.05, 0.04, 0.03, 0.02, 0.02];
    s
}

#[test]
fn with_only_a_range_the_fault_lines_are_searched_around_the_estimate() {
    // An inner-race fault at 29.95 Hz on a machine with shaft harmonics, only 1000-2000 rpm
    // known: the estimate from the harmonics sets the speed, the fault lines are searched
    // ± SPEED_UNCERTAINTY about it, and the verdict is the fault's.
    let bearing = BearingKinematics::skf_6205();
    let shaft = SHAFT;
    let mut s = machine(FaultKind::InnerRace, 7);
    let x = s.generate().unwrap();
    let range = ShaftSpeed::Range {
        low_hz: 1000.0 / 60.0,
        high_hz: 2000.0 / 60.0,
    };
    let r = BearingDiagnosis::new(bearing, range).run(&x, FS).unwrap();
    assert_eq!(r.verdict(), Verdict::InnerRace, "{:?}", r.decision);
    assert!(r.speed.confident, "{:?}", r.speed);
    assert!((r.shaft_hz / shaft - 1.0).abs() < 1e-3, "{}", r.shaft_hz);
    let (lo, hi) = r.shaft_range_hz;
    let want = (
        r.shaft_hz * (1.0 - SPEED_UNCERTAINTY),
        r.shaft_hz * (1.0 + SPEED_UNCERTAINTY),
    );
    assert!(
        (lo - want.0).abs() < 1e-12 && (hi - want.1).abs() < 1e-12,
        "{:?}",
        r.shaft_range_hz
    );
    // Without shaft harmonics there is no confident estimate: the whole range is searched,
    // centred on its middle, and the fault is still found.
    s.shaft_harmonics.clear();
    let r = BearingDiagnosis::new(bearing, range)
        .run(&s.generate().unwrap(), FS)
        .unwrap();
    assert!(!r.speed.confident, "{:?}", r.speed);
    assert_eq!(r.shaft_range_hz, (1000.0 / 60.0, 2000.0 / 60.0));
    assert_eq!(r.verdict(), Verdict::InnerRace, "{:?}", r.decision);
}

#[test]
fn a_wrong_given_speed_is_warned_of_with_the_shaft_harmonics_speed() {
    // The machine turns at 29.95 Hz; the speed is given 10 % low, outside the ± 2 % the
    // fault lines are searched in, but within the ± 20 % the shaft harmonics are checked.
    let bearing = BearingKinematics::skf_6205();
    let shaft = SHAFT;
    let x = machine(FaultKind::OuterRace, 8).generate().unwrap();
    let run = |hz: f64| {
        BearingDiagnosis::new(bearing, ShaftSpeed::nominal(hz))
            .run(&x, FS)
            .unwrap()
    };
    let wrong = run(0.9 * shaft);
    let check = wrong.speed_check.expect("a warning");
    assert!((check.estimated_hz / shaft - 1.0).abs() < 1e-3, "{check:?}");
    let text = wrong.speed_warning().unwrap();
    assert!(
        text.contains(&format!("{:.1} rpm", check.estimated_hz * 60.0)),
        "{text}"
    );
    // With the true speed, or 1.5 % off (within the uncertainty), no warning.
    for hz in [shaft, 1.015 * shaft] {
        let r = run(hz);
        assert!(r.speed_check.is_none(), "{hz}: {:?}", r.speed_check);
        assert!(r.speed_warning().is_none());
    }
}
