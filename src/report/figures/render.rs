//! The [`Figure`] trait and rendering a figure to SVG text and PNG bytes.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::error::{PlotError, draw_error};
use super::print::{DPI, PIXELS_PER_METRE};
use super::text::{TextFix, embedded_font, register_font};

/// A figure that can be drawn on any plotters backend.
pub trait Figure {
    /// Short name used in error messages.
    const NAME: &'static str;
    /// Pixel size (width, height) at [`DPI`].
    fn size(&self) -> (u32, u32);
    /// Check the input before drawing (finite data present, etc.).
    fn validate(&self) -> Result<(), PlotError>;
    /// Draw on a white, already-filled root area.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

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

/// Render a figure to SVG and PNG.
pub fn render<F: Figure>(fig: &F) -> Result<Rendered, PlotError> {
    register_font()?;
    let font = embedded_font()?;
    fig.validate()?;
    let size = fig.size();

    let mut svg = String::new();
    draw_on(
        fig,
        TextFix {
            inner: SVGBackend::with_string(&mut svg, size),
            raster: false,
            font,
        },
    )?;

    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    draw_on(
        fig,
        TextFix {
            inner: BitMapBackend::with_buffer(&mut rgb, size),
            raster: true,
            font,
        },
    )?;
    let png = encode_png(&rgb, size).map_err(|source| PlotError::Png {
        figure: F::NAME,
        source,
    })?;
    Ok(Rendered {
        svg: svg_in_inches(svg, size),
        png,
        size,
    })
}

/// The SVG with its width and height in inches at [`DPI`] (plotters writes pixels); the
/// viewBox keeps the pixel coordinates, so it prints at the size the figure was laid out for.
fn svg_in_inches(svg: String, (w, h): (u32, u32)) -> String {
    let pixels = format!("<svg width=\"{w}\" height=\"{h}\" ");
    let inches = |px: u32| {
        let s = format!("{:.3}", f64::from(px) / f64::from(DPI));
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    let printed = format!("<svg width=\"{}in\" height=\"{}in\" ", inches(w), inches(h));
    match svg.strip_prefix(&pixels) {
        Some(rest) => printed + rest,
        None => svg,
    }
}

/// Fill the backend white, draw the figure and present it (the backend is finished when it
/// is dropped at the end).
fn draw_on<F: Figure, DB: DrawingBackend>(fig: &F, backend: DB) -> Result<(), PlotError> {
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| draw_error(F::NAME, e))?;
    fig.draw(&root)?;
    root.present().map_err(|e| draw_error(F::NAME, e))
}

/// Render a figure and write `<dir>/<stem>.svg` and `.png` (atomically); returns the figure.
pub fn render_to(fig: &impl Figure, dir: &Path, stem: &str) -> Result<Rendered, PlotError> {
    let r = render(fig)?;
    r.write(dir, stem)?;
    Ok(r)
}

/// Encode an 8-bit RGB buffer as PNG with its resolution ([`DPI`]) in the pHYs chunk.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        // A fixed "Up" filter: as small as adaptive filtering on these flat-colour plots at
        // half the encoding time.
        enc.set_filter(png::FilterType::Up);
        enc.set_pixel_dims(Some(png::PixelDimensions {
            xppu: PIXELS_PER_METRE,
            yppu: PIXELS_PER_METRE,
            unit: png::Unit::Meter,
        }));
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}
