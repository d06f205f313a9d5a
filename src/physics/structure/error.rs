//! The structural model's error type and its positivity check.

use thiserror::Error;

/// Errors of the structural model (bad inputs, never a panic).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StructureError {
    /// A quantity that must be strictly positive and finite is not.
    #[error("{name} must be positive and finite, got {value}")]
    NotPositive { name: &'static str, value: f64 },
    /// A quantity is outside its allowed range.
    #[error("{name} = {value} is outside its allowed range {range}")]
    OutOfRange {
        name: &'static str,
        value: f64,
        range: &'static str,
    },
    /// The beam segments do not tile [0, span] contiguously.
    #[error("segment {index}: {reason}")]
    BadSegment { index: usize, reason: String },
    /// The box section geometry is impossible (walls thicker than the box).
    #[error("box section: {0}")]
    BadBox(String),
    /// No bending and no torsion mode were asked for.
    #[error("at least one bending or torsion mode is needed")]
    NoModes,
    /// The assembled mass matrix is not positive definite.
    #[error("mass matrix is not positive definite (check masses and inertias)")]
    MassNotPositive,
    /// The assembled stiffness matrix is singular or not positive definite.
    #[error("stiffness matrix is not positive definite (check EI, GJ and the modes)")]
    StiffnessNotPositive,
    /// A linear-algebra routine failed.
    #[error("eigen-solution failed: {0}")]
    Eigen(String),
}

// A strictly positive, finite input, or the error naming it.
pub(super) fn positive(name: &'static str, value: f64) -> Result<f64, StructureError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(StructureError::NotPositive { name, value })
    }
}
