//! Does the diagnosis depend on the sampling rate? Every 12 kHz record of the CWRU subset
//! (`../shared/data/cwru/` or `$MACHDIAG_CWRU_DIR`) is diagnosed as recorded and again
//! resampled to 48 kHz, the rate of the data set's other drive-end recordings.
//!
//! The 48 kHz version is the record's spectrum zero-padded to 24 kHz (the same signal,
//! nothing changed below 6 kHz) plus Gaussian noise between 6 and 24 kHz. The noise's level
//! is taken from the subset's own 48 kHz recording, the healthy baseline of the same channel:
//! its mean spectral power per bin between 6.5 and 23 kHz relative to that between 0.5 and
//! 5.5 kHz (about 2 % on the drive end), applied to each record's own 0.5–5.5 kHz power.
//! No fault record enters that level. The healthy baselines themselves are diagnosed at
//! their native 48 kHz and decimated to 12 kHz.
//!
//! A rule that is physics, not a fit to one sampling rate, gives the same verdicts at both
//! rates; the program prints both per record and counts the agreements.
//!
//! Writes `cwru_48k_emulation.svg` (each record's verdict margin at both rates, clipped at
//! 5) and `.json`.
//!
//! `cargo run --release --example cwru_48k_emulation [-- --out DIR --quick --seconds S]`
//! (`--quick`: the first second of each drive-end record).

use machdiag::example_support::{cwru_record_samples, cwru_subset, print_table, ExampleOptions};
use machdiag::featureplot::pipeline::{BearingDiagnosis, DiagnosisReport, ShaftSpeed};
use machdiag::featureplot::preprocess::decimate;
use machdiag::featureplot::BearingKinematics;
use machdiag::input::CwruRecord;
use machdiag::plot::{MarginPlot, Panel};
use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rustfft::num_complex::Complex64;
use serde_json::json;

/// Mean |X(f)|² over the bins of `spectrum` (length m, rate fs) with f in [lo, hi) Hz.
fn mean_power(spectrum: &[Complex64], fs: f64, (lo, hi): (f64, f64)) -> f64 {
    let m = spectrum.len();
    let df = fs / m as f64;
    let (a, b) = (
        (lo / df).ceil() as usize,
        ((hi / df).ceil() as usize).min(m / 2),
    );
    spectrum[a..b].iter().map(|c| c.norm_sqr()).sum::<f64>() / (b - a) as f64
}

fn fft(x: &[f64]) -> Vec<Complex64> {
    let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    rustfft::FftPlanner::new()
        .plan_fft_forward(buf.len())
        .process(&mut buf);
    buf
}

/// Power per bin 6.5–23 kHz relative to 0.5–5.5 kHz of a 48 kHz recording.
fn high_band_ratio(x: &[f64]) -> f64 {
    let s = fft(x);
    mean_power(&s, 48_000.0, (6_500.0, 23_000.0)) / mean_power(&s, 48_000.0, (500.0, 5_500.0))
}

/// `x` (12 kHz) at 48 kHz: its spectrum zero-padded, Gaussian noise of `ratio` × its own
/// 0.5–5.5 kHz power per bin in every bin from 6 to 24 kHz.
fn emulate_48k(x: &[f64], ratio: f64, seed: u64) -> Vec<f64> {
    let n = x.len();
    let m = 4 * n;
    let s = fft(x);
    let mut wide = vec![Complex64::new(0.0, 0.0); m];
    for k in 0..n / 2 {
        // Each bin scaled by 4 so that the inverse transform of length m, divided by m,
        // returns the same samples.
        wide[k] = s[k] * 4.0;
        if k > 0 {
            wide[m - k] = s[n - k] * 4.0;
        }
    }
    let level = (ratio * mean_power(&wide, 48_000.0, (500.0, 5_500.0)) / 2.0).sqrt();
    let mut rng = StdRng::seed_from_u64(seed);
    let df = 48_000.0 / m as f64;
    for k in ((6_000.0 / df).ceil() as usize)..m / 2 {
        let re: f64 = StandardNormal.sample(&mut rng);
        let im: f64 = StandardNormal.sample(&mut rng);
        let c = Complex64::new(re, im) * level;
        wide[k] = c;
        wide[m - k] = c.conj();
    }
    rustfft::FftPlanner::new()
        .plan_fft_inverse(m)
        .process(&mut wide);
    wide.iter().map(|c| c.re / m as f64).collect()
}

fn diagnose(record: &CwruRecord, x: &[f64], fs: f64) -> Result<DiagnosisReport, String> {
    BearingDiagnosis::new(
        BearingKinematics::skf_6205(),
        ShaftSpeed::nominal(record.rpm / 60.0),
    )
    .run(x, fs)
    .map_err(|e| e.to_string())
}

fn cell(r: &DiagnosisReport) -> String {
    format!("{} ({:.2})", r.decision.verdict.name(), r.decision.margin)
}

fn main() {
    let opts = ExampleOptions::from_args();
    let (dir, manifest) = cwru_subset(opts.quick);
    let load = |r: &CwruRecord| {
        let mut x = cwru_record_samples(&dir, r);
        let keep = if opts.quick { Some(1.0) } else { opts.seconds };
        if let Some(s) = keep {
            x.truncate(((s * r.sampling_hz) as usize).max(256));
        }
        x
    };
    // Every record read once.
    let records: Vec<(&CwruRecord, Vec<f64>)> = manifest.iter().map(|r| (r, load(r))).collect();
    // The high band's level, per channel, from the healthy 48 kHz baseline.
    let ratio = |fan_end: bool| {
        records
            .iter()
            .find(|(r, _)| r.fault == "normal" && r.fan_end == fan_end && r.sampling_hz == 48_000.0)
            .map(|(_, x)| high_band_ratio(x))
    };
    let (Some(de), Some(fe)) = (ratio(false), ratio(true)) else {
        eprintln!("error: the subset's 48 kHz healthy baselines are missing");
        std::process::exit(2);
    };
    println!("high-band power relative to 0.5–5.5 kHz (healthy 48 kHz baselines): drive end {de:.4}, fan end {fe:.4}");
    let mut rows = Vec::new();
    let mut json_rows = Vec::new();
    let mut margins = (Vec::new(), Vec::new());
    let mut same = 0;
    for (i, (r, x)) in records
        .iter()
        .filter(|(r, _)| !(opts.quick && r.fan_end))
        .enumerate()
    {
        let x = x.as_slice();
        let (low, high) = if r.sampling_hz == 48_000.0 {
            let low = decimate(x, 4).expect("long record");
            (diagnose(r, &low, 12_000.0), diagnose(r, x, 48_000.0))
        } else {
            let ratio = if r.fan_end { fe } else { de };
            let wide = emulate_48k(x, ratio, i as u64 + 1);
            (diagnose(r, x, 12_000.0), diagnose(r, &wide, 48_000.0))
        };
        let (low, high) = match (low, high) {
            (Ok(a), Ok(b)) => (a, b),
            (a, b) => {
                eprintln!("{}: {:?} / {:?}", r.name, a.err(), b.err());
                continue;
            }
        };
        margins.0.push(low.decision.margin.min(5.0));
        margins.1.push(high.decision.margin.min(5.0));
        let agree = low.decision.verdict == high.decision.verdict;
        same += usize::from(agree);
        rows.push(vec![
            r.name.clone(),
            r.fault.clone(),
            cell(&low),
            cell(&high),
            if agree { "" } else { "differs" }.to_string(),
        ]);
        json_rows.push(json!({"name": r.name, "fault": r.fault,
            "verdict_12k": low.decision.verdict.name(), "margin_12k": low.decision.margin,
            "verdict_48k": high.decision.verdict.name(), "margin_48k": high.decision.margin}));
    }
    print_table(
        &["record", "label", "12 kHz (margin)", "48 kHz (margin)", ""],
        &rows,
    );
    println!("\nthe same verdict at both rates: {same}/{}", rows.len());
    let svg = opts.write_figure(
        "cwru_48k_emulation.svg",
        &[Panel::Margins(MarginPlot {
            title: format!(
                "verdict margin at 12 kHz and resampled to 48 kHz (clipped at 5); the same verdict {same}/{}",
                rows.len()
            ),
            y_label: "margin".into(),
            categories: rows
                .iter()
                .map(|r| {
                    r[0].trim_start_matches("cwru_")
                        .trim_start_matches("de12k_")
                        .to_string()
                })
                .collect(),
            groups: vec![("12 kHz".into(), margins.0), ("48 kHz".into(), margins.1)],
            threshold: Some(("detection".into(), 1.0)),
        })],
        1,
        (1800, 500),
    );
    let path = opts.write_json(
        "cwru_48k_emulation.json",
        &json!({"high_band_ratio": {"drive_end": de, "fan_end": fe},
            "agree": same, "records": json_rows}),
    );
    println!("wrote {} and {}", svg.display(), path.display());
}
