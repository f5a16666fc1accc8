//! The Table 8 induction motor's studies as the command line and the Python package run
//! them: a start-up from rest to arrays ([`startup`]) and the observability and
//! identifiability analysis along that start-up ([`ObservabilityStudy`]).

use bondgraph_core::integrate::{
    Dopri5, Dopri5Options, OutputRecorder, SampleGrid, Stats, SystemOde,
};
use bondgraph_core::System;
use induction_motor::{InductionMotor, LumpedRotor};
use observability::{
    analyse_trajectory, rank_additional_sensors, AnalysisSettings, Differentiation,
    ObservabilityProblem, Scaling, Trajectory,
};
use serde_json::{json, Value};

/// What a motor study refuses, with the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A name that is not one of the model's.
    #[error("unknown {what} '{name}' ({choices})")]
    Unknown {
        /// sensor, parameter or state.
        what: &'static str,
        /// The name given.
        name: String,
        /// The valid names, comma separated.
        choices: String,
    },
    /// A name given twice.
    #[error("{what} '{name}' is listed twice")]
    Repeated {
        /// sensor, parameter or state.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// The analysis step is not in (0, duration].
    #[error("need 0 < step ≤ duration, got {step_s} s and {duration_s} s")]
    Step {
        /// The step (s).
        step_s: f64,
        /// The duration (s).
        duration_s: f64,
    },
    /// A start-up longer than [`MAX_DURATION_S`] or not positive.
    #[error("duration {duration_s} s: it must be in (0, {MAX_DURATION_S}] s (the start-up is over within 1 s)")]
    Duration {
        /// The duration asked for (s).
        duration_s: f64,
    },
    /// More than [`MAX_ANALYSIS_TIMES`] analysis times.
    #[error("duration {duration_s} s / step {step_s} s asks for {times:.3e} analysis times; at most {MAX_ANALYSIS_TIMES:.0e} (a longer step)")]
    TooManyTimes {
        /// The duration (s).
        duration_s: f64,
        /// The step (s).
        step_s: f64,
        /// Their ratio.
        times: f64,
    },
    /// No sensor.
    #[error("sensors: give at least one sensor")]
    NoSensor,
    /// Every state excluded and no parameter.
    #[error("nothing to analyse: every state is excluded and no parameter is identified")]
    NothingToAnalyse,
    /// A sampling rate that is not positive and finite.
    #[error("sampling rate must be positive and finite, got {0} Hz")]
    SamplingRate(f64),
    /// The model, integrator or analysis refused (their message).
    #[error("{0}")]
    Model(String),
}

fn model_error(e: impl std::fmt::Display) -> StudyError {
    StudyError::Model(e.to_string())
}

/// The longest start-up simulated (s): the Table 8 motor reaches its steady state within
/// 1 s; 1000 s take about 20 s to simulate.
pub const MAX_DURATION_S: f64 = 1_000.0;

/// The most analysis times one observability run takes (duration / step): each needs the
/// observability matrix's complex-step derivatives and an SVD, about a millisecond
/// (10⁴ times: 12 s on one core).
pub const MAX_ANALYSIS_TIMES: f64 = 20_000.0;

/// A simulated start-up: sample times (s) and the motor's outputs per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Startup {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// Output names (`i1`, `i2`, `i3` in A, `omega` in rad/s, `theta` in rad, `torque` in N·m).
    pub names: Vec<String>,
    /// One column per output, aligned with `names`.
    pub outputs: Vec<Vec<f64>>,
    /// The parameters used, aligned with [`Startup::param_names`].
    pub params: Vec<f64>,
    /// The parameters' names (R_s1..3, R_m1..3, N_s1..3, R_r1..n, R_br, T_L).
    pub param_names: Vec<String>,
    /// The integrator's statistics.
    pub stats: Stats,
}

/// The Table 8 motor started from rest on its supply for `duration_s` seconds, sampled at
/// `fs` Hz, by DOPRI5 (rtol 1e-8, atol 1e-10), with the parameters `overrides` (name,
/// value) changed from Table 8's (e.g. `("R_s1", 1.2)` for a stator asymmetry, `("T_L",
/// 2.0)` for a load torque in N·m).
///
/// # Errors
///
/// [`StudyError`]: an unknown or repeated parameter name (the message lists the names), a
/// duration outside (0, [`MAX_DURATION_S`]], a non-positive rate, or the model's own errors.
pub fn startup(
    duration_s: f64,
    fs: f64,
    overrides: &[(String, f64)],
) -> Result<Startup, StudyError> {
    if !(duration_s > 0.0 && duration_s <= MAX_DURATION_S) {
        return Err(StudyError::Duration { duration_s });
    }
    if !(fs > 0.0 && fs.is_finite()) {
        return Err(StudyError::SamplingRate(fs));
    }
    let motor = InductionMotor::table_8();
    let param_names = motor.param_names();
    let mut p = motor.default_params();
    let names: Vec<String> = overrides.iter().map(|(n, _)| n.clone()).collect();
    for (i, (_, value)) in lookup(&names, &param_names, "parameter")?
        .into_iter()
        .zip(overrides)
    {
        p[i] = *value;
    }
    motor.check_params(&p).map_err(model_error)?;
    let n = (duration_s * fs).round() as usize + 1;
    let grid = SampleGrid::uniform(0.0, fs, n).map_err(model_error)?;
    let mut rec = OutputRecorder::new(&motor, &p, n).map_err(model_error)?;
    let mut ode = SystemOde::new(&motor, &p).map_err(model_error)?;
    let mut x = motor.initial_state();
    let options = Dopri5Options::default()
        .with_rtol(1e-8)
        .and_then(|o| o.with_atol(1e-10))
        .map_err(model_error)?;
    let out = Dopri5::new(options)
        .integrate(&mut ode, 0.0, &mut x, duration_s, &grid, &mut rec)
        .map_err(model_error)?;
    let times = rec.times().to_vec();
    let names = motor.output_names();
    let outputs = (0..names.len())
        .map(|j| (0..times.len()).map(|i| rec.output(i)[j]).collect())
        .collect();
    Ok(Startup {
        times,
        names,
        outputs,
        params: p,
        param_names,
        stats: out.stats,
    })
}

/// What `machdiag observability` analyses: which sensors are measured, which parameters
/// are identified and which states are left out, along a start-up of `duration_s` sampled
/// every `step_s`, with the rank tolerance and the column scaling.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservabilityStudy {
    /// Measured outputs (of `i1`, `i2`, `i3`, `omega`, `theta`, `torque`).
    pub sensors: Vec<String>,
    /// Parameters to identify with the states (of the lumped rotor's R_s1..3, R_m1..3,
    /// N_s1..3, R_r, R_br, T_L).
    pub params: Vec<String>,
    /// States left out of the unknowns.
    pub exclude: Vec<String>,
    /// Length of the start-up (s).
    pub duration_s: f64,
    /// Analysis step (s).
    pub step_s: f64,
    /// Relative singular-value tolerance of the rank.
    pub tolerance: f64,
    /// Scale the columns by each unknown's magnitude and the rows by the supply frequency.
    pub scaled: bool,
}

impl Default for ObservabilityStudy {
    /// The three phase currents, no parameter, 1.2 s every 10 ms, tolerance 1e-9, scaled.
    fn default() -> Self {
        Self {
            sensors: vec!["i1".into(), "i2".into(), "i3".into()],
            params: Vec::new(),
            exclude: Vec::new(),
            duration_s: 1.2,
            step_s: 0.01,
            tolerance: 1e-9,
            scaled: true,
        }
    }
}

/// The positions of `list`'s names among `names`; blank names are skipped.
fn lookup(list: &[String], names: &[String], what: &'static str) -> Result<Vec<usize>, StudyError> {
    let mut out: Vec<usize> = Vec::new();
    for s in list.iter().map(|s| s.trim()).filter(|s| !s.is_empty()) {
        let i = names
            .iter()
            .position(|n| n == s)
            .ok_or_else(|| StudyError::Unknown {
                what,
                name: s.to_string(),
                choices: names.join(", "),
            })?;
        if out.contains(&i) {
            return Err(StudyError::Repeated {
                what,
                name: s.to_string(),
            });
        }
        out.push(i);
    }
    Ok(out)
}

/// What an [`ObservabilityStudy`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservabilityReport {
    /// The sensors.
    pub sensors: Vec<String>,
    /// The unknowns: the states kept and the parameters identified.
    pub unknowns: Vec<String>,
    /// The rank tolerance.
    pub tolerance: f64,
    /// Whether rows and columns were scaled.
    pub scaled: bool,
    /// Length of the start-up (s).
    pub duration_s: f64,
    /// Analysis times (s).
    pub times_s: Vec<f64>,
    /// Numerical rank at each time (full rank = `unknowns.len()`).
    pub rank: Vec<usize>,
    /// Observability index at each time.
    pub index: Vec<f64>,
    /// Singular values at the last time.
    pub singular_values: Vec<f64>,
    /// Unknowns from most to least observable at the last time.
    pub ranking: Vec<String>,
    /// Each sensor not measured, with the number of times the rank is full with it added
    /// and the median index: best first.
    pub add_sensor: Vec<(String, usize, f64)>,
    /// Wall time of the analysis (s).
    pub elapsed_s: f64,
}

impl ObservabilityReport {
    /// How many analysis times have full rank.
    pub fn times_full_rank(&self) -> usize {
        self.rank
            .iter()
            .filter(|&&r| r == self.unknowns.len())
            .count()
    }

    /// The document of `machdiag observability --json` (schema `machdiag.observability/1`).
    pub fn to_json(&self) -> Value {
        json!({
            "schema": "machdiag.observability/1",
            "model": "Table 8 induction motor (lumped rotor resistance)",
            "sensors": self.sensors,
            "unknowns": self.unknowns,
            "tolerance": self.tolerance,
            "scaled": self.scaled,
            "duration_s": self.duration_s,
            "times_s": self.times_s,
            "rank": self.rank,
            "index": self.index,
            "final": { "singular_values": self.singular_values, "ranking": self.ranking },
            "add_sensor": self.add_sensor.iter().map(|(n, full, idx)| json!({
                "sensor": n, "times_full_rank": full, "median_index": idx })).collect::<Vec<_>>(),
            "elapsed_s": self.elapsed_s,
        })
    }
}

impl ObservabilityStudy {
    /// Runs the study.
    ///
    /// # Errors
    ///
    /// [`StudyError`]: unknown or repeated names (the message lists the valid ones), no
    /// sensor, nothing to analyse, a step or duration out of range, or the analysis's own
    /// errors.
    pub fn run(&self) -> Result<ObservabilityReport, StudyError> {
        let motor = InductionMotor::table_8();
        let model = LumpedRotor::new(&motor);
        let outputs = lookup(&self.sensors, &model.output_names(), "sensor")?;
        let params = lookup(&self.params, &model.param_names(), "parameter")?;
        let excluded = lookup(&self.exclude, &model.state_names(), "state")?;
        if !(self.duration_s > 0.0 && self.step_s > 0.0 && self.step_s <= self.duration_s) {
            return Err(StudyError::Step {
                step_s: self.step_s,
                duration_s: self.duration_s,
            });
        }
        if self.duration_s > MAX_DURATION_S {
            return Err(StudyError::Duration {
                duration_s: self.duration_s,
            });
        }
        let times = self.duration_s / self.step_s;
        if times.is_nan() || times > MAX_ANALYSIS_TIMES {
            return Err(StudyError::TooManyTimes {
                duration_s: self.duration_s,
                step_s: self.step_s,
                times,
            });
        }
        if outputs.is_empty() {
            return Err(StudyError::NoSensor);
        }
        if excluded.len() == model.state_names().len() && params.is_empty() {
            return Err(StudyError::NothingToAnalyse);
        }
        let p = model.default_params();
        let trajectory = Trajectory::simulate(
            &model,
            &p,
            &model.initial_state(),
            self.duration_s,
            self.step_s,
        )
        .map_err(model_error)?;
        let problem =
            ObservabilityProblem::new(&model, &outputs, &params).without_states(&excluded);
        let ss = motor
            .steady_state(&motor.default_params(), 0.0)
            .map_err(model_error)?;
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
            tolerance: self.tolerance,
            scaling: if self.scaled {
                Scaling {
                    characteristic_frequency: Some(std::f64::consts::TAU * 60.0),
                    column_magnitudes: Some(magnitudes),
                }
            } else {
                Scaling::default()
            },
        };
        let start = std::time::Instant::now();
        let a = analyse_trajectory(&model, &p, &trajectory, &problem, &settings)
            .map_err(model_error)?;
        let elapsed = start.elapsed().as_secs_f64();
        let last = a
            .analyses
            .last()
            .ok_or_else(|| model_error("no analysis time"))?;
        let ranking: Vec<String> = last
            .ranking
            .iter()
            .map(|&i| a.unknowns[i].clone())
            .collect();
        let candidates = rank_additional_sensors(&model, &p, &trajectory, &problem, &settings)
            .map_err(model_error)?;
        Ok(ObservabilityReport {
            sensors: outputs
                .iter()
                .map(|&o| model.output_names()[o].clone())
                .collect(),
            unknowns: a.unknowns,
            tolerance: self.tolerance,
            scaled: self.scaled,
            duration_s: self.duration_s,
            times_s: a.times_s,
            rank: a.rank,
            index: a.index,
            singular_values: last.singular_values.clone(),
            ranking,
            add_sensor: candidates,
            elapsed_s: elapsed,
        })
    }
}
