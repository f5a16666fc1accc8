//! Figures 58–62: tuning fault parameters of the Table 8 motor with the continuous-discrete
//! EKF. The truth starts from rest with the Table 8 values, then degrades: R_s1 ×1.5 at
//! 1.1 s, R_r ×1.4 and R_br ×2 at 2.7 s. The filter estimates the six states and
//! [R_m1, R_s1, R_r, R_br] (the `Augmented` LumpedRotor) from {i₁, i₂, i₃, ω} and from
//! {i₁, ω}, starting from x̂ = [0 0 0 0 4.2 0] and parameters ≥ 50 % off
//! (R_m1 0.1, R_s1 1.0, R_r 0.4, R_br 0.004). Measurements at 10 kHz (quick: 5 kHz) with
//! noise 0.05 A and 0.5 rad/s, for 7 s. The observability crate checks identifiability
//! first.
//! JSON: per sensor set, truth and final estimate of each parameter and the relative
//! error, and the errors just before each degradation step.
//!
//! Broken-bar detection (`fig58_62_broken_bar.svg`, JSON key `broken_bar`): the truth is
//! the 34-bar cage with bar 1's resistance ×20 from 2 s; the filter is the lumped model
//! tuning R_r alone, from {i₁, i₂, i₃, ω} and from {i₁, i₂, i₃} (without ω). A broken bar
//! lowers the cage's mean conductance by (1 − 1/20)/34, so the lumped R_r it sees rises by
//! 34/33.05 − 1 = 2.9 %; detection compares the estimate's mean after the break with its
//! spread before it, and the shift with that 2.9 %.
//!
//! `cargo run --release --example fig58_62_parameter_tuning [-- --out DIR --quick]`

use machdiag::core::{Augmented, System};
use machdiag::ekf::{
    check_identifiability, ContinuousDiscreteEkf, Experiment, ParameterChange, Propagation,
};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::motor::{InductionMotor, LumpedRotor};
use machdiag::observability::Scaling;
use machdiag::plot::{LinePlot, Panel, Series};
use nalgebra::{DMatrix, DVector};
use serde_json::json;

const NAMES: [&str; 4] = ["R_m1", "R_s1", "R_r", "R_br"];

fn main() {
    let opts = ExampleOptions::from_args();
    let fs = if opts.quick { 5_000.0 } else { 10_000.0 };
    // 7 s: R_br, doubled at 2.7 s, needs about 3 s to settle (friction acts on the speed
    // only, slowly).
    let duration = 7.0;
    let motor = InductionMotor::table_8();
    let lumped = LumpedRotor::new(&motor);
    let p0 = lumped.default_params();
    let param_idx = [3usize, 0, 9, 10]; // R_m1, R_s1, R_r, R_br in LumpedRotor's vector
    let changes = [
        ParameterChange::Step {
            param: 0,
            at_s: 1.1,
            value: p0[0] * 1.5,
        },
        ParameterChange::Step {
            param: 9,
            at_s: 2.7,
            value: p0[9] * 1.4,
        },
        ParameterChange::Step {
            param: 10,
            at_s: 2.7,
            value: p0[10] * 2.0,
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
        11,
    )
    .unwrap();
    let aug = Augmented::new(lumped, &param_idx).unwrap();
    let pa = aug.split_params(&p0).unwrap();
    let initial_params = [0.1, 1.0, 0.4, 0.004];
    let mut panels = Vec::new();
    let mut out = Vec::new();
    let mut rows = Vec::new();
    for (label, sensors) in [
        ("i1,i2,i3,omega", vec![0usize, 1, 2, 3]),
        ("i1,omega", vec![0usize, 3]),
    ] {
        // Identifiability of the augmented set along the truth's start-up.
        let ss = motor.steady_state(&motor.default_params(), 0.0).unwrap();
        let mut mags = vec![
            ss.stator_flux.norm(),
            ss.stator_flux.norm(),
            ss.rotor_flux.norm(),
            ss.rotor_flux.norm(),
            4.2,
        ];
        mags.extend(param_idx.iter().map(|&j| p0[j]));
        let x_start = aug
            .augment_state(&aug.inner().initial_state(), &p0)
            .unwrap();
        let check = check_identifiability(
            &aug,
            &pa,
            &x_start,
            &sensors,
            &[5],
            1.2,
            0.1,
            Scaling {
                characteristic_frequency: Some(377.0),
                column_magnitudes: Some(mags),
            },
            1e-6,
            1e5,
        )
        .unwrap();
        if let Some(w) = check.warning() {
            println!("warning: {label}: {w}");
        }
        let (identifiable, median_index) = (check.identifiable, check.median_index);
        // The filter.
        let mut x0 = vec![0.0, 0.0, 0.0, 0.0, 4.2, 0.0];
        x0.extend_from_slice(&initial_params);
        let mut p0_diag = vec![1e-4, 1e-4, 1e-4, 1e-4, 1.0, 1.0];
        p0_diag.extend(
            initial_params
                .iter()
                .zip(param_idx)
                .map(|(e, j)| (e - p0[j]).powi(2).max(1e-8) * 4.0),
        );
        let mut q_diag = vec![1e-6, 1e-6, 1e-6, 1e-6, 1e-2, 1e-6];
        q_diag.extend(param_idx.iter().map(|&j| (0.05 * p0[j]).powi(2)));
        let mut r_diag: Vec<f64> = noise.iter().map(|s| (s * s).max(1e-6)).collect();
        for (k, v) in r_diag.iter_mut().enumerate() {
            if !sensors.contains(&k) {
                *v = 1.0;
            }
        }
        let mut filter = ContinuousDiscreteEkf::new(
            &aug,
            &pa,
            0.0,
            &x0,
            DMatrix::from_diagonal(&DVector::from_vec(p0_diag)),
            DMatrix::from_diagonal(&DVector::from_vec(q_diag)),
            DMatrix::from_diagonal(&DVector::from_vec(r_diag)),
        )
        .unwrap()
        .with_propagation(Propagation::FrozenJacobian { substeps: 1 })
        .unwrap();
        let start = std::time::Instant::now();
        let mut est: Vec<Vec<f64>> = Vec::with_capacity(n);
        let mut index = Vec::with_capacity(n);
        for (t, y) in experiment.times.iter().zip(&experiment.measurements) {
            let ym: Vec<Option<f64>> = (0..6).map(|c| sensors.contains(&c).then(|| y[c])).collect();
            let r = filter.step(*t, &ym).unwrap();
            index.push(r.posterior_index);
            est.push(filter.state()[6..].to_vec());
        }
        let wall = start.elapsed().as_secs_f64();
        let truth_at = |t: f64| -> Vec<f64> {
            let i = experiment
                .times
                .iter()
                .position(|s| *s >= t)
                .unwrap_or(n - 1);
            param_idx.iter().map(|&j| experiment.params[i][j]).collect()
        };
        let est_at = |t: f64| -> Vec<f64> {
            let i = experiment
                .times
                .iter()
                .position(|s| *s >= t)
                .unwrap_or(n - 1);
            est[i].clone()
        };
        let errors_at = |t: f64| -> Vec<f64> {
            truth_at(t)
                .iter()
                .zip(est_at(t))
                .map(|(a, b)| (b - a) / a)
                .collect()
        };
        let checkpoints = [1.05, 2.65, duration];
        for (j, name) in NAMES.iter().enumerate() {
            rows.push(vec![
                label.to_string(),
                name.to_string(),
                format!("{:.5}", truth_at(duration)[j]),
                format!("{:.5}", est_at(duration)[j]),
                checkpoints
                    .iter()
                    .map(|&t| format!("{:+.1}%", 100.0 * errors_at(t)[j]))
                    .collect::<Vec<_>>()
                    .join(" "),
            ]);
        }
        out.push(json!({
            "sensors": label,
            "identifiable": identifiable,
            "median_observability_index": median_index,
            "parameters": NAMES.iter().enumerate().map(|(j, name)| json!({
                "name": name, "truth": truth_at(duration)[j], "estimate": est_at(duration)[j],
                "relative_error": errors_at(duration)[j],
                "initial_estimate": initial_params[j],
            })).collect::<Vec<_>>(),
            "relative_errors_before_steps": checkpoints.iter().map(|&t| json!({"t_s": t, "errors": errors_at(t)})).collect::<Vec<_>>(),
            "filter_wall_time_s": wall,
            "updates": n,
        }));
        let t: Vec<f64> = experiment.times.iter().step_by(10).copied().collect();
        for (j, name) in NAMES.iter().enumerate() {
            let mut plot =
                LinePlot::new(format!("{name} from {label}"), "time (s)", name.to_string());
            plot = plot
                .with_series(Series::line(
                    "truth",
                    t.clone(),
                    experiment
                        .params
                        .iter()
                        .step_by(10)
                        .map(|p| p[param_idx[j]])
                        .collect(),
                ))
                .with_series(Series::line(
                    "estimate",
                    t.clone(),
                    est.iter().step_by(10).map(|e| e[j]).collect(),
                ));
            panels.push(Panel::Lines(plot));
        }
        panels.push(Panel::Lines(
            LinePlot::new(format!("validation index, {label}"), "time (s)", "log10 ε").with_series(
                Series::line(
                    "",
                    t.clone(),
                    index
                        .iter()
                        .step_by(10)
                        .map(|v| v.max(1e-12).log10())
                        .collect(),
                ),
            ),
        ));
    }
    print_table(
        &[
            "sensors",
            "parameter",
            "truth (7 s)",
            "estimate",
            "error at 1.05 / 2.65 / 7 s",
        ],
        &rows,
    );
    let svg = opts.write_figure("fig58_62_parameter_tuning.svg", &panels, 5, (420, 320));
    let (bar_panels, broken_bar) = broken_bar_detection(fs);
    opts.write_figure("fig58_62_broken_bar.svg", &bar_panels, 2, (560, 380));
    let json = opts.write_json(
        "fig58_62_parameter_tuning.json",
        &json!({ "sampling_hz": fs, "duration_s": duration, "sensor_sets": out, "broken_bar": broken_bar }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}

/// Broken-bar detection by tuning the lumped rotor resistance on a 34-bar truth.
fn broken_bar_detection(fs: f64) -> (Vec<Panel>, serde_json::Value) {
    let motor = InductionMotor::table_8();
    let p_full = motor.default_params();
    let bar = motor.layout().bar_resistance(0);
    let (break_s, duration) = (2.0, 4.0);
    let changes = [ParameterChange::Step {
        param: bar,
        at_s: break_s,
        value: p_full[bar] * 20.0,
    }];
    let n = (duration * fs) as usize;
    let noise = [0.05, 0.05, 0.05, 0.5, 0.0, 0.0];
    let truth = Experiment::simulate(
        &motor,
        &p_full,
        &changes,
        &motor.initial_state(),
        fs,
        n,
        &noise,
        23,
    )
    .unwrap();
    let lumped = LumpedRotor::new(&motor);
    let aug = Augmented::new(lumped, &[9]).unwrap();
    let p_lumped = aug.inner().default_params();
    let pa = aug.split_params(&p_lumped).unwrap();
    let r_r = p_lumped[9];
    let expected_shift = 34.0 / (33.0 + 1.0 / 20.0) - 1.0;
    let mut panels = Vec::new();
    let mut results = Vec::new();
    println!("\nbroken bar (bar 1 × 20 at {break_s} s), lumped R_r tuned alone:");
    for (label, sensors) in [
        ("i1,i2,i3,omega", vec![0usize, 1, 2, 3]),
        ("i1,i2,i3", vec![0usize, 1, 2]),
    ] {
        let x0 = [0.0, 0.0, 0.0, 0.0, 4.2, 0.0, r_r];
        let p0 = [1e-4, 1e-4, 1e-4, 1e-4, 1.0, 1.0, (0.1 * r_r).powi(2)];
        let q = [1e-6, 1e-6, 1e-6, 1e-6, 1e-2, 1e-6, (0.02 * r_r).powi(2)];
        let r: Vec<f64> = (0..6)
            .map(|k| {
                if sensors.contains(&k) {
                    (noise[k] * noise[k]).max(1e-6)
                } else {
                    1.0
                }
            })
            .collect();
        let mut filter = ContinuousDiscreteEkf::new(
            &aug,
            &pa,
            0.0,
            &x0,
            DMatrix::from_diagonal(&DVector::from_row_slice(&p0)),
            DMatrix::from_diagonal(&DVector::from_row_slice(&q)),
            DMatrix::from_diagonal(&DVector::from_vec(r)),
        )
        .unwrap()
        .with_propagation(Propagation::FrozenJacobian { substeps: 1 })
        .unwrap();
        let mut est = Vec::with_capacity(n);
        for (t, y) in truth.times.iter().zip(&truth.measurements) {
            let ym: Vec<Option<f64>> = (0..6).map(|c| sensors.contains(&c).then(|| y[c])).collect();
            filter.step(*t, &ym).unwrap();
            est.push(filter.state()[6]);
        }
        let window = |a: f64, b: f64| -> Vec<f64> {
            truth
                .times
                .iter()
                .zip(&est)
                .filter(|(t, _)| **t >= a && **t < b)
                .map(|(_, e)| *e)
                .collect()
        };
        let stats = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            let s = (v.iter().map(|e| (e - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
            (m, s)
        };
        let (before, spread) = stats(&window(1.5, break_s));
        let (after, _) = stats(&window(duration - 0.5, duration));
        let shift = after / before - 1.0;
        let score = (after - before) / spread.max(f64::MIN_POSITIVE);
        // A change is detected beyond 5 σ of the estimate's spread before the break; it reads
        // as a broken bar when the shift is within a factor 2 of the mean-conductance one.
        let detected = score.abs() > 5.0;
        let consistent = shift > 0.5 * expected_shift && shift < 2.0 * expected_shift;
        println!(
            "  {label:>15}: R_r before {before:.4} Ω (σ {spread:.1e}), after {after:.4} Ω: {:+.2} % (mean-conductance estimate {:+.2} %), {score:.1} σ → {}",
            100.0 * shift,
            100.0 * expected_shift,
            match (detected, consistent) {
                (true, true) => "change detected, as a broken bar",
                (true, false) => "change detected, not as a broken bar",
                _ => "no change detected",
            }
        );
        let t: Vec<f64> = truth.times.iter().step_by(10).copied().collect();
        panels.push(Panel::Lines(
            LinePlot::new(format!("lumped R_r from {label}"), "time (s)", "R_r (Ω)")
                .with_series(Series::line(
                    "estimate",
                    t.clone(),
                    est.iter().step_by(10).copied().collect(),
                ))
                .with_series(Series::line(
                    "mean-conductance equivalent",
                    vec![0.0, break_s, break_s, duration],
                    vec![
                        r_r,
                        r_r,
                        r_r * (1.0 + expected_shift),
                        r_r * (1.0 + expected_shift),
                    ],
                )),
        ));
        results.push(json!({
            "sensors": label, "before_ohm": before, "spread_before_ohm": spread,
            "after_ohm": after, "relative_shift": shift, "score_sigma": score, "change_detected": detected,
            "consistent_with_broken_bar": consistent,
        }));
    }
    (
        panels,
        json!({ "break_s": break_s, "bar_factor": 20.0, "expected_relative_shift": expected_shift, "sensor_sets": results }),
    )
}
