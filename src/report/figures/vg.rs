//! Fig 4a: damping ζ and frequency against airspeed of the tracked modes of one morph state.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Serialize;

use super::axes::{mesh, padded_range};
use super::chart::{Xy, build, draw_series_lines, draw_vline};
use super::error::draw_error;
use super::legend::{Key, frame, series_keys};
use super::palette::{DIVERGENCE, MARK, colour};
use super::series::finite_ys;
use super::text::font;
use super::{Figure, PlotError, Series};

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

    /// The description of the frequency axis.
    fn axis(self) -> &'static str {
        match self {
            FrequencyUnit::Hz => "frequency f (Hz)",
            FrequencyUnit::RadPerS => "frequency ω (rad/s)",
        }
    }

    /// The name of the flutter frequency in this unit.
    fn flutter_name(self) -> &'static str {
        match self {
            FrequencyUnit::Hz => "f_F",
            FrequencyUnit::RadPerS => "ω_F",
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

/// Which of the two panels is drawn.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Panel {
    /// (a) damping ζ in %.
    Damping,
    /// (b) frequency in the plot's unit.
    Frequency,
}

impl VgPlot {
    fn speeds(&self) -> impl Iterator<Item = f64> + '_ {
        self.modes
            .iter()
            .flat_map(|m| m.points.iter().map(|p| p.speed))
    }

    /// The value a point shows on a panel.
    fn value(&self, panel: Panel, p: &VgPoint) -> f64 {
        match panel {
            Panel::Damping => p.damping_pct,
            Panel::Frequency => self.frequency_unit.from_hz(p.freq_hz),
        }
    }

    /// One series per mode: the panel's value against speed.
    fn series(&self, panel: Panel) -> Vec<Series> {
        self.modes
            .iter()
            .map(|m| Series {
                label: m.label.clone(),
                points: m
                    .points
                    .iter()
                    .map(|p| (p.speed, Some(self.value(panel, p))))
                    .collect(),
            })
            .collect()
    }

    /// Legend: the modes, then the markers that appear.
    fn keys(&self, damping: &[Series]) -> Vec<(String, Key)> {
        let mut keys = series_keys(damping);
        if self
            .modes
            .iter()
            .flat_map(|m| &m.points)
            .any(|p| !p.converged)
        {
            keys.push(("not converged".into(), Key::Cross(MARK)));
        }
        if let Some(f) = self.flutter {
            keys.push((format!("flutter {:.1} m/s", f.speed), Key::Ring(BLACK)));
        }
        if let Some(v) = self.divergence_speed {
            keys.push((format!("divergence {v:.1} m/s"), Key::Dashed(DIVERGENCE)));
        }
        keys
    }

    /// Speed axis: every point and the flutter and divergence speeds.
    fn speed_range(&self) -> Range<f64> {
        padded_range(
            self.speeds()
                .chain(self.flutter.map(|f| f.speed))
                .chain(self.divergence_speed),
            0.02,
            None,
        )
        .unwrap_or(0.0..1.0)
    }

    /// Draw one panel's curves and markers on its chart.
    fn draw_panel<DB: DrawingBackend>(
        &self,
        chart: &mut ChartContext<'_, DB, Xy>,
        panel: Panel,
        series: &[Series],
        xr: &Range<f64>,
        yr: &Range<f64>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let y_desc = match panel {
            Panel::Damping => "damping ζ (%)",
            Panel::Frequency => self.frequency_unit.axis(),
        };
        mesh(chart, "airspeed V (m/s)", y_desc)?;
        if panel == Panel::Damping {
            chart.draw_series(LineSeries::new(
                [(xr.start, 0.0), (xr.end, 0.0)],
                BLACK.stroke_width(1),
            ))?;
        }
        for (i, s) in series.iter().enumerate() {
            draw_series_lines(chart, s, colour(i), false)?;
        }
        for m in &self.modes {
            let bad = m.points.iter().filter(|p| !p.converged).filter_map(|p| {
                let y = self.value(panel, p);
                (p.speed.is_finite() && y.is_finite()).then_some((p.speed, y))
            });
            chart.draw_series(bad.map(|q| Cross::new(q, 5, MARK.stroke_width(2))))?;
        }
        if let Some(v) = self.divergence_speed {
            draw_vline(chart, v, yr, DIVERGENCE)?;
        }
        if let Some(f) = self.flutter {
            self.draw_flutter(chart, panel, f, yr)?;
        }
        Ok(())
    }

    /// The flutter crossing: a dashed line, a ring and its value.
    fn draw_flutter<DB: DrawingBackend>(
        &self,
        chart: &mut ChartContext<'_, DB, Xy>,
        panel: Panel,
        f: FlutterPoint,
        yr: &Range<f64>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let unit = self.frequency_unit;
        draw_vline(chart, f.speed, yr, MARK)?;
        let f_u = unit.from_hz(f.freq_hz);
        let at = match panel {
            Panel::Damping => (f.speed, 0.0),
            Panel::Frequency => (f.speed, f_u),
        };
        chart.draw_series(std::iter::once(Circle::new(at, 8, BLACK.stroke_width(2))))?;
        let label = match panel {
            Panel::Damping => format!("V_F = {:.1} m/s", f.speed),
            Panel::Frequency => format!("{} = {f_u:.2} {}", unit.flutter_name(), unit.symbol()),
        };
        chart.draw_series(std::iter::once(
            EmptyElement::at(at)
                + Text::new(
                    label,
                    (12, -12),
                    font(16).pos(Pos::new(HPos::Left, VPos::Bottom)),
                ),
        ))?;
        Ok(())
    }
}

impl Figure for VgPlot {
    const NAME: &'static str = "V-g/V-f plot";

    fn size(&self) -> (u32, u32) {
        (1000, 900)
    }

    fn validate(&self) -> Result<(), PlotError> {
        if !super::series::has_finite(&self.series(Panel::Damping)) {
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
        let damping = self.series(Panel::Damping);
        let freq = self.series(Panel::Frequency);
        let body = frame(root, &self.title, &self.keys(&damping)).map_err(e)?;
        let xr = self.speed_range();
        let yr_d = padded_range(finite_ys(&damping), 0.06, Some(0.0)).unwrap_or(-1.0..1.0);
        let flutter_f = self.flutter.map(|f| self.frequency_unit.from_hz(f.freq_hz));
        let yr_f =
            padded_range(finite_ys(&freq).chain(flutter_f), 0.06, Some(0.0)).unwrap_or(0.0..1.0);
        let h = body.dim_in_pixel().1;
        let (upper, lower) = body.split_vertically(h / 2);
        let panels = [
            (&upper, "(a) damping", Panel::Damping, &damping, yr_d),
            (&lower, "(b) frequency", Panel::Frequency, &freq, yr_f),
        ];
        for (area, caption, panel, series, yr) in panels {
            let mut chart = build(area, caption, xr.clone(), yr.clone()).map_err(e)?;
            self.draw_panel(&mut chart, panel, series, &xr, &yr)
                .map_err(e)?;
        }
        Ok(())
    }
}
