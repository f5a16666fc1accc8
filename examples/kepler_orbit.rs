//! The integrators on a problem with an exact solution: a Kepler orbit (eccentricity 0.6)
//! integrated by DOPRI5 at three tolerances, sampled at 100 Hz by dense output, compared
//! with the solution of Kepler's equation, and its two invariants (energy, angular
//! momentum). RK4 with a fixed step for comparison.
//!
//! `cargo run --release --example kepler_orbit [-- --out DIR --quick]`

use machdiag::core::integrate::{
    Dopri5, Dopri5Options, FnOde, Ode, Rk4, SampleGrid, StateRecorder,
};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

const E: f64 = 0.6;

fn kepler() -> impl Ode {
    FnOde::new(4, |_t, x: &[f64], dx: &mut [f64]| {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let r3 = r2 * r2.sqrt();
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = -x[0] / r3;
        dx[3] = -x[1] / r3;
    })
}

/// Exact position from Kepler's equation M = E − e sin E (a = 1, μ = 1, period 2π).
fn exact(t: f64) -> [f64; 2] {
    let mut ea = std::f64::consts::PI;
    for _ in 0..60 {
        ea -= (ea - E * ea.sin() - t) / (1.0 - E * ea.cos());
    }
    [ea.cos() - E, (1.0 - E * E).sqrt() * ea.sin()]
}

fn energy(x: &[f64]) -> f64 {
    0.5 * (x[2] * x[2] + x[3] * x[3]) - 1.0 / x[0].hypot(x[1])
}

fn main() {
    let opts = ExampleOptions::from_args();
    let orbits = if opts.quick { 1.0 } else { 10.0 };
    let t_end = orbits * 2.0 * std::f64::consts::PI;
    let fs = 100.0;
    let n = (t_end * fs).floor() as usize + 1;
    let grid = SampleGrid::uniform(0.0, fs, n).expect("valid grid");
    let x0 = [1.0 - E, 0.0, 0.0, ((1.0 + E) / (1.0 - E)).sqrt()];
    let (e0, l0) = (energy(&x0), x0[0] * x0[3] - x0[1] * x0[2]);

    let mut rows = Vec::new();
    let mut results = Vec::new();
    let mut error_series = Vec::new();
    let mut orbit = None;
    let mut run = |name: String, rec: StateRecorder, steps: usize, evals: usize| {
        let mut worst: f64 = 0.0;
        let mut drift: f64 = 0.0;
        let mut errors = Vec::with_capacity(n);
        for (i, &t) in rec.times().iter().enumerate() {
            let s = rec.state(i);
            let q = exact(t);
            let err = (s[0] - q[0]).hypot(s[1] - q[1]);
            worst = worst.max(err);
            errors.push(err.max(1e-16).log10());
            drift = drift
                .max((energy(s) - e0).abs())
                .max((s[0] * s[3] - s[1] * s[2] - l0).abs());
        }
        rows.push(vec![
            name.clone(),
            steps.to_string(),
            evals.to_string(),
            format!("{worst:.2e}"),
            format!("{drift:.2e}"),
        ]);
        results.push(
            json!({"method": name, "steps": steps, "rhs_evaluations": evals,
            "max_position_error": worst, "max_invariant_drift": drift}),
        );
        error_series.push(Series::line(name, rec.times().to_vec(), errors));
        if orbit.is_none() {
            orbit = Some((rec.component(0), rec.component(1)));
        }
    };
    for rtol in [1e-6, 1e-9, 1e-12] {
        let options = Dopri5Options::default()
            .with_rtol(rtol)
            .unwrap()
            .with_atol(rtol * 1e-2)
            .unwrap();
        let mut rec = StateRecorder::with_capacity(4, n);
        let mut x = x0;
        let out = Dopri5::new(options)
            .integrate(&mut kepler(), 0.0, &mut x, t_end, &grid, &mut rec)
            .expect("integration succeeds");
        run(
            format!("DOPRI5 rtol {rtol:.0e}"),
            rec,
            out.stats.accepted_steps,
            out.stats.rhs_evaluations,
        );
    }
    let mut rec = StateRecorder::with_capacity(4, n);
    let mut x = x0;
    let out = Rk4::new(1e-3)
        .unwrap()
        .integrate(&mut kepler(), 0.0, &mut x, t_end, &grid, &mut rec)
        .expect("integration succeeds");
    run(
        "RK4 h = 1e-3".into(),
        rec,
        out.stats.accepted_steps,
        out.stats.rhs_evaluations,
    );

    print_table(
        &["method", "steps", "f evals", "max |Δq|", "invariant drift"],
        &rows,
    );
    let (ox, oy) = orbit.expect("at least one run");
    let mut err_plot = LinePlot::new(
        "Position error against Kepler's equation",
        "t",
        "log10 |Δq|",
    );
    for s in error_series {
        err_plot = err_plot.with_series(s);
    }
    let svg = opts.write_figure(
        "kepler_orbit.svg",
        &[
            Panel::Lines(
                LinePlot::new(format!("Orbit, e = {E}"), "q_x", "q_y")
                    .with_series(Series::line("", ox, oy)),
            ),
            Panel::Lines(err_plot),
        ],
        2,
        (560, 420),
    );
    let json = opts.write_json(
        "kepler_orbit.json",
        &json!({"eccentricity": E, "orbits": orbits, "sampling_hz": fs, "samples": n, "runs": results}),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
