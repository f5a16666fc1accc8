//! `machdiag observability`: observability and identifiability of the Table 8 motor.

use clap::Args;
use machdiag::motor_study::{ObservabilityStudy, StudyError, MAX_ANALYSIS_TIMES, MAX_DURATION_S};

use super::say;
use super::{comma_list, CliError};

/// Arguments of `machdiag observability`.
#[derive(Debug, Args)]
pub struct ObservabilityArgs {
    /// Sensors, comma separated: i1, i2, i3, omega, theta, torque.
    #[arg(long, default_value = "i1,i2,i3")]
    pub sensors: String,
    /// Parameters identified with the states, comma separated: R_s1..3, R_m1..3, N_s1..3,
    /// R_r (the whole cage), R_br, T_L.
    #[arg(long, default_value = "")]
    pub params: String,
    /// States left out of the unknowns, comma separated (e.g. theta).
    #[arg(long, default_value = "")]
    pub exclude: String,
    /// Length of the start-up analysed (s).
    #[arg(long, default_value_t = 1.2)]
    pub duration_s: f64,
    /// Analysis interval (s).
    #[arg(long, default_value_t = 0.01)]
    pub step_s: f64,
    /// Relative rank tolerance.
    #[arg(long, default_value_t = 1e-9)]
    pub tolerance: f64,
    /// Analyse the raw matrix (no row or column scaling).
    #[arg(long)]
    pub no_scaling: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// A study error in the command line's words (its flags instead of the field names).
fn flag_words(e: StudyError) -> String {
    match e {
        StudyError::Step { step_s, duration_s } => {
            format!("need 0 < --step-s ≤ --duration-s, got {step_s} and {duration_s}")
        }
        StudyError::Duration { duration_s } => format!(
            "--duration-s {duration_s} s: at most {MAX_DURATION_S} s (the start-up is over within 1 s)"
        ),
        StudyError::TooManyTimes {
            duration_s,
            step_s,
            times,
        } => format!(
            "--duration-s {duration_s} / --step-s {step_s} asks for {times:.3e} analysis times; at most {MAX_ANALYSIS_TIMES:.0e} (a longer --step-s)"
        ),
        StudyError::NoSensor => "--sensors: give at least one sensor".into(),
        other => other.to_string(),
    }
}

pub fn run(args: ObservabilityArgs) -> Result<(), CliError> {
    let study = ObservabilityStudy {
        sensors: comma_list(&args.sensors),
        params: comma_list(&args.params),
        exclude: comma_list(&args.exclude),
        duration_s: args.duration_s,
        step_s: args.step_s,
        tolerance: args.tolerance,
        scaled: !args.no_scaling,
    };
    let r = study.run().map_err(|e| CliError::Usage(flag_words(e)))?;
    if args.json {
        say!(
            "{}",
            serde_json::to_string_pretty(&r.to_json()).unwrap_or_default()
        );
        return Ok(());
    }
    say!("unknowns: {}", r.unknowns.join(", "));
    say!(
        "full rank ({}) at {} of {} times over {} s; analysis {:.3} s",
        r.unknowns.len(),
        r.times_full_rank(),
        r.times_s.len(),
        r.duration_s,
        r.elapsed_s
    );
    say!("{:>8} {:>6} {:>14}", "t (s)", "rank", "index");
    let stride = (r.times_s.len() / 8).max(1);
    for i in (0..r.times_s.len()).step_by(stride) {
        say!(
            "{:>8.3} {:>6} {:>14.4e}",
            r.times_s[i],
            r.rank[i],
            r.index[i]
        );
    }
    say!(
        "most to least observable at t = {:.2} s: {}",
        r.times_s.last().copied().unwrap_or(0.0),
        r.ranking.join(" > ")
    );
    if let Some((best, n, idx)) = r.add_sensor.first() {
        say!("best sensor to add: {best} (full rank at {n} times, median index {idx:.3e})");
    }
    Ok(())
}
