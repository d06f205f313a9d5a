//! Checks every rendered figure must pass, shared by the `plot_*` tests: the SVG is closed,
//! uses the embedded font's generic family, prints at its size in inches and has the expected
//! texts; the PNG decodes, carries 300 dpi in its pHYs chunk, and has text pixels really drawn
//! (CI has no system fonts; the font is embedded).
//!
//! Set `PLOT_PREVIEW_DIR=/some/dir` to keep the files for looking at them.

use pipeline::report::figures::{DPI, PIXELS_PER_METRE, Rendered};

/// Decoded 8-bit RGB image.
pub struct Image {
    pub w: usize,
    pub h: usize,
    rgb: Vec<u8>,
}

impl Image {
    /// Pixels whose every channel is below 100 (text and axes are black; the palette's darkest
    /// series colour, (0, 114, 178), is not dark by this test).
    pub fn dark_in(&self, x: std::ops::Range<usize>, y: std::ops::Range<usize>) -> usize {
        let mut n = 0;
        for j in y.start..y.end.min(self.h) {
            for i in x.start..x.end.min(self.w) {
                let k = 3 * (j * self.w + i);
                if self.rgb[k] < 100 && self.rgb[k + 1] < 100 && self.rgb[k + 2] < 100 {
                    n += 1;
                }
            }
        }
        n
    }

    /// Whether some pixel has exactly the colour `rgb`.
    pub fn has_colour(&self, rgb: (u8, u8, u8)) -> bool {
        self.rgb.chunks_exact(3).any(|p| (p[0], p[1], p[2]) == rgb)
    }
}

/// Decode a PNG; it must be 8-bit RGB with a pHYs chunk of [`DPI`] in pixels per metre.
pub fn decode(png_bytes: &[u8]) -> Image {
    assert_eq!(
        &png_bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "PNG signature missing"
    );
    let decoder = png::Decoder::new(png_bytes);
    let mut reader = decoder.read_info().expect("PNG header decodes");
    let dims = reader.info().pixel_dims.expect("PNG has a pHYs chunk");
    assert_eq!(dims.unit, png::Unit::Meter);
    assert_eq!((dims.xppu, dims.yppu), (PIXELS_PER_METRE, PIXELS_PER_METRE));
    let dpi = f64::from(dims.xppu) * 0.0254;
    assert!((dpi - f64::from(DPI)).abs() < 0.01, "{dpi} dpi");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG frame decodes");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    buf.truncate(info.buffer_size());
    Image {
        w: info.width as usize,
        h: info.height as usize,
        rgb: buf,
    }
}

/// The figure's size in inches, as its SVG states it ("6in" → 6).
fn svg_inches(svg: &str, attr: &str) -> f64 {
    let key = format!("{attr}=\"");
    let start = svg.find(&key).expect("SVG size attribute") + key.len();
    let end = start + svg[start..].find("in\"").expect("SVG size in inches");
    svg[start..end].parse().expect("a number of inches")
}

/// Common checks; returns the decoded PNG.
pub fn check(r: &Rendered, stem: &str, labels: &[&str]) -> Image {
    assert!(r.svg.starts_with("<svg"), "{stem}: no <svg element");
    assert!(
        r.svg.trim_end().ends_with("</svg>"),
        "{stem}: SVG not closed"
    );
    assert!(
        r.svg.contains("font-family=\"sans-serif\""),
        "{stem}: SVG text should use the generic sans-serif family"
    );
    // The SVG prints at the size the PNG has at 300 dpi.
    let (w_in, h_in) = (svg_inches(&r.svg, "width"), svg_inches(&r.svg, "height"));
    assert!(
        (w_in * f64::from(DPI) - f64::from(r.size.0)).abs() < 1.0,
        "{stem}: {w_in} in"
    );
    assert!(
        (h_in * f64::from(DPI) - f64::from(r.size.1)).abs() < 1.0,
        "{stem}: {h_in} in"
    );
    assert!(
        r.svg
            .contains(&format!("viewBox=\"0 0 {} {}\"", r.size.0, r.size.1)),
        "{stem}: viewBox"
    );
    for l in labels {
        assert!(r.svg.contains(l), "{stem}: SVG lacks the label {l:?}");
    }
    // Every opened <text> is closed (a cheap well-formedness check without an XML parser).
    assert_eq!(
        r.svg.matches("<text").count(),
        r.svg.matches("</text>").count(),
        "{stem}: unbalanced <text>"
    );
    let img = decode(&r.png);
    assert_eq!((img.w as u32, img.h as u32), r.size, "{stem}: PNG size");
    // A paper figure: 6 in wide at 300 dpi.
    assert_eq!(img.w, 1800, "{stem}: PNG width");
    // The title strip (top 70 px) holds only the title text: it must have dark pixels.
    let title = img.dark_in(0..img.w, 0..70);
    assert!(
        title > 800,
        "{stem}: only {title} dark pixels in the title strip: text not drawn"
    );
    if let Ok(dir) = std::env::var("PLOT_PREVIEW_DIR") {
        r.write(std::path::Path::new(&dir), stem).unwrap();
    }
    img
}

/// The bottom `px` rows hold text (an x-axis description or a note).
pub fn text_at_bottom(img: &Image, stem: &str, px: usize) {
    let n = img.dark_in(0..img.w, img.h - px..img.h);
    assert!(
        n > 300,
        "{stem}: only {n} dark pixels in the bottom {px} px"
    );
}
