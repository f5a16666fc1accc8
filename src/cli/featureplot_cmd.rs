//! `machdiag featureplot`.

use std::path::PathBuf;

use clap::Args;
use machdiag::featureplot::{Feature, FeaturePlotter, FeatureSet, Preprocessing, SegmentRange};

use super::{load, parse_feature, write_file, CliError, InputArgs};

/// Arguments of `machdiag featureplot`.
#[derive(Debug, Args)]
pub struct FeaturePlotArgs {
    /// The recording.
    pub file: PathBuf,
    #[command(flatten)]
    pub input: InputArgs,
    /// Smallest segment size n (samples).
    #[arg(long, requires = "n_max", conflicts_with = "band_hz")]
    pub n_min: Option<usize>,
    /// Largest segment size n (samples).
    #[arg(long, requires = "n_min")]
    pub n_max: Option<usize>,
    /// Frequency band LO HI (Hz) instead of a segment-size range.
    #[arg(long, num_args = 2, value_names = ["LO", "HI"])]
    pub band_hz: Option<Vec<f64>>,
    /// Features to compute (repeatable; default shape_factor).
    #[arg(long = "feature", value_parser = parse_feature)]
    pub features: Vec<Feature>,
    /// Differentiate the signal 0, 1 or 2 times first.
    #[arg(long, default_value_t = 0)]
    pub derivative: u8,
    /// Decimate by this integer factor first (anti-alias filtered).
    #[arg(long, default_value_t = 1)]
    pub decimate: usize,
    /// Cepstral pre-whitening before rectification.
    #[arg(long)]
    pub whiten: bool,
    /// Do not rectify (|x − x̄|) the signal; ratio features then usually fail.
    #[arg(long)]
    pub no_rectify: bool,
    /// Output file (.csv or .json); default CSV on standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// JSON instead of CSV on standard output.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: FeaturePlotArgs) -> Result<(), CliError> {
    let (samples, fs) = load(&args.file, &args.input)?;
    if let Some(dead) = machdiag::featureplot::pipeline::BearingDiagnosis::no_signal(&samples) {
        return Err(CliError::Usage(format!(
            "{}: no vibration: the signal is constant ({}) - check the sensor",
            args.file.display(),
            dead.mean
        )));
    }
    for w in machdiag::featureplot::pipeline::checks::signal_warnings(&samples) {
        eprintln!("warning: {w}");
    }
    // Pasted copies of one stretch: the first (warned of above).
    let samples = machdiag::featureplot::pipeline::checks::first_copy(&samples).to_vec();
    let mut pre = Preprocessing::default()
        .with_derivative(args.derivative)?
        .with_decimation(args.decimate)?
        .with_whitening(args.whiten);
    pre.rectify = !args.no_rectify;
    let (y, fs) = pre.apply(&samples, fs)?;
    let range = match (&args.band_hz, args.n_min, args.n_max) {
        (Some(b), _, _) => SegmentRange::Band {
            low_hz: b[0],
            high_hz: b[1],
        },
        (None, Some(min), Some(max)) => SegmentRange::Samples { min, max },
        _ => SegmentRange::Full,
    };
    let set: FeatureSet = if args.features.is_empty() {
        Feature::ShapeFactor.into()
    } else {
        args.features.iter().copied().collect()
    };
    let plot = FeaturePlotter::new(set)?.compute(&y, fs, range)?;
    let features: Vec<Feature> = plot.features().to_vec();
    for &f in &features {
        let values = plot.values(f).unwrap_or_default();
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            return Err(CliError::Usage(format!(
                "{} is undefined (0/0) at n = {}: the preprocessed signal has segments that \
                 are all zero (a constant signal with --no-rectify, or drop-outs)",
                f.name(),
                plot.segment_sizes()[k]
            )));
        }
    }
    let freqs = plot.frequencies_hz();
    let as_json = args.json
        || args
            .out
            .as_ref()
            .is_some_and(|p| p.extension().is_some_and(|e| e == "json"));
    let text = if as_json {
        let mut obj = serde_json::Map::new();
        obj.insert("schema".into(), "machdiag.featureplot/1".into());
        obj.insert("sampling_hz".into(), fs.into());
        obj.insert("samples".into(), y.len().into());
        obj.insert(
            "n".into(),
            serde_json::to_value(plot.segment_sizes()).unwrap_or_default(),
        );
        obj.insert(
            "frequency_hz".into(),
            serde_json::to_value(&freqs).unwrap_or_default(),
        );
        for f in &features {
            obj.insert(
                f.name().into(),
                serde_json::to_value(plot.values(*f).unwrap_or(&[])).unwrap_or_default(),
            );
        }
        serde_json::to_string_pretty(&serde_json::Value::Object(obj)).unwrap_or_default() + "\n"
    } else {
        let mut s = String::from("n,frequency_hz,time_s");
        for f in &features {
            s.push(',');
            s.push_str(f.name());
        }
        s.push('\n');
        for (i, &n) in plot.segment_sizes().iter().enumerate() {
            s.push_str(&format!("{n},{},{}", freqs[i], n as f64 / fs));
            for f in &features {
                s.push_str(&format!(",{}", plot.values(*f).map_or(f64::NAN, |v| v[i])));
            }
            s.push('\n');
        }
        s
    };
    match &args.out {
        Some(path) => write_file(path, &text),
        None => {
            // A closed pipe (`| head -1`) ends the output quietly.
            use std::io::Write;
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            Ok(())
        }
    }
}
