//! Figure 14: the load zone of the dissertation's bearing for a 0.08 mm clearance, zero
//! clearance and a 0.02 mm preload, at 100 N and 60 N. Curves: the quasi-static
//! distribution (Stribeck/Harris equilibrium of the inner ring, Q(ψ) for a ball at every
//! angle ψ from the load line). Points: the ball loads of the dynamic model after it has
//! settled (no gravity, so the load is the only force), an independent check of both.
//!
//! `cargo run --release --example fig14_load_zone [-- --out DIR --quick]`

use bondgraph_core::integrate::{Dopri5, Dopri5Options, SampleGrid, SystemOde};
use bondgraph_core::System;
use machdiag::bearing::{
    radial_load_distribution, BearingGeometry, BearingModel, BearingModelConfig,
    BoundaryLubrication,
};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let settle = if opts.quick { 0.01 } else { 0.04 };
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut cases = Vec::new();
    for load in [100.0, 60.0] {
        let mut plot = LinePlot::new(
            format!("load zone at {load} N"),
            "angle from the load line (deg)",
            "ball load (N)",
        );
        for (label, clearance_mm) in [
            ("clearance 0.08 mm", 0.08),
            ("zero clearance", 0.0),
            ("preload 0.02 mm", -0.02),
        ] {
            let g = BearingGeometry::mb_er16k()
                .with_clearance_m(clearance_mm * 1e-3)
                .unwrap();
            // The curve: a ball placed at every angle (the phase of ball 0 swept).
            let angles: Vec<f64> = (-180..=180).step_by(2).map(|a| a as f64).collect();
            let curve: Vec<f64> = angles
                .iter()
                .map(|a| {
                    radial_load_distribution(&g, load, a.to_radians())
                        .unwrap()
                        .ball_loads_n[0]
                })
                .collect();
            let qs = radial_load_distribution(&g, load, 0.0).unwrap();
            plot = plot.with_series(Series::line(
                format!("{label} (quasi-static)"),
                angles.clone(),
                curve,
            ));
            // The dynamic model, settled.
            let mut c = BearingModelConfig::table_1(&g);
            c.radial_load_n = load;
            c.gravity = false;
            let m = BearingModel::new(g, c).unwrap();
            let p = m.default_params();
            let mut ode = SystemOde::new(&m, &p).unwrap();
            let mut x = m.rolling_start().unwrap();
            let o = Dopri5Options::default()
                .with_rtol(1e-8)
                .unwrap()
                .with_atol_per_component(m.absolute_tolerances(1.0))
                .unwrap();
            Dopri5::new(o)
                .integrate(&mut ode, 0.0, &mut x, settle, &SampleGrid::None, &mut ())
                .unwrap();
            let y = m.output_vec(0.0, &x, &p).unwrap();
            let oi = m.outer_index();
            let (mut da, mut dq) = (Vec::new(), Vec::new());
            let mut worst = 0.0f64;
            for k in 0..m.balls() {
                let b = BearingModel::<BoundaryLubrication>::ball_index(k);
                let psi = (x[b] - x[oi]).atan2(-(x[b + 1] - x[oi + 1]));
                let q = y[4 + 4 * k];
                let reference = radial_load_distribution(&g, load, psi)
                    .unwrap()
                    .ball_loads_n[0];
                worst = worst.max((q - reference).abs());
                da.push(psi.to_degrees());
                dq.push(q);
            }
            plot = plot.with_series(Series::points(format!("{label} (dynamic)"), da, dq));
            rows.push(vec![
                format!("{load}"),
                label.to_string(),
                format!("{:.2}", qs.max_load_n()),
                format!("{:.1}", qs.load_zone_half_angle_rad.to_degrees()),
                format!("{}", qs.loaded_balls()),
                format!("{:.2} %", 100.0 * worst / qs.max_load_n()),
            ]);
            cases.push(json!({
                "load_n": load, "clearance_mm": clearance_mm,
                "quasi_static": {
                    "max_ball_load_n": qs.max_load_n(),
                    "load_zone_half_angle_deg": qs.load_zone_half_angle_rad.to_degrees(),
                    "loaded_balls": qs.loaded_balls(),
                    "inner_ring_displacement_um": qs.displacement_m * 1e6,
                },
                "dynamic_settle_s": settle,
                "dynamic_max_deviation_over_qmax": worst / qs.max_load_n(),
            }));
        }
        panels.push(Panel::Lines(plot));
    }
    print_table(
        &[
            "load N",
            "case",
            "Q_max N",
            "zone ±deg",
            "loaded",
            "dyn − qs",
        ],
        &rows,
    );
    let svg = opts.write_figure("fig14_load_zone.svg", &panels, 2, (700, 450));
    let json = opts.write_json("fig14_load_zone.json", &json!({ "cases": cases }));
    println!("wrote {} and {}", svg.display(), json.display());
}
