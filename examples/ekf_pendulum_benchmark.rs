//! A standard nonlinear benchmark for the EKF: a pendulum θ'' = −(g/l) sin θ (g/l = 9.81)
//! with a noisy angle sensor (σ = 0.05 rad) at 100 Hz, process noise of spectral density
//! 0.01 on the angular rate, 100 seeded Monte Carlo runs of 5 s from θ₀ = 1 rad. Reports the
//! RMSE of both states, the mean NEES (χ²₂: 2) and NIS (χ²₁: 1) with the consistency tests
//! of Bar-Shalom, Li & Kirubarajan (2001, §5.4) (`ekf::consistency`: each step's average over
//! the independent runs against its 95 % interval, and the grand mean against 3 standard
//! errors of the runs' own spread, which the autocorrelation within a run does not bias), and
//! the time per predict+update step; exits with status 1 when a test fails. Writes the first
//! run's data to
//! `pendulum_run0.csv` (t, true θ, true ω, measured θ) for the filterpy peer
//! `benches/peers/pendulum_filterpy.py`, which filters the same data with filterpy's
//! ExtendedKalmanFilter.
//!
//! `cargo run --release --example ekf_pendulum_benchmark [-- --out DIR --quick]`

use machdiag::core::{Scalar, System};
use machdiag::ekf::{monte_carlo_consistency, nees, ContinuousDiscreteEkf, Propagation};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::plot::{LinePlot, Panel, Series};
use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use serde_json::json;

struct Pendulum;

impl System for Pendulum {
    fn n_states(&self) -> usize {
        2
    }
    fn n_params(&self) -> usize {
        0
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn rhs<S: Scalar>(&self, _t: S, x: &[S], _p: &[S], dx: &mut [S]) {
        dx[0] = x[1];
        dx[1] = -x[0].sin() * 9.81;
    }
    fn output<S: Scalar>(&self, _t: S, x: &[S], _p: &[S], y: &mut [S]) {
        y[0] = x[0];
    }
    fn default_params(&self) -> Vec<f64> {
        vec![]
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![1.0, 0.0]
    }
}

/// Truth by RK4 substeps with the process noise added per substep (variance q h).
fn truth_step(x: &mut [f64; 2], dt: f64, q: f64, rng: &mut rand::rngs::StdRng) {
    let sub = 10;
    let h = dt / sub as f64;
    let f = |x: [f64; 2]| [x[1], -9.81 * x[0].sin()];
    for _ in 0..sub {
        let k1 = f(*x);
        let k2 = f([x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1]]);
        let k3 = f([x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1]]);
        let k4 = f([x[0] + h * k3[0], x[1] + h * k3[1]]);
        x[0] += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
        x[1] += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
        let w: f64 = StandardNormal.sample(rng);
        x[1] += (q * h).sqrt() * w;
    }
}

/// One run: squared errors of θ and ω, NEES and NIS at every step, seconds per step, the
/// data rows (t, θ, ω, measured θ) and the θ estimates.
type Run = (f64, f64, Vec<f64>, Vec<f64>, f64, Vec<[f64; 4]>, Vec<f64>);

fn main() {
    let opts = ExampleOptions::from_args();
    let runs = if opts.quick { 20 } else { 100 };
    let (dt, steps, q, sigma) = (0.01, 500, 0.01, 0.05);
    let results: Vec<Run> = (0..runs as u64)
        .into_par_iter()
        .map(|seed| {
            let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
            let mut x = [1.0, 0.0];
            let mut f = ContinuousDiscreteEkf::new(
                &Pendulum,
                &[],
                0.0,
                &[1.0, 0.0],
                DMatrix::identity(2, 2) * 1e-6,
                DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, q]),
                DMatrix::from_element(1, 1, sigma * sigma),
            )
            .unwrap()
            .with_propagation(Propagation::Rk4 { substeps: 4 })
            .unwrap();
            let (mut se0, mut se1) = (0.0, 0.0);
            let (mut s_nees, mut s_nis) = (Vec::new(), Vec::new());
            let mut rows = Vec::new();
            let mut est = Vec::new();
            let start = std::time::Instant::now();
            for k in 1..=steps {
                truth_step(&mut x, dt, q, &mut rng);
                let v: f64 = StandardNormal.sample(&mut rng);
                let y = x[0] + sigma * v;
                let r = f.step(k as f64 * dt, &[Some(y)]).unwrap();
                let e = f.state();
                se0 += (e[0] - x[0]).powi(2);
                se1 += (e[1] - x[1]).powi(2);
                s_nees.push(nees(&x, e, f.covariance()).unwrap());
                s_nis.push(r.nis);
                rows.push([k as f64 * dt, x[0], x[1], y]);
                est.push(e[0]);
            }
            let per_step = start.elapsed().as_secs_f64() / steps as f64;
            (se0, se1, s_nees, s_nis, per_step, rows, est)
        })
        .collect();
    let samples = (runs * steps) as f64;
    let rmse0 = (results.iter().map(|r| r.0).sum::<f64>() / samples).sqrt();
    let rmse1 = (results.iter().map(|r| r.1).sum::<f64>() / samples).sqrt();
    let per_step = results.iter().map(|r| r.4).sum::<f64>() / runs as f64;
    let nees_runs: Vec<Vec<f64>> = results.iter().map(|r| r.2.clone()).collect();
    let nis_runs: Vec<Vec<f64>> = results.iter().map(|r| r.3.clone()).collect();
    let nees_c = monte_carlo_consistency(&nees_runs, 2).expect("NEES runs");
    let nis_c = monte_carlo_consistency(&nis_runs, 1).expect("NIS runs");
    let verdict = |ok: bool| if ok { "consistent" } else { "INCONSISTENT" };
    let mut rows = vec![
        vec![
            "RMSE θ (rad)".into(),
            format!("{rmse0:.5}"),
            format!("sensor σ {sigma}"),
        ],
        vec!["RMSE ω (rad/s)".into(), format!("{rmse1:.5}"), "".into()],
    ];
    for (name, c) in [("NEES", &nees_c), ("NIS", &nis_c)] {
        rows.push(vec![
            format!("mean {name} (χ²{})", c.dof),
            format!("{:.4} ± {:.4}", c.mean, c.mean_standard_error),
            format!(
                "[{:.4}, {:.4}]: {}",
                c.mean_interval.0,
                c.mean_interval.1,
                verdict(c.is_consistent())
            ),
        ]);
        rows.push(vec![
            format!("steps with the {runs}-run {name} average inside"),
            format!("{:.1} %", 100.0 * c.fraction_inside),
            format!(
                "[{:.4}, {:.4}] at each step, ≈ 95 % expected",
                c.step_interval.0, c.step_interval.1
            ),
        ]);
    }
    rows.push(vec![
        "time per step".into(),
        format!("{:.2} µs", per_step * 1e6),
        "".into(),
    ]);
    print_table(&["quantity", "value", "reference"], &rows);
    let r0 = &results[0];
    let run0 = (
        (r0.0 / steps as f64).sqrt(),
        (r0.1 / steps as f64).sqrt(),
        r0.2.iter().sum::<f64>() / steps as f64,
        r0.3.iter().sum::<f64>() / steps as f64,
    );
    println!(
        "run 0 alone: RMSE θ {:.5}, ω {:.5}, mean NEES {:.4}, mean NIS {:.4} (the peer filters these data)",
        run0.0, run0.1, run0.2, run0.3
    );
    let csv = opts.path("pendulum_run0.csv");
    let mut text = String::from("t,theta,omega,theta_measured\n");
    for r in &results[0].5 {
        text.push_str(&format!(
            "{:.4},{:.17e},{:.17e},{:.17e}\n",
            r[0], r[1], r[2], r[3]
        ));
    }
    std::fs::write(&csv, text).expect("csv");
    let t: Vec<f64> = results[0].5.iter().map(|r| r[0]).collect();
    let plot = LinePlot::new("pendulum angle, run 0", "time (s)", "θ (rad)")
        .with_series(Series::points(
            "measured",
            t.clone(),
            results[0].5.iter().map(|r| r[3]).collect(),
        ))
        .with_series(Series::line(
            "truth",
            t.clone(),
            results[0].5.iter().map(|r| r[1]).collect(),
        ))
        .with_series(Series::line("EKF", t, results[0].6.clone()));
    let svg = opts.write_figure(
        "ekf_pendulum_benchmark.svg",
        &[Panel::Lines(plot)],
        1,
        (900, 480),
    );
    let json = opts.write_json(
        "ekf_pendulum_benchmark.json",
        &json!({ "runs": runs, "steps": steps, "rmse_theta": rmse0, "rmse_omega": rmse1,
                 "mean_nees": nees_c.mean, "nees_standard_error": nees_c.mean_standard_error,
                 "nees_interval": [nees_c.mean_interval.0, nees_c.mean_interval.1],
                 "nees_steps_inside": nees_c.fraction_inside,
                 "mean_nis": nis_c.mean, "nis_standard_error": nis_c.mean_standard_error,
                 "nis_interval": [nis_c.mean_interval.0, nis_c.mean_interval.1],
                 "nis_steps_inside": nis_c.fraction_inside,
                 "consistent": nees_c.is_consistent() && nis_c.is_consistent(),
                 "seconds_per_step": per_step,
                 "run0": { "rmse_theta": run0.0, "rmse_omega": run0.1, "mean_nees": run0.2, "mean_nis": run0.3 } }),
    );
    println!(
        "wrote {}, {} and {}",
        csv.display(),
        svg.display(),
        json.display()
    );
    if !(nees_c.is_consistent() && nis_c.is_consistent()) {
        eprintln!("the filter failed a consistency test (see the table)");
        std::process::exit(1);
    }
}
