//! The error type of the flutter solution.

use thiserror::Error;

use crate::physics::aero::AeroError;

/// Errors of the flutter solution.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FlutterError {
    /// Bad aerodynamic input.
    #[error("aerodynamics: {0}")]
    Aero(#[from] AeroError),
    /// Bad flight condition.
    #[error("flight condition: {0}")]
    Flight(String),
    /// The aeroelastic mass matrix is singular.
    #[error("aeroelastic mass matrix is singular at V = {speed} m/s")]
    SingularMass { speed: f64 },
    /// The eigen-solver failed.
    #[error("eigen-solution failed at V = {speed} m/s: {reason}")]
    Eigen { speed: f64, reason: String },
}
