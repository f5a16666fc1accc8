//! Figures 36–42: feature plots and fault indicators of the dissertation's bearing (Table 1,
//! 35 Hz, 76.8 kHz, 1 s) for the healthy, IRF, BF, ORF and combined (IRF + ORF) cases, on
//! McFadden–Smith synthetic signals (the dissertation's measurements are not available).
//! Each case: waveform, shape-factor time feature plot, frequency feature plot with the
//! fault regions shaded (the default analysis: cepstral pre-whitening, |x − x̄|, 1 s
//! windows); then the absolute and normalised indicators of all cases (fig. 42).
//!
//! `cargo run --release --example fig36_42_feature_plots [-- --out DIR --quick]`

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::{
    BearingAnalysis, BearingKinematics, FaultKind, Feature, SyntheticBearing,
};
use machdiag::figures::{frequency_feature_panel, time_feature_panel, waveform_panel};
use machdiag::plot::{BarPlot, Panel};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let fs = 76_800.0;
    let duration = if opts.quick { 0.5 } else { 1.0 };
    let bearing = BearingKinematics::mb_er16k();
    let cases: [(&str, Vec<(FaultKind, f64)>); 5] = [
        ("healthy", vec![]),
        ("IRF", vec![(FaultKind::InnerRace, 6.0)]),
        ("BF", vec![(FaultKind::Ball, 4.0)]),
        ("ORF", vec![(FaultKind::OuterRace, 2.0)]),
        (
            "CF (IRF + ORF)",
            vec![(FaultKind::InnerRace, 8.0), (FaultKind::OuterRace, 2.0)],
        ),
    ];
    let analysis = BearingAnalysis::new(bearing, 35.0).expect("valid speed");
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut results = Vec::new();
    let mut bars: Vec<(String, Vec<f64>)> = vec![
        ("inner race".into(), vec![]),
        ("outer race".into(), vec![]),
        ("ball".into(), vec![]),
    ];
    let mut norm = bars.clone();
    for (k, (name, faults)) in cases.iter().enumerate() {
        let mut s = SyntheticBearing::new(bearing, 35.0, fs, duration).with_seed(100 + k as u64);
        for &(kind, amp) in faults {
            s = s.with_fault(kind, amp);
        }
        let signal = s.generate().expect("valid settings");
        let r = analysis.run(&signal, fs, None).expect("resolvable");
        panels.push(Panel::Lines(waveform_panel(
            &format!("{name}: (a) waveform"),
            &signal,
            fs,
            0.1,
            "m/s²",
        )));
        panels.push(Panel::Lines(time_feature_panel(
            &format!("{name}: (b) time feature plot"),
            &r.plot,
            Feature::ShapeFactor,
        )));
        panels.push(Panel::Lines(frequency_feature_panel(
            &format!(
                "{name}: (c) frequency feature plot → {}",
                r.diagnosis.verdict.name()
            ),
            &r.plot,
            Feature::ShapeFactor,
            &r,
        )));
        let ind: Vec<f64> = ["inner_race", "outer_race", "ball"]
            .iter()
            .map(|n| r.diagnosis.by_name(n).map_or(0.0, |i| i.value))
            .collect();
        let pct: Vec<f64> = ["inner_race", "outer_race", "ball"]
            .iter()
            .map(|n| r.diagnosis.by_name(n).map_or(0.0, |i| i.percent))
            .collect();
        for j in 0..3 {
            bars[j].1.push(ind[j].max(0.0));
            norm[j].1.push(pct[j]);
        }
        rows.push(vec![
            name.to_string(),
            format!("{:.2}", ind[0]),
            format!("{:.2}", ind[1]),
            format!("{:.2}", ind[2]),
            r.diagnosis.verdict.name().to_string(),
        ]);
        results.push(json!({"case": name, "verdict": r.diagnosis.verdict.name(), "faults": r.diagnosis.faults,
            "indicators": {"inner_race": ind[0], "outer_race": ind[1], "ball": ind[2]},
            "percent": {"inner_race": pct[0], "outer_race": pct[1], "ball": pct[2]}}));
    }
    print_table(&["case", "IRF", "ORF", "BF", "verdict"], &rows);
    let categories: Vec<String> = cases.iter().map(|c| c.0.to_string()).collect();
    panels.push(Panel::Bars(BarPlot {
        title: "Fig. 42(a): fault indicators".into(),
        y_label: "indicator".into(),
        categories: categories.clone(),
        groups: bars,
    }));
    panels.push(Panel::Bars(BarPlot {
        title: "Fig. 42(b): normalised fault indicators".into(),
        y_label: "%".into(),
        categories,
        groups: norm,
    }));
    let svg = opts.write_figure("fig36_42_feature_plots.svg", &panels, 3, (560, 360));
    let f = bearing.fault_frequencies(35.0).expect("valid");
    let json = opts.write_json(
        "fig36_42_feature_plots.json",
        &json!({"sampling_hz": fs, "duration_s": duration, "shaft_hz": 35.0,
            "fault_frequencies_hz": {"bpfi": f.bpfi_hz, "bpfo": f.bpfo_hz, "ball_fault": f.ball_fault_hz, "ftf": f.ftf_hz},
            "segment_sizes": {"irf": fs / f.bpfi_hz, "bf": fs / f.ball_fault_hz, "orf": fs / f.bpfo_hz},
            "cases": results}),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
