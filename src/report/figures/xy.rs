//! A plain chart of named curves against one axis, with its axis descriptions given: the
//! studies' figures (flutter speed and lift against time, a curve per case; key numbers
//! against a varied parameter).

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use super::axes::{mesh, padded_range};
use super::chart::{Marks, build, draw_series_lines};
use super::error::draw_error;
use super::legend::{frame, series_keys};
use super::print::inches;
use super::series::{finite_xs, finite_ys, has_finite};
use super::{Figure, PlotError, Series};

/// Curves against a common x axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct XyPlot {
    /// Figure title.
    pub title: String,
    /// x-axis description with its unit, e.g. `time (s)`.
    pub x_label: String,
    /// y-axis description with its unit.
    pub y_label: String,
    /// The curves (the legend names them).
    pub series: Vec<Series>,
}

impl Figure for XyPlot {
    const NAME: &'static str = "study plot";

    fn size(&self) -> (u32, u32) {
        inches(6.0, 3.75)
    }

    fn validate(&self) -> Result<(), PlotError> {
        if !has_finite(&self.series) {
            return Err(PlotError::NoData {
                figure: Self::NAME,
                what: format!("the {} series", self.series.len()),
            });
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let e = |e| draw_error(Self::NAME, e);
        let keys = series_keys(&self.series);
        let body = frame(root, &self.title, &keys).map_err(e)?;
        let xr = padded_range(finite_xs(&self.series), 0.02, None).unwrap_or(0.0..1.0);
        let yr = padded_range(finite_ys(&self.series), 0.12, None).unwrap_or(0.0..1.0);
        let mut chart = build(&body, "", xr, yr).map_err(e)?;
        mesh(&mut chart, &self.x_label, &self.y_label).map_err(e)?;
        let marks = if self.series.iter().all(|s| s.points.len() <= 60) {
            Marks::Every
        } else {
            Marks::Few
        };
        for (i, s) in self.series.iter().enumerate() {
            draw_series_lines(&mut chart, s, i, marks).map_err(e)?;
        }
        Ok(())
    }
}
