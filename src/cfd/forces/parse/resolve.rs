//! What the caller keeps from each row ([`Request`]), resolved against a file's header into
//! a [`Plan`]: for each output, the columns to take or sum, and which fields to convert.

use std::path::Path;

use serde::Serialize;

use super::columns::{Column, Component, Quantity};
use super::header::Header;
use crate::cfd::forces::ForceError;

/// What the caller keeps: which columns of each row, and the rows up to which time (memory is
/// bounded by these).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Request {
    /// Keep the total force as `Fx Fy Fz` (N).
    pub force: bool,
    /// Keep the total moment as `Mx My Mz` (N·m).
    pub moment: bool,
    /// Keep these coefficient columns by header name (e.g. `Cl`, `Cd`).
    pub coefficients: Vec<String>,
    /// Last time needed, s: a file is read up to its first row after it (that row and the
    /// rest of the file are neither stored nor read; a row within a relative 1e-9 above it,
    /// the round-off of a sum such as duration + settle, still counts). `None`: every row.
    pub until: Option<f64>,
    /// Most rows a file may hand on (up to `until`); one more is an error. `None`: no limit.
    pub row_limit: Option<usize>,
}

impl Request {
    /// Total force only.
    pub fn force() -> Self {
        Request {
            force: true,
            ..Default::default()
        }
    }

    /// Names of the output columns, in order.
    pub fn output_names(&self) -> Vec<String> {
        let mut v = Vec::new();
        if self.force {
            v.extend(["Fx", "Fy", "Fz"].map(String::from));
        }
        if self.moment {
            v.extend(["Mx", "My", "Mz"].map(String::from));
        }
        v.extend(self.coefficients.iter().cloned());
        v
    }
}

/// Resolved plan: for each output column, the input columns (indices after time) to sum,
/// and which fields (0 = time) are converted.
#[derive(Debug, Clone)]
pub(super) struct Plan {
    pub(super) sums: Vec<Vec<usize>>,
    /// `needed[f]`: field f is converted to f64; the others are only checked to look numeric.
    pub(super) needed: Vec<bool>,
}

/// Map the request onto header columns (by name). Total = the `total` column where the file
/// has one, else the sum of pressure, viscous and porous parts.
pub(super) fn resolve(h: &Header, req: &Request, path: &Path) -> Result<Plan, ForceError> {
    let missing = |wanted: String| ForceError::MissingColumn {
        path: path.to_path_buf(),
        line: h.line,
        wanted,
        available: h
            .columns
            .iter()
            .map(Column::name)
            .collect::<Vec<_>>()
            .join(" "),
    };
    let mut sums = Vec::new();
    for (wanted, q, label) in [
        (req.force, Quantity::Force, "force"),
        (req.moment, Quantity::Moment, "moment"),
    ] {
        if !wanted {
            continue;
        }
        for axis in 0..3 {
            let idx = total_of(h, q, axis);
            if idx.is_empty() {
                return Err(missing(format!(
                    "the total {label} (total or pressure/viscous parts)"
                )));
            }
            sums.push(idx);
        }
    }
    for name in &req.coefficients {
        match h
            .columns
            .iter()
            .position(|c| matches!(c, Column::Scalar(s) if s == name))
        {
            Some(i) => sums.push(vec![i]),
            None => return Err(missing(format!("coefficient `{name}`"))),
        }
    }
    let mut needed = vec![false; h.columns.len() + 1];
    needed[0] = true;
    for s in &sums {
        for &i in s {
            needed[i + 1] = true;
        }
    }
    Ok(Plan { sums, needed })
}

/// The columns that make up the total of quantity `q` along `axis`: its `total` column, else
/// its pressure, viscous and porous parts (empty when the header has neither).
fn total_of(h: &Header, q: Quantity, axis: usize) -> Vec<usize> {
    let find = |pred: &dyn Fn(&Component) -> bool| -> Vec<usize> {
        h.columns
            .iter()
            .enumerate()
            .filter_map(|(i, c)| match c {
                Column::Vector {
                    quantity,
                    component,
                    axis: a,
                } if *quantity == q && *a == axis && pred(component) => Some(i),
                _ => None,
            })
            .collect()
    };
    let idx = find(&|c| *c == Component::Total);
    if !idx.is_empty() {
        return idx;
    }
    find(&|c| {
        matches!(
            c,
            Component::Pressure | Component::Viscous | Component::Porous
        )
    })
}
