//! Building a chart on an area and the drawing primitives the figures share.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::series::DashedLineSeries;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::Series;
use super::palette::MARK;
use super::series::finite_runs;
use super::text::font;

/// The coordinates of every chart: linear x and y.
pub(super) type Xy = Cartesian2d<RangedCoordf64, RangedCoordf64>;

/// A chart on `area` with an optional caption, margins and room for the tick labels.
pub(super) fn build<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    xr: Range<f64>,
    yr: Range<f64>,
) -> Result<ChartContext<'a, DB, Xy>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut builder = ChartBuilder::on(area);
    if !caption.is_empty() {
        builder.caption(caption, font(18));
    }
    builder
        .margin(12)
        .margin_right(28)
        .x_label_area_size(50)
        .y_label_area_size(72)
        .build_cartesian_2d(xr, yr)
}

/// Draw every finite run of `s` as a line (isolated points as dots) in colour `c`.
pub(super) fn draw_series_lines<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Xy>,
    s: &Series,
    c: RGBColor,
    dots: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for run in finite_runs(&s.points) {
        if run.len() > 1 {
            chart.draw_series(LineSeries::new(run.iter().copied(), c.stroke_width(2)))?;
        }
        if dots || run.len() == 1 {
            chart.draw_series(run.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        }
    }
    Ok(())
}

/// A vertical dashed marker line at x over the chart's y range.
pub(super) fn draw_vline<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Xy>,
    x: f64,
    yr: &Range<f64>,
    c: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart.draw_series(DashedLineSeries::new(
        [(x, yr.start), (x, yr.end)],
        7,
        5,
        c.stroke_width(2),
    ))?;
    Ok(())
}

/// A panel without data: its caption and a centred "no data" note instead of empty axes.
pub(super) fn draw_no_data<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        caption.to_string(),
        ((w / 2) as i32, 22),
        font(18).pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    area.draw(&Text::new(
        "no data",
        ((w / 2) as i32, (h / 2) as i32),
        font(18)
            .color(&MARK)
            .pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    Ok(())
}
