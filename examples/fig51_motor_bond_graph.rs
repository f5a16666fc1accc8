//! Figure 51: the squirrel-cage induction motor as a vector bond graph. The engine derives
//! the state equations from the graph (stator windings, winding gyrators, magnetic
//! resistances, Clarke transformer, air-gap C field, rotor bars on a modulated transformer,
//! motional gyrator, shaft), prints its causality and algebraic loops, writes the derived
//! equations (text and LaTeX) and the graph (Graphviz DOT), and simulates the Table 8
//! start-up with the derived system beside the hand-written model.
//!
//! `cargo run --release --example fig51_motor_bond_graph [-- --out DIR --quick]`

use std::time::Instant;

use machdiag::core::integrate::{Dopri5, Dopri5Options, OutputRecorder, SampleGrid, SystemOde};
use machdiag::core::System;
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::motor::InductionMotor;
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn simulate<S: System>(sys: &S, duration: f64, fs: f64) -> (Vec<f64>, Vec<Vec<f64>>, f64) {
    let p = sys.default_params();
    let n = (duration * fs) as usize + 1;
    let grid = SampleGrid::uniform(0.0, fs, n).unwrap();
    let mut rec = OutputRecorder::new(sys, &p, n).unwrap();
    let mut ode = SystemOde::new(sys, &p).unwrap();
    let mut x = sys.initial_state();
    let options = Dopri5Options::default()
        .with_rtol(1e-9)
        .unwrap()
        .with_atol(1e-11)
        .unwrap();
    let start = Instant::now();
    Dopri5::new(options)
        .integrate(&mut ode, 0.0, &mut x, duration, &grid, &mut rec)
        .unwrap();
    let wall = start.elapsed().as_secs_f64();
    let t = rec.times().to_vec();
    let y = (0..t.len()).map(|k| rec.output(k).to_vec()).collect();
    (t, y, wall)
}

fn main() {
    let opts = ExampleOptions::from_args();
    let motor = InductionMotor::table_8();
    let start = Instant::now();
    let graph = motor.bond_graph();
    let model = graph.compile().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2);
    });
    let compile_ms = start.elapsed().as_secs_f64() * 1e3;
    let (variables, steps) = model.statistics();
    println!(
        "fig. 51: {} elements, {} bonds; {variables} bond variables after the junction identities, {steps} schedule steps; compiled in {compile_ms:.2} ms",
        graph.n_elements(),
        graph.n_bonds()
    );
    print!("{}", model.causality().describe(model.graph()));
    let equations = model.equations();
    let text = equations.to_text();
    std::fs::write(opts.path("fig51_equations.txt"), &text).expect("write equations");
    std::fs::write(opts.path("fig51_equations.tex"), equations.to_latex()).expect("write LaTeX");
    std::fs::write(opts.path("fig51_motor.dot"), model.to_dot()).expect("write DOT");
    let mechanics = equations
        .states
        .iter()
        .find(|(name, _)| name == "p_J")
        .map(|(_, e)| e.to_string())
        .unwrap_or_default();
    println!("shaft: dp_J/dt = {mechanics}");
    println!(
        "wrote {} derived equations to {} (and .tex), the graph to {}",
        equations.states.len() + equations.outputs.len(),
        opts.path("fig51_equations.txt").display(),
        opts.path("fig51_motor.dot").display()
    );

    let duration = if opts.quick { 0.3 } else { 1.5 };
    let fs = 5_000.0;
    let (t, hand, hand_wall) = simulate(&motor, duration, fs);
    let (_, derived, derived_wall) = simulate(&model, duration, fs);
    let max_diff = |j: usize| {
        hand.iter()
            .zip(&derived)
            .fold(0.0_f64, |m, (a, b)| m.max((a[j] - b[j]).abs()))
    };
    let peak = |j: usize| hand.iter().fold(0.0_f64, |m, a| m.max(a[j].abs()));
    let rows = vec![
        vec![
            "i1 (A)".into(),
            format!("{:.3}", peak(0)),
            format!("{:.2e}", max_diff(0)),
        ],
        vec![
            "ω (rad/s)".into(),
            format!("{:.3}", peak(3)),
            format!("{:.2e}", max_diff(3)),
        ],
        vec![
            "T_e (N·m)".into(),
            format!("{:.3}", peak(5)),
            format!("{:.2e}", max_diff(5)),
        ],
    ];
    println!("\nstart-up over {duration} s, hand-written model vs bond graph (DOPRI5, rtol 1e-9):");
    print_table(&["output", "peak", "max |difference|"], &rows);
    println!(
        "wall time: hand-written {:.1} ms, bond graph {:.1} ms ({:.2}×)",
        hand_wall * 1e3,
        derived_wall * 1e3,
        derived_wall / hand_wall
    );
    let col = |y: &[Vec<f64>], j: usize| -> Vec<f64> { y.iter().map(|r| r[j]).collect() };
    let panels = vec![
        Panel::Lines(
            LinePlot::new("Speed during the start-up", "time (s)", "ω (rad/s)")
                .with_series(Series::line("hand-written model", t.clone(), col(&hand, 3)))
                .with_series(Series::line(
                    "from the bond graph",
                    t.clone(),
                    col(&derived, 3),
                )),
        ),
        Panel::Lines(
            LinePlot::new("Phase current i1", "time (s)", "current (A)")
                .with_series(Series::line("hand-written model", t.clone(), col(&hand, 0)))
                .with_series(Series::line(
                    "from the bond graph",
                    t.clone(),
                    col(&derived, 0),
                )),
        ),
    ];
    let svg = opts.write_figure("fig51_motor_bond_graph.svg", &panels, 2, (620, 420));
    let json = opts.write_json(
        "fig51_motor_bond_graph.json",
        &json!({
            "elements": graph.n_elements(),
            "bonds": graph.n_bonds(),
            "bond_variables": variables,
            "schedule_steps": steps,
            "algebraic_loop_tears": model.causality().algebraic_loops.iter().map(|l| l.tears).collect::<Vec<_>>(),
            "compile_ms": compile_ms,
            "duration_s": duration,
            "max_speed_difference_rad_s": max_diff(3),
            "max_current_difference_a": max_diff(0),
            "wall_hand_s": hand_wall,
            "wall_bond_graph_s": derived_wall,
        }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
