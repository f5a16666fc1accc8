//! How often does pure noise reach a given envelope score? The fused pipeline's envelope
//! scores are meant to be −log₂ of the chance that noise scores as high (docs/CLI.md): on
//! Gaussian white noise, P(score > s) ≈ 2^(−s). This program diagnoses independent
//! records of Gaussian white noise (the SKF 6205 at 29.95 Hz) at three operating points —
//! 2 s at 12 kHz, 0.1 s at 12 kHz and 0.1 s at 48 kHz — and prints, per method and fault,
//! the fraction of records above 4, 8 and 12 bits beside 2^(−s), and the largest score.
//!
//! A second table takes the 0.1 s, 48 kHz case apart on the whitened 12–24 kHz band: one
//! line's bits at 150 and 300 Hz, and the inner-race comb scored against its local floor
//! and against the true floor (the ensemble median of the same records, bin by bin) — is
//! the tail in the lines, or in the floor they share?
//!
//! Writes `envelope_null_tail.svg` (the fraction above 8 bits beside 2^(−8), per operating
//! point, method and fault) and `.json`.
//!
//! `cargo run --release --example envelope_null_tail [-- --out DIR --quick]` (2,000 records
//! per operating point; `--quick`: 100).

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::methods::envelope::{score_fault, squared_envelope, CombSearch};
use machdiag::featureplot::pipeline::{BearingDiagnosis, Method, ShaftSpeed};
use machdiag::featureplot::preprocess::whiten;
use machdiag::featureplot::{BearingKinematics, FaultKind};
use machdiag::plot::{BarPlot, Panel};
use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use serde_json::json;

const FAULTS: [FaultKind; 3] = FaultKind::ALL;
const LEVELS: [f64; 3] = [4.0, 8.0, 12.0];

/// The six envelope scores (whole band, then band search; inner, outer, ball) of one noise
/// record.
fn scores(fs: f64, seconds: f64, seed: u64) -> [f64; 6] {
    let x = noise(fs, seconds, seed);
    let mut d = BearingDiagnosis::new(BearingKinematics::skf_6205(), ShaftSpeed::nominal(29.95));
    d.feature_plot = false;
    let r = d.run(&x, fs).expect("noise is a valid record");
    let mut out = [0.0; 6];
    for (m, method) in [Method::EnvelopeWhitened, Method::EnvelopeBands]
        .iter()
        .enumerate()
    {
        let ev = r.method(*method).expect("method ran");
        for (k, kind) in FAULTS.iter().enumerate() {
            out[3 * m + k] = ev.fault(*kind).map_or(0.0, |f| f.score);
        }
    }
    out
}

fn noise(fs: f64, seconds: f64, seed: u64) -> Vec<f64> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..(fs * seconds) as usize)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect()
}

/// The fractions of `v` above 4, 8 and 12 bits, and its largest value.
struct Tail {
    above: [f64; 3],
    max: f64,
}

impl Tail {
    fn of(v: &[f64]) -> Self {
        Self {
            above: LEVELS.map(|t| v.iter().filter(|&&s| s > t).count() as f64 / v.len() as f64),
            max: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// Table cells: each fraction beside 2^(−s), then the largest value.
    fn cells(&self) -> Vec<String> {
        let mut cells: Vec<String> = self
            .above
            .iter()
            .zip(LEVELS)
            .map(|(a, t)| format!("{a:.4} ({:.4})", 2f64.powf(-t)))
            .collect();
        cells.push(format!("{:.1}", self.max));
        cells
    }

    fn json(&self) -> serde_json::Value {
        json!({"above": LEVELS.iter().zip(&self.above)
            .map(|(t, a)| json!({"bits": t, "fraction": a, "nominal": 2f64.powf(-t)}))
            .collect::<Vec<_>>(), "max": self.max})
    }
}

/// The 0.1 s, 48 kHz case taken apart (module docs): the tails of single lines and of the
/// comb against its local and its true floor.
fn anatomy(runs: u64) -> Vec<(&'static str, Tail)> {
    let (fs, band) = (48_000.0, (12_000.0, 24_000.0));
    let spectra: Vec<_> = (0..runs)
        .into_par_iter()
        .map(|seed| {
            squared_envelope(&whiten(&noise(fs, 0.1, seed)), fs, band, 700.0).expect("a valid band")
        })
        .collect();
    let line = |f: f64| -> Vec<f64> {
        spectra
            .iter()
            .map(|s| s.measure(f, s.resolution_hz, &[]).map_or(0.0, |m| m.bits))
            .collect()
    };
    let truth: Vec<f64> = (0..spectra[0].values.len())
        .map(|k| {
            let mut v: Vec<f64> = spectra.iter().map(|s| s.values[k]).collect();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        })
        .collect();
    let search = CombSearch {
        kind: FaultKind::InnerRace,
        fundamental_hz: (155.0, 168.0),
        shaft_ratio: 1.0 / 5.415,
        cage_ratio: 0.398 / 5.415,
    };
    let local: Vec<f64> = spectra
        .iter()
        .map(|s| score_fault(s, &search, &[]).score)
        .collect();
    let known: Vec<f64> = spectra
        .iter()
        .map(|s| {
            let mut t = s.clone();
            t.floor.clone_from(&truth);
            score_fault(&t, &search, &[]).score
        })
        .collect();
    [
        ("one line at 150 Hz", line(150.0)),
        ("one line at 300 Hz", line(300.0)),
        ("inner-race comb, local floor", local),
        ("inner-race comb, true floor", known),
    ]
    .into_iter()
    .map(|(name, v)| (name, Tail::of(&v)))
    .collect()
}

fn main() {
    let opts = ExampleOptions::from_args();
    let runs: u64 = if opts.quick { 100 } else { 2_000 };
    let mut rows = Vec::new();
    let mut json_rows = Vec::new();
    let mut above_8 = Vec::new();
    let mut labels = Vec::new();
    for (fs, seconds) in [(12_000.0, 2.0), (12_000.0, 0.1), (48_000.0, 0.1)] {
        let all: Vec<[f64; 6]> = (0..runs)
            .into_par_iter()
            .map(|seed| scores(fs, seconds, seed))
            .collect();
        for (i, (method, fault)) in ["envelope_whitened", "envelope_bands"]
            .iter()
            .flat_map(|m| FAULTS.iter().map(move |f| (*m, f.name())))
            .enumerate()
        {
            let v: Vec<f64> = all.iter().map(|s| s[i]).collect();
            let tail = Tail::of(&v);
            let mut row = vec![
                format!("{} kHz, {seconds} s", fs / 1e3),
                format!("{method} {fault}"),
            ];
            row.extend(tail.cells());
            rows.push(row);
            above_8.push(tail.above[1]);
            labels.push(format!(
                "{}k {seconds}s {} {}",
                fs / 1e3,
                if i < 3 { "whole" } else { "bands" },
                ["IR", "OR", "ball"][i % 3]
            ));
            json_rows.push(json!({"fs_hz": fs, "seconds": seconds, "method": method,
                "fault": fault, "records": runs, "tail": tail.json()}));
        }
    }
    println!("{runs} records of Gaussian white noise per operating point; in brackets 2^(-s)\n");
    print_table(
        &[
            "record",
            "method / fault",
            "P(score > 4)",
            "P(score > 8)",
            "P(score > 12)",
            "max",
        ],
        &rows,
    );
    let parts = anatomy(2 * runs);
    println!(
        "\n0.1 s at 48 kHz, whitened 12–24 kHz band, {} records:\n",
        2 * runs
    );
    print_table(
        &[
            "statistic",
            "P(> 4 bits)",
            "P(> 8 bits)",
            "P(> 12 bits)",
            "max",
        ],
        &parts
            .iter()
            .map(|(name, tail)| {
                let mut row = vec![name.to_string()];
                row.extend(tail.cells());
                row
            })
            .collect::<Vec<_>>(),
    );
    let svg = opts.write_figure(
        "envelope_null_tail.svg",
        &[Panel::Bars(BarPlot {
            title: format!("Gaussian noise, {runs} records per point: P(score > 8 bits)"),
            y_label: "fraction of records".into(),
            categories: labels,
            groups: vec![
                ("2^-8".into(), vec![2f64.powi(-8); above_8.len()]),
                ("measured".into(), above_8),
            ],
        })],
        1,
        (1800, 500),
    );
    let path = opts.write_json(
        "envelope_null_tail.json",
        &json!({"records_per_point": runs, "rows": json_rows,
            "anatomy": parts.iter().map(|(name, tail)| json!({"statistic": name, "tail": tail.json()}))
                .collect::<Vec<_>>()}),
    );
    println!("wrote {} and {}", svg.display(), path.display());
}
