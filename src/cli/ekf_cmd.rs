//! `machdiag ekf`: track the Table 8 motor's states and chosen fault parameters from a CSV
//! of measurements.

use std::path::PathBuf;

use clap::Args;
use machdiag::motor_study::{EkfStudy, StudyError};

use super::say;
use super::{comma_list, write_file, CliError};

/// Arguments of `machdiag ekf`.
#[derive(Debug, Args)]
pub struct EkfArgs {
    /// CSV with a header: `t` (s) and measured outputs named i1, i2, i3, omega, theta
    /// (empty cells are missing samples).
    pub file: PathBuf,
    /// Parameters to estimate with the states (R_s1..3, R_m1..3, N_s1..3, R_r, R_br, T_L).
    #[arg(long, default_value = "")]
    pub params: String,
    /// Initial guesses NAME=VALUE (repeatable; default the Table 8 value).
    #[arg(long = "initial", value_parser = parse_pair)]
    pub initial: Vec<(String, f64)>,
    /// Measurement noise standard deviations NAME=VALUE (repeatable; defaults: currents
    /// 0.05 A, omega 0.5 rad/s, theta 0.01 rad).
    #[arg(long = "noise", value_parser = parse_pair)]
    pub noise: Vec<(String, f64)>,
    /// Random-walk intensity of the parameters: relative change per √s.
    #[arg(long, default_value_t = 0.05)]
    pub param_walk: f64,
    /// Initial speed estimate (rad/s); the fluxes start at zero.
    #[arg(long, default_value_t = 365.0)]
    pub speed: f64,
    /// Write the estimates (t, states, parameters) as CSV here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn parse_pair(s: &str) -> Result<(String, f64), String> {
    let (n, v) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, got '{s}'"))?;
    let v: f64 = v
        .trim()
        .parse()
        .map_err(|_| format!("'{v}' is not a number"))?;
    Ok((n.trim().to_string(), v))
}

/// A study error in the command line's words: its flags, and line numbers of the CSV
/// (row k of the measurements is line k + 2: the header is line 1).
fn flag_words(e: StudyError) -> String {
    match e {
        StudyError::Repeated { what, name } => {
            format!("{what} '{name}' is listed twice in --params")
        }
        StudyError::NotEstimated { name, value } => {
            format!("--initial {name}={value}: {name} is not estimated; add it to --params")
        }
        StudyError::NotFinite { what, value } if what.starts_with("initial ") => {
            format!("--{what}={value}: not a finite value")
        }
        StudyError::NoisePositive { name, value } => {
            format!("--noise {name}={value}: a standard deviation must be positive")
        }
        StudyError::ParamWalk(v) => {
            format!("--param-walk {v}: the random-walk intensity must be ≥ 0")
        }
        StudyError::TimeOrder { row, t, prev } => format!(
            "line {}: time {t} s is before the previous row's {prev} s (rows must be in time order)",
            row + 2
        ),
        StudyError::TimeNotFinite { row, t } => {
            format!("line {}: time {t} is not finite", row + 2)
        }
        StudyError::MeasurementNotFinite { row } => {
            format!("line {}: a measurement is not finite", row + 2)
        }
        StudyError::Diverged { mean_nis, expected } => format!(
            "the filter diverged: mean NIS {mean_nis:.3e} where a consistent filter gives about \
             {expected:.1} (the measured channels per row); check --noise, --initial, --speed \
             and the time column"
        ),
        other => other.to_string(),
    }
}

pub fn run(args: EkfArgs) -> Result<(), CliError> {
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| CliError::Usage(format!("cannot read {}: {e}", args.file.display())))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| CliError::Usage(format!("{} is empty", args.file.display())))?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let time_col = header
        .iter()
        .position(|h| h == "t")
        .ok_or_else(|| CliError::Usage("the CSV needs a column named t".into()))?;
    let mut times: Vec<f64> = Vec::new();
    let mut channels: Vec<(String, Vec<Option<f64>>)> = header
        .iter()
        .enumerate()
        .filter(|&(c, _)| c != time_col)
        .map(|(_, h)| (h.clone(), Vec::new()))
        .collect();
    for (k, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let parse = |c: usize| -> Result<Option<f64>, CliError> {
            match cells.get(c) {
                None | Some(&"") => Ok(None),
                Some(v) => v
                    .parse::<f64>()
                    .map(Some)
                    .map_err(|_| CliError::Usage(format!("line {}: '{v}' is not a number", k + 2))),
            }
        };
        times.push(
            parse(time_col)?
                .ok_or_else(|| CliError::Usage(format!("line {}: missing time", k + 2)))?,
        );
        let columns = (0..header.len()).filter(|&c| c != time_col);
        for (c, (_, v)) in columns.zip(channels.iter_mut()) {
            v.push(parse(c)?);
        }
    }
    if times.is_empty() {
        return Err(CliError::Usage(format!(
            "{} has a header but no measurement rows",
            args.file.display()
        )));
    }
    let study = EkfStudy {
        params: comma_list(&args.params),
        initial: args.initial.clone(),
        noise: args.noise.clone(),
        param_walk: args.param_walk,
        speed_rad_s: args.speed,
    };
    let track = study
        .run(&times, &channels)
        .map_err(|e| CliError::Usage(flag_words(e)))?;
    if let Some(path) = &args.out {
        let mut csv = String::from("t");
        for n in &track.state_names {
            csv.push(',');
            csv.push_str(n);
        }
        csv.push('\n');
        for (t, x) in track.times.iter().zip(&track.states) {
            csv.push_str(&format!("{t}"));
            for v in x {
                csv.push_str(&format!(",{v:.9e}"));
            }
            csv.push('\n');
        }
        write_file(path, &csv)?;
    }
    say!(
        "{}",
        serde_json::to_string_pretty(&track.summary_json()).unwrap_or_default()
    );
    Ok(())
}
