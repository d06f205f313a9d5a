//! One file, line by line: lines taken straight from the reader's buffer, comment lines
//! feeding the header (title, `key : value` entries, the `# Time` column header), data rows
//! parsed and handed to the caller's sink.
//!
//! What one file may cost is bounded: a line longer than [`LINE_LIMIT`] is an error (it is
//! never held whole), at most [`META_LIMIT`] `key : value` lines are kept, reading stops at
//! the first row after the request's `until`, and a row beyond the request's `row_limit` is an
//! error. A row is handed on when the next row's time is
//! known, so a row that repeats the previous time can replace it: the sink sees strictly
//! increasing times.

use std::io::BufRead;
use std::path::Path;

use serde::Serialize;

use super::header::{
    Dialect, FileKind, Header, kind_from_name, kind_from_title_text, parse_header, strip_time_word,
};
use super::resolve::{Plan, Request, resolve};
use super::row::{SEP, parse_row};
use crate::cfd::forces::{ForceError, Warning};

/// Longest line read, bytes with its newline (the longest row of any force file, Foundation
/// v8 with local forces at writePrecision 12, is under 1 KiB).
pub const LINE_LIMIT: usize = 1 << 16;

/// Most `key : value` comment lines kept from before the header (real files have under 10).
pub const META_LIMIT: usize = 64;

/// Result of parsing one file (the rows went to the caller's sink).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileSummary {
    /// The header, if the file had one (an empty file has none).
    pub header: Option<Header>,
    /// Rows delivered to the sink.
    pub rows: usize,
    /// Rows that repeated the previous row's time: Foundation <= v4 writes the local-coordinate
    /// values as a second row (the first is kept); OpenFOAM v1912's `runTimeControl` writes
    /// the final row twice when it ends a run (the later is kept).
    pub repeated_time_rows: usize,
    /// Time of the first row after the request's `until`, where reading stopped.
    pub past_until: Option<f64>,
    /// Length of the part of the file that was read, bytes: every line before the row past
    /// `until` when reading stopped there, else every line (the file up to where it ended).
    pub bytes: u64,
    /// Warnings (truncated last line, repeated rows).
    pub warnings: Vec<Warning>,
}

/// Rows that repeated a time with other values than the row before.
#[derive(Debug, Default)]
struct Differing {
    rows: usize,
    first_line: usize,
}

/// Per-file parsing state, fed one line at a time.
struct State<'a, F> {
    path: &'a Path,
    request: &'a Request,
    stem: String,
    sink: F,
    kind_from_title: Option<FileKind>,
    header: Option<Header>,
    plan: Option<Plan>,
    meta: Vec<(String, String)>,
    summary: FileSummary,
    vals: Vec<f64>,
    /// The outputs of the row at `prev_t`, not yet handed on when `pending`.
    out: Vec<f64>,
    /// The outputs of a row repeating `prev_t`.
    repeat: Vec<f64>,
    pending: bool,
    /// Of two rows with the same time, keep the first (Foundation forces layouts).
    keep_first: bool,
    differing: Differing,
    /// `until` with its round-off allowance (infinite without one).
    cut: f64,
    /// The request's row limit (`usize::MAX` without one).
    row_limit: usize,
    line_no: usize,
    /// Bytes of the lines handed to [`State::line`] so far, and where the last one starts.
    offset: u64,
    line_start: u64,
    prev_t: f64,
    first_comment: bool,
    data_seen: bool,
}

impl<F: FnMut(f64, &[f64])> State<'_, F> {
    /// Handle one line (with its `\n` unless `complete` is false). Returns false to stop.
    fn line(&mut self, raw: &[u8], complete: bool) -> Result<bool, ForceError> {
        self.line_no += 1;
        self.line_start = self.offset;
        self.offset += raw.len() as u64;
        let mut end = raw.len();
        while end > 0 && matches!(raw[end - 1], b'\n' | b'\r') {
            end -= 1;
        }
        let line = &raw[..end];
        let Some(start) = line.iter().position(|&b| !SEP[b as usize]) else {
            return Ok(true); // blank line
        };
        if line[start] == b'#' {
            self.comment(line, start)?;
            return Ok(true);
        }
        self.first_comment = false;
        if self.plan.is_none() {
            return Err(ForceError::MissingHeader {
                path: self.path.to_path_buf(),
                line: self.line_no,
            });
        }
        if !complete {
            self.summary.warnings.push(Warning {
                path: self.path.to_path_buf(),
                line: Some(self.line_no),
                message: "last line has no newline (run killed while writing?); dropped".into(),
            });
            return Ok(false);
        }
        self.row(line, start)
    }

    /// A data row: hand on the previous one once this one's time is later; stop after `until`.
    fn row(&mut self, line: &[u8], start: usize) -> Result<bool, ForceError> {
        let (Some(h), Some(p)) = (&self.header, &self.plan) else {
            unreachable!("rows are parsed only after the header");
        };
        let t = parse_row(line, start, &mut self.vals, h, p, self.path, self.line_no)?;
        self.data_seen = true;
        if t > self.cut {
            self.summary.past_until = Some(t);
            self.offset = self.line_start;
            return Ok(false);
        }
        if t == self.prev_t {
            self.repeated(self.line_no);
            return Ok(true);
        }
        if t < self.prev_t {
            return Err(ForceError::TimeBackwards {
                path: self.path.to_path_buf(),
                line: self.line_no,
                time: t,
                previous: self.prev_t,
            });
        }
        if self.summary.rows + usize::from(self.pending) >= self.row_limit {
            return Err(ForceError::TooManyRows {
                path: self.path.to_path_buf(),
                line: self.line_no,
                limit: self.row_limit,
                until: self.request.until,
            });
        }
        self.flush();
        self.prev_t = t;
        if let Some(p) = &self.plan {
            totals(&p.sums, &self.vals, &mut self.out);
        }
        self.pending = true;
        Ok(true)
    }

    /// A row with the time of the row before: kept in its place unless the layout keeps the
    /// first (noted when the values differ).
    fn repeated(&mut self, line_no: usize) {
        self.summary.repeated_time_rows += 1;
        if self.keep_first {
            return;
        }
        let Some(p) = &self.plan else { return };
        totals(&p.sums, &self.vals, &mut self.repeat);
        if self.repeat != self.out {
            if self.differing.rows == 0 {
                self.differing.first_line = line_no;
            }
            self.differing.rows += 1;
            std::mem::swap(&mut self.out, &mut self.repeat);
        }
    }

    /// Hand the pending row to the sink.
    fn flush(&mut self) {
        if self.pending {
            (self.sink)(self.prev_t, &self.out);
            self.summary.rows += 1;
            self.pending = false;
        }
    }

    fn comment(&mut self, line: &[u8], start: usize) -> Result<(), ForceError> {
        let text = String::from_utf8_lossy(&line[start + 1..]);
        let text = text.trim();
        if let Some(rest) = strip_time_word(text) {
            let kind = self
                .kind_from_title
                .unwrap_or_else(|| kind_from_name(&self.stem));
            let col0 = line
                .windows(4)
                .position(|w| w == b"Time")
                .map_or(0, |p| p + 4);
            let h = parse_header(
                rest,
                kind,
                &self.stem,
                self.path,
                self.line_no,
                col0,
                &self.meta,
            )?;
            if let Some(old) = &self.header {
                if old.columns == h.columns {
                    self.first_comment = false;
                    return Ok(());
                }
                if self.data_seen {
                    return Err(ForceError::HeaderChanged {
                        path: self.path.to_path_buf(),
                        line: self.line_no,
                        first_line: old.line,
                    });
                }
            }
            self.plan = Some(resolve(&h, self.request, self.path)?);
            self.keep_first = matches!(
                h.dialect,
                Dialect::FoundationForcesComma | Dialect::FoundationForces3Group
            );
            self.vals.clear();
            self.vals.resize(h.columns.len(), 0.0);
            self.header = Some(h);
        } else if self.header.is_none() {
            if self.first_comment && !text.contains(':') {
                self.kind_from_title = kind_from_title_text(text);
            } else if let Some((k, v)) = text.split_once(':')
                && self.meta.len() < META_LIMIT
            {
                self.meta.push((k.trim().to_string(), v.trim().to_string()));
            }
        }
        self.first_comment = false;
        Ok(())
    }
}

impl<'a, F: FnMut(f64, &[f64])> State<'a, F> {
    /// Before the first line of the file at `path`.
    fn new(path: &'a Path, request: &'a Request, sink: F) -> Self {
        State {
            path,
            request,
            stem: path
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            sink,
            kind_from_title: None,
            header: None,
            plan: None,
            meta: Vec::new(),
            summary: FileSummary {
                header: None,
                rows: 0,
                repeated_time_rows: 0,
                past_until: None,
                bytes: 0,
                warnings: Vec::new(),
            },
            vals: Vec::new(),
            out: Vec::new(),
            repeat: Vec::new(),
            pending: false,
            keep_first: false,
            differing: Differing::default(),
            cut: request
                .until
                .map_or(f64::INFINITY, |u| u + 1e-9 * u.abs().max(1.0)),
            row_limit: request.row_limit.unwrap_or(usize::MAX),
            line_no: 0,
            offset: 0,
            line_start: 0,
            prev_t: f64::NEG_INFINITY,
            first_comment: true,
            data_seen: false,
        }
    }

    /// After the last line: the pending row handed on; the summary, with a warning for
    /// repeated-time rows that were dropped or differed.
    fn finish(mut self) -> FileSummary {
        self.flush();
        let mut summary = self.summary;
        summary.bytes = self.offset;
        let warn = |message: String, line: Option<usize>| Warning {
            path: self.path.to_path_buf(),
            line,
            message,
        };
        if self.keep_first && summary.repeated_time_rows > 0 {
            summary.warnings.push(warn(
                format!(
                    "{} rows repeated the previous time and were skipped (the first row of a time is kept; Foundation <= v4 writes local-coordinate values as a second row)",
                    summary.repeated_time_rows
                ),
                None,
            ));
        }
        if self.differing.rows > 0 {
            summary.warnings.push(warn(
                format!(
                    "{} rows repeated the previous row's time with other values (the first here); the later row of each time was kept",
                    self.differing.rows
                ),
                Some(self.differing.first_line),
            ));
        }
        summary.header = self.header;
        summary
    }
}

/// The outputs of a row: each the value of one column or the total of its parts,
/// F = F_p + F_v (+ F_porous), when the file has no total column.
fn totals(sums: &[Vec<usize>], vals: &[f64], out: &mut Vec<f64>) {
    out.clear();
    for s in sums {
        let v = match s.as_slice() {
            [i] => vals[*i],
            _ => s.iter().map(|&i| vals[i]).sum(),
        };
        out.push(v);
    }
}

/// The error for a line longer than [`LINE_LIMIT`].
fn too_long(path: &Path, line: usize) -> ForceError {
    ForceError::LineTooLong {
        path: path.to_path_buf(),
        line,
        limit: LINE_LIMIT,
    }
}

/// Parse one file from `reader`, calling `sink(time, outputs)` for every data row, where
/// `outputs` follows [`Request::output_names`] and times strictly increase. `path` is used for
/// messages and for the file kind when the title line is missing (`moment*.dat`,
/// `coefficient*.dat`, `forceCoeffs*.dat`).
///
/// Lines are taken straight from the reader's buffer (a line that straddles two buffer
/// fills is copied once), so memory is the reader's buffer plus the longest line, at most
/// [`LINE_LIMIT`]. Fields the request does not need are checked to look like finite numbers
/// (digits, sign, point, exponent; `nan`/`inf` rejected) but not converted. Reading stops at
/// the first row after `request.until`.
pub fn parse_reader<R, F>(
    mut reader: R,
    path: &Path,
    request: &Request,
    sink: F,
) -> Result<FileSummary, ForceError>
where
    R: BufRead,
    F: FnMut(f64, &[f64]),
{
    let mut st = State::new(path, request, sink);
    let mut carry: Vec<u8> = Vec::new();
    'read: loop {
        let chunk = reader.fill_buf().map_err(|e| ForceError::io(path, e))?;
        if chunk.is_empty() {
            if !carry.is_empty() {
                st.line(&carry, false)?;
            }
            break;
        }
        let len = chunk.len();
        let mut pos = 0;
        if !carry.is_empty() {
            let k = memchr::memchr(b'\n', chunk).map_or(len, |k| k + 1);
            if carry.len() + k > LINE_LIMIT {
                return Err(too_long(path, st.line_no + 1));
            }
            carry.extend_from_slice(&chunk[..k]);
            if k == len && chunk[len - 1] != b'\n' {
                reader.consume(len);
                continue;
            }
            pos = k;
            let go = st.line(&carry, true)?;
            carry.clear();
            if !go {
                break 'read;
            }
        }
        while let Some(k) = memchr::memchr(b'\n', &chunk[pos..]) {
            if k >= LINE_LIMIT {
                return Err(too_long(path, st.line_no + 1));
            }
            if !st.line(&chunk[pos..pos + k + 1], true)? {
                break 'read;
            }
            pos += k + 1;
        }
        if len - pos > LINE_LIMIT {
            return Err(too_long(path, st.line_no + 1));
        }
        carry.extend_from_slice(&chunk[pos..]);
        reader.consume(len);
    }
    Ok(st.finish())
}
