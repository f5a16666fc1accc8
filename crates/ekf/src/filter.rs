//! The continuous-discrete extended Kalman filter.
//!
//! Between measurements the state and covariance follow
//!
//! $$ \dot{\hat x} = f(t, \hat x, p), \qquad \dot P = A P + P A^\top + Q, \quad
//!    A = \partial f/\partial x, $$
//!
//! integrated by RK4 substeps (A re-evaluated at every stage, or frozen over each substep).
//! At a measurement y with H = ∂h/∂x, S = H P Hᵀ + R,
//! K = P Hᵀ S⁻¹ (by a Cholesky solve, no inverse), x⁺ = x + K r with the innovation
//! r = y − h(x), and the Joseph form P⁺ = (I − K H) P (I − K H)ᵀ + K R Kᵀ, symmetrised.
//! Channels may be missing (`None`): the update uses the rows present.
//!
//! Validation index: ε = rᵀ S⁻¹ r for the prior innovation (the normalised innovation
//! squared, χ² with m degrees of freedom for a consistent filter) and, as the dissertation
//! defines it (eq. 8), for the posterior residual r⁺ = y − h(x⁺) with the same S.
//!
//! Dynamic process noise: Q_ii = ε̄^{γ_i} Q0_ii with ε̄ the prior index, smoothed
//! exponentially and clamped to [ε_min, ε_max]; γ_i = 0 keeps Q_ii static.

use bondgraph_core::{JacobianEvaluator, JacobianMethod, System};
use nalgebra::{DMatrix, DVector};

use crate::error::EkfError;

/// How the covariance is propagated between measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Propagation {
    /// RK4 on the joint (x, P) equations with `substeps` per interval, A at every stage.
    Rk4 {
        /// Substeps per measurement interval.
        substeps: usize,
    },
    /// RK4 for x, and for P with A frozen at the start of each substep (one Jacobian per
    /// substep: the cheap option for fast sampling).
    FrozenJacobian {
        /// Substeps per measurement interval.
        substeps: usize,
    },
    /// As [`Propagation::FrozenJacobian`], with as many substeps in each interval as keep
    /// them at most `max_step_s` long: irregular sampling, gaps and coarse rates keep the
    /// integration step the dynamics need.
    FrozenJacobianMaxStep {
        /// The longest substep (s).
        max_step_s: f64,
    },
}

impl Default for Propagation {
    fn default() -> Self {
        Self::Rk4 { substeps: 1 }
    }
}

/// The most substeps [`Propagation::FrozenJacobianMaxStep`] takes across one interval (a
/// gap of 10⁷ longest substeps is a wrong time column, not a pause).
pub const MAX_SUBSTEPS_PER_INTERVAL: f64 = 1e7;

/// Dynamic process noise Q_ii = ε̄^{γ_i} Q0_ii.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicNoise {
    /// Exponent per state (0: static).
    pub gamma: Vec<f64>,
    /// Exponential smoothing weight of the new index (1: no smoothing).
    pub smoothing: f64,
    /// Bounds on the index used.
    pub bounds: (f64, f64),
}

/// What one update did.
#[derive(Debug, Clone, PartialEq)]
pub struct UpdateReport {
    /// Time (s).
    pub time: f64,
    /// Channels used.
    pub channels: Vec<usize>,
    /// Prior innovation y − h(x⁻).
    pub innovation: Vec<f64>,
    /// rᵀ S⁻¹ r of the innovation (NIS).
    pub nis: f64,
    /// Posterior residual y − h(x⁺).
    pub posterior_residual: Vec<f64>,
    /// The dissertation's validation index: the posterior residual in S⁻¹.
    pub posterior_index: f64,
}

/// A continuous-discrete EKF for any [`System`] with fixed parameters `p` (augment the
/// parameters to be tuned with `bondgraph_core::Augmented`).
#[derive(Debug, Clone)]
pub struct ContinuousDiscreteEkf<'a, Sys: System> {
    sys: &'a Sys,
    p: Vec<f64>,
    t: f64,
    x: DVector<f64>,
    pm: DMatrix<f64>,
    q0: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    propagation: Propagation,
    dynamic: Option<DynamicNoise>,
    smoothed_index: f64,
    jac: JacobianEvaluator,
    a: DMatrix<f64>,
    h_full: DMatrix<f64>,
    max_trace: f64,
    stages: Stages,
}

/// The RK4 stages of the propagation, kept between steps so that a step does not allocate.
#[derive(Debug, Clone, Default)]
struct Stages {
    x: DVector<f64>,
    p: DMatrix<f64>,
    ap: DMatrix<f64>,
    kx: [DVector<f64>; 4],
    kp: [DMatrix<f64>; 4],
}

impl Stages {
    fn new(n: usize) -> Self {
        Self {
            x: DVector::zeros(n),
            p: DMatrix::zeros(n, n),
            ap: DMatrix::zeros(n, n),
            kx: std::array::from_fn(|_| DVector::zeros(n)),
            kp: std::array::from_fn(|_| DMatrix::zeros(n, n)),
        }
    }
}

/// Checks a covariance: square n × n, symmetric to 1e-12 of its largest entry, and
/// positive definite (or semi-definite).
fn check_covariance(
    which: &'static str,
    m: &DMatrix<f64>,
    n: usize,
    semi: bool,
) -> Result<(), EkfError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(EkfError::DimensionMismatch {
            what: which,
            expected: n,
            found: m.nrows().max(m.ncols()),
        });
    }
    if let Some(v) = m.iter().find(|v| !v.is_finite()) {
        return Err(EkfError::InvalidSetting {
            name: which,
            value: *v,
            range: "finite entries",
        });
    }
    let asymmetry = (m - m.transpose()).amax();
    if asymmetry > 1e-12 * m.amax().max(f64::MIN_POSITIVE) {
        return Err(EkfError::NotSymmetric { which, asymmetry });
    }
    let min = m.clone().symmetric_eigenvalues().min();
    let ok = if semi {
        min >= -1e-12 * m.amax()
    } else {
        min > 0.0
    };
    if !ok {
        return Err(EkfError::NotPositiveDefinite {
            which,
            kind: if semi { "semi-definite" } else { "definite" },
            min_eigenvalue: min,
        });
    }
    Ok(())
}

impl<'a, Sys: System> ContinuousDiscreteEkf<'a, Sys> {
    /// A filter at time `t0` with estimate `x0`, covariance `p0`, process noise `q`
    /// (continuous-time spectral density) and measurement noise `r` of all outputs.
    ///
    /// # Errors
    ///
    /// [`EkfError::DimensionMismatch`]; [`EkfError::NotSymmetric`] or
    /// [`EkfError::NotPositiveDefinite`] for P0 and R (definite) and Q (semi-definite).
    pub fn new(
        sys: &'a Sys,
        p: &[f64],
        t0: f64,
        x0: &[f64],
        p0: DMatrix<f64>,
        q: DMatrix<f64>,
        r: DMatrix<f64>,
    ) -> Result<Self, EkfError> {
        let n = sys.n_states();
        let m = sys.n_outputs();
        if x0.len() != n {
            return Err(EkfError::DimensionMismatch {
                what: "x0",
                expected: n,
                found: x0.len(),
            });
        }
        if p.len() != sys.n_params() {
            return Err(EkfError::DimensionMismatch {
                what: "parameters",
                expected: sys.n_params(),
                found: p.len(),
            });
        }
        check_covariance("P0", &p0, n, false)?;
        check_covariance("Q", &q, n, true)?;
        check_covariance("R", &r, m, false)?;
        let jac = JacobianEvaluator::new(sys, JacobianMethod::default())?;
        Ok(Self {
            sys,
            p: p.to_vec(),
            t: t0,
            x: DVector::from_column_slice(x0),
            max_trace: 1e12 * p0.trace().max(1.0),
            pm: p0,
            q0: q.clone(),
            q,
            r,
            propagation: Propagation::default(),
            dynamic: None,
            smoothed_index: 1.0,
            jac,
            a: DMatrix::zeros(n, n),
            h_full: DMatrix::zeros(m, n),
            stages: Stages::new(n),
        })
    }

    /// How A = ∂f/∂x and H = ∂h/∂x are computed (default: complex step;
    /// `JacobianMethod::Dual` is exact too and cheaper per column).
    ///
    /// # Errors
    ///
    /// [`EkfError::Core`] for an invalid method step.
    pub fn with_jacobian_method(mut self, method: JacobianMethod) -> Result<Self, EkfError> {
        self.jac = JacobianEvaluator::new(self.sys, method)?;
        Ok(self)
    }

    /// The propagation scheme.
    ///
    /// # Errors
    ///
    /// [`EkfError::InvalidSetting`] for zero substeps.
    pub fn with_propagation(mut self, propagation: Propagation) -> Result<Self, EkfError> {
        let s = match propagation {
            Propagation::Rk4 { substeps } | Propagation::FrozenJacobian { substeps } => substeps,
            Propagation::FrozenJacobianMaxStep { max_step_s } => {
                if !(max_step_s > 0.0 && max_step_s.is_finite()) {
                    return Err(EkfError::InvalidSetting {
                        name: "longest substep (s)",
                        value: max_step_s,
                        range: "(0, ∞)",
                    });
                }
                1
            }
        };
        if s == 0 {
            return Err(EkfError::InvalidSetting {
                name: "substeps",
                value: 0.0,
                range: "[1, ∞)",
            });
        }
        self.propagation = propagation;
        Ok(self)
    }

    /// Dynamic process noise.
    ///
    /// # Errors
    ///
    /// [`EkfError::DimensionMismatch`] for a γ of the wrong length,
    /// [`EkfError::InvalidSetting`] for negative or non-finite γ, a smoothing outside
    /// (0, 1] or bounds that are not 0 < lo ≤ hi.
    pub fn with_dynamic_noise(mut self, d: DynamicNoise) -> Result<Self, EkfError> {
        if d.gamma.len() != self.x.len() {
            return Err(EkfError::DimensionMismatch {
                what: "gamma",
                expected: self.x.len(),
                found: d.gamma.len(),
            });
        }
        if let Some(g) = d.gamma.iter().find(|g| !(**g >= 0.0 && g.is_finite())) {
            return Err(EkfError::InvalidSetting {
                name: "gamma",
                value: *g,
                range: "[0, ∞)",
            });
        }
        if !(d.smoothing > 0.0 && d.smoothing <= 1.0) {
            return Err(EkfError::InvalidSetting {
                name: "smoothing",
                value: d.smoothing,
                range: "(0, 1]",
            });
        }
        if !(d.bounds.0 > 0.0 && d.bounds.1 >= d.bounds.0 && d.bounds.1.is_finite()) {
            return Err(EkfError::InvalidSetting {
                name: "index bounds",
                value: d.bounds.0,
                range: "0 < lower ≤ upper",
            });
        }
        self.dynamic = Some(d);
        Ok(self)
    }

    /// The estimate.
    pub fn state(&self) -> &[f64] {
        self.x.as_slice()
    }

    /// The covariance.
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.pm
    }

    /// The current process noise (after dynamic adaptation).
    pub fn process_noise(&self) -> &DMatrix<f64> {
        &self.q
    }

    /// The filter's time (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// (ẋ, Ṗ) at (t, x, P) into `dx`, `dp`, with A evaluated at (t, x) unless `frozen`
    /// is given; `ap` is scratch.
    fn derivatives_into(
        &mut self,
        t: f64,
        x: &DVector<f64>,
        pm: &DMatrix<f64>,
        frozen: bool,
        dx: &mut DVector<f64>,
        dp: &mut DMatrix<f64>,
        ap: &mut DMatrix<f64>,
    ) -> Result<(), EkfError> {
        self.sys.rhs(t, x.as_slice(), &self.p, dx.as_mut_slice());
        if !frozen {
            self.jac
                .rhs_state_jacobian(self.sys, t, x.as_slice(), &self.p, &mut self.a)?;
        }
        // Ṗ = A P + (A P)ᵀ + Q.
        ap.gemm(1.0, &self.a, pm, 0.0);
        let n = pm.nrows();
        for j in 0..n {
            for i in 0..n {
                dp[(i, j)] = ap[(i, j)] + ap[(j, i)] + self.q[(i, j)];
            }
        }
        Ok(())
    }

    /// Propagates the estimate and covariance to `t_to`.
    ///
    /// # Errors
    ///
    /// [`EkfError::TimeReversal`]; [`EkfError::Divergence`] when the covariance's trace
    /// exceeds 10¹² times its initial value or turns non-finite.
    pub fn predict(&mut self, t_to: f64) -> Result<(), EkfError> {
        if t_to < self.t {
            return Err(EkfError::TimeReversal {
                time: t_to,
                filter_time: self.t,
            });
        }
        if t_to == self.t {
            return Ok(());
        }
        let (substeps, frozen) = match self.propagation {
            Propagation::Rk4 { substeps } => (substeps, false),
            Propagation::FrozenJacobian { substeps } => (substeps, true),
            Propagation::FrozenJacobianMaxStep { max_step_s } => {
                let n = ((t_to - self.t) / max_step_s).ceil();
                if n > MAX_SUBSTEPS_PER_INTERVAL {
                    return Err(EkfError::InvalidSetting {
                        name: "measurement interval (s)",
                        value: t_to - self.t,
                        range: "at most 1e7 longest substeps",
                    });
                }
                ((n as usize).max(1), true)
            }
        };
        let h = (t_to - self.t) / substeps as f64;
        let mut st = std::mem::take(&mut self.stages);
        for _ in 0..substeps {
            let t = self.t;
            if frozen {
                self.jac.rhs_state_jacobian(
                    self.sys,
                    t,
                    self.x.as_slice(),
                    &self.p,
                    &mut self.a,
                )?;
            }
            // Classical RK4 on (x, P): stage s at t + c_s h from x + a_s h k_{s−1}.
            let nodes = [0.0, 0.5, 0.5, 1.0];
            for s in 0..4 {
                st.x.copy_from(&self.x);
                st.p.copy_from(&self.pm);
                if s > 0 {
                    st.x.axpy(nodes[s] * h, &st.kx[s - 1], 1.0);
                    st.p.zip_apply(&st.kp[s - 1], |p, k| *p += nodes[s] * h * k);
                }
                let (kx, kp) = (&mut st.kx[s], &mut st.kp[s]);
                let (xs, ps, ap) = (&st.x, &st.p, &mut st.ap);
                let r = self.derivatives_into(t + nodes[s] * h, xs, ps, frozen, kx, kp, ap);
                if let Err(e) = r {
                    self.stages = st;
                    return Err(e);
                }
            }
            let w = h / 6.0;
            for (k, c) in [(0, 1.0), (1, 2.0), (2, 2.0), (3, 1.0)] {
                self.x.axpy(c * w, &st.kx[k], 1.0);
                self.pm.zip_apply(&st.kp[k], |p, d| *p += c * w * d);
            }
            // Keep P symmetric.
            let n = self.pm.nrows();
            for j in 0..n {
                for i in 0..j {
                    let m = 0.5 * (self.pm[(i, j)] + self.pm[(j, i)]);
                    self.pm[(i, j)] = m;
                    self.pm[(j, i)] = m;
                }
            }
            self.t = t + h;
            let trace = self.pm.trace();
            if !trace.is_finite() || trace > self.max_trace || !self.x.iter().all(|v| v.is_finite())
            {
                self.stages = st;
                return Err(EkfError::Divergence {
                    time: self.t,
                    reason: format!("covariance trace {trace:e}"),
                });
            }
        }
        self.stages = st;
        self.t = t_to;
        Ok(())
    }

    /// Updates with the measurement `y` (one entry per output, `None` for a missing
    /// channel) at the filter's time.
    ///
    /// # Errors
    ///
    /// [`EkfError::DimensionMismatch`]; [`EkfError::NonFiniteMeasurement`];
    /// [`EkfError::Divergence`] when S is not positive definite.
    pub fn update(&mut self, y: &[Option<f64>]) -> Result<UpdateReport, EkfError> {
        let m = self.sys.n_outputs();
        if y.len() != m {
            return Err(EkfError::DimensionMismatch {
                what: "measurement",
                expected: m,
                found: y.len(),
            });
        }
        let channels: Vec<usize> = (0..m).filter(|&i| y[i].is_some()).collect();
        for &i in &channels {
            let v = y[i].unwrap_or(f64::NAN);
            if !v.is_finite() {
                return Err(EkfError::NonFiniteMeasurement {
                    time: self.t,
                    index: i,
                    value: v,
                });
            }
        }
        let n = self.x.len();
        let k = channels.len();
        if k == 0 {
            return Ok(UpdateReport {
                time: self.t,
                channels,
                innovation: vec![],
                nis: 0.0,
                posterior_residual: vec![],
                posterior_index: 0.0,
            });
        }
        let mut hx = vec![0.0; m];
        self.sys.output(self.t, self.x.as_slice(), &self.p, &mut hx);
        self.jac.output_state_jacobian(
            self.sys,
            self.t,
            self.x.as_slice(),
            &self.p,
            &mut self.h_full,
        )?;
        let h = DMatrix::from_fn(k, n, |i, j| self.h_full[(channels[i], j)]);
        let r = DMatrix::from_fn(k, k, |i, j| self.r[(channels[i], channels[j])]);
        let innovation =
            DVector::from_fn(k, |i, _| y[channels[i]].unwrap_or(0.0) - hx[channels[i]]);
        let hp = &h * &self.pm;
        let s = &hp * h.transpose() + &r;
        let s = (&s + s.transpose()) * 0.5;
        let chol = s.clone().cholesky().ok_or_else(|| EkfError::Divergence {
            time: self.t,
            reason: "innovation covariance S is not positive definite".into(),
        })?;
        // K = P Hᵀ S⁻¹ = (S⁻¹ H P)ᵀ
        let gain = chol.solve(&hp).transpose();
        let nis = innovation.dot(&chol.solve(&innovation));
        self.x += &gain * &innovation;
        let ikh = DMatrix::identity(n, n) - &gain * &h;
        let pn = &ikh * &self.pm * ikh.transpose() + &gain * &r * gain.transpose();
        self.pm = (&pn + pn.transpose()) * 0.5;
        let mut hx_post = vec![0.0; m];
        self.sys
            .output(self.t, self.x.as_slice(), &self.p, &mut hx_post);
        let post = DVector::from_fn(k, |i, _| {
            y[channels[i]].unwrap_or(0.0) - hx_post[channels[i]]
        });
        let posterior_index = post.dot(&chol.solve(&post));
        if let Some(d) = &self.dynamic {
            let e = nis.clamp(d.bounds.0, d.bounds.1);
            self.smoothed_index = (1.0 - d.smoothing) * self.smoothed_index + d.smoothing * e;
            for i in 0..n {
                self.q[(i, i)] = self.q0[(i, i)] * self.smoothed_index.powf(d.gamma[i]);
            }
        }
        Ok(UpdateReport {
            time: self.t,
            channels,
            innovation: innovation.as_slice().to_vec(),
            nis,
            posterior_residual: post.as_slice().to_vec(),
            posterior_index,
        })
    }

    /// Predicts to `t` and updates with `y`.
    ///
    /// # Errors
    ///
    /// As [`ContinuousDiscreteEkf::predict`] and [`ContinuousDiscreteEkf::update`].
    pub fn step(&mut self, t: f64, y: &[Option<f64>]) -> Result<UpdateReport, EkfError> {
        self.predict(t)?;
        self.update(y)
    }
}
