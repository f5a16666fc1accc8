//! Calibrates the detection threshold of the feature-plot diagnosis on healthy signals only.
//!
//! Synthetic healthy records (white noise, shaft harmonics 1–5× with random amplitudes, a
//! discrete non-bearing line at a random frequency, and in half of them aperiodic
//! background shocks at 2–300 per second) at random shaft speeds 10–60 Hz,
//! sampling rates 12–96 kHz, lengths 0.1–5 s, on the three catalog bearings, are diagnosed
//! with the default settings; the robust indicators of all regions are pooled and their
//! upper percentiles reported, for the feature plot and for the two spectral reference
//! methods (each method's indicator has its own null distribution, so each gets its own
//! threshold). No faulty record, synthetic or real, enters the calibration.
//!
//! The rules, checked (the program exits with status 1 when one fails):
//! - each reference method's threshold is its largest healthy indicator rounded up to the
//!   next integer (over the full 600 records; with `--quick`, 60 records, only that no
//!   healthy indicator reaches it);
//! - each threshold of the fused pipeline's envelope methods is at least 1.25 × the largest
//!   healthy score, synthetic or real;
//! - the fused pipeline's feature plot (of the prewhitened signal, as the reference feature
//!   plot) stays below its threshold on every healthy record, synthetic or real;
//! - the healthy-recording calibration (`diagnose --calibrate-on`,
//!   `featureplot::pipeline::calibration`, α = 0.01) flags at most α of new healthy
//!   records (binomial mean + 3σ + 1): on half as many synthetic machines, thresholds from
//!   a healthy recording ten record lengths long, then a second healthy record of the same
//!   machine diagnosed.
//!
//! `cargo run --release --example threshold_calibration [-- --out DIR --quick --machines N]`
//! (`--machines`: the calibration check on N synthetic machines instead of 300)

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::analysis::{ENVELOPE_THRESHOLD, WELCH_THRESHOLD};
use machdiag::featureplot::pipeline::{BearingDiagnosis, Method, ShaftSpeed, CALIBRATED};
use machdiag::featureplot::preprocess::decimate;
use machdiag::featureplot::{
    Baseline, BearingAnalysis, BearingKinematics, SpectralMethod, SyntheticBearing,
    DEFAULT_THRESHOLD, RESIDUAL_THRESHOLD,
};
use machdiag::featureplot::{FaultKind, Verdict};
use machdiag::plot::{BarPlot, Panel};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde_json::json;

/// One record's indicators per reference method (feature plot, envelope, Welch, residual).
type Indicators = [Vec<f64>; 4];

/// The fused pipeline's scores of one record: whole-band envelope, band-search envelope and
/// feature plot × three faults.
type PipelineScores = [f64; 9];

/// The fused pipeline's scores of one healthy record: method-major, then inner race, outer
/// race, ball (envelope of the whole whitened band, best band of the tree, feature plot; a
/// feature plot a short record cannot resolve scores 0).
fn pipeline_scores(
    signal: &[f64],
    fs: f64,
    bearing: BearingKinematics,
    shaft: f64,
) -> Vec<PipelineScores> {
    let d = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(shaft));
    match d.run(signal, fs) {
        Ok(r) => {
            let mut out = [0.0; 9];
            for (m, method) in [
                Method::EnvelopeWhitened,
                Method::EnvelopeBands,
                Method::FeaturePlot,
            ]
            .iter()
            .enumerate()
            {
                let Some(ev) = r.method(*method) else {
                    continue;
                };
                for (k, kind) in FaultKind::ALL.iter().enumerate() {
                    out[3 * m + k] = ev.fault(*kind).map_or(0.0, |f| f.score);
                }
            }
            vec![out]
        }
        Err(_) => Vec::new(),
    }
}

/// The real healthy baseline (CWRU normal, both channels) when `MACHDIAG_CWRU_DIR` or
/// `../shared/data/cwru` holds it: whole, decimated to 12 kHz, and cut into pieces of 1,
/// 0.5, 0.2 and 0.1 s (at most 20 of each length).
fn real_healthy() -> Vec<PipelineScores> {
    let dir = machdiag::input::cwru_dir();
    let mut out = Vec::new();
    for name in ["cwru_normal48k_0hp_097", "cwru_normal48k_0hp_097_fe"] {
        let path = dir.join(format!("{name}.f32"));
        let Ok(rec) = machdiag::input::read(
            &path,
            machdiag::input::Format::F32,
            &machdiag::input::Selection::default(),
        ) else {
            continue;
        };
        let x = rec.samples;
        let shaft = 1796.0 / 60.0;
        let bearing = BearingKinematics::skf_6205();
        let low = decimate(&x, 4).expect("long record");
        for (sig, fs) in [(x.as_slice(), 48_000.0), (low.as_slice(), 12_000.0)] {
            out.extend(pipeline_scores(sig, fs, bearing, shaft));
            for len_s in [1.0, 0.5, 0.2, 0.1] {
                let n = (len_s * fs) as usize;
                for piece in sig.chunks_exact(n).take(20) {
                    out.extend(pipeline_scores(piece, fs, bearing, shaft));
                }
            }
        }
    }
    out
}

/// The synthetic healthy machine of `seed`: its signal's settings (bearing, rate and shaft
/// speed among them).
fn machine(seed: u64) -> SyntheticBearing {
    let mut rng = StdRng::seed_from_u64(seed);
    let bearings = [
        BearingKinematics::mb_er16k(),
        BearingKinematics::skf_6205(),
        BearingKinematics::skf_6203(),
    ];
    let rates = [12_000.0, 25_600.0, 48_000.0, 76_800.0, 96_000.0];
    let bearing = bearings[rng.random_range(0..3)];
    let fs = rates[rng.random_range(0..rates.len())];
    let shaft = rng.random_range(10.0..60.0);
    let duration = rng.random_range(0.1..5.0);
    let mut s = SyntheticBearing::new(bearing, shaft, fs, duration).with_seed(seed ^ 0x9e37_79b9);
    s.shaft_harmonics = (0..5).map(|_| rng.random_range(0.0..0.5)).collect();
    s.lines = vec![(
        rng.random_range(20.0..(0.4 * fs).min(2_000.0)),
        rng.random_range(0.0..0.3),
    )];
    s.noise_std = rng.random_range(0.05..0.5);
    // Half the records carry aperiodic background shocks (looseness, process impacts).
    if rng.random::<bool>() {
        s.random_impacts = Some((rng.random_range(2.0..300.0), rng.random_range(0.1..2.0)));
    }
    s
}

/// Pieces of the healthy recording the calibration check cuts per machine.
const CALIBRATION_PIECES: f64 = 10.0;
/// The false alarm per record the calibration check asks for.
const CALIBRATION_ALPHA: f64 = 0.01;

/// The healthy-recording calibration (`diagnose --calibrate-on`) on the machine of `seed`:
/// thresholds from ten record lengths of one healthy recording, then a second healthy
/// record of the machine (other noise, phases and shocks) diagnosed with them. `Some` of
/// what flagged it (`None` when healthy), `None` when the pipeline cannot run on it (a
/// record too short).
fn calibration_flags(seed: u64) -> Option<Option<String>> {
    let s = machine(seed);
    let (bearing, fs, shaft) = (s.kinematics, s.fs, s.shaft_hz);
    let mut long = s.clone().with_seed(seed ^ 0x2545_f491);
    long.duration_s = CALIBRATION_PIECES * s.duration_s;
    let healthy = long.generate().ok()?;
    let record = s.clone().with_seed(seed ^ 0x7f4a_7c15).generate().ok()?;
    let mut pipeline = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(shaft));
    let cal = pipeline
        .calibrate_on_healthy(&healthy, fs, record.len(), CALIBRATION_ALPHA)
        .ok()?;
    pipeline.thresholds = cal.thresholds;
    let decision = pipeline.run(&record, fs).ok()?.decision;
    Some((decision.verdict != Verdict::Healthy).then(|| {
        let by = decision
            .faults
            .iter()
            .filter(|f| f.reported)
            .map(|f| format!("{} by {} ({:.2})", f.kind.name(), f.method.name(), f.margin))
            .collect::<Vec<_>>()
            .join(", ");
        format!(
            "machine {seed}: {:.0} Hz, {:.2} s, shaft {shaft:.1} Hz: {by}",
            fs, s.duration_s
        )
    }))
}

/// The indicators of one healthy record: `[feature plot, envelope, Welch, residual feature
/// plot against a second healthy record of the same machine]`, each with one
/// value per region (empty when a short record cannot resolve every region); and the fused
/// pipeline's scores of the same record.
fn record(seed: u64) -> (Indicators, Vec<PipelineScores>) {
    let s = machine(seed);
    let (bearing, fs, shaft) = (s.kinematics, s.fs, s.shaft_hz);
    let signal = s.generate().expect("valid synthetic settings");
    // The same machine recorded again (other noise, phases and shocks): a healthy baseline.
    let baseline = s
        .clone()
        .with_seed(seed ^ 0x5851_f42d)
        .generate()
        .expect("valid synthetic settings");
    let analysis = BearingAnalysis::new(bearing, shaft).expect("valid speed");
    let values = |d: &machdiag::featureplot::Diagnosis| {
        d.indicators.iter().map(|i| i.value).collect::<Vec<_>>()
    };
    // Short records at low rates cannot resolve every region; those are skipped.
    let fp = analysis
        .run(&signal, fs, None)
        .map(|r| values(&r.diagnosis))
        .unwrap_or_default();
    let env = analysis
        .run_spectral(&signal, fs, SpectralMethod::Envelope { band_hz: None })
        .map(|r| values(&r.0))
        .unwrap_or_default();
    let psd = analysis
        .run_spectral(&signal, fs, SpectralMethod::Welch)
        .map(|r| values(&r.0))
        .unwrap_or_default();
    let residual = analysis
        .run(
            &signal,
            fs,
            Some(Baseline {
                samples: &baseline,
                fs,
            }),
        )
        .map(|r| values(&r.diagnosis))
        .unwrap_or_default();
    let pipeline = pipeline_scores(&signal, fs, bearing, shaft);
    ([fp, env, psd, residual], pipeline)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let k = ((p / 100.0) * (sorted.len() - 1) as f64).round() as usize;
    sorted[k]
}

fn main() {
    let opts = ExampleOptions::from_args();
    let records = if opts.quick { 60 } else { 600 };
    let (all, synthetic): (Vec<Indicators>, Vec<Vec<PipelineScores>>) =
        (0..records as u64).into_par_iter().map(record).unzip();
    let synthetic: Vec<PipelineScores> = synthetic.into_iter().flatten().collect();
    let methods = [
        ("feature_plot", DEFAULT_THRESHOLD),
        ("envelope", ENVELOPE_THRESHOLD),
        ("welch_psd", WELCH_THRESHOLD),
        ("feature_plot_residual", RESIDUAL_THRESHOLD),
    ];
    let mut rows = Vec::new();
    let mut summary = serde_json::Map::new();
    let mut feature_plot_values = Vec::new();
    let mut failures = 0;
    for (m, (name, threshold)) in methods.iter().enumerate() {
        let mut values: Vec<f64> = all.iter().flat_map(|r| r[m].iter().copied()).collect();
        values.sort_by(f64::total_cmp);
        let p = |q: f64| percentile(&values, q);
        let alarms = values.iter().filter(|v| **v >= *threshold).count();
        let max = p(100.0);
        let rule_holds = if opts.quick {
            max < *threshold
        } else {
            max.floor() + 1.0 == *threshold
        };
        failures += usize::from(!rule_holds);
        rows.push(vec![
            name.to_string(),
            values.len().to_string(),
            format!("{:.2}", p(50.0)),
            format!("{:.2}", p(99.0)),
            format!("{:.2}", p(99.5)),
            format!("{:.2}", p(100.0)),
            format!("{threshold}"),
            format!("{:.2} %", 100.0 * alarms as f64 / values.len() as f64),
            if rule_holds { "ok" } else { "RULE FAILS" }.to_string(),
        ]);
        summary.insert(
            name.to_string(),
            json!({"indicators": values.len(), "p50": p(50.0), "p99": p(99.0), "p99_5": p(99.5), "max": p(100.0),
                "threshold": threshold, "false_alarm_fraction": alarms as f64 / values.len() as f64}),
        );
        if m == 0 {
            feature_plot_values = values;
        }
    }
    print_table(
        &[
            "method",
            "indicators",
            "p50",
            "p99",
            "p99.5",
            "max",
            "threshold",
            "false alarms",
            if opts.quick {
                "(max < threshold)"
            } else {
                "(threshold = ⌊max⌋ + 1)"
            },
        ],
        &rows,
    );
    // Histogram of the feature-plot indicators.
    let edges: Vec<f64> = (0..=16).map(|k| -2.0 + 0.375 * k as f64).collect();
    let counts: Vec<f64> = edges
        .windows(2)
        .map(|w| {
            feature_plot_values
                .iter()
                .filter(|v| **v >= w[0] && **v < w[1])
                .count() as f64
        })
        .collect();
    let svg = opts.write_figure("threshold_calibration.svg", &[Panel::Bars(BarPlot {
            title: format!("Feature-plot indicators of {records} healthy records (threshold {DEFAULT_THRESHOLD})"),
            y_label: "count".into(),
            categories: edges.windows(2).map(|w| format!("{:.1}", w[0])).collect(),
            groups: vec![("healthy".into(), counts)],
        })], 1, (900, 420));
    // The fused pipeline's envelope methods: per method and fault, the largest healthy score.
    let real = real_healthy();
    let names = [
        "envelope_whitened inner_race",
        "envelope_whitened outer_race",
        "envelope_whitened ball",
        "envelope_bands inner_race",
        "envelope_bands outer_race",
        "envelope_bands ball",
        "feature_plot inner_race",
        "feature_plot outer_race",
        "feature_plot ball",
    ];
    let current = [
        CALIBRATED.envelope_whitened,
        CALIBRATED.envelope_bands,
        [CALIBRATED.feature_plot; 3],
    ]
    .concat();
    let mut prow = Vec::new();
    let mut pipeline = serde_json::Map::new();
    for (i, name) in names.iter().enumerate() {
        let max_syn = synthetic.iter().map(|r| r[i]).fold(0.0, f64::max);
        let max_real = real.iter().map(|r| r[i]).fold(0.0, f64::max);
        let largest = max_syn.max(max_real);
        let ratio = current[i] / largest.max(f64::MIN_POSITIVE);
        // Bits (envelope methods): 1.25 × the largest healthy score; the feature plot's
        // robust indicator: its reference rule, above the largest healthy value.
        let bits = !name.starts_with("feature_plot");
        let ok = if bits {
            ratio >= 1.25
        } else {
            largest < current[i]
        };
        failures += usize::from(!ok);
        prow.push(vec![
            name.to_string(),
            synthetic.len().to_string(),
            format!("{max_syn:.2}"),
            real.len().to_string(),
            format!("{max_real:.2}"),
            format!("{}", current[i]),
            format!("{ratio:.2}"),
            format!(
                "{} {}",
                if ok { "ok" } else { "TOO LOW" },
                if bits { "(≥ 1.25)" } else { "(> 1)" }
            ),
        ]);
        pipeline.insert(
            name.to_string(),
            json!({"synthetic_records": synthetic.len(), "synthetic_max": max_syn,
                "real_records": real.len(), "real_max": max_real,
                "threshold": current[i], "threshold_over_max": ratio}),
        );
    }
    println!();
    print_table(
        &[
            "pipeline method / fault",
            "synthetic",
            "max",
            "real healthy",
            "max",
            "threshold",
            "threshold / max",
            "rule",
        ],
        &prow,
    );
    // The healthy-recording calibration: about α of new healthy records flagged.
    let machines = opts.machines.unwrap_or(records / 2);
    let flags: Vec<Option<String>> = (0..machines as u64)
        .into_par_iter()
        .filter_map(calibration_flags)
        .collect();
    let flagged_by: Vec<&String> = flags.iter().flatten().collect();
    let flagged = flagged_by.len();
    let expected = CALIBRATION_ALPHA * flags.len() as f64;
    // The binomial count's mean + 3σ, and one more for small counts.
    let allowed = (expected + 3.0 * expected.sqrt()).floor() as usize + 1;
    let calibration_ok = flagged <= allowed;
    failures += usize::from(!calibration_ok);
    println!(
        "\ncalibrated on a healthy recording ({CALIBRATION_PIECES} record lengths, α = {CALIBRATION_ALPHA}): {flagged} of {} new healthy records flagged (expected at most {expected:.1}; rule ≤ {allowed}) {}",
        flags.len(),
        if calibration_ok { "ok" } else { "RULE FAILS" }
    );
    for f in &flagged_by {
        println!("  flagged: {f}");
    }
    let json = opts.write_json(
        "threshold_calibration.json",
        &json!({"records": records, "methods": summary, "pipeline": pipeline,
            "healthy_calibration": {"machines": flags.len(), "flagged": flagged, "alpha": CALIBRATION_ALPHA,
                "pieces": CALIBRATION_PIECES, "allowed": allowed, "flagged_records": flagged_by}}),
    );
    println!("wrote {} and {}", svg.display(), json.display());
    if failures > 0 {
        eprintln!(
            "{failures} calibration rule(s) fail: recalibrate on healthy records (see the tables)"
        );
        std::process::exit(1);
    }
}
