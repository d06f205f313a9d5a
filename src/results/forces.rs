//! `forces.csv`: the stitched force history with lift and C_L per sample.

use serde::{Deserialize, Serialize};

use super::CsvFile;
use crate::physics::morph::Phase;

/// One row of `forces.csv`: one sample of the force history. Column names are snake_case with
/// their unit last (`fx_n` in N, `lift_n` in N), as in every result file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceRow {
    /// Time from the start of the morph, s.
    pub time_s: f64,
    /// Semi-span S(t), m.
    pub span_m: f64,
    /// Planform area A(t) = S(t)·c̄, m².
    pub area_m2: f64,
    /// Total force, x component, N.
    pub fx_n: f64,
    /// Total force, y component, N.
    pub fy_n: f64,
    /// Total force, z component, N.
    pub fz_n: f64,
    /// Lift L = F·ê, N.
    pub lift_n: f64,
    /// C_L = L/(q A(t)) with the instantaneous area, unsmoothed.
    pub cl: f64,
    /// `morph` or `settle`.
    pub phase: Phase,
}

impl CsvFile for ForceRow {
    const FILE: &'static str = "forces.csv";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_snake_case_with_units_and_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let row = ForceRow {
            time_s: 0.5,
            span_m: 1.8,
            area_m2: 1.08,
            fx_n: 1.0,
            fy_n: 0.0,
            fz_n: 70.0,
            lift_n: 70.0,
            cl: 0.26,
            phase: Phase::Morph,
        };
        let p = crate::results::write_rows(dir.path(), &[row]).unwrap();
        let text = std::fs::read_to_string(p).unwrap();
        assert_eq!(
            text.lines().next().unwrap(),
            "time_s,span_m,area_m2,fx_n,fy_n,fz_n,lift_n,cl,phase"
        );
        assert_eq!(
            crate::results::read_rows::<ForceRow>(dir.path()).unwrap(),
            [row]
        );
    }
}
