//! The report of an analytical run: flutter speed against span extension (the paper's Fig 4b)
//! and the V-g / V-ω curves (Fig 4a) of the first and last state of each variant, from the rows
//! of `flutter_summary.csv` and `vg.csv`.

use std::path::{Path, PathBuf};

use super::{RunInfo, cell, headers};
use crate::report::ReportError;
use crate::report::figures::{
    self, FlutterPoint, FrequencyUnit, ModeCurve, Series, SpanSweepPlot, VgPlot, VgPoint,
};
use crate::report::html::{self, ReportFigure, ReportPage, Table};
use crate::results::summary::variants;
use crate::results::{SummaryRow, VgRow};

/// The V-g / V-f figure of one state, from its `vg.csv` rows and its summary row.
pub fn vg_figure(summary: &SummaryRow, vg: &[&VgRow]) -> VgPlot {
    let n_modes = vg.iter().map(|r| r.mode + 1).max().unwrap_or(0);
    let modes = (0..n_modes)
        .map(|m| ModeCurve {
            label: format!("mode {m}"),
            points: vg
                .iter()
                .filter(|pt| pt.mode == m)
                .map(|pt| VgPoint {
                    speed: pt.speed_m_s,
                    damping_pct: 100.0 * pt.damping,
                    freq_hz: pt.frequency_hz,
                    converged: pt.converged,
                })
                .collect(),
        })
        .collect();
    VgPlot {
        title: format!(
            "{}: p = {:.0} %, semi-span {:.3} m",
            summary.variant,
            100.0 * summary.p,
            summary.span_m
        ),
        modes,
        flutter: summary
            .flutter_speed_m_s
            .zip(summary.flutter_frequency_hz)
            .map(|(speed, freq_hz)| FlutterPoint { speed, freq_hz }),
        divergence_speed: summary.divergence_speed_m_s,
        frequency_unit: FrequencyUnit::RadPerS,
    }
}

/// Flutter speed against span extension, one series per variant (the paper's Fig 4b).
pub fn span_sweep_figure(name: &str, rows: &[SummaryRow]) -> SpanSweepPlot {
    SpanSweepPlot {
        title: format!("{name}: flutter speed against span extension"),
        series: variants(rows)
            .iter()
            .map(|v| Series {
                label: v.to_string(),
                points: rows
                    .iter()
                    .filter(|r| r.variant == *v)
                    .map(|r| (100.0 * r.p, r.flutter_speed_m_s))
                    .collect(),
            })
            .collect(),
    }
}

/// The summary table: every state of every variant.
pub fn summary_table(rows: &[SummaryRow]) -> Table {
    Table {
        caption: Some("Flutter summary (all states: flutter_summary.csv)".into()),
        headers: headers(&[
            "variant",
            "p",
            "semi-span m",
            "V_F m/s",
            "f_F Hz",
            "V_div m/s",
            "ΔV_F %",
        ]),
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.variant.clone(),
                    format!("{:.2}", r.p),
                    format!("{:.3}", r.span_m),
                    cell(r.flutter_speed_m_s),
                    cell(r.flutter_frequency_hz),
                    cell(r.divergence_speed_m_s),
                    r.change_from_baseline_pct
                        .map_or("–".into(), |x| format!("{x:.2}")),
                ]
            })
            .collect(),
    }
}

/// The states whose V-g curves are drawn: the first and the last of each variant (the full
/// curves of every state are in `vg.csv`).
fn vg_states(summary: &[SummaryRow]) -> Vec<&SummaryRow> {
    let mut picked = Vec::new();
    for v in variants(summary) {
        let states: Vec<&SummaryRow> = summary.iter().filter(|r| r.variant == v).collect();
        picked.extend(states.first().copied());
        if states.len() > 1 {
            picked.extend(states.last().copied());
        }
    }
    picked
}

/// Render the figures and `report.html` into `dir` (next to the result files); returns the
/// page's path.
pub fn write(
    dir: &Path,
    run: RunInfo<'_>,
    summary: &[SummaryRow],
    vg: &[VgRow],
) -> Result<PathBuf, ReportError> {
    let mut figures = Vec::new();
    // Flutter against extension only when some variant has more than one state.
    if summary.len() > variants(summary).len() {
        let stem = "flutter_vs_extension";
        let fig = figures::render_to(&span_sweep_figure(run.name, summary), dir, stem)?;
        figures.push(ReportFigure::from_rendered(
            "Flutter speed against span extension",
            "(a) change from the baseline, (b) flutter speed; one line per aerodynamic variant.",
            &fig,
            stem,
        ));
    }
    for s in vg_states(summary) {
        let rows: Vec<&VgRow> = vg
            .iter()
            .filter(|r| r.variant == s.variant && r.p == s.p)
            .collect();
        let stem = format!("vg_{}_p{:03.0}", s.variant, 100.0 * s.p);
        let fig = figures::render_to(&vg_figure(s, &rows), dir, &stem)?;
        figures.push(ReportFigure::from_rendered(
            format!("V-g and V-ω: {}, p = {:.0} %", s.variant, 100.0 * s.p),
            "Damping ratio ζ and frequency of each tracked mode against airspeed; \
             × marks unconverged p-k points, the ring the flutter crossing.",
            &fig,
            &stem,
        ));
    }
    let page = ReportPage {
        title: format!("{}: flutter report", run.name),
        notes: run.notes(),
        tables: vec![summary_table(summary)],
        figures,
    };
    html::write_page(dir, &page)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(variant: &str, p: f64) -> SummaryRow {
        SummaryRow {
            variant: variant.into(),
            p,
            span_m: 13.5 * (1.0 + p),
            flutter_speed_m_s: Some(27.0 / (1.0 + p)),
            flutter_frequency_hz: Some(1.2),
            flutter_frequency_rad_s: Some(1.2 * std::f64::consts::TAU),
            flutter_k: Some(0.1),
            divergence_speed_m_s: None,
            critical_mode: Some("1T".into()),
            critical_mode_index: Some(1),
            change_from_baseline_pct: Some(change(p)),
            unconverged_points: 0,
            crossing_kind: None,
            crossing_mode: None,
            crossing_mode_index: None,
            crossing_speed_m_s: None,
            crossing_frequency_hz: None,
            is_flutter: false,
        }
    }

    fn change(p: f64) -> f64 {
        crate::results::summary::change_pct(27.0 / (1.0 + p), 27.0)
    }

    fn curve(variant: &str, p: f64) -> Vec<VgRow> {
        (0..2)
            .flat_map(|mode| {
                (1..=20).map(move |i| VgRow {
                    variant: variant.into(),
                    p,
                    mode,
                    speed_m_s: 2.0 * i as f64,
                    damping: 0.01 * (mode as f64 + 1.0) * (20.0 - i as f64),
                    frequency_rad_s: 5.0 * (mode as f64 + 1.0),
                    frequency_hz: 5.0 * (mode as f64 + 1.0) / std::f64::consts::TAU,
                    k: 0.1,
                    converged: true,
                })
            })
            .collect()
    }

    #[test]
    fn page_has_the_sweep_and_the_first_and_last_state_of_each_variant() {
        let ps = [0.0, 0.45, 0.9];
        let summary: Vec<SummaryRow> = ["qs", "th"]
            .iter()
            .flat_map(|v| ps.map(|p| state(v, p)))
            .collect();
        let picked: Vec<(&str, f64)> = vg_states(&summary)
            .iter()
            .map(|s| (s.variant.as_str(), s.p))
            .collect();
        assert_eq!(picked, [("qs", 0.0), ("qs", 0.9), ("th", 0.0), ("th", 0.9)]);

        let vg: Vec<VgRow> = summary
            .iter()
            .flat_map(|s| curve(&s.variant, s.p))
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let run = RunInfo {
            name: "sweep",
            description: Some("a <test> run"),
        };
        let path = write(dir.path(), run, &summary, &vg).unwrap();
        let html = std::fs::read_to_string(path).unwrap();
        assert!(html.contains("<h1>sweep: flutter report</h1>"));
        assert!(html.contains("<p>a &lt;test&gt; run</p>"));
        assert_eq!(html.matches("<svg").count(), 5);
        for stem in [
            "flutter_vs_extension",
            "vg_qs_p000",
            "vg_qs_p090",
            "vg_th_p090",
        ] {
            assert!(dir.path().join(format!("{stem}.svg")).is_file(), "{stem}");
            assert!(dir.path().join(format!("{stem}.png")).is_file(), "{stem}");
        }
    }
}
