//! Where the two cases live (`<work>/case/steady`, `<work>/case/unsteady`), the fields each
//! of their time directories must hold, and the `processor<N>` directories of a decomposed
//! case.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::CaseError;
use super::error::io;

/// Paths of the two cases.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Layout {
    /// `<work>/case`.
    pub root: PathBuf,
    /// Mesh + init (simpleFoam; its "time" is the iteration number).
    pub steady: PathBuf,
    /// Morph + settle (pimpleFoam).
    pub unsteady: PathBuf,
}

impl Layout {
    /// `<work>/case/{steady,unsteady}`.
    pub fn new(work: &Path) -> Self {
        let root = work.join("case");
        Self {
            steady: root.join("steady"),
            unsteady: root.join("unsteady"),
            root,
        }
    }
}

/// Fields written by the steady solver and copied to the unsteady start.
pub const STEADY_FIELDS: &[&str] = &["U", "p", "nut", "nuTilda"];
/// Fields every morph time directory must hold to restart from it.
pub const MORPH_FIELDS: &[&str] = &[
    "U",
    "p",
    "nut",
    "nuTilda",
    "pointMotionU",
    "polyMesh/points",
];
/// Fields every settle time directory must hold.
pub const SETTLE_FIELDS: &[&str] = &["U", "p", "nut", "nuTilda"];

/// `processor<N>` directories of a decomposed case, sorted by N.
pub fn processor_dirs(case_dir: &Path) -> Result<Vec<PathBuf>, CaseError> {
    let mut v: Vec<(u32, PathBuf)> = Vec::new();
    let rd = match std::fs::read_dir(case_dir) {
        Ok(rd) => rd,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(case_dir)(e)),
    };
    for e in rd {
        let e = e.map_err(io(case_dir))?;
        let name = e.file_name().to_string_lossy().to_string();
        if let Some(n) = name
            .strip_prefix("processor")
            .and_then(|n| n.parse::<u32>().ok())
        {
            v.push((n, e.path()));
        }
    }
    v.sort();
    Ok(v.into_iter().map(|(_, p)| p).collect())
}
