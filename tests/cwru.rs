//! Detection on real CWRU recordings (`../shared/data/cwru/`, or `$MACHDIAG_CWRU_DIR`).
//!
//! Asserted records, and why these:
//! * the healthy baseline (file 97, 48 kHz, drive end and fan end, decimated to 12 kHz with
//!   the anti-alias filter): no fault;
//! * every 12 kHz drive-end inner-race record (0.007, 0.014, 0.021 in; 0 and 1 hp) and the
//!   outer-race records at 6:00 of 0.007 and 0.021 in: the published benchmark study (Smith &
//!   Randall, MSSP 64–65, 2015) classes them as clearly diagnosable by the envelope
//!   analysis, and the squared envelope spectrum here (an independent method: no averaging,
//!   band chosen by kurtosis) shows the labelled fault with indicators of 13–320.
//!
//! * with the healthy baseline (the residual plot of the dissertation's fig. 34): all twelve
//!   inner-race records and the eight outer-race records of 0.007 and 0.021 in, drive end
//!   and fan end.
//!
//! Not asserted: the ball records (weak, as the data set's README and the benchmark study
//! say), the 0.014 in outer-race records (no BPFO signature in any of the methods here,
//! which the benchmark study also reports for these files), and the fan-end channels
//! without a baseline.
//! * the fused diagnosis (`diagnose`'s default): every record its independent Python peer
//!   names right, with the stored rpm, with it given 3 % low or high, and with only
//!   1000–2000 rpm known (tacholess);
//! * the textbook squared-envelope comparator (`featureplot::methods::textbook`): the
//!   verdicts of its NumPy peer on all 38 records, at full length and with 0.1 s.
//!
//! Without the data folder (a clone of the repository alone) the tests print a note and pass;
//! with `MACHDIAG_CWRU_DIR` set they need it.
//! The full table is in docs/REPRODUCTION.md (`cargo run --release --example cwru_evaluation`).

use machdiag::featureplot::methods::textbook::TextbookEnvelope;
use machdiag::featureplot::pipeline::{BearingDiagnosis, Method, ShaftSpeed};
use machdiag::featureplot::preprocess::decimate;
use machdiag::featureplot::{Baseline, BearingAnalysis, BearingKinematics, FaultKind, Verdict};
use machdiag::input::{cwru_dir, cwru_manifest, cwru_samples, CwruRecord};

/// The subset's records; empty (with a note on stderr) when the folder is absent and
/// `MACHDIAG_CWRU_DIR` is not set: a clone of the repository alone has no data and its tests
/// pass. With `MACHDIAG_CWRU_DIR` set, a missing folder fails the tests.
fn records() -> Vec<CwruRecord> {
    let dir = cwru_dir();
    match cwru_manifest(&dir) {
        Ok(r) => r,
        Err(e) if std::env::var_os("MACHDIAG_CWRU_DIR").is_none() => {
            eprintln!(
                "skipped: the CWRU data folder {} is absent ({e}); set MACHDIAG_CWRU_DIR to run \
                 these tests",
                dir.display()
            );
            Vec::new()
        }
        Err(e) => panic!(
            "MACHDIAG_CWRU_DIR names {}, which is missing or unreadable: {e}",
            dir.display()
        ),
    }
}

/// The manifest's record `name`.
fn by_name<'a>(all: &'a [CwruRecord], name: &str) -> &'a CwruRecord {
    all.iter()
        .find(|r| r.name == name)
        .unwrap_or_else(|| panic!("{name} is not in the manifest"))
}

/// The record decimated to 12 kHz when it is the 48 kHz baseline.
fn samples(record: &CwruRecord) -> (Vec<f64>, f64) {
    let x = cwru_samples(&cwru_dir(), record).unwrap();
    if record.sampling_hz == 48_000.0 {
        (decimate(&x, 4).unwrap(), 12_000.0)
    } else {
        (x, record.sampling_hz)
    }
}

/// The records the independent peer (`python3 benches/peers/diagnose_peer.py --cwru DIR`,
/// NumPy 2.4.6 / SciPy 1.17.1, its envelope methods written from the documentation) names
/// right: 26 of 38. It misses the 0.007 in ball records (two show a clear BPFO comb), the
/// 0.021 in ball records, and the 0.014 in outer-race records (file 197's evidence is the
/// shaft's harmonics: docs/REPRODUCTION.md).
const PEER_RIGHT: [&str; 26] = [
    "cwru_de12k_b014_0hp_185",
    "cwru_de12k_b014_0hp_185_fe",
    "cwru_de12k_b014_1hp_186",
    "cwru_de12k_b014_1hp_186_fe",
    "cwru_de12k_ir007_0hp_105",
    "cwru_de12k_ir007_0hp_105_fe",
    "cwru_de12k_ir007_1hp_106",
    "cwru_de12k_ir007_1hp_106_fe",
    "cwru_de12k_ir014_0hp_169",
    "cwru_de12k_ir014_0hp_169_fe",
    "cwru_de12k_ir014_1hp_170",
    "cwru_de12k_ir014_1hp_170_fe",
    "cwru_de12k_ir021_0hp_209",
    "cwru_de12k_ir021_0hp_209_fe",
    "cwru_de12k_ir021_1hp_210",
    "cwru_de12k_ir021_1hp_210_fe",
    "cwru_de12k_or007at6_0hp_130",
    "cwru_de12k_or007at6_0hp_130_fe",
    "cwru_de12k_or007at6_1hp_131",
    "cwru_de12k_or007at6_1hp_131_fe",
    "cwru_de12k_or021at6_0hp_234",
    "cwru_de12k_or021at6_0hp_234_fe",
    "cwru_de12k_or021at6_1hp_235",
    "cwru_de12k_or021at6_1hp_235_fe",
    "cwru_normal48k_0hp_097",
    "cwru_normal48k_0hp_097_fe",
];

#[test]
fn fused_diagnosis_is_right_where_the_peer_is() {
    let all = records();
    if all.is_empty() {
        return;
    }
    for name in PEER_RIGHT {
        let r = by_name(&all, name);
        let (x, fs) = samples(r);
        let want = r
            .expected_verdict()
            .unwrap_or_else(|| panic!("unknown label {}", r.fault));
        // The stored rpm, and a nameplate speed 3 % low or high (issue 14: the true speed
        // within ± 3 % of the given one; `cargo run --release --example cwru_evaluation --
        // --speed-factor F` prints the whole subset): the same verdict.
        for factor in [1.0, 0.97, 1.03] {
            let got = BearingDiagnosis::new(
                BearingKinematics::skf_6205(),
                ShaftSpeed::nominal(factor * r.rpm / 60.0),
            )
            .run(&x, fs)
            .unwrap();
            assert_eq!(
                got.verdict(),
                want,
                "{name} at {factor} x: {:?}",
                got.decision
            );
        }
        // Tacholess, only 1000-2000 rpm known: the same verdict.
        let tacholess = BearingDiagnosis::new(
            BearingKinematics::skf_6205(),
            ShaftSpeed::Range {
                low_hz: 1000.0 / 60.0,
                high_hz: 2000.0 / 60.0,
            },
        )
        .run(&x, fs)
        .unwrap();
        assert_eq!(
            tacholess.verdict(),
            want,
            "{name}, 1000-2000 rpm: {:?}",
            tacholess.decision
        );
    }
}

#[test]
fn a_speed_three_percent_low_finds_the_shaft_where_it_turns() {
    // File 118 given 0.97 × its stored 1796 rpm: within ± 20 % the raw spectrum holds a
    // comb at 23.9 Hz (0.8 × the shaft's 29.9 Hz) as strong as the shaft's own, and before
    // 2026-12-22 the shaft's lines were looked for there and the speed warning said
    // 1436 rpm. The stored rpm (the data set's, 0.2–0.3 % above the speed its fault lines
    // show) is the reference; achieved: the shaft's comb 0.14 % and the warning's speed
    // 0.04 % below it.
    let all = records();
    if all.is_empty() {
        return;
    }
    let r = by_name(&all, "cwru_de12k_b007_0hp_118");
    let (x, fs) = samples(r);
    let shaft_hz = r.rpm / 60.0;
    let got = BearingDiagnosis::new(
        BearingKinematics::skf_6205(),
        ShaftSpeed::nominal(0.97 * shaft_hz),
    )
    .run(&x, fs)
    .unwrap();
    let comb = got.shaft_lines.as_ref().expect("the shaft's comb");
    assert!(
        (comb.shaft_hz / shaft_hz - 1.0).abs() < 0.005,
        "shaft's comb at {} Hz",
        comb.shaft_hz
    );
    let check = got.speed_check.expect("the given speed is contradicted");
    assert!(
        (check.estimated_hz / shaft_hz - 1.0).abs() < 0.005,
        "speed warning at {} Hz",
        check.estimated_hz
    );
}

/// The textbook squared-envelope comparator's verdicts by its NumPy peer
/// (`python3 benches/peers/diagnose_peer.py --textbook DIR`, NumPy 2.4.6 / SciPy 1.17.1,
/// written from `featureplot::methods::textbook`'s documentation), thresholds from the
/// healthy record of the same channel (at 1796 rpm): full length.
const TEXTBOOK_PEER_FULL: [(&str, Verdict); 38] = [
    ("cwru_de12k_b007_0hp_118", Verdict::OuterRace),
    ("cwru_de12k_b007_0hp_118_fe", Verdict::Ball),
    ("cwru_de12k_b007_1hp_119", Verdict::InnerRace),
    ("cwru_de12k_b007_1hp_119_fe", Verdict::Ball),
    ("cwru_de12k_b014_0hp_185", Verdict::Ball),
    ("cwru_de12k_b014_0hp_185_fe", Verdict::Ball),
    ("cwru_de12k_b014_1hp_186", Verdict::Ball),
    ("cwru_de12k_b014_1hp_186_fe", Verdict::Healthy),
    ("cwru_de12k_b021_0hp_222", Verdict::InnerRace),
    ("cwru_de12k_b021_0hp_222_fe", Verdict::Ball),
    ("cwru_de12k_b021_1hp_223", Verdict::InnerRace),
    ("cwru_de12k_b021_1hp_223_fe", Verdict::Ball),
    ("cwru_de12k_ir007_0hp_105", Verdict::InnerRace),
    ("cwru_de12k_ir007_0hp_105_fe", Verdict::InnerRace),
    ("cwru_de12k_ir007_1hp_106", Verdict::InnerRace),
    ("cwru_de12k_ir007_1hp_106_fe", Verdict::InnerRace),
    ("cwru_de12k_ir014_0hp_169", Verdict::InnerRace),
    ("cwru_de12k_ir014_0hp_169_fe", Verdict::Ball),
    ("cwru_de12k_ir014_1hp_170", Verdict::InnerRace),
    ("cwru_de12k_ir014_1hp_170_fe", Verdict::Ball),
    ("cwru_de12k_ir021_0hp_209", Verdict::InnerRace),
    ("cwru_de12k_ir021_0hp_209_fe", Verdict::Ball),
    ("cwru_de12k_ir021_1hp_210", Verdict::InnerRace),
    ("cwru_de12k_ir021_1hp_210_fe", Verdict::InnerRace),
    ("cwru_de12k_or007at6_0hp_130", Verdict::OuterRace),
    ("cwru_de12k_or007at6_0hp_130_fe", Verdict::OuterRace),
    ("cwru_de12k_or007at6_1hp_131", Verdict::OuterRace),
    ("cwru_de12k_or007at6_1hp_131_fe", Verdict::OuterRace),
    ("cwru_de12k_or014at6_0hp_197", Verdict::InnerRace),
    ("cwru_de12k_or014at6_0hp_197_fe", Verdict::OuterRace),
    ("cwru_de12k_or014at6_1hp_198", Verdict::InnerRace),
    ("cwru_de12k_or014at6_1hp_198_fe", Verdict::Healthy),
    ("cwru_de12k_or021at6_0hp_234", Verdict::OuterRace),
    ("cwru_de12k_or021at6_0hp_234_fe", Verdict::OuterRace),
    ("cwru_de12k_or021at6_1hp_235", Verdict::OuterRace),
    ("cwru_de12k_or021at6_1hp_235_fe", Verdict::OuterRace),
    ("cwru_normal48k_0hp_097", Verdict::Healthy),
    ("cwru_normal48k_0hp_097_fe", Verdict::Healthy),
];

/// The same with the first 0.1 s of each record and thresholds from the healthy record's
/// 0.1 s pieces (`--textbook DIR --seconds 0.1`).
const TEXTBOOK_PEER_SHORT: [(&str, Verdict); 38] = [
    ("cwru_de12k_b007_0hp_118", Verdict::Healthy),
    ("cwru_de12k_b007_0hp_118_fe", Verdict::InnerRace),
    ("cwru_de12k_b007_1hp_119", Verdict::Healthy),
    ("cwru_de12k_b007_1hp_119_fe", Verdict::Healthy),
    ("cwru_de12k_b014_0hp_185", Verdict::Healthy),
    ("cwru_de12k_b014_0hp_185_fe", Verdict::Healthy),
    ("cwru_de12k_b014_1hp_186", Verdict::Ball),
    ("cwru_de12k_b014_1hp_186_fe", Verdict::Healthy),
    ("cwru_de12k_b021_0hp_222", Verdict::Ball),
    ("cwru_de12k_b021_0hp_222_fe", Verdict::Healthy),
    ("cwru_de12k_b021_1hp_223", Verdict::Ball),
    ("cwru_de12k_b021_1hp_223_fe", Verdict::Healthy),
    ("cwru_de12k_ir007_0hp_105", Verdict::InnerRace),
    ("cwru_de12k_ir007_0hp_105_fe", Verdict::InnerRace),
    ("cwru_de12k_ir007_1hp_106", Verdict::InnerRace),
    ("cwru_de12k_ir007_1hp_106_fe", Verdict::InnerRace),
    ("cwru_de12k_ir014_0hp_169", Verdict::Healthy),
    ("cwru_de12k_ir014_0hp_169_fe", Verdict::Healthy),
    ("cwru_de12k_ir014_1hp_170", Verdict::Healthy),
    ("cwru_de12k_ir014_1hp_170_fe", Verdict::Healthy),
    ("cwru_de12k_ir021_0hp_209", Verdict::InnerRace),
    ("cwru_de12k_ir021_0hp_209_fe", Verdict::Healthy),
    ("cwru_de12k_ir021_1hp_210", Verdict::InnerRace),
    ("cwru_de12k_ir021_1hp_210_fe", Verdict::Healthy),
    ("cwru_de12k_or007at6_0hp_130", Verdict::Healthy),
    ("cwru_de12k_or007at6_0hp_130_fe", Verdict::Healthy),
    ("cwru_de12k_or007at6_1hp_131", Verdict::Healthy),
    ("cwru_de12k_or007at6_1hp_131_fe", Verdict::Healthy),
    ("cwru_de12k_or014at6_0hp_197", Verdict::Ball),
    ("cwru_de12k_or014at6_0hp_197_fe", Verdict::Healthy),
    ("cwru_de12k_or014at6_1hp_198", Verdict::Healthy),
    ("cwru_de12k_or014at6_1hp_198_fe", Verdict::Healthy),
    ("cwru_de12k_or021at6_0hp_234", Verdict::Ball),
    ("cwru_de12k_or021at6_0hp_234_fe", Verdict::Healthy),
    ("cwru_de12k_or021at6_1hp_235", Verdict::Healthy),
    ("cwru_de12k_or021at6_1hp_235_fe", Verdict::Healthy),
    ("cwru_normal48k_0hp_097", Verdict::Healthy),
    ("cwru_normal48k_0hp_097_fe", Verdict::Healthy),
];

/// Each fault's power in its lines' windows of the whole-band whitened envelope (MATLAB
/// `faultBandMetrics`' total band power, the spectrum's units squared), from the NumPy peer
/// (`python3 benches/peers/diagnose_peer.py --cwru DIR --band-power --records ...`, NumPy
/// 2.4.6 / SciPy 1.17.1, written from `EnvelopeSpectrum::band_metrics`' documentation):
/// (record, inner race, outer race, ball).
const PEER_BAND_POWER: [(&str, [f64; 3]); 4] = [
    (
        "cwru_de12k_b014_1hp_186",
        [2.643548464e-12, 5.192149062e-12, 2.093729329e-11],
    ),
    (
        "cwru_de12k_ir007_0hp_105",
        [1.026250924e-10, 1.949640188e-11, 2.387483807e-12],
    ),
    (
        "cwru_de12k_or021at6_1hp_235_fe",
        [1.938682671e-11, 1.718251230e-10, 3.820031074e-11],
    ),
    (
        "cwru_normal48k_0hp_097",
        [3.184250600e-12, 1.433146567e-12, 2.311763731e-12],
    ),
];

#[test]
fn band_power_of_the_fault_lines_equals_the_peers() {
    let all = records();
    if all.is_empty() {
        return;
    }
    for (name, want) in PEER_BAND_POWER {
        let r = by_name(&all, name);
        let (x, fs) = samples(r);
        let report = BearingDiagnosis::new(
            BearingKinematics::skf_6205(),
            ShaftSpeed::nominal(r.rpm / 60.0),
        )
        .run(&x, fs)
        .unwrap();
        let whole = report.method(Method::EnvelopeWhitened).unwrap();
        for (kind, want) in FaultKind::ALL.into_iter().zip(want) {
            let f = whole.fault(kind).unwrap();
            let got = f.total_band_power.unwrap();
            // Achieved 5e-10 relative, the peer's ten printed digits.
            assert!(
                (got - want).abs() < 2e-9 * want,
                "{name} {kind:?}: {got:e} against the peer's {want:e}"
            );
            // The lines' own metrics: each window's power at most the total, the peak inside.
            for m in f.band_metrics.iter().flatten() {
                assert!(m.band_power <= got * (1.0 + 1e-12));
                assert!(m.peak_hz >= m.low_hz && m.peak_hz <= m.high_hz);
            }
        }
    }
}

#[test]
fn textbook_comparator_gives_its_numpy_peers_verdicts() {
    let all = records();
    if all.is_empty() {
        return;
    }
    let method = TextbookEnvelope::new(BearingKinematics::skf_6205());
    for (peer, seconds) in [
        (&TEXTBOOK_PEER_FULL, None),
        (&TEXTBOOK_PEER_SHORT, Some(0.1)),
    ] {
        let length = |n: usize, fs: f64| seconds.map_or(n, |s: f64| ((s * fs) as usize).max(256));
        // Per channel: the healthy record's pieces as long as the records diagnosed.
        let thresholds = |fan_end: bool| {
            let healthy = all
                .iter()
                .find(|r| r.fault == "normal" && r.fan_end == fan_end)
                .expect("the healthy record");
            let (x, fs) = samples(healthy);
            let pieces: Vec<&[f64]> = x.chunks_exact(length(x.len(), fs).min(x.len())).collect();
            method.calibrate(&pieces, fs, healthy.rpm / 60.0).unwrap()
        };
        let t = [thresholds(false), thresholds(true)];
        for (name, want) in peer.iter() {
            let r = by_name(&all, name);
            let (mut x, fs) = samples(r);
            x.truncate(length(x.len(), fs));
            let lines = method.indicators(&x, fs, r.rpm / 60.0).unwrap();
            let (got, margins) = t[usize::from(r.fan_end)].verdict(&lines);
            assert_eq!(got, *want, "{name} ({seconds:?} s): margins {margins:?}");
        }
    }
}

fn verdict(record: &CwruRecord) -> Verdict {
    let (x, fs) = samples(record);
    BearingAnalysis::new(BearingKinematics::skf_6205(), record.rpm / 60.0)
        .unwrap()
        .run(&x, fs, None)
        .unwrap()
        .diagnosis
        .verdict
}

#[test]
fn healthy_baseline_shows_no_fault() {
    if records().is_empty() {
        return;
    }
    let normal: Vec<CwruRecord> = records()
        .into_iter()
        .filter(|r| r.fault == "normal")
        .collect();
    assert_eq!(normal.len(), 2);
    for r in &normal {
        assert_eq!(r.sampling_hz, 48_000.0, "the baseline is a 48 kHz record");
        assert_eq!(verdict(r), Verdict::Healthy, "{}", r.name);
    }
}

#[test]
fn drive_end_inner_race_faults_are_detected() {
    if records().is_empty() {
        return;
    }
    let ir: Vec<CwruRecord> = records()
        .into_iter()
        .filter(|r| r.fault == "inner" && !r.fan_end)
        .collect();
    assert_eq!(ir.len(), 6);
    for r in &ir {
        assert_eq!(verdict(r), Verdict::InnerRace, "{}", r.name);
    }
}

#[test]
fn drive_end_outer_race_faults_of_7_and_21_mils_are_detected() {
    if records().is_empty() {
        return;
    }
    let or: Vec<CwruRecord> = records()
        .into_iter()
        .filter(|r| {
            r.fault == "outer"
                && !r.fan_end
                && (r.fault_size_in == 0.007 || r.fault_size_in == 0.021)
        })
        .collect();
    assert_eq!(or.len(), 4);
    for r in &or {
        assert_eq!(verdict(r), Verdict::OuterRace, "{}", r.name);
    }
}

/// The dissertation's full algorithm: the residual plot against the healthy baseline of the
/// same channel (48 kHz, decimated to 12 kHz). The envelope spectrum (independent) names all
/// of these records too.
#[test]
fn residual_against_the_healthy_baseline_detects_both_channels() {
    if records().is_empty() {
        return;
    }
    let all = records();
    let dir = cwru_dir();
    let baseline = |fan_end: bool| {
        let r = all
            .iter()
            .find(|r| r.fault == "normal" && r.fan_end == fan_end)
            .unwrap();
        decimate(&cwru_samples(&dir, r).unwrap(), 4).unwrap()
    };
    let baselines = [baseline(false), baseline(true)];
    let cases: Vec<&CwruRecord> = all
        .iter()
        .filter(|r| r.fault == "inner" || (r.fault == "outer" && r.fault_size_in != 0.014))
        .collect();
    assert_eq!(cases.len(), 20);
    for r in cases {
        let x = cwru_samples(&dir, r).unwrap();
        let v = BearingAnalysis::new(BearingKinematics::skf_6205(), r.rpm / 60.0)
            .unwrap()
            .run(
                &x,
                12_000.0,
                Some(Baseline {
                    samples: &baselines[r.fan_end as usize],
                    fs: 12_000.0,
                }),
            )
            .unwrap()
            .diagnosis
            .verdict;
        let want = if r.fault == "inner" {
            Verdict::InnerRace
        } else {
            Verdict::OuterRace
        };
        assert_eq!(v, want, "{}", r.name);
    }
}
