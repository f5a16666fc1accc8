//! How the fused diagnosis fares on records longer than the shaft speed stays constant.
//! Synthetic faults (`featureplot::SyntheticBearing`, the SKF 6205 at 29.95 Hz, 12 kHz, each
//! fault at a weak impact amplitude) whose speed wanders slowly, f_r (1 + w sin(2π t/20 s)),
//! as under a varying load, diagnosed at record lengths of 2 to 60 s with the nominal speed;
//! and the same healthy machine (shaft harmonics, noise) at every length and wander.
//!
//! A fault line's power over the noise floor grows with the record's length while the line
//! stays within one resolution f_s/N = 1/T; a wander w spreads it over ±w·f either side, and
//! once that exceeds the line's search window (± 0.2 %) or a few resolutions, a longer record
//! adds bins to the smear rather than power to the peak. The program prints the verdict's
//! margin for each fault, wander and length.
//!
//! Writes `long_records.svg` (margin against record length, one panel per fault) and
//! `.json`.
//!
//! `cargo run --release --example long_records [-- --out DIR --quick]` (default: lengths 2,
//! 5, 10, 20, 40, 60 s, wanders 0, 0.1 %, 0.3 %, 1 %, two seeds; `--quick`: 2 and 5 s, no
//! wander and 1 %, one seed).

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
use machdiag::featureplot::{BearingKinematics, FaultKind, SyntheticBearing, Verdict};
use machdiag::plot::{LinePlot, Panel, Series};
use rayon::prelude::*;
use serde_json::json;

const FS: f64 = 12_000.0;
const SHAFT_HZ: f64 = 29.95;
/// The period of the speed wander (s).
const WANDER_PERIOD_S: f64 = 20.0;
/// A weak impact (against the noise of 0.1): a few margins in a 2 s record.
const AMPLITUDE: f64 = 0.25;

fn main() {
    let opts = ExampleOptions::from_args();
    let (lengths, wanders, seeds): (&[f64], &[f64], u64) = if opts.quick {
        (&[2.0, 5.0], &[0.0, 0.01], 1)
    } else {
        (
            &[2.0, 5.0, 10.0, 20.0, 40.0, 60.0],
            &[0.0, 0.001, 0.003, 0.01],
            2,
        )
    };
    let bearing = BearingKinematics::skf_6205();
    let faults = [
        None,
        Some(FaultKind::InnerRace),
        Some(FaultKind::OuterRace),
        Some(FaultKind::Ball),
    ];
    let cases: Vec<(Option<FaultKind>, f64, f64, u64)> = faults
        .iter()
        .flat_map(|&f| {
            wanders.iter().flat_map(move |&w| {
                lengths
                    .iter()
                    .flat_map(move |&t| (0..seeds).map(move |s| (f, w, t, s)))
            })
        })
        .collect();
    let results: Vec<(Verdict, f64)> = cases
        .par_iter()
        .map(|&(fault, wander, length, seed)| {
            let mut s = SyntheticBearing::new(bearing, SHAFT_HZ, FS, length).with_seed(seed);
            s.speed_wander = (wander > 0.0).then_some((wander, WANDER_PERIOD_S));
            if let Some(kind) = fault {
                s = s.with_fault(kind, AMPLITUDE);
            }
            let x = s.generate().expect("valid settings");
            let r = BearingDiagnosis::new(bearing, ShaftSpeed::nominal(SHAFT_HZ))
                .run(&x, FS)
                .expect("the pipeline runs");
            (r.verdict(), r.decision.margin)
        })
        .collect();

    let name = |f: Option<FaultKind>| f.map_or("healthy", FaultKind::name);
    let want = |f: Option<FaultKind>| f.map_or(Verdict::Healthy, Verdict::from);
    let mut rows = Vec::new();
    let mut panels = Vec::new();
    let mut json_rows = Vec::new();
    for &fault in &faults {
        let mut plot = LinePlot::new(
            format!("{} (impact {AMPLITUDE}, noise 0.1)", name(fault)),
            "record length (s)",
            "verdict's margin (mean of the seeds)",
        );
        for &wander in wanders {
            let mut row = vec![name(fault).to_string(), format!("{:.1} %", 100.0 * wander)];
            let mut means = Vec::new();
            for &length in lengths {
                let of_case: Vec<(Verdict, f64)> = cases
                    .iter()
                    .zip(&results)
                    .filter(|(c, _)| c.0 == fault && c.1 == wander && c.2 == length)
                    .map(|(_, &r)| r)
                    .collect();
                let right = of_case.iter().filter(|r| r.0 == want(fault)).count();
                let mean = of_case.iter().map(|r| r.1).sum::<f64>() / of_case.len() as f64;
                means.push(mean);
                row.push(format!("{mean:.2} ({right}/{})", of_case.len()));
                json_rows.push(json!({
                    "fault": name(fault), "wander": wander, "length_s": length,
                    "mean_margin": mean, "right": right, "records": of_case.len(),
                    "verdicts": of_case.iter().map(|r| r.0.name()).collect::<Vec<_>>(),
                }));
            }
            plot = plot.with_series(Series::line(
                format!("wander {:.1} %", 100.0 * wander),
                lengths.to_vec(),
                means,
            ));
            rows.push(row);
        }
        panels.push(Panel::Lines(plot));
    }
    let mut header = vec!["fault".to_string(), "wander".to_string()];
    header.extend(lengths.iter().map(|t| format!("{t} s: margin (right)")));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    println!(
        "verdict's margin (mean of {seeds} seed(s)) and right verdicts, SKF 6205 at {SHAFT_HZ} Hz, \
         {} kHz, speed wander w sin(2π t / {WANDER_PERIOD_S} s):",
        FS / 1e3
    );
    print_table(&header, &rows);
    let svg = opts.write_figure("long_records.svg", &panels, 2, (640, 420));
    let path = opts.write_json(
        "long_records.json",
        &json!({
            "bearing": "skf-6205", "shaft_hz": SHAFT_HZ, "fs": FS, "amplitude": AMPLITUDE,
            "noise_std": 0.1, "wander_period_s": WANDER_PERIOD_S, "rows": json_rows,
        }),
    );
    println!("wrote {} and {}", svg.display(), path.display());
}
