//! Figure 52: free acceleration of the Table 8 motor (Marathon 0.5 HP, 2 poles, 34 bars;
//! 167 V peak per phase, 60 Hz) from rest: phase current and speed against time, and the
//! torque–speed curve of the acceleration beside the steady-state (phasor) curve. The
//! dissertation measured 3501 rpm at no load.
//!
//! `cargo run --release --example fig52_startup [-- --out DIR --quick]`

use machdiag::core::System;
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::motor::InductionMotor;
use machdiag::motor_study::startup;
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

const RPM: f64 = 60.0 / std::f64::consts::TAU;

fn main() {
    let opts = ExampleOptions::from_args();
    let duration = if opts.quick { 1.5 } else { 3.0 };
    let motor = InductionMotor::table_8();
    let p = motor.default_params();
    let fs = 10_000.0;
    let start = std::time::Instant::now();
    let run = startup(duration, fs, &[]).unwrap();
    let wall = start.elapsed().as_secs_f64();
    let t: Vec<f64> = run.times.clone();
    let col = |j: usize| -> Vec<f64> { run.outputs[j].clone() };
    let (i1, speed, torque) = (col(0), col(3), col(5));
    // The final speed: the mean over the last 0.1 s (the slip ripple is tiny at no load).
    let tail = (0.1 * fs) as usize;
    let final_speed = speed[speed.len() - tail..].iter().sum::<f64>() / tail as f64;
    let settling = t
        .iter()
        .zip(&speed)
        .filter(|(_, w)| (**w - final_speed).abs() > 0.01 * final_speed)
        .map(|(t, _)| *t)
        .fold(0.0, f64::max)
        + 1.0 / fs;
    let peak_current = i1.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let steady = motor.steady_state(&p, 0.0).unwrap();
    let steady_current = steady.phase_current_peak_a;
    // Steady-state torque–speed curve from the phasor solution.
    let sync = std::f64::consts::TAU * 60.0;
    let curve_w: Vec<f64> = (0..=200).map(|k| sync * k as f64 / 200.0).collect();
    let curve_t: Vec<f64> = curve_w
        .iter()
        .map(|&w| motor.phasor_solution(w, &p).unwrap().torque_nm)
        .collect();
    print_table(
        &["quantity", "simulated", "dissertation / reference"],
        &[
            vec![
                "no-load speed (rpm)".into(),
                format!("{:.1}", final_speed * RPM),
                "3501 measured".into(),
            ],
            vec![
                "phasor steady speed (rpm)".into(),
                format!("{:.1}", steady.speed_rad_s * RPM),
                "same equations, steady state".into(),
            ],
            vec![
                "settling time to 1 % (s)".into(),
                format!("{settling:.3}"),
                "fig. 52: about 1 s".into(),
            ],
            vec![
                "peak phase current (A)".into(),
                format!("{peak_current:.2}"),
                format!("steady {steady_current:.2} A peak"),
            ],
        ],
    );
    let panels = vec![
        Panel::Lines(
            LinePlot::new(
                "phase current i₁ during start-up",
                "time (s)",
                "current (A)",
            )
            .with_series(Series::line("", t.clone(), i1.clone())),
        ),
        Panel::Lines(
            LinePlot::new("speed during start-up", "time (s)", "speed (rpm)")
                .with_series(Series::line(
                    "simulated",
                    t.clone(),
                    speed.iter().map(|w| w * RPM).collect(),
                ))
                .with_series(Series::line(
                    "3501 rpm measured (no load)",
                    vec![0.0, duration],
                    vec![3501.0, 3501.0],
                )),
        ),
        Panel::Lines(
            LinePlot::new("torque against speed", "speed (rpm)", "torque (N·m)")
                .with_series(Series::line(
                    "free acceleration",
                    speed.iter().map(|w| w * RPM).collect(),
                    torque.clone(),
                ))
                .with_series(Series::line(
                    "steady state (phasor)",
                    curve_w.iter().map(|w| w * RPM).collect(),
                    curve_t,
                )),
        ),
    ];
    let svg = opts.write_figure("fig52_startup.svg", &panels, 3, (620, 420));
    let json = opts.write_json(
        "fig52_startup.json",
        &json!({
            "duration_s": duration,
            "steady_speed_rpm": final_speed * RPM,
            "phasor_steady_speed_rpm": steady.speed_rad_s * RPM,
            "measured_speed_rpm": 3501.0,
            "settling_time_s": settling,
            "peak_phase_current_a": peak_current,
            "steady_phase_current_peak_a": steady_current,
            "steady_slip": steady.slip,
            "torque_max_nm": torque.iter().fold(f64::NEG_INFINITY, |a, v| a.max(*v)),
            "torque_min_nm": torque.iter().fold(f64::INFINITY, |a, v| a.min(*v)),
            "accepted_steps": run.stats.accepted_steps,
            "wall_time_s": wall,
        }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
