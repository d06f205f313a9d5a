//! The annotations of a V-g plot: a ring at every flutter onset, a square at every
//! re-stabilisation, a dashed line at the flutter and the divergence speeds, each with its value
//! (in the legend and next to the mark, labels stacked so that neighbours do not overlap).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{Crossing, CrossingKind, VgPlot};
use crate::report::figures::chart::{Xy, draw_vline, ranges};
use crate::report::figures::legend::{Key, ring_radius};
use crate::report::figures::palette::{DIVERGENCE, MARK};
use crate::report::figures::print::{line, pt, pt_i, size};
use crate::report::figures::text::font;

/// The crossings in increasing speed, each with whether it is the flutter point (the first
/// onset).
fn crossings(plot: &VgPlot) -> Vec<(Crossing, bool)> {
    let sorted = plot.sorted_crossings();
    let first = sorted.iter().position(|c| c.kind == CrossingKind::Onset);
    sorted
        .into_iter()
        .enumerate()
        .map(|(i, c)| (c, Some(i) == first))
        .collect()
}

/// Legend entries: each crossing with its speed and frequency, then the divergence speed.
pub(super) fn keys(plot: &VgPlot) -> Vec<(String, Key)> {
    let s = plot.style;
    let mut keys = Vec::new();
    for (c, flutter) in crossings(plot) {
        let speed = s.units.speed_phrase(c.speed);
        let freq = s.units.frequency_phrase(s.frequency, c.freq_hz);
        keys.push(match (c.kind, flutter) {
            (CrossingKind::Onset, true) => (format!("flutter {speed}, {freq}"), Key::Ring(BLACK)),
            (CrossingKind::Onset, false) => (format!("onset {speed}, {freq}"), Key::Ring(BLACK)),
            (CrossingKind::Restabilisation, _) => {
                (format!("stable again {speed}"), Key::SquareRing(BLACK))
            }
        });
    }
    if let Some(v) = plot.divergence_speed {
        let text = format!("divergence {}", s.units.speed_phrase(v));
        keys.push((text, Key::Dashed(DIVERGENCE)));
    }
    keys
}

/// A ring (onset) or a square (re-stabilisation) around `at`.
fn draw_mark<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Xy>,
    kind: CrossingKind,
    at: (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (r, style) = (ring_radius(), BLACK.stroke_width(pt(line::MARK) + 1));
    match kind {
        CrossingKind::Onset => chart.draw_series(std::iter::once(Circle::new(at, r, style)))?,
        CrossingKind::Restabilisation => chart.draw_series(std::iter::once(
            EmptyElement::at(at) + Rectangle::new([(-r, -r), (r, r)], style),
        ))?,
    };
    Ok(())
}

/// Draw `labels` (anchor in chart coordinates, text) next to their anchors, each in the
/// lowest row above it where it overlaps no label already placed; flipped to the left of the
/// anchor at the right edge. A white box keeps each legible over the curves.
fn place_labels<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Xy>,
    labels: &[((f64, f64), String)],
    colour: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let area = chart.plotting_area().strip_coord_spec();
    let (px, py) = chart.plotting_area().get_pixel_range();
    let base = area.get_base_pixel();
    let style = font(size::NOTE);
    let (gap, row_h) = (ring_radius() + pt_i(1.0), pt_i(11.0));
    let mut placed: Vec<(i32, i32, i32)> = Vec::new();
    for (at, text) in labels {
        let (ax, ay) = chart.backend_coord(at);
        let (w, h) = area.estimate_text_size(text, &style)?;
        let (w, h) = (w as i32, h as i32);
        let x0 = if ax + gap + w <= px.end {
            ax + gap
        } else {
            ax - gap - w
        };
        let free = |row: i32| {
            !placed
                .iter()
                .any(|&(r, a, b)| r == row && x0 < b + gap && a < x0 + w + gap)
        };
        let row = (0..).find(|&r| free(r)).unwrap_or(0);
        placed.push((row, x0, x0 + w));
        let mut bottom = ay - gap - row * row_h;
        if bottom - h < py.start {
            bottom = ay + gap + h + row * row_h;
        }
        let (x, y) = (x0 - base.0, bottom - base.1);
        let pad = pt_i(0.8);
        area.draw(&Rectangle::new(
            [(x - pad, y - h - pad), (x + w + pad, y + pad)],
            WHITE.mix(0.85).filled(),
        ))?;
        area.draw(&Text::new(
            text.clone(),
            (x, y),
            style.color(&colour).pos(Pos::new(HPos::Left, VPos::Bottom)),
        ))?;
    }
    Ok(())
}

/// The dashed lines of the flutter and the divergence speeds over the chart.
fn speed_lines<DB: DrawingBackend>(
    plot: &VgPlot,
    chart: &mut ChartContext<'_, DB, Xy>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let u = plot.style.units;
    let (_, yr) = ranges(chart);
    if let Some((c, _)) = crossings(plot).into_iter().find(|(_, f)| *f) {
        draw_vline(chart, u.speed(c.speed), &yr, MARK)?;
    }
    if let Some(v) = plot.divergence_speed {
        draw_vline(chart, u.speed(v), &yr, DIVERGENCE)?;
    }
    Ok(())
}

/// Panel (a): each crossing's mark on the zero line with its speed; the divergence speed's
/// value at the top of its line.
pub(super) fn damping<DB: DrawingBackend>(
    plot: &VgPlot,
    chart: &mut ChartContext<'_, DB, Xy>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let u = plot.style.units;
    speed_lines(plot, chart)?;
    let mut labels = Vec::new();
    for (c, flutter) in crossings(plot) {
        let at = (u.speed(c.speed), 0.0);
        draw_mark(chart, c.kind, at)?;
        let text = match (c.kind, flutter) {
            (_, true) => u.named_speed("F", c.speed),
            (CrossingKind::Onset, false) => format!("onset {}", u.speed_value(c.speed)),
            (CrossingKind::Restabilisation, _) => format!("stable {}", u.speed_value(c.speed)),
        };
        labels.push((at, text));
    }
    place_labels(chart, &labels, BLACK)?;
    if let Some(v) = plot.divergence_speed {
        let (_, yr) = ranges(chart);
        let top = yr.end - 0.04 * (yr.end - yr.start);
        place_labels(
            chart,
            &[((u.speed(v), top), u.named_speed("div", v))],
            DIVERGENCE,
        )?;
    }
    Ok(())
}

/// Panel (b): each crossing's mark at its frequency with the frequency's value.
pub(super) fn frequency<DB: DrawingBackend>(
    plot: &VgPlot,
    chart: &mut ChartContext<'_, DB, Xy>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let s = plot.style;
    speed_lines(plot, chart)?;
    let mut labels = Vec::new();
    for (c, flutter) in crossings(plot) {
        let at = (
            s.units.speed(c.speed),
            s.units.frequency(s.frequency, c.freq_hz),
        );
        draw_mark(chart, c.kind, at)?;
        let text = if flutter {
            s.units.named_frequency(s.frequency, "F", c.freq_hz)
        } else {
            s.units.frequency_value(s.frequency, c.freq_hz)
        };
        labels.push((at, text));
    }
    place_labels(chart, &labels, BLACK)
}
