//! # ekf
//!
//! A continuous-discrete extended Kalman filter for any `bondgraph_core::System` (the
//! dissertation's chapter 6): prediction by integrating the model and the covariance
//! equation between measurement times, Jacobians by complex step, updates by a Cholesky
//! solve in Joseph form, missing channels, the validation index (prior NIS and the
//! dissertation's posterior residual) and dynamic process noise. Parameters are tuned by
//! filtering the `bondgraph_core::Augmented` system.
//!
//! ```
//! use bondgraph_core::{Scalar, System};
//! use ekf::ContinuousDiscreteEkf;
//! use nalgebra::DMatrix;
//!
//! /// x' = −x, y = x.
//! struct Decay;
//! impl System for Decay {
//!     fn n_states(&self) -> usize { 1 }
//!     fn n_params(&self) -> usize { 0 }
//!     fn n_outputs(&self) -> usize { 1 }
//!     fn rhs<S: Scalar>(&self, _t: S, x: &[S], _p: &[S], dx: &mut [S]) { dx[0] = -x[0]; }
//!     fn output<S: Scalar>(&self, _t: S, x: &[S], _p: &[S], y: &mut [S]) { y[0] = x[0]; }
//!     fn default_params(&self) -> Vec<f64> { vec![] }
//!     fn initial_state(&self) -> Vec<f64> { vec![1.0] }
//! }
//!
//! let mut f = ContinuousDiscreteEkf::new(&Decay, &[], 0.0, &[0.0],
//!     DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 1),
//!     DMatrix::from_element(1, 1, 1e-4)).unwrap();
//! let report = f.step(0.1, &[Some((-0.1f64).exp())]).unwrap();
//! assert!((f.state()[0] - (-0.1f64).exp()).abs() < 0.01);
//! assert!(report.nis > 0.0);
//! ```

#![warn(missing_docs)]

pub mod consistency;
pub mod error;
pub mod filter;
pub mod identifiability;
pub mod simulation;

pub use consistency::{monte_carlo_consistency, MonteCarloConsistency};
pub use error::EkfError;
pub use filter::{ContinuousDiscreteEkf, DynamicNoise, Propagation, UpdateReport};
pub use identifiability::{check_identifiability, Identifiability};
pub use simulation::{chi_square_mean_interval, nees, parameters_at, Experiment, ParameterChange};
