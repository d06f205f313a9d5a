//! `flutter_summary.csv`: one row per damping crossing of every aerodynamic variant and morph
//! state (onsets and re-stabilisations, the first onset marked as the flutter point), and one
//! row with empty crossing columns for a state without any crossing. The state's own columns
//! (flutter speed, divergence, …) repeat on each of its rows, so [`one_per_state`] gives back
//! one row per state.

use serde::{Deserialize, Serialize};

use super::CsvFile;
pub use crate::physics::flutter::CrossingKind;
use crate::physics::morph::Phase;

/// One row of `flutter_summary.csv`: one crossing (or none) of one morph state of one
/// aerodynamic variant.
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
    /// Name of the mode that goes unstable at the flutter speed ("1B", "1T", …, from its
    /// in-vacuo shape).
    pub critical_mode: Option<String>,
    /// Index of that mode (0-based, in-vacuo order).
    pub critical_mode_index: Option<usize>,
    /// Flutter speed change from the baseline state (first state) of the variant, %
    /// (see [`change_pct`]).
    pub change_from_baseline_pct: Option<f64>,
    /// Points of the sweep where the k iteration did not converge.
    pub unconverged_points: usize,
    /// `onset` or `restabilisation` (empty: the state has no crossing).
    pub crossing_kind: Option<CrossingKind>,
    /// Name of the crossing mode.
    pub crossing_mode: Option<String>,
    /// Index of the crossing mode (0-based, in-vacuo order).
    pub crossing_mode_index: Option<usize>,
    /// Speed of the crossing, m/s.
    pub crossing_speed_m_s: Option<f64>,
    /// Frequency at the crossing, Hz.
    pub crossing_frequency_hz: Option<f64>,
    /// Whether this crossing is the flutter point (the state's first onset).
    pub is_flutter: bool,
    /// CFD-coupled runs: the evaluation time of the state, s from the morph start (empty for
    /// analytical states).
    #[serde(default)]
    pub time_s: Option<f64>,
    /// CFD-coupled runs: `initial`, `morph` or `settle` (empty for analytical states).
    #[serde(default)]
    pub phase: Option<Phase>,
}

impl CsvFile for SummaryRow {
    const FILE: &'static str = "flutter_summary.csv";
}

/// Percentage change of `v` from `base`: 100·(v − base)/base.
pub fn change_pct(v: f64, base: f64) -> f64 {
    100.0 * (v - base) / base
}

/// One row per (variant, state): the first row of each, in order (the state columns repeat
/// on every row of a state).
pub fn one_per_state(rows: &[SummaryRow]) -> Vec<SummaryRow> {
    let mut out: Vec<SummaryRow> = Vec::new();
    for r in rows {
        let same = |o: &SummaryRow| {
            o.variant == r.variant
                && o.p.to_bits() == r.p.to_bits()
                && o.time_s.map(f64::to_bits) == r.time_s.map(f64::to_bits)
        };
        if !out.last().is_some_and(same) {
            out.push(r.clone());
        }
    }
    out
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
            critical_mode: Some("1T".into()),
            critical_mode_index: Some(1),
            change_from_baseline_pct: Some(0.0),
            unconverged_points: 0,
            crossing_kind: Some(CrossingKind::Onset),
            crossing_mode: Some("1T".into()),
            crossing_mode_index: Some(1),
            crossing_speed_m_s: Some(27.0),
            crossing_frequency_hz: None,
            is_flutter: true,
            time_s: None,
            phase: None,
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
        assert_eq!(
            lines.next().unwrap(),
            "qs,0.0,13.5,27.0,,,,,1T,1,0.0,0,onset,1T,1,27.0,,true,,"
        );
        assert_eq!(
            crate::results::read_rows::<SummaryRow>(dir.path()).unwrap(),
            std::slice::from_ref(&row)
        );
        let second = SummaryRow {
            crossing_kind: Some(CrossingKind::Restabilisation),
            is_flutter: false,
            ..row.clone()
        };
        let next = SummaryRow {
            p: 0.1,
            ..row.clone()
        };
        let rows = [row.clone(), second, next.clone()];
        assert_eq!(one_per_state(&rows), [row, next]);
    }

    #[test]
    fn change_is_relative_to_baseline() {
        assert!((change_pct(21.0, 30.0) + 30.0).abs() < 1e-12);
    }
}
