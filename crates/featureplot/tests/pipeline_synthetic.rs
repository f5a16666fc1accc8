//! The fused pipeline on synthetic records whose truth is known by construction: each fault
//! alone, two faults together, healthy machines (shaft harmonics, a discrete line, random
//! shocks), with the nominal speed 2 % off the true one.

use featureplot::pipeline::{BearingDiagnosis, Method, ShaftSpeed};
use featureplot::{BearingKinematics, FaultKind, SyntheticBearing, Verdict};

const FS: f64 = 12_000.0;
const SHAFT: f64 = 29.95;

/// The faults a report names.
fn reported(r: &featureplot::pipeline::DiagnosisReport) -> Vec<FaultKind> {
    r.decision
        .faults
        .iter()
        .filter(|f| f.reported)
        .map(|f| f.kind)
        .collect()
}

fn diagnose(s: &SyntheticBearing, nominal_hz: f64) -> featureplot::pipeline::DiagnosisReport {
    let x = s.generate().expect("valid synthetic settings");
    BearingDiagnosis::new(s.kinematics, ShaftSpeed::nominal(nominal_hz))
        .run(&x, FS)
        .expect("pipeline runs")
}

#[test]
fn each_fault_with_the_speed_two_percent_off() {
    let bearing = BearingKinematics::skf_6205();
    for (kind, verdict) in [
        (FaultKind::InnerRace, Verdict::InnerRace),
        (FaultKind::OuterRace, Verdict::OuterRace),
        (FaultKind::Ball, Verdict::Ball),
    ] {
        for (seed, off) in [(1u64, 1.02), (2, 0.98)] {
            let s = SyntheticBearing::new(bearing, SHAFT, FS, 2.0)
                .with_fault(kind, 1.0)
                .with_seed(seed);
            let r = diagnose(&s, SHAFT * off);
            assert_eq!(
                r.verdict(),
                verdict,
                "{kind:?}, speed × {off}: {:?}",
                r.decision
            );
            assert!(r.decision.margin > 1.0);
            // The fundamental found is the true one (within the line tolerance), not the
            // nominal one 2 % away.
            let f = s.fault_frequencies().unwrap();
            let want = match kind {
                FaultKind::InnerRace => f.bpfi_hz,
                FaultKind::OuterRace => f.bpfo_hz,
                FaultKind::Ball => f.ball_fault_hz,
            };
            let found = r
                .methods
                .iter()
                .flat_map(|m| m.faults.iter())
                .filter(|x| x.kind == kind && !x.lines.is_empty())
                .max_by(|a, b| a.score.total_cmp(&b.score))
                .unwrap()
                .fundamental_hz;
            assert!(
                (found / want - 1.0).abs() < 0.005,
                "{kind:?}: {found} vs {want}"
            );
        }
    }
}

#[test]
fn two_faults_together_are_multiple() {
    // The decision reports a second fault only with at least a quarter of the first one's
    // margin (a strong fault's modulation products leave weaker evidence for other combs):
    // the inner-race defect, whose impacts the load zone weakens, is made twice as strong
    // as the outer-race one so that both stand out.
    let bearing = BearingKinematics::skf_6205();
    let s = SyntheticBearing::new(bearing, SHAFT, FS, 2.0)
        .with_fault(FaultKind::InnerRace, 2.0)
        .with_fault(FaultKind::OuterRace, 1.0)
        .with_seed(5);
    let r = diagnose(&s, SHAFT * 1.02);
    assert_eq!(r.verdict(), Verdict::Multiple, "{:?}", r.decision);
    let reported = reported(&r);
    assert!(reported.contains(&FaultKind::InnerRace) && reported.contains(&FaultKind::OuterRace));
}

#[test]
fn two_faults_that_ring_resonances_of_their_own_are_multiple() {
    // An outer-race defect strikes the housing directly, an inner-race or ball defect
    // through the rolling elements: their impacts can ring different resonances. Each
    // fault here alone is named right; the two together, with equal impacts, each in a
    // band of its own (2.5 and 4.5 kHz), are `multiple` whatever the ratio of their margins
    // (the whole-record rule alone, a quarter of the first margin, reported one fault in 4
    // of the nine 4 s records and in both 12 s ones).
    let bearing = BearingKinematics::skf_6205();
    // A fault's impacts on the machine (shaft harmonics, noise), or alone.
    let one = |kind: Option<FaultKind>, resonance_hz: f64, machine: bool, seed: u64, t: f64| {
        let mut s = SyntheticBearing::new(bearing, SHAFT, FS, t)
            .with_noise(if machine { 0.35 } else { 0.0 })
            .with_seed(seed);
        if let Some(k) = kind {
            s = s.with_fault(k, 1.0);
        }
        if !machine {
            s.shaft_harmonics.clear();
        }
        s.resonance_hz = resonance_hz;
        s.generate().expect("valid synthetic settings")
    };
    let add = |x: &[f64], y: &[f64]| -> Vec<f64> { x.iter().zip(y).map(|(p, q)| p + q).collect() };
    let run = |x: &[f64]| {
        BearingDiagnosis::new(bearing, ShaftSpeed::nominal(SHAFT))
            .run(x, FS)
            .expect("pipeline runs")
    };
    // Each pair with three seeds, 4 s; and two records of 12 s, analysed in two pieces.
    let pairs = [
        (FaultKind::InnerRace, FaultKind::OuterRace),
        (FaultKind::Ball, FaultKind::OuterRace),
        (FaultKind::InnerRace, FaultKind::Ball),
    ];
    let cases = pairs
        .into_iter()
        .flat_map(|(a, b)| (1..=3u64).map(move |seed| (a, b, seed, 4.0)))
        .chain([
            (FaultKind::InnerRace, FaultKind::OuterRace, 2, 12.0),
            (FaultKind::Ball, FaultKind::OuterRace, 2, 12.0),
        ]);
    for (a, b, seed, t) in cases {
        let xa = one(Some(a), 2_500.0, true, seed, t);
        let xb = one(Some(b), 4_500.0, false, seed + 10, t);
        let b_alone = add(&xb, &one(None, 4_500.0, true, seed + 20, t));
        for (x, kind) in [(&xa, a), (&b_alone, b)] {
            let r = run(x);
            assert_eq!(
                r.verdict(),
                kind.into(),
                "{kind:?} alone, seed {seed}, {t} s"
            );
        }
        let r = run(&add(&xa, &xb));
        let reported = reported(&r);
        assert!(
            r.verdict() == Verdict::Multiple && reported.contains(&a) && reported.contains(&b),
            "{a:?} + {b:?}, seed {seed}, {t} s: {:?}",
            r.decision
        );
    }
}

#[test]
fn healthy_machines_are_healthy() {
    for (i, bearing) in [
        BearingKinematics::skf_6205(),
        BearingKinematics::skf_6203(),
        BearingKinematics::mb_er16k(),
    ]
    .into_iter()
    .enumerate()
    {
        for seed in 0..4u64 {
            let mut s = SyntheticBearing::new(bearing, SHAFT, FS, 1.0 + seed as f64)
                .with_seed(100 * i as u64 + seed);
            s.shaft_harmonics = vec![0.4, 0.3, 0.2, 0.1, 0.05];
            s.lines = vec![(60.0 * (seed + 1) as f64, 0.2)];
            if seed % 2 == 1 {
                // Aperiodic shocks (looseness, process impacts): impulsive, not periodic.
                s.random_impacts = Some((40.0, 1.0));
            }
            let r = diagnose(&s, SHAFT * 1.02);
            assert_eq!(
                r.verdict(),
                Verdict::Healthy,
                "{bearing:?} seed {seed}: {:?}",
                r.decision
            );
        }
    }
}

#[test]
fn an_outer_race_fault_with_unequal_balls_is_not_a_ball_fault() {
    // With the outer race fixed, BPFO = Z · FTF, and balls that differ (in load, spacing or
    // size: the multibody model's unloaded balls lag the cage by 2–5 %) make the impact
    // train periodic with the cage: lines at every multiple of FTF around the BPFO
    // harmonics. On the MB ER-16K (Z = 9) the third of them, BPFO + 3 FTF = 12 FTF, lies
    // 0.8 % from the ball-fault frequency 2·BSF = 11.9 FTF: a ball comb finds it.
    let bearing = BearingKinematics::mb_er16k();
    let (fs, shaft) = (25_600.0, 35.0);
    let f = bearing.fault_frequencies(shaft).unwrap();
    let n = fs as usize;
    let mut x = vec![0.0; n];
    // Per-ball amplitudes repeating every Z impacts.
    let pattern = [1.0, 0.55, 1.3, 0.8, 1.45, 0.6, 1.1, 0.7, 1.25];
    let period = 1.0 / f.bpfo_hz;
    let mut j = 0usize;
    while j as f64 * period < 1.0 {
        let start = (j as f64 * period * fs).round() as usize;
        let a = pattern[j % pattern.len()];
        for k in 0..(0.004 * fs) as usize {
            if start + k >= n {
                break;
            }
            let t = k as f64 / fs;
            x[start + k] += a * (-t / 4e-4).exp() * (std::f64::consts::TAU * 5_000.0 * t).sin();
        }
        j += 1;
    }
    // Gaussian-like noise from a fixed LCG (sum of 4 uniforms).
    let mut state = 12345u64;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 * 2f64.powi(-53) - 0.5
    };
    for v in &mut x {
        *v += 0.1 * (uniform() + uniform() + uniform() + uniform());
    }
    let r = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(shaft))
        .run(&x, fs)
        .unwrap();
    assert_eq!(r.verdict(), Verdict::OuterRace, "{:?}", r.decision);
}

#[test]
fn inner_race_faults_of_a_6203_are_inner_race() {
    // On the SKF 6203 every fault frequency lies near a shaft harmonic (BPFI 4.95 f_r,
    // BPFO 3.05 f_r, 2·BSF 3.99 f_r), and an inner-race fault fills its envelope with shaft
    // harmonics and sidebands (the load zone turns with the shaft): the feature plot then
    // peaks in the outer-race and ball regions (at 3 f_r and 4 f_r). Before the feature
    // plot stopped counting as support of a fault's own, these records came out as
    // `outer_race` (12 kHz, 2 s: 3 of the 12 below; 48 kHz, 10 s, amplitude 1: 5 of 6) or
    // `multiple`.
    let bearing = BearingKinematics::skf_6203();
    let mut wrong = Vec::new();
    for (fs, duration, amplitude) in [(12_000.0, 2.0, 1.0), (12_000.0, 2.0, 3.0)] {
        for seed in 0..6u64 {
            let x = SyntheticBearing::new(bearing, 29.5, fs, duration)
                .with_fault(FaultKind::InnerRace, amplitude)
                .with_seed(seed)
                .generate()
                .unwrap();
            let r = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(29.5))
                .run(&x, fs)
                .unwrap();
            if r.verdict() != Verdict::InnerRace {
                wrong.push((fs, amplitude, seed, r.verdict()));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:?}");
}

#[test]
fn weak_inner_race_faults_of_a_6203_keep_their_load_zone_sidebands() {
    // A fault on the inner race is struck hardest at the bottom of the load zone, once a
    // turn: the synthetic strikes carry the weight cos^{3/2}(θ) over |θ| < 90°, and their
    // squared envelope cos³(θ), whose Fourier series puts lines at BPFI ± 2 f_r of 0.60 of
    // BPFI's (± f_r: 0.88). On a 6203 the outer race's comb with ± f_r sidebands fits those
    // lines from a fundamental 2–3 % off BPFO (BPFI − 2 f_r = 2.95 f_r, BPFO = 3.05 f_r),
    // and before the inner race's comb held them too, 5 of these 12 one-second records
    // (weak faults, the given speed 1.3 % high) came out `outer_race`; 1 with the ± 2 f_r
    // comb alone, none with the sideband cap beside it.
    let bearing = BearingKinematics::skf_6203();
    let (fs, shaft) = (12_000.0, 29.95);
    let mut right = 0;
    let mut verdicts = Vec::new();
    for amplitude in [0.3, 0.5] {
        for seed in 0..6u64 {
            let x = SyntheticBearing::new(bearing, shaft, fs, 1.0)
                .with_fault(FaultKind::InnerRace, amplitude)
                .with_seed(seed)
                .generate()
                .unwrap();
            let r = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(shaft * 1.013))
                .run(&x, fs)
                .unwrap();
            right += usize::from(r.verdict() == Verdict::InnerRace);
            verdicts.push((amplitude, seed, r.verdict()));
        }
    }
    assert!(right >= 10, "{right} of 12 inner_race: {verdicts:?}");
}

#[test]
fn outer_race_faults_of_a_6203_are_not_ball_faults() {
    // 4·BPFO of a 6203 lies 2 % above the third harmonic of 2·BSF: a ball comb finds that one
    // strong line (its other harmonics at the noise floor) and outscores the outer race's own
    // comb, and every fault of a 6203 explains the others' lines (its fault frequencies lie
    // near shaft harmonics), so no detected fault keeps support of its own. The decision
    // then takes the largest margin among the faults each of whose harmonics alone reaches
    // the threshold. Before that rule one of these three records was called `ball` with a
    // margin of 190 (`cargo run --release --example synthetic_isolation` found it).
    let bearing = BearingKinematics::skf_6203();
    let (fs, shaft) = (48_000.0, 29.95);
    let mut wrong = Vec::new();
    for seed in 0..3u64 {
        let mut s = SyntheticBearing::new(bearing, shaft, fs, 4.0)
            .with_fault(FaultKind::OuterRace, 3.0)
            .with_seed(seed);
        s.resonance_hz = 0.08 * fs;
        let x = s.generate().unwrap();
        let r = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(shaft * 1.01))
            .run(&x, fs)
            .unwrap();
        if r.verdict() != Verdict::OuterRace {
            wrong.push((seed, r.verdict(), r.decision.margin));
        }
    }
    assert!(wrong.is_empty(), "{wrong:?}");
}

#[test]
fn other_rigs_sampling_rates_and_resonances() {
    // Public rigs other than the one the subset comes from sample at other rates (the IMS
    // rig at 20.48 kHz, acquisition cards at 25.6 and 51.2 kHz, the MFPT set at 48.828 and
    // 97.656 kHz) and ring other resonances: every fault and the healthy machine, with the
    // MFPT rig's 8 rollers of 0.235 in on 1.245 in and the IMS rig's Rexnord ZA-2115 (16
    // rollers of 0.331 in on 2.815 in at 15.17°), the resonance at 10 % and 30 % of the
    // sampling rate, shaft harmonics, the nominal speed 1 % off.
    let mfpt = BearingKinematics::from_mm(8, 5.969, 31.623, 0.0).unwrap();
    let ims = BearingKinematics::from_mm(16, 8.407, 71.501, 15.17).unwrap();
    let mut wrong = Vec::new();
    for (bearing, shaft, fs) in [
        (mfpt, 25.0, 97_656.0),
        (ims, 33.33, 20_480.0),
        (mfpt, 25.0, 25_600.0),
    ] {
        for (resonance, fault, want) in [
            (0.1, None, Verdict::Healthy),
            (0.1, Some(FaultKind::InnerRace), Verdict::InnerRace),
            (0.3, Some(FaultKind::InnerRace), Verdict::InnerRace),
            (0.1, Some(FaultKind::OuterRace), Verdict::OuterRace),
            (0.3, Some(FaultKind::OuterRace), Verdict::OuterRace),
            (0.1, Some(FaultKind::Ball), Verdict::Ball),
        ] {
            let mut s = SyntheticBearing::new(bearing, shaft, fs, 1.0).with_seed(3);
            s.resonance_hz = resonance * fs;
            s.shaft_harmonics = vec![0.3, 0.15, 0.05, 0.05];
            if let Some(kind) = fault {
                s = s.with_fault(kind, 1.0);
            }
            let x = s.generate().unwrap();
            let r = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(shaft * 1.01))
                .run(&x, fs)
                .unwrap();
            if r.verdict() != want {
                wrong.push((fs, resonance, fault, r.verdict(), r.decision.margin));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:?}");
}

#[test]
fn a_long_record_whose_speed_wanders_is_diagnosed_in_pieces() {
    // 40 s of a weak outer-race fault on a machine whose speed wanders by ± 1 % over 20 s
    // (`cargo run --release --example long_records`): as one spectrum the lines smear over
    // ± 1 % and this record read healthy (margin 0.90), while records of 2–10 s of the same
    // machine name the fault. Analysed in four pieces of 10 s, the evidence
    // combined by Fisher's method, it is the outer race; the same machine without the
    // fault stays healthy.
    let bearing = BearingKinematics::skf_6205();
    for fault in [Some(FaultKind::OuterRace), None] {
        let mut s = SyntheticBearing::new(bearing, SHAFT, FS, 40.0).with_seed(0);
        s.speed_wander = Some((0.01, 20.0));
        if let Some(kind) = fault {
            s = s.with_fault(kind, 0.25);
        }
        let r = diagnose(&s, SHAFT);
        let want = if fault.is_some() {
            Verdict::OuterRace
        } else {
            Verdict::Healthy
        };
        assert_eq!(r.verdict(), want, "{:?}", r.decision);
        let p = r.pieces.expect("a 40 s record is cut");
        assert_eq!((p.count, p.seconds), (4, 10.0));
    }
}

#[test]
fn the_speed_wander_sets_the_impact_rate() {
    // A quiet record (no noise, no shaft harmonics, no jitter) of an outer-race fault at
    // 192 kHz whose speed wanders by ± 5 % over 2 s: the rate between consecutive impacts is
    // BPFO · (1 + w sin(2π t/P)) at their midpoint (the closed form of the rotation time's
    // derivative), to within the onsets' one-sample quantisation (about 0.06 %).
    let (fs, w, period) = (192_000.0, 0.05, 2.0);
    let bearing = BearingKinematics::skf_6205();
    let mut s = SyntheticBearing::new(bearing, SHAFT, fs, 4.0)
        .with_fault(FaultKind::OuterRace, 1.0)
        .with_noise(0.0);
    s.shaft_harmonics.clear();
    s.jitter = 0.0;
    s.resonance_hz = 20_000.0;
    s.speed_wander = Some((w, period));
    let x = s.generate().unwrap();
    let bpfo = s.fault_frequencies().unwrap().bpfo_hz;
    // Onsets: the first non-zero sample after a silent stretch.
    let onsets: Vec<f64> = (1..x.len())
        .filter(|&i| x[i] != 0.0 && x[i.saturating_sub(20)..i].iter().all(|&v| v == 0.0))
        .map(|i| i as f64 / fs)
        .collect();
    assert!(onsets.len() > 400, "{}", onsets.len());
    let mut worst: f64 = 0.0;
    for pair in onsets.windows(2) {
        let rate = 1.0 / (pair[1] - pair[0]);
        let mid = 0.5 * (pair[0] + pair[1]);
        let want = bpfo * (1.0 + w * (std::f64::consts::TAU * mid / period).sin());
        worst = worst.max((rate / want - 1.0).abs());
    }
    assert!(worst < 2e-3, "worst relative rate error {worst}");
}

/// The largest absolute sample of a quiet outer-race record (no noise, shaft harmonics or
/// jitter; 96 kHz, a 4 kHz resonance sampled 24 times a cycle) with the defect at `angle`
/// from the static load and a rotating load `rho` times the static one.
fn peak_of_outer_race(angle: f64, rho: f64) -> f64 {
    let mut s =
        SyntheticBearing::new(BearingKinematics::skf_6205(), SHAFT, 96_000.0, 2.0).with_noise(0.0);
    s.faults.push(featureplot::SyntheticFault {
        kind: FaultKind::OuterRace,
        amplitude: 1.0,
        position_rad: angle,
    });
    s.shaft_harmonics.clear();
    s.jitter = 0.0;
    s.rotating_load = rho;
    s.generate()
        .unwrap()
        .iter()
        .fold(0.0, |m: f64, v| m.max(v.abs()))
}

#[test]
fn a_rotating_load_strikes_the_defect_outside_the_load_zone() {
    // The load W_s (e_0 + ρ e(α)) and Stribeck's weight |W|/W_s · cos^{3/2}(θ − β), β the
    // load's direction. Closed forms of the largest weight over a turn (α), which the
    // strongest impact of 2 s (about 200 impacts, α spread over the turn) reaches:
    // θ = 0, ρ = 0: 1 (the reference); θ = π, ρ = 3: the load points at the defect with
    // |W| = 2, weight 2; θ = π/2, ρ = 1: |W| = 2 cos(α/2), β = α/2, largest
    // 2 cos u sin^{3/2} u at tan² u = 3/2: 0.8623; θ = π, ρ = 1: β stays within ± π/2, no
    // impact at all. Achieved: 6e-4 (the sampled peaks and the turn's sampling by the impacts).
    let reference = peak_of_outer_race(0.0, 0.0);
    assert!(reference > 0.5, "{reference}");
    let u = 1.5f64.sqrt().atan();
    let quarter = 2.0 * u.cos() * u.sin().powf(1.5);
    assert!((quarter - 0.8623).abs() < 1e-4, "{quarter}");
    for (angle, rho, want) in [
        (std::f64::consts::PI, 3.0, 2.0),
        (std::f64::consts::FRAC_PI_2, 1.0, quarter),
    ] {
        let ratio = peak_of_outer_race(angle, rho) / reference;
        assert!(
            (ratio / want - 1.0).abs() < 3e-3,
            "θ {angle}, ρ {rho}: {ratio} against {want}"
        );
    }
    assert_eq!(peak_of_outer_race(std::f64::consts::PI, 1.0), 0.0);
    // Without a rotating load a defect opposite the load zone is never struck.
    assert_eq!(peak_of_outer_race(std::f64::consts::PI, 0.0), 0.0);
}

#[test]
fn a_machine_that_knocks_once_a_turn_has_a_healthy_bearing() {
    // Knocks once a turn (looseness, a rub) put every shaft harmonic into the envelope; the
    // bearings' combs meet them from fundamentals 2 % off their own (a 6205's inner race at
    // 5.5 f_r on 10, 11 and 12 f_r; its outer race at 3.5 f_r on 6, 7 and 8 f_r). The truth
    // is the healthy bearing. (Before the shaft's lines were set apart, 2026-12-21, these
    // read `multiple` or a fault, margins up to 20.) The MB ER-16K's orders (BPFI 5.43, BPFO 3.57,
    // 2·BSF 4.62 f_r) lie as far from the shaft's harmonics. The SKF 6203's lie on them
    // (BPFI 4.95, BPFO 3.05, 2·BSF 3.99 f_r): every line of the knocks is one of each
    // fault's combs with its sidebands, read from a fundamental 1 % off (BPFI as 5 f_r), and
    // each feature-plot region holds a shaft harmonic; the speed the raw spectrum's
    // harmonics fix gives the shaft its lines (before 2026-12-22 every such record read
    // `inner_race`, then with the envelope's lines set apart `ball` by the feature plot).
    for (bearing, name) in [
        (BearingKinematics::skf_6205(), "SKF 6205"),
        (BearingKinematics::mb_er16k(), "MB ER-16K"),
        (BearingKinematics::skf_6203(), "SKF 6203"),
    ] {
        // Knocks 0.2 % of a turn early or late: strictly periodic ones the pre-whitening
        // removes with the other discrete lines. (Weaker knocks, 0.3, read healthy in 5 of
        // 6 seeds: `cargo run --release --example shaft_knocks`; there the raw spectrum's
        // shaft harmonics fall short of a clear speed, and the inner race's comb at 5.5 f_r
        // explains most of the shaft's harmonics.)
        for (amplitude, seed) in [(1.0, 0u64), (1.0, 1), (1.0, 2), (3.0, 0), (3.0, 2)] {
            let mut s = SyntheticBearing::new(bearing, SHAFT, FS, 4.0).with_seed(seed);
            s.knocks = Some((amplitude, 0.002));
            let r = diagnose(&s, SHAFT);
            assert_eq!(
                r.verdict(),
                Verdict::Healthy,
                "{name}, knocks {amplitude}, seed {seed}: {:?}",
                r.decision
            );
        }
    }
}

#[test]
fn a_fault_on_a_machine_that_knocks_once_a_turn_is_still_found() {
    // The shaft's lines are set apart only where the fault's own lines are not theirs: an
    // inner-race or outer-race fault of a 6205 beside the same knocks keeps its verdict, and
    // so does one of a 6203, whose fault frequencies lie 1–2 % from shaft harmonics (its
    // outer race was `ball`, `inner_race` or `multiple` in 4 of 6 seeds before 2026-12-22:
    // `cargo run --release --example shaft_knocks`).
    for (bearing, kind, want) in [
        (
            BearingKinematics::skf_6205(),
            FaultKind::InnerRace,
            Verdict::InnerRace,
        ),
        (
            BearingKinematics::skf_6205(),
            FaultKind::OuterRace,
            Verdict::OuterRace,
        ),
        (
            BearingKinematics::skf_6203(),
            FaultKind::InnerRace,
            Verdict::InnerRace,
        ),
        (
            BearingKinematics::skf_6203(),
            FaultKind::OuterRace,
            Verdict::OuterRace,
        ),
    ] {
        for seed in 0..3u64 {
            let mut s = SyntheticBearing::new(bearing, SHAFT, FS, 4.0)
                .with_fault(kind, 1.0)
                .with_seed(seed);
            s.knocks = Some((1.0, 0.002));
            let r = diagnose(&s, SHAFT);
            assert_eq!(r.verdict(), want, "{kind:?} seed {seed}: {:?}", r.decision);
        }
    }
}

#[test]
fn a_knocking_machine_given_a_speed_three_percent_off_is_healthy() {
    // A nameplate speed 3 % off the true one: the fault combs' slip allowance still reaches
    // lines 3 % away, so the shaft's own lines must be looked for where the raw spectrum's
    // harmonics show the shaft turning, beyond the given speed's range (before 2026-12-21,
    // session 23, they were looked for within it, and the knocks' harmonics read as a
    // fault's lines). The feature plot stays centred on the given speed, and its regions
    // then hold half-orders of the true one (the ball's 4.714 × 0.97 f_r region 4.5 f_r,
    // the inner race's 5.415 × 1.03 f_r region 5.5 f_r), where its segment averaging folds
    // a knock once a turn into two pulses: with the envelope showing the shaft's comb it is
    // not counted there (before 2026-12-22 these read `ball`, margins about 1.7).
    let bearing = BearingKinematics::skf_6205();
    for factor in [0.97, 1.03] {
        for seed in 0..3u64 {
            let mut s = SyntheticBearing::new(bearing, SHAFT, FS, 4.0).with_seed(seed);
            s.knocks = Some((3.0, 0.002));
            let r = diagnose(&s, SHAFT * factor);
            for m in r.methods.iter().filter(|m| m.method != Method::FeaturePlot) {
                for f in &m.faults {
                    assert!(
                        f.margin < 1.0,
                        "given {factor} x the speed, seed {seed}: {:?} {:?} {}",
                        m.method,
                        f.kind,
                        f.margin
                    );
                }
            }
            assert_eq!(
                r.verdict(),
                Verdict::Healthy,
                "given {factor} x the speed, seed {seed}: {:?}",
                r.decision
            );
        }
    }
}
