//! Filter consistency from Monte Carlo runs, as Bar-Shalom, Li & Kirubarajan (2001, §5.4)
//! test it.
//!
//! A consistent filter's NEES at one step is χ²(n) (n the state dimension; NIS: χ²(m), m
//! the measured channels). The values of one run at successive steps are *not* independent
//! (an error lasts for as long as the dynamics remember it), so the mean over a run's steps
//! does not have the spread of the mean of independent χ² values, and an interval that
//! assumes it (`chi_square_mean_interval(n, runs·steps)`) is far too narrow. Two tests that
//! hold:
//!
//! 1. **Per step, across runs.** Runs are independent, so at each step k the Monte Carlo
//!    average ε̄_k = (1/R) Σ_i ε_{i,k} is χ²(nR)/R: ε̄_k lies in the two-sided 95 % interval
//!    [`step_interval`](MonteCarloConsistency::step_interval) at about 95 % of the steps.
//!    The fraction is reported, not tested: it is a mean of correlated indicators, and its
//!    spread depends on the correlation time (with errors that last a tenth of the run, a
//!    fraction of 85 % is a two-sigma event of a consistent filter). It shows *where* a
//!    filter is inconsistent (a transient after a parameter change, a start-up).
//! 2. **The grand mean, with the runs' own spread.** Each run's time average is one
//!    independent sample whatever the autocorrelation within the run; their standard
//!    deviation s gives the grand mean's standard error s/√R, and the grand mean must lie
//!    within [`MEAN_Z`] standard errors of n.
//!
//! ```
//! use ekf::monte_carlo_consistency;
//!
//! // Three runs of four steps of a 1-dimensional statistic (made-up values near 1).
//! let runs = vec![
//!     vec![0.4, 1.9, 0.8, 1.2],
//!     vec![1.1, 0.3, 2.2, 0.7],
//!     vec![0.9, 1.4, 0.6, 1.0],
//! ];
//! let c = monte_carlo_consistency(&runs, 1).unwrap();
//! assert_eq!(c.step_means.len(), 4);
//! assert!((c.mean - 1.0416666666666667).abs() < 1e-12);
//! ```

use crate::error::EkfError;
use crate::simulation::chi_square_mean_interval;

/// The z of the per-step interval: two-sided 95 %.
pub const STEP_Z: f64 = 1.959_963_984_540_054;

/// Standard errors of the grand mean allowed around the expected value (≈ 99.7 % for a
/// normal mean; with 20 runs Student's t gives 99.3 %).
pub const MEAN_Z: f64 = 3.0;

/// The result of [`monte_carlo_consistency`].
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarloConsistency {
    /// Independent runs R.
    pub runs: usize,
    /// Steps per run.
    pub steps: usize,
    /// Degrees of freedom n of the statistic.
    pub dof: usize,
    /// The Monte Carlo average at each step.
    pub step_means: Vec<f64>,
    /// The two-sided 95 % interval of one step's average of R values of χ²(n).
    pub step_interval: (f64, f64),
    /// The fraction of steps whose average lies in [`Self::step_interval`].
    pub fraction_inside: f64,
    /// The grand mean over runs and steps.
    pub mean: f64,
    /// The standard error of the grand mean, from the spread of the runs' time averages.
    pub mean_standard_error: f64,
    /// n ± [`MEAN_Z`] standard errors.
    pub mean_interval: (f64, f64),
}

impl MonteCarloConsistency {
    /// Whether the grand mean lies inside [`Self::mean_interval`] (the test that holds
    /// whatever the autocorrelation within the runs).
    pub fn is_consistent(&self) -> bool {
        (self.mean_interval.0..=self.mean_interval.1).contains(&self.mean)
    }
}

/// The consistency tests of a statistic with `dof` degrees of freedom (NEES: the state
/// dimension, NIS: the measured channels) from `values[run][step]`.
///
/// # Errors
///
/// [`EkfError::InvalidSetting`] for fewer than 2 runs, no steps, `dof` = 0 or a non-finite
/// or negative value; [`EkfError::DimensionMismatch`] when the runs have different lengths.
pub fn monte_carlo_consistency(
    values: &[Vec<f64>],
    dof: usize,
) -> Result<MonteCarloConsistency, EkfError> {
    let runs = values.len();
    if runs < 2 {
        return Err(EkfError::InvalidSetting {
            name: "Monte Carlo runs",
            value: runs as f64,
            range: "at least 2",
        });
    }
    if dof == 0 {
        return Err(EkfError::InvalidSetting {
            name: "degrees of freedom",
            value: 0.0,
            range: "at least 1",
        });
    }
    let steps = values[0].len();
    if steps == 0 {
        return Err(EkfError::InvalidSetting {
            name: "steps per run",
            value: 0.0,
            range: "at least 1",
        });
    }
    for run in values {
        if run.len() != steps {
            return Err(EkfError::DimensionMismatch {
                what: "Monte Carlo run",
                expected: steps,
                found: run.len(),
            });
        }
        if let Some(&bad) = run.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(EkfError::InvalidSetting {
                name: "NEES/NIS value",
                value: bad,
                range: "[0, ∞)",
            });
        }
    }
    let r = runs as f64;
    let step_means: Vec<f64> = (0..steps)
        .map(|k| values.iter().map(|run| run[k]).sum::<f64>() / r)
        .collect();
    let step_interval = chi_square_mean_interval(dof, runs, STEP_Z);
    let inside = step_means
        .iter()
        .filter(|m| (step_interval.0..=step_interval.1).contains(*m))
        .count();
    let run_means: Vec<f64> = values
        .iter()
        .map(|run| run.iter().sum::<f64>() / steps as f64)
        .collect();
    let mean = run_means.iter().sum::<f64>() / r;
    let var = run_means
        .iter()
        .map(|m| (m - mean) * (m - mean))
        .sum::<f64>()
        / (r - 1.0);
    let se = (var / r).sqrt();
    let n = dof as f64;
    Ok(MonteCarloConsistency {
        runs,
        steps,
        dof,
        step_means,
        step_interval,
        fraction_inside: inside as f64 / steps as f64,
        mean,
        mean_standard_error: se,
        mean_interval: (n - MEAN_Z * se, n + MEAN_Z * se),
    })
}
