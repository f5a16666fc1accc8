//! Figure 18: the run-up waterfall. The shaft is ramped from rest to 85 Hz and back in
//! 80 s (a VFD ramp, as in the dissertation's §3.3) on the model's machine
//! (`MachineStructure::rig`: housing and frame modes at 480 and 2100 Hz, the rotor's
//! critical speeds at 70 and 85 Hz as two modes carrying the imbalance, misalignment at 1×
//! and 2×); a broadband force of 0.5 N RMS on the housing stands for the bearing's and the
//! process's noise, which shows the structure's modes. The housing's vertical acceleration
//! is sampled at 7.68 kHz (76.8 kHz ÷ 10: the figure's range is 0–2.5 kHz) and shown as a
//! spectrogram over time (0.5 s Hann windows). The amplitude of the shaft order (1×)
//! against the shaft speed on the way up locates the critical speeds (its two largest
//! maxima, the top of the ramp included), compared with the dissertation's 70 and 85 Hz.
//!
//! `--quick` scales the ramp to 8 s (and the windows to 0.25 s), too fast to resolve the
//! critical speeds: it checks nothing. The full run exits with status 1 when a located
//! critical speed is more than 5 % off.
//!
//! `cargo run --release --example fig18_waterfall [-- --out DIR --quick]`

use machdiag::bearing::structure::{
    ChainStepper, MachineStructure, RotorStepper, RIG_CRITICAL_SPEEDS_HZ,
    RIG_NATURAL_FREQUENCIES_HZ,
};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::spectral::welch_psd;
use machdiag::plot::{HeatMap, LinePlot, Panel, Series};
use rand_distr::{Distribution, Normal};
use serde_json::json;

/// Top speed (Hz) and the broadband force's RMS (N).
const TOP_HZ: f64 = 85.0;
const NOISE_N: f64 = 0.5;

fn main() {
    let opts = ExampleOptions::from_args();
    let fs = 7680.0;
    let ramp_s = if opts.quick { 8.0 } else { 80.0 };
    let window_s = if opts.quick { 0.25 } else { 0.5 };
    let n = (ramp_s * fs) as usize;
    let structure = MachineStructure::rig();
    let speed = |t: f64| TOP_HZ * (1.0 - (2.0 * t / ramp_s - 1.0).abs());
    let mut rotor = RotorStepper::new(&structure.rotor, fs).expect("rotor");
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(18);
    let noise = Normal::new(0.0, NOISE_N).expect("finite");
    let mut housing = ChainStepper::new(&structure.vertical, fs, 0.0).expect("chain");
    let mut accel = Vec::with_capacity(n);
    accel.push(housing.output().0);
    for i in 1..n {
        let (v, _) = rotor.step(speed(i as f64 / fs));
        housing.step(v + noise.sample(&mut rng));
        accel.push(housing.output().0);
    }

    // Spectrogram: one Welch segment per window (periodic Hann, hop = window), as
    // amplitude in dB re 1 m/s². For the periodic Hann window (Σw = N/2, Σw² = 3N/8) a
    // sine's one-sided PSD bin P gives its amplitude as √(3 P Δf).
    let w = (window_s * fs) as usize;
    let df = fs / w as f64;
    let top_bin = (2500.0 / df) as usize;
    let mut cells = Vec::new();
    let mut order_up = Vec::new();
    for (k, chunk) in accel.chunks_exact(w).enumerate() {
        let psd = welch_psd(chunk, fs, w).expect("a window is one segment");
        let t0 = k as f64 * window_s;
        let amp: Vec<f64> = psd.values[..=top_bin]
            .iter()
            .map(|p| (3.0 * p * df).sqrt())
            .collect();
        for (b, a) in amp.iter().enumerate().skip(1) {
            let f = b as f64 * df;
            cells.push((
                t0,
                t0 + window_s,
                f - 0.5 * df,
                f + 0.5 * df,
                20.0 * a.max(1e-9).log10(),
            ));
        }
        // The 1× order: the largest bin within ±2 bins of the mean speed in the window.
        let tm = t0 + 0.5 * window_s;
        if tm < 0.5 * ramp_s {
            let s = speed(tm);
            let centre = (s / df).round() as usize;
            let a = (centre.saturating_sub(2)..=(centre + 2).min(top_bin))
                .map(|b| amp[b])
                .fold(0.0f64, f64::max);
            order_up.push((s, a));
        }
    }
    // Critical speeds: the two largest local maxima of the 1× amplitude above 50 Hz, the
    // top of the ramp included (the second critical speed is at the top speed, so there the
    // amplitude only rises).
    let above: Vec<(f64, f64)> = order_up.iter().copied().filter(|p| p.0 > 50.0).collect();
    let mut peaks: Vec<(f64, f64)> = (1..above.len())
        .filter(|&i| {
            above[i].1 > above[i - 1].1 && above.get(i + 1).is_none_or(|n| above[i].1 >= n.1)
        })
        .map(|i| above[i])
        .collect();
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    peaks.truncate(2);
    peaks.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut rows = Vec::new();
    let mut ok = peaks.len() == 2;
    for (i, want) in RIG_CRITICAL_SPEEDS_HZ.iter().enumerate() {
        let got = peaks.get(i).map_or(f64::NAN, |p| p.0);
        ok &= (got / want - 1.0).abs() < 0.05;
        rows.push(vec![
            format!("{}", i + 1),
            format!("{want:.0}"),
            format!("{got:.1}"),
            format!("{:+.1} %", 100.0 * (got / want - 1.0)),
            format!("{:.3}", peaks.get(i).map_or(f64::NAN, |p| p.1)),
        ]);
    }
    print_table(
        &[
            "critical speed",
            "dissertation Hz",
            "located Hz (1× peak, run-up)",
            "off",
            "1× amplitude m/s²",
        ],
        &rows,
    );
    println!(
        "run-up 0 → {TOP_HZ} Hz → 0 in {ramp_s} s at {fs} Hz; {window_s} s windows \
         ({df:.1} Hz); structure modes {} / {} Hz; broadband force {NOISE_N} N RMS",
        RIG_NATURAL_FREQUENCIES_HZ[0], RIG_NATURAL_FREQUENCIES_HZ[1]
    );

    let waterfall = Panel::Heat(HeatMap {
        title: "Fig. 18: housing acceleration over the run-up (dB re 1 m/s²)".into(),
        x_label: "time (s)".into(),
        y_label: "frequency (Hz)".into(),
        cells,
        y_down: false,
    });
    let (s, a): (Vec<f64>, Vec<f64>) = order_up.iter().copied().unzip();
    let mut order = LinePlot::new(
        "the shaft order (1×) on the way up",
        "shaft speed (Hz)",
        "1× amplitude (m/s²)",
    )
    .with_series(Series::line("1×", s, a));
    for f in RIG_CRITICAL_SPEEDS_HZ {
        order = order.with_marker(format!("{f:.0} Hz (dissertation)"), f);
    }
    let svg = opts.write_figure(
        "fig18_waterfall.svg",
        &[waterfall, Panel::Lines(order)],
        1,
        (900, 600),
    );
    let json_path = opts.write_json(
        "fig18_waterfall.json",
        &json!({
            "fs_hz": fs, "ramp_s": ramp_s, "top_hz": TOP_HZ, "window_s": window_s,
            "noise_force_rms_n": NOISE_N,
            "critical_speeds_hz": {"dissertation": RIG_CRITICAL_SPEEDS_HZ,
                "located": peaks.iter().map(|p| p.0).collect::<Vec<_>>()},
            "order_1x_up": order_up.iter().map(|(s, a)| json!([s, a])).collect::<Vec<_>>(),
        }),
    );
    println!("wrote {} and {}", svg.display(), json_path.display());
    if !opts.quick && !ok {
        eprintln!("a located critical speed is more than 5 % from the dissertation's");
        std::process::exit(1);
    }
}
