//! Figure 63: load torque estimation from the three phase currents alone, the motor's
//! parameters fixed (Table 8). The truth starts from rest without load; T_L steps to
//! 1 N·m at 1.5 s, ramps to 2 N·m over 2.5–3.0 s and drops to 0.5 N·m at 3.5 s. The EKF
//! estimates the six states and T_L (the `Augmented` LumpedRotor, T_L as a random walk)
//! from {i₁, i₂, i₃} at 5 kHz with 0.05 A noise, starting from x̂ = [0 0 0 0 4.2 0 | 0].
//! JSON: the estimate's error in the steady intervals and its time to follow each change.
//!
//! `cargo run --release --example fig63_load_estimation [-- --out DIR --quick]`

use machdiag::core::{Augmented, System};
use machdiag::ekf::{ContinuousDiscreteEkf, Experiment, ParameterChange, Propagation};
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
    let tl = 11;
    let changes = [
        ParameterChange::Step {
            param: tl,
            at_s: 1.5,
            value: 1.0,
        },
        ParameterChange::Ramp {
            param: tl,
            start_s: 2.5,
            end_s: 3.0,
            to: 2.0,
        },
        ParameterChange::Step {
            param: tl,
            at_s: 3.5,
            value: 0.5,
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
        3,
    )
    .unwrap();
    let aug = Augmented::new(lumped, &[tl]).unwrap();
    let pa = aug.split_params(&p0).unwrap();
    let mut f = ContinuousDiscreteEkf::new(
        &aug,
        &pa,
        0.0,
        &[0.0, 0.0, 0.0, 0.0, 4.2, 0.0, 0.0],
        DMatrix::from_diagonal(&DVector::from_vec(vec![
            1e-4, 1e-4, 1e-4, 1e-4, 1.0, 1.0, 1.0,
        ])),
        DMatrix::from_diagonal(&DVector::from_vec(vec![
            1e-6, 1e-6, 1e-6, 1e-6, 1e-2, 1e-6, 4.0,
        ])),
        DMatrix::from_diagonal(&DVector::from_vec(vec![
            0.0025, 0.0025, 0.0025, 1.0, 1.0, 1.0,
        ])),
    )
    .unwrap()
    .with_propagation(Propagation::FrozenJacobian { substeps: 1 })
    .unwrap();
    let mut estimate = Vec::with_capacity(n);
    let start = std::time::Instant::now();
    for (t, y) in experiment.times.iter().zip(&experiment.measurements) {
        f.step(*t, &[Some(y[0]), Some(y[1]), Some(y[2]), None, None, None])
            .unwrap();
        estimate.push(f.state()[6]);
    }
    let wall = start.elapsed().as_secs_f64();
    let truth: Vec<f64> = experiment.params.iter().map(|p| p[tl]).collect();
    // Steady intervals (after the start-up and each change has settled) and the time the
    // estimate needs to come within 10 % of each new level.
    let interval = |a: f64, b: f64| {
        let idx: Vec<usize> = (0..n)
            .filter(|&i| experiment.times[i] >= a && experiment.times[i] < b)
            .collect();
        let rmse = (idx
            .iter()
            .map(|&i| (estimate[i] - truth[i]).powi(2))
            .sum::<f64>()
            / idx.len() as f64)
            .sqrt();
        let bias = idx.iter().map(|&i| estimate[i] - truth[i]).sum::<f64>() / idx.len() as f64;
        (rmse, bias)
    };
    let follow = |at: f64, level: f64, from: f64| {
        let tol = 0.1 * (level - from).abs();
        experiment
            .times
            .iter()
            .zip(&estimate)
            .find(|(t, e)| **t >= at && (**e - level).abs() <= tol)
            .map(|(t, _)| t - at)
    };
    let mut rows = Vec::new();
    let mut intervals = Vec::new();
    for (a, b, level) in [
        (1.0, 1.5, 0.0),
        (2.0, 2.5, 1.0),
        (3.1, 3.5, 2.0),
        (4.0, 4.5, 0.5),
    ] {
        let (rmse, bias) = interval(a, b);
        rows.push(vec![
            format!("{a}–{b} s"),
            format!("{level}"),
            format!("{rmse:.4}"),
            format!("{bias:+.4}"),
        ]);
        intervals.push(
            json!({"from_s": a, "to_s": b, "load_nm": level, "rmse_nm": rmse, "bias_nm": bias}),
        );
    }
    print_table(
        &["interval", "T_L (N·m)", "RMSE (N·m)", "bias (N·m)"],
        &rows,
    );
    let follows = [
        ("step to 1 N·m at 1.5 s", follow(1.5, 1.0, 0.0)),
        ("ramp end 2 N·m at 3.0 s", follow(3.0, 2.0, 1.0)),
        ("drop to 0.5 N·m at 3.5 s", follow(3.5, 0.5, 2.0)),
    ];
    for (what, t) in &follows {
        println!(
            "{what}: within 10 % after {}",
            t.map_or("never".into(), |t| format!("{:.3} s", t))
        );
    }
    let t: Vec<f64> = experiment.times.iter().step_by(5).copied().collect();
    let plot = LinePlot::new(
        "load torque from three phase currents",
        "time (s)",
        "T_L (N·m)",
    )
    .with_series(Series::line(
        "truth",
        t.clone(),
        truth.iter().step_by(5).copied().collect(),
    ))
    .with_series(Series::line(
        "EKF estimate",
        t,
        estimate.iter().step_by(5).copied().collect(),
    ));
    let svg = opts.write_figure(
        "fig63_load_estimation.svg",
        &[Panel::Lines(plot)],
        1,
        (900, 500),
    );
    let json = opts.write_json(
        "fig63_load_estimation.json",
        &json!({ "sampling_hz": fs, "sensors": ["i1", "i2", "i3"], "intervals": intervals,
                 "time_to_within_10_percent_s": follows.iter().map(|(w, t)| json!({"change": w, "s": t})).collect::<Vec<_>>(),
                 "filter_wall_time_s": wall, "updates": n }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
