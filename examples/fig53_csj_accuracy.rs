//! Figure 53: the observability matrix of the Table 8 motor (Table 9 case 8 sensors, six
//! states, Lie derivatives of orders 0–5) along the 1.2 s start-up, its columns computed
//! three ways: complex step over the Taylor coefficients, forward-mode automatic
//! differentiation (dual numbers: exact, the "analytic" reference) and central differences
//! (relative step 1e-6). Singular values (scaled as in fig54_55) against time, the largest
//! relative error of each method's singular values and matrix entries against the dual
//! ones, and the time each method takes for the whole trajectory.
//!
//! `cargo run --release --example fig53_csj_accuracy [-- --out DIR --quick]`

use std::time::Instant;

use machdiag::core::System;
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::motor::InductionMotor;
use machdiag::observability::{
    observability_matrix, Analysis, Differentiation, ObservabilityProblem, Scaling, Trajectory,
};
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let step = if opts.quick { 0.05 } else { 0.01 };
    let motor = InductionMotor::table_8();
    let p = motor.default_params();
    let trajectory = Trajectory::simulate(&motor, &p, &motor.initial_state(), 1.2, step).unwrap();
    let problem = ObservabilityProblem::new(&motor, &[0, 1, 2, 4, 3], &[]);
    let scaling = Scaling {
        characteristic_frequency: Some(std::f64::consts::TAU * 60.0),
        column_magnitudes: Some(motor.state_magnitudes().unwrap().to_vec()),
    };
    let methods = [
        ("dual (exact AD)", Differentiation::Dual),
        ("complex step", Differentiation::ComplexStep),
        (
            "central difference",
            Differentiation::CentralDifference {
                relative_step: 1e-6,
            },
        ),
    ];
    let mut matrices = Vec::new();
    let mut timings = Vec::new();
    for (_, m) in methods {
        let start = Instant::now();
        let os: Vec<_> = trajectory
            .times
            .iter()
            .zip(&trajectory.states)
            .map(|(t, x)| observability_matrix(&motor, *t, x, &p, &problem, m).unwrap())
            .collect();
        timings.push(start.elapsed().as_secs_f64());
        matrices.push(os);
    }
    let sv =
        |o: &nalgebra::DMatrix<f64>| Analysis::new(o, 5, 1e-9, &scaling).unwrap().singular_values;
    let mut rows = Vec::new();
    let mut errors = Vec::new();
    let mut sv_plot = LinePlot::new(
        "singular values of the scaled O (complex step)",
        "time (s)",
        "log10 σ",
    );
    let mut err_plot = LinePlot::new(
        "largest relative error of the singular values against dual numbers",
        "time (s)",
        "log10 error",
    );
    let reference: Vec<Vec<f64>> = matrices[0].iter().map(sv).collect();
    for j in 0..6 {
        sv_plot = sv_plot.with_series(Series::line(
            format!("σ{}", j + 1),
            trajectory.times.clone(),
            matrices[1]
                .iter()
                .map(|o| sv(o)[j].max(1e-300).log10())
                .collect(),
        ));
    }
    for (k, (name, _)) in methods.iter().enumerate() {
        let (mut worst_sv, mut worst_entry) = (0.0f64, 0.0f64);
        let mut per_time = Vec::new();
        for (i, o) in matrices[k].iter().enumerate() {
            let s = sv(o);
            let e = s
                .iter()
                .zip(&reference[i])
                .map(|(a, b)| (a - b).abs() / b.abs().max(1e-300))
                .fold(0.0, f64::max);
            worst_sv = worst_sv.max(e);
            per_time.push(e);
            let r = &matrices[0][i];
            let scale = r.amax().max(1e-300);
            worst_entry = worst_entry.max((o - r).amax() / scale);
        }
        if k > 0 {
            err_plot = err_plot.with_series(Series::line(
                name.to_string(),
                trajectory.times.clone(),
                per_time.iter().map(|e| e.max(1e-17).log10()).collect(),
            ));
        }
        rows.push(vec![
            name.to_string(),
            format!("{:.3e}", worst_sv),
            format!("{:.3e}", worst_entry),
            format!("{:.4}", timings[k]),
        ]);
        errors.push(
            json!({ "method": name, "max_relative_singular_value_error": worst_sv,
            "max_entry_error_over_max_entry": worst_entry, "wall_time_s": timings[k] }),
        );
    }
    print_table(
        &["method", "σ error vs dual", "entry error / max", "time (s)"],
        &rows,
    );
    let svg = opts.write_figure(
        "fig53_csj_accuracy.svg",
        &[Panel::Lines(sv_plot), Panel::Lines(err_plot)],
        2,
        (760, 480),
    );
    let json = opts.write_json(
        "fig53_csj_accuracy.json",
        &json!({ "times": trajectory.times.len(), "step_s": step, "states": motor.state_names(),
                 "methods": errors,
                 "dissertation_hours": { "complex_step": 3.1, "analytic": 18.8 } }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
