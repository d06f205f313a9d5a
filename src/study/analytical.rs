//! Key numbers of a study's analytical cases (no CFD section: `flutter_summary.csv` only): per
//! aerodynamic variant the lowest flutter speed over the case's morph states, its frequency,
//! and the lowest divergence speed; as columns of `cases.csv` and as a figure against each
//! numeric varied path.

use std::path::Path;

use crate::report::figures::XyPlot;
use crate::results::SummaryRow;

use super::combine::{CombineError, Csv, cell, series};
use super::figures::{distinct, group_label, label_and_unit};
use super::run::{CaseStatus, StudyRun};

/// A finished analytical case's summary rows (none for a CFD case or one not done).
pub(super) fn read(
    work: &Path,
    status: &CaseStatus,
) -> Result<Option<Vec<SummaryRow>>, CombineError> {
    let dir = work.join("results");
    if *status != CaseStatus::Done
        || dir.join("flutter_vs_time.csv").exists()
        || !dir.join("flutter_summary.csv").exists()
    {
        return Ok(None);
    }
    Ok(Some(crate::results::read_rows(&dir)?))
}

/// One variant's key numbers: the lowest flutter speed over the states (m/s), the flutter
/// frequency there (Hz), the lowest divergence speed (m/s).
pub(super) fn keys(rows: &[SummaryRow], variant: &str) -> [Option<f64>; 3] {
    let mine = rows.iter().filter(|r| r.variant == variant);
    let lowest = mine
        .clone()
        .filter(|r| r.flutter_speed_m_s.is_some())
        .min_by(|a, b| speed(a).total_cmp(&speed(b)));
    let divergence = mine
        .filter_map(|r| r.divergence_speed_m_s)
        .min_by(f64::total_cmp);
    [
        lowest.and_then(|r| r.flutter_speed_m_s),
        lowest.and_then(|r| r.flutter_frequency_hz),
        divergence,
    ]
}

/// The flutter speed of the variant's last (most extended) state.
pub(super) fn last_state_speed(rows: &[SummaryRow], variant: &str) -> Option<f64> {
    rows.iter()
        .filter(|r| r.variant == variant)
        .max_by(|a, b| a.p.total_cmp(&b.p))
        .and_then(|r| r.flutter_speed_m_s)
}

/// A row's flutter speed, +∞ without one (for ordering).
fn speed(r: &SummaryRow) -> f64 {
    r.flutter_speed_m_s.unwrap_or(f64::INFINITY)
}

/// The variants of the analytical cases, in order of first appearance.
pub(super) fn variants(summaries: &[Option<Vec<SummaryRow>>]) -> Vec<String> {
    distinct(
        summaries
            .iter()
            .flatten()
            .flatten()
            .map(|r| r.variant.clone()),
    )
}

/// Append the analytical key-number columns to the cases table (rows in case order).
pub(super) fn add_columns(table: &mut Csv, summaries: &[Option<Vec<SummaryRow>>]) {
    let variants = variants(summaries);
    for v in &variants {
        for name in [
            "lowest_flutter_speed_m_s",
            "flutter_frequency_hz",
            "lowest_divergence_speed_m_s",
        ] {
            table.headers.push(format!("{v}.{name}"));
        }
    }
    for (row, s) in table.rows.iter_mut().zip(summaries) {
        for v in &variants {
            let k = s.as_deref().map_or([None; 3], |rows| keys(rows, v));
            row.extend(k.map(cell));
        }
    }
}

/// The lowest flutter and divergence speeds (first variant) against the `k`-th varied path,
/// a curve per metric and per combination of the other varied values; none when a value of
/// the path is not a number or no case is analytical.
pub(super) fn key_plot(
    study: &StudyRun,
    summaries: &[Option<Vec<SummaryRow>>],
    k: usize,
) -> Option<XyPlot> {
    let variant = variants(summaries).into_iter().next()?;
    let x = |i: usize| study.cases[i].values[k].1.as_f64();
    if (0..study.cases.len()).any(|i| x(i).is_none()) {
        return None;
    }
    let groups = distinct((0..study.cases.len()).map(|i| group_label(study, k, i)));
    let mut out = Vec::new();
    for g in &groups {
        let mut members: Vec<usize> = (0..study.cases.len())
            .filter(|&i| group_label(study, k, i) == *g)
            .collect();
        members.sort_by(|&a, &b| x(a).unwrap_or(0.0).total_cmp(&x(b).unwrap_or(0.0)));
        for (metric, pick) in [("flutter", 0), ("divergence", 2)] {
            let pts = members.iter().filter_map(|&i| {
                let rows = summaries[i].as_deref()?;
                Some((x(i)?, keys(rows, &variant)[pick]))
            });
            let label = if g.is_empty() {
                metric.to_string()
            } else {
                format!("{metric}, {g}")
            };
            out.push(series(label, pts));
        }
    }
    let (name, unit) = label_and_unit(&study.paths[k]);
    Some(XyPlot {
        title: format!("Lowest flutter and divergence speeds against {name} ({variant})"),
        x_label: if unit.is_empty() {
            name
        } else {
            format!("{name} ({unit})")
        },
        y_label: "speed (m/s)".into(),
        series: out,
    })
}
