//! Errors from rendering or writing a figure.

use std::path::PathBuf;

/// Errors from rendering or writing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The embedded font could not be parsed (a corrupt build, never user input).
    #[error("the embedded font assets/fonts/DejaVuSans-subset.ttf could not be parsed")]
    Font,
    /// A figure had nothing finite to draw.
    #[error(
        "{figure}: no finite data to plot in {what}; expected at least one point with finite coordinates"
    )]
    NoData {
        /// Which figure.
        figure: &'static str,
        /// Which part of its input was empty.
        what: String,
    },
    /// An input value that must be finite was not.
    #[error("{figure}: {what} must be finite, got {value}")]
    NotFinite {
        /// Which figure.
        figure: &'static str,
        /// Which field.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// plotters failed while drawing.
    #[error("drawing {figure} failed: {message}")]
    Draw {
        /// Which figure.
        figure: &'static str,
        /// The backend's message.
        message: String,
    },
    /// PNG encoding failed.
    #[error("encoding the PNG of {figure} failed: {source}")]
    Png {
        /// Which figure.
        figure: &'static str,
        /// The encoder's error.
        #[source]
        source: png::EncodingError,
    },
    /// Writing a file failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
}

/// A plotters drawing error of `figure`, as a [`PlotError::Draw`].
pub(super) fn draw_error<E: std::error::Error + Send + Sync>(
    figure: &'static str,
    e: plotters::drawing::DrawingAreaErrorKind<E>,
) -> PlotError {
    PlotError::Draw {
        figure,
        message: e.to_string(),
    }
}
