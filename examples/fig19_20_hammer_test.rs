//! Figures 19–20: the hammer test. An impact hammer strikes the housing of the model's
//! machine structure (`MachineStructure::rig`, the housing on the frame on the
//! foundation, docs/BEARING_MODEL.md); the housing's acceleration is recorded at 76.8 kHz
//! as in the dissertation. Fig. 19 is the waveform, fig. 20 the spectrum; the natural
//! frequencies are then identified from the measured frequency response H = A/F as a
//! modal analyst would (peaks of |H|, damping by the half-power bandwidth) and compared
//! with the dissertation's 480 and 2100 Hz and with the structure's closed form.
//!
//! The hammer: a half-sine force pulse of 200 N peak and 0.3 ms contact (a 0.3 kg
//! hammer with a plastic tip; its spectrum is flat within 3 dB to about 2.4 kHz and has
//! its first zero at 5 kHz, so both modes are excited).
//!
//! Exits with status 1 when an identified frequency is more than 2 % from the
//! dissertation's, or a damping ratio more than 20 % from the structure's.
//!
//! `cargo run --release --example fig19_20_hammer_test [-- --out DIR --quick]`

use machdiag::bearing::structure::{
    housing_response, MachineStructure, RIG_NATURAL_FREQUENCIES_HZ,
};
use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::plot::{LinePlot, Panel, Series};
use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;
use serde_json::json;

/// Hammer peak force (N) and contact time (s).
const PEAK_N: f64 = 200.0;
const CONTACT_S: f64 = 3e-4;

/// The frequency of the largest |H| within `lo..hi` Hz, refined by a parabola through the
/// three bins around it, and the half-power damping ratio ζ = (f₂ − f₁)/(2 f₀).
fn identify(freqs: &[f64], mag: &[f64], lo: f64, hi: f64) -> Option<(f64, f64)> {
    let (k, _) = freqs
        .iter()
        .zip(mag)
        .enumerate()
        .filter(|(_, (f, _))| **f >= lo && **f <= hi)
        .max_by(|a, b| (a.1).1.total_cmp((b.1).1))?;
    if k == 0 || k + 1 >= mag.len() {
        return None;
    }
    let (a, b, c) = (mag[k - 1], mag[k], mag[k + 1]);
    let df = freqs[1] - freqs[0];
    let shift = 0.5 * (a - c) / (a - 2.0 * b + c);
    let f0 = freqs[k] + shift * df;
    let peak = b - 0.25 * (a - c) * shift;
    let half = peak / std::f64::consts::SQRT_2;
    // The half-power crossings by linear interpolation on each side.
    let mut i = k;
    while i > 0 && mag[i] > half {
        i -= 1;
    }
    let f1 = freqs[i] + (half - mag[i]) / (mag[i + 1] - mag[i]) * df;
    let mut j = k;
    while j + 1 < mag.len() && mag[j] > half {
        j += 1;
    }
    let f2 = freqs[j - 1] + (mag[j - 1] - half) / (mag[j - 1] - mag[j]) * df;
    Some((f0, (f2 - f1) / (2.0 * f0)))
}

fn main() {
    let opts = ExampleOptions::from_args();
    let fs = 76_800.0;
    // The 480 Hz mode decays with ζω = 90 /s: 0.5 s leaves e^{-45}; 0.2 s e^{-18}.
    let duration = if opts.quick { 0.2 } else { 0.5 };
    let n = (duration * fs) as usize;
    let structure = MachineStructure::rig();
    let chain = structure.vertical;
    let t0 = 0.01;
    let force: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs - t0;
            if (0.0..=CONTACT_S).contains(&t) {
                PEAK_N * (std::f64::consts::PI * t / CONTACT_S).sin()
            } else {
                0.0
            }
        })
        .collect();
    let accel = housing_response(&chain, fs, &force).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2);
    });

    // Spectra of force and response, and the frequency response H = A/F.
    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let spectrum = |x: &[f64]| {
        let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        fft.process(&mut buf);
        buf.truncate(n / 2 + 1);
        buf
    };
    let fa = spectrum(&accel);
    let ff = spectrum(&force);
    let freqs: Vec<f64> = (0..fa.len()).map(|k| k as f64 * fs / n as f64).collect();
    let h: Vec<f64> = fa
        .iter()
        .zip(&ff)
        .map(|(a, f)| if f.norm() > 0.0 { (a / f).norm() } else { 0.0 })
        .collect();
    let amplitude: Vec<f64> = fa.iter().map(|a| 2.0 * a.norm() / n as f64).collect();

    let designed = chain.natural_frequencies_hz();
    let zeta = chain.damping_ratios();
    let bands = [(200.0, 1000.0), (1000.0, 4000.0)];
    let mut rows = Vec::new();
    let mut modes = Vec::new();
    let mut ok = true;
    for (m, &(lo, hi)) in bands.iter().enumerate() {
        let Some((f0, z)) = identify(&freqs, &h, lo, hi) else {
            eprintln!("no peak in {lo}-{hi} Hz");
            std::process::exit(1);
        };
        let dissertation = RIG_NATURAL_FREQUENCIES_HZ[m];
        let off = f0 / dissertation - 1.0;
        let z_off = z / zeta[m] - 1.0;
        ok &= off.abs() < 0.02 && z_off.abs() < 0.2;
        // The accelerance's own peak (closed form, fine search) for comparison.
        let exact_peak = (0..20_001)
            .map(|i| lo + (hi - lo) * i as f64 / 20_000.0)
            .max_by(|a, b| {
                chain
                    .accelerance(*a)
                    .norm()
                    .total_cmp(&chain.accelerance(*b).norm())
            })
            .unwrap_or(f64::NAN);
        rows.push(vec![
            format!("{}", m + 1),
            format!("{dissertation:.0}"),
            format!("{:.1}", designed[m]),
            format!("{exact_peak:.1}"),
            format!("{f0:.1}"),
            format!("{:+.2} %", 100.0 * off),
            format!("{:.2} %", 100.0 * zeta[m]),
            format!("{:.2} %", 100.0 * z),
        ]);
        modes.push(json!({
            "dissertation_hz": dissertation, "undamped_hz": designed[m],
            "accelerance_peak_hz": exact_peak, "identified_hz": f0,
            "damping_ratio": zeta[m], "identified_damping_ratio": z,
        }));
    }
    print_table(
        &[
            "mode",
            "dissertation Hz",
            "model undamped Hz",
            "|H| peak (closed form) Hz",
            "identified Hz",
            "vs dissertation",
            "model ζ",
            "half-power ζ",
        ],
        &rows,
    );
    let peak_accel = accel.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    println!(
        "hammer {PEAK_N} N × {:.1} ms half-sine on the housing ({:.1} kg on {:.1} kg); peak \
         housing acceleration {peak_accel:.1} m/s²; frequency resolution {:.1} Hz",
        CONTACT_S * 1e3,
        chain.housing_mass_kg,
        chain.frame_mass_kg,
        fs / n as f64
    );

    let shown = (0.06 * fs) as usize;
    let time: Vec<f64> = (0..shown).map(|i| i as f64 / fs * 1e3).collect();
    let waveform = LinePlot::new(
        "Fig. 19: housing acceleration after a hammer impact",
        "time (ms)",
        "acceleration (m/s²)",
    )
    .with_series(Series::line("housing", time, accel[..shown].to_vec()));
    let top = freqs
        .iter()
        .position(|&f| f > 5000.0)
        .unwrap_or(freqs.len());
    let db: Vec<f64> = amplitude[1..top]
        .iter()
        .map(|a| 20.0 * a.max(1e-12).log10())
        .collect();
    let mut spectrum_plot = LinePlot::new(
        "Fig. 20: spectrum of the hammer response, natural frequencies marked",
        "frequency (Hz)",
        "amplitude (dB re 1 m/s²)",
    )
    .with_series(Series::line("housing", freqs[1..top].to_vec(), db));
    for f in RIG_NATURAL_FREQUENCIES_HZ {
        spectrum_plot = spectrum_plot.with_marker(format!("{f:.0} Hz (dissertation)"), f);
    }
    let svg = opts.write_figure(
        "fig19_20_hammer_test.svg",
        &[Panel::Lines(waveform), Panel::Lines(spectrum_plot)],
        1,
        (900, 800),
    );
    let json_path = opts.write_json(
        "fig19_20_hammer_test.json",
        &json!({
            "fs_hz": fs, "duration_s": duration,
            "hammer": {"peak_n": PEAK_N, "contact_s": CONTACT_S, "at": "housing"},
            "structure": {
                "housing_mass_kg": chain.housing_mass_kg, "frame_mass_kg": chain.frame_mass_kg,
                "housing_stiffness_n_m": chain.housing_stiffness_n_m,
                "frame_stiffness_n_m": chain.frame_stiffness_n_m,
            },
            "peak_acceleration_m_s2": peak_accel,
            "modes": modes,
        }),
    );
    println!("wrote {} and {}", svg.display(), json_path.display());
    if !ok {
        eprintln!("an identified mode is off its reference (2 % in frequency, 20 % in damping)");
        std::process::exit(1);
    }
}
