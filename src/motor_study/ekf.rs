//! The extended Kalman filter on the Table 8 motor's lumped-rotor model (`machdiag ekf`):
//! its states and chosen fault parameters tracked from measured currents, speed or angle.

use bondgraph_core::{Augmented, System};
use ekf::{ContinuousDiscreteEkf, Propagation};
use induction_motor::{InductionMotor, LumpedRotor};
use nalgebra::{DMatrix, DVector};
use serde_json::{json, Value};

use super::{lookup, model_error, StudyError};

/// The longest step the filter propagates its covariance with a frozen Jacobian (s):
/// sparser measurements are bridged by sub-steps (4 ms sampling and 5 ms gaps track R_s1
/// within 0.15 / 0.06 Ω with it).
pub const MAX_SUBSTEP_S: f64 = 1e-4;

/// A mean NIS this many times the measured channels per row is a diverged filter.
pub const DIVERGED_NIS_RATIO: f64 = 100.0;

/// The default measurement noise standard deviations of i1, i2, i3 (A), omega (rad/s),
/// theta (rad), torque (N·m).
pub const DEFAULT_NOISE: [f64; 6] = [0.05, 0.05, 0.05, 0.5, 0.01, 1.0];

/// What the filter estimates and how: the parameters identified with the states (of the
/// lumped rotor's R_s1..3, R_m1..3, N_s1..3, R_r, R_br, T_L), their initial guesses (default
/// Table 8's values), the measurement noise per output, the parameters' random-walk
/// intensity (relative to their scale, per √s), and the initial speed (rad/s).
#[derive(Debug, Clone, PartialEq)]
pub struct EkfStudy {
    /// Parameters to estimate.
    pub params: Vec<String>,
    /// Initial guesses (name, value) of estimated parameters.
    pub initial: Vec<(String, f64)>,
    /// Measurement noise standard deviations (output name, value) replacing
    /// [`DEFAULT_NOISE`].
    pub noise: Vec<(String, f64)>,
    /// Random-walk intensity of the parameters, relative to their scale.
    pub param_walk: f64,
    /// Initial rotor speed (rad/s).
    pub speed_rad_s: f64,
}

impl Default for EkfStudy {
    /// No parameter, Table 8's values, the default noise, a walk of 0.05, 365 rad/s.
    fn default() -> Self {
        Self {
            params: Vec::new(),
            initial: Vec::new(),
            noise: Vec::new(),
            param_walk: 0.05,
            speed_rad_s: 365.0,
        }
    }
}

/// The filter's track.
#[derive(Debug, Clone, PartialEq)]
pub struct EkfTrack {
    /// Measurement times (s).
    pub times: Vec<f64>,
    /// The filter's state names: the six motor states, then the parameters.
    pub state_names: Vec<String>,
    /// The estimate after each measurement, one vector per time.
    pub states: Vec<Vec<f64>>,
    /// The measured outputs.
    pub sensors: Vec<String>,
    /// Each estimated parameter: name, final estimate, its standard deviation.
    pub parameters: Vec<(String, f64, f64)>,
    /// Mean normalised innovation squared (about the measured channels per row when
    /// consistent).
    pub mean_nis: f64,
}

impl EkfTrack {
    /// The summary `machdiag ekf` prints (schema `machdiag.ekf/1`).
    pub fn summary_json(&self) -> Value {
        let last = self.states.last().cloned().unwrap_or_default();
        json!({
            "schema": "machdiag.ekf/1",
            "samples": self.times.len(),
            "sensors": self.sensors,
            "final_time_s": self.times.last(),
            "states": self.state_names.iter().zip(&last).map(|(n, v)| json!({"name": n, "estimate": v})).collect::<Vec<_>>(),
            "parameters": self.parameters.iter().map(|(n, v, sd)| json!({
                "name": n, "estimate": v, "standard_deviation": sd,
            })).collect::<Vec<_>>(),
            "mean_nis": self.mean_nis,
        })
    }
}

impl EkfStudy {
    /// Runs the filter over `times` (s, in order) with the measured `channels` (output
    /// name, one value per time, `None` where missing); outputs not named i1, i2, i3, omega
    /// or theta are ignored.
    ///
    /// # Errors
    ///
    /// [`StudyError`]: unknown or repeated names, an initial value for a parameter not
    /// estimated, non-finite or non-positive settings, no measured channel, channels of
    /// another length, no rows, times not finite or out of order, non-finite measurements,
    /// a diverged filter (mean NIS beyond [`DIVERGED_NIS_RATIO`] × the channels per row), and
    /// the filter's own errors.
    pub fn run(
        &self,
        times: &[f64],
        channels: &[(String, Vec<Option<f64>>)],
    ) -> Result<EkfTrack, StudyError> {
        let motor = InductionMotor::table_8();
        let lumped = LumpedRotor::new(&motor);
        let outputs = lumped.output_names();
        let measured: Vec<(usize, &Vec<Option<f64>>)> = channels
            .iter()
            .filter_map(|(n, v)| outputs.iter().position(|o| o == n).map(|o| (o, v)))
            .filter(|&(o, _)| o < 5)
            .collect();
        if measured.is_empty() {
            return Err(StudyError::NoChannel);
        }
        for (name, v) in channels {
            if v.len() != times.len() {
                return Err(StudyError::ChannelLength {
                    name: name.clone(),
                    len: v.len(),
                    times: times.len(),
                });
            }
        }
        let names = lumped.param_names();
        let params = lookup(&self.params, &names, "parameter")?;
        for (n, v) in &self.initial {
            let j = lookup(std::slice::from_ref(n), &names, "parameter")?[0];
            if !params.contains(&j) {
                return Err(StudyError::NotEstimated {
                    name: n.clone(),
                    value: *v,
                });
            }
            if !v.is_finite() {
                return Err(StudyError::NotFinite {
                    what: format!("initial {n}"),
                    value: *v,
                });
            }
        }
        let mut r = DEFAULT_NOISE.map(|s| s * s);
        for (n, v) in &self.noise {
            let o = lookup(std::slice::from_ref(n), &outputs, "output")?[0];
            if !(*v > 0.0 && v.is_finite()) {
                return Err(StudyError::NoisePositive {
                    name: n.clone(),
                    value: *v,
                });
            }
            r[o] = v * v;
        }
        if !(self.param_walk >= 0.0 && self.param_walk.is_finite()) {
            return Err(StudyError::ParamWalk(self.param_walk));
        }
        if !self.speed_rad_s.is_finite() {
            return Err(StudyError::NotFinite {
                what: "speed (rad/s)".into(),
                value: self.speed_rad_s,
            });
        }
        if times.is_empty() {
            return Err(StudyError::NoRows);
        }
        let mut rows: Vec<Vec<Option<f64>>> = Vec::with_capacity(times.len());
        for (row, &t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(StudyError::TimeNotFinite { row, t });
            }
            if row > 0 && t < times[row - 1] {
                return Err(StudyError::TimeOrder {
                    row,
                    t,
                    prev: times[row - 1],
                });
            }
            let mut y = vec![None; outputs.len()];
            for &(o, v) in &measured {
                y[o] = v[row];
            }
            if y.iter().flatten().any(|v| !v.is_finite()) {
                return Err(StudyError::MeasurementNotFinite { row });
            }
            rows.push(y);
        }
        let p_full = lumped.default_params();
        let aug = Augmented::new(lumped, &params).map_err(model_error)?;
        let pa = aug.split_params(&p_full).map_err(model_error)?;
        let mut x0 = vec![
            0.0,
            0.0,
            0.0,
            0.0,
            motor.params().inertia_kg_m2 * self.speed_rad_s,
            0.0,
        ];
        let mut p0 = vec![1e-4, 1e-4, 1e-4, 1e-4, 1.0, 1.0];
        let mut q = vec![1e-6, 1e-6, 1e-6, 1e-6, 1e-2, 1e-6];
        for &j in &params {
            let guess = self
                .initial
                .iter()
                .find(|(n, _)| *n == names[j])
                .map_or(p_full[j], |(_, v)| *v);
            x0.push(guess);
            let scale = guess.abs().max(p_full[j].abs()).max(1e-3);
            p0.push(scale * scale);
            let walk = self.param_walk * scale;
            q.push(walk * walk);
        }
        let mut f = ContinuousDiscreteEkf::new(
            &aug,
            &pa,
            times[0],
            &x0,
            DMatrix::from_diagonal(&DVector::from_vec(p0)),
            DMatrix::from_diagonal(&DVector::from_vec(q)),
            DMatrix::from_diagonal(&DVector::from_row_slice(&r)),
        )
        .map_err(model_error)?
        .with_propagation(Propagation::FrozenJacobianMaxStep {
            max_step_s: MAX_SUBSTEP_S,
        })
        .map_err(model_error)?;
        let mut states = Vec::with_capacity(times.len());
        let mut nis_sum = 0.0;
        for (t, y) in times.iter().zip(&rows) {
            nis_sum += f.step(*t, y).map_err(model_error)?.nis;
            states.push(f.state().to_vec());
        }
        let count: usize = rows.iter().map(|y| y.iter().flatten().count()).sum();
        let mean_nis = nis_sum / rows.len() as f64;
        let expected = count as f64 / rows.len() as f64;
        if !mean_nis.is_finite() || mean_nis > DIVERGED_NIS_RATIO * expected.max(1.0) {
            return Err(StudyError::Diverged { mean_nis, expected });
        }
        let state = f.state();
        let n_states = 6;
        Ok(EkfTrack {
            times: times.to_vec(),
            state_names: aug.state_names(),
            states,
            sensors: measured.iter().map(|&(o, _)| outputs[o].clone()).collect(),
            parameters: params
                .iter()
                .enumerate()
                .map(|(k, &j)| {
                    (
                        names[j].clone(),
                        state[n_states + k],
                        f.covariance()[(n_states + k, n_states + k)].sqrt(),
                    )
                })
                .collect(),
            mean_nis,
        })
    }
}
