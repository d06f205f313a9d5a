//! `summary.json`: the machine-readable summary of an analytical run.

use serde::{Deserialize, Serialize};

use super::SummaryRow;

/// The content of `summary.json`.
///
/// `S` is the spec as written by the run (a reference to the typed spec when writing; read
/// it back as [`serde_json::Value`] or as the spec type).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary<S = serde_json::Value> {
    /// Pipeline name.
    pub pipeline: String,
    /// Program version and build identity that produced it.
    pub program_version: String,
    /// Where the results came from (backend, versions, mesh, recording, date, command).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<super::Provenance>,
    /// The spec of the run.
    pub spec: S,
    /// Per variant: the baseline and the per-state summary.
    pub variants: Vec<VariantSummary>,
}

impl<S> Summary<S> {
    /// File name under the results directory.
    pub const FILE: &'static str = "summary.json";
}

/// Summary of one aerodynamic variant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantSummary {
    /// Variant name.
    pub name: String,
    /// Flutter speed of the first state, m/s.
    pub baseline_flutter_speed_m_s: Option<f64>,
    /// In-vacuo natural frequencies of the first state, Hz.
    pub baseline_natural_frequencies_hz: Vec<f64>,
    /// Lift-curve slope of the first state, 1/rad.
    pub baseline_lift_slope: Option<f64>,
    /// One entry per state (the rows of `flutter_summary.csv`).
    pub states: Vec<SummaryRow>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_with_a_borrowed_spec_reads_back_with_a_json_spec() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(Summary::<()>::FILE);
        let spec = serde_json::json!({"name": "s", "flight": {"density": 1.225}});
        let summary = Summary {
            pipeline: "s".into(),
            program_version: "0.1.0".into(),
            provenance: None,
            spec: &spec,
            variants: vec![VariantSummary {
                name: "qs".into(),
                baseline_flutter_speed_m_s: Some(27.0),
                baseline_natural_frequencies_hz: vec![1.0, 2.0],
                baseline_lift_slope: Some(5.9),
                states: vec![],
            }],
        };
        crate::results::write_json(&path, &summary).unwrap();
        let back: Summary = crate::results::read_json(&path).unwrap();
        assert_eq!(back.spec, spec);
        assert_eq!(back.variants, summary.variants);
        let text = std::fs::read_to_string(&path).unwrap();
        let keys: Vec<usize> = ["pipeline", "program_version", "spec", "variants"]
            .iter()
            .map(|k| text.find(&format!("\"{k}\"")).unwrap())
            .collect();
        assert!(keys.is_sorted(), "field order: {keys:?}");
    }
}
