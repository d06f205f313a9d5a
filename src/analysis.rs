//! The flutter stage of an analytical pipeline: every aerodynamic variant at every morph
//! state, solved by the p-k method (states in parallel), reduced to result rows.

use serde::Serialize;

use crate::flutter::{self, FlutterError, StateInput, StateResult};
use crate::model;
use crate::report::{self, SummaryRow, VgRow, html, plot};
use crate::spec::Spec;
use crate::structure::StructureError;

/// Errors of the flutter stage, naming the variant and state.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// The structural model of a state could not be built.
    #[error("variant `{variant}`, p = {p}: structure: {source}")]
    Structure {
        /// Variant name.
        variant: String,
        /// Span extension.
        p: f64,
        /// Cause.
        source: StructureError,
    },
    /// The p-k solution of a state failed.
    #[error("variant `{variant}`, p = {p}: flutter: {source}")]
    Flutter {
        /// Variant name.
        variant: String,
        /// Span extension.
        p: f64,
        /// Cause.
        source: FlutterError,
    },
}

/// One solved morph state.
#[derive(Debug, Clone, Serialize)]
pub struct SolvedState {
    /// Span extension fraction p.
    pub p: f64,
    /// Semi-span, m.
    pub span_m: f64,
    /// The p-k result.
    pub result: StateResult,
}

/// All states of one aerodynamic variant.
#[derive(Debug, Clone, Serialize)]
pub struct VariantResult {
    /// Variant name.
    pub variant: String,
    /// States in the order of the spec's morph range.
    pub states: Vec<SolvedState>,
}

/// Solve every variant at every morph state of the spec.
pub fn sweep(spec: &Spec) -> Result<Vec<VariantResult>, AnalysisError> {
    let ps = spec.extensions();
    let flight = model::flight(spec);
    let settings = model::solver_settings(spec);
    let threads = spec.flutter.threads.unwrap_or(0);
    // The structure does not depend on the variant: assemble each state once.
    let mut modals = Vec::with_capacity(ps.len());
    for &p in &ps {
        let m = model::modal_model(spec, p).map_err(|source| AnalysisError::Structure {
            variant: spec.aero[0].name.clone(),
            p,
            source,
        })?;
        modals.push(m);
    }
    let mut out = Vec::with_capacity(spec.aero.len());
    for a in &spec.aero {
        let aero = model::aero_settings(a);
        let inputs: Vec<StateInput> = modals
            .iter()
            .map(|m| StateInput {
                modal: m.clone(),
                aero: aero.clone(),
            })
            .collect();
        let results = flutter::solve_states(&inputs, &flight, &settings, threads);
        let mut states = Vec::with_capacity(ps.len());
        for (&p, r) in ps.iter().zip(results) {
            let result = r.map_err(|source| AnalysisError::Flutter {
                variant: a.name.clone(),
                p,
                source,
            })?;
            states.push(SolvedState {
                p,
                span_m: model::semi_span(spec, p),
                result,
            });
        }
        out.push(VariantResult {
            variant: a.name.clone(),
            states,
        });
    }
    Ok(out)
}

/// Rows of `flutter_summary.csv`; the baseline of each variant is its first state.
pub fn summary_rows(results: &[VariantResult]) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    for v in results {
        let base = v
            .states
            .first()
            .and_then(|s| s.result.flutter.map(|f| f.speed));
        for s in &v.states {
            let f = s.result.flutter;
            rows.push(SummaryRow {
                variant: v.variant.clone(),
                p: s.p,
                span_m: s.span_m,
                flutter_speed_m_s: f.map(|f| f.speed),
                flutter_frequency_hz: f.map(|f| f.frequency_rad_s / std::f64::consts::TAU),
                flutter_frequency_rad_s: f.map(|f| f.frequency_rad_s),
                flutter_k: f.map(|f| f.k),
                divergence_speed_m_s: s.result.divergence,
                critical_mode: f.map(|f| f.mode),
                change_from_baseline_pct: match (f, base) {
                    (Some(f), Some(b)) => Some(report::change_pct(f.speed, b)),
                    _ => None,
                },
                unconverged_points: s.result.unconverged,
            });
        }
    }
    rows
}

/// Rows of `vg.csv` (long form).
pub fn vg_rows(results: &[VariantResult]) -> Vec<VgRow> {
    let mut rows = Vec::new();
    for v in results {
        for s in &v.states {
            for pt in &s.result.points {
                rows.push(VgRow {
                    variant: v.variant.clone(),
                    p: s.p,
                    mode: pt.mode,
                    speed_m_s: pt.speed,
                    damping: pt.damping,
                    frequency_rad_s: pt.frequency_rad_s,
                    frequency_hz: pt.frequency_rad_s / std::f64::consts::TAU,
                    k: pt.k,
                    converged: pt.converged,
                });
            }
        }
    }
    rows
}

/// The machine-readable summary (`summary.json`).
#[derive(Debug, Serialize)]
pub struct Summary<'a> {
    /// Pipeline name.
    pub pipeline: &'a str,
    /// Program version that produced it.
    pub program_version: &'static str,
    /// The spec as resolved (defaults filled by the model where they apply).
    pub spec: &'a Spec,
    /// Per variant: the baseline and the per-state summary.
    pub variants: Vec<VariantSummary>,
}

/// Summary of one variant.
#[derive(Debug, Serialize)]
pub struct VariantSummary {
    /// Variant name.
    pub name: String,
    /// Flutter speed of the first state, m/s.
    pub baseline_flutter_speed_m_s: Option<f64>,
    /// In-vacuo natural frequencies of the first state, Hz.
    pub baseline_natural_frequencies_hz: Vec<f64>,
    /// Lift-curve slope of the first state, 1/rad.
    pub baseline_lift_slope: Option<f64>,
    /// One entry per state (the rows of `flutter_summary.csv`).
    pub states: Vec<SummaryRow>,
}

/// Paths of the written result files.
#[derive(Debug, Clone)]
pub struct Written {
    /// `flutter_summary.csv`.
    pub summary_csv: std::path::PathBuf,
    /// `vg.csv`.
    pub vg_csv: std::path::PathBuf,
    /// `summary.json`.
    pub summary_json: std::path::PathBuf,
}

/// Write `flutter_summary.csv`, `vg.csv` and `summary.json` into `results_dir`.
pub fn write(
    results_dir: &std::path::Path,
    spec: &Spec,
    results: &[VariantResult],
) -> Result<Written, report::ReportError> {
    let rows = summary_rows(results);
    let written = Written {
        summary_csv: results_dir.join("flutter_summary.csv"),
        vg_csv: results_dir.join("vg.csv"),
        summary_json: results_dir.join("summary.json"),
    };
    report::write_csv(&written.summary_csv, &rows)?;
    report::write_csv(&written.vg_csv, &vg_rows(results))?;
    let variants = results
        .iter()
        .map(|v| {
            let first = v.states.first().map(|s| &s.result);
            VariantSummary {
                name: v.variant.clone(),
                baseline_flutter_speed_m_s: first.and_then(|r| r.flutter.map(|f| f.speed)),
                baseline_natural_frequencies_hz: first
                    .map(|r| {
                        r.natural_frequencies_rad_s
                            .iter()
                            .map(|w| w / std::f64::consts::TAU)
                            .collect()
                    })
                    .unwrap_or_default(),
                baseline_lift_slope: first.map(|r| r.lift_slope),
                states: rows
                    .iter()
                    .filter(|r| r.variant == v.variant)
                    .cloned()
                    .collect(),
            }
        })
        .collect();
    let summary = Summary {
        pipeline: &spec.name,
        program_version: env!("CARGO_PKG_VERSION"),
        spec,
        variants,
    };
    report::write_json(&written.summary_json, &summary)?;
    Ok(written)
}

/// The V-g / V-f figure of one solved state.
pub fn vg_figure(variant: &str, s: &SolvedState) -> plot::VgPlot {
    let n_modes = s.result.natural_frequencies_rad_s.len();
    let modes = (0..n_modes)
        .map(|m| plot::ModeCurve {
            label: format!("mode {m}"),
            points: s
                .result
                .points
                .iter()
                .filter(|pt| pt.mode == m)
                .map(|pt| plot::VgPoint {
                    speed: pt.speed,
                    damping_pct: 100.0 * pt.damping,
                    freq_hz: pt.frequency_rad_s / std::f64::consts::TAU,
                    converged: pt.converged,
                })
                .collect(),
        })
        .collect();
    plot::VgPlot {
        title: format!(
            "{variant}: p = {:.0} %, semi-span {:.3} m",
            100.0 * s.p,
            s.span_m
        ),
        modes,
        flutter: s.result.flutter.map(|f| plot::FlutterPoint {
            speed: f.speed,
            freq_hz: f.frequency_rad_s / std::f64::consts::TAU,
        }),
        divergence_speed: s.result.divergence,
        frequency_unit: plot::FrequencyUnit::RadPerS,
    }
}

/// Flutter speed against span extension, one series per variant (the paper's Fig 4b).
pub fn span_sweep_figure(spec: &Spec, results: &[VariantResult]) -> plot::SpanSweepPlot {
    plot::SpanSweepPlot {
        title: format!("{}: flutter speed against span extension", spec.name),
        series: results
            .iter()
            .map(|v| plot::Series {
                label: v.variant.clone(),
                points: v
                    .states
                    .iter()
                    .map(|s| (100.0 * s.p, s.result.flutter.map(|f| f.speed)))
                    .collect(),
            })
            .collect(),
        references: Vec::new(),
    }
}

/// Render the figures and `report.html` next to the result files.
///
/// V-g plots are drawn for the first and the last state of each variant (the full
/// curves of every state are in `vg.csv`).
pub fn write_report(
    results_dir: &std::path::Path,
    spec: &Spec,
    results: &[VariantResult],
) -> Result<std::path::PathBuf, plot::PlotError> {
    let mut figures = Vec::new();
    if results.iter().any(|v| v.states.len() > 1) {
        let fig = plot::render_to(
            &span_sweep_figure(spec, results),
            results_dir,
            "flutter_vs_extension",
        )?;
        figures.push(html::ReportFigure::from_rendered(
            "Flutter speed against span extension",
            "(a) change from the baseline, (b) flutter speed; one line per aerodynamic variant.",
            &fig,
            "flutter_vs_extension",
        ));
    }
    for v in results {
        let mut picked: Vec<&SolvedState> = v.states.iter().take(1).collect();
        if v.states.len() > 1 {
            picked.extend(v.states.last());
        }
        for s in picked {
            let stem = format!("vg_{}_p{:03.0}", v.variant, 100.0 * s.p);
            let fig = plot::render_to(&vg_figure(&v.variant, s), results_dir, &stem)?;
            figures.push(html::ReportFigure::from_rendered(
                format!("V-g and V-ω: {}, p = {:.0} %", v.variant, 100.0 * s.p),
                "Damping ratio ζ and frequency of each tracked mode against airspeed; \
                 × marks unconverged p-k points, the ring the flutter crossing.",
                &fig,
                &stem,
            ));
        }
    }
    let rows = summary_rows(results);
    let opt = |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{x:.3}"));
    let table = html::Table {
        caption: Some("Flutter summary (all states: flutter_summary.csv)".into()),
        headers: [
            "variant",
            "p",
            "semi-span m",
            "V_F m/s",
            "f_F Hz",
            "V_div m/s",
            "ΔV_F %",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.variant.clone(),
                    format!("{:.2}", r.p),
                    format!("{:.3}", r.span_m),
                    opt(r.flutter_speed_m_s),
                    opt(r.flutter_frequency_hz),
                    opt(r.divergence_speed_m_s),
                    r.change_from_baseline_pct
                        .map_or("–".into(), |x| format!("{x:.2}")),
                ]
            })
            .collect(),
    };
    let page = html::ReportPage {
        title: format!("{}: flutter report", spec.name),
        notes: spec.description.iter().cloned().collect(),
        tables: vec![table],
        figures,
    };
    let path = results_dir.join("report.html");
    html::write_html(&path, &page)?;
    Ok(path)
}
