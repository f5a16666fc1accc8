//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong in induction-motor, each variant carrying the offending
/// value.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MotorError {
    /// A parameter out of its admissible range.
    #[error("{name} = {value} is outside its admissible range {range}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Admissible range, in words.
        range: &'static str,
    },
    /// The stator/rotor inductance matrix [[L_s, L_m], [L_m, L_r]] is not positive definite.
    #[error("inductances L_s = {ls} H, L_r = {lr} H, L_m = {lm} H are not positive definite (L_s L_r - L_m^2 = {determinant:e})")]
    InductanceNotPositiveDefinite {
        /// Stator self inductance (H).
        ls: f64,
        /// Rotor self inductance (H).
        lr: f64,
        /// Mutual inductance (H).
        lm: f64,
        /// L_s L_r − L_m².
        determinant: f64,
    },
    /// A parameter vector of the wrong length.
    #[error("parameter vector has length {found}, expected {expected}")]
    ParameterLength {
        /// Expected length.
        expected: usize,
        /// Given length.
        found: usize,
    },
    /// A state vector of the wrong length.
    #[error("state vector has length {found}, expected {expected}")]
    StateLength {
        /// Expected length.
        expected: usize,
        /// Given length.
        found: usize,
    },
    /// The supply gave a non-finite voltage.
    #[error("supply voltage is not finite at t = {time} s: phase {phase} = {value}")]
    NonFiniteSupply {
        /// Time (s).
        time: f64,
        /// Phase (1–3).
        phase: usize,
        /// The voltage.
        value: f64,
    },
    /// The operation needs a symmetric machine (equal phases and bars).
    #[error("{what} needs a symmetric machine (equal phase parameters and equal bars)")]
    NotSymmetric {
        /// What was asked.
        what: &'static str,
    },
    /// No steady state: the motor cannot carry the load on the stable branch.
    #[error("no steady state for a load of {load_nm} N·m (pull-out torque {pull_out_nm} N·m)")]
    NoSteadyState {
        /// Requested load (N·m).
        load_nm: f64,
        /// Largest torque over friction found on the motoring branch (N·m).
        pull_out_nm: f64,
    },
    /// The time integration failed.
    #[error("simulation failed: {source}")]
    Integration {
        /// The integrator's error.
        #[from]
        source: bondgraph_core::CoreError,
    },
}

impl MotorError {
    /// `Ok(v)` when `v` is finite and positive (or zero if `allow_zero`).
    pub(crate) fn check(
        name: &'static str,
        value: f64,
        allow_zero: bool,
    ) -> Result<f64, MotorError> {
        if value.is_finite() && (value > 0.0 || (allow_zero && value == 0.0)) {
            Ok(value)
        } else {
            Err(MotorError::InvalidParameter {
                name,
                value,
                range: if allow_zero { "[0, ∞)" } else { "(0, ∞)" },
            })
        }
    }
}
