//! `machdiag ekf`: track the Table 8 motor's states and chosen fault parameters from a CSV
//! of measurements.

use std::path::PathBuf;

use clap::Args;
use machdiag::core::{Augmented, System};
use machdiag::ekf::{ContinuousDiscreteEkf, Propagation};
use machdiag::motor::{InductionMotor, LumpedRotor};
use nalgebra::{DMatrix, DVector};
use serde_json::json;

use super::say;
use super::{write_file, CliError};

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

/// The longest substep of the prediction between two rows (s): the Table 8 motor's
/// electrical dynamics (supply at 60 Hz, transient time constants of a few ms) want RK4
/// steps of at most 0.1 ms; a 4 ms sampling interval or a gap gets as many substeps as that
/// needs, a 10 kHz record one.
const MAX_SUBSTEP_S: f64 = 1e-4;

/// A mean NIS this many times the number of measured channels is divergence (or noise
/// levels far below the data's): a consistent filter's mean NIS is about that number.
const DIVERGED_NIS_RATIO: f64 = 100.0;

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
    let motor = InductionMotor::table_8();
    let lumped = LumpedRotor::new(&motor);
    let outputs = lumped.output_names();
    let time_col = header
        .iter()
        .position(|h| h == "t")
        .ok_or_else(|| CliError::Usage("the CSV needs a column named t".into()))?;
    let channels: Vec<(usize, usize)> = header
        .iter()
        .enumerate()
        .filter_map(|(c, h)| outputs.iter().position(|o| o == h).map(|o| (c, o)))
        .filter(|&(_, o)| o < 5)
        .collect();
    if channels.is_empty() {
        return Err(CliError::Usage(
            "no measured columns: name them i1, i2, i3, omega or theta".into(),
        ));
    }
    let names = lumped.param_names();
    let params: Vec<usize> = args
        .params
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            names.iter().position(|n| n == s).ok_or_else(|| {
                CliError::Usage(format!("unknown parameter '{s}' ({})", names.join(", ")))
            })
        })
        .collect::<Result<_, _>>()?;
    for (k, &j) in params.iter().enumerate() {
        if params[..k].contains(&j) {
            return Err(CliError::Usage(format!(
                "parameter '{}' is listed twice in --params",
                names[j]
            )));
        }
    }
    for (n, v) in &args.initial {
        let Some(j) = names.iter().position(|x| x == n) else {
            return Err(CliError::Usage(format!(
                "--initial {n}: unknown parameter ({})",
                names.join(", ")
            )));
        };
        if !params.contains(&j) {
            return Err(CliError::Usage(format!(
                "--initial {n}={v}: {n} is not estimated; add it to --params"
            )));
        }
        if !v.is_finite() {
            return Err(CliError::Usage(format!(
                "--initial {n}={v}: not a finite value"
            )));
        }
    }
    for (n, v) in &args.noise {
        if !(*v > 0.0 && v.is_finite()) {
            return Err(CliError::Usage(format!(
                "--noise {n}={v}: a standard deviation must be positive"
            )));
        }
    }
    if !(args.param_walk >= 0.0 && args.param_walk.is_finite()) {
        return Err(CliError::Usage(format!(
            "--param-walk {}: the random-walk intensity must be ≥ 0",
            args.param_walk
        )));
    }
    if !args.speed.is_finite() {
        return Err(CliError::Usage(format!(
            "--speed {}: not a finite speed",
            args.speed
        )));
    }
    let mut rows: Vec<(f64, Vec<Option<f64>>)> = Vec::new();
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
        let t = parse(time_col)?
            .ok_or_else(|| CliError::Usage(format!("line {}: missing time", k + 2)))?;
        let mut y = vec![None; 6];
        for &(c, o) in &channels {
            y[o] = parse(c)?;
        }
        if !t.is_finite() {
            return Err(CliError::Usage(format!(
                "line {}: time {t} is not finite",
                k + 2
            )));
        }
        if let Some(&(prev, _)) = rows.last() {
            if t < prev {
                return Err(CliError::Usage(format!(
                    "line {}: time {t} s is before the previous row's {prev} s (rows must be in time order)",
                    k + 2
                )));
            }
        }
        if y.iter().flatten().any(|v| !v.is_finite()) {
            return Err(CliError::Usage(format!(
                "line {}: a measurement is not finite",
                k + 2
            )));
        }
        rows.push((t, y));
    }
    if rows.is_empty() {
        return Err(CliError::Usage(format!(
            "{} has a header but no measurement rows",
            args.file.display()
        )));
    }
    let p_full = lumped.default_params();
    let aug = Augmented::new(lumped, &params).map_err(|e| CliError::Usage(e.to_string()))?;
    let pa = aug
        .split_params(&p_full)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let mut x0 = vec![
        0.0,
        0.0,
        0.0,
        0.0,
        motor.params().inertia_kg_m2 * args.speed,
        0.0,
    ];
    let mut p0 = vec![1e-4, 1e-4, 1e-4, 1e-4, 1.0, 1.0];
    let mut q = vec![1e-6, 1e-6, 1e-6, 1e-6, 1e-2, 1e-6];
    for &j in &params {
        let guess = args
            .initial
            .iter()
            .find(|(n, _)| *n == names[j])
            .map_or(p_full[j], |(_, v)| *v);
        x0.push(guess);
        let scale = guess.abs().max(p_full[j].abs()).max(1e-3);
        p0.push(scale * scale);
        q.push((args.param_walk * scale).powi(2));
    }
    let default_noise = [0.05, 0.05, 0.05, 0.5, 0.01, 1.0];
    let mut r = default_noise.map(|s| s * s);
    for (n, v) in &args.noise {
        let o = outputs
            .iter()
            .position(|x| x == n)
            .ok_or_else(|| CliError::Usage(format!("unknown output '{n}' in --noise")))?;
        r[o] = v * v;
    }
    let t0 = rows.first().map_or(0.0, |r| r.0);
    let mut f = ContinuousDiscreteEkf::new(
        &aug,
        &pa,
        t0,
        &x0,
        DMatrix::from_diagonal(&DVector::from_vec(p0)),
        DMatrix::from_diagonal(&DVector::from_vec(q)),
        DMatrix::from_diagonal(&DVector::from_row_slice(&r)),
    )
    .map_err(|e| CliError::Usage(e.to_string()))?
    .with_propagation(Propagation::FrozenJacobianMaxStep {
        max_step_s: MAX_SUBSTEP_S,
    })
    .map_err(|e| CliError::Usage(e.to_string()))?;
    let mut csv = String::from("t");
    for n in aug.state_names() {
        csv.push(',');
        csv.push_str(&n);
    }
    csv.push('\n');
    let mut nis_sum = 0.0;
    for (t, y) in &rows {
        let report = f.step(*t, y).map_err(|e| CliError::Usage(e.to_string()))?;
        nis_sum += report.nis;
        csv.push_str(&format!("{t}"));
        for v in f.state() {
            csv.push_str(&format!(",{v:.9e}"));
        }
        csv.push('\n');
    }
    if let Some(path) = &args.out {
        write_file(path, &csv)?;
    }
    let state = f.state();
    let measured: usize = rows.iter().map(|(_, y)| y.iter().flatten().count()).sum();
    let mean_nis = nis_sum / rows.len() as f64;
    let expected = measured as f64 / rows.len() as f64;
    if !mean_nis.is_finite() || mean_nis > DIVERGED_NIS_RATIO * expected.max(1.0) {
        return Err(CliError::Usage(format!(
            "the filter diverged: mean NIS {mean_nis:.3e} where a consistent filter gives about \
             {expected:.1} (the measured channels per row); check --noise, --initial, --speed \
             and the time column"
        )));
    }
    let summary = json!({
        "schema": "machdiag.ekf/1",
        "samples": rows.len(),
        "sensors": channels.iter().map(|&(_, o)| outputs[o].clone()).collect::<Vec<_>>(),
        "final_time_s": f.time(),
        "states": aug.state_names().iter().zip(state).map(|(n, v)| json!({"name": n, "estimate": v})).collect::<Vec<_>>(),
        "parameters": params.iter().enumerate().map(|(k, &j)| json!({
            "name": names[j], "estimate": state[6 + k],
            "standard_deviation": f.covariance()[(6 + k, 6 + k)].sqrt(),
        })).collect::<Vec<_>>(),
        "mean_nis": mean_nis,
    });
    say!(
        "{}",
        serde_json::to_string_pretty(&summary).unwrap_or_default()
    );
    Ok(())
}
