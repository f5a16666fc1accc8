//! Accuracy against cost of the bearing model's integrators: the faulty Table 1 bearing
//! (outer-race dent 2.7 × 1.0 mm at the bottom, 35 Hz, 110 N) simulated with each solver
//! and tolerance, its vertical housing acceleration at 76.8 kHz compared with a reference
//! (DOPRI5 at rtol 10⁻¹⁰ and absolute tolerances × 10⁻²).
//!
//! Errors are RMS differences in 2 ms windows relative to the reference's RMS in the window,
//! for the windows with a fault impact or the start-up's ringing (reference RMS above 10 %
//! of the largest window's); the quiet windows' absolute RMS difference is the noise floor.
//! The unloaded balls rattle, and their impacts are sensitive to small differences, so
//! trajectories drift apart over tens of milliseconds: the record starts at the rolling
//! start, identical for all, and spans 20 ms with the first passage of the dent near 8 ms
//! and the second near 16 ms. A second reference (rtol 10⁻¹¹, absolute tolerances × 10⁻³)
//! shows the reference's own error. Wall time is per simulated second, one core (this
//! machine's timings drift; criterion's `cargo bench --bench bearing` is the measurement).
//!
//! A second table shows what bounds the default solver's step: the same runs with the
//! traction curve's slope divided by 100 (a diagnostic, not a model — the slip modes'
//! stiffness removed). Where the step count does not change, accuracy binds; where it
//! falls, the slip modes' stability does.
//!
//! `cargo run --release --example bearing_solver_accuracy [-- --out DIR --quick]`

use std::time::Instant;

use machdiag::bearing::traction::{slide_to_roll, TractionLaw};
use machdiag::bearing::{simulate, BearingModel, BoundaryLubrication, SimulationOptions, Solver};
use machdiag::core::Scalar;
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::plot::{LinePlot, Panel, Series};
use machdiag::simulation::{BearingScenario, FaultSite, FaultSpec};
use serde_json::json;

/// Window length (s).
const WINDOW_S: f64 = 0.002;

struct Run {
    accel: Vec<f64>,
    seconds_per_second: f64,
    steps: usize,
    rejected: usize,
    evaluations: usize,
}

/// Eq. 13's curve at a hundredth of the slide-to-roll ratio: the same peak traction at 100
/// times the slip, so the slip modes are 100 times less stiff.
#[derive(Debug, Clone, Copy)]
struct SoftTraction;

impl TractionLaw for SoftTraction {
    fn coefficient<S: Scalar>(&self, u1: S, u2: S) -> S {
        let floor = BoundaryLubrication::default().min_rolling_speed;
        BoundaryLubrication::curve(slide_to_roll(u1, u2, floor) * 0.01)
    }
}

fn run<T: TractionLaw>(
    model: &BearingModel<T>,
    settle: f64,
    record: f64,
    options: SimulationOptions,
) -> Run {
    let options = SimulationOptions {
        duration_s: record,
        settle_s: settle,
        ..options
    };
    let start = Instant::now();
    let sim = simulate(model, &options, &mut ()).expect("simulation");
    let wall = start.elapsed().as_secs_f64();
    Run {
        accel: sim.channel("accel_v").expect("accel_v"),
        seconds_per_second: wall / (settle + record),
        steps: sim.stats.accepted_steps,
        rejected: sim.stats.rejected_steps,
        evaluations: sim.stats.rhs_evaluations,
    }
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for x in v {
        sum += x * x;
        n += 1;
    }
    (sum / n.max(1) as f64).sqrt()
}

fn main() {
    let opts = ExampleOptions::from_args();
    // (Quick: up to the first dent passage.)
    let (settle, record) = if opts.quick { (0.0, 0.01) } else { (0.0, 0.02) };
    let model = BearingScenario {
        faults: vec![FaultSpec {
            site: FaultSite::Outer,
            width_mm: 2.7,
            depth_mm: 1.0,
            location_deg: 0.0,
        }],
        // The dissertation's cage-less model.
        cage: false,
        ..BearingScenario::default()
    }
    .model()
    .expect("model");
    let fs = SimulationOptions::default().fs;
    let reference = run(
        &model,
        settle,
        record,
        SimulationOptions {
            solver: Solver::Dopri5,
            rtol: 1e-10,
            atol_scale: 1e-2,
            ..SimulationOptions::default()
        },
    );
    let per_window = (WINDOW_S * fs).round() as usize;
    let windows: Vec<std::ops::Range<usize>> = (0..reference.accel.len() / per_window)
        .map(|w| w * per_window..(w + 1) * per_window)
        .collect();
    let window_rms: Vec<f64> = windows
        .iter()
        .map(|r| rms(reference.accel[r.clone()].iter().copied()))
        .collect();
    let loudest = window_rms.iter().copied().fold(0.0, f64::max);
    let configurations = [
        ("DOPRI5 (2nd reference)", Solver::Dopri5, 1e-11, 1e-3),
        ("DOPRI5", Solver::Dopri5, 1e-6, 1.0),
        ("DOPRI5", Solver::Dopri5, 1e-6, 10.0),
        ("SSPRK(4,3)", Solver::Ssprk43, 1e-6, 1.0),
        ("SSPRK(4,3)", Solver::Ssprk43, 1e-6, 3.0),
        ("SSPRK(4,3)", Solver::Ssprk43, 1e-6, 10.0),
        ("Lawson SSPRK(4,3)", Solver::LawsonSsprk43, 1e-6, 1.0),
        ("Lawson SSPRK(4,3)", Solver::LawsonSsprk43, 1e-6, 3.0),
        ("IMEX ARK3(2)4", Solver::Imex, 1e-6, 1.0),
        ("IMEX ARK3(2)4", Solver::Imex, 1e-6, 10.0),
    ];
    let mut rows = Vec::new();
    let mut results = Vec::new();
    let (mut cost, mut error) = (Vec::new(), Vec::new());
    for (name, solver, rtol, atol_scale) in configurations {
        let r = run(
            &model,
            settle,
            record,
            SimulationOptions {
                solver,
                rtol,
                atol_scale,
                ..SimulationOptions::default()
            },
        );
        let mut impact = Vec::new();
        let mut quiet = Vec::new();
        for (range, &w) in windows.iter().zip(&window_rms) {
            let diff = rms(range.clone().map(|i| r.accel[i] - reference.accel[i]));
            if w > 0.1 * loudest {
                impact.push(diff / w);
            } else {
                quiet.push(diff);
            }
        }
        let worst = impact.iter().copied().fold(0.0, f64::max);
        let best = impact.iter().copied().fold(f64::INFINITY, f64::min);
        let floor = quiet.iter().copied().fold(0.0, f64::max);
        rows.push(vec![
            name.to_string(),
            format!("{rtol:.0e}"),
            format!("{atol_scale}"),
            format!("{}", r.steps),
            format!("{}", r.rejected),
            format!("{:.2}", r.evaluations as f64 / r.steps.max(1) as f64),
            format!("{:.2} s", r.seconds_per_second),
            format!("{:.2}", 1.0 / r.seconds_per_second),
            format!("{:.3}–{:.3} %", 100.0 * best, 100.0 * worst),
            format!("{floor:.2e}"),
        ]);
        results.push(json!({
            "solver": name, "rtol": rtol, "atol_scale": atol_scale,
            "accepted_steps": r.steps, "rejected_steps": r.rejected,
            "rhs_evaluations": r.evaluations,
            "wall_s_per_simulated_s": r.seconds_per_second,
            "real_time_factor": 1.0 / r.seconds_per_second,
            "impact_window_relative_error": {"min": best, "max": worst, "all": impact},
            "quiet_window_rms_error_m_s2": floor,
        }));
        cost.push(r.seconds_per_second);
        error.push(100.0 * worst);
    }
    print_table(
        &[
            "solver",
            "rtol",
            "atol ×",
            "steps",
            "rejected",
            "evals/step",
            "wall per sim. s",
            "RTF",
            "impact windows",
            "quiet floor m/s²",
        ],
        &rows,
    );
    println!(
        "reference: DOPRI5 rtol 1e-10, atol × 1e-2, {:.1} s per simulated second; {} windows of {} ms, loudest {:.1} m/s² RMS",
        reference.seconds_per_second,
        windows.len(),
        WINDOW_S * 1e3,
        loudest
    );
    // What bounds the step: the slip modes' stiffness removed.
    let soft = BearingModel::with_traction(*model.geometry(), model.config().clone(), SoftTraction)
        .expect("model");
    let mut bound_rows = Vec::new();
    let mut bounds = Vec::new();
    for atol_scale in [1.0, 3.0, 10.0] {
        let options = SimulationOptions {
            solver: Solver::LawsonSsprk43,
            atol_scale,
            ..SimulationOptions::default()
        };
        let a = run(&model, settle, record, options.clone());
        let b = run(&soft, settle, record, options);
        bound_rows.push(vec![
            format!("{atol_scale}"),
            format!("{} / {}", a.steps, a.rejected),
            format!("{} / {}", b.steps, b.rejected),
            format!("{:.2}", a.evaluations as f64 / b.evaluations.max(1) as f64),
        ]);
        bounds.push(json!({"atol_scale": atol_scale,
            "model": {"steps": a.steps, "rejected": a.rejected, "rhs_evaluations": a.evaluations},
            "slope_over_100": {"steps": b.steps, "rejected": b.rejected, "rhs_evaluations": b.evaluations}}));
    }
    println!("\nLawson SSPRK(4,3), rtol 1e-6: what bounds the step");
    print_table(
        &[
            "atol ×",
            "steps / rejected",
            "traction slope ÷ 100: steps / rejected",
            "evaluations ratio",
        ],
        &bound_rows,
    );
    let plot = LinePlot::new(
        "bearing integrators: worst impact-window error against cost",
        "wall time per simulated second (s)",
        "worst impact-window error (%)",
    )
    .with_series(Series::points("solvers and tolerances", cost, error));
    let svg = opts.write_figure(
        "bearing_solver_accuracy.svg",
        &[Panel::Lines(plot)],
        1,
        (800, 500),
    );
    let json = opts.write_json(
        "bearing_solver_accuracy.json",
        &json!({
            "settle_s": settle, "record_s": record, "fs_hz": fs, "window_s": WINDOW_S,
            "reference": {"rtol": 1e-10, "atol_scale": 1e-2,
                "wall_s_per_simulated_s": reference.seconds_per_second},
            "loudest_window_rms_m_s2": loudest,
            "runs": results,
            "step_bound": bounds,
        }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
