//! Plots of the flutter results, rendered to SVG text and PNG bytes without system fonts.
//!
//! The figures follow the seed paper (Murugan et al. 2014), one file each:
//! - [`VgPlot`] (`vg.rs`): damping ζ and frequency against airspeed for one morph state
//!   (Fig 4a);
//! - [`SpanSweepPlot`] (`span_sweep.rs`): flutter-speed change and flutter speed against span
//!   extension (Fig 4b);
//! - [`LiftPlot`] (`lift.rs`): lift against span during the morph and against time after it
//!   (Fig 6);
//! - [`FlutterTimePlot`] (`flutter_time.rs`): flutter speed against time, CFD and thin-airfoil
//!   slopes (Fig 7).
//!
//! The shared machinery: the [`Figure`] trait and rendering to SVG and PNG (`render.rs`), the
//! embedded font and its text layout (`text.rs`), series with gaps (`series.rs`), axis ranges
//! and ticks (`axes.rs`), the title and legend strips (`legend.rs`), chart building and the
//! drawing primitives (`chart.rs`) and the colours (`palette.rs`).
//!
//! Each input is a plain serialisable struct; [`render`] turns any of them into a [`Rendered`]
//! figure (SVG string + PNG bytes), and [`Rendered::write`] saves both through
//! [`crate::atomic::write`]. PNG text is drawn with a DejaVu Sans subset embedded in the binary
//! (`assets/fonts/`, licence alongside), registered with plotters' `ab_glyph` font table under
//! the generic name `sans-serif`; SVG text references that same generic family. Points whose
//! value is `None` or not finite are gaps: lines break there and nothing is drawn.
//!
//! ```no_run
//! use pipeline::report::figures::{FlutterTimePlot, Series, render_to};
//! let fig = FlutterTimePlot {
//!     title: "Flutter speed during and after the morph".into(),
//!     series: vec![Series::from_xy("CFD slope", [(0.0, 36.0), (0.8, 25.0), (3.8, 22.0)])],
//!     morph_end_s: 0.8,
//! };
//! render_to(&fig, std::path::Path::new("out"), "flutter_vs_time")?; // out/flutter_vs_time.{svg,png}
//! # Ok::<(), pipeline::report::figures::PlotError>(())
//! ```

mod axes;
mod chart;
mod error;
mod flutter_time;
mod legend;
mod lift;
mod palette;
mod render;
mod series;
mod span_sweep;
mod text;
mod vg;

pub use axes::{padded_range, tick_label};
pub use error::PlotError;
pub use flutter_time::FlutterTimePlot;
pub use lift::LiftPlot;
pub use render::{Figure, Rendered, render, render_to};
pub use series::{Series, finite_runs, percent_change};
pub use span_sweep::SpanSweepPlot;
pub use vg::{FlutterPoint, FrequencyUnit, ModeCurve, VgPlot, VgPoint};
