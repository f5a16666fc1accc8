//! Figures 15–17: the simulated housing vibration of the dissertation's bearing (Table 1,
//! 35 Hz, 110 N) with an inner-race fault (3 × 1 mm), a ball fault (1.0 × 0.8 mm) and an
//! outer-race fault (2.7 × 1.0 mm) at the load zone: waveform, a zoom on one passage, and
//! the squared envelope spectrum with the fault-frequency markers. The JSON gives, per
//! fault, the strength of the envelope lines at the fault frequency, its harmonics and its
//! modulation sidebands (shaft frequency for the IRF, FTF for the BF) as multiples of the
//! spectrum's median. A second table gives what the diagnosis makes of each record: the
//! feature plot's indicator of the fault's region and where its maximum lies (the measured
//! line position), the fused diagnosis's verdict and margin, and the balls' orbit
//! frequencies at the end of the record, loaded (inner contact in compression) and
//! unloaded, against the kinematic cage frequency.
//!
//! `cargo run --release --example fig15_17_fault_signatures [-- --out DIR --quick --solver NAME]`

use machdiag::bearing::FaultFrequencies;
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::pipeline::{BearingDiagnosis, ShaftSpeed};
use machdiag::featureplot::spectral::{select_envelope_band, squared_envelope_spectrum};
use machdiag::featureplot::{BearingAnalysis, BearingKinematics};
use machdiag::figures::waveform_panel;
use machdiag::plot::{LinePlot, Panel, Series};
use machdiag::simulation::{BearingScenario, FaultSite};
use serde_json::json;

/// The largest envelope value within ±1.5 % of `f`, over the spectrum's median.
fn line_strength(freqs: &[f64], values: &[f64], f: f64) -> f64 {
    let mut sorted: Vec<f64> = values.iter().skip(1).copied().collect();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2].max(1e-300);
    let peak = freqs
        .iter()
        .zip(values)
        .filter(|(x, _)| (**x - f).abs() <= 0.015 * f)
        .map(|(_, v)| *v)
        .fold(0.0, f64::max);
    peak / median
}

fn main() {
    let opts = ExampleOptions::from_args();
    let duration = if opts.quick { 0.25 } else { 1.0 };
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut results = Vec::new();
    let mut diagnosis_rows = Vec::new();
    let solver = opts.solver();
    for site in [FaultSite::Inner, FaultSite::Ball, FaultSite::Outer] {
        let (width_mm, depth_mm) = site.default_size_mm();
        let mut scenario = BearingScenario::with_fault(site, width_mm, depth_mm, 0.0);
        scenario.options.duration_s = duration;
        scenario.options.solver = solver;
        // The dissertation's model has no cage (its balls keep their spacing for the
        // second simulated here).
        scenario.cage = false;
        let run = scenario.run(&mut ()).expect("simulation runs");
        let (signal, _) = run.accelerations();
        let fs = scenario.options.fs;
        let f = FaultFrequencies::of(run.model.geometry(), scenario.speed_hz).unwrap();
        let fault_hz = match site {
            FaultSite::Inner => f.bpfi_hz,
            FaultSite::Outer => f.bpfo_hz,
            FaultSite::Ball => f.ball_fault_hz,
        };
        let modulation_hz = match site {
            FaultSite::Inner => f.shaft_hz,
            FaultSite::Ball => f.ftf_hz,
            FaultSite::Outer => 0.0,
        };
        let (lo, hi) = select_envelope_band(&signal, fs, 1_000.0).expect("band");
        let ses = squared_envelope_spectrum(&signal, fs, lo, hi, 1_000.0).expect("spectrum");
        let s = |hz: f64| line_strength(&ses.frequencies_hz, &ses.values, hz);
        let harmonics: Vec<f64> = (1..=3).map(|k| s(k as f64 * fault_hz)).collect();
        let sidebands = if modulation_hz > 0.0 {
            vec![s(fault_hz - modulation_hz), s(fault_hz + modulation_hz)]
        } else {
            vec![]
        };
        let name = format!("{} fault {width_mm} × {depth_mm} mm", site.name());
        // What the diagnosis makes of it (Table 1's bearing: the MB ER-16K kinematics).
        let kinematics = BearingKinematics::mb_er16k();
        let region = match site {
            FaultSite::Inner => "inner_race",
            FaultSite::Outer => "outer_race",
            FaultSite::Ball => "ball",
        };
        let fp = BearingAnalysis::new(kinematics, scenario.speed_hz)
            .and_then(|a| a.run(&signal, fs, None))
            .expect("feature plot");
        let indicator = fp
            .diagnosis
            .indicators
            .iter()
            .find(|i| i.name == region)
            .expect("the fault's region");
        let fused = BearingDiagnosis::new(kinematics, ShaftSpeed::nominal(scenario.speed_hz))
            .run(&signal, fs)
            .expect("fused diagnosis");
        // Orbit frequencies (Hz) at the end: (x ẏ − y ẋ)/(x² + y²)/2π of each ball about
        // the housing's centre; loaded where the inner contact force is positive.
        let xf = &run.simulation.final_state;
        let m = run.simulation.names.len();
        let last = &run.simulation.outputs[run.simulation.outputs.len() - m..];
        let (mut loaded, mut unloaded) = (Vec::new(), Vec::new());
        for k in 0..run.model.balls() {
            let b = machdiag::bearing::BearingModel::<machdiag::bearing::BoundaryLubrication>::ball_index(k);
            let (x, y, vx, vy) = (xf[b], xf[b + 1], xf[b + 3], xf[b + 4]);
            let orbit = (x * vy - y * vx) / (x * x + y * y) / std::f64::consts::TAU;
            let q = run
                .simulation
                .names
                .iter()
                .position(|n| *n == format!("ball{k}_q_inner"))
                .map_or(0.0, |j| last[j]);
            if q > 0.0 {
                loaded.push(orbit);
            } else {
                unloaded.push(orbit);
            }
        }
        let span = |v: &[f64]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                format!("{lo:.2}–{hi:.2} ({})", v.len())
            }
        };
        diagnosis_rows.push(vec![
            name.clone(),
            format!("{} ({:.1})", fp.diagnosis.verdict.name(), indicator.value),
            format!(
                "{:.1} ({:+.1} %)",
                indicator.peak_frequency_hz,
                100.0 * (indicator.peak_frequency_hz / fault_hz - 1.0)
            ),
            format!(
                "{} ({:.2})",
                fused.decision.verdict.name(),
                fused.decision.margin
            ),
            span(&loaded),
            span(&unloaded),
            format!("{:.2}", f.ftf_hz),
        ]);
        let diagnosis_json = json!({
            "feature_plot": { "verdict": fp.diagnosis.verdict.name(), "indicator": indicator.value,
                "peak_frequency_hz": indicator.peak_frequency_hz },
            "fused": { "verdict": fused.decision.verdict.name(), "margin": fused.decision.margin },
            "orbit_hz_at_end": { "loaded": loaded, "unloaded": unloaded, "ftf": f.ftf_hz },
        });
        rows.push(vec![
            name.clone(),
            format!("{fault_hz:.2}"),
            format!("{:.1}", harmonics[0]),
            format!("{:.1}", harmonics[1]),
            format!("{:.1}", harmonics[2]),
            sidebands
                .iter()
                .map(|v| format!("{v:.1}"))
                .collect::<Vec<_>>()
                .join(" / "),
        ]);
        results.push(json!({
            "fault": site.name(), "width_mm": width_mm, "depth_mm": depth_mm,
            "fault_frequency_hz": fault_hz, "modulation_hz": modulation_hz,
            "envelope_band_hz": [lo, hi],
            "line_strength_over_median": { "harmonics_1_2_3": harmonics, "sidebands_minus_plus": sidebands },
            "peak_acceleration_m_s2": signal.iter().fold(0.0f64, |a, v| a.max(v.abs())),
            "rms_acceleration_m_s2": (signal.iter().map(|v| v * v).sum::<f64>() / signal.len() as f64).sqrt(),
            "wall_time_s": run.wall_time_s,
            "accepted_steps": run.simulation.stats.accepted_steps,
            "solver": solver.name(),
            "diagnosis": diagnosis_json,
        }));
        panels.push(Panel::Lines(waveform_panel(
            &format!("{name}: housing acceleration"),
            &signal,
            fs,
            duration.min(0.2),
            "m/s²",
        )));
        // Zoom: the 12 ms around the largest impact.
        let peak = signal
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map_or(0, |(i, _)| i);
        let half = (0.006 * fs) as usize;
        let (a, b) = (peak.saturating_sub(half), (peak + half).min(signal.len()));
        let t: Vec<f64> = (a..b).map(|i| i as f64 / fs * 1e3).collect();
        panels.push(Panel::Lines(
            LinePlot::new(format!("{name}: zoom"), "time (ms)", "m/s²").with_series(Series::line(
                "",
                t,
                signal[a..b].to_vec(),
            )),
        ));
        let mut spectrum = LinePlot::new(
            format!("{name}: squared envelope spectrum ({lo:.0}–{hi:.0} Hz band)"),
            "frequency (Hz)",
            "amplitude",
        )
        .with_series(Series::line(
            "",
            ses.frequencies_hz.clone(),
            ses.values.clone(),
        ))
        .with_x_range(0.0, 1_000.0);
        for k in 1..=3 {
            spectrum = spectrum.with_marker(format!("{k}×"), k as f64 * fault_hz);
        }
        if modulation_hz > 0.0 {
            spectrum = spectrum
                .with_marker("−", fault_hz - modulation_hz)
                .with_marker("+", fault_hz + modulation_hz);
        }
        panels.push(Panel::Lines(spectrum));
    }
    print_table(
        &["fault", "fault Hz", "1×", "2×", "3×", "sidebands −/+"],
        &rows,
    );
    println!();
    print_table(
        &[
            "fault",
            "feature plot (indicator)",
            "its maximum at Hz",
            "fused (margin)",
            "orbits at end, loaded Hz (balls)",
            "unloaded",
            "FTF",
        ],
        &diagnosis_rows,
    );
    println!("solver: {}", solver.name());
    let svg = opts.write_figure("fig15_17_fault_signatures.svg", &panels, 3, (620, 360));
    let json = opts.write_json(
        "fig15_17_fault_signatures.json",
        &json!({ "duration_s": duration, "faults": results }),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
