//! Figure 21: the bearing's radial deflection (inner ring relative to outer ring) against
//! shaft speed at zero clearance and 110 N, without gravity. The balls' centrifugal force
//! m ω_c² r presses them on the outer race, whose contacts give way and let the inner ring
//! move further under the same load. Curve: the quasi-static equilibrium with centrifugal
//! loading (Harris's high-speed analysis, planar); points: the dynamic model, settled and
//! averaged. The growth over the zero-speed deflection is quadratic in the speed while the
//! centrifugal force is small against the ball loads; the JSON has the exponent fitted
//! over the speeds.
//!
//! `cargo run --release --example fig21_centrifugal [-- --out DIR --quick]`

use bondgraph_core::integrate::{Dopri5, Dopri5Options, SampleGrid, StateRecorder, SystemOde};
use bondgraph_core::System;
use machdiag::bearing::{
    solve_with_centrifugal, BearingGeometry, BearingModel, BearingModelConfig, FaultFrequencies,
    HertzContact,
};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let g = BearingGeometry::mb_er16k();
    let load = 110.0;
    let speeds: Vec<f64> = if opts.quick {
        vec![25.0, 100.0, 200.0]
    } else {
        vec![25.0, 50.0, 100.0, 150.0, 200.0, 300.0, 400.0]
    };
    let (settle, record) = if opts.quick {
        (0.01, 0.002)
    } else {
        (0.03, 0.01)
    };
    let (mb, rc) = (
        g.ball_mass_kg(),
        0.25 * (g.inner_raceway_diameter_m() + g.outer_raceway_diameter_m()),
    );
    let model = |hz: f64| {
        let mut c = BearingModelConfig::table_1(&g);
        c.shaft_hz = hz;
        c.radial_load_n = load;
        c.gravity = false;
        BearingModel::new(g, c).unwrap()
    };
    let (inner, outer) = HertzContact::of_bearing(&g).unwrap();
    let quasi_static = |hz: f64| {
        let ftf = if hz > 0.0 {
            FaultFrequencies::of(&g, hz).unwrap().ftf_hz
        } else {
            0.0
        };
        let fc = mb * (std::f64::consts::TAU * ftf).powi(2) * rc;
        let d = solve_with_centrifugal(
            g.balls(),
            inner.stiffness,
            outer.stiffness,
            0.0,
            load,
            0.0,
            fc,
        )
        .unwrap();
        (d.displacement_m, fc)
    };
    let (u0, _) = quasi_static(0.0);
    let mut rows = Vec::new();
    let mut points = Vec::new();
    let (mut dyn_speeds, mut dyn_um) = (Vec::new(), Vec::new());
    for &hz in &speeds {
        let (u_qs, fc) = quasi_static(hz);
        let m = model(hz);
        let p = m.default_params();
        let mut ode = SystemOde::new(&m, &p).unwrap();
        let mut x = m.rolling_start().unwrap();
        let o = Dopri5Options::default()
            .with_rtol(1e-8)
            .unwrap()
            .with_atol_per_component(m.absolute_tolerances(1.0))
            .unwrap();
        let mut solver = Dopri5::new(o);
        solver
            .integrate(&mut ode, 0.0, &mut x, settle, &SampleGrid::None, &mut ())
            .unwrap();
        let grid = SampleGrid::uniform(settle, 20_000.0, (record * 20_000.0) as usize).unwrap();
        let mut rec = StateRecorder::new(m.n_states());
        let end = grid.time(grid.len() - 1);
        solver
            .integrate(&mut ode, settle, &mut x, end, &grid, &mut rec)
            .unwrap();
        let oi = m.outer_index();
        let u_dyn = (0..rec.times().len())
            .map(|i| {
                let s = rec.state(i);
                (s[oi + 1] - s[1]).hypot(s[oi] - s[0])
            })
            .sum::<f64>()
            / rec.times().len() as f64;
        rows.push(vec![
            format!("{hz:.0}"),
            format!("{fc:.3}"),
            format!("{:.4}", u_qs * 1e6),
            format!("{:.4}", u_dyn * 1e6),
            format!("{:.2} %", 100.0 * (u_dyn - u_qs) / u_qs),
        ]);
        points.push(json!({
            "speed_hz": hz, "centrifugal_force_n": fc,
            "quasi_static_deflection_um": u_qs * 1e6, "dynamic_deflection_um": u_dyn * 1e6,
        }));
        dyn_speeds.push(hz);
        dyn_um.push(u_dyn * 1e6);
    }
    // Exponent of the quasi-static growth over the zero-speed deflection, from the lowest
    // speed to 200 Hz (F_c ≤ 10 N against ≈ 50 N ball loads) and to the highest.
    let growth = |hz: f64| quasi_static(hz).0 - u0;
    let lo = speeds[0];
    let exponent_to = |hi: f64| (growth(hi) / growth(lo)).ln() / (hi / lo).ln();
    let (exponent_200, exponent_max) = (exponent_to(200.0), exponent_to(speeds[speeds.len() - 1]));
    print_table(
        &[
            "speed Hz",
            "F_c N",
            "quasi-static µm",
            "dynamic µm",
            "difference",
        ],
        &rows,
    );
    println!(
        "quasi-static growth exponent from {lo} Hz: {exponent_200:.3} to 200 Hz, {exponent_max:.3} to {} Hz (2 = quadratic)",
        speeds[speeds.len() - 1]
    );
    let hi = speeds[speeds.len() - 1];
    let fine: Vec<f64> = (0..=80).map(|i| i as f64 * hi / 80.0).collect();
    let curve: Vec<f64> = fine.iter().map(|&hz| quasi_static(hz).0 * 1e6).collect();
    let plot = LinePlot::new(
        "radial deflection vs speed (110 N, zero clearance)",
        "shaft speed (Hz)",
        "inner-ring deflection (µm)",
    )
    .with_series(Series::line(
        "quasi-static with centrifugal load",
        fine,
        curve,
    ))
    .with_series(Series::points("dynamic model", dyn_speeds, dyn_um));
    let svg = opts.write_figure(
        "fig21_centrifugal.svg",
        &[Panel::Lines(plot)],
        1,
        (800, 500),
    );
    let json = opts.write_json(
        "fig21_centrifugal.json",
        &json!({
            "load_n": load, "zero_speed_deflection_um": u0 * 1e6, "points": points,
            "growth_exponent_to_200_hz": exponent_200, "growth_exponent_to_max_speed": exponent_max,
        }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
