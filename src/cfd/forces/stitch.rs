//! Stitching restart segments into one history.
//!
//! Segments of `postProcessing/<fo>/`: every numeric `<time>/` directory (sorted by value),
//! and in each, `<stem>.dat` then every `<stem>_<t>.dat` sibling (sorted by `t`; ESI and
//! Foundation ≤ v8 write these when the plain file already exists). Later segments in that
//! order are newer: when segment k starts at time t_k, every kept row with t ≥ t_k is dropped
//! (the newer run recomputed it), which also removes the rows a killed run wrote after its
//! last field write. Truncation happens while reading, so memory holds only kept rows, and
//! each file is read only up to the request's `until`.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::parse::{Dialect, Request, parse_reader};
use super::tree::{Tree, time_dirs};
use super::{ForceError, Warning};

/// One restart segment (one file) and what was kept from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Segment {
    /// Position in the stitching order (0 = oldest).
    pub index: usize,
    /// The file.
    pub path: PathBuf,
    /// Start-time directory it lives in, s.
    pub dir_time: f64,
    /// The `_<t>` suffix of the file name, if any.
    pub suffix: Option<f64>,
    /// Detected layout (`None` for a file without a header).
    pub dialect: Option<Dialect>,
    /// Rows read from the file.
    pub rows_read: usize,
    /// Rows of this segment still in the history.
    pub rows_kept: usize,
    /// Index of this segment's first row in the history.
    pub first_row: usize,
    /// First and last time read, s (NaN when the file had no rows).
    pub t_first: f64,
    pub t_last: f64,
    /// Time of the first row after the query's `until`, where reading of this file stopped.
    pub past_until: Option<f64>,
    /// Length of the part of the file that was read, bytes (the whole file unless reading
    /// stopped after `until`).
    pub bytes: u64,
}

/// A stitched history: `time[i]` with `columns.len()` values per row in `values`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct History {
    /// Output column names (`Fx Fy Fz`, `Mx My Mz`, coefficient names).
    pub columns: Vec<String>,
    /// Time, s (strictly increasing).
    pub time: Vec<f64>,
    /// Row-major values.
    pub values: Vec<f64>,
    /// Provenance, oldest first.
    pub segments: Vec<Segment>,
    /// Everything accepted with a caveat.
    pub warnings: Vec<Warning>,
}

impl History {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Values of row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.columns.len();
        &self.values[i * w..(i + 1) * w]
    }

    /// One column by name, as a vector.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.columns.iter().position(|n| n == name)?;
        let w = self.columns.len();
        Some(self.values.iter().skip(c).step_by(w).copied().collect())
    }

    /// The segment a row came from.
    pub fn segment_of(&self, row: usize) -> Option<&Segment> {
        self.segments
            .iter()
            .find(|s| s.rows_kept > 0 && (s.first_row..s.first_row + s.rows_kept).contains(&row))
    }
}

/// `force.dat` → Some(None); `force_0.5.dat` → Some(Some(0.5)); anything else → None.
pub fn suffix_of(file_name: &str, stem: &str) -> Option<Option<f64>> {
    let rest = file_name.strip_prefix(stem)?.strip_suffix(".dat")?;
    if rest.is_empty() {
        return Some(None);
    }
    let t: f64 = rest.strip_prefix('_')?.parse().ok()?;
    t.is_finite().then_some(Some(t))
}

/// The segment files of `fo_dir` for `stem`, oldest first.
pub fn segment_files<T: Tree>(
    tree: &T,
    fo_dir: &Path,
    stem: &str,
) -> Result<Vec<(f64, Option<f64>, PathBuf)>, ForceError> {
    let mut out = Vec::new();
    for (t, dir) in time_dirs(tree, fo_dir)? {
        let mut here = Vec::new();
        for (name, _) in tree.entries(&dir)? {
            let Some(name) = name.to_str() else { continue };
            if let Some(sfx) = suffix_of(name, stem) {
                here.push((t, sfx, dir.join(name)));
            }
        }
        // Plain file first, then suffixed ones by suffix time.
        here.sort_by(|a, b| match (a.1, b.1) {
            (None, None) => std::cmp::Ordering::Equal,
            (None, Some(_)) => std::cmp::Ordering::Less,
            (Some(_), None) => std::cmp::Ordering::Greater,
            (Some(x), Some(y)) => x.total_cmp(&y),
        });
        out.extend(here);
    }
    Ok(out)
}

/// Stitch every segment of `fo_dir/<time>/<stem>[_<t>].dat`.
pub fn stitch<T: Tree>(
    tree: &T,
    fo_dir: &Path,
    stem: &str,
    request: &Request,
) -> Result<History, ForceError> {
    let files = segment_files(tree, fo_dir, stem)?;
    if files.is_empty() {
        return Err(ForceError::NotFound {
            path: fo_dir.to_path_buf(),
            what: format!("no <time>/{stem}.dat or <time>/{stem}_<t>.dat files"),
        });
    }
    stitch_files(tree, &files, request)
}

/// Stitch the given segments (oldest first): the core of [`stitch`], usable on any list.
pub fn stitch_files<T: Tree>(
    tree: &T,
    files: &[(f64, Option<f64>, PathBuf)],
    request: &Request,
) -> Result<History, ForceError> {
    let columns = request.output_names();
    let w = columns.len();
    let mut time: Vec<f64> = Vec::new();
    let mut values: Vec<f64> = Vec::new();
    let mut segments: Vec<Segment> = Vec::new();
    let mut warnings = Vec::new();
    for (index, (dir_time, suffix, path)) in files.iter().enumerate() {
        let reader = tree.open(path)?;
        let mut first_row = time.len();
        let mut started = false;
        let (mut t_first, mut t_last) = (f64::NAN, f64::NAN);
        let summary = parse_reader(reader, path, request, |t, v| {
            if !started {
                started = true;
                t_first = t;
                // Newer segment wins: drop kept rows at or after its first time.
                let keep = time.partition_point(|&x| x < t);
                time.truncate(keep);
                values.truncate(keep * w);
                for s in segments.iter_mut() {
                    s.rows_kept = s.rows_kept.min(keep.saturating_sub(s.first_row));
                }
                first_row = keep;
            }
            t_last = t;
            time.push(t);
            values.extend_from_slice(v);
        })?;
        if summary.rows == 0 && summary.past_until.is_none() {
            warnings.push(Warning {
                path: path.clone(),
                line: None,
                message: "segment has no data rows; it supersedes nothing".into(),
            });
        }
        warnings.extend(summary.warnings);
        segments.push(Segment {
            index,
            path: path.clone(),
            dir_time: *dir_time,
            suffix: *suffix,
            dialect: summary.header.map(|h| h.dialect),
            rows_read: summary.rows,
            rows_kept: summary.rows,
            first_row,
            t_first,
            t_last,
            past_until: summary.past_until,
            bytes: summary.bytes,
        });
    }
    Ok(History {
        columns,
        time,
        values,
        segments,
        warnings,
    })
}
