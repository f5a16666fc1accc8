//! The dissertation's figure layouts (figs. 36–43) for a diagnosis: waveform, time feature
//! plot, frequency feature plot with shaded fault regions, and indicator bars.

use std::path::Path;

use featureplot::{AnalysisResult, Feature, FeaturePlot};

use crate::plot::{write_svg, BarPlot, HeatMap, LinePlot, MarginPlot, Panel, PlotError, Series};

/// Waveform panel of the first `seconds` of a signal (at most 20,000 points drawn).
pub fn waveform_panel(title: &str, signal: &[f64], fs: f64, seconds: f64, unit: &str) -> LinePlot {
    let n = ((seconds * fs) as usize)
        .clamp(1, signal.len().max(1))
        .min(signal.len());
    let step = (n / 20_000).max(1);
    let t: Vec<f64> = (0..n).step_by(step).map(|i| i as f64 / fs).collect();
    let y: Vec<f64> = (0..n).step_by(step).map(|i| signal[i]).collect();
    LinePlot::new(title, "time (s)", unit).with_series(Series::line("", t, y))
}

/// The diagnosis figures' waveform panel: the record's first 0.1 s (all of a shorter one),
/// its title saying which window of how long a record is shown, the axis in `unit`.
fn record_start_panel(title: &str, signal: &[f64], fs: f64, unit: &str) -> LinePlot {
    let duration = signal.len() as f64 / fs;
    let shown = duration.min(0.1);
    waveform_panel(
        &format!("{title}: waveform, first {shown:.3} s of {duration:.2} s shown"),
        signal,
        fs,
        shown,
        &format!("acceleration ({unit})"),
    )
}

/// Time feature plot panel: the feature against the segment size n.
pub fn time_feature_panel(title: &str, plot: &FeaturePlot, feature: Feature) -> LinePlot {
    let n: Vec<f64> = plot.segment_sizes().iter().map(|&n| n as f64).collect();
    let v = plot
        .values(feature)
        .map(<[f64]>::to_vec)
        .unwrap_or_default();
    LinePlot::new(title, "segment size n (samples)", feature.name())
        .with_series(Series::line("", n, v))
}

/// Frequency feature plot panel with the fault regions shaded.
pub fn frequency_feature_panel(
    title: &str,
    plot: &FeaturePlot,
    feature: Feature,
    result: &AnalysisResult,
) -> LinePlot {
    let f = plot.frequencies_hz();
    let v = plot
        .values(feature)
        .map(<[f64]>::to_vec)
        .unwrap_or_default();
    let mut p = LinePlot::new(title, "frequency f = fs/n (Hz)", feature.name())
        .with_series(Series::line("", f, v));
    for r in &result.regions {
        p = p.with_band(r.name.replace('_', " "), r.low_hz(), r.high_hz());
    }
    p
}

/// Indicator bars (absolute and normalised).
pub fn indicator_panels(result: &AnalysisResult) -> [BarPlot; 2] {
    let names: Vec<String> = result
        .diagnosis
        .indicators
        .iter()
        .map(|i| i.name.replace('_', " "))
        .collect();
    let values: Vec<f64> = result
        .diagnosis
        .indicators
        .iter()
        .map(|i| i.value.max(0.0))
        .collect();
    let percent: Vec<f64> = result
        .diagnosis
        .indicators
        .iter()
        .map(|i| i.percent)
        .collect();
    [
        BarPlot {
            title: format!(
                "Fault indicators (threshold {})",
                result.diagnosis.threshold
            ),
            y_label: "indicator".into(),
            categories: names.clone(),
            groups: vec![("indicator".into(), values)],
        },
        BarPlot {
            title: "Normalised fault indicators".into(),
            y_label: "%".into(),
            categories: names,
            groups: vec![("share".into(), percent)],
        },
    ]
}

/// Writes the four-panel diagnosis figure: waveform, time and frequency feature plots (the
/// residual plot when a baseline was used), indicators. `unit` is the signal's unit (e.g.
/// "g", "m/s²").
///
/// # Errors
///
/// [`PlotError`] when the file cannot be written.
pub fn diagnosis_figure(
    path: &Path,
    title: &str,
    signal: &[f64],
    fs: f64,
    result: &AnalysisResult,
    feature: Feature,
    unit: &str,
) -> Result<(), PlotError> {
    let curve = result.residual.as_ref().unwrap_or(&result.plot);
    let kind = if result.residual.is_some() {
        "residual "
    } else {
        ""
    };
    let [bars, _] = indicator_panels(result);
    let panels = [
        Panel::Lines(record_start_panel(title, signal, fs, unit)),
        Panel::Lines(time_feature_panel(
            &format!("{kind}time feature plot"),
            curve,
            feature,
        )),
        Panel::Lines(frequency_feature_panel(
            &format!(
                "{kind}frequency feature plot, verdict {}",
                result.diagnosis.verdict.name()
            ),
            curve,
            feature,
            result,
        )),
        Panel::Bars(bars),
    ];
    write_svg(path, &panels, 2, (640, 400))
}

/// Writes the engineer's figure of a fused diagnosis: the waveform window (labelled as such),
/// the squared envelope spectrum of the verdict's band with markers at the lines found and
/// the fault frequencies' search ranges shaded, the kurtogram as a heat map (when computed),
/// the feature plot, and every method's margin per fault with the threshold (negative
/// margins drawn below zero). `title` names the file and operating point; `unit` the signal's
/// unit (e.g. "g", "m/s²").
///
/// # Errors
///
/// [`PlotError`] when the file cannot be written.
pub fn fused_figure(
    path: &Path,
    title: &str,
    signal: &[f64],
    fs: f64,
    report: &featureplot::pipeline::DiagnosisReport,
    unit: &str,
) -> Result<(), PlotError> {
    use featureplot::methods::envelope::LineOffset;
    use featureplot::pipeline::CALIBRATED;
    use featureplot::FaultKind;
    let d = &report.decision;
    let mut panels = vec![Panel::Lines(record_start_panel(title, signal, fs, unit))];
    // The envelope spectrum of the strongest fault's best band.
    let env = &report.envelope;
    let freqs: Vec<f64> = (0..env.values.len()).map(|k| env.frequency_hz(k)).collect();
    // In units of the median noise floor (the spectrum's own scale is tiny and depends on the
    // band's width).
    let scale = {
        let mut f: Vec<f64> = env.floor.iter().copied().filter(|v| *v > 0.0).collect();
        f.sort_by(f64::total_cmp);
        f.get(f.len() / 2).copied().unwrap_or(1.0)
    };
    let strongest = d.faults.first();
    let mut ses = LinePlot::new(
        format!(
            "squared envelope spectrum, whitened, band {:.0}-{:.0} Hz{}{}",
            env.band_hz.0,
            env.band_hz.1,
            strongest.map_or(String::new(), |f| format!(" (best for {})", f.kind.name())),
            report.pieces.map_or(String::new(), |p| format!(
                ", {:.1} s piece {} of {}",
                p.seconds, p.shown, p.count
            ))
        ),
        "envelope frequency (Hz)",
        // The whitened signal's spectrum has unit magnitude: the SES has no unit of the
        // input's, and its ratio to the floor is what a line's evidence is read from.
        "|SES| / median floor (ratio; whitened signal)",
    )
    .with_series(Series::line(
        "spectrum",
        freqs.clone(),
        env.values.iter().map(|v| v / scale).collect(),
    ))
    .with_series(Series::line(
        "noise floor (local median)",
        freqs,
        env.floor.iter().map(|v| v / scale).collect(),
    ));
    for search in &report.searches {
        let (lo, hi) = search.fundamental_hz;
        ses = ses.with_band(search.kind.name().replace('_', " "), lo, hi);
    }
    if let Some(f) = strongest {
        let evidence = report
            .method(featureplot::pipeline::Method::EnvelopeBands)
            .and_then(|m| m.fault(f.kind));
        if let Some(e) = evidence {
            for l in &e.lines {
                let Some(m) = l.line else { continue };
                if m.bits < 1.0 {
                    continue;
                }
                let name = match l.offset {
                    LineOffset::Harmonic => format!("{}x", l.harmonic),
                    LineOffset::MinusShaft => format!("{}x-fr", l.harmonic),
                    LineOffset::PlusShaft => format!("{}x+fr", l.harmonic),
                    LineOffset::MinusTwoShaft => format!("{}x-2fr", l.harmonic),
                    LineOffset::PlusTwoShaft => format!("{}x+2fr", l.harmonic),
                    LineOffset::MinusCage => format!("{}x-FTF", l.harmonic),
                    LineOffset::PlusCage => format!("{}x+FTF", l.harmonic),
                    LineOffset::Half => "BSF".to_string(),
                    LineOffset::Cage => format!("{}FTF", l.harmonic),
                };
                ses = ses.with_marker(name, m.found_hz);
            }
        }
    }
    panels.push(Panel::Lines(ses));
    if let Some(k) = &report.kurtogram {
        let mut cells = Vec::new();
        for (row, level) in k.levels.iter().enumerate() {
            for (i, &v) in level.kurtosis.iter().enumerate() {
                let lo = i as f64 * level.bandwidth_hz;
                cells.push((lo, lo + level.bandwidth_hz, row as f64, row as f64 + 1.0, v));
            }
        }
        let best = report.band.map_or(String::new(), |b| {
            format!(
                ", most impulsive {:.0}-{:.0} Hz (kurtosis {:.1})",
                b.center_hz - b.bandwidth_hz / 2.0,
                b.center_hz + b.bandwidth_hz / 2.0,
                b.kurtosis
            )
        });
        panels.push(Panel::Heat(HeatMap {
            title: format!("kurtogram{best}"),
            x_label: "frequency (Hz)".into(),
            y_label: "level row (0, 1, 1.6, 2, ...)".into(),
            cells,
            y_down: true,
        }));
    }
    if let Some(fp) = &report.feature_plot {
        panels.push(Panel::Lines(frequency_feature_panel(
            "frequency feature plot (whitened, shape factor)",
            &fp.plot,
            Feature::ShapeFactor,
            fp,
        )));
    }
    let kinds = FaultKind::ALL;
    // Thresholds other than the calibrated defaults came from a healthy recording.
    let own_thresholds = report.methods.iter().any(|m| {
        m.faults
            .iter()
            .any(|f| f.threshold != CALIBRATED.get(m.method, f.kind))
    });
    panels.push(Panel::Margins(MarginPlot {
        title: format!(
            "margins (score / threshold{}): verdict {}",
            if own_thresholds {
                ", thresholds from the healthy recording"
            } else {
                ""
            },
            d.verdict.name()
        ),
        y_label: "margin".into(),
        categories: kinds.iter().map(|k| k.name().replace('_', " ")).collect(),
        groups: report
            .methods
            .iter()
            .map(|m| {
                // A feature-plot region on an order of a shaft whose comb the envelope shows
                // is not counted (`MethodFault::shaft_order`): the legend says so.
                let muted: Vec<String> = m
                    .faults
                    .iter()
                    .filter_map(|f| {
                        f.shaft_order
                            .map(|n| format!("{} on {n} × shaft", f.kind.name().replace('_', " ")))
                    })
                    .collect();
                let name = m.method.name().replace('_', " ");
                (
                    if muted.is_empty() {
                        name
                    } else {
                        format!("{name} (not counted: {})", muted.join(", "))
                    },
                    kinds
                        .iter()
                        .map(|&k| m.fault(k).map_or(f64::NAN, |f| f.margin))
                        .collect(),
                )
            })
            .collect(),
        threshold: Some(("threshold".into(), 1.0)),
    }));
    write_svg(path, &panels, 2, (720, 420))
}
