//! Figure 44: with only 0.1 s of data the frequency feature plot still resolves the first
//! harmonic of the fault frequency, where a power spectrum cannot: 7680 samples at 76.8 kHz
//! give a Welch PSD (2048-sample segments) a 37.5 Hz resolution, wider than the spacing of
//! the fault regions (BPFO 125.7, BF 166.3, BPFI 189.3 Hz), while the feature plot's
//! segment sizes n = 406, 462, 611 are steps of 0.5 Hz there. Synthetic IRF/BF/ORF, then
//! real CWRU drive-end records cut to 0.1 s (1200 samples at 12 kHz).
//!
//! `cargo run --release --example fig44_short_record [-- --out DIR --quick]`

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::analysis::welch_segment;
use machdiag::featureplot::{
    AnalysisResult, BearingAnalysis, BearingKinematics, FaultKind, Feature, SpectralMethod,
    SyntheticBearing,
};
use machdiag::figures::frequency_feature_panel;
use machdiag::input::{cwru_dir, cwru_manifest, cwru_samples};
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn ind(r: &machdiag::featureplot::Diagnosis, n: &str) -> f64 {
    r.by_name(n).map_or(f64::NAN, |i| i.value)
}

/// The region holding the curve's largest value over the search range ("-" if none).
fn region_of_maximum(freqs: &[f64], values: &[f64], r: &AnalysisResult) -> String {
    let (lo, hi) = r.diagnosis.search_hz;
    let best = freqs
        .iter()
        .zip(values)
        .filter(|(f, v)| **f >= lo && **f <= hi && v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1));
    match best {
        None => "-".into(),
        Some((f, _)) => r
            .regions
            .iter()
            .find(|g| *f >= g.low_hz() && *f <= g.high_hz())
            .map_or("none".into(), |g| g.name.clone()),
    }
}

fn main() {
    let opts = ExampleOptions::from_args();
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let mut out = Vec::new();
    let mut record = |name: String,
                      signal: Vec<f64>,
                      fs: f64,
                      bearing: BearingKinematics,
                      shaft: f64,
                      panels: &mut Vec<Panel>| {
        let analysis = BearingAnalysis::new(bearing, shaft).expect("valid speed");
        let r: AnalysisResult = analysis.run(&signal, fs, None).expect("resolvable");
        let mut plain = analysis.clone();
        plain.preprocessing = plain.preprocessing.clone().with_whitening(false);
        let raw = plain.run(&signal, fs, None).expect("resolvable");
        let fp_max = region_of_maximum(
            &r.plot.frequencies_hz(),
            r.plot.values(Feature::ShapeFactor).unwrap_or(&[]),
            &r,
        );
        let raw_max = region_of_maximum(
            &raw.plot.frequencies_hz(),
            raw.plot.values(Feature::ShapeFactor).unwrap_or(&[]),
            &raw,
        );
        let (psd_d, psd) = analysis
            .run_spectral(&signal, fs, SpectralMethod::Welch)
            .expect("valid");
        let (lo, hi) = r.diagnosis.search_hz;
        let log_psd: Vec<f64> = psd.values.iter().map(|v| v.max(1e-300).log10()).collect();
        let psd_max = region_of_maximum(&psd.frequencies_hz, &log_psd, &r);
        panels.push(Panel::Lines(frequency_feature_panel(
            &format!("{name}: feature plot → {}", r.diagnosis.verdict.name()),
            &r.plot,
            Feature::ShapeFactor,
            &r,
        )));
        let (f, p): (Vec<f64>, Vec<f64>) = psd
            .frequencies_hz
            .iter()
            .zip(&psd.values)
            .filter(|(f, _)| **f >= 0.5 * lo && **f <= 1.5 * hi)
            .map(|(f, v)| (*f, v.max(1e-300).log10()))
            .unzip();
        let mut pp = LinePlot::new(
            format!(
                "{name}: Welch PSD ({:.1} Hz bins) → {}",
                psd.resolution_hz(),
                psd_d.verdict.name()
            ),
            "frequency (Hz)",
            "log10 PSD",
        )
        .with_series(Series::points("", f.clone(), p.clone()))
        .with_series(Series::line("", f, p));
        for reg in &r.regions {
            pp = pp.with_band(reg.name.replace('_', " "), reg.low_hz(), reg.high_hz());
        }
        panels.push(Panel::Lines(pp));
        rows.push(vec![
            name.clone(),
            signal.len().to_string(),
            format!("{:.1}", psd.resolution_hz()),
            format!(
                "{} ({:.1}/{:.1}/{:.1})",
                r.diagnosis.verdict.name(),
                ind(&r.diagnosis, "inner_race"),
                ind(&r.diagnosis, "outer_race"),
                ind(&r.diagnosis, "ball")
            ),
            fp_max.clone(),
            raw_max.clone(),
            format!(
                "{} ({:.1}/{:.1}/{:.1})",
                psd_d.verdict.name(),
                ind(&psd_d, "inner_race"),
                ind(&psd_d, "outer_race"),
                ind(&psd_d, "ball")
            ),
            psd_max.clone(),
        ]);
        out.push(json!({"record": name, "samples": signal.len(), "sampling_hz": fs,
            "psd_resolution_hz": psd.resolution_hz(), "welch_segment": welch_segment(signal.len()),
            "feature_plot": {"verdict": r.diagnosis.verdict.name(), "inner_race": ind(&r.diagnosis, "inner_race"), "outer_race": ind(&r.diagnosis, "outer_race"), "ball": ind(&r.diagnosis, "ball")},
            "maximum_in_region": {"feature_plot": fp_max, "feature_plot_plain": raw_max, "welch_psd": psd_max},
            "welch_psd": {"verdict": psd_d.verdict.name(), "inner_race": ind(&psd_d, "inner_race"), "outer_race": ind(&psd_d, "outer_race"), "ball": ind(&psd_d, "ball")}}));
    };
    let bearing = BearingKinematics::mb_er16k();
    for (k, (name, kind, amp)) in [
        ("IRF", FaultKind::InnerRace, 6.0),
        ("BF", FaultKind::Ball, 4.0),
        ("ORF", FaultKind::OuterRace, 2.0),
    ]
    .into_iter()
    .enumerate()
    {
        let signal = SyntheticBearing::new(bearing, 35.0, 76_800.0, 0.1)
            .with_fault(kind, amp)
            .with_seed(300 + k as u64)
            .generate()
            .expect("valid settings");
        record(
            format!("synthetic {name}, 0.1 s"),
            signal,
            76_800.0,
            bearing,
            35.0,
            &mut panels,
        );
    }
    let dir = cwru_dir();
    match cwru_manifest(&dir) {
        Ok(manifest) => {
            let wanted = ["cwru_de12k_ir021_0hp_209", "cwru_de12k_or021at6_0hp_234"];
            let take = if opts.quick { 1 } else { 2 };
            for r in manifest
                .iter()
                .filter(|r| wanted.contains(&r.name.as_str()))
                .take(take)
            {
                let mut x = cwru_samples(&dir, r).expect("readable record");
                x.truncate((0.1 * r.sampling_hz) as usize);
                record(
                    format!("{}, 0.1 s", r.name),
                    x,
                    r.sampling_hz,
                    BearingKinematics::skf_6205(),
                    r.rpm / 60.0,
                    &mut panels,
                );
            }
        }
        Err(e) => eprintln!("CWRU data not found ({e}); real-data part skipped"),
    }
    print_table(
        &[
            "record",
            "samples",
            "PSD bin (Hz)",
            "feature plot (I/O/B)",
            "FP max in",
            "plain |x| FP max in",
            "Welch PSD (I/O/B)",
            "PSD max in",
        ],
        &rows,
    );
    let svg = opts.write_figure("fig44_short_record.svg", &panels, 2, (640, 360));
    let json = opts.write_json("fig44_short_record.json", &json!({"records": out}));
    println!("wrote {} and {}", svg.display(), json.display());
}
