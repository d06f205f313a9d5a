//! The strips above a figure's plots: the title and the legend (kept outside the plots so it
//! never hides data), wrapped into centred rows.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::Series;
use super::marker::{Marker, draw_marker, look, marker_radius};
use super::print::{line, pt, pt_i, size};
use super::text::font;

/// What a legend entry shows.
#[derive(Clone, Copy)]
pub(super) enum Key {
    /// A solid line (a series).
    Line(RGBColor),
    /// A solid line with a marker on it (a curve with markers).
    LineMarker(RGBColor, Marker),
    /// A marker alone.
    Marker(RGBColor, Marker),
    /// A dashed line (a marker line).
    Dashed(RGBColor),
    /// A cross (unconverged points).
    Cross(RGBColor),
    /// A ring (a flutter onset).
    Ring(RGBColor),
    /// A square ring (a re-stabilisation).
    SquareRing(RGBColor),
    /// No sample: the label alone (a heading).
    Text,
}

/// Width of an entry's sample, px.
fn sample() -> i32 {
    pt_i(12.0)
}
/// Gap between a sample and its label, px.
fn sample_gap() -> i32 {
    pt_i(2.5)
}
/// Gap between entries of a row, px.
fn entry_gap() -> i32 {
    pt_i(9.0)
}
/// Height of a legend row, px.
fn row_height() -> u32 {
    pt(12.5)
}
/// Height of the title strip, px.
fn title_strip() -> u32 {
    pt(19.0)
}

/// Title strip + legend strip at the top; returns the remaining area.
pub(super) fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[(String, Key)],
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (top, rest) = root.split_vertically(title_strip());
    top.draw(&Text::new(
        title.to_string(),
        (
            (top.dim_in_pixel().0 / 2) as i32,
            (title_strip() / 2) as i32,
        ),
        font(size::TITLE).pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    if legend.is_empty() {
        return Ok(rest);
    }
    let (leg, body) = rest.split_vertically(legend_height(&rest, legend));
    draw_legend(&leg, legend)?;
    Ok(body)
}

/// Height of the legend rows `entries` wrap into on `area`, px.
pub(super) fn legend_height<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Key)],
) -> u32 {
    let width = area.dim_in_pixel().0 as i32 - 2 * pt_i(3.0);
    let rows = legend_rows(&legend_widths(area, entries), width).len() as u32;
    row_height() * rows + pt(2.0)
}

/// One line-and-marker entry per series, in the palette's order.
pub(super) fn series_keys(series: &[Series]) -> Vec<(String, Key)> {
    series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let (c, m) = look(i);
            (s.label.clone(), Key::LineMarker(c, m))
        })
        .collect()
}

/// Greedy line breaking of legend entries (label widths and whether each has a sample, px)
/// into rows of at most `max`.
fn legend_rows(widths: &[(i32, bool)], max: i32) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = 0;
    for (i, &w) in widths.iter().enumerate() {
        let need = entry_width(w);
        match rows.last_mut() {
            Some(row) if used + entry_gap() + need <= max => {
                row.push(i);
                used += entry_gap() + need;
            }
            _ => {
                rows.push(vec![i]);
                used = need;
            }
        }
    }
    rows
}

/// Width of an entry: its sample (if any) and its label, px.
fn entry_width((label, has_sample): (i32, bool)) -> i32 {
    if has_sample {
        sample() + sample_gap() + label
    } else {
        label
    }
}

/// Pixel width of each entry's label and whether it has a sample.
fn legend_widths<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Key)],
) -> Vec<(i32, bool)> {
    let style = font(size::LEGEND);
    entries
        .iter()
        .map(|(l, k)| {
            let w = area
                .estimate_text_size(l, &style)
                .map(|(w, _)| w as i32)
                .unwrap_or(pt_i(5.0) * l.chars().count() as i32);
            (w, !matches!(k, Key::Text))
        })
        .collect()
}

/// Draw legend entries in centred rows.
pub(super) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Key)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let style = font(size::LEGEND);
    let widths = legend_widths(area, entries);
    let (w, _) = area.dim_in_pixel();
    let rows = legend_rows(&widths, w as i32 - 2 * pt_i(3.0));
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|&i| entry_width(widths[i])).sum::<i32>()
            + entry_gap() * (row.len() as i32 - 1);
        let mut x = ((w as i32 - total) / 2).max(pt_i(1.0));
        let y = (row_height() * r as u32 + row_height() / 2) as i32;
        for &i in row {
            let (label, key) = &entries[i];
            let text_x = if widths[i].1 {
                draw_key(area, *key, x, y)?;
                x + sample() + sample_gap()
            } else {
                x
            };
            area.draw(&Text::new(
                label.clone(),
                (text_x, y),
                style.pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
            x += entry_width(widths[i]) + entry_gap();
        }
    }
    Ok(())
}

/// The sample of one entry, starting at x and centred on y.
fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    key: Key,
    x: i32,
    y: i32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (s, mid) = (sample(), x + sample() / 2);
    let series =
        |c: RGBColor| PathElement::new(vec![(x, y), (x + s, y)], c.stroke_width(pt(line::SERIES)));
    let mark = pt(line::MARK);
    match key {
        Key::Line(c) => area.draw(&series(c)),
        Key::LineMarker(c, m) => {
            area.draw(&series(c))?;
            draw_marker(area, m, (mid, y), c, marker_radius())
        }
        Key::Marker(c, m) => draw_marker(area, m, (mid, y), c, marker_radius()),
        Key::Dashed(c) => {
            let (dash, step) = (s / 5, s * 2 / 5);
            for k in 0..3 {
                let x0 = x + k * step;
                area.draw(&PathElement::new(
                    vec![(x0, y), (x0 + dash + 2, y)],
                    c.stroke_width(mark),
                ))?;
            }
            Ok(())
        }
        Key::Cross(c) => area.draw(&Cross::new((mid, y), pt_i(2.2), c.stroke_width(mark))),
        Key::Ring(c) => area.draw(&Circle::new((mid, y), ring_radius(), c.stroke_width(mark))),
        Key::SquareRing(c) => {
            let r = ring_radius();
            area.draw(&Rectangle::new(
                [(mid - r, y - r), (mid + r, y + r)],
                c.stroke_width(mark),
            ))
        }
        Key::Text => Ok(()),
    }
}

/// Radius of the rings that mark crossings, px.
pub(super) fn ring_radius() -> i32 {
    pt_i(4.2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legend_wraps_when_too_wide() {
        // Each entry needs sample + gap + 100 px; two fit side by side with a gap between them.
        let need = entry_width((100, true));
        assert_eq!(need, sample() + sample_gap() + 100);
        let max = 2 * need + entry_gap();
        let w = [(100, true); 3];
        assert_eq!(legend_rows(&w, max), vec![vec![0, 1], vec![2]]);
        assert_eq!(legend_rows(&w, max - 1), vec![vec![0], vec![1], vec![2]]);
        assert_eq!(legend_rows(&[(100, true)], 50), vec![vec![0]]);
        // A heading without a sample is only as wide as its text.
        assert_eq!(entry_width((100, false)), 100);
    }
}
