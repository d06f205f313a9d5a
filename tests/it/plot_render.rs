//! Render every figure from synthetic data; check the SVG text, decode the PNG, and check that
//! text pixels are really drawn (CI has no system fonts; the font is embedded).
//!
//! Set `PLOT_PREVIEW_DIR=/some/dir` to keep the files for looking at them.

use pipeline::report::figures::{
    FlutterPoint, FlutterTimePlot, FrequencyUnit, LiftPlot, ModeCurve, PlotError, Rendered, Series,
    SpanSweepPlot, VgPlot, VgPoint, render,
};

/// Decoded 8-bit RGB image.
struct Image {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Image {
    /// Pixels whose every channel is below 100 (text and axes are black; the palette's darkest
    /// series colour, (0, 114, 178), is not dark by this test).
    fn dark_in(&self, x: std::ops::Range<usize>, y: std::ops::Range<usize>) -> usize {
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
}

fn decode(png_bytes: &[u8]) -> Image {
    assert_eq!(
        &png_bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "PNG signature missing"
    );
    let decoder = png::Decoder::new(png_bytes);
    let mut reader = decoder.read_info().expect("PNG header decodes");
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

/// Common checks; returns the decoded PNG.
fn check(r: &Rendered, stem: &str, labels: &[&str]) -> Image {
    assert!(r.svg.contains("<svg"), "{stem}: no <svg element");
    assert!(
        r.svg.trim_end().ends_with("</svg>"),
        "{stem}: SVG not closed"
    );
    assert!(
        r.svg.contains("font-family=\"sans-serif\""),
        "{stem}: SVG text should use the generic sans-serif family"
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
    // Title strip (top 44 px) holds only the title text: it must have dark pixels.
    let title = img.dark_in(0..img.w, 0..44);
    assert!(
        title > 200,
        "{stem}: only {title} dark pixels in the title strip: text not drawn"
    );
    // The bottom 26 px hold the x-axis description (or, for a "no data" panel, nothing): at
    // least one panel's description must be there.
    let xlab = img.dark_in(0..img.w, img.h - 26..img.h);
    assert!(
        xlab > 100,
        "{stem}: only {xlab} dark pixels in the x-label strip"
    );
    if let Ok(dir) = std::env::var("PLOT_PREVIEW_DIR") {
        r.write(std::path::Path::new(&dir), stem).unwrap();
    }
    img
}

/// A two-mode V-g picture shaped like a bending-torsion coalescence: torsion frequency falls
/// towards bending and its damping crosses zero at 27 m/s.
fn vg_plot() -> VgPlot {
    let speeds: Vec<f64> = (0..=40).map(|i| 1.0 * i as f64).collect();
    let bending = speeds
        .iter()
        .map(|&v| VgPoint {
            speed: v,
            damping_pct: 0.45 * v,
            freq_hz: 4.0 + 0.02 * v,
            converged: true,
        })
        .collect();
    let torsion = speeds
        .iter()
        .map(|&v| VgPoint {
            speed: v,
            damping_pct: 0.4 * v * (1.0 - v / 27.0) * 1.2,
            freq_hz: 11.0 - 0.1 * v,
            converged: !(33.0..=35.0).contains(&v),
        })
        .collect();
    VgPlot {
        title: "Baseline wing (p = 0 %), quasi-steady strip theory".into(),
        modes: vec![
            ModeCurve {
                label: "mode 1 (bending)".into(),
                points: bending,
            },
            ModeCurve {
                label: "mode 2 (torsion)".into(),
                points: torsion,
            },
        ],
        flutter: Some(FlutterPoint {
            speed: 27.0,
            freq_hz: 8.3,
        }),
        divergence_speed: Some(38.5),
        frequency_unit: FrequencyUnit::Hz,
    }
}

#[test]
fn vg_plot_renders_with_text() {
    let r = render(&vg_plot()).unwrap();
    let img = check(
        &r,
        "vg_baseline",
        &[
            "airspeed V (m/s)",
            "damping ζ (%)",
            "frequency f (Hz)",
            "mode 2 (torsion)",
            "not converged",
            "V_F = 27.0 m/s",
        ],
    );
    // The rotated y-axis description sits in the leftmost 24 px of both panels.
    let ylab = img.dark_in(0..24, 80..img.h);
    assert!(ylab > 100, "only {ylab} dark pixels where the y labels are");
}

#[test]
fn span_sweep_renders_with_text() {
    // Flutter speed falling with extension; the Theodorsen series has a gap (no flutter found).
    let qs = Series::from_xy(
        "quasi-steady",
        (0..=18).map(|i| {
            let p = 5.0 * i as f64;
            (p, 27.0 / (1.0 + 0.012 * p))
        }),
    );
    let mut th = Series::from_xy(
        "Theodorsen",
        (0..=18).map(|i| {
            let p = 5.0 * i as f64;
            (p, 30.0 / (1.0 + 0.010 * p))
        }),
    );
    th.points[17].1 = None;
    let plot = SpanSweepPlot {
        title: "Flutter speed against span extension".into(),
        series: vec![qs, th],
    };
    let r = render(&plot).unwrap();
    check(
        &r,
        "flutter_vs_extension",
        &[
            "span extension p (%)",
            "flutter-speed change (%)",
            "flutter speed V_F (m/s)",
            "Theodorsen",
        ],
    );
}

#[test]
fn lift_plot_renders_with_text() {
    // Lift growing with span during the 0.8 s morph (1.5 -> 2.0 m), then settling upwards.
    let morph = Series::from_xy(
        "CFD",
        (0..=40).map(|i| {
            let s = 1.5 + 0.5 * i as f64 / 40.0;
            (s, 69.0 + 14.0 * (s - 1.5) + 1.5 * (20.0 * (s - 1.5)).sin())
        }),
    );
    let settle = Series::from_xy(
        "CFD",
        (0..=60).map(|i| {
            let t = 0.8 + 3.0 * i as f64 / 60.0;
            (t, 76.0 + 4.0 * (1.0 - (-(t - 0.8) / 0.8).exp()))
        }),
    );
    let plot = LiftPlot {
        title: "Lift during and after the span extension".into(),
        during_morph: vec![morph],
        after_morph: vec![settle],
    };
    let r = render(&plot).unwrap();
    check(
        &r,
        "lift",
        &["semi-span (m)", "time (s)", "lift (N)", "CFD"],
    );
}

#[test]
fn flutter_time_plot_renders_with_text() {
    let cfd = Series::from_xy(
        "CFD lift-curve slope",
        (0..=19).map(|i| {
            let t = 0.2 * i as f64;
            let v = if t <= 0.8 {
                36.0 - 11.0 * t / 0.8
            } else {
                22.0 + 3.0 * (-(t - 0.8) / 0.7).exp()
            };
            (t, v)
        }),
    );
    let thin = Series::from_xy(
        "thin-airfoil slope",
        (0..=19).map(|i| {
            let t = 0.2 * i as f64;
            (t, 42.0 - 11.0 * (t / 0.8).min(1.0))
        }),
    );
    let plot = FlutterTimePlot {
        title: "Flutter speed during and after the morph".into(),
        series: vec![cfd, thin],
        morph_end_s: 0.8,
    };
    let r = render(&plot).unwrap();
    check(
        &r,
        "flutter_vs_time",
        &[
            "time (s)",
            "flutter speed V_F (m/s)",
            "end of morph",
            "settle",
        ],
    );
}

#[test]
fn empty_inputs_are_typed_errors() {
    let plot = FlutterTimePlot {
        title: "t".into(),
        series: vec![Series {
            label: "none".into(),
            points: vec![(0.0, None), (1.0, Some(f64::NAN))],
        }],
        morph_end_s: 0.8,
    };
    let err = render(&plot).unwrap_err();
    assert!(matches!(err, PlotError::NoData { .. }), "{err}");
    assert!(err.to_string().contains("no finite data"), "{err}");

    let mut vg = vg_plot();
    vg.flutter = Some(FlutterPoint {
        speed: f64::INFINITY,
        freq_hz: 1.0,
    });
    assert!(matches!(
        render(&vg).unwrap_err(),
        PlotError::NotFinite { .. }
    ));
}

#[test]
fn write_puts_both_files_atomically() {
    let dir = tempfile::tempdir().unwrap();
    let r = render(&vg_plot()).unwrap();
    let (svg, png) = r.write(dir.path(), "vg").unwrap();
    assert_eq!(std::fs::read_to_string(svg).unwrap(), r.svg);
    assert_eq!(std::fs::read(png).unwrap(), r.png);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn many_modes_wrap_the_legend_and_still_render() {
    let mut plot = vg_plot();
    for k in 3..=6 {
        let points = (0..=40)
            .map(|i| {
                let v = i as f64;
                VgPoint {
                    speed: v,
                    damping_pct: 0.2 * k as f64 * v,
                    freq_hz: 6.0 * k as f64 + 0.05 * v,
                    converged: true,
                }
            })
            .collect();
        plot.modes.push(ModeCurve {
            label: format!("mode {k} (higher bending/torsion)"),
            points,
        });
    }
    plot.title = "Span extension p = 40 %, Theodorsen strip theory, 6 modes".into();
    plot.frequency_unit = FrequencyUnit::RadPerS;
    let r = render(&plot).unwrap();
    // 8.3 Hz is ω = 2π · 8.3 = 52.15 rad/s.
    check(
        &r,
        "vg_many_modes",
        &[
            "mode 6 (higher bending/torsion)",
            "frequency ω (rad/s)",
            "ω_F = 52.15 rad/s",
        ],
    );
}

#[test]
fn degenerate_inputs_still_render() {
    // One point per series, a constant series, a morph end outside the data, no flutter found.
    let plot = FlutterTimePlot {
        title: "single evaluation time".into(),
        series: vec![
            Series::from_xy("CFD", [(0.4, 30.0)]),
            Series::from_xy("thin airfoil", [(0.0, 31.0), (2.0, 31.0)]),
        ],
        morph_end_s: 5.0,
    };
    let r = render(&plot).unwrap();
    check(&r, "degenerate_time", &["single evaluation time"]);

    let mut vg = vg_plot();
    vg.flutter = None;
    vg.divergence_speed = None;
    vg.modes.truncate(1);
    vg.modes[0].points.truncate(1);
    let r = render(&vg).unwrap();
    check(&r, "degenerate_vg", &["mode 1 (bending)"]);

    let lift = LiftPlot {
        title: "lift, settle only".into(),
        during_morph: vec![],
        after_morph: vec![Series::from_xy("CFD", [(0.8, 76.0), (1.0, 77.0)])],
    };
    let r = render(&lift).unwrap();
    check(&r, "degenerate_lift", &["lift, settle only", "no data"]);
}
