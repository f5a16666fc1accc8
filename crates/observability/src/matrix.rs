//! The observability matrix O = ∂Y/∂[x₀, p_sel] of the stacked Lie derivatives
//! Y = [h_sel, L_f h_sel, …, L_f^K h_sel] (rows ordered by derivative order, then output).
//!
//! Columns come from one of three differentiations of the Taylor expansion:
//! [`Differentiation::ComplexStep`] (the expansion over `Taylor<Complex64, N>` with
//! x₀ + i h e_j, exact to rounding), [`Differentiation::Dual`] (forward-mode AD, the
//! expansion over `Taylor<Taylor<f64, 2>, N>`: exact, no step at all) and
//! [`Differentiation::CentralDifference`] (two real expansions per column).

use bondgraph_core::{Complex64, System, Taylor};
use nalgebra::DMatrix;

use crate::error::ObservabilityError;
use crate::lie::{check_point, output_series, with_terms};

/// How the columns of O are computed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub enum Differentiation {
    /// Complex step, h = 1e-30 relative.
    #[default]
    ComplexStep,
    /// Forward-mode automatic differentiation (dual numbers).
    Dual,
    /// Central differences with a relative step.
    CentralDifference {
        /// Step relative to max(|x_j|, 1).
        relative_step: f64,
    },
}

/// What to observe: which outputs (sensors), which parameters to identify with the states,
/// and the highest Lie-derivative order K (default: the number of unknowns minus one).
#[derive(Debug, Clone, PartialEq)]
pub struct ObservabilityProblem {
    /// Selected outputs (indices into the model's outputs).
    pub outputs: Vec<usize>,
    /// Parameters identified together with the states (indices into the parameters).
    pub params: Vec<usize>,
    /// Highest Lie-derivative order.
    pub order: usize,
    /// States left out of the analysis (treated as known), e.g. the rotor angle.
    pub excluded_states: Vec<usize>,
}

impl ObservabilityProblem {
    /// All states, the given outputs and parameters, order n_unknowns − 1.
    pub fn new<Sys: System>(sys: &Sys, outputs: &[usize], params: &[usize]) -> Self {
        Self {
            outputs: outputs.to_vec(),
            params: params.to_vec(),
            order: (sys.n_states() + params.len()).saturating_sub(1),
            excluded_states: Vec::new(),
        }
    }

    /// Leaves `states` out of the unknowns (the order follows).
    pub fn without_states(mut self, states: &[usize]) -> Self {
        self.excluded_states = states.to_vec();
        self.order = self.order.saturating_sub(states.len());
        self
    }

    /// The unknowns: state columns then parameter columns, as (is_parameter, index).
    pub fn unknowns<Sys: System>(&self, sys: &Sys) -> Vec<(bool, usize)> {
        (0..sys.n_states())
            .filter(|i| !self.excluded_states.contains(i))
            .map(|i| (false, i))
            .chain(self.params.iter().map(|&j| (true, j)))
            .collect()
    }

    /// Names of the unknowns (a parameter index beyond the system's, which the analyses
    /// refuse with [`ObservabilityError::IndexOutOfRange`], is named `parameter #i (out of
    /// range)`).
    pub fn unknown_names<Sys: System>(&self, sys: &Sys) -> Vec<String> {
        let (sn, pn) = (sys.state_names(), sys.param_names());
        self.unknowns(sys)
            .iter()
            .map(|&(is_p, i)| {
                let names = if is_p { &pn } else { &sn };
                names.get(i).cloned().unwrap_or_else(|| {
                    format!(
                        "{} #{i} (out of range)",
                        if is_p { "parameter" } else { "state" }
                    )
                })
            })
            .collect()
    }

    pub(crate) fn check<Sys: System>(&self, sys: &Sys) -> Result<(), ObservabilityError> {
        if self.outputs.is_empty() {
            return Err(ObservabilityError::EmptySensorSet);
        }
        for &o in &self.outputs {
            if o >= sys.n_outputs() {
                return Err(ObservabilityError::IndexOutOfRange {
                    what: "output",
                    index: o,
                    len: sys.n_outputs(),
                });
            }
        }
        for &j in &self.params {
            if j >= sys.n_params() {
                return Err(ObservabilityError::IndexOutOfRange {
                    what: "parameter",
                    index: j,
                    len: sys.n_params(),
                });
            }
        }
        for &i in &self.excluded_states {
            if i >= sys.n_states() {
                return Err(ObservabilityError::IndexOutOfRange {
                    what: "state",
                    index: i,
                    len: sys.n_states(),
                });
            }
        }
        Ok(())
    }
}

/// Stacks the selected outputs' Lie derivatives from Taylor coefficients (k! c_k).
fn stack<S: Copy, const N: usize>(
    series: &[[S; N]],
    outputs: &[usize],
    terms: usize,
    mut put: impl FnMut(usize, S, f64),
) {
    let mut factorial = 1.0;
    for k in 0..terms {
        if k > 0 {
            factorial *= k as f64;
        }
        for (j, &o) in outputs.iter().enumerate() {
            put(k * outputs.len() + j, series[o][k], factorial);
        }
    }
}

/// The stacked Lie-derivative vector Y at (t, x, p).
///
/// # Errors
///
/// As [`observability_matrix`].
pub fn stacked_lie_derivatives<Sys: System>(
    sys: &Sys,
    t: f64,
    x: &[f64],
    p: &[f64],
    problem: &ObservabilityProblem,
) -> Result<Vec<f64>, ObservabilityError> {
    problem.check(sys)?;
    check_point(sys, t, x, p, problem.order)?;
    let terms = problem.order + 1;
    let mut y = vec![0.0; terms * problem.outputs.len()];
    with_terms!(terms, N => {
        let s = output_series::<Sys, f64, N>(sys, t, x, p, terms);
        stack(&s, &problem.outputs, terms, |r, v, f| y[r] = v * f);
    });
    Ok(y)
}

/// The observability matrix O at (t, x, p): rows (K + 1)·(number of outputs), one column
/// per unknown of `problem`.
///
/// # Errors
///
/// [`ObservabilityError::EmptySensorSet`], [`ObservabilityError::IndexOutOfRange`],
/// [`ObservabilityError::TaylorOrderTooHigh`], [`ObservabilityError::NonFinite`], shape
/// errors.
pub fn observability_matrix<Sys: System>(
    sys: &Sys,
    t: f64,
    x: &[f64],
    p: &[f64],
    problem: &ObservabilityProblem,
    method: Differentiation,
) -> Result<DMatrix<f64>, ObservabilityError> {
    problem.check(sys)?;
    check_point(sys, t, x, p, problem.order)?;
    let terms = problem.order + 1;
    let unknowns = problem.unknowns(sys);
    let rows = terms * problem.outputs.len();
    let mut o = DMatrix::zeros(rows, unknowns.len());
    for (col, &(is_param, idx)) in unknowns.iter().enumerate() {
        let base = if is_param { p[idx] } else { x[idx] };
        match method {
            Differentiation::ComplexStep => {
                let h = 1e-30 * base.abs().max(1.0);
                let mut xc: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
                let mut pc: Vec<Complex64> = p.iter().map(|&v| Complex64::new(v, 0.0)).collect();
                if is_param {
                    pc[idx].im = h;
                } else {
                    xc[idx].im = h;
                }
                with_terms!(terms, N => {
                    let s = output_series::<Sys, Complex64, N>(sys, t, &xc, &pc, terms);
                    stack(&s, &problem.outputs, terms, |r, v, f| o[(r, col)] = v.im / h * f);
                });
            }
            Differentiation::Dual => {
                type D = Taylor<f64, 2>;
                let mut xd: Vec<D> = x.iter().map(|&v| D::constant(v)).collect();
                let mut pd: Vec<D> = p.iter().map(|&v| D::constant(v)).collect();
                if is_param {
                    pd[idx] = D::variable(p[idx]);
                } else {
                    xd[idx] = D::variable(x[idx]);
                }
                with_terms!(terms, N => {
                    let s = output_series::<Sys, D, N>(sys, t, &xd, &pd, terms);
                    stack(&s, &problem.outputs, terms, |r, v, f| o[(r, col)] = v.coefficient(1) * f);
                });
            }
            Differentiation::CentralDifference { relative_step } => {
                let h = relative_step * base.abs().max(1.0);
                let eval = |sign: f64| {
                    let (mut xs, mut ps) = (x.to_vec(), p.to_vec());
                    if is_param {
                        ps[idx] += sign * h;
                    } else {
                        xs[idx] += sign * h;
                    }
                    let mut y = vec![0.0; rows];
                    with_terms!(terms, N => {
                        let s = output_series::<Sys, f64, N>(sys, t, &xs, &ps, terms);
                        stack(&s, &problem.outputs, terms, |r, v, f| y[r] = v * f);
                    });
                    y
                };
                let (plus, minus) = (eval(1.0), eval(-1.0));
                for r in 0..rows {
                    o[(r, col)] = (plus[r] - minus[r]) / (2.0 * h);
                }
            }
        }
    }
    Ok(o)
}
