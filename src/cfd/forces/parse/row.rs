//! Data rows: split on blanks, tabs, parentheses and commas; the fields the request needs
//! converted (fast path first), the others only checked to look numeric.

use std::path::Path;

use super::columns::Column;
use super::header::Header;
use super::number::parse_fast;
use super::resolve::Plan;
use crate::cfd::forces::ForceError;

/// Separator bytes of data rows: blank, tab, CR, parentheses, comma.
pub(super) const SEP: [bool; 256] = {
    let mut t = [false; 256];
    t[b' ' as usize] = true;
    t[b'\t' as usize] = true;
    t[b'\r' as usize] = true;
    t[b'(' as usize] = true;
    t[b')' as usize] = true;
    t[b',' as usize] = true;
    t[0x0b] = true;
    t[0x0c] = true;
    t
};

/// Byte classes of data rows: separator, digit, other number byte (sign, point, exponent).
pub(super) const C_SEP: u8 = 1;
const C_DIGIT: u8 = 2;
const C_NUM: u8 = 4;
const C_OTHER: u8 = 8;
pub(super) const CLASS: [u8; 256] = {
    let mut t = [C_OTHER; 256];
    let mut k = 0;
    while k < 256 {
        if SEP[k] {
            t[k] = C_SEP;
        }
        k += 1;
    }
    let mut c = b'0';
    while c <= b'9' {
        t[c as usize] = C_DIGIT;
        c += 1;
    }
    t[b'+' as usize] = C_NUM;
    t[b'-' as usize] = C_NUM;
    t[b'.' as usize] = C_NUM;
    t[b'e' as usize] = C_NUM;
    t[b'E' as usize] = C_NUM;
    t
};

/// Split one data row into `vals` (time returned separately). Hot path: no allocation, one
/// pass over the bytes.
pub(super) fn parse_row(
    line: &[u8],
    start: usize,
    vals: &mut [f64],
    h: &Header,
    plan: &Plan,
    path: &Path,
    line_no: usize,
) -> Result<f64, ForceError> {
    let mut i = start;
    let mut field = 0usize;
    let mut t = 0.0;
    let n = line.len();
    let nf = vals.len() + 1;
    loop {
        while i < n && CLASS[line[i] as usize] == C_SEP {
            i += 1;
        }
        if i >= n {
            break;
        }
        let s = i;
        let fast = if field < nf && plan.needed[field] {
            parse_fast(line, &mut i)
        } else if skip_numeric_looking(line, &mut i) || field >= nf {
            // Unused column that looks numeric (or a surplus field, counted for the error).
            field += 1;
            continue;
        } else {
            None
        };
        let v = match fast {
            Some(v) => v,
            None => {
                let (v, end) = slow_field(line, s, field, h, plan, path, line_no)?;
                i = end;
                v
            }
        };
        if field == 0 {
            t = v;
        } else {
            vals[field - 1] = v;
        }
        field += 1;
    }
    if field != nf {
        return Err(ForceError::FieldCount {
            path: path.to_path_buf(),
            line: line_no,
            header_line: h.line,
            columns: vals.len(),
            expected: nf,
            found: field,
        });
    }
    Ok(t)
}

/// Step `i` over the token there; whether it looks like a number (digits, and besides them
/// only sign, point and exponent bytes).
#[inline]
fn skip_numeric_looking(line: &[u8], i: &mut usize) -> bool {
    let mut acc = 0u8;
    while *i < line.len() {
        let c = CLASS[line[*i] as usize];
        if c == C_SEP {
            break;
        }
        acc |= c;
        *i += 1;
    }
    acc & C_OTHER == 0 && acc & C_DIGIT != 0
}

/// The slow path: the whole token at `s` through a full parser, for its value and the index
/// after it, or the located error (not a number, not finite, or not a number the fast
/// checks accept in a column that is not kept).
fn slow_field(
    line: &[u8],
    s: usize,
    field: usize,
    h: &Header,
    plan: &Plan,
    path: &Path,
    line_no: usize,
) -> Result<(f64, usize), ForceError> {
    let mut e = s;
    while e < line.len() && CLASS[line[e] as usize] != C_SEP {
        e += 1;
    }
    let tok = &line[s..e];
    let err_at = |nonfinite: bool| {
        let (path, name, found) = (
            path.to_path_buf(),
            field_name(h, field),
            String::from_utf8_lossy(tok).into_owned(),
        );
        if nonfinite {
            ForceError::NonFinite {
                path,
                line: line_no,
                column: s + 1,
                field,
                name,
                found,
            }
        } else {
            ForceError::BadNumber {
                path,
                line: line_no,
                column: s + 1,
                field,
                name,
                found,
            }
        }
    };
    let v: f64 = fast_float2::parse(tok).map_err(|_| err_at(false))?;
    if !v.is_finite() {
        return Err(err_at(true));
    }
    if !plan.needed[field] {
        return Err(err_at(false));
    }
    Ok((v, e))
}

/// The header name of field `field` (0 = time), for messages.
fn field_name(h: &Header, field: usize) -> String {
    if field == 0 {
        "Time".into()
    } else {
        h.columns
            .get(field - 1)
            .map(Column::name)
            .unwrap_or_else(|| "beyond the header".into())
    }
}
