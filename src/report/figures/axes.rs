//! Axis ranges, tick labels and the grid of a chart.

use std::ops::Range;

use plotters::prelude::*;

use super::chart::Xy;
use super::palette::{GRID_BOLD, GRID_LIGHT};
use super::print::{line, pt, size};
use super::text::font;

/// Axis range covering `values` with `pad` (fraction of the span) on each side; optionally
/// forced to include `anchor` (e.g. ζ = 0). A single value gets ±10 % of itself (or ±1).
pub fn padded_range(
    values: impl IntoIterator<Item = f64>,
    pad: f64,
    anchor: Option<f64>,
) -> Option<Range<f64>> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.into_iter().chain(anchor).filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(1.0) {
        let d = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        return Some(lo - d..hi + d);
    }
    Some(lo - pad * span..hi + pad * span)
}

/// Tick label: up to 4 decimals, trailing zeros dropped ("15", "0.25", never "-0").
pub fn tick_label(v: &f64) -> String {
    let s = format!("{v:.4}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

/// Horizontal pixels per x tick label: room for a label such as `0.035` at the tick font
/// size with a gap, so the labels of a half-width panel do not run into each other.
const PX_PER_X_LABEL: u32 = 170;

/// At most this many x tick labels on a chart of `width_px` (3 to 10).
fn x_label_count(width_px: u32) -> usize {
    (width_px / PX_PER_X_LABEL).clamp(3, 10) as usize
}

/// Draw the grid, the tick labels and the axis descriptions of a chart.
pub(super) fn mesh<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Xy>,
    x_desc: &str,
    y_desc: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (width_px, _) = chart.plotting_area().dim_in_pixel();
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(font(size::TICK))
        .axis_desc_style(font(size::AXIS))
        .axis_style(BLACK.stroke_width(pt(line::GRID)))
        .set_all_tick_mark_size(pt(2.5))
        .bold_line_style(GRID_BOLD.stroke_width(pt(line::GRID)))
        .light_line_style(GRID_LIGHT.stroke_width(pt(line::GRID)))
        .max_light_lines(4)
        .x_labels(x_label_count(width_px))
        .y_labels(8)
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .draw()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_range_pads_and_anchors() {
        let r = padded_range([10.0, 20.0], 0.1, None).unwrap();
        assert!((r.start - 9.0).abs() < 1e-12 && (r.end - 21.0).abs() < 1e-12);
        let r = padded_range([10.0, 20.0], 0.0, Some(0.0)).unwrap();
        assert_eq!(r, 0.0..20.0);
        let r = padded_range([5.0], 0.1, None).unwrap();
        assert!((r.start - 4.5).abs() < 1e-12 && (r.end - 5.5).abs() < 1e-12);
        assert!(padded_range([f64::NAN], 0.1, None).is_none());
    }

    #[test]
    fn narrow_panels_get_fewer_x_labels() {
        assert_eq!(x_label_count(1600), 9);
        assert_eq!(x_label_count(700), 4);
        assert_eq!(x_label_count(200), 3);
        assert_eq!(x_label_count(5000), 10);
    }

    #[test]
    fn tick_labels_drop_trailing_zeros() {
        assert_eq!(tick_label(&15.0), "15");
        assert_eq!(tick_label(&0.30000000000000004), "0.3");
        assert_eq!(tick_label(&-0.00001), "0");
        assert_eq!(tick_label(&-2.5), "-2.5");
    }
}
