//! Figures 64–65: dynamic process noise. The Table 8 motor's phase-1 stator resistance
//! steps 2.1 → 5 Ω at 1.5 s and 5 → 3.5 Ω at 3.0 s; the EKF tracks it (the `Augmented`
//! LumpedRotor with R_s1) from {i₁, i₂, i₃, ω} at 5 kHz with the parameter's process
//! noise Q = ε̄^γ Q₀ (ε̄ the smoothed validation index, bounded to [0.1, 1e4]) for
//! γ = 0 (static), 2 and 3. JSON: per γ, the time to within 5 % of each new value, the
//! overshoot, the RMSE over the run and the mean validation index.
//!
//! `cargo run --release --example fig64_65_dynamic_process_noise [-- --out DIR --quick]`

use machdiag::core::{Augmented, System};
use machdiag::ekf::{
    ContinuousDiscreteEkf, DynamicNoise, Experiment, ParameterChange, Propagation,
};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::motor::{InductionMotor, LumpedRotor};
use machdiag::plot::{LinePlot, Panel, Series};
use nalgebra::{DMatrix, DVector};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let fs = if opts.quick { 2_000.0 } else { 5_000.0 };
    let duration = 4.5;
    let motor = InductionMotor::table_8();
    let lumped = LumpedRotor::new(&motor);
    let p0 = lumped.default_params();
    let rs = 0;
    let changes = [
        ParameterChange::Step {
            param: rs,
            at_s: 1.5,
            value: 5.0,
        },
        ParameterChange::Step {
            param: rs,
            at_s: 3.0,
            value: 3.5,
        },
    ];
    let n = (duration * fs) as usize;
    let noise = [0.05, 0.05, 0.05, 0.5, 0.0, 0.0];
    let experiment = Experiment::simulate(
        &lumped,
        &p0,
        &changes,
        &lumped.initial_state(),
        fs,
        n,
        &noise,
        5,
    )
    .unwrap();
    let aug = Augmented::new(lumped, &[rs]).unwrap();
    let pa = aug.split_params(&p0).unwrap();
    let truth: Vec<f64> = experiment.params.iter().map(|p| p[rs]).collect();
    let mut est_plot =
        LinePlot::new("R_s1 estimate", "time (s)", "R_s1 (Ω)").with_series(Series::line(
            "truth",
            experiment.times.iter().step_by(5).copied().collect(),
            truth.iter().step_by(5).copied().collect(),
        ));
    let mut index_plot = LinePlot::new("validation index (posterior)", "time (s)", "log10 ε");
    let mut rows = Vec::new();
    let mut out = Vec::new();
    for gamma in [0.0, 2.0, 3.0] {
        let mut f = ContinuousDiscreteEkf::new(
            &aug,
            &pa,
            0.0,
            &[0.0, 0.0, 0.0, 0.0, 4.2, 0.0, 2.1],
            DMatrix::from_diagonal(&DVector::from_vec(vec![
                1e-4, 1e-4, 1e-4, 1e-4, 1.0, 1.0, 0.01,
            ])),
            DMatrix::from_diagonal(&DVector::from_vec(vec![
                1e-6, 1e-6, 1e-6, 1e-6, 1e-2, 1e-6, 1e-2,
            ])),
            DMatrix::from_diagonal(&DVector::from_vec(vec![
                0.0025, 0.0025, 0.0025, 0.25, 1.0, 1.0,
            ])),
        )
        .unwrap()
        .with_propagation(Propagation::FrozenJacobian { substeps: 1 })
        .unwrap()
        .with_dynamic_noise(DynamicNoise {
            gamma: vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, gamma],
            smoothing: 0.05,
            bounds: (0.1, 1e4),
        })
        .unwrap();
        let mut est = Vec::with_capacity(n);
        let mut index = Vec::with_capacity(n);
        for (t, y) in experiment.times.iter().zip(&experiment.measurements) {
            let r = f
                .step(
                    *t,
                    &[Some(y[0]), Some(y[1]), Some(y[2]), Some(y[3]), None, None],
                )
                .unwrap();
            est.push(f.state()[6]);
            index.push(r.posterior_index);
        }
        let settle = |at: f64, level: f64| {
            let i0 = experiment.times.iter().position(|t| *t >= at).unwrap();
            // The first time after which the estimate stays within 5 % until the next change.
            let end = experiment
                .times
                .iter()
                .position(|t| *t >= at + 1.5)
                .unwrap_or(n);
            let last_out = (i0..end)
                .rev()
                .find(|&i| (est[i] - level).abs() > 0.05 * level);
            last_out.map_or(0.0, |i| experiment.times[i] - at)
        };
        let overshoot = |at: f64, level: f64, from: f64| {
            let idx =
                (0..n).filter(|&i| experiment.times[i] >= at && experiment.times[i] < at + 1.5);
            let beyond = idx
                .map(|i| (est[i] - level) * (level - from).signum())
                .fold(0.0, f64::max);
            beyond / (level - from).abs()
        };
        let rmse = (est
            .iter()
            .zip(&truth)
            .map(|(e, t)| (e - t).powi(2))
            .sum::<f64>()
            / n as f64)
            .sqrt();
        let mean_index = index.iter().sum::<f64>() / n as f64;
        let (s1, s2) = (settle(1.5, 5.0), settle(3.0, 3.5));
        let (o1, o2) = (overshoot(1.5, 5.0, 2.1), overshoot(3.0, 3.5, 5.0));
        rows.push(vec![
            format!("{gamma}"),
            format!("{s1:.3} / {s2:.3}"),
            format!("{:.1}% / {:.1}%", 100.0 * o1, 100.0 * o2),
            format!("{rmse:.4}"),
            format!("{mean_index:.3}"),
        ]);
        out.push(json!({ "gamma": gamma, "time_to_within_5_percent_s": [s1, s2],
            "overshoot_fraction": [o1, o2], "rmse_ohm": rmse, "mean_validation_index": mean_index }));
        let t: Vec<f64> = experiment.times.iter().step_by(5).copied().collect();
        est_plot = est_plot.with_series(Series::line(
            format!("γ = {gamma}"),
            t.clone(),
            est.iter().step_by(5).copied().collect(),
        ));
        index_plot = index_plot.with_series(Series::line(
            format!("γ = {gamma}"),
            t,
            index
                .iter()
                .step_by(5)
                .map(|v| v.max(1e-12).log10())
                .collect(),
        ));
    }
    print_table(
        &[
            "γ",
            "settling (s) 1st / 2nd step",
            "overshoot",
            "RMSE (Ω)",
            "mean index",
        ],
        &rows,
    );
    let svg = opts.write_figure(
        "fig64_65_dynamic_process_noise.svg",
        &[Panel::Lines(est_plot), Panel::Lines(index_plot)],
        2,
        (760, 460),
    );
    let json = opts.write_json(
        "fig64_65_dynamic_process_noise.json",
        &json!({ "sampling_hz": fs, "steps_ohm": [2.1, 5.0, 3.5], "cases": out }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
