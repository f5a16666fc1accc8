//! Figure 44: with 0.1 s of data the feature plot still places the fault line in its region;
//! a power spectrum of the same samples cannot, since its bins are wider than the spacing
//! of the regions. Synthetic (Table 1 bearing, 76.8 kHz) and real (CWRU, 12 kHz) records.
//! The feature plot here is the dissertation's plain |x − x̄| plot: with 0.1 s the
//! pre-whitening of the default analysis has too few samples per frequency bin (see
//! docs/REPRODUCTION.md).

use machdiag::featureplot::{
    AnalysisResult, BearingAnalysis, BearingKinematics, FaultKind, Feature, SpectralMethod,
    SyntheticBearing,
};
use machdiag::input::{cwru_dir, cwru_manifest, cwru_samples};

/// The region containing the largest value of a curve over the search range.
fn region_of_maximum(freqs: &[f64], values: &[f64], r: &AnalysisResult) -> Option<String> {
    let (lo, hi) = r.diagnosis.search_hz;
    let (f, _) = freqs
        .iter()
        .zip(values)
        .filter(|(f, v)| **f >= lo && **f <= hi && v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    r.regions
        .iter()
        .find(|g| *f >= g.low_hz() && *f <= g.high_hz())
        .map(|g| g.name.clone())
}

fn check(signal: &[f64], fs: f64, bearing: BearingKinematics, shaft: f64, fault: &str) {
    let mut analysis = BearingAnalysis::new(bearing, shaft).unwrap();
    analysis.preprocessing = analysis.preprocessing.clone().with_whitening(false);
    let r = analysis.run(signal, fs, None).unwrap();
    let fp = region_of_maximum(
        &r.plot.frequencies_hz(),
        r.plot.values(Feature::ShapeFactor).unwrap(),
        &r,
    );
    assert_eq!(
        fp.as_deref(),
        Some(fault),
        "feature plot of {} samples",
        signal.len()
    );
    // The PSD of the same samples: its bin is wider than the gap between the closest regions.
    let (_, psd) = analysis
        .run_spectral(signal, fs, SpectralMethod::Welch)
        .unwrap();
    let mut centers: Vec<f64> = r.regions.iter().map(|g| g.center_hz).collect();
    centers.sort_by(f64::total_cmp);
    let closest = centers
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    assert!(
        psd.resolution_hz() > closest,
        "{} Hz bins vs {closest} Hz",
        psd.resolution_hz()
    );
    // A bin wider than the gap cannot tell the two regions apart: whatever lies in it is
    // attributed to both (for the CWRU inner-race record the raw spectrum's largest bin does
    // fall on BPFI, but it also covers the ball region; see docs/REPRODUCTION.md).
    let bin_of = |f: f64| (f / psd.resolution_hz()).round() as i64;
    let bins: Vec<i64> = centers.iter().map(|&c| bin_of(c)).collect();
    assert!(
        bins.windows(2).any(|w| w[1] - w[0] <= 1),
        "adjacent regions in neighbouring bins: {bins:?}"
    );
}

#[test]
fn synthetic_tenth_of_a_second() {
    let bearing = BearingKinematics::mb_er16k();
    for (k, (kind, amp, name)) in [
        (FaultKind::InnerRace, 6.0, "inner_race"),
        (FaultKind::Ball, 4.0, "ball"),
        (FaultKind::OuterRace, 2.0, "outer_race"),
    ]
    .into_iter()
    .enumerate()
    {
        let x = SyntheticBearing::new(bearing, 35.0, 76_800.0, 0.1)
            .with_fault(kind, amp)
            .with_seed(300 + k as u64)
            .generate()
            .unwrap();
        assert_eq!(x.len(), 7680);
        check(&x, 76_800.0, bearing, 35.0, name);
    }
}

#[test]
fn cwru_tenth_of_a_second() {
    let dir = cwru_dir();
    let manifest = match cwru_manifest(&dir) {
        Ok(m) => m,
        // A clone of the repository alone has no data: noted, not failed, unless
        // MACHDIAG_CWRU_DIR asks for it.
        Err(e) if std::env::var_os("MACHDIAG_CWRU_DIR").is_none() => {
            eprintln!("skipped: CWRU data folder {} absent ({e})", dir.display());
            return;
        }
        Err(e) => panic!("CWRU data folder {} missing: {e}", dir.display()),
    };
    for (name, fault) in [
        ("cwru_de12k_ir021_0hp_209", "inner_race"),
        ("cwru_de12k_or021at6_0hp_234", "outer_race"),
    ] {
        let r = manifest.iter().find(|r| r.name == name).unwrap();
        let mut x = cwru_samples(&dir, r).unwrap();
        x.truncate(1200);
        check(
            &x,
            r.sampling_hz,
            BearingKinematics::skf_6205(),
            r.rpm / 60.0,
            fault,
        );
    }
}
