//! `flutter_vs_time.csv`: flutter at each evaluation time during and after the morph.

use serde::{Deserialize, Serialize};

use super::CsvFile;
use crate::physics::morph::Phase;

/// One row of `flutter_vs_time.csv`: one aerodynamic variant at one evaluation time.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FlutterTimeRow {
    /// The aerodynamic variant (the spec's `aero[].name`).
    pub variant: String,
    /// Time from the start of the morph, s.
    pub time_s: f64,
    /// `morph` (structure and aerodynamics vary) or `settle` (only the aerodynamics).
    pub phase: Phase,
    /// CFD semi-span S(t), m.
    pub span_m: f64,
    /// Span extension p(t) = S(t)/S0 − 1 applied to the structural model.
    pub p: f64,
    /// Semi-span of the structural model, (1 + p)·S_struct, m.
    pub structural_span_m: f64,
    /// Lift L = C_L·q·A(t) (smoothed), N.
    pub lift_n: f64,
    /// Lift coefficient with the instantaneous area (smoothed).
    pub cl: f64,
    /// Lift-curve slope from CFD, 1/rad.
    pub cfd_slope_per_rad: f64,
    /// Flutter speed with the CFD slope, m/s.
    pub flutter_speed_cfd_m_s: Option<f64>,
    /// Flutter frequency with the CFD slope, Hz.
    pub flutter_frequency_cfd_hz: Option<f64>,
    /// Flutter speed with the thin-airfoil slope 2π, m/s.
    pub flutter_speed_thin_airfoil_m_s: Option<f64>,
    /// Flutter frequency with the thin-airfoil slope, Hz.
    pub flutter_frequency_thin_airfoil_hz: Option<f64>,
}

impl CsvFile for FlutterTimeRow {
    const FILE: &'static str = "flutter_vs_time.csv";
}
