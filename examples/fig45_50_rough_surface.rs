//! Figures 45–50: rough-surface faults. A distributed roughness (1 µm RMS, 0.3 mm
//! correlation length; `rebearing::roughness`) on the inner race, a ball or the outer race
//! of the Table 1 bearing at 35 Hz and 110 N, on the machine structure
//! (`MachineStructure::rig`, housing modes 480 / 2100 Hz) with a rotor in poor condition —
//! imbalance of balance grade G 40 (6.3 times the rig's G 6.3) and misalignment forces of
//! 10 N at 1× and 20 N at 2× — which mask the roughness's small, broadband excitation at
//! low frequency, as in the dissertation's §4.5. A healthy bearing on the same machine
//! is the reference.
//!
//! For each record: the dissertation's frequency feature plot (|x − x̄|, shape factor) of
//! the housing acceleration and of its first and second derivatives (backward
//! differences: gains 2fs sin(πf/fs) per order, which lift the roughness's kilohertz
//! content over the shaft orders), its indicators and verdict; and the fused diagnosis,
//! which whitens the spectrum first. The dissertation used the first derivative for IRF
//! and BF and the second for ORF.
//!
//! `cargo run --release --example fig45_50_rough_surface [-- --out DIR --quick --solver NAME]`

use machdiag::bearing::{MachineStructure, RotorExcitation};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
use machdiag::featureplot::{BearingAnalysis, BearingKinematics, Feature, Preprocessing};
use machdiag::figures::frequency_feature_panel;
use machdiag::plot::{LinePlot, Panel, Series};
use machdiag::simulation::{BearingScenario, FaultSite, RoughnessSpec};
use rayon::prelude::*;
use serde_json::json;

/// The machine: the rig's structure with a rotor in poor condition.
fn machine() -> MachineStructure {
    let rig = MachineStructure::rig();
    MachineStructure {
        rotor: RotorExcitation {
            imbalance_kg_m: rig.rotor.imbalance_kg_m * 40.0 / 6.3,
            misalignment_1x_n: 10.0,
            misalignment_2x_n: 20.0,
            ..rig.rotor
        },
        ..rig
    }
}

fn main() {
    let opts = ExampleOptions::from_args();
    let duration = if opts.quick { 0.15 } else { 0.6 };
    let solver = opts.solver();
    let cases: [(&str, Option<FaultSite>); 4] = [
        ("healthy", None),
        ("IRF (rough inner race)", Some(FaultSite::Inner)),
        ("BF (rough ball)", Some(FaultSite::Ball)),
        ("ORF (rough outer race)", Some(FaultSite::Outer)),
    ];
    let structure = machine();
    let records: Vec<(Vec<f64>, f64)> = cases
        .par_iter()
        .enumerate()
        .map(|(i, (_, site))| {
            // The dissertation's cage-less model.
            let mut scenario = BearingScenario {
                cage: false,
                ..BearingScenario::default()
            };
            scenario.options.duration_s = duration;
            scenario.options.solver = solver;
            scenario.options.structure = Some(structure);
            if let Some(site) = site {
                scenario.roughness = vec![RoughnessSpec {
                    site: *site,
                    rms_um: 1.0,
                    correlation_length_mm: 0.3,
                    seed: 1 + i as u64,
                }];
            }
            let run = scenario.run(&mut ()).unwrap_or_else(|e| {
                eprintln!("error: {e}");
                std::process::exit(2);
            });
            (run.accelerations().0, scenario.options.fs)
        })
        .collect();

    let kinematics = BearingKinematics::mb_er16k();
    let mut rows = Vec::new();
    let mut panels = Vec::new();
    let mut out = Vec::new();
    for ((name, _), (signal, fs)) in cases.iter().zip(&records) {
        let fused = BearingDiagnosis::new(kinematics, ShaftSpeed::nominal(35.0))
            .run(signal, *fs)
            .map(|r| (r.verdict().name().to_string(), r.decision.margin));
        let (fused_verdict, fused_margin) = fused.unwrap_or_else(|e| (format!("({e})"), f64::NAN));
        let mut per_order = Vec::new();
        for order in [0u8, 1, 2] {
            let mut analysis = BearingAnalysis::new(kinematics, 35.0).expect("valid speed");
            analysis.preprocessing = Preprocessing::default()
                .with_derivative(order)
                .expect("order ≤ 2");
            let r = analysis.run(signal, *fs, None).expect("resolvable");
            let ind: Vec<f64> = ["inner_race", "outer_race", "ball"]
                .iter()
                .map(|n| r.diagnosis.by_name(n).map_or(f64::NAN, |i| i.value))
                .collect();
            let label = ["acceleration", "1st derivative", "2nd derivative"][order as usize];
            rows.push(vec![
                name.to_string(),
                label.to_string(),
                format!("{:.2}", ind[0]),
                format!("{:.2}", ind[1]),
                format!("{:.2}", ind[2]),
                r.diagnosis.verdict.name().to_string(),
                if order == 0 {
                    format!("{fused_verdict} ({fused_margin:.2})")
                } else {
                    String::new()
                },
            ]);
            if order != 1 {
                panels.push(Panel::Lines(frequency_feature_panel(
                    &format!("{name}, {label} → {}", r.diagnosis.verdict.name()),
                    &r.plot,
                    Feature::ShapeFactor,
                    &r,
                )));
            }
            per_order.push(json!({
                "derivative": order,
                "indicators": {"inner_race": ind[0], "outer_race": ind[1], "ball": ind[2]},
                "verdict": r.diagnosis.verdict.name(),
            }));
        }
        let shown = (0.05 * fs) as usize;
        let t: Vec<f64> = (0..shown.min(signal.len()))
            .map(|i| i as f64 / fs * 1e3)
            .collect();
        let waveform = LinePlot::new(format!("{name}: housing acceleration"), "time (ms)", "m/s²")
            .with_series(Series::line(
                "accel_v",
                t.clone(),
                signal[..t.len()].to_vec(),
            ));
        panels.insert(panels.len() - 2, Panel::Lines(waveform));
        let rms = (signal.iter().map(|v| v * v).sum::<f64>() / signal.len() as f64).sqrt();
        out.push(json!({
            "case": name, "rms_m_s2": rms, "feature_plot": per_order,
            "fused": {"verdict": fused_verdict, "margin": fused_margin},
        }));
    }
    print_table(
        &[
            "record",
            "signal",
            "inner_race",
            "outer_race",
            "ball",
            "feature plot",
            "fused (margin)",
        ],
        &rows,
    );
    println!(
        "indicator threshold 3 (docs/REPRODUCTION.md, detection threshold); {duration} s at \
         76.8 kHz; rotor: imbalance {:.0} g·mm, misalignment {} N at 1×, {} N at 2×",
        structure.rotor.imbalance_kg_m * 1e6,
        structure.rotor.misalignment_1x_n,
        structure.rotor.misalignment_2x_n
    );
    let svg = opts.write_figure("fig45_50_rough_surface.svg", &panels, 3, (560, 380));
    let json_path = opts.write_json(
        "fig45_50_rough_surface.json",
        &json!({
            "duration_s": duration, "solver": solver.name(),
            "roughness": {"rms_um": 1.0, "correlation_length_mm": 0.3},
            "rotor": {"imbalance_kg_m": structure.rotor.imbalance_kg_m,
                "misalignment_1x_n": structure.rotor.misalignment_1x_n,
                "misalignment_2x_n": structure.rotor.misalignment_2x_n},
            "cases": out,
        }),
    );
    println!("wrote {} and {}", svg.display(), json_path.display());
}
