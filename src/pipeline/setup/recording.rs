//! A canned recording matched against the spec: its `provenance.json` carries the resolved CFD
//! inputs it was made from (`inputs`, shaped like [`CfdInputs`]), and a replay is refused when
//! any of them differs from the spec's, with every difference listed. Post-processing settings
//! (slope window, evaluation times) are not inputs of the recording and may differ.

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::cfd::CfdInputs;
use crate::cfd::forces::canned::Recording;
use crate::engine::fingerprint::flatten;

/// Why a recording cannot be replayed for a spec.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The provenance file cannot be read (missing, a link, too large, not JSON or YAML).
    #[error(transparent)]
    Unreadable(#[from] crate::cfd::forces::ForceError),
    /// The provenance does not say which inputs the recording was made from.
    #[error(
        "{path}: no `inputs` (the resolved CFD inputs the recording was made from), so it cannot be matched against the spec; add them or record the run again"
    )]
    NoInputs { path: PathBuf },
    /// The recorded inputs do not have the expected shape.
    #[error("{path}: `inputs` is not a set of CFD inputs: {message}")]
    BadInputs { path: PathBuf, message: String },
    /// The recording was made from other inputs than the spec's.
    #[error(
        "the recording {dir} was made from other CFD inputs than the spec's, so replaying it would give another case's forces:\n{}",
        .differences.join("\n")
    )]
    Mismatch {
        dir: PathBuf,
        /// One line per differing field: `cfd.wing.alpha_deg: spec 8.0, recording 4.0`.
        differences: Vec<String>,
    },
}

/// Check that the recording in `dir` was made from `inputs`. Its provenance is read as the
/// replay reads it (confined to the recording, bounded).
pub fn check(dir: &Path, inputs: &CfdInputs) -> Result<(), RecordingError> {
    let (provenance, path) = Recording::new(dir).provenance()?;
    let recorded = provenance
        .inputs
        .ok_or_else(|| RecordingError::NoInputs { path: path.clone() })?;
    let recorded: CfdInputs =
        serde_path_to_error::deserialize(&recorded).map_err(|e| RecordingError::BadInputs {
            path,
            message: e.to_string(),
        })?;
    let differences = differences(inputs, &recorded);
    if differences.is_empty() {
        Ok(())
    } else {
        Err(RecordingError::Mismatch {
            dir: dir.to_path_buf(),
            differences,
        })
    }
}

/// Each field that differs, as `cfd.<field>: spec A, recording B`.
fn differences(spec: &CfdInputs, recorded: &CfdInputs) -> Vec<String> {
    let a = flatten(&serde_json::to_value(spec).unwrap_or(Value::Null));
    let b = flatten(&serde_json::to_value(recorded).unwrap_or(Value::Null));
    let mut out = Vec::new();
    for (k, va) in &a {
        let vb = b.get(k).unwrap_or(&Value::Null);
        if !same(va, vb) {
            out.push(format!(
                "cfd.{}: spec {}, recording {}",
                spec_path(k),
                show(va),
                show(vb)
            ));
        }
    }
    out
}

/// The spec path of a resolved input: the settle criterion sits under `cfd.morph.settle`
/// in a spec (`settle: {max, until}`), beside the morph in [`CfdInputs`].
fn spec_path(key: &str) -> String {
    match key.strip_prefix("morph.until") {
        Some(rest) => format!("morph.settle.until{rest}"),
        None => key.to_string(),
    }
}

/// Equal values; numbers to 1e-12 relative (decimal round trips).
fn same(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
        _ => a == b,
    }
}

/// A value as written in a spec (`8.0`, `"2412"`).
fn show(v: &Value) -> String {
    match v {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            if x.fract() == 0.0 && x.abs() < 1e15 {
                format!("{x:.1}")
            } else {
                x.to_string()
            }
        }
        Value::Null => "not set".into(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Spec;

    fn inputs(name: &str) -> CfdInputs {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("pipelines")
            .join(format!("{name}.yaml"));
        let spec = Spec::load(&path).unwrap();
        CfdInputs::resolve(spec.cfd.as_ref().unwrap())
    }

    #[test]
    fn shipped_recordings_match_their_specs() {
        for name in ["span_extension", "span_extension_smoke"] {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("openfoam_cases")
                .join(name);
            check(&dir, &inputs(name)).unwrap();
        }
    }

    #[test]
    fn every_difference_is_listed_with_both_values() {
        let spec = inputs("span_extension");
        let mut other = spec.clone();
        other.wing.alpha_deg = 8.0;
        other.wing.naca = "2412".into();
        let d = differences(&other, &spec);
        assert_eq!(
            d,
            [
                "cfd.wing.alpha_deg: spec 8.0, recording 4.0",
                "cfd.wing.naca: spec \"2412\", recording \"0012\""
            ]
        );
    }

    #[test]
    fn a_settle_criterion_is_named_by_its_spec_path() {
        let spec = inputs("span_extension");
        let mut other = spec.clone();
        other.morph.until = Some(crate::cfd::settle::SettleCriterion {
            lift_change: 1e-3,
            over: 0.2,
        });
        assert_eq!(
            differences(&other, &spec),
            [
                "cfd.morph.settle.until.lift_change: spec 0.001, recording not set",
                "cfd.morph.settle.until.over: spec 0.2, recording not set"
            ]
        );
    }
}
