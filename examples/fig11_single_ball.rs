//! Figure 11: the bearing with one ball as a bond graph — three diamonds (inner ring,
//! ball, outer ring in its housing) and two nonlinear contact fields. Prints the graph's
//! causality, writes it as Graphviz DOT, and simulates it beside the hand-written model
//! with Z = 1: the ball rolls at the bottom under the 110 N load with a 2 mm dent in the
//! outer race ahead of it.
//!
//! `cargo run --release --example fig11_single_ball [-- --out DIR --quick]`

use std::time::Instant;

use machdiag::bearing::{
    BearingGeometry, BearingModel, BearingModelConfig, Fault, FaultLocation, FaultShape,
};
use machdiag::core::integrate::{Dopri5, Dopri5Options, OutputRecorder, SampleGrid, SystemOde};
use machdiag::core::System;
use machdiag::example_support::ExampleOptions;
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let geometry = BearingGeometry::mb_er16k().single_ball();
    let mut config = BearingModelConfig::table_1(&geometry);
    // A dent 0.4 rad ahead of the ball's start at the bottom (the orbit turns +θ).
    config.faults.push(
        Fault::new(
            FaultLocation::OuterRace,
            2.0e-3,
            0.5e-3,
            FaultShape::Rectangular,
            -std::f64::consts::FRAC_PI_2 + 0.4,
            geometry.outer_raceway_diameter_m(),
            geometry.ball_diameter_m(),
        )
        .expect("a valid dent"),
    );
    let model = BearingModel::new(geometry, config).expect("a valid model");
    let start = Instant::now();
    let graph = model.bond_graph();
    let derived = graph.compile().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2);
    });
    let compile_us = start.elapsed().as_secs_f64() * 1e6;
    println!(
        "fig. 11: {} elements, {} bonds, {} states; compiled in {compile_us:.0} µs",
        graph.n_elements(),
        graph.n_bonds(),
        derived.n_states()
    );
    print!("{}", derived.causality().describe(derived.graph()));
    let dot = opts.path("fig11_single_ball.dot");
    std::fs::write(&dot, derived.to_dot()).expect("write DOT");

    let x0 = model.rolling_start().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2);
    });
    let p = model.default_params();
    let duration = if opts.quick { 0.01 } else { 0.06 };
    let fs = 20_000.0;
    let n = (duration * fs) as usize + 1;
    let grid = SampleGrid::uniform(0.0, fs, n).unwrap();
    let options = |atol: Vec<f64>| {
        Dopri5Options::default()
            .with_rtol(1e-7)
            .unwrap()
            .with_atol_per_component(atol)
            .unwrap()
            .with_max_steps(50_000_000)
            .unwrap()
    };
    let atol = model.absolute_tolerances(1.0);
    // The same tolerances on the graph's momenta: m × the velocity tolerance.
    let atol_graph = model
        .to_bond_graph_state(&atol)
        .expect("the model's tolerances");
    let mut hand_rec = OutputRecorder::new(&model, &p, n).unwrap();
    let mut x = x0.clone();
    let t0 = Instant::now();
    Dopri5::new(options(atol))
        .integrate(
            &mut SystemOde::new(&model, &p).unwrap(),
            0.0,
            &mut x,
            duration,
            &grid,
            &mut hand_rec,
        )
        .expect("hand-written model");
    let hand_wall = t0.elapsed().as_secs_f64();
    let mut graph_rec = OutputRecorder::new(&derived, &p, n).unwrap();
    let mut xg = model.to_bond_graph_state(&x0).expect("the model's state");
    let t0 = Instant::now();
    Dopri5::new(options(atol_graph))
        .integrate(
            &mut SystemOde::new(&derived, &p).unwrap(),
            0.0,
            &mut xg,
            duration,
            &grid,
            &mut graph_rec,
        )
        .expect("bond graph");
    let graph_wall = t0.elapsed().as_secs_f64();
    let t: Vec<f64> = hand_rec.times().iter().map(|t| t * 1e3).collect();
    // Outputs: hand [accel_v, accel_h, disp_v, disp_h, ...]; graph [force_v, force_h,
    // disp_v, disp_h].
    let hand_disp: Vec<f64> = (0..n).map(|k| hand_rec.output(k)[2] * 1e6).collect();
    let graph_disp: Vec<f64> = (0..n).map(|k| graph_rec.output(k)[2] * 1e6).collect();
    let mo = model.config().outer_mass_kg;
    let hand_acc: Vec<f64> = (0..n).map(|k| hand_rec.output(k)[0]).collect();
    let graph_acc: Vec<f64> = (0..n).map(|k| graph_rec.output(k)[0] / mo).collect();
    let max_diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0_f64, |m, (u, v)| m.max((u - v).abs()))
    };
    let peak = |a: &[f64]| a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    println!(
        "over {:.0} ms: outer-ring displacement peak {:.4} µm, max difference {:.2e} µm; acceleration peak {:.3} m/s², max difference {:.2e} m/s²",
        duration * 1e3,
        peak(&hand_disp),
        max_diff(&hand_disp, &graph_disp),
        peak(&hand_acc),
        max_diff(&hand_acc, &graph_acc)
    );
    println!(
        "wall time: hand-written {:.1} ms, bond graph {:.1} ms ({:.1}×)",
        hand_wall * 1e3,
        graph_wall * 1e3,
        graph_wall / hand_wall
    );
    let panels = vec![
        Panel::Lines(
            LinePlot::new(
                "One-ball bearing: outer ring displacement",
                "time (ms)",
                "vertical (µm)",
            )
            .with_series(Series::line(
                "hand-written model (Z = 1)",
                t.clone(),
                hand_disp.clone(),
            ))
            .with_series(Series::line(
                "from the bond graph",
                t.clone(),
                graph_disp.clone(),
            )),
        ),
        Panel::Lines(
            LinePlot::new("Outer ring acceleration", "time (ms)", "vertical (m/s²)")
                .with_series(Series::line(
                    "hand-written model (Z = 1)",
                    t.clone(),
                    hand_acc.clone(),
                ))
                .with_series(Series::line(
                    "from the bond graph",
                    t.clone(),
                    graph_acc.clone(),
                )),
        ),
    ];
    let svg = opts.write_figure("fig11_single_ball.svg", &panels, 2, (620, 420));
    let json = opts.write_json(
        "fig11_single_ball.json",
        &json!({
            "elements": graph.n_elements(),
            "bonds": graph.n_bonds(),
            "states": derived.n_states(),
            "compile_us": compile_us,
            "duration_s": duration,
            "max_displacement_difference_um": max_diff(&hand_disp, &graph_disp),
            "max_acceleration_difference_m_s2": max_diff(&hand_acc, &graph_acc),
            "peak_acceleration_m_s2": peak(&hand_acc),
            "wall_hand_s": hand_wall,
            "wall_bond_graph_s": graph_wall,
        }),
    );
    println!(
        "wrote {}, {} and {}",
        dot.display(),
        svg.display(),
        json.display()
    );
}
