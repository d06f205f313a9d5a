//! Results for scripts (CSV, JSON) and for people (plots, HTML; see [`plot`], [`html`]).
//!
//! Every file is written atomically. Column meanings and units are documented on the
//! row types and in the README's output reference.

pub mod html;
pub mod plot;

use std::io;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::atomic;

/// Errors while writing results.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: io::Error,
    },
    /// A row could not be serialised.
    #[error("cannot serialise {path}: {message}")]
    Serialise {
        /// The file.
        path: String,
        /// The cause.
        message: String,
    },
}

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
    /// Flutter speed change from the baseline state (first state) of the variant, %.
    pub change_from_baseline_pct: Option<f64>,
    /// Points of the sweep where the k iteration did not converge.
    pub unconverged_points: usize,
}

/// One row of `vg.csv` (long form): one mode at one speed of one state.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct VgRow {
    /// Aerodynamic variant name.
    pub variant: String,
    /// Span extension fraction p.
    pub p: f64,
    /// Tracked mode index (0-based, in-vacuo order at the lowest speed).
    pub mode: usize,
    /// Airspeed, m/s.
    pub speed_m_s: f64,
    /// Damping ratio ζ = −Re(p)/|p| (negative: unstable).
    pub damping: f64,
    /// Frequency Im(p), rad/s.
    pub frequency_rad_s: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Reduced frequency k = ωb/V.
    pub k: f64,
    /// Whether the p-k iteration converged at this point.
    pub converged: bool,
}

/// Write rows as CSV with a header, atomically.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<(), ReportError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| ReportError::Serialise {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
    }
    let bytes = w.into_inner().map_err(|e| ReportError::Serialise {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    atomic::write(path, &bytes).map_err(|source| ReportError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Write a value as pretty JSON, atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), ReportError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| ReportError::Serialise {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    text.push('\n');
    atomic::write_str(path, &text).map_err(|source| ReportError::Io {
        path: path.display().to_string(),
        source,
    })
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

/// Percentage change of `v` from `base`: 100·(v − base)/base.
pub fn change_pct(v: f64, base: f64) -> f64 {
    100.0 * (v - base) / base
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_header_and_empty_optionals() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.csv");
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
        write_csv(&p, &[row]).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines = text.lines();
        assert!(
            lines
                .next()
                .unwrap()
                .starts_with("variant,p,span_m,flutter_speed_m_s,")
        );
        assert_eq!(lines.next().unwrap(), "qs,0.0,13.5,27.0,,,,,1,0.0,0");
    }

    #[test]
    fn change_is_relative_to_baseline() {
        assert!((change_pct(21.0, 30.0) + 30.0).abs() < 1e-12);
    }
}
