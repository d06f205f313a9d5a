//! Results for people: figures ([`figures`], a file per figure plus the shared drawing
//! machinery), the HTML writer ([`html`]) and the pages of a run ([`pages`]: which figures and
//! tables the report of an analytical and of a CFD run has).
//!
//! The report reads only the result rows of [`crate::results`]; every file is written
//! atomically.

pub mod figures;
pub mod html;
pub mod pages;

use std::path::PathBuf;

pub use figures::PlotError;

/// Errors while composing or writing a report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A figure could not be rendered or written.
    #[error(transparent)]
    Figure(#[from] PlotError),
    /// The HTML page could not be written.
    #[error("writing {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
}
