//! Observability along a simulated trajectory, the empirical cross-check, and sweeps over
//! sensor configurations and parameter sets (in parallel).

use std::time::Instant;

use bondgraph_core::integrate::{
    Dopri5, Dopri5Options, OutputRecorder, SampleGrid, StateRecorder, SystemOde,
};
use bondgraph_core::System;
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::{Analysis, Scaling};
use crate::error::ObservabilityError;
use crate::matrix::{observability_matrix, Differentiation, ObservabilityProblem};

/// States of a trajectory sampled at given times.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// States, one vector per time.
    pub states: Vec<Vec<f64>>,
}

fn solver() -> Result<Dopri5, ObservabilityError> {
    Ok(Dopri5::new(
        Dopri5Options::default()
            .with_rtol(1e-10)?
            .with_atol(1e-12)?
            .with_max_steps(50_000_000)?,
    ))
}

impl Trajectory {
    /// Simulates `sys` with parameters `p` from `x0`, sampled every `step` seconds from 0 to
    /// `t_end` (DOPRI5, rtol 1e-10).
    ///
    /// # Errors
    ///
    /// [`ObservabilityError::NonFinite`], shape and integration errors.
    pub fn simulate<Sys: System>(
        sys: &Sys,
        p: &[f64],
        x0: &[f64],
        t_end: f64,
        step: f64,
    ) -> Result<Self, ObservabilityError> {
        ObservabilityError::check_finite("initial state", x0)?;
        let n = (t_end / step).round() as usize + 1;
        let grid = SampleGrid::uniform(0.0, 1.0 / step, n)?;
        let mut rec = StateRecorder::new(sys.n_states());
        let mut ode = SystemOde::new(sys, p)?;
        let mut x = x0.to_vec();
        let end = grid.time(n - 1);
        solver()?.integrate(&mut ode, 0.0, &mut x, end, &grid, &mut rec)?;
        Ok(Self {
            times: rec.times().to_vec(),
            states: (0..rec.times().len())
                .map(|i| rec.state(i).to_vec())
                .collect(),
        })
    }
}

/// The analysis at every point of a trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryAnalysis {
    /// Times (s).
    pub times_s: Vec<f64>,
    /// Numerical rank at each time.
    pub rank: Vec<usize>,
    /// Observability index at each time.
    pub index: Vec<f64>,
    /// Names of the unknowns.
    pub unknowns: Vec<String>,
    /// The full analyses.
    #[serde(skip)]
    pub analyses: Vec<Analysis>,
}

/// Settings shared by trajectory analyses.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisSettings {
    /// How O's columns are computed.
    pub method: Differentiation,
    /// Relative rank tolerance.
    pub tolerance: f64,
    /// Scaling before the SVD.
    pub scaling: Scaling,
}

impl Default for AnalysisSettings {
    /// Complex step, tolerance 1e-9, no scaling.
    fn default() -> Self {
        Self {
            method: Differentiation::ComplexStep,
            tolerance: 1e-9,
            scaling: Scaling::default(),
        }
    }
}

/// Analyses `problem` at every point of `trajectory`.
///
/// # Errors
///
/// As [`observability_matrix`] and [`Analysis::new`].
pub fn analyse_trajectory<Sys: System>(
    sys: &Sys,
    p: &[f64],
    trajectory: &Trajectory,
    problem: &ObservabilityProblem,
    settings: &AnalysisSettings,
) -> Result<TrajectoryAnalysis, ObservabilityError> {
    let mut analyses = Vec::with_capacity(trajectory.times.len());
    for (t, x) in trajectory.times.iter().zip(&trajectory.states) {
        let o = observability_matrix(sys, *t, x, p, problem, settings.method)?;
        analyses.push(Analysis::new(
            &o,
            problem.outputs.len(),
            settings.tolerance,
            &settings.scaling,
        )?);
    }
    Ok(TrajectoryAnalysis {
        times_s: trajectory.times.clone(),
        rank: analyses.iter().map(|a| a.rank).collect(),
        index: analyses.iter().map(|a| a.index).collect(),
        unknowns: problem.unknown_names(sys),
        analyses,
    })
}

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepCase {
    /// A label.
    pub name: String,
    /// Sensor (output) names.
    pub sensors: Vec<String>,
    /// Parameters identified with the states.
    pub params: Vec<String>,
    /// Rank over the times.
    pub rank: Vec<usize>,
    /// Index over the times.
    pub index: Vec<f64>,
}

/// A sweep over sensor configurations or parameter sets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    /// The times of the trajectory (s).
    pub times_s: Vec<f64>,
    /// The cases.
    pub cases: Vec<SweepCase>,
    /// Wall time of the whole analysis (s).
    pub elapsed_s: f64,
}

impl SweepReport {
    /// A text table: per case, the rank range and the index at a few times.
    pub fn table(&self, at: &[f64]) -> String {
        let mut s = format!("{:<10} {:<28} {:>6}", "case", "sensors / params", "rank");
        for t in at {
            s.push_str(&format!(" {:>12}", format!("I(t={t})")));
        }
        s.push('\n');
        for c in &self.cases {
            let label = if c.params.is_empty() {
                c.sensors.join(",")
            } else {
                format!("{} | {}", c.sensors.join(","), c.params.join(","))
            };
            let (lo, hi) = (
                c.rank.iter().min().copied().unwrap_or(0),
                c.rank.iter().max().copied().unwrap_or(0),
            );
            s.push_str(&format!(
                "{:<10} {:<28} {:>6}",
                c.name,
                label,
                format!("{lo}-{hi}")
            ));
            for t in at {
                // The analysis time `t` (or the last one); "-" for a report without times.
                let i = self
                    .times_s
                    .iter()
                    .position(|x| (x - t).abs() < 1e-9)
                    .or(self.times_s.len().checked_sub(1));
                match i.and_then(|i| c.index.get(i)) {
                    Some(v) => s.push_str(&format!(" {v:>12.4e}")),
                    None => s.push_str(&format!(" {:>12}", "-")),
                }
            }
            s.push('\n');
        }
        s
    }
}

/// Analyses every `(name, problem)` along `trajectory`, in parallel.
///
/// # Errors
///
/// The first error of any case.
pub fn sweep<Sys: System + Sync>(
    sys: &Sys,
    p: &[f64],
    trajectory: &Trajectory,
    cases: &[(String, ObservabilityProblem)],
    settings: &AnalysisSettings,
) -> Result<SweepReport, ObservabilityError> {
    let start = Instant::now();
    let (out_names, par_names) = (sys.output_names(), sys.param_names());
    let results: Result<Vec<SweepCase>, ObservabilityError> = cases
        .par_iter()
        .map(|(name, problem)| {
            let a = analyse_trajectory(sys, p, trajectory, problem, settings)?;
            Ok(SweepCase {
                name: name.clone(),
                sensors: problem
                    .outputs
                    .iter()
                    .map(|&o| out_names[o].clone())
                    .collect(),
                params: problem
                    .params
                    .iter()
                    .map(|&j| par_names[j].clone())
                    .collect(),
                rank: a.rank,
                index: a.index,
            })
        })
        .collect();
    Ok(SweepReport {
        times_s: trajectory.times.clone(),
        cases: results?,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// For a base sensor set, every other output added in turn, ranked: full rank over more of
/// the trajectory first, then smaller median index.
///
/// # Errors
///
/// As [`sweep`].
pub fn rank_additional_sensors<Sys: System + Sync>(
    sys: &Sys,
    p: &[f64],
    trajectory: &Trajectory,
    base: &ObservabilityProblem,
    settings: &AnalysisSettings,
) -> Result<Vec<(String, usize, f64)>, ObservabilityError> {
    let names = sys.output_names();
    let cases: Vec<(String, ObservabilityProblem)> = (0..sys.n_outputs())
        .filter(|o| !base.outputs.contains(o))
        .map(|o| {
            let mut q = base.clone();
            q.outputs.push(o);
            (names[o].clone(), q)
        })
        .collect();
    let report = sweep(sys, p, trajectory, &cases, settings)?;
    let full = base.unknowns(sys).len();
    let mut ranked: Vec<(String, usize, f64)> = report
        .cases
        .iter()
        .map(|c| {
            let full_rank = c.rank.iter().filter(|&&r| r == full).count();
            let mut idx = c.index.clone();
            idx.sort_by(f64::total_cmp);
            (c.name.clone(), full_rank, idx[idx.len() / 2])
        })
        .collect();
    ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.2.total_cmp(&b.2)));
    Ok(ranked)
}

/// The empirical observability matrix at t₀ = `trajectory.times[i]`: central differences
/// (relative step `delta`) of the selected outputs sampled `samples` times over the window
/// `window_s` after t₀, with respect to the unknowns of `problem` (rows: sample, then
/// output).
///
/// # Errors
///
/// Shape, finiteness and integration errors.
pub fn empirical_observability_matrix<Sys: System>(
    sys: &Sys,
    p: &[f64],
    t0: f64,
    x0: &[f64],
    problem: &ObservabilityProblem,
    window_s: f64,
    samples: usize,
    delta: f64,
) -> Result<DMatrix<f64>, ObservabilityError> {
    problem.check(sys)?;
    let unknowns = problem.unknowns(sys);
    let rows = samples * problem.outputs.len();
    let mut o = DMatrix::zeros(rows, unknowns.len());
    let run = |x: &[f64], p: &[f64]| -> Result<Vec<f64>, ObservabilityError> {
        let grid = SampleGrid::uniform(t0, (samples.max(2) - 1) as f64 / window_s, samples)?;
        let mut rec = OutputRecorder::new(sys, p, samples)?;
        let mut ode = SystemOde::new(sys, p)?;
        let mut xs = x.to_vec();
        let end = grid.time(samples - 1);
        solver()?.integrate(&mut ode, t0, &mut xs, end, &grid, &mut rec)?;
        let mut y = Vec::with_capacity(rows);
        for i in 0..samples {
            let out = rec.output(i);
            for &k in &problem.outputs {
                y.push(out[k]);
            }
        }
        Ok(y)
    };
    for (col, &(is_param, idx)) in unknowns.iter().enumerate() {
        let base = if is_param { p[idx] } else { x0[idx] };
        let h = delta * base.abs().max(1e-3);
        let shifted = |sign: f64| {
            let (mut x, mut q) = (x0.to_vec(), p.to_vec());
            if is_param {
                q[idx] += sign * h;
            } else {
                x[idx] += sign * h;
            }
            run(&x, &q)
        };
        let (plus, minus) = (shifted(1.0)?, shifted(-1.0)?);
        for r in 0..rows {
            o[(r, col)] = (plus[r] - minus[r]) / (2.0 * h);
        }
    }
    Ok(o)
}
