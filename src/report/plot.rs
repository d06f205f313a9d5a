//! Plots of the flutter results, rendered to SVG text and PNG bytes without system fonts.
//!
//! The figures follow the seed paper (Murugan et al. 2014):
//! - [`VgPlot`]: damping ζ and frequency against airspeed for one morph state (Fig 4a);
//! - [`SpanSweepPlot`]: flutter-speed change and flutter speed against span extension (Fig 4b);
//! - [`LiftPlot`]: lift against span during the morph and against time after it (Fig 6);
//! - [`FlutterTimePlot`]: flutter speed against time, CFD and thin-airfoil slopes (Fig 7).
//!
//! Each input is a plain serialisable struct; [`render`] turns any of them into a [`Rendered`]
//! figure (SVG string + PNG bytes), and [`Rendered::write`] saves both through
//! [`crate::atomic::write`]. PNG text is drawn with a DejaVu Sans subset embedded in the binary
//! (`assets/fonts/`, licence alongside), registered with plotters' `ab_glyph` font table under
//! the generic name `sans-serif`; SVG text references that same generic family. Points whose
//! value is `None` or not finite are gaps: lines break there and nothing is drawn.
//!
//! ```no_run
//! use pipeline::report::plot::{FlutterTimePlot, Series, render_to};
//! let fig = FlutterTimePlot {
//!     title: "Flutter speed during and after the morph".into(),
//!     series: vec![Series::from_xy("CFD slope", [(0.0, 36.0), (0.8, 25.0), (3.8, 22.0)])],
//!     morph_end_s: 0.8,
//!     references: vec![],
//! };
//! render_to(&fig, std::path::Path::new("out"), "flutter_vs_time")?; // out/flutter_vs_time.{svg,png}
//! # Ok::<(), pipeline::report::plot::PlotError>(())
//! ```

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::series::DashedLineSeries;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingErrorKind};
use serde::Serialize;

type Xy = Cartesian2d<RangedCoordf64, RangedCoordf64>;

/// The embedded font (DejaVu Sans subset; licence in `assets/fonts/LICENSE-DejaVu.txt`).
const FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");
/// Family name every text style uses; registered with the embedded font.
const FAMILY: &str = "sans-serif";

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

// ---------------------------------------------------------------------------------------------
// Inputs
// ---------------------------------------------------------------------------------------------

/// One named curve; `y = None` (or a non-finite value) is a gap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points in drawing order.
    pub points: Vec<(f64, Option<f64>)>,
}

impl Series {
    /// A series from complete (x, y) pairs.
    pub fn from_xy(label: impl Into<String>, xy: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points: xy.into_iter().map(|(x, y)| (x, Some(y))).collect(),
        }
    }
}

/// One p-k solution point of a tracked mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VgPoint {
    /// Airspeed (m/s).
    pub speed: f64,
    /// Damping ζ = −Re(p)/|p|, in percent (positive = stable).
    pub damping_pct: f64,
    /// Frequency Im(p)/2π (Hz).
    pub freq_hz: f64,
    /// Whether the p-k iteration converged at this point.
    pub converged: bool,
}

/// One tracked mode's V-g / V-f curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeCurve {
    /// Legend label, e.g. "mode 1 (bending)".
    pub label: String,
    /// Points in increasing speed.
    pub points: Vec<VgPoint>,
}

/// A flutter crossing (damping zero of an oscillatory mode).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlutterPoint {
    /// Flutter speed (m/s).
    pub speed: f64,
    /// Flutter frequency (Hz).
    pub freq_hz: f64,
}

/// Unit of the frequency axis of a [`VgPlot`] (the data are always in Hz).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum FrequencyUnit {
    /// Hertz.
    #[default]
    Hz,
    /// Radians per second (ω = 2π f), as in the paper's V-ω plot.
    RadPerS,
}

impl FrequencyUnit {
    /// Convert a frequency in Hz to this unit (ω = 2π f for rad/s).
    pub fn from_hz(self, f_hz: f64) -> f64 {
        match self {
            FrequencyUnit::Hz => f_hz,
            FrequencyUnit::RadPerS => std::f64::consts::TAU * f_hz,
        }
    }
    fn symbol(self) -> &'static str {
        match self {
            FrequencyUnit::Hz => "Hz",
            FrequencyUnit::RadPerS => "rad/s",
        }
    }
}

/// Fig 4a: V-ζ and V-f (or V-ω) of one morph state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VgPlot {
    /// Figure title, e.g. "Baseline wing (p = 0 %)".
    pub title: String,
    /// Tracked modes.
    pub modes: Vec<ModeCurve>,
    /// The flutter crossing, if one was found in the speed range.
    pub flutter: Option<FlutterPoint>,
    /// The divergence speed (m/s), if one was found in the speed range.
    pub divergence_speed: Option<f64>,
    /// Unit of the frequency panel.
    pub frequency_unit: FrequencyUnit,
}

/// Fig 4b: flutter speed against span extension, one series per aerodynamic model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpanSweepPlot {
    /// Figure title.
    pub title: String,
    /// Each series: x = span extension p (%), y = flutter speed (m/s) or `None` where no flutter
    /// was found. The baseline of the % change is the series' point at the smallest p.
    pub series: Vec<Series>,
    /// Reference values drawn as markers (e.g. the paper's 27 m/s baseline and −30 % at 40 %),
    /// same axes as `series`; their % change uses their own smallest-p point.
    pub references: Vec<Series>,
}

/// Fig 6: lift during the morph (against span) and after it (against time).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LiftPlot {
    /// Figure title.
    pub title: String,
    /// x = semi-span (m), y = lift (N), during the morph.
    pub during_morph: Vec<Series>,
    /// x = time (s), y = lift (N), after the morph (span held).
    pub after_morph: Vec<Series>,
    /// Reference values for panel (a), drawn as markers (e.g. the paper's 69 N and 76 N).
    pub reference_during_morph: Vec<Series>,
    /// Reference values for panel (b), drawn as markers.
    pub reference_after_morph: Vec<Series>,
}

/// Fig 7: flutter speed against time with CFD and thin-airfoil lift-curve slopes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlutterTimePlot {
    /// Figure title.
    pub title: String,
    /// x = time (s), y = flutter speed (m/s); e.g. "CFD slope" and "thin-airfoil slope".
    pub series: Vec<Series>,
    /// Time (s) at which the morph ends and the settling starts.
    pub morph_end_s: f64,
    /// Reference values drawn as markers (e.g. the paper's 36 → 25 → 22 m/s), same axes.
    pub references: Vec<Series>,
}

// ---------------------------------------------------------------------------------------------
// Output
// ---------------------------------------------------------------------------------------------

/// A rendered figure.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// Standalone SVG document.
    pub svg: String,
    /// PNG file bytes.
    pub png: Vec<u8>,
    /// Pixel size (width, height) of both.
    pub size: (u32, u32),
}

impl Rendered {
    /// Write `<dir>/<stem>.svg` and `<dir>/<stem>.png` atomically; returns (svg path, png path).
    pub fn write(&self, dir: &Path, stem: &str) -> Result<(PathBuf, PathBuf), PlotError> {
        let svg = dir.join(format!("{stem}.svg"));
        let png = dir.join(format!("{stem}.png"));
        crate::atomic::write(&svg, self.svg.as_bytes()).map_err(|source| PlotError::Io {
            path: svg.clone(),
            source,
        })?;
        crate::atomic::write(&png, &self.png).map_err(|source| PlotError::Io {
            path: png.clone(),
            source,
        })?;
        Ok((svg, png))
    }
}

/// A figure that can be drawn on any plotters backend.
pub trait Figure {
    /// Short name used in error messages.
    const NAME: &'static str;
    /// Pixel size (width, height).
    fn size(&self) -> (u32, u32);
    /// Check the input before drawing (finite data present, etc.).
    fn validate(&self) -> Result<(), PlotError>;
    /// Draw on a white, already-filled root area.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// Render a figure to SVG and PNG.
pub fn render<F: Figure>(fig: &F) -> Result<Rendered, PlotError> {
    register_font()?;
    let font = embedded_font()?;
    fig.validate()?;
    let size = fig.size();
    let draw_err = |e: DrawingAreaErrorKind<_>| draw_error(F::NAME, e);

    let mut svg = String::new();
    {
        let backend = TextFix {
            inner: SVGBackend::with_string(&mut svg, size),
            raster: false,
            font,
        };
        let root = backend.into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        fig.draw(&root)?;
        root.present().map_err(|e| draw_error(F::NAME, e))?;
    }

    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let backend = TextFix {
            inner: BitMapBackend::with_buffer(&mut rgb, size),
            raster: true,
            font,
        };
        let root = backend.into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_error(F::NAME, e))?;
        fig.draw(&root)?;
        root.present().map_err(|e| draw_error(F::NAME, e))?;
    }
    let png = encode_png(&rgb, size).map_err(|source| PlotError::Png {
        figure: F::NAME,
        source,
    })?;
    Ok(Rendered { svg, png, size })
}

/// Render a figure and write `<dir>/<stem>.svg` and `.png` (atomically); returns the figure.
pub fn render_to(fig: &impl Figure, dir: &Path, stem: &str) -> Result<Rendered, PlotError> {
    let r = render(fig)?;
    r.write(dir, stem)?;
    Ok(r)
}

/// Encode an 8-bit RGB buffer as PNG.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Default);
        // A fixed "Up" filter: as small as adaptive filtering on these flat-colour plots
        // (36 kB for a 1000x620 figure) at half the encoding time.
        enc.set_filter(png::FilterType::Up);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// Register the embedded font once per process.
fn register_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

fn draw_error<E: std::error::Error + Send + Sync>(
    figure: &'static str,
    e: DrawingAreaErrorKind<E>,
) -> PlotError {
    PlotError::Draw {
        figure,
        message: e.to_string(),
    }
}

// ---------------------------------------------------------------------------------------------
// Pure helpers
// ---------------------------------------------------------------------------------------------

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

/// Split a series into runs of consecutive finite points (a gap ends a run).
pub fn finite_runs(points: &[(f64, Option<f64>)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for &(x, y) in points {
        match y {
            Some(y) if x.is_finite() && y.is_finite() => cur.push((x, y)),
            _ => {
                if !cur.is_empty() {
                    runs.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// ΔV_F/V_F0 = 100 (V_F − V_F0)/V_F0 %, with V_F0 the finite point at the smallest x.
pub fn percent_change(series: &Series) -> Series {
    let base = series
        .points
        .iter()
        .filter_map(|&(x, y)| y.filter(|y| y.is_finite() && x.is_finite()).map(|y| (x, y)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, y)| y);
    let points = series
        .points
        .iter()
        .map(|&(x, y)| {
            let change = match (y, base) {
                (Some(v), Some(b)) if b != 0.0 => Some(100.0 * (v - b) / b),
                _ => None,
            };
            (x, change.filter(|c| c.is_finite()))
        })
        .collect();
    Series {
        label: series.label.clone(),
        points,
    }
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

fn finite_xs(series: &[Series]) -> impl Iterator<Item = f64> + '_ {
    series
        .iter()
        .flat_map(|s| finite_runs(&s.points))
        .flatten()
        .map(|p| p.0)
}

fn finite_ys(series: &[Series]) -> impl Iterator<Item = f64> + '_ {
    series
        .iter()
        .flat_map(|s| finite_runs(&s.points))
        .flatten()
        .map(|p| p.1)
}

fn has_finite(series: &[Series]) -> bool {
    finite_xs(series).next().is_some()
}

// ---------------------------------------------------------------------------------------------
// Styling and shared drawing
// ---------------------------------------------------------------------------------------------

/// Okabe-Ito colour-blind-safe palette.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];
const GRID_BOLD: RGBColor = RGBColor(205, 205, 205);
const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);
const MARK: RGBColor = RGBColor(60, 60, 60);
/// Divergence marker colour: dark red, not in the series palette.
const DIVERGENCE: RGBColor = RGBColor(150, 20, 40);

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// plotters' nominal text size is 1.24 × the em size (its SVG backend writes
/// `font-size = size / 1.24`); [`layout_line`] follows the same convention.
const NOMINAL_PER_EM: f64 = 1.24;

/// Text style whose em is `em_px` pixels in both the SVG and the PNG.
fn font(em_px: u32) -> TextStyle<'static> {
    (FAMILY, f64::from(em_px) * NOMINAL_PER_EM)
        .into_font()
        .color(&BLACK)
}

/// What a legend entry shows.
#[derive(Clone, Copy)]
enum Key {
    Line(RGBColor),
    Dashed(RGBColor),
    Cross(RGBColor),
    Ring(RGBColor),
    Triangle(RGBColor),
}

const LEGEND_SAMPLE: i32 = 28;
const LEGEND_GAP: i32 = 22;
const LEGEND_ROW: u32 = 28;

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

/// Draw legend entries in centred rows (kept outside the plots so it never hides data).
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
            match *key {
                Key::Line(c) => {
                    area.draw(&PathElement::new(
                        vec![(x, y), (x + sample, y)],
                        c.stroke_width(3),
                    ))?;
                }
                Key::Dashed(c) => {
                    for k in 0..3 {
                        let x0 = x + k * 11;
                        area.draw(&PathElement::new(
                            vec![(x0, y), (x0 + 6, y)],
                            c.stroke_width(2),
                        ))?;
                    }
                }
                Key::Cross(c) => {
                    area.draw(&Cross::new((x + sample / 2, y), 5, c.stroke_width(2)))?;
                }
                Key::Ring(c) => {
                    area.draw(&Circle::new((x + sample / 2, y), 7, c.stroke_width(2)))?;
                }
                Key::Triangle(c) => {
                    area.draw(&TriangleMarker::new(
                        (x + sample / 2, y),
                        7,
                        c.stroke_width(2),
                    ))?;
                }
            }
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

/// Draw every finite run of `s` as a line (isolated points as dots) in colour `c`.
fn draw_series_lines<DB: DrawingBackend>(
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
fn draw_vline<DB: DrawingBackend>(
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

fn mesh<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Xy>,
    x_desc: &str,
    y_desc: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(font(15))
        .axis_desc_style(font(17))
        .bold_line_style(GRID_BOLD)
        .light_line_style(GRID_LIGHT)
        .max_light_lines(4)
        .x_labels(10)
        .y_labels(8)
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .draw()
}

fn build<'a, DB: DrawingBackend>(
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

/// A panel without data: its caption and a centred "no data" note instead of empty axes.
fn draw_no_data<DB: DrawingBackend>(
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

/// Title strip + legend strip at the top; returns the remaining area.
fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &[(String, Key)],
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (top, rest) = root.split_vertically(44);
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

fn series_keys(series: &[Series]) -> Vec<(String, Key)> {
    series
        .iter()
        .enumerate()
        .map(|(i, s)| (s.label.clone(), Key::Line(colour(i))))
        .collect()
}

/// Reference-value colours (black, grey, ochre), distinct from the series palette's use order.
const REFERENCE: [RGBColor; 3] = [
    RGBColor(0, 0, 0),
    RGBColor(120, 120, 120),
    RGBColor(160, 110, 0),
];

fn reference_colour(i: usize) -> RGBColor {
    REFERENCE[i % REFERENCE.len()]
}

fn reference_keys(refs: &[Series]) -> Vec<(String, Key)> {
    refs.iter()
        .enumerate()
        .map(|(i, s)| (s.label.clone(), Key::Triangle(reference_colour(i))))
        .collect()
}

/// Reference values (e.g. a paper's numbers) as triangles, no line.
fn draw_reference_markers<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Xy>,
    refs: &[Series],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for (i, s) in refs.iter().enumerate() {
        let c = reference_colour(i);
        let pts: Vec<(f64, f64)> = finite_runs(&s.points).into_iter().flatten().collect();
        chart.draw_series(
            pts.into_iter()
                .map(|p| TriangleMarker::new(p, 8, c.stroke_width(2))),
        )?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Fig 4a: V-g and V-f
// ---------------------------------------------------------------------------------------------

impl VgPlot {
    fn speeds(&self) -> impl Iterator<Item = f64> + '_ {
        self.modes
            .iter()
            .flat_map(|m| m.points.iter().map(|p| p.speed))
    }
    fn damping_series(&self) -> Vec<Series> {
        self.modes
            .iter()
            .map(|m| Series {
                label: m.label.clone(),
                points: m
                    .points
                    .iter()
                    .map(|p| (p.speed, Some(p.damping_pct)))
                    .collect(),
            })
            .collect()
    }
    fn freq_series(&self) -> Vec<Series> {
        self.modes
            .iter()
            .map(|m| Series {
                label: m.label.clone(),
                points: m
                    .points
                    .iter()
                    .map(|p| (p.speed, Some(self.frequency_unit.from_hz(p.freq_hz))))
                    .collect(),
            })
            .collect()
    }
}

impl Figure for VgPlot {
    const NAME: &'static str = "V-g/V-f plot";

    fn size(&self) -> (u32, u32) {
        (1000, 900)
    }

    fn validate(&self) -> Result<(), PlotError> {
        if !has_finite(&self.damping_series()) {
            return Err(PlotError::NoData {
                figure: Self::NAME,
                what: format!("the {} mode curve(s)", self.modes.len()),
            });
        }
        if let Some(f) = self.flutter {
            for (what, v) in [("flutter speed", f.speed), ("flutter frequency", f.freq_hz)] {
                if !v.is_finite() {
                    return Err(PlotError::NotFinite {
                        figure: Self::NAME,
                        what,
                        value: v,
                    });
                }
            }
        }
        if let Some(v) = self.divergence_speed.filter(|v| !v.is_finite()) {
            return Err(PlotError::NotFinite {
                figure: Self::NAME,
                what: "divergence speed",
                value: v,
            });
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let e = |e| draw_error(Self::NAME, e);
        let damping = self.damping_series();
        let freq = self.freq_series();
        let any_unconverged = self
            .modes
            .iter()
            .flat_map(|m| &m.points)
            .any(|p| !p.converged);

        let mut keys = series_keys(&damping);
        if any_unconverged {
            keys.push(("not converged".into(), Key::Cross(MARK)));
        }
        if let Some(f) = self.flutter {
            keys.push((format!("flutter {:.1} m/s", f.speed), Key::Ring(BLACK)));
        }
        if let Some(v) = self.divergence_speed {
            keys.push((format!("divergence {v:.1} m/s"), Key::Dashed(DIVERGENCE)));
        }
        let body = frame(root, &self.title, &keys).map_err(e)?;

        let xr = padded_range(
            self.speeds()
                .chain(self.flutter.map(|f| f.speed))
                .chain(self.divergence_speed),
            0.02,
            None,
        )
        .unwrap_or(0.0..1.0);
        let yr_d = padded_range(finite_ys(&damping), 0.06, Some(0.0)).unwrap_or(-1.0..1.0);
        let yr_f = padded_range(
            finite_ys(&freq).chain(self.flutter.map(|f| self.frequency_unit.from_hz(f.freq_hz))),
            0.06,
            Some(0.0),
        )
        .unwrap_or(0.0..1.0);

        let h = body.dim_in_pixel().1;
        let (upper, lower) = body.split_vertically(h / 2);
        let unit = self.frequency_unit;
        let f_desc = match unit {
            FrequencyUnit::Hz => "frequency f (Hz)",
            FrequencyUnit::RadPerS => "frequency ω (rad/s)",
        };
        let panels = [
            (&upper, "(a) damping", "damping ζ (%)", &damping, yr_d, true),
            (&lower, "(b) frequency", f_desc, &freq, yr_f, false),
        ];
        for (area, caption, y_desc, series, yr, is_damping) in panels {
            let mut chart = build(area, caption, xr.clone(), yr.clone()).map_err(e)?;
            mesh(&mut chart, "airspeed V (m/s)", y_desc).map_err(e)?;
            if is_damping {
                chart
                    .draw_series(LineSeries::new(
                        [(xr.start, 0.0), (xr.end, 0.0)],
                        BLACK.stroke_width(1),
                    ))
                    .map_err(e)?;
            }
            for (i, s) in series.iter().enumerate() {
                draw_series_lines(&mut chart, s, colour(i), false).map_err(e)?;
            }
            for m in &self.modes {
                let bad = m.points.iter().filter(|p| !p.converged).filter_map(|p| {
                    let y = if is_damping {
                        p.damping_pct
                    } else {
                        unit.from_hz(p.freq_hz)
                    };
                    (p.speed.is_finite() && y.is_finite()).then_some((p.speed, y))
                });
                chart
                    .draw_series(bad.map(|q| Cross::new(q, 5, MARK.stroke_width(2))))
                    .map_err(e)?;
            }
            if let Some(v) = self.divergence_speed {
                draw_vline(&mut chart, v, &yr, DIVERGENCE).map_err(e)?;
            }
            if let Some(f) = self.flutter {
                draw_vline(&mut chart, f.speed, &yr, MARK).map_err(e)?;
                let f_u = unit.from_hz(f.freq_hz);
                let at = (f.speed, if is_damping { 0.0 } else { f_u });
                chart
                    .draw_series(std::iter::once(Circle::new(at, 8, BLACK.stroke_width(2))))
                    .map_err(e)?;
                let label = if is_damping {
                    format!("V_F = {:.1} m/s", f.speed)
                } else {
                    let name = if unit == FrequencyUnit::Hz {
                        "f_F"
                    } else {
                        "ω_F"
                    };
                    format!("{name} = {f_u:.2} {}", unit.symbol())
                };
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(at)
                            + Text::new(
                                label,
                                (12, -12),
                                font(16).pos(Pos::new(HPos::Left, VPos::Bottom)),
                            ),
                    ))
                    .map_err(e)?;
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Fig 4b: flutter speed against span extension
// ---------------------------------------------------------------------------------------------

impl Figure for SpanSweepPlot {
    const NAME: &'static str = "flutter-speed-vs-span-extension plot";

    fn size(&self) -> (u32, u32) {
        (1000, 900)
    }

    fn validate(&self) -> Result<(), PlotError> {
        if has_finite(&self.series) {
            Ok(())
        } else {
            Err(PlotError::NoData {
                figure: Self::NAME,
                what: format!("the {} series", self.series.len()),
            })
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let e = |e| draw_error(Self::NAME, e);
        let change: Vec<Series> = self.series.iter().map(percent_change).collect();
        let ref_change: Vec<Series> = self.references.iter().map(percent_change).collect();
        let mut keys = series_keys(&self.series);
        keys.extend(reference_keys(&self.references));
        let body = frame(root, &self.title, &keys).map_err(e)?;
        let xr = padded_range(
            finite_xs(&self.series).chain(finite_xs(&self.references)),
            0.02,
            None,
        )
        .unwrap_or(0.0..1.0);
        let yr_c = padded_range(
            finite_ys(&change).chain(finite_ys(&ref_change)),
            0.06,
            Some(0.0),
        )
        .unwrap_or(-1.0..1.0);
        let yr_v = padded_range(
            finite_ys(&self.series).chain(finite_ys(&self.references)),
            0.06,
            Some(0.0),
        )
        .unwrap_or(0.0..1.0);
        let dots = self.series.iter().all(|s| s.points.len() <= 40);

        let h = body.dim_in_pixel().1;
        let (upper, lower) = body.split_vertically(h / 2);
        let panels = [
            (
                &upper,
                "(a) change from the baseline",
                "flutter-speed change (%)",
                &change,
                &ref_change,
                yr_c,
            ),
            (
                &lower,
                "(b) flutter speed",
                "flutter speed V_F (m/s)",
                &self.series,
                &self.references,
                yr_v,
            ),
        ];
        for (area, caption, y_desc, series, refs, yr) in panels {
            let mut chart = build(area, caption, xr.clone(), yr).map_err(e)?;
            mesh(&mut chart, "span extension p (%)", y_desc).map_err(e)?;
            for (i, s) in series.iter().enumerate() {
                draw_series_lines(&mut chart, s, colour(i), dots).map_err(e)?;
            }
            draw_reference_markers(&mut chart, refs).map_err(e)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Fig 6: lift
// ---------------------------------------------------------------------------------------------

impl Figure for LiftPlot {
    const NAME: &'static str = "lift plot";

    fn size(&self) -> (u32, u32) {
        (1200, 580)
    }

    fn validate(&self) -> Result<(), PlotError> {
        if !has_finite(&self.during_morph) && !has_finite(&self.after_morph) {
            return Err(PlotError::NoData {
                figure: Self::NAME,
                what: "both the during-morph and the after-morph series".into(),
            });
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let e = |e| draw_error(Self::NAME, e);
        // One legend for both panels: labels in order of first appearance, one colour per label.
        let mut labels: Vec<String> = Vec::new();
        for s in self.during_morph.iter().chain(&self.after_morph) {
            if !labels.contains(&s.label) {
                labels.push(s.label.clone());
            }
        }
        let colour_of = |l: &str| colour(labels.iter().position(|x| x == l).unwrap_or(0));
        let mut keys: Vec<(String, Key)> = labels
            .iter()
            .map(|l| (l.clone(), Key::Line(colour_of(l))))
            .collect();
        // References: one marker colour per label across both panels.
        let mut ref_labels: Vec<String> = Vec::new();
        for s in self
            .reference_during_morph
            .iter()
            .chain(&self.reference_after_morph)
        {
            if !ref_labels.contains(&s.label) {
                ref_labels.push(s.label.clone());
            }
        }
        let ref_index = |l: &str| ref_labels.iter().position(|x| x == l).unwrap_or(0);
        keys.extend(
            ref_labels
                .iter()
                .map(|l| (l.clone(), Key::Triangle(reference_colour(ref_index(l))))),
        );
        let body = frame(root, &self.title, &keys).map_err(e)?;
        // Same lift axis on both panels so the jump across the morph end reads directly.
        let yr = padded_range(
            finite_ys(&self.during_morph)
                .chain(finite_ys(&self.after_morph))
                .chain(finite_ys(&self.reference_during_morph))
                .chain(finite_ys(&self.reference_after_morph)),
            0.08,
            None,
        )
        .unwrap_or(0.0..1.0);
        let w = body.dim_in_pixel().0;
        let (left, right) = body.split_horizontally(w / 2);
        let panels = [
            (
                &left,
                "(a) during the morph",
                "semi-span (m)",
                &self.during_morph,
                &self.reference_during_morph,
            ),
            (
                &right,
                "(b) after the morph",
                "time (s)",
                &self.after_morph,
                &self.reference_after_morph,
            ),
        ];
        for (area, caption, x_desc, series, refs) in panels {
            if !has_finite(series) && !has_finite(refs) {
                draw_no_data(area, caption).map_err(e)?;
                continue;
            }
            let xr = padded_range(finite_xs(series).chain(finite_xs(refs)), 0.02, None)
                .unwrap_or(0.0..1.0);
            let mut chart = build(area, caption, xr, yr.clone()).map_err(e)?;
            mesh(&mut chart, x_desc, "lift (N)").map_err(e)?;
            let dots = series.iter().all(|s| s.points.len() <= 40);
            for s in series.iter() {
                draw_series_lines(&mut chart, s, colour_of(&s.label), dots).map_err(e)?;
            }
            for s in refs.iter() {
                let c = reference_colour(ref_index(&s.label));
                let pts: Vec<(f64, f64)> = finite_runs(&s.points).into_iter().flatten().collect();
                chart
                    .draw_series(
                        pts.into_iter()
                            .map(|p| TriangleMarker::new(p, 8, c.stroke_width(2))),
                    )
                    .map_err(e)?;
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Fig 7: flutter speed against time
// ---------------------------------------------------------------------------------------------

impl Figure for FlutterTimePlot {
    const NAME: &'static str = "flutter-speed-vs-time plot";

    fn size(&self) -> (u32, u32) {
        (1000, 620)
    }

    fn validate(&self) -> Result<(), PlotError> {
        if !self.morph_end_s.is_finite() {
            return Err(PlotError::NotFinite {
                figure: Self::NAME,
                what: "morph end time",
                value: self.morph_end_s,
            });
        }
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
        let mut keys = series_keys(&self.series);
        keys.extend(reference_keys(&self.references));
        keys.push(("end of morph".into(), Key::Dashed(MARK)));
        let body = frame(root, &self.title, &keys).map_err(e)?;
        let xr = padded_range(
            finite_xs(&self.series)
                .chain(finite_xs(&self.references))
                .chain([self.morph_end_s]),
            0.02,
            None,
        )
        .unwrap_or(0.0..1.0);
        let yr = padded_range(
            finite_ys(&self.series).chain(finite_ys(&self.references)),
            0.12,
            None,
        )
        .unwrap_or(0.0..1.0);
        let mut chart = build(&body, "", xr.clone(), yr.clone()).map_err(e)?;
        // Shade the morph phase under the grid lines' colour so both stay visible.
        let band_end = self.morph_end_s.clamp(xr.start, xr.end);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(xr.start, yr.start), (band_end, yr.end)],
                RGBColor(86, 180, 233).mix(0.12).filled(),
            )))
            .map_err(e)?;
        mesh(&mut chart, "time (s)", "flutter speed V_F (m/s)").map_err(e)?;
        draw_vline(&mut chart, self.morph_end_s, &yr, MARK).map_err(e)?;
        // Phase names centred over each phase, just under the top of the plot.
        let top = yr.end - 0.02 * (yr.end - yr.start);
        let phase_font = font(17).color(&MARK);
        for (lo, hi, text) in [(xr.start, band_end, "morph"), (band_end, xr.end, "settle")] {
            if hi - lo < 0.06 * (xr.end - xr.start) {
                continue;
            }
            chart
                .draw_series(std::iter::once(Text::new(
                    text,
                    (0.5 * (lo + hi), top),
                    phase_font.pos(Pos::new(HPos::Center, VPos::Top)),
                )))
                .map_err(e)?;
        }
        let dots = self.series.iter().all(|s| s.points.len() <= 60);
        for (i, s) in self.series.iter().enumerate() {
            draw_series_lines(&mut chart, s, colour(i), dots).map_err(e)?;
        }
        draw_reference_markers(&mut chart, &self.references).map_err(e)?;
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Text: plotters 0.3.7's ab_glyph path drops each glyph's left side bearing (letters collide:
// "tim e"), and sizes text by line height rather than by em as its SVG does. This wrapper lays out
// and rasterises text itself with ab_glyph (em = nominal size / 1.24, as in the SVG) and delegates everything
// else to the wrapped backend. For SVG only the size estimate is replaced (the text stays text).
// ---------------------------------------------------------------------------------------------

/// The embedded font, parsed once.
fn embedded_font() -> Result<&'static ab_glyph::FontRef<'static>, PlotError> {
    static FONT: OnceLock<Option<ab_glyph::FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| ab_glyph::FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
        .ok_or(PlotError::Font)
}

/// Horizontal metrics of a laid-out line at an em size, in pixels.
struct LineLayout {
    /// (glyph id, pen x) per character.
    glyphs: Vec<(ab_glyph::GlyphId, f32)>,
    width: f32,
    ascent: f32,
    descent: f32,
    scale: ab_glyph::PxScale,
}

/// Lay out one line of plotters nominal size `size` (em = size / 1.24 px, as in its SVG):
/// advance widths plus pair kerning.
fn layout_line(font: &ab_glyph::FontRef<'static>, size: f64, text: &str) -> LineLayout {
    use ab_glyph::{Font, ScaleFont};
    let upem = font.units_per_em().unwrap_or(2048.0);
    let em = (size / NOMINAL_PER_EM) as f32;
    // PxScale is the ascent-to-descent height; convert so that one em is `em` px.
    let scale = ab_glyph::PxScale::from(em * font.height_unscaled() / upem);
    let sf = font.as_scaled(scale);
    let mut pen = 0.0f32;
    let mut prev = None;
    let mut glyphs = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = sf.glyph_id(c);
        if let Some(p) = prev {
            pen += sf.kern(p, id);
        }
        glyphs.push((id, pen));
        pen += sf.h_advance(id);
        prev = Some(id);
    }
    LineLayout {
        glyphs,
        width: pen,
        ascent: sf.ascent(),
        descent: sf.descent(),
        scale,
    }
}

/// A backend whose text goes through [`layout_line`]; `raster` chooses drawing the glyphs
/// (bitmap) or delegating the drawing (SVG keeps `<text>` elements).
struct TextFix<B> {
    inner: B,
    raster: bool,
    font: &'static ab_glyph::FontRef<'static>,
}

impl<B: DrawingBackend> DrawingBackend for TextFix<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.present()
    }
    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }
    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }
    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_path(path, style)
    }
    fn draw_circle<S: plotters_backend::BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<B::ErrorType>> {
        let l = layout_line(self.font, style.size(), text);
        Ok((
            l.width.ceil().max(0.0) as u32,
            (l.ascent - l.descent).ceil().max(0.0) as u32,
        ))
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        use ab_glyph::Font;
        if !self.raster {
            return self.inner.draw_text(text, style, pos);
        }
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let l = layout_line(self.font, style.size(), text);
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -l.width / 2.0,
            HPos::Right => -l.width,
        };
        // Baseline offset from the anchor (y grows downwards).
        let base = match anchor.v_pos {
            VPos::Top => l.ascent,
            VPos::Center => (l.ascent + l.descent) / 2.0,
            VPos::Bottom => l.descent,
        };
        let trans = style.transform();
        let mut pixels = Vec::new();
        for &(id, pen) in &l.glyphs {
            let glyph = id.with_scale_and_position(l.scale, ab_glyph::point(dx + pen, base));
            if let Some(outline) = self.font.outline_glyph(glyph) {
                let b = outline.px_bounds();
                outline.draw(|x, y, cov| {
                    if cov > 0.0 {
                        pixels.push((b.min.x as i32 + x as i32, b.min.y as i32 + y as i32, cov));
                    }
                });
            }
        }
        for (x, y, cov) in pixels {
            let (x, y) = trans.transform(x, y);
            let c = BackendColor {
                alpha: color.alpha * f64::from(cov.min(1.0)),
                rgb: color.rgb,
            };
            self.inner.draw_pixel((pos.0 + x, pos.1 + y), c)?;
        }
        Ok(())
    }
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
    fn runs_break_at_gaps() {
        let pts = [
            (0.0, Some(1.0)),
            (1.0, None),
            (2.0, Some(2.0)),
            (3.0, Some(f64::NAN)),
            (4.0, Some(3.0)),
            (5.0, Some(4.0)),
        ];
        let runs = finite_runs(&pts);
        assert_eq!(
            runs,
            vec![
                vec![(0.0, 1.0)],
                vec![(2.0, 2.0)],
                vec![(4.0, 3.0), (5.0, 4.0)]
            ]
        );
    }

    #[test]
    fn percent_change_uses_smallest_extension_as_baseline() {
        // 27 m/s at p = 0 and 18.9 m/s at p = 40 % is the paper's "almost 30 %" reduction.
        let s = Series {
            label: "qs".into(),
            points: vec![(40.0, Some(18.9)), (0.0, Some(27.0)), (80.0, None)],
        };
        let c = percent_change(&s);
        assert!((c.points[0].1.unwrap() + 30.0).abs() < 1e-9);
        assert_eq!(c.points[1].1, Some(0.0));
        assert_eq!(c.points[2].1, None);
    }

    #[test]
    fn text_layout_uses_em_size_and_font_advances() {
        // DejaVu Sans: 2048 units per em, advance widths m = 1995, i = 569 (its hmtx table).
        let font = embedded_font().unwrap();
        let em = 20.0;
        let m = layout_line(font, em * NOMINAL_PER_EM, "m");
        assert!(
            (m.width - 1995.0 / 2048.0 * em as f32).abs() < 0.01,
            "{}",
            m.width
        );
        let mim = layout_line(font, em * NOMINAL_PER_EM, "mim");
        // Pen positions are cumulative advances (no kerning pairs among m, i).
        let want = [0.0, 1995.0, 1995.0 + 569.0].map(|u| u / 2048.0 * em as f32);
        for ((_, pen), w) in mim.glyphs.iter().zip(want) {
            assert!((pen - w).abs() < 0.01, "{pen} vs {w}");
        }
        // Ascent/descent are DejaVu's hhea 1901/-483 units.
        assert!(
            (m.ascent - 1901.0 / 2048.0 * em as f32).abs() < 0.05,
            "{}",
            m.ascent
        );
        assert!(
            (m.descent + 483.0 / 2048.0 * em as f32).abs() < 0.05,
            "{}",
            m.descent
        );
    }

    #[test]
    fn legend_wraps_when_too_wide() {
        // Each entry needs 28 + 6 + 100 = 134 px; two fit in 300 px (134 + 22 + 134 = 290).
        assert_eq!(
            legend_rows(&[100, 100, 100], 300),
            vec![vec![0, 1], vec![2]]
        );
        assert_eq!(legend_rows(&[100], 50), vec![vec![0]]);
    }

    #[test]
    fn tick_labels_drop_trailing_zeros() {
        assert_eq!(tick_label(&15.0), "15");
        assert_eq!(tick_label(&0.30000000000000004), "0.3");
        assert_eq!(tick_label(&-0.00001), "0");
        assert_eq!(tick_label(&-2.5), "-2.5");
    }
}
