//! Figure 44: with 0.1 s of data the feature plot still places the fault line in its region;
//! the largest bin of a power spectrum of the same samples (bins wider than the spacing of
//! the regions) does not, except in one of the five records. Synthetic (Table 1 bearing, 76.8 kHz) and real (CWRU, 12 kHz) records.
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

/// Asserts that the plain feature plot's maximum lies in `fault`'s region; returns the
/// region of the PSD's maximum.
fn check(
    signal: &[f64],
    fs: f64,
    bearing: BearingKinematics,
    shaft: f64,
    fault: &str,
) -> Option<String> {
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
    // The Welch PSD of the same samples (its bins are 37.5 Hz wide at 76.8 kHz and 23.4 Hz
    // at 12 kHz, wider than the 21–23 Hz between the closest regions): the region of its
    // largest bin in the search range.
    let (_, psd) = analysis
        .run_spectral(signal, fs, SpectralMethod::Welch)
        .unwrap();
    region_of_maximum(&psd.frequencies_hz, &psd.values, &r)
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
        // The dissertation's claim: the spectrum of 0.1 s cannot place the line.
        let psd = check(&x, 76_800.0, bearing, 35.0, name);
        assert_ne!(
            psd.as_deref(),
            Some(name),
            "the PSD's maximum isolates {name}"
        );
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
    let mut psd_right = 0;
    for (name, fault) in [
        ("cwru_de12k_ir021_0hp_209", "inner_race"),
        ("cwru_de12k_or021at6_0hp_234", "outer_race"),
    ] {
        let r = manifest.iter().find(|r| r.name == name).unwrap();
        let mut x = cwru_samples(&dir, r).unwrap();
        x.truncate(1200);
        let psd = check(
            &x,
            r.sampling_hz,
            BearingKinematics::skf_6205(),
            r.rpm / 60.0,
            fault,
        );
        psd_right += usize::from(psd.as_deref() == Some(fault));
    }
    // The PSD's maximum is in the right region for the inner-race record (BPFI 162 Hz, its
    // bin 152–176 Hz) but not for the outer-race one: it cannot be relied on, while the
    // feature plot places both (docs/REPRODUCTION.md, fig. 44).
    assert!(psd_right < 2, "the PSD placed both records' lines");
}
