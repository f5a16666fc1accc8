//! The Table 8 induction motor's studies as the command line and the Python package run
//! them: a start-up from rest to arrays ([`startup`]), the observability and
//! identifiability analysis along that start-up ([`ObservabilityStudy`]), and the extended
//! Kalman filter that tracks the states and chosen parameters from measurements
//! ([`EkfStudy`]).
//!
//! ```
//! use machdiag::motor_study::{startup, ObservabilityStudy};
//!
//! // 0.2 s of the start-up at 5 kHz with a stator asymmetry (R_s1 2.1 → 2.5 Ω).
//! let run = startup(0.2, 5_000.0, &[("R_s1".to_string(), 2.5)]).unwrap();
//! assert_eq!(run.names, ["i1", "i2", "i3", "omega", "theta", "torque"]);
//! assert_eq!(run.times.len(), 1001);
//! // Kirchhoff at the star point: the phase currents sum to zero at every sample.
//! let peak = run.outputs[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
//! for k in 0..run.times.len() {
//!     let sum = run.outputs[0][k] + run.outputs[1][k] + run.outputs[2][k];
//!     assert!(sum.abs() < 1e-9 * peak);
//! }
//!
//! // From the three currents alone the rotor angle is unobservable (fig. 54: rank 5 of 6).
//! let study = ObservabilityStudy { step_s: 0.2, ..ObservabilityStudy::default() };
//! let report = study.run().unwrap();
//! assert!(report.rank.iter().all(|&r| r == 5));
//! assert_eq!(report.add_sensor[0].0, "theta");
//! ```

use bondgraph_core::integrate::{
    Dopri5, Dopri5Options, OutputRecorder, SampleGrid, Stats, SystemOde,
};
use bondgraph_core::System;
use induction_motor::InductionMotor;

mod ekf;
mod observability;

pub use self::ekf::{EkfStudy, EkfTrack, DEFAULT_NOISE, DIVERGED_NIS_RATIO, MAX_SUBSTEP_S};
pub use self::observability::{ObservabilityReport, ObservabilityStudy};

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
    /// An initial value for a parameter that is not estimated.
    #[error("initial {name}={value}: {name} is not estimated; add it to the parameters")]
    NotEstimated {
        /// The parameter.
        name: String,
        /// The value given.
        value: f64,
    },
    /// A value that must be finite is not.
    #[error("{what} {value}: not a finite value")]
    NotFinite {
        /// What it is.
        what: String,
        /// The value.
        value: f64,
    },
    /// A measurement noise standard deviation that is not positive.
    #[error("noise {name}={value}: a standard deviation must be positive")]
    NoisePositive {
        /// The output.
        name: String,
        /// The value given.
        value: f64,
    },
    /// A negative random-walk intensity.
    #[error("parameter walk {0}: the random-walk intensity must be ≥ 0")]
    ParamWalk(f64),
    /// No measured output among the channels.
    #[error("no measured channels: name them i1, i2, i3, omega or theta")]
    NoChannel,
    /// A channel of another length than the times.
    #[error("channel {name} has {len} samples where there are {times} times")]
    ChannelLength {
        /// The channel.
        name: String,
        /// Its length.
        len: usize,
        /// The number of times.
        times: usize,
    },
    /// No measurement row.
    #[error("no measurement rows")]
    NoRows,
    /// A time that is not finite (row index from 0).
    #[error("row {row}: time {t} is not finite")]
    TimeNotFinite {
        /// The row.
        row: usize,
        /// The time.
        t: f64,
    },
    /// Times out of order (row index from 0).
    #[error(
        "row {row}: time {t} s is before the previous row's {prev} s (rows must be in time order)"
    )]
    TimeOrder {
        /// The row.
        row: usize,
        /// Its time (s).
        t: f64,
        /// The previous row's (s).
        prev: f64,
    },
    /// A measurement that is not finite (row index from 0; a missing one is None).
    #[error("row {row}: a measurement is not finite")]
    MeasurementNotFinite {
        /// The row.
        row: usize,
    },
    /// The filter's innovations are far beyond their covariance.
    #[error("the filter diverged: mean NIS {mean_nis:.3e} where a consistent filter gives about {expected:.1} (the measured channels per row); check the noise, the initial values, the speed and the times")]
    Diverged {
        /// Mean normalised innovation squared.
        mean_nis: f64,
        /// What a consistent filter gives: measured channels per row.
        expected: f64,
    },
    /// A start-up of more samples than [`MAX_STARTUP_SAMPLES`].
    #[error("{duration_s} s at {fs} Hz is {samples:.3e} samples; at most {MAX_STARTUP_SAMPLES:.0e} (a lower rate or a shorter start-up)")]
    TooManySamples {
        /// The duration (s).
        duration_s: f64,
        /// The rate (Hz).
        fs: f64,
        /// Their product.
        samples: f64,
    },
    /// A sampling rate that is not positive and finite.
    #[error("sampling rate must be positive and finite, got {0} Hz")]
    SamplingRate(f64),
    /// The model, integrator or analysis refused (their message).
    #[error("{0}")]
    Model(String),
}

pub(crate) fn model_error(e: impl std::fmt::Display) -> StudyError {
    StudyError::Model(e.to_string())
}

/// The longest start-up simulated (s): the Table 8 motor reaches its steady state within
/// 1 s; 1000 s take about 20 s to simulate.
pub const MAX_DURATION_S: f64 = 1_000.0;

/// The most analysis times one observability run takes (duration / step): each needs the
/// observability matrix's complex-step derivatives and an SVD, about a millisecond
/// (10⁴ times: 12 s on one core).
pub const MAX_ANALYSIS_TIMES: f64 = 20_000.0;

/// The most samples a start-up records (each holds six outputs: 10⁷ of them take 480 MB;
/// 1000 s at 10 kHz).
pub const MAX_STARTUP_SAMPLES: f64 = 1e7;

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
/// duration outside (0, [`MAX_DURATION_S`]], a non-positive rate, more than
/// [`MAX_STARTUP_SAMPLES`] samples, or the model's own errors.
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
    let samples = duration_s * fs;
    if samples > MAX_STARTUP_SAMPLES {
        return Err(StudyError::TooManySamples {
            duration_s,
            fs,
            samples,
        });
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

/// The positions of `list`'s names among `names`; blank names are skipped.
pub(crate) fn lookup(
    list: &[String],
    names: &[String],
    what: &'static str,
) -> Result<Vec<usize>, StudyError> {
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
