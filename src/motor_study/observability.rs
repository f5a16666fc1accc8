//! Observability and identifiability along the start-up (`machdiag observability`).

use bondgraph_core::System;
use induction_motor::{InductionMotor, LumpedRotor};
use observability::{
    analyse_trajectory, rank_additional_sensors, AnalysisSettings, Differentiation,
    ObservabilityProblem, Scaling, Trajectory,
};
use serde_json::{json, Value};

use super::{lookup, model_error, StudyError, MAX_ANALYSIS_TIMES, MAX_DURATION_S};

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
        let state_mag = motor.state_magnitudes().map_err(model_error)?;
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
