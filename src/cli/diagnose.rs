//! `machdiag diagnose`.

use std::path::{Path, PathBuf};

use clap::Args;
use machdiag::featureplot::pipeline::checks::{first_copy, signal_warnings};
use machdiag::featureplot::pipeline::{
    BearingDiagnosis, DiagnosisReport, HealthyCalibration, ShaftSpeed,
};
use machdiag::featureplot::preprocess::{decimate, decimation_factor};
use machdiag::featureplot::{
    AnalysisResult, Baseline, BearingAnalysis, BearingKinematics, DiagnosisConfig, Feature, Verdict,
};
use machdiag::figures::{diagnosis_figure, fused_figure};
use machdiag::report::{
    calibration_json, feature_plot_json, figure_title, fused_json, no_signal_json,
    shorter_healthy_warning,
};
use machdiag::simulation::{BearingScenario, FaultSite};

use super::say;
use super::{load, load_all, parse_feature, BearingArgs, CliError, InputArgs, Loaded};

/// Arguments of `machdiag diagnose`.
#[derive(Debug, Args)]
pub struct DiagnoseArgs {
    /// The recording (CSV, WAV, MAT, raw f32/f64). Without it: a built-in simulated
    /// inner-race fault (the dynamic bearing model, about 2 s of computing).
    pub file: Option<PathBuf>,
    #[command(flatten)]
    pub input: InputArgs,
    #[command(flatten)]
    pub bearing: BearingArgs,
    /// Shaft speed (Hz). Without it, --rpm or --rpm-range: the speed a .mat file stores
    /// for its record (CWRU's X105RPM beside X105_DE_time, MFPT's bearing.rate beside
    /// bearing.gs)
    #[arg(long, conflicts_with = "rpm")]
    pub shaft_hz: Option<f64>,
    /// Shaft speed (rpm).
    #[arg(long, conflicts_with = "rpm_range")]
    pub rpm: Option<f64>,
    /// Only a range of shaft speeds is known, MIN:MAX in rpm (tacholess): the fault-line
    /// combs search the whole range.
    #[arg(long, value_parser = parse_rpm_range, conflicts_with = "shaft_hz")]
    pub rpm_range: Option<(f64, f64)>,
    /// Relative uncertainty of the given speed (the fault lines are searched within it plus
    /// the rolling elements' 2 % slip).
    #[arg(long, default_value_t = 0.02)]
    pub speed_uncertainty: f64,
    /// Which diagnosis: `fused` (squared envelope spectra of the whitened signal, whole band
    /// and the band where each fault's lines are clearest, and the feature plot; one
    /// decision) or `feature-plot` (the dissertation's method alone; also used with
    /// --baseline).
    #[arg(long, default_value = "fused", value_parser = ["fused", "feature-plot"])]
    pub method: String,
    /// A healthy recording of the same machine: the diagnosis uses the residual plot.
    #[arg(long)]
    pub baseline: Option<PathBuf>,
    /// Sampling rate of the baseline (default: the same as the recording's).
    #[arg(long)]
    pub baseline_fs: Option<f64>,
    /// A healthy recording of the same machine and sensor: the fused decision's envelope
    /// thresholds are calibrated on it (cut into pieces as long as FILE; each threshold is
    /// the pieces' largest score plus the bits that bring the false alarm to
    /// --false-alarm, at most the default 20 bits).
    #[arg(long, conflicts_with = "baseline")]
    pub calibrate_on: Option<PathBuf>,
    /// Sampling rate of --calibrate-on (default: the recording's; an integer multiple is
    /// decimated with the anti-alias filter).
    #[arg(long, requires = "calibrate_on")]
    pub calibrate_fs: Option<f64>,
    /// Shaft speed of the --calibrate-on recording in rpm (default: the one its file stores,
    /// else the recording's).
    #[arg(long, requires = "calibrate_on")]
    pub calibrate_rpm: Option<f64>,
    /// False-alarm probability per record that --calibrate-on aims at.
    #[arg(long, default_value_t = 0.01, requires = "calibrate_on")]
    pub false_alarm: f64,
    /// Time feature of the plot (--method feature-plot).
    #[arg(long, default_value = "shape_factor", value_parser = parse_feature)]
    pub feature: Feature,
    /// Differentiate the signal 0, 1 or 2 times first (rough-surface faults; --method
    /// feature-plot).
    #[arg(long, default_value_t = 0)]
    pub derivative: u8,
    /// Decimate by this integer factor first (anti-alias filtered; --method feature-plot).
    #[arg(long, default_value_t = 1)]
    pub decimate: usize,
    /// Skip the cepstral pre-whitening (the dissertation's plain |x| plot; --method
    /// feature-plot).
    #[arg(long)]
    pub no_whiten: bool,
    /// Length of the windows whose plots are averaged (s); 0: one plot of the whole record.
    #[arg(long, default_value_t = 1.0)]
    pub window_s: f64,
    /// Half-width of the fault regions relative to their centre.
    #[arg(long, default_value_t = 0.03)]
    pub tolerance: f64,
    /// Detection threshold on the indicators (default: the calibrated 3, or 5 for residual
    /// plots with --baseline).
    #[arg(long)]
    pub threshold: Option<f64>,
    /// A further characteristic frequency to watch, NAME=HZ (repeatable), e.g. gear_mesh=420.
    #[arg(long = "frequency", value_parser = parse_named_frequency)]
    pub frequencies: Vec<(String, f64)>,
    /// Write the diagnosis figure (SVG) here.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Unit of the samples, for the figure's axes: `g` or `m/s2` (default: what the input
    /// tells — g for CWRU's and MFPT's .mat variables, m/s² for the demo and for `machdiag
    /// simulate`'s files — else "input units").
    #[arg(long, value_parser = ["g", "m/s2"])]
    pub unit: Option<String>,
    /// Print the result as JSON on standard output instead of a table.
    #[arg(long)]
    pub json: bool,
}

fn parse_rpm_range(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| format!("expected MIN:MAX in rpm, got '{s}'"))?;
    let lo: f64 = a
        .trim()
        .parse()
        .map_err(|_| format!("'{a}' is not a speed in rpm"))?;
    let hi: f64 = b
        .trim()
        .parse()
        .map_err(|_| format!("'{b}' is not a speed in rpm"))?;
    if !(lo > 0.0 && hi >= lo && hi.is_finite()) {
        return Err(format!("rpm range {lo}:{hi} must satisfy 0 < MIN <= MAX"));
    }
    Ok((lo, hi))
}

fn parse_named_frequency(s: &str) -> Result<(String, f64), String> {
    let (name, hz) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=HZ, got '{s}'"))?;
    let hz: f64 = hz
        .trim()
        .parse()
        .map_err(|_| format!("'{hz}' is not a frequency in Hz"))?;
    Ok((name.trim().to_string(), hz))
}

/// The built-in demo: the dissertation's bearing (Table 1) with a 3 × 1 mm inner-race fault
/// at 35 Hz and 110 N, simulated by the dynamic model (rebearing) for 1 s at 76.8 kHz on the
/// rig's machine structure with an accelerometer's noise (what `machdiag simulate --fault
/// inner` records): the vertical housing acceleration.
fn demo() -> Result<(Vec<f64>, f64, f64), CliError> {
    let scenario = BearingScenario::recording(
        "mb-er16k",
        35.0,
        110.0,
        Some(FaultSite::Inner),
        1.0,
        76_800.0,
    );
    let run = scenario.run(&mut ())?;
    let (vertical, _) = run.accelerations();
    Ok((vertical, scenario.options.fs, scenario.speed_hz))
}

pub fn run(args: DiagnoseArgs) -> Result<(), CliError> {
    if let Some(path) = &args.plot {
        check_svg_path(path)?;
    }
    // The shaft speed when it came from the file (CWRU's X105RPM), not from the options.
    let mut speed_from_file = None;
    // The samples' unit where the input tells it (the demo is the model's m/s²).
    let mut file_unit = Some("m/s²");
    let (samples, fs, speed, source, kinematics) = match &args.file {
        None => {
            let (s, fs, shaft) = demo()?;
            (
                s,
                fs,
                ShaftSpeed::Nominal { hz: shaft, uncertainty: args.speed_uncertainty },
                "built-in simulation: MB ER-16K with a 3 x 1 mm inner-race fault, 35 Hz, 110 N, ideal cage, on the rig structure, 76.8 kHz, 1 s (rebearing)".to_string(),
                args.bearing.kinematics(Some(BearingKinematics::mb_er16k()))?,
            )
        }
        Some(path) => {
            // The bearing first: without it no fault frequency means anything.
            let kinematics = args.bearing.kinematics(None)?;
            let Loaded {
                samples: s,
                fs,
                stored_speed: stored,
                unit,
            } = load_all(path, &args.input)?;
            file_unit = unit;
            let speed =
                match (args.shaft_hz, args.rpm, args.rpm_range, stored) {
                    (Some(h), _, _, _) => ShaftSpeed::Nominal {
                        hz: h,
                        uncertainty: args.speed_uncertainty,
                    },
                    (None, Some(r), _, _) => ShaftSpeed::Nominal {
                        hz: r / 60.0,
                        uncertainty: args.speed_uncertainty,
                    },
                    (None, None, Some((lo, hi)), _) => ShaftSpeed::Range {
                        low_hz: lo / 60.0,
                        high_hz: hi / 60.0,
                    },
                    // The speed the file stores for its record (CWRU's X105RPM).
                    (None, None, None, Some(stored)) => {
                        let hz = stored.rpm / 60.0;
                        speed_from_file = Some(stored);
                        ShaftSpeed::Nominal {
                            hz,
                            uncertainty: args.speed_uncertainty,
                        }
                    }
                    (None, None, None, None) => return Err(CliError::Usage(format!(
                        "{} stores no shaft speed; give it with --shaft-hz or --rpm (or --rpm-range MIN:MAX)",
                        path.display()
                    ))),
                };
            (s, fs, speed, path.display().to_string(), kinematics)
        }
    };
    // The table and the figure say where the speed came from; the JSON has it in `speed`.
    let path_only = source.clone();
    let source = match &speed_from_file {
        Some(s) => format!(
            "{source} (shaft speed {} rpm from its {})",
            s.rpm, s.variable
        ),
        None => source,
    };
    if let ShaftSpeed::Nominal { hz, .. } = speed {
        if !(hz > 0.0 && hz.is_finite()) {
            return Err(CliError::Usage(format!(
                "the shaft speed must be positive, got {} rpm",
                hz * 60.0
            )));
        }
    }
    if !(0.0..0.5).contains(&args.speed_uncertainty) {
        return Err(CliError::Usage(format!(
            "--speed-uncertainty must be in [0, 0.5), got {}",
            args.speed_uncertainty
        )));
    }
    if let Some(dead) = BearingDiagnosis::no_signal(&samples) {
        return report_no_signal(&args, &source, &samples, fs, dead.mean);
    }
    let warnings = signal_warnings(&samples);
    // Pasted copies of one stretch: every method analyses the first (warned of above).
    let samples = first_copy(&samples).to_vec();
    if !args.frequencies.is_empty() && args.method != "feature-plot" && args.baseline.is_none() {
        eprintln!(
            "warning: --frequency is watched by --method feature-plot only; the fused \
             diagnosis does not use it"
        );
    }
    let fused = args.method != "feature-plot" && args.baseline.is_none();
    let shaping: Vec<&str> = [
        ("--derivative", args.derivative != 0),
        ("--decimate", args.decimate != 1),
        ("--no-whiten", args.no_whiten),
        ("--feature", args.feature != Feature::ShapeFactor),
    ]
    .iter()
    .filter(|(_, set)| *set)
    .map(|(name, _)| *name)
    .collect();
    if fused && !shaping.is_empty() {
        eprintln!(
            "warning: {} shape(s) the plot of --method feature-plot only; the fused diagnosis \
             whitens the record itself and ignores it",
            shaping.join(", ")
        );
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    if args.method == "feature-plot" && args.calibrate_on.is_some() {
        return Err(CliError::Usage(
            "--calibrate-on calibrates the fused decision; --method feature-plot takes a healthy recording as --baseline".into(),
        ));
    }
    if args.method == "feature-plot" || args.baseline.is_some() {
        let unit = unit_label(&args, file_unit);
        return run_feature_plot(
            &args,
            &samples,
            fs,
            speed.center_hz(),
            &source,
            kinematics,
            &unit,
        );
    }
    let mut pipeline = BearingDiagnosis::new(kinematics, speed);
    let calibration = match &args.calibrate_on {
        None => None,
        Some(path) => {
            let c = calibrate(&args, path, &pipeline, samples.len(), fs)?;
            if let Some(w) =
                shorter_healthy_warning(&c, samples.len(), fs, "the record", "--false-alarm")
            {
                eprintln!("warning: {w}");
            }
            pipeline.thresholds = c.thresholds;
            Some((path.display().to_string(), c))
        }
    };
    // The kurtogram is reported (its most impulsive band), not used by the decision.
    pipeline.kurtogram = true;
    let report = pipeline.run(&samples, fs)?;
    let mut warnings: Vec<String> = warnings.iter().map(|w| w.to_string()).collect();
    for w in report
        .speed_warning()
        .into_iter()
        .chain(report.shaft_lines_warning())
    {
        eprintln!("warning: {w}");
        warnings.push(w);
    }
    if let Some(path) = &args.plot {
        let title = figure_title(&source, &pipeline, fs);
        fused_figure(
            path,
            &title,
            &samples,
            fs,
            &report,
            &unit_label(&args, file_unit),
        )?;
    }
    if args.json {
        let mut v = fused_json(&path_only, samples.len(), fs, &pipeline, &report);
        if let Some(s) = &speed_from_file {
            v["speed"]["stored_in_file"] =
                serde_json::json!({"variable": s.variable, "rpm": s.rpm});
        }
        v["warnings"] = warnings.into();
        if let Some((healthy, c)) = &calibration {
            v["calibration"] = calibration_json(healthy, c);
        }
        print_json(&v);
    } else {
        print_fused(&source, &samples, fs, &pipeline, &report);
        if let Some((healthy, c)) = &calibration {
            say!(
                "thresholds: calibrated on {healthy} ({} pieces of {:.3} s; each the pieces' largest score + {:.1} bits for a false alarm of {} per record, at most 20)",
                c.pieces,
                c.piece_len as f64 / fs,
                c.extra_bits,
                c.false_alarm
            );
        }
    }
    Ok(())
}

/// The fused thresholds calibrated on the healthy recording `path` (--calibrate-on), at
/// the recording's rate (an integer multiple is decimated) and the healthy speed.
fn calibrate(
    args: &DiagnoseArgs,
    path: &Path,
    pipeline: &BearingDiagnosis,
    record_len: usize,
    fs: f64,
) -> Result<HealthyCalibration, CliError> {
    if !(args.false_alarm > 0.0 && args.false_alarm < 1.0) {
        return Err(CliError::Usage(format!(
            "--false-alarm must be in (0, 1), got {}",
            args.false_alarm
        )));
    }
    let mut input = args.input.clone();
    input.fs = args.calibrate_fs.or(args.input.fs);
    let Loaded {
        samples: mut healthy,
        fs: hfs,
        stored_speed: stored,
        ..
    } = load_all(path, &input)?;
    if hfs != fs {
        let Some(factor) = decimation_factor(hfs, fs) else {
            return Err(CliError::Usage(format!(
                "--calibrate-on {}: sampled at {hfs} Hz, the recording at {fs} Hz; give one at the same rate or an integer multiple of it",
                path.display()
            )));
        };
        healthy = decimate(&healthy, factor)?;
    }
    let mut healthy_pipeline = pipeline.clone();
    // The healthy record's own speed: --calibrate-rpm, else the one its file stores.
    if let Some(rpm) = args.calibrate_rpm.or(stored.map(|s| s.rpm)) {
        if !(rpm > 0.0 && rpm.is_finite()) {
            return Err(CliError::Usage(format!(
                "--calibrate-rpm must be positive, got {rpm}"
            )));
        }
        healthy_pipeline.speed = ShaftSpeed::Nominal {
            hz: rpm / 60.0,
            uncertainty: args.speed_uncertainty,
        };
    }
    Ok(healthy_pipeline.calibrate_on_healthy(&healthy, fs, record_len, args.false_alarm)?)
}

/// The samples' unit for the figure: `--unit`, else what the input tells (g for CWRU's and
/// MFPT's .mat variables, m/s² for the demo and for `machdiag simulate`'s files), else
/// "input units".
fn unit_label(args: &DiagnoseArgs, from_input: Option<&str>) -> String {
    match args.unit.as_deref().or(from_input) {
        Some("m/s2") => "m/s²".to_string(),
        Some(u) => u.to_string(),
        None => "input units".to_string(),
    }
}

/// A figure path must end in `.svg` (the figures are SVG).
pub fn check_svg_path(path: &Path) -> Result<(), CliError> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
    {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "--plot {}: the figure is SVG; give a file name ending in .svg",
            path.display()
        )))
    }
}

fn print_json(v: &serde_json::Value) {
    say!("{}", serde_json::to_string_pretty(v).unwrap_or_default());
}

fn report_no_signal(
    args: &DiagnoseArgs,
    source: &str,
    samples: &[f64],
    fs: f64,
    mean: f64,
) -> Result<(), CliError> {
    if args.json {
        print_json(&no_signal_json(source, samples.len(), fs, mean));
    } else {
        say!("source:   {source}");
        say!("verdict:  no_signal (no vibration: the signal is constant at {mean} - check the sensor)");
    }
    Ok(())
}

fn print_fused(
    source: &str,
    samples: &[f64],
    fs: f64,
    pipeline: &BearingDiagnosis,
    r: &DiagnosisReport,
) {
    let f = &r.fault_frequencies;
    let k = &pipeline.kinematics;
    say!("source:   {source}");
    let (lo, hi) = r.shaft_range_hz;
    let tacholess = match pipeline.speed {
        ShaftSpeed::Range { low_hz, high_hz } if r.shaft_range_hz != (low_hz, high_hz) => {
            format!(
                " (of {:.2}-{:.2} rpm given: around {:.2} rpm from the shaft harmonics)",
                low_hz * 60.0,
                high_hz * 60.0,
                r.speed.estimated_hz * 60.0
            )
        }
        _ => String::new(),
    };
    let pieces = r.pieces.map_or(String::new(), |p| {
        format!(
            "; in {} pieces of {:.3} s, their evidence combined (the lines shown: piece {})",
            p.count, p.seconds, p.shown
        )
    });
    say!(
        "signal:   {} samples at {} Hz ({:.3} s); shaft {:.2}-{:.2} rpm searched{tacholess}{pieces}",
        samples.len(),
        fs,
        samples.len() as f64 / fs,
        lo * 60.0,
        hi * 60.0
    );
    let lines = r.fault_line_speed_hz().map_or(String::new(), |f| {
        format!("; the verdict's fault lines at {:.1} rpm", f * 60.0)
    });
    say!(
        "speed:    shaft harmonics {:.1} rpm ({}, {:.0} bits){lines}",
        r.speed.estimated_hz * 60.0,
        if r.speed.confident {
            "confident"
        } else {
            "not confident"
        },
        r.speed.evidence_bits
    );
    say!(
        "bearing:  {} balls, d = {:.3} mm, D = {:.3} mm; at {:.1} rpm BPFI {:.2} Hz, BPFO {:.2} Hz, BF {:.2} Hz, FTF {:.2} Hz",
        k.balls(),
        k.ball_diameter_m() * 1e3,
        k.pitch_diameter_m() * 1e3,
        f.shaft_hz * 60.0,
        f.bpfi_hz,
        f.bpfo_hz,
        f.ball_fault_hz,
        f.ftf_hz
    );
    let kurtogram = r.band.map_or_else(String::new, |b| {
        format!(
            "; most impulsive (kurtogram) {:.0}-{:.0} Hz, level {:.1}, kurtosis {:.1}",
            b.center_hz - b.bandwidth_hz / 2.0,
            b.center_hz + b.bandwidth_hz / 2.0,
            b.level,
            b.kurtosis
        )
    });
    say!(
        "bands:    {} searched ({:.1} bits look-elsewhere cost){kurtogram}",
        r.bands.bands.len(),
        r.bands.cost_bits,
    );
    say!();
    say!(
        "{:<20} {:<11} {:>9} {:>9} {:>7} {:>11} {:>13}",
        "method",
        "fault",
        "score",
        "threshold",
        "margin",
        "found Hz",
        "band Hz"
    );
    for m in &r.methods {
        for x in &m.faults {
            say!(
                "{:<20} {:<11} {:>9.1} {:>9.1} {:>7.2} {:>11.2} {:>13}",
                m.method.name(),
                x.kind.name(),
                x.score,
                x.threshold,
                x.margin,
                x.fundamental_hz,
                x.band_hz
                    .map_or_else(|| "-".to_string(), |b| format!("{:.0}-{:.0}", b.0, b.1)),
            );
            if let Some(n) = x.shaft_order {
                say!("{:<20} {:<11} not counted: its region holds {n} × the shaft speed, whose comb the envelope shows", "", "");
            }
        }
    }
    if let Some(why) = &r.feature_plot_skipped {
        say!("{:<20} not run: {why}", "feature_plot");
    }
    say!();
    let d = &r.decision;
    match d.verdict {
        Verdict::Healthy => say!("verdict:  healthy (largest margin {:.2} < 1)", d.margin),
        v => say!(
            "verdict:  {} (margin {:.2}; {})",
            v.name(),
            d.margin,
            d.faults
                .iter()
                .filter(|x| x.reported)
                .map(|x| format!("{} by {}", x.kind.name(), x.method.name()))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

fn run_feature_plot(
    args: &DiagnoseArgs,
    samples: &[f64],
    fs: f64,
    shaft_hz: f64,
    source: &str,
    kinematics: BearingKinematics,
    unit: &str,
) -> Result<(), CliError> {
    let mut analysis = BearingAnalysis::new(kinematics, shaft_hz)?;
    analysis.feature = args.feature;
    analysis.preprocessing = analysis
        .preprocessing
        .clone()
        .with_whitening(!args.no_whiten)
        .with_derivative(args.derivative)?
        .with_decimation(args.decimate)?;
    analysis.window_s = if args.window_s == 0.0 {
        None
    } else {
        Some(args.window_s)
    };
    let mut config = DiagnosisConfig::default().with_relative_tolerance(args.tolerance)?;
    if let Some(t) = args.threshold {
        config = config.with_threshold(t)?;
    }
    analysis.config = config;
    analysis.extra_frequencies = args.frequencies.clone();

    let baseline = match &args.baseline {
        None => None,
        Some(path) => {
            let mut input = args.input.clone();
            input.fs = args.baseline_fs.or(args.input.fs);
            Some(load(path, &input)?)
        }
    };
    let result = analysis.run(
        samples,
        fs,
        baseline.as_ref().map(|(s, bfs)| Baseline {
            samples: s,
            fs: *bfs,
        }),
    )?;
    if let Some(path) = &args.plot {
        diagnosis_figure(
            path,
            &format!("{source}, {:.1} rpm", shaft_hz * 60.0),
            samples,
            fs,
            &result,
            args.feature,
            unit,
        )?;
    }
    if args.json {
        print_json(&feature_plot_json(
            source,
            samples.len(),
            fs,
            &analysis,
            &result,
        ));
    } else {
        print_report(source, samples, fs, &analysis, &result);
    }
    Ok(())
}

fn print_report(
    source: &str,
    samples: &[f64],
    fs: f64,
    analysis: &BearingAnalysis,
    r: &AnalysisResult,
) {
    let f = &r.fault_frequencies;
    say!("source:   {source}");
    say!(
        "signal:   {} samples at {} Hz ({:.3} s), shaft {:.3} Hz",
        samples.len(),
        fs,
        samples.len() as f64 / fs,
        analysis.shaft_hz
    );
    say!(
        "bearing:  {} balls, d = {:.3} mm, D = {:.3} mm; BPFI {:.2} Hz, BPFO {:.2} Hz, BF {:.2} Hz, FTF {:.2} Hz",
        analysis.kinematics.balls(),
        analysis.kinematics.ball_diameter_m() * 1e3,
        analysis.kinematics.pitch_diameter_m() * 1e3,
        f.bpfi_hz,
        f.bpfo_hz,
        f.ball_fault_hz,
        f.ftf_hz
    );
    say!(
        "method:   {} feature plot{}{}, threshold {}",
        analysis.feature.name(),
        if analysis.preprocessing.whiten {
            " of the whitened signal"
        } else {
            ""
        },
        if r.residual.is_some() {
            ", residual against the baseline"
        } else {
            ""
        },
        r.diagnosis.threshold
    );
    say!();
    say!(
        "{:<14} {:>10} {:>10} {:>10} {:>8}  detected",
        "region",
        "centre Hz",
        "peak Hz",
        "indicator",
        "share"
    );
    for i in &r.diagnosis.indicators {
        say!(
            "{:<14} {:>10.2} {:>10.2} {:>10.2} {:>7.1}%  {}",
            i.name,
            i.center_hz,
            i.peak_frequency_hz,
            i.value,
            i.percent,
            if r.diagnosis.faults.contains(&i.name) {
                "yes"
            } else {
                ""
            }
        );
    }
    say!();
    if r.diagnosis.faults.is_empty() {
        say!("verdict:  {}", r.diagnosis.verdict.name());
    } else {
        say!(
            "verdict:  {} (severity {:.1} × threshold)",
            r.diagnosis.verdict.name(),
            r.diagnosis.severity
        );
    }
}
