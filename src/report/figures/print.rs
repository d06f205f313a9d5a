//! Print size: every figure is laid out for a paper at [`DPI`] dots per inch, so lengths and
//! font sizes are given in typographic points (1 pt = 1/72 in) and converted to pixels here.
//! A 6 in wide figure is 1800 px wide; an 8 pt tick label stays 8 pt when printed at 6 in.

/// Resolution of the PNGs (written into their pHYs chunk) and of the layout, dots per inch.
pub const DPI: u32 = 300;

/// Pixels per metre at [`DPI`] (the unit of the PNG pHYs chunk): 300 / 0.0254 = 11 811.
pub const PIXELS_PER_METRE: u32 = 11_811;

/// Pixels of a length in points at [`DPI`] (px = pt · DPI / 72), rounded, at least 1.
pub(super) fn pt(points: f64) -> u32 {
    (points * f64::from(DPI) / 72.0).round().max(1.0) as u32
}

/// [`pt`] as a signed pixel offset.
pub(super) fn pt_i(points: f64) -> i32 {
    pt(points) as i32
}

/// Pixel size (width, height) of a figure of `w` × `h` inches at [`DPI`].
pub(super) fn inches(w: f64, h: f64) -> (u32, u32) {
    let px = |x: f64| (x * f64::from(DPI)).round() as u32;
    (px(w), px(h))
}

/// Font sizes (em, points) of the parts of a figure.
pub(super) mod size {
    /// Figure title.
    pub const TITLE: f64 = 11.0;
    /// Panel caption ("(a) damping").
    pub const CAPTION: f64 = 9.5;
    /// Axis description ("airspeed V (m/s)").
    pub const AXIS: f64 = 9.0;
    /// Tick labels.
    pub const TICK: f64 = 8.0;
    /// Legend entries.
    pub const LEGEND: f64 = 8.5;
    /// Annotations and notes inside the plots.
    pub const NOTE: f64 = 8.0;
}

/// Line widths (points).
pub(super) mod line {
    /// A data series.
    pub const SERIES: f64 = 1.0;
    /// Marker lines (flutter, divergence, end of morph) and marker outlines.
    pub const MARK: f64 = 0.8;
    /// Axes and major grid lines.
    pub const GRID: f64 = 0.35;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_and_inches_at_300_dpi() {
        assert_eq!(pt(72.0), 300);
        assert_eq!(pt(8.0), 33);
        assert_eq!(inches(6.0, 4.0), (1800, 1200));
        // 300 dpi in pixels per metre, as a PNG reader converts it back.
        assert!((f64::from(PIXELS_PER_METRE) * 0.0254 - 300.0).abs() < 0.01);
    }
}
