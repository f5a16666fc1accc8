//! Figures 54–55 (Table 9): observability of the Table 8 motor's six states along a 1.2 s
//! free acceleration from rest, evaluated every 0.01 s, for the eight sensor sets of
//! Table 9. O is the complex-step Jacobian of the stacked Lie derivatives (orders 0–5,
//! Taylor mode); rows of order k are divided by ω_c^k (ω_c = 377 rad/s, the supply) and
//! the columns multiplied by the states' steady magnitudes before the SVD; the rank
//! tolerance is 1e-9 of σ_max. JSON: `times_s`, `cases` (each with `sensors`, `rank`,
//! `index`), `elapsed_s` for the whole analysis (all eight cases, in parallel).
//!
//! `cargo run --release --example fig54_55_sensor_configurations [-- --out DIR --quick]`

use machdiag::core::System;
use machdiag::example_support::ExampleOptions;
use machdiag::motor::InductionMotor;
use machdiag::observability::{
    sweep, AnalysisSettings, Differentiation, ObservabilityProblem, Scaling, Trajectory,
};
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

/// Table 9 (outputs: 0 i1, 1 i2, 2 i3, 3 ω, 4 θ).
pub const TABLE_9: [&[usize]; 8] = [
    &[0, 3],
    &[0, 4],
    &[0, 1, 2],
    &[0, 1, 2, 3],
    &[0, 4, 3],
    &[0, 1, 2, 4],
    &[0, 1, 4, 3],
    &[0, 1, 2, 4, 3],
];

fn main() {
    let opts = ExampleOptions::from_args();
    let step = if opts.quick { 0.05 } else { 0.01 };
    let motor = InductionMotor::table_8();
    let p = motor.default_params();
    let start = std::time::Instant::now();
    let trajectory = Trajectory::simulate(&motor, &p, &motor.initial_state(), 1.2, step).unwrap();
    let simulate_s = start.elapsed().as_secs_f64();
    // Steady magnitudes of the states (fluxes per turn, momentum, angle ~ π).
    let magnitudes = motor.state_magnitudes().unwrap().to_vec();
    let settings = AnalysisSettings {
        method: Differentiation::ComplexStep,
        tolerance: 1e-9,
        scaling: Scaling {
            characteristic_frequency: Some(std::f64::consts::TAU * 60.0),
            column_magnitudes: Some(magnitudes.clone()),
        },
    };
    let cases: Vec<(String, ObservabilityProblem)> = TABLE_9
        .iter()
        .enumerate()
        .map(|(k, s)| {
            (
                format!("case {}", k + 1),
                ObservabilityProblem::new(&motor, s, &[]),
            )
        })
        .collect();
    let report = sweep(&motor, &p, &trajectory, &cases, &settings).unwrap();
    let raw = sweep(
        &motor,
        &p,
        &trajectory,
        &cases,
        &AnalysisSettings {
            scaling: Scaling::default(),
            ..settings.clone()
        },
    )
    .unwrap();
    // Without a position sensor θ cannot be observable (it enters neither f, for equal bars,
    // nor h): the same cases with θ left out of the unknowns.
    let without_theta: Vec<(String, ObservabilityProblem)> = cases
        .iter()
        .filter(|(_, q)| !q.outputs.contains(&4))
        .map(|(n, q)| (format!("{n} (no θ)"), q.clone().without_states(&[5])))
        .collect();
    let five = sweep(
        &motor,
        &p,
        &trajectory,
        &without_theta,
        &AnalysisSettings {
            scaling: Scaling {
                characteristic_frequency: Some(std::f64::consts::TAU * 60.0),
                column_magnitudes: Some(magnitudes[..5].to_vec()),
            },
            ..settings.clone()
        },
    )
    .unwrap();
    println!("{}", report.table(&[0.1, 0.5, 1.2]));
    println!("{}", five.table(&[0.1, 0.5, 1.2]));
    println!(
        "trajectory {simulate_s:.4} s; scaled analysis of all 8 cases {:.4} s, raw {:.4} s ({} points each)",
        report.elapsed_s,
        raw.elapsed_s,
        report.times_s.len()
    );
    let mut rank_plot = LinePlot::new("numerical rank (tolerance 1e-9)", "time (s)", "rank");
    let mut index_plot = LinePlot::new(
        "observability index σmax/σmin (scaled)",
        "time (s)",
        "log10 index",
    );
    for c in &report.cases {
        let label = format!("{}: {}", c.name, c.sensors.join(","));
        rank_plot = rank_plot.with_series(Series::line(
            label.clone(),
            report.times_s.clone(),
            c.rank.iter().map(|&r| r as f64).collect(),
        ));
        index_plot = index_plot.with_series(Series::line(
            label,
            report.times_s.clone(),
            c.index.iter().map(|v| v.min(1e300).log10()).collect(),
        ));
    }
    let svg = opts.write_figure(
        "fig54_55_sensor_configurations.svg",
        &[Panel::Lines(rank_plot), Panel::Lines(index_plot)],
        2,
        (760, 480),
    );
    let json = opts.write_json(
        "fig54_55_sensor_configurations.json",
        &json!({
            "times_s": report.times_s,
            "states": motor.state_names(),
            "scaling": { "characteristic_frequency_rad_s": std::f64::consts::TAU * 60.0, "column_magnitudes": magnitudes },
            "tolerance": settings.tolerance,
            "cases": report.cases,
            "raw_cases": raw.cases,
            "cases_without_theta": five.cases,
            "elapsed_s": report.elapsed_s,
            "raw_elapsed_s": raw.elapsed_s,
            "trajectory_s": simulate_s,
        }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
