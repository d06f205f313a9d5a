//! The mesh convergence of a study that varies `cfd.mesh.refinement`: per group of cases that
//! differ only in the refinement, the three finest levels give, for C_L and the slope C_L/α
//! at the steady state (t = 0) and, when the cases ran the morph, at its end, the observed
//! order, the Richardson-extrapolated value and the grid convergence index of Celik et al.
//! (2008) ([`super::gci`]), written as `results/mesh_convergence.csv` and a table in the
//! study's report.
//!
//! Grid 1 is the finest, 3 the coarsest (Celik's numbering). The representative cell size is
//! h = (V/N)^(1/3) with V the background box's volume (the same at every level, so the ratios
//! are those of N^(-1/3)); N is the cell count checkMesh reported (`summary.json`), or, for a
//! backend without a mesh (the stub), the estimated cells of the unrefined mesh times f³.
//! y+ on the wing (average and maximum per grid) comes from the init stage's outputs.

use crate::cfd::foam::yplus::PatchYPlus;
use crate::physics::morph::Phase;
use crate::report::html::Table;
use crate::results::SlopeRow;

use super::combine::{Csv, cell, value_cell};
use super::gci::{self, GciError, GridStudy, GridValue};
use super::run::{CaseRun, StudyRun};

/// The varied path that makes a study a mesh study.
pub const PATH: &str = "cfd.mesh.refinement";
/// The combined file.
pub const FILE: &str = "mesh_convergence.csv";

/// Whether the study varies the mesh refinement.
pub fn applies(study: &StudyRun) -> bool {
    study.paths.iter().any(|p| p == PATH)
}

/// Which state of the run a quantity is taken at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// The steady state at t = 0.
    Initial,
    /// The end of the morph.
    MorphEnd,
}

impl State {
    fn name(self) -> &'static str {
        match self {
            State::Initial => "initial",
            State::MorphEnd => "morph_end",
        }
    }
}

/// One grid of a group: its case, refinement, cells and size.
#[derive(Debug, Clone)]
struct Grid {
    case: usize,
    refinement: f64,
    cells: f64,
    h_m: f64,
    /// y+ on the wing at the end of the steady initialisation (OpenFOAM runs).
    y_plus: Option<PatchYPlus>,
    /// The wing's faces over a plain surface at its level, minus 1 (OpenFOAM runs).
    surface_excess: Option<f64>,
}

/// One quantity at one state on the three grids of a group, and its study.
#[derive(Debug, Clone)]
pub struct ConvergenceRow {
    /// The other varied values of the group (`alpha_deg=4`; empty when only the mesh varies).
    pub group: String,
    /// Where in the run.
    pub state: State,
    /// The evaluation time, s.
    pub time_s: f64,
    /// `cl` or `slope_per_rad`.
    pub quantity: &'static str,
    /// Case ids, fine to coarse.
    pub cases: [String; 3],
    /// Refinement levels, fine to coarse.
    pub refinement: [f64; 3],
    /// Cell counts N, fine to coarse.
    pub cells: [f64; 3],
    /// Representative cell sizes h = (V/N)^(1/3), m.
    pub h_m: [f64; 3],
    /// The quantity φ, fine to coarse.
    pub values: [f64; 3],
    /// The three-grid study, or why there is none.
    pub study: Result<GridStudy, GciError>,
    /// y+ on the wing of each grid (steady state), fine to coarse, when the run reported it.
    pub y_plus: [Option<PatchYPlus>; 3],
    /// The wing's faces over a plain surface at each grid's level, minus 1, fine to coarse.
    pub surface_excess: [Option<f64>; 3],
}

/// The rows of every group with at least three finished levels.
pub fn rows(study: &StudyRun, slopes: &[Option<&[SlopeRow]>]) -> Vec<ConvergenceRow> {
    let mut out = Vec::new();
    for (group, members) in groups(study, slopes) {
        let Some(grids) = finest_three(study, &members) else {
            continue;
        };
        let duration = study.cases[grids[0].case]
            .pipeline
            .setup()
            .cfd
            .as_ref()
            .map(|c| c.inputs.morph.duration);
        for state in [State::Initial, State::MorphEnd] {
            let at: Option<Vec<&SlopeRow>> = grids
                .iter()
                .map(|g| slopes[g.case].and_then(|s| pick(s, state, duration)))
                .collect();
            let Some(at) = at else { continue };
            let cl = [at[0].cl, at[1].cl, at[2].cl];
            let slope = [
                at[0].slope_per_rad,
                at[1].slope_per_rad,
                at[2].slope_per_rad,
            ];
            for (quantity, values) in [("cl", cl), ("slope_per_rad", slope)] {
                out.push(row(
                    study,
                    &group,
                    state,
                    at[0].time_s,
                    quantity,
                    &grids,
                    values,
                ));
            }
        }
    }
    out
}

/// The row of one quantity on three grids.
fn row(
    study: &StudyRun,
    group: &str,
    state: State,
    time_s: f64,
    quantity: &'static str,
    grids: &[Grid; 3],
    values: [f64; 3],
) -> ConvergenceRow {
    let g = |i: usize| GridValue {
        cells: grids[i].cells,
        value: values[i],
    };
    ConvergenceRow {
        group: group.to_string(),
        state,
        time_s,
        quantity,
        cases: grids.each_ref().map(|g| study.cases[g.case].id.clone()),
        refinement: grids.each_ref().map(|g| g.refinement),
        cells: grids.each_ref().map(|g| g.cells),
        h_m: grids.each_ref().map(|g| g.h_m),
        values,
        study: gci::three_grids(g(0), g(1), g(2), 3),
        y_plus: grids.each_ref().map(|g| g.y_plus.clone()),
        surface_excess: grids.each_ref().map(|g| g.surface_excess),
    }
}

/// The slope row of `state`: the t = 0 row, or the one at the end of the morph.
fn pick(rows: &[SlopeRow], state: State, duration: Option<f64>) -> Option<&SlopeRow> {
    match state {
        State::Initial => rows.iter().find(|r| r.phase == Phase::Initial),
        State::MorphEnd => {
            let d = duration?;
            rows.iter()
                .find(|r| r.phase == Phase::Morph && (r.time_s - d).abs() <= 1e-9 * d.max(1.0))
        }
    }
}

/// Cases with results grouped by their other varied values, in order of first appearance.
fn groups(study: &StudyRun, slopes: &[Option<&[SlopeRow]>]) -> Vec<(String, Vec<usize>)> {
    let mut out: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, c) in study.cases.iter().enumerate() {
        if slopes[i].is_none() {
            continue;
        }
        let key = c
            .values
            .iter()
            .filter(|(p, _)| p != PATH)
            .map(|(p, v)| format!("{p}={}", value_cell(v)))
            .collect::<Vec<_>>()
            .join(" ");
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some((_, members)) => members.push(i),
            None => out.push((key, vec![i])),
        }
    }
    out
}

/// The three finest grids of a group, fine to coarse (None with fewer than three, or when a
/// grid's cells are unknown).
fn finest_three(study: &StudyRun, members: &[usize]) -> Option<[Grid; 3]> {
    let mut grids: Vec<Grid> = members
        .iter()
        .map(|&i| grid(&study.cases[i], i))
        .collect::<Option<_>>()?;
    grids.sort_by(|a, b| b.refinement.total_cmp(&a.refinement));
    grids.truncate(3);
    grids.try_into().ok()
}

/// A case's grid: its refinement, its cells and its cell size.
fn grid(case: &CaseRun, index: usize) -> Option<Grid> {
    let cfd = case.pipeline.setup().cfd.as_ref()?;
    let refinement = cfd.inputs.mesh.refinement;
    let cells = checked_cells(case).or_else(|| {
        let mut unrefined = cfd.clone();
        unrefined.case.mesh.refinement = 1.0;
        let n1 = crate::pipeline::setup::estimate::cell_count(&unrefined)?;
        Some(n1 * crate::cfd::foam::refinement_factor(refinement).powi(3))
    })?;
    let d = crate::cfd::foam::case::domain(&cfd.case).ok()?;
    let volume: f64 = (0..3).map(|k| d.hi[k] - d.lo[k]).product();
    let manifest = crate::engine::Manifest::load(case.pipeline.work()).ok();
    Some(Grid {
        case: index,
        refinement,
        cells,
        h_m: (volume / cells).cbrt(),
        y_plus: manifest.as_ref().and_then(wing_y_plus),
        surface_excess: manifest.as_ref().and_then(|m| surface_excess(case, m)),
    })
}

/// The wing's faces over those of a plain surface at its level, minus 1: the wing's two sides
/// at semi-span S0 and mean chord c̄, 2·S0·c̄/h_s², with the surface cell h_s = cell_size/f/2^L.
/// What is beyond comes from the leading- and trailing-edge refinement, so a level whose
/// excess is far below the others' has lost it.
fn surface_excess(case: &CaseRun, manifest: &crate::engine::Manifest) -> Option<f64> {
    let cfd = case.pipeline.setup().cfd.as_ref()?;
    let out: crate::pipeline::stages::MeshOutput =
        serde_json::from_value(manifest.stages.get("mesh")?.outputs.clone()).ok()?;
    let mesh = &cfd.case.mesh;
    let h_s = mesh.cell_size / mesh.factor() / 2f64.powi(mesh.surface_level as i32);
    let plain = 2.0 * cfd.case.geometry.span * cfd.inputs.mean_chord() / (h_s * h_s);
    Some(out.wing_faces? as f64 / plain - 1.0)
}

/// A grid whose wing has less than half the largest excess of faces over a plain surface
/// (fine to coarse; when that largest excess is at least 10 %): its edge refinement did not
/// take hold, so the grids are not geometrically similar, which Celik's procedure assumes.
/// The note, if any.
fn dissimilar_surfaces(excess: &[Option<f64>; 3]) -> Option<String> {
    let known: Vec<f64> = excess.iter().flatten().copied().collect();
    let most = known.iter().copied().fold(f64::NAN, f64::max);
    // Without edge refinement beyond the surface level (feature level ≤ surface level) every
    // grid has about a plain surface, and there is nothing to compare.
    if known.len() < 3 || most.is_nan() || most < 0.1 {
        return None;
    }
    let (i, low) = excess
        .iter()
        .enumerate()
        .filter_map(|(i, e)| e.map(|e| (i, e)))
        .find(|&(_, e)| e < 0.5 * most)?;
    let others: Vec<String> = known
        .iter()
        .enumerate()
        .filter(|&(k, _)| k != i)
        .map(|(_, e)| format!("{:.0} %", 100.0 * e))
        .collect();
    Some(format!(
        "grid {}'s wing has {:.0} % more faces than a plain surface at its level, the others {}: \
         its edge refinement did not take hold, so the grids are not geometrically similar \
         (the procedure assumes they are)",
        i + 1,
        100.0 * low,
        others.join(" and ")
    ))
}

/// y+ on the wing from the case's init stage (its outputs in the manifest).
fn wing_y_plus(manifest: &crate::engine::Manifest) -> Option<PatchYPlus> {
    let init = manifest.stages.get("init")?;
    let out: crate::pipeline::stages::SolveOutput =
        serde_json::from_value(init.outputs.clone()).ok()?;
    out.y_plus?
        .into_iter()
        .find(|p| p.patch == crate::cfd::foam::case::WING)
}

/// The cells checkMesh reported for the case's mesh (its `summary.json` provenance).
fn checked_cells(case: &CaseRun) -> Option<f64> {
    let path = case
        .pipeline
        .work()
        .join("results")
        .join(crate::results::Summary::<()>::FILE);
    let summary: crate::results::Summary = crate::results::read_json(&path).ok()?;
    summary.provenance?.mesh_cells.map(|n| n as f64)
}

/// The columns of `mesh_convergence.csv`.
const HEADERS: &[&str] = &[
    "group",
    "state",
    "time_s",
    "quantity",
    "case_1",
    "case_2",
    "case_3",
    "refinement_1",
    "refinement_2",
    "refinement_3",
    "cells_1",
    "cells_2",
    "cells_3",
    "h_1_m",
    "h_2_m",
    "h_3_m",
    "value_1",
    "value_2",
    "value_3",
    "r21",
    "r32",
    "convergence",
    "order",
    "extrapolated",
    "approximate_error_21",
    "extrapolated_error_21",
    "gci_fine_21",
    "deviation_1_pct",
    "deviation_2_pct",
    "deviation_3_pct",
    "y_plus_average_1",
    "y_plus_average_2",
    "y_plus_average_3",
    "y_plus_max_1",
    "y_plus_max_2",
    "y_plus_max_3",
    "note",
];

/// The convergence type's word.
fn convergence_word(s: &Result<GridStudy, GciError>) -> &'static str {
    match s {
        Ok(g) => match g.convergence {
            gci::Convergence::Monotonic => "monotonic",
            gci::Convergence::Oscillatory => "oscillatory",
            gci::Convergence::MonotonicDivergence => "monotonic_divergence",
            gci::Convergence::OscillatoryDivergence => "oscillatory_divergence",
        },
        Err(_) => "undefined",
    }
}

/// The study's numbers when the grids converge (a diverging study has no meaningful order).
fn converged(s: &Result<GridStudy, GciError>) -> Option<&GridStudy> {
    s.as_ref().ok().filter(|g| g.convergence.converges())
}

/// 100 (φ_i − φ_ext)/φ_ext of each grid.
fn deviations(r: &ConvergenceRow) -> [Option<f64>; 3] {
    let ext = converged(&r.study).map(|g| g.extrapolated);
    r.values.map(|v| ext.map(|e| 100.0 * (v - e) / e))
}

fn note(r: &ConvergenceRow) -> String {
    let study = match &r.study {
        Err(e) => Some(e.to_string()),
        Ok(g) if !g.convergence.converges() => {
            Some("the differences grow with refinement: no extrapolation".into())
        }
        Ok(_) => None,
    };
    [study, dissimilar_surfaces(&r.surface_excess)]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join("; ")
}

/// `mesh_convergence.csv`.
pub(super) fn table(rows: &[ConvergenceRow]) -> Csv {
    let body = rows
        .iter()
        .map(|r| {
            let g = converged(&r.study);
            let ratios = r.study.as_ref().ok();
            let mut row = vec![
                r.group.clone(),
                r.state.name().into(),
                cell(Some(r.time_s)),
                r.quantity.into(),
            ];
            row.extend(r.cases.iter().cloned());
            for a in [&r.refinement, &r.cells, &r.h_m, &r.values] {
                row.extend(a.iter().map(|&v| cell(Some(v))));
            }
            row.extend([
                cell(ratios.map(|s| s.r21)),
                cell(ratios.map(|s| s.r32)),
                convergence_word(&r.study).into(),
                cell(g.map(|s| s.order)),
                cell(g.map(|s| s.extrapolated)),
                cell(g.map(|s| s.approximate_error)),
                cell(g.map(|s| s.extrapolated_error)),
                cell(g.map(|s| s.gci_fine)),
            ]);
            row.extend(deviations(r).map(cell));
            row.extend(
                r.y_plus
                    .each_ref()
                    .map(|y| cell(y.as_ref().map(|y| y.average))),
            );
            row.extend(r.y_plus.each_ref().map(|y| cell(y.as_ref().map(|y| y.max))));
            row.push(note(r));
            row
        })
        .collect();
    Csv {
        headers: HEADERS.iter().map(|h| h.to_string()).collect(),
        rows: body,
    }
}

/// Five significant digits (empty when absent).
fn short(v: Option<f64>) -> String {
    let Some(x) = v.filter(|x| x.is_finite()) else {
        return String::new();
    };
    let magnitude = if x == 0.0 {
        0
    } else {
        x.abs().log10().floor() as i32
    };
    let decimals = (4 - magnitude).max(0) as usize;
    format!("{x:.decimals$}")
}

/// A percentage with two decimals (empty when absent).
fn pct(v: Option<f64>) -> String {
    v.map_or_else(String::new, |x| format!("{x:.2} %"))
}

/// `a / b / c` of the wing's average y+ (empty when no grid reported it).
fn y_plus_cell(y: &[Option<PatchYPlus>; 3]) -> String {
    if y.iter().all(Option::is_none) {
        return String::new();
    }
    y.each_ref()
        .map(|y| {
            y.as_ref()
                .map_or_else(|| "–".to_string(), |y| format!("{:.0}", y.average))
        })
        .join(" / ")
}

/// The report's table: one line per group, state and quantity.
pub fn report_table(rows: &[ConvergenceRow]) -> Table {
    let headers = [
        "group",
        "state",
        "quantity",
        "N1 / N2 / N3",
        "φ1 / φ2 / φ3",
        "r21 / r32",
        "type",
        "p",
        "φ_ext",
        "e_a21",
        "e_ext21",
        "GCI_fine21",
        "φ3 vs φ_ext",
        "wing y+ (average)",
    ];
    let body = rows
        .iter()
        .map(|r| {
            let g = converged(&r.study);
            let ratios = r.study.as_ref().ok();
            let n = r.cells.map(|c| format!("{c:.0}")).join(" / ");
            let v = r.values.map(|x| short(Some(x))).join(" / ");
            let ratio = ratios.map_or_else(String::new, |s| format!("{:.3} / {:.3}", s.r21, s.r32));
            vec![
                r.group.clone(),
                r.state.name().into(),
                r.quantity.into(),
                n,
                v,
                ratio,
                convergence_word(&r.study).replace('_', " "),
                g.map_or_else(String::new, |s| format!("{:.2}", s.order)),
                short(g.map(|s| s.extrapolated)),
                pct(g.map(|s| 100.0 * s.approximate_error)),
                pct(g.map(|s| 100.0 * s.extrapolated_error)),
                pct(g.map(|s| 100.0 * s.gci_fine)),
                pct(deviations(r)[2]),
                y_plus_cell(&r.y_plus),
            ]
        })
        .collect();
    Table {
        caption: Some(
            "Mesh convergence (Celik et al. 2008; grid 1 the finest, 3 the coarsest; h = (V/N)^(1/3))"
                .into(),
        ),
        headers: headers.iter().map(|h| h.to_string()).collect(),
        rows: body,
        source: Some(FILE.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::dissimilar_surfaces;

    #[test]
    fn a_grid_without_its_edge_refinement_is_named() {
        // The paper case's levels 4, 3, 2 (2026-12-22): 38 %, 40 % and 8 % more wing faces
        // than a plain surface.
        let note = dissimilar_surfaces(&[Some(0.38), Some(0.40), Some(0.08)]).unwrap();
        assert!(
            note.starts_with("grid 3's wing has 8 % more faces"),
            "{note}"
        );
        assert!(note.contains("38 % and 40 %"), "{note}");
        assert_eq!(
            dissimilar_surfaces(&[Some(0.38), Some(0.40), Some(0.54)]),
            None
        );
        assert_eq!(dissimilar_surfaces(&[Some(0.38), None, Some(0.08)]), None);
        // The smoke mesh (no edge refinement beyond its surface level): 0.2 %.
        assert_eq!(
            dissimilar_surfaces(&[Some(0.002), Some(0.003), Some(0.0)]),
            None
        );
    }
}
