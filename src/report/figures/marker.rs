//! Marker shapes: six outlines, each filled or open, so that twelve curves stay apart in
//! grey-scale print where their colours do not.

use plotters::coord::CoordTranslate;
use plotters::prelude::*;

use super::palette::colour;
use super::print::{line, pt};

/// A marker shape; `Open*` shapes are white inside with a coloured outline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Marker {
    /// ●
    Circle,
    /// ■
    Square,
    /// ▲
    TriangleUp,
    /// ◆
    Diamond,
    /// ▼
    TriangleDown,
    /// ★
    Star,
    /// ○
    OpenCircle,
    /// □
    OpenSquare,
    /// △
    OpenTriangleUp,
    /// ◇
    OpenDiamond,
    /// ▽
    OpenTriangleDown,
    /// ☆
    OpenStar,
}

/// Every marker, in the order curves take them.
pub const MARKERS: [Marker; 12] = [
    Marker::Circle,
    Marker::Square,
    Marker::TriangleUp,
    Marker::Diamond,
    Marker::TriangleDown,
    Marker::Star,
    Marker::OpenCircle,
    Marker::OpenSquare,
    Marker::OpenTriangleUp,
    Marker::OpenDiamond,
    Marker::OpenTriangleDown,
    Marker::OpenStar,
];

/// Marker of the `i`-th curve (repeats after 12; with the 8 colours the (colour, marker) pair
/// repeats only after 24 curves).
pub fn marker(i: usize) -> Marker {
    MARKERS[i % MARKERS.len()]
}

/// The colour and marker of the `i`-th curve: distinct pairs for the first 24 curves.
pub fn look(i: usize) -> (RGBColor, Marker) {
    (colour(i), marker(i))
}

/// Markers per curve across its points.
const MARKERS_PER_CURVE: usize = 10;

/// The points of curve `i` (of `n_points`) that carry a marker: every `stride`-th, shifted by
/// a golden-ratio fraction of the stride per curve so that overlapping curves' markers do not
/// sit on each other.
pub(super) fn marker_indices(n_points: usize, i: usize) -> impl Iterator<Item = usize> {
    let stride = (n_points / MARKERS_PER_CURVE).max(1);
    let offset = ((i as f64 * 0.618_034).fract() * stride as f64) as usize;
    (offset.min(n_points.saturating_sub(1))..n_points).step_by(stride)
}

/// Radius of a curve's markers, px.
pub(super) fn marker_radius() -> i32 {
    pt(2.1) as i32
}

impl Marker {
    /// Whether the shape is drawn open (white inside).
    fn open(self) -> bool {
        matches!(
            self,
            Marker::OpenCircle
                | Marker::OpenSquare
                | Marker::OpenTriangleUp
                | Marker::OpenDiamond
                | Marker::OpenTriangleDown
                | Marker::OpenStar
        )
    }

    /// The outline's vertices around (0, 0) at radius `r` (px, y down); `None` for circles.
    fn outline(self, r: i32) -> Option<Vec<(i32, i32)>> {
        let r = f64::from(r);
        let polar = |n: usize, radius: &dyn Fn(usize) -> f64, phase: f64| -> Vec<(i32, i32)> {
            (0..n)
                .map(|k| {
                    let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
                    let q = radius(k);
                    ((q * a.sin()).round() as i32, (-q * a.cos()).round() as i32)
                })
                .collect()
        };
        let shape = match self {
            Marker::Circle | Marker::OpenCircle => return None,
            Marker::Square | Marker::OpenSquare => {
                let s = (0.85 * r).round() as i32;
                vec![(-s, -s), (s, -s), (s, s), (-s, s)]
            }
            Marker::TriangleUp | Marker::OpenTriangleUp => polar(3, &|_| 1.25 * r, 0.0),
            Marker::TriangleDown | Marker::OpenTriangleDown => {
                polar(3, &|_| 1.25 * r, std::f64::consts::PI)
            }
            Marker::Diamond | Marker::OpenDiamond => polar(4, &|_| 1.2 * r, 0.0),
            Marker::Star | Marker::OpenStar => {
                polar(10, &|k| if k % 2 == 0 { 1.4 * r } else { 0.6 * r }, 0.0)
            }
        };
        Some(shape)
    }
}

/// Draw marker `m` of colour `c` and radius `r` px centred on `at` (a coordinate of `area`).
pub(super) fn draw_marker<DB, CT>(
    area: &DrawingArea<DB, CT>,
    m: Marker,
    at: CT::From,
    c: RGBColor,
    r: i32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend,
    CT: CoordTranslate,
    CT::From: Clone + 'static,
{
    let stroke = c.stroke_width(pt(line::MARK));
    let fill = if m.open() { WHITE.filled() } else { c.filled() };
    match m.outline(r) {
        None => {
            area.draw(&(EmptyElement::at(at.clone()) + Circle::new((0, 0), r, fill)))?;
            area.draw(&(EmptyElement::at(at) + Circle::new((0, 0), r, stroke)))
        }
        Some(v) => {
            area.draw(&(EmptyElement::at(at.clone()) + Polygon::new(v.clone(), fill)))?;
            let mut closed = v.clone();
            closed.push(v[0]);
            area.draw(&(EmptyElement::at(at) + PathElement::new(closed, stroke)))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twelve_distinct_markers_and_closed_outlines() {
        let set: std::collections::HashSet<Marker> = (0..12).map(marker).collect();
        assert_eq!(set.len(), 12);
        assert_eq!(marker(12), Marker::Circle);
        let star = Marker::Star.outline(10).unwrap();
        assert_eq!(star.len(), 10);
        // The star's first point is straight up (y grows downwards).
        assert_eq!(star[0], (0, -14));
        assert!(Marker::OpenCircle.outline(10).is_none());
    }

    #[test]
    fn twelve_curves_have_distinct_looks() {
        let looks: std::collections::HashSet<(u8, u8, u8, Marker)> = (0..24)
            .map(|i| {
                let (c, m) = look(i);
                (c.0, c.1, c.2, m)
            })
            .collect();
        assert_eq!(looks.len(), 24);
    }

    #[test]
    fn markers_are_spread_and_shifted_per_curve() {
        let a: Vec<usize> = marker_indices(100, 0).collect();
        let b: Vec<usize> = marker_indices(100, 1).collect();
        assert_eq!(a.len(), 10);
        assert_eq!(&a[..3], &[0, 10, 20]);
        assert_eq!(&b[..3], &[6, 16, 26]);
        assert_eq!(marker_indices(1, 3).collect::<Vec<_>>(), vec![0]);
        assert_eq!(marker_indices(0, 0).count(), 0);
    }
}
