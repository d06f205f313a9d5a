//! The one error type of case writing, checking and resume.

use std::path::{Path, PathBuf};

use crate::cfd::foam::format::FormatError;
use crate::cfd::foam::polymesh::MeshError;
use crate::cfd::foam::render::RenderError;
use crate::cfd::geometry::GeometryError;

/// A case could not be written, checked or rewound.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// A value cannot enter a dictionary.
    #[error(transparent)]
    Format(#[from] FormatError),
    /// The wing surface could not be built.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A template failed to render.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The meshed polyMesh could not be read.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A file or directory of the case could not be read, written or removed.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Inconsistent case parameters, naming the spec field.
    #[error("{field}: {message}")]
    Invalid {
        field: &'static str,
        message: String,
    },
    /// checkMesh reported failed checks, or its log is incomplete.
    #[error("{message}")]
    MeshCheck { failed: u64, message: String },
    /// No time directory holds every field completely written.
    #[error("{dir}: no complete time directory with fields {fields}")]
    NoCompleteTime { dir: PathBuf, fields: String },
}

/// Wrap an I/O error with the path it is about.
pub(super) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CaseError + '_ {
    move |source| CaseError::Io {
        path: path.into(),
        source,
    }
}
