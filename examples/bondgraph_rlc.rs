//! A first bond graph: the series RLC circuit. Builds the graph, prints SCAP's causality,
//! the derived state equations (text and LaTeX) and writes the graph as Graphviz DOT with
//! its causal strokes; then simulates the step response of the derived `System` and
//! compares it with the closed-form solution of L q̈ + R q̇ + q/C = V.
//!
//! `cargo run --release --example bondgraph_rlc [-- --out DIR --quick]`

use machdiag::core::bond_graph::{BondGraph, Entry, Quantity};
use machdiag::core::integrate::{Dopri5, Dopri5Options, OutputRecorder, SampleGrid, SystemOde};
use machdiag::core::System;
use machdiag::example_support::ExampleOptions;
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    // Se(V) ─→ 1 ─→ R, C, I: one current through everything, the voltages add up.
    let mut g: BondGraph = BondGraph::new();
    let v = g.param("V", 1.0);
    let r = g.param("R", 2.0);
    let c = g.param("C", 0.5);
    let l = g.param("L", 0.25);
    let source = g.effort_source("Se", vec![Entry::param(v)]);
    let loop_junction = g.one();
    let resistor = g.resistor("R1", r);
    let capacitor = g.capacitor("C1", c);
    let inductor = g.inertia("L1", l);
    g.bond(source, loop_junction);
    g.bond(loop_junction, resistor);
    let bc = g.bond(loop_junction, capacitor);
    let bl = g.bond(loop_junction, inductor);
    g.sensor("i", bl, Quantity::Flow, 0);
    g.sensor("v_C", bc, Quantity::Effort, 0);
    let model = g.compile().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2);
    });
    print!("{}", model.causality().describe(model.graph()));
    let equations = model.equations();
    println!("\nDerived state equations:\n{}", equations.to_text());
    println!("LaTeX:\n{}", equations.to_latex());
    let dot_path = opts.path("bondgraph_rlc.dot");
    std::fs::write(&dot_path, model.to_dot()).expect("write DOT");
    println!("Graphviz: {} (dot -Tsvg)", dot_path.display());

    // Step response from rest.
    let p = model.default_params();
    let duration = if opts.quick { 3.0 } else { 6.0 };
    let fs = 200.0;
    let n = (duration * fs) as usize + 1;
    let grid = SampleGrid::uniform(0.0, fs, n).unwrap();
    let mut rec = OutputRecorder::new(&model, &p, n).unwrap();
    let mut ode = SystemOde::new(&model, &p).unwrap();
    let mut x = model.initial_state();
    let options = Dopri5Options::default()
        .with_rtol(1e-10)
        .unwrap()
        .with_atol(1e-12)
        .unwrap();
    let stats = Dopri5::new(options)
        .integrate(&mut ode, 0.0, &mut x, duration, &grid, &mut rec)
        .unwrap();
    // Closed form: roots s₁,₂ of L s² + R s + 1/C; i(t) = V (e^{s₁t} − e^{s₂t})/(L (s₁ − s₂)).
    let (vv, rr, cc, ll) = (p[0], p[1], p[2], p[3]);
    let disc = ((rr / ll).powi(2) - 4.0 / (ll * cc)).sqrt();
    let (s1, s2) = ((-rr / ll + disc) / 2.0, (-rr / ll - disc) / 2.0);
    let times = rec.times().to_vec();
    let exact: Vec<f64> = times
        .iter()
        .map(|&t| vv * ((s1 * t).exp() - (s2 * t).exp()) / (ll * (s1 - s2)))
        .collect();
    let current: Vec<f64> = (0..times.len()).map(|k| rec.output(k)[0]).collect();
    let max_error = current
        .iter()
        .zip(&exact)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    let peak = exact.iter().fold(0.0_f64, |m, v| m.max(*v));
    println!(
        "step response: {} steps, max |i − i_exact| = {max_error:.2e} A (peak {peak:.4} A)",
        stats.stats.accepted_steps
    );
    let panel = Panel::Lines(
        LinePlot::new(
            "Series RLC from its bond graph: step response",
            "time (s)",
            "current (A)",
        )
        .with_series(Series::line(
            "derived System (DOPRI5)",
            times.clone(),
            current.clone(),
        ))
        .with_series(Series::points(
            "closed form",
            times.iter().step_by(20).copied().collect(),
            exact.iter().step_by(20).copied().collect(),
        )),
    );
    let svg = opts.write_figure("bondgraph_rlc.svg", &[panel], 1, (720, 440));
    let json = opts.write_json(
        "bondgraph_rlc.json",
        &json!({
            "equations": equations.to_text(),
            "max_current_error_a": max_error,
            "peak_current_a": peak,
            "steps": stats.stats.accepted_steps,
        }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
