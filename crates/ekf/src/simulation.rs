//! A simulation harness: a truth model whose parameters change over time, seeded noisy
//! measurements, Monte Carlo runs in parallel, and the consistency statistics of a filter
//! (NEES against the truth, NIS of the innovations) with their χ² bounds.

use bondgraph_core::integrate::{Dopri5, Dopri5Options, SampleGrid, SystemOde};
use bondgraph_core::System;
use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

use crate::error::EkfError;

/// A change of one parameter of the truth model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParameterChange {
    /// The parameter jumps to `value` at `at_s`.
    Step {
        /// Parameter index.
        param: usize,
        /// Time (s).
        at_s: f64,
        /// New value.
        value: f64,
    },
    /// The parameter moves linearly to `to` between `start_s` and `end_s`.
    Ramp {
        /// Parameter index.
        param: usize,
        /// Start (s).
        start_s: f64,
        /// End (s).
        end_s: f64,
        /// Final value.
        to: f64,
    },
}

/// The parameters of the truth model at time `t`, from the nominal `p0` and `changes`
/// (applied in order).
///
/// # Errors
///
/// [`EkfError::DimensionMismatch`] for a change of a parameter index beyond `p0`.
pub fn parameters_at(
    p0: &[f64],
    changes: &[ParameterChange],
    t: f64,
) -> Result<Vec<f64>, EkfError> {
    let mut p = p0.to_vec();
    for c in changes {
        let (ParameterChange::Step { param, .. } | ParameterChange::Ramp { param, .. }) = *c;
        if param >= p.len() {
            return Err(EkfError::DimensionMismatch {
                what: "parameter index of a change (parameters)",
                expected: p.len(),
                found: param + 1,
            });
        }
    }
    for c in changes {
        match *c {
            ParameterChange::Step { param, at_s, value } => {
                if t >= at_s {
                    p[param] = value;
                }
            }
            ParameterChange::Ramp {
                param,
                start_s,
                end_s,
                to,
            } => {
                let from = p[param];
                if t >= end_s {
                    p[param] = to;
                } else if t > start_s {
                    p[param] = from + (to - from) * (t - start_s) / (end_s - start_s);
                }
            }
        }
    }
    Ok(p)
}

/// A simulated experiment: true states and noisy measurements at the sample times.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// True states at the sample times.
    pub states: Vec<Vec<f64>>,
    /// True parameters at the sample times.
    pub params: Vec<Vec<f64>>,
    /// Noisy outputs at the sample times.
    pub measurements: Vec<Vec<f64>>,
}

impl Experiment {
    /// Simulates `sys` from `x0` with parameters `p0` changed by `changes` (held constant
    /// over each sample interval, at their value at its start), sampled at `fs` for `n`
    /// samples after t = 0, with Gaussian noise of standard deviations `noise_std` per
    /// output, seeded.
    ///
    /// # Errors
    ///
    /// [`EkfError::DimensionMismatch`], [`EkfError::InvalidSetting`] and integration errors.
    pub fn simulate<Sys: System>(
        sys: &Sys,
        p0: &[f64],
        changes: &[ParameterChange],
        x0: &[f64],
        fs: f64,
        n: usize,
        noise_std: &[f64],
        seed: u64,
    ) -> Result<Self, EkfError> {
        if noise_std.len() != sys.n_outputs() {
            return Err(EkfError::DimensionMismatch {
                what: "noise standard deviations",
                expected: sys.n_outputs(),
                found: noise_std.len(),
            });
        }
        let normals = noise_std
            .iter()
            .map(|&s| {
                Normal::new(0.0, s).map_err(|_| EkfError::InvalidSetting {
                    name: "noise standard deviation",
                    value: s,
                    range: "[0, ∞)",
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let mut x = x0.to_vec();
        let solver = Dopri5::new(
            Dopri5Options::default()
                .with_rtol(1e-10)?
                .with_atol(1e-12)?,
        );
        let mut out = Self {
            times: Vec::with_capacity(n),
            states: Vec::with_capacity(n),
            params: Vec::with_capacity(n),
            measurements: Vec::with_capacity(n),
        };
        let mut t = 0.0;
        for k in 1..=n {
            let t_next = k as f64 / fs;
            let p = parameters_at(p0, changes, t)?;
            let mut ode = SystemOde::new(sys, &p)?;
            solver
                .clone()
                .integrate(&mut ode, t, &mut x, t_next, &SampleGrid::None, &mut ())?;
            t = t_next;
            let p_now = parameters_at(p0, changes, t)?;
            let mut y = vec![0.0; sys.n_outputs()];
            sys.output(t, &x, &p_now, &mut y);
            for (v, d) in y.iter_mut().zip(&normals) {
                *v += d.sample(&mut rng);
            }
            out.times.push(t);
            out.states.push(x.clone());
            out.params.push(p_now);
            out.measurements.push(y);
        }
        Ok(out)
    }
}

/// Normalised estimation error squared eᵀ P⁻¹ e with e = truth − estimate.
///
/// # Errors
///
/// [`EkfError::DimensionMismatch`] when the estimate or P does not match the truth's
/// length; [`EkfError::Divergence`] (at time NaN) when P is not positive definite.
pub fn nees(truth: &[f64], estimate: &[f64], p: &DMatrix<f64>) -> Result<f64, EkfError> {
    for (what, found) in [
        ("estimate", estimate.len()),
        ("covariance rows", p.nrows()),
        ("covariance columns", p.ncols()),
    ] {
        if found != truth.len() {
            return Err(EkfError::DimensionMismatch {
                what,
                expected: truth.len(),
                found,
            });
        }
    }
    let e = DVector::from_fn(truth.len(), |i, _| truth[i] - estimate[i]);
    let chol = p.clone().cholesky().ok_or_else(|| EkfError::Divergence {
        time: f64::NAN,
        reason: "covariance not positive definite".into(),
    })?;
    Ok(e.dot(&chol.solve(&e)))
}

/// A two-sided interval that the mean of `samples` independent χ²(dof) values falls in
/// with probability `1 − 2·tail` (Wilson–Hilferty approximation of the χ²(dof·samples)
/// quantiles, divided by `samples`).
///
/// Only for *independent* values, such as one step's NEES over independent Monte Carlo
/// runs: a filter's NEES at successive steps of one run is correlated, and the mean over
/// them needs [`crate::consistency`]'s tests.
pub fn chi_square_mean_interval(dof: usize, samples: usize, z: f64) -> (f64, f64) {
    let k = (dof * samples) as f64;
    let q = |zz: f64| k * (1.0 - 2.0 / (9.0 * k) + zz * (2.0 / (9.0 * k)).sqrt()).powi(3);
    (q(-z) / samples as f64, q(z) / samples as f64)
}
