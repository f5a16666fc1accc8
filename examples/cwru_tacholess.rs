//! The fused diagnosis of the CWRU subset (`../shared/data/cwru/` or `$MACHDIAG_CWRU_DIR`)
//! when only a speed range is known (`diagnose --rpm-range MIN:MAX`), beside the same
//! diagnosis with the stored rpm: per record and range, the shaft speed estimated from the
//! shaft harmonics (`featureplot::methods::speed`), whether it is confident, and the
//! verdict. Ranges: 1700–1850 rpm (the rig's 0–3 hp), 1000–2000, 1500–3000 and 600–3600
//! rpm (a user who knows little). The 48 kHz normal record is decimated to 12 kHz.
//!
//! An estimate is counted off when it is more than 1 % from the stored rpm (whose fault
//! lines sit 0.2–0.3 % lower, the data set's README says). Last, the warning of a wrong
//! given speed (`DiagnosisReport::speed_check`): how often it is raised with the stored
//! rpm, and how often, with the rpm given 10 % low or high, it names the true speed.
//!
//! Figure and JSON: `target/figures/cwru_tacholess.{svg,json}`.
//!
//! `cargo run --release --example cwru_tacholess [-- --out DIR --quick --seconds S]`
//! (`--quick`: the first second of each drive-end record only).

use machdiag::example_support::{cwru_record_samples, cwru_subset, print_table, ExampleOptions};
use machdiag::featureplot::pipeline::{BearingDiagnosis, DiagnosisReport, ShaftSpeed};
use machdiag::featureplot::preprocess::decimate;
use machdiag::featureplot::BearingKinematics;
use machdiag::plot::{BarPlot, Panel};
use serde_json::json;

const RANGES_RPM: [(f64, f64); 4] = [
    (1700.0, 1850.0),
    (1000.0, 2000.0),
    (1500.0, 3000.0),
    (600.0, 3600.0),
];

fn run(samples: &[f64], speed: ShaftSpeed) -> DiagnosisReport {
    BearingDiagnosis::new(BearingKinematics::skf_6205(), speed)
        .run(samples, 12_000.0)
        .unwrap_or_else(|e| {
            eprintln!("error: {e}");
            std::process::exit(2)
        })
}

fn main() {
    let opts = ExampleOptions::from_args();
    let (dir, manifest) = cwru_subset(opts.quick);
    let seconds = opts.seconds.or(opts.quick.then_some(1.0));
    let n = RANGES_RPM.len();
    let (mut right, mut same, mut off, mut unconfident) = (
        vec![0usize; n + 1],
        vec![0usize; n],
        vec![0usize; n],
        vec![0usize; n],
    );
    let (mut false_warnings, mut warned) = (0usize, [0usize; 2]);
    let mut rows = Vec::new();
    let mut records = Vec::new();
    for record in manifest.iter().filter(|r| !(opts.quick && r.fan_end)) {
        let mut x = cwru_record_samples(&dir, record);
        if record.sampling_hz == 48_000.0 {
            x = decimate(&x, 4).expect("a long record");
        }
        if let Some(s) = seconds {
            x.truncate(((s * 12_000.0) as usize).max(256));
        }
        let want = record.expected_verdict();
        let at_stored = run(&x, ShaftSpeed::nominal(record.rpm / 60.0));
        let nominal = at_stored.verdict();
        right[0] += usize::from(Some(nominal) == want);
        // The warning of a wrong given speed: with the stored rpm (a false warning), and
        // with it 10 % low and high (the warning with the true speed).
        false_warnings += usize::from(at_stored.speed_check.is_some());
        let mut wrong_speed = Vec::new();
        for factor in [0.9, 1.1] {
            let r = run(&x, ShaftSpeed::nominal(factor * record.rpm / 60.0));
            let found = r
                .speed_check
                .map(|w| w.estimated_hz * 60.0 / record.rpm - 1.0);
            warned[usize::from(factor > 1.0)] +=
                usize::from(found.is_some_and(|e| e.abs() <= 0.01));
            wrong_speed.push(json!({"factor": factor, "warned_rpm":
                r.speed_check.map(|w| w.estimated_hz * 60.0), "verdict": r.verdict().name()}));
        }
        let mut row = vec![
            record.name.clone(),
            record.fault.clone(),
            nominal.name().to_string(),
        ];
        let mut per_range = Vec::new();
        for (i, &(lo, hi)) in RANGES_RPM.iter().enumerate() {
            let r = run(
                &x,
                ShaftSpeed::Range {
                    low_hz: lo / 60.0,
                    high_hz: hi / 60.0,
                },
            );
            let error = r.speed.estimated_hz * 60.0 / record.rpm - 1.0;
            let verdict = r.verdict();
            right[i + 1] += usize::from(Some(verdict) == want);
            same[i] += usize::from(verdict == nominal);
            off[i] += usize::from(error.abs() > 0.01);
            unconfident[i] += usize::from(!r.speed.confident);
            row.push(format!(
                "{:.1}{} {:+.2}% {}",
                r.speed.estimated_hz * 60.0,
                if r.speed.confident { "" } else { "?" },
                100.0 * error,
                verdict.name()
            ));
            per_range.push(json!({
                "range_rpm": [lo, hi],
                "estimated_rpm": r.speed.estimated_hz * 60.0,
                "evidence_bits": r.speed.evidence_bits,
                "confident": r.speed.confident,
                "searched_rpm": [r.shaft_range_hz.0 * 60.0, r.shaft_range_hz.1 * 60.0],
                "verdict": verdict.name(),
                "margin": r.decision.margin,
            }));
        }
        rows.push(row);
        records.push(json!({
            "name": record.name, "label": record.fault, "rpm": record.rpm,
            "nominal_verdict": nominal.name(), "ranges": per_range,
            "stored_rpm_warned": at_stored.speed_check.map(|w| w.estimated_hz * 60.0),
            "wrong_rpm": wrong_speed,
        }));
    }
    println!(
        "estimated rpm ('?': not confident, the whole range searched), its difference from the \
         stored rpm, and the verdict{}",
        seconds.map_or(String::new(), |s| format!("; first {s} s of each record"))
    );
    let header: Vec<String> = ["record", "label", "stored rpm"]
        .iter()
        .map(|s| s.to_string())
        .chain(
            RANGES_RPM
                .iter()
                .map(|(lo, hi)| format!("{lo:.0}-{hi:.0} rpm")),
        )
        .collect();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    print_table(&header, &rows);
    println!();
    let mut summary = vec![vec![
        "stored rpm ± 2 %".to_string(),
        format!("{}/{}", right[0], rows.len()),
        "-".into(),
        "-".into(),
        "-".into(),
    ]];
    for (i, (lo, hi)) in RANGES_RPM.iter().enumerate() {
        summary.push(vec![
            format!("{lo:.0}-{hi:.0} rpm"),
            format!("{}/{}", right[i + 1], rows.len()),
            format!("{}/{}", same[i], rows.len()),
            off[i].to_string(),
            unconfident[i].to_string(),
        ]);
    }
    print_table(
        &[
            "speed given",
            "right verdicts",
            "same verdict as with the rpm",
            "estimates off > 1 %",
            "not confident",
        ],
        &summary,
    );
    println!(
        "\nthe wrong-speed warning (shaft harmonics within ± 5 %, else ± 20 %, of the given rpm, outside its \
         ± 2 %): {false_warnings} of {} records warned with the stored rpm; with the rpm 10 % \
         low / high, {} / {} warned with the speed within 1 % of the stored rpm",
        rows.len(),
        warned[0],
        warned[1]
    );
    // The figure: per speed given, the right verdicts and those the same as with the rpm.
    let categories: Vec<String> = std::iter::once("stored rpm ± 2 %".to_string())
        .chain(
            RANGES_RPM
                .iter()
                .map(|(lo, hi)| format!("{lo:.0}-{hi:.0} rpm")),
        )
        .collect();
    let same_bars: Vec<f64> = std::iter::once(rows.len() as f64)
        .chain(same.iter().map(|&v| v as f64))
        .collect();
    let svg = opts.write_figure(
        "cwru_tacholess.svg",
        &[Panel::Bars(BarPlot {
            title: format!(
                "CWRU subset, {} records{}: the fused verdicts with only a speed range known",
                rows.len(),
                seconds.map_or(String::new(), |s| format!(", first {s} s"))
            ),
            y_label: "records".into(),
            categories,
            groups: vec![
                ("right".into(), right.iter().map(|&v| v as f64).collect()),
                ("same verdict as with the rpm".into(), same_bars),
            ],
        })],
        1,
        (1200, 500),
    );
    let path = opts.write_json(
        "cwru_tacholess.json",
        &json!({"quick": opts.quick, "seconds": seconds, "records": records,
                "right": right, "same_as_nominal": same, "estimates_off": off,
                "unconfident": unconfident, "false_warnings": false_warnings,
                "warned_at_wrong_rpm": warned}),
    );
    println!("wrote {} and {}", svg.display(), path.display());
}
