//! # machdiag
//!
//! Model-based and signal-based diagnostics of rotating machinery. This facade re-exports
//! the workspace's crates under one name:
//!
//! | module | crate | what it is for |
//! |---|---|---|
//! | [`core`] | `bondgraph-core` | `Scalar`, `System`, Jacobians, integrators, Taylor series |
//! | [`bearing`] | `rebearing` | ball-bearing dynamics with localized faults |
//! | [`featureplot`] | `featureplot` | feature plots and fault indicators for vibration signals |
//! | [`motor`] | `induction-motor` | three-phase squirrel-cage induction motor model |
//! | [`observability`] | `observability` | nonlinear observability and identifiability |
//! | [`ekf`] | `ekf` | continuous-discrete extended Kalman filter |

#![warn(missing_docs)]

pub use bondgraph_core as core;
pub use ekf;
pub use featureplot;
pub use induction_motor as motor;
pub use observability;
pub use rebearing as bearing;

pub mod example_support;
pub mod figures;
pub mod input;
pub mod motor_study;
pub mod plot;
pub mod report;
pub mod simulation;
