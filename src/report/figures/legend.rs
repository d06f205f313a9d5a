//! The strips above a figure's plots: the title and the legend (kept outside the plots so it
//! never hides data), wrapped into centred rows.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::Series;
use super::palette::colour;
use super::text::font;

/// What a legend entry shows.
#[derive(Clone, Copy)]
pub(super) enum Key {
    /// A solid line (a series).
    Line(RGBColor),
    /// A dashed line (a marker line).
    Dashed(RGBColor),
    /// A cross (unconverged points).
    Cross(RGBColor),
    /// A ring (the flutter crossing).
    Ring(RGBColor),
}

/// Width of an entry's sample, px.
const LEGEND_SAMPLE: i32 = 28;
/// Gap between entries of a row, px.
const LEGEND_GAP: i32 = 22;
/// Height of a legend row, px.
const LEGEND_ROW: u32 = 28;
/// Height of the title strip, px.
const TITLE_STRIP: u32 = 44;

/// Title strip + legend strip at the top; returns the remaining area.
pub(super) fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[(String, Key)],
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (top, rest) = root.split_vertically(TITLE_STRIP);
    top.draw(&Text::new(
        title.to_string(),
        ((top.dim_in_pixel().0 / 2) as i32, 24),
        font(24).pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    if legend.is_empty() {
        return Ok(rest);
    }
    let width = rest.dim_in_pixel().0 as i32 - 16;
    let rows = legend_rows(&legend_widths(&rest, legend), width).len() as u32;
    let (leg, body) = rest.split_vertically(LEGEND_ROW * rows + 6);
    draw_legend(&leg, legend)?;
    Ok(body)
}

/// One solid-line entry per series, in the palette's order.
pub(super) fn series_keys(series: &[Series]) -> Vec<(String, Key)> {
    series
        .iter()
        .enumerate()
        .map(|(i, s)| (s.label.clone(), Key::Line(colour(i))))
        .collect()
}

/// Greedy line breaking of legend entries of the given pixel widths into rows of at most `max`.
fn legend_rows(widths: &[i32], max: i32) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = 0;
    for (i, &w) in widths.iter().enumerate() {
        let need = LEGEND_SAMPLE + 6 + w;
        match rows.last_mut() {
            Some(row) if used + LEGEND_GAP + need <= max => {
                row.push(i);
                used += LEGEND_GAP + need;
            }
            _ => {
                rows.push(vec![i]);
                used = need;
            }
        }
    }
    rows
}

/// Pixel width of each entry's label.
fn legend_widths<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Key)],
) -> Vec<i32> {
    let style = font(16);
    entries
        .iter()
        .map(|(l, _)| {
            area.estimate_text_size(l, &style)
                .map(|(w, _)| w as i32)
                .unwrap_or(9 * l.chars().count() as i32)
        })
        .collect()
}

/// Draw legend entries in centred rows.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, Key)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let style = font(16);
    let widths = legend_widths(area, entries);
    let (w, _) = area.dim_in_pixel();
    let sample = LEGEND_SAMPLE;
    for (r, row) in legend_rows(&widths, w as i32 - 16).iter().enumerate() {
        let total: i32 = row.iter().map(|&i| sample + 6 + widths[i]).sum::<i32>()
            + LEGEND_GAP * (row.len() as i32 - 1);
        let mut x = ((w as i32 - total) / 2).max(4);
        let y = (LEGEND_ROW * r as u32 + LEGEND_ROW / 2) as i32;
        for &i in row {
            let (label, key) = &entries[i];
            draw_key(area, *key, x, y)?;
            area.draw(&Text::new(
                label.clone(),
                (x + sample + 6, y),
                style.pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
            x += sample + 6 + widths[i] + LEGEND_GAP;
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
    let sample = LEGEND_SAMPLE;
    match key {
        Key::Line(c) => area.draw(&PathElement::new(
            vec![(x, y), (x + sample, y)],
            c.stroke_width(3),
        )),
        Key::Dashed(c) => {
            for k in 0..3 {
                let x0 = x + k * 11;
                area.draw(&PathElement::new(
                    vec![(x0, y), (x0 + 6, y)],
                    c.stroke_width(2),
                ))?;
            }
            Ok(())
        }
        Key::Cross(c) => area.draw(&Cross::new((x + sample / 2, y), 5, c.stroke_width(2))),
        Key::Ring(c) => area.draw(&Circle::new((x + sample / 2, y), 7, c.stroke_width(2))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legend_wraps_when_too_wide() {
        // Each entry needs 28 + 6 + 100 = 134 px; two fit in 300 px (134 + 22 + 134 = 290).
        assert_eq!(
            legend_rows(&[100, 100, 100], 300),
            vec![vec![0, 1], vec![2]]
        );
        assert_eq!(legend_rows(&[100], 50), vec![vec![0]]);
    }
}
