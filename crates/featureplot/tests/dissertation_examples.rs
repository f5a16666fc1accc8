//! The dissertation's worked examples and tables (chapter 4), and closed forms.

use featureplot::{feature_plot, BearingKinematics, Feature, SegmentRange};

/// Section 4.2.2: 3141 samples of sin at f_s = 3141 Hz for 1 s, |sin| at 10 Hz.
fn sine() -> Vec<f64> {
    (0..3141)
        .map(|i| {
            (10.0 * std::f64::consts::PI * i as f64 / 3141.0)
                .sin()
                .abs()
        })
        .collect()
}

#[test]
fn sine_example_shape_factors_and_peak() {
    let plot = feature_plot(
        &sine(),
        3141.0,
        SegmentRange::Full,
        Feature::ShapeFactor.into(),
    )
    .unwrap();
    let sf = plot.values(Feature::ShapeFactor).unwrap();
    let at = |n: usize| sf[n - 2];
    // Closed form: the shape factor of |sin| over whole periods is π/(2√2) = 1.1107
    // (dissertation: 1.116). n = 314 is 0.9997 of a period (314.1 samples), so the sampled
    // value lies 1.6e-4 below it; asserted to 5e-4.
    let closed = std::f64::consts::PI / (2.0 * 2.0_f64.sqrt());
    assert!(
        (at(314) / closed - 1.0).abs() < 5e-4,
        "n = 314: {}",
        at(314)
    );
    // Segments overlapping out of phase (dissertation: 1.005 at n = 471 and 785): 1.5 and
    // 2.5 periods, so the averaged segment is (|sin θ| + |cos θ|)/2, whose shape factor is
    // √(1 + 2/π)/(4/π) = 1.004763 (mean 2/π, mean square (1 + 2/π)/4). Sampled: 6e-6
    // below it; asserted to 2e-5, which a flat segment (shape factor 1) misses by 240×.
    let overlapped = (1.0 + 2.0 / std::f64::consts::PI).sqrt() / (4.0 / std::f64::consts::PI);
    for n in [471, 785] {
        assert!(
            (at(n) / overlapped - 1.0).abs() < 2e-5,
            "n = {n}: {}",
            at(n)
        );
    }
    // The same values by NumPy (reshape and mean over the segments, then √mean(d²)/mean(d)).
    assert!((at(471) - 1.0047573722312766).abs() < 1e-12, "{}", at(471));
    assert!((at(785) - 1.0047578818480385).abs() < 1e-12, "{}", at(785));
    assert!((at(314) - 1.1105449425547083).abs() < 1e-12, "{}", at(314));
    // The first harmonic from the left lies within ±1 % of n = 314 (one period of |sin|).
    let window = 250..400;
    let peak = window
        .clone()
        .max_by(|&a, &b| at(a).total_cmp(&at(b)))
        .unwrap();
    assert!(
        (peak as f64 - 314.0).abs() <= 0.01 * 314.0,
        "peak at n = {peak}"
    );
    // Frequency axis: the peak maps to 3141/314 ≈ 10 Hz.
    assert!((3141.0 / peak as f64 - 10.0).abs() < 0.1);
    // The full plot runs over 2 ≤ n ≤ N/2.
    assert_eq!(plot.segment_sizes().first(), Some(&2));
    assert_eq!(plot.segment_sizes().last(), Some(&1570));
}

#[test]
fn table_1_bearing_fault_frequencies_at_35_hz() {
    // Dissertation Table 5 (its rounding): BPFI 189.28, BF 166.32, BPFO 125.72, FTF 13.96 Hz.
    // Recomputed from Table 1's geometry (d = 7.94 mm, D = 39.32 mm, Z = 9):
    // 189.30, 166.26, 125.70, 13.97 Hz.
    let f = BearingKinematics::mb_er16k()
        .fault_frequencies(35.0)
        .unwrap();
    let r: f64 = 7.94 / 39.32;
    assert!((f.bpfi_hz - 4.5 * 35.0 * (1.0 + r)).abs() < 1e-12);
    assert!((f.bpfi_hz - 189.3).abs() < 0.05);
    assert!((f.bpfo_hz - 125.7).abs() < 0.05);
    assert!((f.ball_fault_hz - 166.3).abs() < 0.05);
    assert!((f.ftf_hz - 13.97).abs() < 0.01);
    for (ours, printed) in [
        (f.bpfi_hz, 189.28),
        (f.bpfo_hz, 125.72),
        (f.ball_fault_hz, 166.32),
        (f.ftf_hz, 13.96),
    ] {
        assert!((ours / printed - 1.0).abs() < 5e-4, "{ours} vs {printed}");
    }
    // Table 5's segment sizes at 76.8 kHz: n = fs/f = 406 (IRF), 462 (BF), 611 (ORF).
    assert_eq!((76_800.0 / f.bpfi_hz).round(), 406.0);
    assert_eq!((76_800.0 / f.ball_fault_hz).round(), 462.0);
    assert_eq!((76_800.0 / f.bpfo_hz).round(), 611.0);
}

#[test]
fn cwru_bearing_multipliers() {
    // CWRU's published multiples of the shaft frequency (README of the data set).
    let de = BearingKinematics::skf_6205()
        .fault_frequencies(1.0)
        .unwrap();
    assert!((de.bpfi_hz - 5.4152).abs() < 5e-4);
    assert!((de.bpfo_hz - 3.5848).abs() < 5e-4);
    assert!((de.ftf_hz - 0.39828).abs() < 5e-5);
    assert!((de.ball_fault_hz - 4.7135).abs() < 5e-4);
    assert!((de.bsf_hz - 2.357).abs() < 5e-4);
    let fe = BearingKinematics::skf_6203()
        .fault_frequencies(1.0)
        .unwrap();
    assert!((fe.bpfi_hz - 4.9469).abs() < 5e-4);
    assert!((fe.bpfo_hz - 3.0530).abs() < 5e-4);
    assert!((fe.ftf_hz - 0.3817).abs() < 5e-4);
    assert!((fe.ball_fault_hz - 3.9874).abs() < 5e-4);
    // Sidebands: BPFI ± f_r.
    assert_eq!(de.bpfi_sideband(1, -1), de.bpfi_hz - 1.0);
    assert_eq!(de.bpfo_harmonic(2), 2.0 * de.bpfo_hz);
}

#[test]
fn features_of_closed_form_signals() {
    use featureplot::{features, FeatureSet};
    // A square wave ±1: mean 0, RMS 1, peak 1, crest 1, kurtosis 1, skewness 0, MAD 1.
    let sq: Vec<f64> = (0..1000)
        .map(|i| if (i / 10) % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let v = features(
        &sq,
        "mean rms kurtosis skewness peak_value crest_factor mean_absolute_deviation"
            .split(' ')
            .map(|n| Feature::from_name(n).unwrap())
            .collect::<FeatureSet>(),
    )
    .unwrap();
    assert_eq!(v.get(Feature::Mean), 0.0);
    assert_eq!(v.get(Feature::Rms), 1.0);
    assert_eq!(v.get(Feature::PeakValue), 1.0);
    assert_eq!(v.get(Feature::CrestFactor), 1.0);
    assert!((v.get(Feature::Kurtosis) - 1.0).abs() < 1e-15);
    assert_eq!(v.get(Feature::Skewness), 0.0);
    assert_eq!(v.get(Feature::MeanAbsoluteDeviation), 1.0);
    assert!(v.get(Feature::ShapeFactor).is_nan(), "not requested");
    // |sin| over whole periods: impulse factor = peak/mean = (1/2)/(2/π) = π/4 ... with
    // peak (max − min)/2 = 1/2 and mean 2/π.
    let s: Vec<f64> = (0..100_000)
        .map(|i| (std::f64::consts::PI * i as f64 / 1000.0).sin().abs())
        .collect();
    let v = features(&s, FeatureSet::all()).unwrap();
    assert!((v.get(Feature::Mean) - 2.0 / std::f64::consts::PI).abs() < 1e-6);
    assert!((v.get(Feature::ImpulseFactor) - std::f64::consts::PI / 4.0).abs() < 1e-6);
}
