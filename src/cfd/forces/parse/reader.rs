//! One file, line by line: lines taken straight from the reader's buffer, comment lines
//! feeding the header (title, `key : value` entries, the `# Time` column header), data rows
//! parsed and handed to the caller's sink.

use std::io::BufRead;
use std::path::Path;

use serde::Serialize;

use super::header::{
    FileKind, Header, kind_from_name, kind_from_title_text, parse_header, strip_time_word,
};
use super::resolve::{Plan, Request, resolve};
use super::row::{SEP, parse_row};
use crate::cfd::forces::{ForceError, Warning};

/// Result of parsing one file (the rows went to the caller's sink).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileSummary {
    /// The header, if the file had one (an empty file has none).
    pub header: Option<Header>,
    /// Rows delivered to the sink.
    pub rows: usize,
    /// Rows skipped because they repeated the previous time (Foundation ≤ v4 writes the
    /// local-coordinate values as a second row with the same time).
    pub repeated_time_rows: usize,
    /// Warnings (truncated last line, repeated rows).
    pub warnings: Vec<Warning>,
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
    out: Vec<f64>,
    line_no: usize,
    prev_t: f64,
    first_comment: bool,
    data_seen: bool,
}

impl<F: FnMut(f64, &[f64])> State<'_, F> {
    /// Handle one line (with its `\n` unless `complete` is false). Returns false to stop.
    fn line(&mut self, raw: &[u8], complete: bool) -> Result<bool, ForceError> {
        self.line_no += 1;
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
        let (Some(h), Some(p)) = (&self.header, &self.plan) else {
            return Err(ForceError::MissingHeader {
                path: self.path.to_path_buf(),
                line: self.line_no,
            });
        };
        if !complete {
            self.summary.warnings.push(Warning {
                path: self.path.to_path_buf(),
                line: Some(self.line_no),
                message: "last line has no newline (run killed while writing?); dropped".into(),
            });
            return Ok(false);
        }
        self.data_seen = true;
        let t = parse_row(line, start, &mut self.vals, h, p, self.path, self.line_no)?;
        if t == self.prev_t {
            self.summary.repeated_time_rows += 1;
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
        self.prev_t = t;
        self.out.clear();
        for s in &p.sums {
            // Total of the parts: F = F_p + F_v (+ F_porous) when no total column exists.
            let v = match s.as_slice() {
                [i] => self.vals[*i],
                _ => s.iter().map(|&i| self.vals[i]).sum(),
            };
            self.out.push(v);
        }
        (self.sink)(t, &self.out);
        self.summary.rows += 1;
        Ok(true)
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
            self.vals.clear();
            self.vals.resize(h.columns.len(), 0.0);
            self.header = Some(h);
        } else if self.header.is_none() {
            if self.first_comment && !text.contains(':') {
                self.kind_from_title = kind_from_title_text(text);
            } else if let Some((k, v)) = text.split_once(':') {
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
                warnings: Vec::new(),
            },
            vals: Vec::new(),
            out: Vec::new(),
            line_no: 0,
            prev_t: f64::NEG_INFINITY,
            first_comment: true,
            data_seen: false,
        }
    }

    /// After the last line: the summary, with a warning for repeated-time rows.
    fn finish(self) -> FileSummary {
        let mut summary = self.summary;
        if summary.repeated_time_rows > 0 {
            summary.warnings.push(Warning {
                path: self.path.to_path_buf(),
                line: None,
                message: format!(
                    "{} rows repeated the previous time and were skipped (the first row of a time is kept; Foundation <= v4 writes local-coordinate values as a second row)",
                    summary.repeated_time_rows
                ),
            });
        }
        summary.header = self.header;
        summary
    }
}

/// Parse one file from `reader`, calling `sink(time, outputs)` for every data row, where
/// `outputs` follows [`Request::output_names`]. `path` is used for messages and for the file
/// kind when the title line is missing (`moment*.dat`, `coefficient*.dat`, `forceCoeffs*.dat`).
///
/// Lines are taken straight from the reader's buffer (a line that straddles two buffer
/// fills is copied once), so memory is the reader's buffer plus the longest line. Fields the
/// request does not need are checked to look like finite numbers (digits, sign, point,
/// exponent; `nan`/`inf` rejected) but not converted.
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
            match memchr::memchr(b'\n', chunk) {
                Some(k) => {
                    carry.extend_from_slice(&chunk[..=k]);
                    pos = k + 1;
                    let go = st.line(&carry, true)?;
                    carry.clear();
                    if !go {
                        break 'read;
                    }
                }
                None => {
                    carry.extend_from_slice(chunk);
                    reader.consume(len);
                    continue;
                }
            }
        }
        while let Some(k) = memchr::memchr(b'\n', &chunk[pos..]) {
            if !st.line(&chunk[pos..pos + k + 1], true)? {
                break 'read;
            }
            pos += k + 1;
        }
        carry.extend_from_slice(&chunk[pos..]);
        reader.consume(len);
    }
    Ok(st.finish())
}
