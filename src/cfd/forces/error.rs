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
    /// A symbolic link where force output is read. Links are refused, not followed: OpenFOAM
    /// writes none, and a link would let a recording reach files outside its directory.
    #[error(
        "{link}: is a symbolic link (to `{target}`); refused: force output is read only from the regular files and directories inside {root}, never through a link (replace the link by a copy of what it points to)"
    )]
    Symlink {
        link: PathBuf,
        target: PathBuf,
        root: PathBuf,
    },
    /// A path that is not inside the directory being read (a `..` or an absolute name).
    #[error("{path}: not inside {root}; refused: force output is read only from inside it")]
    OutsideRoot { path: PathBuf, root: PathBuf },
    /// A force file that is not a regular file (a FIFO, socket or device).
    #[error("{path}: not a regular file; refused: a force file must be a regular file")]
    NotRegular { path: PathBuf },
    /// A line longer than any force file holds (the file is not read further).
    #[error(
        "{path}:{line}: line longer than {limit} bytes; refused (the longest row of any force file is under 1 KiB): not a force file, or a corrupted one"
    )]
    LineTooLong {
        path: PathBuf,
        line: usize,
        limit: usize,
    },
    /// More rows in one file than the run has time steps (twice over).
    #[error(
        "{path}:{line}: more than {limit} rows{}; refused: a run writes one row a time step, so this file is not a force history of this run (or is corrupted)",
        until.map_or(String::new(), |u| format!(" up to the run's end time {} s", secs(u)))
    )]
    TooManyRows {
        path: PathBuf,
        line: usize,
        limit: usize,
        until: Option<f64>,
    },
    /// A simulated phase without any row of force history.
    #[error(
        "force history has no row in the {phase} phase ({} to {} s); it holds {held}",
        secs(*.start),
        secs(*.end)
    )]
    PhaseNotCovered {
        phase: &'static str,
        start: f64,
        end: f64,
        /// What the history holds: its time range and its segments.
        held: String,
    },
    /// A gap in the force history longer than the tolerance.
    #[error(
        "force history has a gap in the {phase} phase ({} to {} s): no row from t = {} s ({}) to t = {} s ({}), {} s apart, more than the {} s allowed",
        secs(*.phase_start),
        secs(*.phase_end),
        secs(*.from),
        side(.before, "the phase start"),
        secs(*.to),
        side(.after, "the phase end; the history stops before it"),
        secs(.to - .from),
        secs(*.max_gap)
    )]
    Gap {
        phase: &'static str,
        phase_start: f64,
        phase_end: f64,
        from: f64,
        to: f64,
        max_gap: f64,
        /// The file of the row before the gap (`None`: the gap starts at the phase start).
        before: Option<PathBuf>,
        /// The file of the row after the gap (`None`: the gap runs to the phase end).
        after: Option<PathBuf>,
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

/// The file of a row, for messages, or what stands in place of a missing row.
fn side(file: &Option<PathBuf>, none: &str) -> String {
    match file {
        Some(p) => format!("in {}", p.display()),
        None => none.to_string(),
    }
}

/// A time in seconds for messages: at most 9 decimals, trailing zeros dropped (a difference
/// of two printed times is shown as `0.012`, not `0.011999999999999999`).
pub(crate) fn secs(x: f64) -> String {
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}
