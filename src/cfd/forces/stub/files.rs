//! The stub's history as OpenFOAM v1912 writes it: `force.dat` and `moment.dat` with the
//! parenthesised `(total_x total_y total_z) (pressure_…) (viscous_…)` columns, 8 significant
//! digits, C-style exponents, time names as OpenFOAM prints them.

use std::fmt::Write as _;
use std::ops::Range;

use super::StubConfig;
use super::model::row_parts;
use crate::physics::morph::MorphSchedule;

/// The text of one `force.dat` (`moment` false) or `moment.dat` (`moment` true) holding the
/// rows `rows` of `times` with lift coefficients `cl`.
pub(super) fn segment_text(
    schedule: &MorphSchedule,
    cfg: &StubConfig,
    times: &[f64],
    cl: &[f64],
    rows: Range<usize>,
    moment: bool,
) -> String {
    let title = if moment { "Moment" } else { "Force" };
    let mut s = String::with_capacity(rows.len() * 160 + 400);
    let _ = write!(
        s,
        "# {title:<14}\n# CofR          : (0.00000000e+00 0.00000000e+00 0.00000000e+00)\n#\n# Time          \t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n"
    );
    for i in rows {
        let p = row_parts(schedule, cfg, times[i], cl[i]);
        let (pp, vv) = if moment { (p[2], p[3]) } else { (p[0], p[1]) };
        let tot = [pp[0] + vv[0], pp[1] + vv[1], pp[2] + vv[2]];
        let _ = write!(s, "{:<16}", time_name(times[i]));
        for v in [tot, pp, vv] {
            let _ = write!(s, "\t({:.8e} {:.8e} {:.8e})", v[0], v[1], v[2]);
        }
        s.push('\n');
    }
    fix_exponents(&s)
}

/// OpenFOAM-like time name (shortest round-trip text of t rounded to 1e-12).
pub(super) fn time_name(t: f64) -> String {
    let r = (t * 1e12).round() / 1e12;
    format!("{r}")
}

/// Rust prints `1.2e1`; OpenFOAM prints `1.2e+01`. Rewrite exponents to the C form.
fn fix_exponents(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + s.len() / 8);
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'e' && i > 0 && b[i - 1].is_ascii_digit() {
            out.push('e');
            i += 1;
            let neg = i < b.len() && b[i] == b'-';
            if neg {
                i += 1;
            }
            let st = i;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            let digits = &s[st..i];
            out.push(if neg { '-' } else { '+' });
            if digits.len() < 2 {
                out.push('0');
            }
            out.push_str(digits);
            continue;
        }
        out.push(c as char);
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponents_in_c_form() {
        assert_eq!(
            fix_exponents("(1.5e1 -2.0e-3 0e0)"),
            "(1.5e+01 -2.0e-03 0e+00)"
        );
    }
}
