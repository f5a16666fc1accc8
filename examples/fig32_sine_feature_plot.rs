//! Figure 32 (section 4.2.2): the feature plot of a sine. 3141 samples of sin at
//! f_s = 3141 Hz for 1 s; |sin| repeats at 10 Hz (314.1 samples). Panels: (A) the signal
//! and its absolute value, (B) averaged segments for n = 314, 471, 785, (C) the time
//! feature plot (shape factor against n), (D) the frequency feature plot (against f_s/n).
//!
//! `cargo run --release --example fig32_sine_feature_plot [-- --out DIR --quick]`

use machdiag::example_support::{print_table, ExampleOptions};
use machdiag::featureplot::feature_plot::average_segments;
use machdiag::featureplot::{feature_plot, Feature, SegmentRange};
use machdiag::plot::{LinePlot, Panel, Series};
use serde_json::json;

fn main() {
    let opts = ExampleOptions::from_args();
    let fs = 3141.0;
    let raw: Vec<f64> = (0..3141)
        .map(|i| (10.0 * std::f64::consts::PI * i as f64 / 3141.0).sin())
        .collect();
    let x: Vec<f64> = raw.iter().map(|v| v.abs()).collect();
    let plot = feature_plot(&x, fs, SegmentRange::Full, Feature::ShapeFactor.into())
        .expect("valid signal");
    let sf = plot.values(Feature::ShapeFactor).expect("computed");
    let at = |n: usize| sf[n - 2];
    let peak = (250..400)
        .max_by(|&a, &b| at(a).total_cmp(&at(b)))
        .expect("range");
    let closed = std::f64::consts::PI / (2.0 * 2.0_f64.sqrt());
    let rows = vec![
        vec![
            "314".into(),
            format!("{:.4}", at(314)),
            "1.116".into(),
            format!("π/(2√2) = {closed:.4}"),
        ],
        vec![
            "471".into(),
            format!("{:.4}", at(471)),
            "1.005".into(),
            String::new(),
        ],
        vec![
            "785".into(),
            format!("{:.4}", at(785)),
            "1.005".into(),
            String::new(),
        ],
        vec![
            format!("peak {peak}"),
            format!("{:.4}", at(peak)),
            "peak at 314".into(),
            format!("{:.2} Hz", fs / peak as f64),
        ],
    ];
    print_table(&["n", "shape factor", "dissertation", "closed form"], &rows);

    let t: Vec<f64> = (0..raw.len()).map(|i| i as f64 / fs).collect();
    let mut segments = LinePlot::new("(B) averaged segments d", "k (samples)", "d(k)");
    for n in [314, 471, 785] {
        let mut d = vec![0.0; n];
        average_segments(&x, n, &mut d);
        segments = segments.with_series(Series::line(
            format!("n = {n}"),
            (0..n).map(|k| k as f64).collect(),
            d,
        ));
    }
    let n_axis: Vec<f64> = plot.segment_sizes().iter().map(|&n| n as f64).collect();
    let (f_axis, f_values): (Vec<f64>, Vec<f64>) = plot
        .frequencies_hz()
        .into_iter()
        .zip(sf.iter().copied())
        .filter(|(f, _)| *f <= 60.0)
        .unzip();
    let svg = opts.write_figure(
        "fig32_sine_feature_plot.svg",
        &[
            Panel::Lines(
                LinePlot::new("(A) D = sin and |D|", "t (s)", "D")
                    .with_series(Series::line("sin", t.clone(), raw.clone()))
                    .with_series(Series::line("|sin|", t, x.clone())),
            ),
            Panel::Lines(segments),
            Panel::Lines(
                LinePlot::new("(C) time feature plot", "segment size n", "shape factor")
                    .with_series(Series::line("", n_axis, sf.to_vec()))
                    .with_marker("314", 314.0),
            ),
            Panel::Lines(
                LinePlot::new(
                    "(D) frequency feature plot",
                    "f = fs/n (Hz)",
                    "shape factor",
                )
                .with_series(Series::line("", f_axis, f_values))
                .with_marker("10 Hz", 10.0),
            ),
        ],
        2,
        (600, 400),
    );
    let json = opts.write_json(
        "fig32_sine_feature_plot.json",
        &json!({"samples": x.len(), "sampling_hz": fs,
            "shape_factor": {"n314": at(314), "n471": at(471), "n785": at(785)},
            "peak_segment_size": peak, "peak_frequency_hz": fs / peak as f64,
            "closed_form_n314": closed,
            "dissertation": {"n314": 1.116, "n471": 1.005, "n785": 1.005, "peak_segment_size": 314}}),
    );
    println!("wrote {} and {}", svg.display(), json.display());
}
