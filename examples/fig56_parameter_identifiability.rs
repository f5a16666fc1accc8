//! Figure 56: identifiability of fault parameters of the Table 8 motor with all sensors of
//! Table 9's case 8 (i₁, i₂, i₃, θ, ω): the observability index along the 1.2 s start-up
//! for the six states alone and with each of R_m1, R_s1, R_r (the whole cage), R_br and
//! T_L augmented (LumpedRotor's parameter set). Scaling as in fig54_55 (rows by 377^k,
//! columns by the unknowns' magnitudes: the states' steady values, the parameters' nominal
//! values, 1 N·m for T_L).
//!
//! `cargo run --release --example fig56_parameter_identifiability [-- --out DIR --quick]`

use machdiag::core::System;
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::motor::{InductionMotor, LumpedRotor};
use machdiag::observability::{
    sweep, AnalysisSettings, Differentiation, ObservabilityProblem, Scaling, Trajectory,
};
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let step = if opts.quick { 0.05 } else { 0.01 };
    let motor = InductionMotor::table_8();
    let lumped = LumpedRotor::new(&motor);
    let p = lumped.default_params();
    let trajectory = Trajectory::simulate(&lumped, &p, &lumped.initial_state(), 1.2, step).unwrap();
    let state_mag = motor.state_magnitudes().unwrap();
    let names = lumped.param_names();
    let index_of = |n: &str| names.iter().position(|x| x == n).unwrap();
    let sensors = [0usize, 1, 2, 4, 3];
    let mut cases = vec![("states only".to_string(), Vec::<usize>::new())];
    for n in ["R_m1", "R_s1", "R_r", "R_br", "T_L"] {
        cases.push((n.to_string(), vec![index_of(n)]));
    }
    let mut results = Vec::new();
    let mut plot = LinePlot::new(
        "observability index with one parameter augmented (case 8 sensors)",
        "time (s)",
        "log10 index",
    );
    let mut rows = Vec::new();
    let mut elapsed = 0.0;
    for (name, params) in &cases {
        let mut mags = state_mag.to_vec();
        for &j in params {
            mags.push(if names[j] == "T_L" { 1.0 } else { p[j].abs() });
        }
        let settings = AnalysisSettings {
            method: Differentiation::ComplexStep,
            tolerance: 1e-9,
            scaling: Scaling {
                characteristic_frequency: Some(std::f64::consts::TAU * 60.0),
                column_magnitudes: Some(mags),
            },
        };
        let problem = ObservabilityProblem::new(&lumped, &sensors, params);
        let raw = sweep(
            &lumped,
            &p,
            &trajectory,
            &[(name.clone(), problem.clone())],
            &AnalysisSettings {
                scaling: Scaling::default(),
                ..settings.clone()
            },
        )
        .unwrap();
        let raw_median = {
            let mut v = raw.cases[0].index.clone();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let report = sweep(
            &lumped,
            &p,
            &trajectory,
            &[(name.clone(), problem)],
            &settings,
        )
        .unwrap();
        elapsed += report.elapsed_s;
        let c = &report.cases[0];
        let median = {
            let mut v = c.index.clone();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let steady: Vec<f64> = report
            .times_s
            .iter()
            .zip(&c.index)
            .filter(|(t, _)| **t >= 0.9)
            .map(|(_, i)| *i)
            .collect();
        let steady_mean_log = steady.iter().map(|v| v.log10()).sum::<f64>() / steady.len() as f64;
        rows.push(vec![
            name.clone(),
            format!(
                "{}-{}",
                c.rank.iter().min().unwrap(),
                c.rank.iter().max().unwrap()
            ),
            format!("{median:.3e}"),
            format!("{:.3e}", 10f64.powf(steady_mean_log)),
            format!("{raw_median:.3e}"),
        ]);
        plot = plot.with_series(Series::line(
            name.clone(),
            report.times_s.clone(),
            c.index.iter().map(|v| v.min(1e300).log10()).collect(),
        ));
        results.push(json!({
            "case": name, "params": c.params, "rank": c.rank, "index": c.index,
            "median_index": median, "steady_geometric_mean_index": 10f64.powf(steady_mean_log),
            "raw_median_index": raw_median, "raw_index": raw.cases[0].index,
        }));
    }
    print_table(
        &[
            "augmented",
            "rank",
            "median index",
            "index t ≥ 0.9 s",
            "raw median index",
        ],
        &rows,
    );
    let svg = opts.write_figure(
        "fig56_parameter_identifiability.svg",
        &[Panel::Lines(plot)],
        1,
        (900, 520),
    );
    let json = opts.write_json(
        "fig56_parameter_identifiability.json",
        &json!({ "times_s": trajectory.times, "sensors": ["i1", "i2", "i3", "theta", "omega"],
                 "cases": results, "elapsed_s": elapsed }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
