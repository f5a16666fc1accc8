//! Figure 43: fault indicators from feature plots of different time features (shape factor,
//! kurtosis, skewness, crest factor, impulse factor, peak value, RMS, mean, mean absolute
//! deviation) for an inner-race, a ball and an outer-race fault (synthetic, Table 1 bearing,
//! 35 Hz, 76.8 kHz, 1 s).
//!
//! `cargo run --release --example fig43_features [-- --out DIR --quick]`

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::{
    BearingAnalysis, BearingKinematics, FaultKind, Feature, SyntheticBearing,
};
use machdiag::plot::{BarPlot, Panel};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let fs = 76_800.0;
    let duration = if opts.quick { 0.5 } else { 1.0 };
    let bearing = BearingKinematics::mb_er16k();
    let features = Feature::DISSERTATION;
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut out = Vec::new();
    for (k, (name, kind, amp)) in [
        ("IRF", FaultKind::InnerRace, 6.0),
        ("BF", FaultKind::Ball, 4.0),
        ("ORF", FaultKind::OuterRace, 2.0),
    ]
    .into_iter()
    .enumerate()
    {
        let signal = SyntheticBearing::new(bearing, 35.0, fs, duration)
            .with_fault(kind, amp)
            .with_seed(200 + k as u64)
            .generate()
            .expect("valid settings");
        let mut groups: Vec<(String, Vec<f64>)> = ["inner race", "outer race", "ball"]
            .iter()
            .map(|n| (n.to_string(), Vec::new()))
            .collect();
        let mut per_feature = serde_json::Map::new();
        for f in features {
            let mut a = BearingAnalysis::new(bearing, 35.0).expect("valid speed");
            a.feature = f;
            let r = a.run(&signal, fs, None).expect("resolvable");
            let ind: Vec<f64> = ["inner_race", "outer_race", "ball"]
                .iter()
                .map(|n| r.diagnosis.by_name(n).map_or(0.0, |i| i.value))
                .collect();
            for j in 0..3 {
                groups[j].1.push(ind[j].max(0.0));
            }
            rows.push(vec![
                name.to_string(),
                f.name().to_string(),
                format!("{:.2}", ind[0]),
                format!("{:.2}", ind[1]),
                format!("{:.2}", ind[2]),
                r.diagnosis.verdict.name().to_string(),
            ]);
            per_feature.insert(
                f.name().into(),
                json!({"verdict": r.diagnosis.verdict.name(),
                    "indicators": {"inner_race": ind[0], "outer_race": ind[1], "ball": ind[2]}}),
            );
        }
        panels.push(Panel::Bars(BarPlot {
            title: format!("Fig. 43: {name}, indicators by time feature"),
            y_label: "indicator".into(),
            categories: features
                .iter()
                .map(|f| f.name().replace('_', " "))
                .collect(),
            groups,
        }));
        out.push(json!({"case": name, "features": per_feature}));
    }
    print_table(&["case", "feature", "IRF", "ORF", "BF", "verdict"], &rows);
    let svg = opts.write_figure("fig43_features.svg", &panels, 1, (1500, 380));
    let json = opts.write_json(
        "fig43_features.json",
        &json!({"duration_s": duration, "cases": out}),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
