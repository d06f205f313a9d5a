//! The inputs of the p-k solver besides the structure and the aerodynamics: the flight
//! condition and the numerical settings.

// Comparisons are written `!(x > 0.0)` on purpose so that NaN fails them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::Serialize;

use super::error::FlutterError;

/// Air density and the speeds to sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Flight {
    /// Air density ρ, kg/m³.
    pub density: f64,
    /// Speeds, m/s, strictly increasing and positive.
    pub speeds: Vec<f64>,
}

impl Flight {
    /// `count` evenly spaced speeds from `v0` to `v1` inclusive.
    pub fn linspace(density: f64, v0: f64, v1: f64, count: usize) -> Self {
        let speeds = if count <= 1 {
            vec![v0]
        } else {
            (0..count)
                .map(|i| v0 + (v1 - v0) * i as f64 / (count - 1) as f64)
                .collect()
        };
        Self { density, speeds }
    }

    // ρ > 0 and 0 < V₁ < V₂ < …, all finite.
    pub(super) fn validate(&self) -> Result<(), FlutterError> {
        if !(self.density.is_finite() && self.density > 0.0) {
            return Err(FlutterError::Flight(format!(
                "density must be positive, got {}",
                self.density
            )));
        }
        if self.speeds.is_empty() {
            return Err(FlutterError::Flight("the speed list is empty".into()));
        }
        if !(self.speeds[0].is_finite() && self.speeds[0] > 0.0) {
            return Err(FlutterError::Flight(format!(
                "speeds must be positive (p-k needs V > 0), first is {}",
                self.speeds[0]
            )));
        }
        for (i, w) in self.speeds.windows(2).enumerate() {
            if !(w[1] > w[0]) || !w[1].is_finite() {
                return Err(FlutterError::Flight(format!(
                    "speeds must increase strictly: speed {} = {} follows {}",
                    i + 1,
                    w[1],
                    w[0]
                )));
            }
        }
        Ok(())
    }
}

/// How each mode's root is found at a new speed (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Tracking {
    /// Newton continuation on det Z(p) with a MAC check, full eigen-solution as fallback.
    Continuation,
    /// Full eigen-solution in every k iteration, root chosen by MAC.
    FullEigen,
}

/// Numerical settings of the p-k solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SolverSettings {
    /// Relative tolerance on k between two iterations.
    pub k_tolerance: f64,
    /// Maximum k iterations per mode and speed; beyond it the point is flagged unconverged.
    pub max_iterations: usize,
    /// Minimum MAC with the previous speed's eigenvector for a continuation step to be accepted.
    pub mac_threshold: f64,
    /// Relative tolerance on the refined flutter and divergence speeds.
    pub refine_tolerance: f64,
    /// Root-finding strategy.
    pub tracking: Tracking,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            k_tolerance: 1e-7,
            max_iterations: 50,
            mac_threshold: 0.9,
            refine_tolerance: 1e-9,
            tracking: Tracking::Continuation,
        }
    }
}
