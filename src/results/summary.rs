//! `flutter_summary.csv`: one row per aerodynamic variant and morph state.

use serde::{Deserialize, Serialize};

use super::CsvFile;

/// One row of `flutter_summary.csv`: one morph state of one aerodynamic variant.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SummaryRow {
    /// Aerodynamic variant name.
    pub variant: String,
    /// Span extension fraction p (0 = baseline).
    pub p: f64,
    /// Semi-span (1 + p)·S, m.
    pub span_m: f64,
    /// Flutter speed, m/s (empty: no flutter in the speed range).
    pub flutter_speed_m_s: Option<f64>,
    /// Flutter frequency, Hz.
    pub flutter_frequency_hz: Option<f64>,
    /// Flutter frequency, rad/s.
    pub flutter_frequency_rad_s: Option<f64>,
    /// Reduced frequency k = ωb/V at flutter.
    pub flutter_k: Option<f64>,
    /// Divergence speed, m/s (empty: none in the speed range).
    pub divergence_speed_m_s: Option<f64>,
    /// Index of the mode that goes unstable (0-based, in-vacuo order at the lowest speed).
    pub critical_mode: Option<usize>,
    /// Flutter speed change from the baseline state (first state) of the variant, %
    /// (see [`change_pct`]).
    pub change_from_baseline_pct: Option<f64>,
    /// Points of the sweep where the k iteration did not converge.
    pub unconverged_points: usize,
}

impl CsvFile for SummaryRow {
    const FILE: &'static str = "flutter_summary.csv";
}

/// Percentage change of `v` from `base`: 100·(v − base)/base.
pub fn change_pct(v: f64, base: f64) -> f64 {
    100.0 * (v - base) / base
}

/// The variant names of summary rows, in order of first appearance.
pub fn variants(rows: &[SummaryRow]) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for r in rows {
        if !names.contains(&r.variant.as_str()) {
            names.push(&r.variant);
        }
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_header_and_empty_optionals() {
        let dir = tempfile::tempdir().unwrap();
        let row = SummaryRow {
            variant: "qs".into(),
            p: 0.0,
            span_m: 13.5,
            flutter_speed_m_s: Some(27.0),
            flutter_frequency_hz: None,
            flutter_frequency_rad_s: None,
            flutter_k: None,
            divergence_speed_m_s: None,
            critical_mode: Some(1),
            change_from_baseline_pct: Some(0.0),
            unconverged_points: 0,
        };
        let p = crate::results::write_rows(dir.path(), std::slice::from_ref(&row)).unwrap();
        assert!(p.ends_with("flutter_summary.csv"));
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines = text.lines();
        assert!(
            lines
                .next()
                .unwrap()
                .starts_with("variant,p,span_m,flutter_speed_m_s,")
        );
        assert_eq!(lines.next().unwrap(), "qs,0.0,13.5,27.0,,,,,1,0.0,0");
        assert_eq!(
            crate::results::read_rows::<SummaryRow>(dir.path()).unwrap(),
            [row]
        );
    }

    #[test]
    fn change_is_relative_to_baseline() {
        assert!((change_pct(21.0, 30.0) + 30.0).abs() < 1e-12);
    }
}
