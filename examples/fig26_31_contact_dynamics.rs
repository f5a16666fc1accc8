//! Figures 26–31: contact forces and deformations while a fault passes a loaded ball, and
//! the exit impact against the fault size. An outer-race fault 20° past the bottom meets
//! ball 0 (which starts at the bottom) after ≈ 4 ms; an inner-race fault 20° behind it
//! catches ball 0 after ≈ 2.6 ms (the ring turns 21 Hz faster than the cage). Widths
//! 0.5–2.82 mm with h = w/2; outputs at 1 MHz. For each case: entry (the ball's contact
//! load falls below half its value), exit impact (the largest load after it), their
//! spacing, the impulse of the exit impact above the steady load, and the peak housing
//! acceleration. For the outer race the spacing is compared with a free ball's flight
//! from the leading to the trailing edge (see tests/simulation.rs in rebearing).
//!
//! `cargo run --release --example fig26_31_contact_dynamics [-- --out DIR --quick]`

use machdiag::bearing::{FaultFrequencies, SimulationOptions};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::plot::{LinePlot, Panel, Series};
use machdiag::simulation::{BearingScenario, FaultSite, FaultSpec};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let widths: Vec<f64> = if opts.quick {
        vec![1.0, 2.82]
    } else {
        vec![0.5, 0.75, 1.0, 1.42, 2.0, 2.82]
    };
    let fs = 1_000_000.0;
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut out = Vec::new();
    for (site, location, channel, delta) in [
        (FaultSite::Outer, 20.0, "ball0_q_outer", "ball0_delta_outer"),
        (
            FaultSite::Inner,
            -20.0,
            "ball0_q_inner",
            "ball0_delta_inner",
        ),
    ] {
        let mut forces = LinePlot::new(
            format!("{} fault passing ball 0: contact load", site.name()),
            "time (ms)",
            "contact load (N)",
        );
        let mut deflections = LinePlot::new(
            format!("{} fault passing ball 0: contact deflection", site.name()),
            "time (ms)",
            "deflection (µm)",
        );
        let (mut ws, mut impulses) = (Vec::new(), Vec::new());
        for &w in &widths {
            let scenario = BearingScenario {
                faults: vec![FaultSpec {
                    site,
                    width_mm: w,
                    depth_mm: w / 2.0,
                    location_deg: location,
                }],
                options: SimulationOptions {
                    duration_s: 0.006,
                    fs,
                    settle_s: 0.0005,
                    ..SimulationOptions::default()
                },
                // The dissertation's cage-less model.
                cage: false,
                ..BearingScenario::default()
            };
            let run = scenario.run(&mut ()).expect("simulation runs");
            let q = run.simulation.channel(channel).unwrap();
            let d = run.simulation.channel(delta).unwrap();
            let (accel, _) = run.accelerations();
            let t: Vec<f64> = run.simulation.times.iter().map(|t| t * 1e3).collect();
            let steady = q[..100].iter().sum::<f64>() / 100.0;
            let entry = q.iter().position(|&v| v < 0.5 * steady).unwrap_or(0);
            let (exit, peak) = q[entry..]
                .iter()
                .enumerate()
                .fold((0, 0.0f64), |b, (j, &v)| if v > b.1 { (j, v) } else { b });
            let exit = entry + exit;
            // Impulse of the exit impact: the load above the steady value while it lasts.
            let mut impulse = 0.0;
            let mut j = exit;
            while j > entry && q[j] > steady {
                j -= 1;
            }
            for v in &q[j..] {
                if *v <= steady && impulse > 0.0 {
                    break;
                }
                impulse += (v - steady).max(0.0) / fs;
            }
            let spacing = (exit - entry) as f64 / fs;
            let g = run.model.geometry();
            let ftf = FaultFrequencies::of(g, 35.0).unwrap().ftf_hz;
            let (ro, rb) = (
                g.outer_raceway_diameter_m() / 2.0,
                g.ball_diameter_m() / 2.0,
            );
            let flight = if site == FaultSite::Outer {
                let rc = ro - rb;
                let theta = w * 1e-3 / ro;
                let v = std::f64::consts::TAU * ftf * rc;
                Some((ro * theta.sin() - (rb * rb - (rc - ro * theta.cos()).powi(2)).sqrt()) / v)
            } else {
                None
            };
            let peak_accel = accel.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            rows.push(vec![
                site.name().into(),
                format!("{w} × {}", w / 2.0),
                format!("{steady:.1}"),
                format!("{:.3}", spacing * 1e3),
                flight.map_or("-".into(), |f| format!("{:.3}", f * 1e3)),
                format!("{peak:.1}"),
                format!("{:.2e}", impulse),
                format!("{peak_accel:.1}"),
            ]);
            out.push(json!({
                "fault": site.name(), "width_mm": w, "depth_mm": w / 2.0,
                "steady_load_n": steady, "entry_to_exit_s": spacing,
                "free_flight_estimate_s": flight, "exit_peak_load_n": peak,
                "exit_impulse_n_s": impulse, "peak_housing_acceleration_m_s2": peak_accel,
            }));
            forces = forces.with_series(Series::line(format!("w = {w} mm"), t.clone(), q));
            deflections = deflections.with_series(Series::line(
                format!("w = {w} mm"),
                t,
                d.iter().map(|v| v * 1e6).collect(),
            ));
            ws.push(w);
            impulses.push(impulse);
        }
        panels.push(Panel::Lines(forces));
        panels.push(Panel::Lines(deflections));
        panels.push(Panel::Lines(
            LinePlot::new(
                format!("{} fault: exit impulse vs width", site.name()),
                "fault width (mm)",
                "impulse above steady load (N·s)",
            )
            .with_series(Series::points("", ws, impulses)),
        ));
    }
    print_table(
        &[
            "fault",
            "w × h mm",
            "Q N",
            "entry→exit ms",
            "free flight ms",
            "exit peak N",
            "impulse N·s",
            "peak accel",
        ],
        &rows,
    );
    let svg = opts.write_figure("fig26_31_contact_dynamics.svg", &panels, 3, (600, 400));
    let json = opts.write_json("fig26_31_contact_dynamics.json", &json!({ "cases": out }));
    println!("wrote {} and {}", svg.display(), json.display());
}
