//! Where a result came from: the `provenance` object of `summary.json` and the provenance
//! block of the report. Enough to reproduce the result: the backend, the program's version and
//! build identity, the OpenFOAM version and the mesh, the recording replayed (with its own
//! provenance), the spec (path and content hash), the command line, the host and the date.

use serde::{Deserialize, Serialize};

/// The provenance of a run's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Where the aerodynamics came from: `analytical` (strip theory only), `openfoam`,
    /// `canned` (a recorded OpenFOAM run replayed) or `stub` (synthetic lift, for CI).
    pub backend: String,
    /// The program: crate version and build identity (`0.1.0+<16 hex digits>`).
    pub program: String,
    /// OpenFOAM fork and version that computed the forces (`openfoam` backend), if any.
    #[serde(default)]
    pub openfoam: Option<String>,
    /// Mesh cells (from checkMesh), if a mesh was made by this run.
    #[serde(default)]
    pub mesh_cells: Option<u64>,
    /// checkMesh's verdict, if a mesh was made by this run.
    #[serde(default)]
    pub check_mesh: Option<String>,
    /// y+ on each wall patch at the end of the steady initialisation (the `yPlus` function
    /// object), if this run's init wrote it: where the first cell sits against the wall
    /// treatment's range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y_plus: Option<Vec<crate::cfd::foam::yplus::PatchYPlus>>,
    /// The recording replayed (`canned` backend): its directory and its own provenance.
    #[serde(default)]
    pub recording: Option<serde_json::Value>,
    /// The spec file as given on the command line.
    pub spec_file: String,
    /// SHA-256 of the spec file's bytes.
    pub spec_sha256: Option<String>,
    /// The command line of the run that wrote the results.
    pub command: Vec<String>,
    /// The host that wrote the results.
    pub host: String,
    /// When the results were written (RFC 3339, UTC).
    pub date: String,
}

impl Provenance {
    /// The provenance as (label, value) lines for people (the report's block).
    pub fn lines(&self) -> Vec<(String, String)> {
        let mut v = vec![
            ("aerodynamics".to_string(), self.backend_label()),
            ("program".into(), format!("pipeline {}", self.program)),
        ];
        if let Some(f) = &self.openfoam {
            v.push(("OpenFOAM".into(), f.clone()));
        }
        if let Some(c) = self.mesh_cells {
            let verdict = self.check_mesh.as_deref().unwrap_or("not checked");
            v.push(("mesh".into(), format!("{c} cells (checkMesh: {verdict})")));
        }
        if let Some(rows) = self.y_plus.as_ref().filter(|r| !r.is_empty()) {
            let each: Vec<String> = rows
                .iter()
                .map(|r| {
                    format!(
                        "{}: min {:.1}, average {:.1}, max {:.1}",
                        r.patch, r.min, r.average, r.max
                    )
                })
                .collect();
            v.push(("y+ (steady init)".into(), each.join("; ")));
        }
        if let Some(r) = &self.recording {
            v.push(("recording".into(), recording_line(r)));
        }
        let spec = match &self.spec_sha256 {
            Some(h) => format!("{} (sha256 {})", self.spec_file, &h[..h.len().min(16)]),
            None => self.spec_file.clone(),
        };
        v.push(("spec".into(), spec));
        v.push(("command".into(), self.command.join(" ")));
        v.push(("host, date".into(), format!("{}, {}", self.host, self.date)));
        v
    }

    /// What the backend means, in words.
    pub fn backend_label(&self) -> String {
        match self.backend.as_str() {
            "analytical" => "strip theory (no CFD)".into(),
            "openfoam" => "OpenFOAM simulation of the morph (this run)".into(),
            "canned" => "recorded OpenFOAM run, replayed".into(),
            "stub" => "stub (synthetic lift: lifting line with a Wagner lag; not CFD)".into(),
            other => other.into(),
        }
    }
}

/// One line about a recording: its directory, OpenFOAM version and mesh.
fn recording_line(r: &serde_json::Value) -> String {
    let s = |k: &str| r.get(k).and_then(|v| v.as_str()).unwrap_or("?").to_string();
    let p = |k: &str| {
        r.get("provenance")
            .and_then(|p| p.get(k))
            .and_then(|v| v.as_str())
            .unwrap_or("?")
            .to_string()
    };
    format!(
        "{} ({}; {}; {})",
        s("recording"),
        p("openfoam_version"),
        p("mesh"),
        p("date")
    )
}
