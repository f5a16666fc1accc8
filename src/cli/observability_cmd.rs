//! `machdiag observability`: observability and identifiability of the Table 8 motor.

use clap::Args;
use machdiag::core::System;
use machdiag::motor::{InductionMotor, LumpedRotor};
use machdiag::observability::{
    analyse_trajectory, rank_additional_sensors, AnalysisSettings, Differentiation,
    ObservabilityError, ObservabilityProblem, Scaling, Trajectory,
};
use serde_json::json;

use super::say;
use super::CliError;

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

/// The indices of a comma-separated list of names; an unknown or repeated name is an error.
fn lookup(list: &str, names: &[String], what: &str) -> Result<Vec<usize>, CliError> {
    let mut out: Vec<usize> = Vec::new();
    for s in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let i = names.iter().position(|n| n == s).ok_or_else(|| {
            CliError::Usage(format!("unknown {what} '{s}' ({})", names.join(", ")))
        })?;
        if out.contains(&i) {
            return Err(CliError::Usage(format!("{what} '{s}' is listed twice")));
        }
        out.push(i);
    }
    Ok(out)
}

/// The most analysis times one run takes (--duration-s / --step-s): each needs the
/// observability matrix's complex-step derivatives and an SVD, about a millisecond
/// (10⁴ times: 12 s on one core).
const MAX_ANALYSIS_TIMES: f64 = 20_000.0;

/// The longest start-up simulated (s): the Table 8 motor reaches its steady state within
/// 1 s; 1000 s take about 20 s to simulate.
const MAX_DURATION_S: f64 = 1_000.0;

fn obs(e: ObservabilityError) -> CliError {
    CliError::Usage(e.to_string())
}

pub fn run(args: ObservabilityArgs) -> Result<(), CliError> {
    let motor = InductionMotor::table_8();
    let model = LumpedRotor::new(&motor);
    let outputs = lookup(&args.sensors, &model.output_names(), "sensor")?;
    let params = lookup(&args.params, &model.param_names(), "parameter")?;
    let excluded = lookup(&args.exclude, &model.state_names(), "state")?;
    if !(args.duration_s > 0.0 && args.step_s > 0.0 && args.step_s <= args.duration_s) {
        return Err(CliError::Usage(format!(
            "need 0 < --step-s ≤ --duration-s, got {} and {}",
            args.step_s, args.duration_s
        )));
    }
    if args.duration_s > MAX_DURATION_S {
        return Err(CliError::Usage(format!(
            "--duration-s {} s: at most {MAX_DURATION_S} s (the start-up is over within 1 s)",
            args.duration_s
        )));
    }
    let times = args.duration_s / args.step_s;
    if times.is_nan() || times > MAX_ANALYSIS_TIMES {
        return Err(CliError::Usage(format!(
            "--duration-s {} / --step-s {} asks for {times:.3e} analysis times; at most {MAX_ANALYSIS_TIMES:.0e} (a longer --step-s)",
            args.duration_s, args.step_s
        )));
    }
    if outputs.is_empty() {
        return Err(CliError::Usage(
            "--sensors: give at least one sensor".into(),
        ));
    }
    if excluded.len() == model.state_names().len() && params.is_empty() {
        return Err(CliError::Usage(
            "nothing to analyse: every state is excluded and no parameter is identified".into(),
        ));
    }
    let p = model.default_params();
    let trajectory = Trajectory::simulate(
        &model,
        &p,
        &model.initial_state(),
        args.duration_s,
        args.step_s,
    )
    .map_err(obs)?;
    let problem = ObservabilityProblem::new(&model, &outputs, &params).without_states(&excluded);
    let ss = motor
        .steady_state(&motor.default_params(), 0.0)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let state_mag = [
        ss.stator_flux.norm(),
        ss.stator_flux.norm(),
        ss.rotor_flux.norm(),
        ss.rotor_flux.norm(),
        motor.params().inertia_kg_m2 * ss.speed_rad_s,
        std::f64::consts::PI,
    ];
    let names = model.param_names();
    let magnitudes: Vec<f64> = problem
        .unknowns(&model)
        .iter()
        .map(|&(is_p, i)| {
            if !is_p {
                state_mag[i]
            } else if names[i] == "T_L" {
                1.0
            } else {
                p[i].abs().max(1e-12)
            }
        })
        .collect();
    let settings = AnalysisSettings {
        method: Differentiation::ComplexStep,
        tolerance: args.tolerance,
        scaling: if args.no_scaling {
            Scaling::default()
        } else {
            Scaling {
                characteristic_frequency: Some(std::f64::consts::TAU * 60.0),
                column_magnitudes: Some(magnitudes),
            }
        },
    };
    let start = std::time::Instant::now();
    let a = analyse_trajectory(&model, &p, &trajectory, &problem, &settings).map_err(obs)?;
    let elapsed = start.elapsed().as_secs_f64();
    let last = a.analyses.last().expect("at least one time");
    let ranking: Vec<String> = last
        .ranking
        .iter()
        .map(|&i| a.unknowns[i].clone())
        .collect();
    let candidates =
        rank_additional_sensors(&model, &p, &trajectory, &problem, &settings).map_err(obs)?;
    if args.json {
        let v = json!({
            "schema": "machdiag.observability/1",
            "model": "Table 8 induction motor (lumped rotor resistance)",
            "sensors": outputs.iter().map(|&o| model.output_names()[o].clone()).collect::<Vec<_>>(),
            "unknowns": a.unknowns,
            "tolerance": args.tolerance,
            "scaled": !args.no_scaling,
            "times_s": a.times_s,
            "rank": a.rank,
            "index": a.index,
            "final": { "singular_values": last.singular_values, "ranking": ranking },
            "add_sensor": candidates.iter().map(|(n, full, idx)| json!({
                "sensor": n, "times_full_rank": full, "median_index": idx })).collect::<Vec<_>>(),
            "elapsed_s": elapsed,
        });
        say!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return Ok(());
    }
    let full = a.unknowns.len();
    let observable = a.rank.iter().filter(|&&r| r == full).count();
    say!("unknowns: {}", a.unknowns.join(", "));
    say!(
        "full rank ({full}) at {observable} of {} times over {} s; analysis {elapsed:.3} s",
        a.times_s.len(),
        args.duration_s
    );
    say!("{:>8} {:>6} {:>14}", "t (s)", "rank", "index");
    let stride = (a.times_s.len() / 8).max(1);
    for i in (0..a.times_s.len()).step_by(stride) {
        say!(
            "{:>8.3} {:>6} {:>14.4e}",
            a.times_s[i],
            a.rank[i],
            a.index[i]
        );
    }
    say!(
        "most to least observable at t = {:.2} s: {}",
        a.times_s[a.times_s.len() - 1],
        ranking.join(" > ")
    );
    if let Some((best, n, idx)) = candidates.first() {
        say!("best sensor to add: {best} (full rank at {n} times, median index {idx:.3e})");
    }
    Ok(())
}
