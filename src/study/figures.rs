//! The study's figures: flutter speed and lift against time, a curve per case (the legend
//! gives the varied values with their units), the ΔC_L/Δα flutter speeds of the alpha pairs,
//! and each case's key numbers against each varied parameter.

use serde_json::Value;

use crate::report::figures::{Series, XyPlot};
use crate::results::FlutterTimeRow;

use super::combine::{CaseView, FigureSpec, PairView, key_numbers, key_stem, series};
use super::run::StudyRun;

/// Every figure, in report order (rendered by [`super::combine::render_all`]).
pub(super) fn specs(
    study: &StudyRun,
    cases: &[CaseView<'_>],
    pairs: &[PairView<'_>],
) -> Vec<FigureSpec> {
    let mut out = Vec::new();
    if cases.iter().all(Option::is_none) {
        return out;
    }
    let mut flutter = time_series(study, cases, |r| r.flutter_speed_cfd_m_s);
    for &(low, high, rows) in pairs {
        let label = format!(
            "ΔC_L/Δα: {} & {}",
            case_label(study, low),
            alpha_label(study, high)
        );
        flutter.push(series(
            label,
            rows_of_first_variant(rows).map(|r| (r.time_s, r.flutter_speed_cfd_m_s)),
        ));
    }
    let fig = XyPlot {
        title: "Flutter speed against time, a curve per case".into(),
        x_label: "time (s)".into(),
        y_label: "flutter speed V_F (m/s)".into(),
        series: flutter,
    };
    out.push(FigureSpec::new(
        "flutter_vs_time",
        "Flutter speed against time",
        "Flutter speed with each case's CFD lift-curve slope (and with the pairs' ΔC_L/Δα) during and after the morph.",
        fig,
    ));
    let fig = XyPlot {
        title: "Lift against time, a curve per case".into(),
        x_label: "time (s)".into(),
        y_label: "lift (N)".into(),
        series: time_series(study, cases, |r| Some(r.lift_n)),
    };
    out.push(FigureSpec::new(
        "lift_vs_time",
        "Lift against time",
        "CFD lift of the semi-wing.",
        fig,
    ));
    for (k, path) in study.paths.iter().enumerate() {
        if let Some(fig) = key_plot(study, cases, k) {
            out.push(FigureSpec::new(
                &key_stem(path),
                &format!("Key numbers against {path}"),
                "Lowest flutter speed during the morph and settled flutter speed (first aerodynamic variant, CFD slope).",
                fig,
            ));
        }
    }
    out
}

/// A curve per case (and variant, when there are several) of `y` against time.
fn time_series(
    study: &StudyRun,
    cases: &[CaseView<'_>],
    y: impl Fn(&FlutterTimeRow) -> Option<f64>,
) -> Vec<Series> {
    let mut out = Vec::new();
    for (i, rows) in cases.iter().enumerate() {
        let Some(rows) = rows else { continue };
        let variants = distinct(rows.iter().map(|r| r.variant.as_str()));
        for v in &variants {
            let mut label = case_label(study, i);
            if variants.len() > 1 {
                label.push_str(&format!(" · {v}"));
            }
            let pts = rows
                .iter()
                .filter(|r| r.variant == *v)
                .map(|r| (r.time_s, y(r)));
            out.push(series(label, pts));
        }
    }
    out
}

/// The rows of the first variant.
fn rows_of_first_variant(rows: &[FlutterTimeRow]) -> impl Iterator<Item = &FlutterTimeRow> {
    let first = rows.first().map(|r| r.variant.clone()).unwrap_or_default();
    rows.iter().filter(move |r| r.variant == first)
}

/// Key numbers against the `k`-th varied path (numeric values only): a curve per metric and
/// per combination of the other varied values.
fn key_plot(study: &StudyRun, cases: &[CaseView<'_>], k: usize) -> Option<XyPlot> {
    let x = |i: usize| study.cases[i].values[k].1.as_f64();
    if study.cases.iter().enumerate().any(|(i, _)| x(i).is_none()) {
        return None;
    }
    let others = |i: usize| -> Vec<&Value> {
        let vals = &study.cases[i].values;
        vals.iter()
            .enumerate()
            .filter(|(j, _)| *j != k)
            .map(|(_, (_, v))| v)
            .collect()
    };
    let groups = distinct((0..study.cases.len()).map(others));
    let mut series_out = Vec::new();
    for g in &groups {
        let mut members: Vec<usize> = (0..study.cases.len())
            .filter(|&i| others(i) == *g)
            .collect();
        members.sort_by(|&a, &b| x(a).unwrap_or(0.0).total_cmp(&x(b).unwrap_or(0.0)));
        let rest = group_label(study, k, members[0]);
        for (metric, pick) in [("lowest in morph", 0), ("settled", 1)] {
            let pts = members.iter().filter_map(|&i| {
                let rows = cases[i]?;
                let v = rows.first()?.variant.clone();
                let (lo, settled) = key_numbers(rows, &v);
                Some((x(i)?, if pick == 0 { lo } else { settled }))
            });
            let label = if rest.is_empty() {
                metric.to_string()
            } else {
                format!("{metric}, {rest}")
            };
            series_out.push(series(label, pts));
        }
    }
    let (name, unit) = label_and_unit(&study.paths[k]);
    Some(XyPlot {
        title: format!("Flutter speed against {name}"),
        x_label: if unit.is_empty() {
            name
        } else {
            format!("{name} ({unit})")
        },
        y_label: "flutter speed V_F (m/s)".into(),
        series: series_out,
    })
}

/// Distinct items in order of first appearance.
pub(super) fn distinct<T: PartialEq>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for x in items {
        if !out.contains(&x) {
            out.push(x);
        }
    }
    out
}

/// `duration 0.4 s, alpha_deg 2°`: the case's varied values with their units.
pub fn case_label(study: &StudyRun, i: usize) -> String {
    study.cases[i]
        .values
        .iter()
        .map(|(p, v)| value_with_unit(p, v))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The varied values of case `i` except the `k`-th.
pub(super) fn group_label(study: &StudyRun, k: usize, i: usize) -> String {
    study.cases[i]
        .values
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != k)
        .map(|(_, (p, v))| value_with_unit(p, v))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The angle of case `i`, for a pair's label.
fn alpha_label(study: &StudyRun, i: usize) -> String {
    study.cases[i]
        .values
        .iter()
        .find(|(p, _)| p == crate::spec::study::ALPHA_PATH)
        .map_or_else(String::new, |(p, v)| value_with_unit(p, v))
}

fn value_with_unit(path: &str, v: &Value) -> String {
    let (name, unit) = label_and_unit(path);
    let v = super::combine::value_cell(v);
    match unit {
        "" => format!("{name} {v}"),
        "°" => format!("{name} {v}°"),
        u => format!("{name} {v} {u}"),
    }
}

/// The last segment of a path and the unit its name implies.
pub(super) fn label_and_unit(path: &str) -> (String, &'static str) {
    let name = path.rsplit('.').next().unwrap_or(path).to_string();
    let unit = if name.ends_with("_deg") {
        "°"
    } else if [
        "duration",
        "settle",
        "time_step",
        "write_interval",
        "window",
    ]
    .contains(&name.as_str())
    {
        "s"
    } else if name.contains("speed") {
        "m/s"
    } else if name.contains("span") || name.contains("chord") {
        "m"
    } else if name.contains("density") {
        "kg/m³"
    } else if name == "ei" || name == "gj" {
        "N·m²"
    } else {
        ""
    };
    (name, unit)
}
