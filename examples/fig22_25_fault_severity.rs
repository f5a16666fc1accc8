//! Figures 22–25: fault severity and shape (Table 2). For each fault type (IRF, BF, ORF at
//! the load zone; 35 Hz, 110 N): levels I–III at w = 2h (1.00 × 0.50, 1.42 × 0.71,
//! 2.82 × 1.41 mm; figs. 22–24) and the shapes w = 5h, 2h, h of level II (3.15 × 0.63,
//! 1.42 × 0.71, 1.00 × 1.00 mm; fig. 25). Panels: the housing acceleration around the
//! largest impact of each case; the JSON has the peak and RMS accelerations and whether the
//! peak grows with the level.
//!
//! `cargo run --release --example fig22_25_fault_severity [-- --out DIR --quick --solver NAME
//! --shaft-mass-kg M --structure rig]` (M: the shaft's share carried with the inner ring,
//! default 0; `rig`: the housing on the machine structure, its acceleration recorded)

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::plot::{LinePlot, Panel, Series};
use machdiag::simulation::{BearingScenario, FaultSite};
use serde_json::json;

const LEVELS: [(&str, f64, f64); 3] = [("I", 1.00, 0.50), ("II", 1.42, 0.71), ("III", 2.82, 1.41)];
const SHAPES: [(&str, f64, f64); 3] = [
    ("w=5h", 3.15, 0.63),
    ("w=2h", 1.42, 0.71),
    ("w=h", 1.00, 1.00),
];

struct Case {
    peak: f64,
    rms: f64,
    window: (Vec<f64>, Vec<f64>),
}

fn simulate(
    site: FaultSite,
    width_mm: f64,
    depth_mm: f64,
    duration: f64,
    solver: machdiag::bearing::Solver,
    shaft_mass_kg: f64,
    structure: Option<machdiag::bearing::MachineStructure>,
) -> Case {
    let mut scenario = BearingScenario::with_fault(site, width_mm, depth_mm, 0.0);
    scenario.shaft_mass_kg = shaft_mass_kg;
    // The dissertation's cage-less model.
    scenario.cage = false;
    scenario.options.structure = structure;
    scenario.options.duration_s = duration;
    scenario.options.solver = solver;
    let run = scenario.run(&mut ()).expect("simulation runs");
    let (a, _) = run.accelerations();
    let fs = scenario.options.fs;
    let (i, peak) = a
        .iter()
        .enumerate()
        .map(|(i, v)| (i, v.abs()))
        .fold((0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
    let rms = (a.iter().map(|v| v * v).sum::<f64>() / a.len() as f64).sqrt();
    let half = (0.002 * fs) as usize;
    let (lo, hi) = (i.saturating_sub(half), (i + half).min(a.len()));
    let t = (lo..hi).map(|j| (j as f64 - i as f64) / fs * 1e3).collect();
    Case {
        peak,
        rms,
        window: (t, a[lo..hi].to_vec()),
    }
}

fn main() {
    let opts = ExampleOptions::from_args();
    let duration = if opts.quick { 0.05 } else { 0.3 };
    let solver = opts.solver();
    let shaft = opts.shaft_mass_kg.unwrap_or(0.0);
    let structure = opts.structure();
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut out = Vec::new();
    for site in [FaultSite::Inner, FaultSite::Ball, FaultSite::Outer] {
        let mut severity = LinePlot::new(
            format!("{} fault: levels I–III (w = 2h)", site.name()),
            "time from the largest impact (ms)",
            "housing acceleration (m/s²)",
        );
        let mut peaks = Vec::new();
        let mut level_json = Vec::new();
        for (name, w, h) in LEVELS {
            let c = simulate(site, w, h, duration, solver, shaft, structure);
            severity = severity.with_series(Series::line(
                format!("level {name}: {w} × {h} mm"),
                c.window.0.clone(),
                c.window.1.clone(),
            ));
            rows.push(vec![
                site.name().into(),
                format!("level {name}"),
                format!("{w} × {h}"),
                format!("{:.1}", c.peak),
                format!("{:.2}", c.rms),
            ]);
            level_json.push(json!({"level": name, "width_mm": w, "depth_mm": h,
                "peak_m_s2": c.peak, "rms_m_s2": c.rms}));
            peaks.push(c.peak);
        }
        let mut shapes = LinePlot::new(
            format!("{} fault: shapes of level II", site.name()),
            "time from the largest impact (ms)",
            "housing acceleration (m/s²)",
        );
        let mut shape_json = Vec::new();
        for (name, w, h) in SHAPES {
            let c = simulate(site, w, h, duration, solver, shaft, structure);
            shapes = shapes.with_series(Series::line(
                format!("{name}: {w} × {h} mm"),
                c.window.0.clone(),
                c.window.1.clone(),
            ));
            rows.push(vec![
                site.name().into(),
                name.into(),
                format!("{w} × {h}"),
                format!("{:.1}", c.peak),
                format!("{:.2}", c.rms),
            ]);
            shape_json.push(json!({"shape": name, "width_mm": w, "depth_mm": h,
                "peak_m_s2": c.peak, "rms_m_s2": c.rms}));
        }
        out.push(json!({
            "fault": site.name(), "levels": level_json, "shapes": shape_json,
            "peak_grows_with_level": peaks.windows(2).all(|p| p[1] > p[0]),
        }));
        panels.push(Panel::Lines(severity));
        panels.push(Panel::Lines(shapes));
    }
    print_table(
        &["fault", "case", "w × h mm", "peak m/s²", "rms m/s²"],
        &rows,
    );
    let svg = opts.write_figure("fig22_25_fault_severity.svg", &panels, 2, (700, 420));
    let json = opts.write_json(
        "fig22_25_fault_severity.json",
        &json!({ "duration_s": duration, "shaft_mass_kg": shaft, "solver": solver.name(),
            "structure": if structure.is_some() { "rig" } else { "none" },
            "faults": out }),
    );
    println!(
        "solver: {}; shaft mass carried with the inner ring: {shaft} kg; structure: {}",
        solver.name(),
        if structure.is_some() {
            "rig (housing acceleration)"
        } else {
            "none"
        }
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
