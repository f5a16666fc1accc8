//! Preprocessing against closed forms: the decimation filter's response, decimated tones,
//! derivatives, whitening and the band-pass.

mod common;
use common::lcg;
use featureplot::preprocess::{band_pass, decimate, decimation_filter, whiten};
use featureplot::Preprocessing;

/// |H(f)| of an FIR at frequency `f` (cycles/sample), by direct evaluation.
fn response(h: &[f64], f: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for (k, &c) in h.iter().enumerate() {
        let w = 2.0 * std::f64::consts::PI * f * k as f64;
        re += c * w.cos();
        im -= c * w.sin();
    }
    re.hypot(im)
}

#[test]
fn decimation_filter_meets_its_specification() {
    // Factor 0 is a typed error, not a NaN filter.
    assert!(matches!(
        decimation_filter(0),
        Err(featureplot::FeatureError::InvalidSetting { .. })
    ));
    for factor in [2, 4, 5] {
        let h = decimation_filter(factor).unwrap();
        assert_eq!(h.len() % 2, 1);
        // Linear phase: symmetric taps.
        for k in 0..h.len() / 2 {
            assert!((h[k] - h[h.len() - 1 - k]).abs() < 1e-15);
        }
        let nyq = 0.5 / factor as f64;
        // Passband to 80 % of the new Nyquist frequency: ripple below 0.01 dB.
        for i in 0..=40 {
            let f = 0.8 * nyq * i as f64 / 40.0;
            let g = response(&h, f);
            assert!(
                (20.0 * g.log10()).abs() < 0.01,
                "factor {factor}: {g} at {f}"
            );
        }
        // Stopband from the new Nyquist frequency: at least 79 dB down (design 80 dB).
        for i in 0..=200 {
            let f = nyq + (0.5 - nyq) * i as f64 / 200.0;
            let g = response(&h, f);
            assert!(
                20.0 * g.log10() < -79.0,
                "factor {factor}: {} dB at {f}",
                20.0 * g.log10()
            );
        }
    }
}

#[test]
fn decimation_keeps_in_band_tones_and_removes_aliases() {
    // 48 kHz: a 1 kHz tone (kept) and a 10 kHz tone (above the new 6 kHz Nyquist, would
    // alias to 2 kHz with sample dropping).
    let fs = 48_000.0;
    let x: Vec<f64> = (0..48_000)
        .map(|i| {
            let t = i as f64 / fs;
            (2.0 * std::f64::consts::PI * 1000.0 * t).sin()
                + (2.0 * std::f64::consts::PI * 10_000.0 * t).sin()
        })
        .collect();
    let y = decimate(&x, 4).unwrap();
    assert_eq!(y.len(), 12_000);
    // Away from the ends, y equals the 1 kHz tone at the decimated instants (zero delay).
    let mut worst: f64 = 0.0;
    for (m, v) in y.iter().enumerate().skip(200).take(11_600) {
        let t = m as f64 * 4.0 / fs;
        worst = worst.max((v - (2.0 * std::f64::consts::PI * 1000.0 * t).sin()).abs());
    }
    assert!(worst < 1e-3, "residual {worst}");
}

#[test]
fn derivatives_are_scaled_backward_differences() {
    let fs = 1000.0;
    let x: Vec<f64> = (0..100).map(|i| (i as f64 / fs).powi(2)).collect();
    let pre = Preprocessing {
        remove_mean: false,
        rectify: false,
        ..Preprocessing::default()
    }
    .with_derivative(2)
    .unwrap();
    let (d2, fs2) = pre.apply(&x, fs).unwrap();
    assert_eq!(fs2, fs);
    assert_eq!(d2.len(), 98);
    // The second difference of t² times fs² is exactly 2.
    for v in d2 {
        assert!((v - 2.0).abs() < 1e-6);
    }
}

#[test]
fn whitening_flattens_the_magnitude_spectrum_and_keeps_impulses() {
    // A strong tone plus a single impulse: after whitening the tone no longer dominates and
    // the impulse is the largest sample.
    let n = 4096;
    let mut x: Vec<f64> = (0..n).map(|i| 10.0 * (0.3 * i as f64).sin()).collect();
    x[1000] += 5.0;
    let w = whiten(&x);
    let argmax = w
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap()
        .0;
    assert_eq!(argmax, 1000);
    // Unit magnitude in every bin: total energy is 1 (Parseval with the 1/N normalisation).
    let energy: f64 = w.iter().map(|v| v * v).sum();
    assert!((energy - 1.0).abs() < 1e-9, "{energy}");
}

#[test]
fn whitening_leaves_no_impulse_at_the_records_wrap() {
    // Twenty unit sines at 0.01–0.1 cycles/sample, not periodic in the record, over a white
    // floor 40 dB down (σ = 0.01). The FFT sees a step at the record's wrap; its leakage
    // falls only as 1/f and lies far above the floor beyond the lines, so whitening (every
    // bin at unit magnitude) makes the step the whitened record's largest impulse. Without
    // the end taper, by a NumPy check of this construction (seeds 1–5 and 7), the first and
    // last 50 samples hold 70–85 % of the whitened energy and their largest value is
    // 11–18 × the largest elsewhere. The half-Hann ramps make the leakage fall as 1/f³
    // beyond about N/m bins (m the ramp's length), near the floor: with them (the same
    // check) 4.8–7.5 % and 0.60–1.60 ×.
    let n = 8192;
    for seed in [1, 2, 3, 4, 5, 7] {
        let u = lcg(seed, 40 + n);
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64;
                let lines: f64 = (0..20)
                    .map(|j| {
                        let f = 0.01 + 0.09 * u[j];
                        (2.0 * std::f64::consts::PI * (f * t + u[20 + j])).sin()
                    })
                    .sum();
                lines + 0.01 * 12f64.sqrt() * (u[40 + i] - 0.5)
            })
            .collect();
        let w = whiten(&x);
        let edge = 50;
        let abs_max = |s: &[f64]| s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let ends = abs_max(&w[..edge]).max(abs_max(&w[n - edge..]));
        let interior = abs_max(&w[edge..n - edge]);
        assert!(
            ends < 2.0 * interior,
            "seed {seed}: ends {ends}, interior {interior}"
        );
        let end_energy: f64 = w[..edge].iter().chain(&w[n - edge..]).map(|v| v * v).sum();
        assert!(end_energy < 0.15, "seed {seed}: {end_energy}");
    }
}

#[test]
fn band_pass_keeps_the_band() {
    let fs = 1000.0;
    let x: Vec<f64> = (0..1000)
        .map(|i| {
            let t = i as f64 / fs;
            (2.0 * std::f64::consts::PI * 50.0 * t).sin()
                + (2.0 * std::f64::consts::PI * 200.0 * t).sin()
        })
        .collect();
    let y = band_pass(&x, fs, 150.0, 250.0).unwrap();
    for (i, v) in y.iter().enumerate() {
        let t = i as f64 / fs;
        assert!((v - (2.0 * std::f64::consts::PI * 200.0 * t).sin()).abs() < 1e-9);
    }
}

#[test]
fn derivative_gain_is_the_backward_difference_transfer_function() {
    // H(z) = fs (1 − z⁻¹) per order, H(e^{iω}) = 2 fs sin(ω/2) e^{i(π/2 − ω/2)}: a sampled
    // sine sin(ωn + φ) comes out, sample by sample, as 2fs sin(ω/2) cos(ω(n − ½) + φ)
    // (order 1, from n = 1) and −(2fs sin(ω/2))² sin(ω(n − 1) + φ) (order 2, from n = 2).
    // Against the ideal differentiator's 2πf the gain is 0.25 % low at 3 kHz and 10 % low at
    // fs/4 (76.8 kHz).
    let fs = 76_800.0;
    let phi = 0.3;
    for f in [35.0, 3000.0, 19_200.0] {
        let w = std::f64::consts::TAU * f / fs;
        let x: Vec<f64> = (0..2048).map(|i| (w * i as f64 + phi).sin()).collect();
        let g = 2.0 * fs * (0.5 * w).sin();
        for order in [1u8, 2] {
            let pre = Preprocessing {
                remove_mean: false,
                rectify: false,
                ..Preprocessing::default()
            }
            .with_derivative(order)
            .unwrap();
            let (y, _) = pre.apply(&x, fs).unwrap();
            assert_eq!(y.len(), x.len() - order as usize);
            for (k, v) in y.iter().enumerate() {
                let n = (k + order as usize) as f64;
                let want = match order {
                    1 => g * (w * (n - 0.5) + phi).cos(),
                    _ => -g * g * (w * (n - 1.0) + phi).sin(),
                };
                // Differences of O(1) samples times fs^order: round-off ~ fs^order · 1e-16.
                let tol = 1e-12 * fs.powi(order as i32);
                assert!(
                    (v - want).abs() < tol,
                    "f {f} order {order} n {n}: {v} vs {want}"
                );
            }
        }
    }
}

#[test]
fn decimation_factor_is_an_integer_rate_ratio_of_two_or_more() {
    use featureplot::preprocess::decimation_factor;
    assert_eq!(decimation_factor(48_000.0, 12_000.0), Some(4));
    assert_eq!(decimation_factor(97_656.0, 48_828.0), Some(2));
    assert_eq!(decimation_factor(12_000.0, 12_000.0), None);
    assert_eq!(decimation_factor(44_100.0, 12_000.0), None);
    assert_eq!(decimation_factor(12_000.0, 48_000.0), None);
    // Within 10⁻⁹ of an integer ratio counts, beyond it does not.
    assert_eq!(
        decimation_factor(48_000.0 * (1.0 + 1e-12), 12_000.0),
        Some(4)
    );
    assert_eq!(decimation_factor(48_000.0 * (1.0 + 1e-6), 12_000.0), None);
}
