//! The one error type of force reading and of the force sources.

use std::path::{Path, PathBuf};

/// Everything that can go wrong reading force output. Every variant names the file; those
/// about file content name the line (1-based) and, where there is one, the column (1-based
/// byte position) and field (0 = time).
#[derive(Debug, thiserror::Error)]
pub enum ForceError {
    /// The file or directory could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A data row came before any `# Time ...` column header.
    #[error(
        "{path}:{line}: data row before the `# Time ...` column header; expected a header line first"
    )]
    MissingHeader { path: PathBuf, line: usize },
    /// The column header could not be understood.
    #[error("{path}:{line}:{column}: malformed column header: {reason}")]
    BadHeader {
        path: PathBuf,
        line: usize,
        column: usize,
        reason: String,
    },
    /// A second column header in the same file that differs from the first.
    #[error(
        "{path}:{line}: column header changed inside the file (first header on line {first_line})"
    )]
    HeaderChanged {
        path: PathBuf,
        line: usize,
        first_line: usize,
    },
    /// A field that is not a number.
    #[error("{path}:{line}:{column}: field {field} ({name}): expected a number, found `{found}`")]
    BadNumber {
        path: PathBuf,
        line: usize,
        column: usize,
        field: usize,
        name: String,
        found: String,
    },
    /// A NaN or infinite value (a diverged run).
    #[error(
        "{path}:{line}:{column}: field {field} ({name}) is `{found}`: expected a finite number (NaN/inf rows mean the run diverged)"
    )]
    NonFinite {
        path: PathBuf,
        line: usize,
        column: usize,
        field: usize,
        name: String,
        found: String,
    },
    /// A row with the wrong number of numbers for its header.
    #[error(
        "{path}:{line}: expected {expected} numbers (time + the {columns} columns of the header on line {header_line}), found {found}"
    )]
    FieldCount {
        path: PathBuf,
        line: usize,
        header_line: usize,
        columns: usize,
        expected: usize,
        found: usize,
    },
    /// Time decreased inside one file.
    #[error(
        "{path}:{line}: time {time} is before the previous row's time {previous}; expected increasing times within a file"
    )]
    TimeBackwards {
        path: PathBuf,
        line: usize,
        time: f64,
        previous: f64,
    },
    /// The header has no column for what the caller asked for.
    #[error("{path}:{line}: the header has no column for {wanted}; it has: {available}")]
    MissingColumn {
        path: PathBuf,
        line: usize,
        wanted: String,
        available: String,
    },
    /// No force output where it was expected.
    #[error("{path}: {what}")]
    NotFound { path: PathBuf, what: String },
    /// Force and moment histories (ESI writes them to two files) do not share their times.
    #[error(
        "{force} and {moment}: times differ at row {row} ({t_force} vs {t_moment}); expected the same time rows"
    )]
    Misaligned {
        force: PathBuf,
        moment: PathBuf,
        row: usize,
        t_force: f64,
        t_moment: f64,
    },
    /// A backend could not write its output.
    #[error("{path}: cannot write: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Invalid input to a backend (flow conditions, schedule, provenance file).
    #[error("{0}")]
    Input(String),
}

impl ForceError {
    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        ForceError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
