//! `slopes.csv`: the smoothed C_L and the lift-curve slope at the evaluation times.

use serde::{Deserialize, Serialize};

use super::CsvFile;
use crate::physics::morph::Phase;

/// One row of `slopes.csv`: one evaluation time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlopeRow {
    /// Evaluation time from the start of the morph, s.
    pub time_s: f64,
    /// Semi-span S(t), m.
    pub span_m: f64,
    /// Smoothed C_L at this time (of the first run for a pair of runs).
    pub cl: f64,
    /// Lift-curve slope a, 1/rad.
    pub slope_per_rad: f64,
    /// `morph` or `settle`.
    pub phase: Phase,
}

impl CsvFile for SlopeRow {
    const FILE: &'static str = "slopes.csv";
}
