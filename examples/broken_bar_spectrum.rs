//! A broken rotor bar in the stator current: the Table 8 motor at 1 N·m, healthy and with
//! bar 1 at 100× its resistance. After 2 s of start-up, 8 s (quick: 4 s) of phase current
//! at 2 kHz; its spectrum (one Hann-windowed segment) around the 60 Hz line shows the
//! sidebands at (1 ± 2s) f, s the slip of the measured mean speed.
//!
//! `cargo run --release --example broken_bar_spectrum [-- --out DIR --quick]`

use machdiag::core::integrate::{Dopri5, Dopri5Options, OutputRecorder, SampleGrid, SystemOde};
use machdiag::core::System;
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::spectral::welch_psd;
use machdiag::motor::InductionMotor;
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let record = if opts.quick { 4.0 } else { 8.0 };
    let motor = InductionMotor::table_8();
    let l = motor.layout();
    let fs = 2_000.0;
    let n = (record * fs) as usize;
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut cases = Vec::new();
    for (name, factor) in [("healthy", 1.0), ("one broken bar", 100.0)] {
        let mut p = motor.default_params();
        p[l.load_torque()] = 1.0;
        p[l.bar_resistance(0)] *= factor;
        let mut ode = SystemOde::new(&motor, &p).unwrap();
        let mut x = motor.initial_state();
        let mut solver = Dopri5::new(
            Dopri5Options::default()
                .with_rtol(1e-8)
                .unwrap()
                .with_atol(1e-10)
                .unwrap(),
        );
        solver
            .integrate(&mut ode, 0.0, &mut x, 2.0, &SampleGrid::None, &mut ())
            .unwrap();
        let grid = SampleGrid::uniform(2.0, fs, n).unwrap();
        let mut rec = OutputRecorder::new(&motor, &p, n).unwrap();
        let end = grid.time(n - 1);
        solver
            .integrate(&mut ode, 2.0, &mut x, end, &grid, &mut rec)
            .unwrap();
        let current: Vec<f64> = (0..n).map(|i| rec.output(i)[0]).collect();
        let speed = (0..n).map(|i| rec.output(i)[3]).sum::<f64>() / n as f64;
        let ws = std::f64::consts::TAU * 60.0;
        let slip = (ws - speed) / ws;
        let psd = welch_psd(&current, fs, n).expect("spectrum");
        let db: Vec<f64> = psd
            .values
            .iter()
            .map(|v| 10.0 * v.max(1e-30).log10())
            .collect();
        // The strongest line within ±0.5 Hz of each expected sideband.
        let line = |f: f64| {
            psd.frequencies_hz
                .iter()
                .zip(&db)
                .filter(|(x, _)| (**x - f).abs() <= 0.5)
                .fold(
                    (f, f64::NEG_INFINITY),
                    |b, (x, v)| if *v > b.1 { (*x, *v) } else { b },
                )
        };
        let main = line(60.0).1;
        let lower = line((1.0 - 2.0 * slip) * 60.0);
        let upper = line((1.0 + 2.0 * slip) * 60.0);
        rows.push(vec![
            name.to_string(),
            format!("{:.4}", slip),
            format!(
                "{:.2} / {:.2}",
                (1.0 - 2.0 * slip) * 60.0,
                (1.0 + 2.0 * slip) * 60.0
            ),
            format!("{:.2} / {:.2}", lower.0, upper.0),
            format!("{:.1} / {:.1}", lower.1 - main, upper.1 - main),
        ]);
        cases.push(json!({
            "case": name, "bar_resistance_factor": factor, "slip": slip,
            "expected_sidebands_hz": [(1.0 - 2.0 * slip) * 60.0, (1.0 + 2.0 * slip) * 60.0],
            "measured_sidebands_hz": [lower.0, upper.0],
            "sideband_level_db_below_60hz": [main - lower.1, main - upper.1],
            "resolution_hz": psd.resolution_hz(),
        }));
        let (f, v): (Vec<f64>, Vec<f64>) = psd
            .frequencies_hz
            .iter()
            .zip(&db)
            .filter(|(f, _)| (40.0..=80.0).contains(*f))
            .map(|(a, b)| (*a, *b))
            .unzip();
        panels.push(Panel::Lines(
            LinePlot::new(
                format!("stator current spectrum, {name} (1 N·m, slip {:.3})", slip),
                "frequency (Hz)",
                "PSD (dB A²/Hz)",
            )
            .with_series(Series::line("", f, v))
            .with_marker("(1−2s)f", (1.0 - 2.0 * slip) * 60.0)
            .with_marker("(1+2s)f", (1.0 + 2.0 * slip) * 60.0),
        ));
    }
    print_table(
        &[
            "case",
            "slip",
            "(1∓2s)f Hz",
            "measured Hz",
            "level dB re 60 Hz",
        ],
        &rows,
    );
    let svg = opts.write_figure("broken_bar_spectrum.svg", &panels, 2, (700, 420));
    let json = opts.write_json(
        "broken_bar_spectrum.json",
        &json!({ "record_s": record, "sampling_hz": fs, "cases": cases }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
