//! THE value formatter: the only way a value enters an OpenFOAM dictionary.
//!
//! Every function validates its input and returns a [`Fv`] (a formatted value). Templates
//! receive nothing but `Fv`s, and only this module can construct one, so a value that could
//! inject a directive (`#codeStream`, `#calc`, `#include`, `$var`) or break the syntax
//! (`;`, braces, parentheses, quotes, newlines, comments) can never reach a dictionary.
//! Each error names the spec field the value came from (e.g. `cfd.patches[0]`).

use serde::{Serialize, Serializer};
use std::fmt;

/// A value already validated and formatted for an OpenFOAM dictionary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fv(String);

impl Fv {
    /// The formatted text.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for Fv {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl Serialize for Fv {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.0)
    }
}

/// Why a value was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormatError {
    #[error("{field}: {value} is not a finite number (expected a finite real)")]
    NotFinite { field: String, value: f64 },
    #[error("{field}: {value} is out of range (expected {expected})")]
    OutOfRange {
        field: String,
        value: f64,
        expected: String,
    },
    #[error("{field}: empty {kind} (expected {expected})")]
    Empty {
        field: String,
        kind: &'static str,
        expected: &'static str,
    },
    #[error(
        "{field}: {kind} {value:?} has forbidden character {ch:?} at column {column} (expected {expected})"
    )]
    ForbiddenChar {
        field: String,
        kind: &'static str,
        value: String,
        ch: char,
        column: usize,
        expected: &'static str,
    },
    #[error("{field}: {kind} {value:?} is too long ({len} > {max} characters)")]
    TooLong {
        field: String,
        kind: &'static str,
        value: String,
        len: usize,
        max: usize,
    },
    #[error("{field}: {kind} {value:?} is not allowed: {reason}")]
    Reserved {
        field: String,
        kind: &'static str,
        value: String,
        reason: &'static str,
    },
}

const MAX_WORD: usize = 128;
const MAX_PATH: usize = 4096;

/// A real number, shortest round-trip form (`0.6`, `1.5e-05`, `20`), finite only.
pub fn number(x: f64, field: &str) -> Result<Fv, FormatError> {
    if !x.is_finite() {
        return Err(FormatError::NotFinite {
            field: field.into(),
            value: x,
        });
    }
    Ok(Fv(real_text(x)))
}

/// A real number that must be strictly positive (lengths, times, viscosities).
pub fn positive(x: f64, field: &str) -> Result<Fv, FormatError> {
    let v = number(x, field)?;
    if x <= 0.0 {
        return Err(FormatError::OutOfRange {
            field: field.into(),
            value: x,
            expected: "a number > 0".into(),
        });
    }
    Ok(v)
}

/// An integer count or level (non-negative).
pub fn count(n: u64) -> Fv {
    Fv(n.to_string())
}

/// A signed integer.
pub fn integer(n: i64) -> Fv {
    Fv(n.to_string())
}

/// A switch: `true` / `false`.
pub fn switch(b: bool) -> Fv {
    Fv(if b { "true" } else { "false" }.into())
}

/// A vector `(x y z)` of finite components.
pub fn vector(v: [f64; 3], field: &str) -> Result<Fv, FormatError> {
    let mut s = String::with_capacity(40);
    push_vector(&mut s, v, field)?;
    Ok(Fv(s))
}

/// A list of vectors `N\n(\n(x y z)\n...\n)` (the body of `nonuniform List<vector>`).
pub fn vector_list(vs: &[[f64; 3]], field: &str) -> Result<Fv, FormatError> {
    let mut s = String::with_capacity(vs.len() * 40 + 16);
    s.push_str(&vs.len().to_string());
    s.push_str("\n(\n");
    for (i, v) in vs.iter().enumerate() {
        push_vector(&mut s, *v, &format!("{field}[{i}]"))?;
        s.push('\n');
    }
    s.push(')');
    Ok(Fv(s))
}

/// `nonuniform List<vector> N(...)`, or `uniform (0 0 0)` for an empty list.
pub fn nonuniform_vectors(vs: &[[f64; 3]], field: &str) -> Result<Fv, FormatError> {
    if vs.is_empty() {
        return Ok(Fv("uniform (0 0 0)".into()));
    }
    Ok(Fv(format!(
        "nonuniform List<vector> {}",
        vector_list(vs, field)?.0
    )))
}

/// A Function1 `table` of vectors in time: `table\n(\n(t (x y z))\n...\n)`, times strictly
/// increasing (OpenFOAM's table interpolates linearly between rows and clamps outside).
pub fn vector_table(rows: &[(f64, [f64; 3])], field: &str) -> Result<Fv, FormatError> {
    if rows.is_empty() {
        return Err(FormatError::Empty {
            field: field.into(),
            kind: "table",
            expected: "at least one (time value) row",
        });
    }
    let mut s = String::with_capacity(rows.len() * 48 + 16);
    s.push_str("table\n(\n");
    let mut last = f64::NEG_INFINITY;
    for (i, (t, v)) in rows.iter().enumerate() {
        let at = format!("{field}[{i}]");
        let time = number(*t, &format!("{at}.time"))?;
        let rounded: f64 = time.0.parse().unwrap_or(*t);
        if rounded <= last {
            return Err(FormatError::OutOfRange {
                field: format!("{at}.time"),
                value: *t,
                expected: format!("a time after the previous row's {}", real_text(last)),
            });
        }
        last = rounded;
        s.push('(');
        s.push_str(&time.0);
        s.push(' ');
        push_vector(&mut s, *v, &at)?;
        s.push_str(")\n");
    }
    s.push(')');
    Ok(Fv(s))
}

fn push_vector(s: &mut String, v: [f64; 3], field: &str) -> Result<(), FormatError> {
    s.push('(');
    for (i, c) in v.iter().enumerate() {
        let f = number(*c, &format!("{field}.{}", ["x", "y", "z"][i]))?;
        if i > 0 {
            s.push(' ');
        }
        s.push_str(&f.0);
    }
    s.push(')');
    Ok(())
}

/// Shortest round-trip text of a finite real, in a form OpenFOAM's reader accepts.
fn real_text(x: f64) -> String {
    // Binary noise of arithmetic on decimal inputs (0.6 × 1.5 = 0.8999999999999999) is
    // dropped: the value is rounded to 15 significant digits (every 15-digit decimal survives a
    // round trip through f64, so this changes a value by at most half a unit in its 15th
    // digit), then printed shortest round-trip.
    let x = significant_15(x);
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-4..1e15).contains(&a) {
        // Display is shortest round-trip and never uses an exponent.
        format!("{x}")
    } else {
        // LowerExp is shortest round-trip too: 1.5e-5, 2e20.
        format!("{x:e}")
    }
}

/// `x` rounded to 15 significant digits.
fn significant_15(x: f64) -> f64 {
    format!("{x:.14e}").parse().unwrap_or(x)
}

/// An OpenFOAM word (keyword value, model name, solver name, region name): starts with a
/// letter or `_`, then letters, digits, `_`, `.`, `-`, `+`.
pub fn word(s: &str, field: &str) -> Result<Fv, FormatError> {
    check_chars(
        s,
        field,
        "word",
        MAX_WORD,
        "a word of letters, digits, '_', '.', '-', '+', starting with a letter or '_'",
        |i, c| {
            if i == 0 {
                c.is_ascii_alphabetic() || c == '_'
            } else {
                c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-' | '+')
            }
        },
    )?;
    if s.contains("..") {
        return Err(FormatError::Reserved {
            field: field.into(),
            kind: "word",
            value: s.into(),
            reason: "'..' is not allowed",
        });
    }
    Ok(Fv(s.into()))
}

/// A patch / region / solid name: like a word but only letters, digits and `_`, so it is safe
/// inside a regular expression `"(a|b)"` and as an STL solid name.
pub fn patch_name(s: &str, field: &str) -> Result<Fv, FormatError> {
    check_chars(
        s,
        field,
        "patch name",
        MAX_WORD,
        "a name of letters, digits and '_', starting with a letter",
        |i, c| {
            if i == 0 {
                c.is_ascii_alphabetic()
            } else {
                c.is_ascii_alphanumeric() || c == '_'
            }
        },
    )?;
    Ok(Fv(s.into()))
}

/// A list of patch names `(a b c)`; each name validated with its index in the field path.
pub fn patch_list(names: &[&str], field: &str) -> Result<Fv, FormatError> {
    let v = names
        .iter()
        .enumerate()
        .map(|(i, n)| patch_name(n, &format!("{field}[{i}]")).map(|f| f.0))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Fv(format!("({})", v.join(" "))))
}

/// A quoted patch-name regular expression `"(a|b|c)"` matching exactly the given names.
pub fn patch_regex(names: &[&str], field: &str) -> Result<Fv, FormatError> {
    if names.is_empty() {
        return Err(FormatError::Empty {
            field: field.into(),
            kind: "patch list",
            expected: "at least one patch name",
        });
    }
    let v = names
        .iter()
        .enumerate()
        .map(|(i, n)| patch_name(n, &format!("{field}[{i}]")).map(|f| f.0))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Fv(format!("\"({})\"", v.join("|"))))
}

/// A plain file name (no directory): letters, digits, `_`, `.`, `-`, `+`; not `.`/`..`,
/// not starting with `.` or `-`. Returned unquoted.
pub fn file_name(s: &str, field: &str) -> Result<Fv, FormatError> {
    check_chars(
        s,
        field,
        "file name",
        MAX_WORD,
        "a file name of letters, digits, '_', '.', '-', '+', not starting with '.' or '-'",
        |i, c| {
            if i == 0 {
                c.is_ascii_alphanumeric() || c == '_'
            } else {
                c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-' | '+')
            }
        },
    )?;
    Ok(Fv(s.into()))
}

/// A quoted file name `"wing.eMesh"`.
pub fn quoted_file_name(s: &str, field: &str) -> Result<Fv, FormatError> {
    Ok(Fv(format!("\"{}\"", file_name(s, field)?.0)))
}

/// A file path, absolute or relative: components separated by `/`, each a [`file_name`]
/// (so no `..`, no `//`, no `/*`). Returned quoted.
pub fn path(s: &str, field: &str) -> Result<Fv, FormatError> {
    if s.is_empty() {
        return Err(FormatError::Empty {
            field: field.into(),
            kind: "path",
            expected: "a file path",
        });
    }
    if s.len() > MAX_PATH {
        return Err(FormatError::TooLong {
            field: field.into(),
            kind: "path",
            value: s.into(),
            len: s.len(),
            max: MAX_PATH,
        });
    }
    let body = s.strip_prefix('/').unwrap_or(s);
    let body = body.strip_suffix('/').unwrap_or(body);
    let mut col = s.len() - s.trim_start_matches('/').len();
    for comp in body.split('/') {
        if let Err(e) = file_name(comp, field) {
            return Err(match e {
                FormatError::ForbiddenChar {
                    field, ch, column, ..
                } => FormatError::ForbiddenChar {
                    field,
                    kind: "path",
                    value: s.into(),
                    ch,
                    column: col + column,
                    expected: "a path of file names separated by single '/'",
                },
                FormatError::Empty { field, .. } => FormatError::ForbiddenChar {
                    field,
                    kind: "path",
                    value: s.into(),
                    ch: '/',
                    column: col + 1,
                    expected: "a path of file names separated by single '/'",
                },
                other => other,
            });
        }
        col += comp.len() + 1;
    }
    Ok(Fv(format!("\"{s}\"")))
}

fn check_chars(
    s: &str,
    field: &str,
    kind: &'static str,
    max: usize,
    expected: &'static str,
    ok: impl Fn(usize, char) -> bool,
) -> Result<(), FormatError> {
    if s.is_empty() {
        return Err(FormatError::Empty {
            field: field.into(),
            kind,
            expected,
        });
    }
    let n = s.chars().count();
    if n > max {
        return Err(FormatError::TooLong {
            field: field.into(),
            kind,
            value: s.into(),
            len: n,
            max,
        });
    }
    for (i, c) in s.chars().enumerate() {
        if !ok(i, c) {
            return Err(FormatError::ForbiddenChar {
                field: field.into(),
                kind,
                value: s.into(),
                ch: c,
                column: i + 1,
                expected,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_reject_non_finite() {
        for &x in &[
            0.6,
            1.5e-5,
            7.5e-5,
            20.0,
            -3.0,
            1e-12,
            1.0 / 3.0,
            2.0e20,
            0.0001,
            123456.789,
        ] {
            let s = number(x, "a").unwrap();
            let back = s.as_str().parse::<f64>().unwrap();
            assert!((back - x).abs() <= 5e-15 * x.abs(), "{s}");
        }
        // Binary noise of arithmetic on decimals is not written.
        assert_eq!(number(0.6 * 1.5, "a").unwrap().as_str(), "0.9");
        assert_eq!(number(5.0 * 1.5e-5, "a").unwrap().as_str(), "7.5e-5");
        assert_eq!(number(0.1 + 0.2, "a").unwrap().as_str(), "0.3");
        assert_eq!(number(20.0, "a").unwrap().as_str(), "20");
        assert_eq!(number(1.5e-5, "a").unwrap().as_str(), "1.5e-5");
        assert_eq!(number(-0.0, "a").unwrap().as_str(), "0");
        let e = number(f64::NAN, "cfd.speed").unwrap_err();
        assert!(e.to_string().contains("cfd.speed"), "{e}");
        assert!(number(f64::INFINITY, "x").is_err());
        assert!(
            positive(0.0, "cfd.nu")
                .unwrap_err()
                .to_string()
                .contains("cfd.nu")
        );
    }

    #[test]
    fn vectors_and_lists() {
        assert_eq!(vector([20.0, 0.0, 0.0], "u").unwrap().as_str(), "(20 0 0)");
        let e = vector([0.0, f64::NAN, 0.0], "cfd.velocity").unwrap_err();
        assert!(e.to_string().contains("cfd.velocity.y"), "{e}");
        let l = vector_list(&[[0.0, 0.5, 0.0], [0.0, 0.625, 0.0]], "v").unwrap();
        assert_eq!(l.as_str(), "2\n(\n(0 0.5 0)\n(0 0.625 0)\n)");
    }

    #[test]
    fn injection_attempts_are_rejected_naming_the_field() {
        let attacks = [
            "#codeStream",
            "wing #codeStream { code #{ system(\"rm -rf /\"); #}; }",
            "#calc",
            "#include",
            "$U",
            "a;b",
            "a{",
            "a}",
            "a(b)",
            "\"a\"",
            "a'b",
            "a\nb",
            "a//b",
            "a/*b",
            "a b",
            "",
        ];
        for a in attacks {
            for f in [word, patch_name, file_name] {
                let e = f(a, "cfd.patches[0]").unwrap_err();
                assert!(e.to_string().starts_with("cfd.patches[0]:"), "{a:?}: {e}");
            }
            assert!(patch_regex(&["wing", a], "cfd.patches").is_err(), "{a:?}");
        }
        let e = patch_name("#codeStream", "cfd.patches[0]").unwrap_err();
        assert!(
            matches!(
                e,
                FormatError::ForbiddenChar {
                    ch: '#',
                    column: 1,
                    ..
                }
            ),
            "{e:?}"
        );
        let e = patch_list(&["wing", "tip$x"], "cfd.patches").unwrap_err();
        assert!(e.to_string().starts_with("cfd.patches[1]:"), "{e}");
    }

    #[test]
    fn names_and_paths_accepted() {
        assert_eq!(
            patch_regex(&["wing", "tip"], "p").unwrap().as_str(),
            "\"(wing|tip)\""
        );
        assert_eq!(
            patch_list(&["wing", "tip"], "p").unwrap().as_str(),
            "(wing tip)"
        );
        assert_eq!(
            word("SpalartAllmaras", "m").unwrap().as_str(),
            "SpalartAllmaras"
        );
        assert_eq!(word("libforces.so", "m").unwrap().as_str(), "libforces.so");
        assert_eq!(
            quoted_file_name("wing.eMesh", "f").unwrap().as_str(),
            "\"wing.eMesh\""
        );
        assert_eq!(
            path("/tmp/a/b.stl", "p").unwrap().as_str(),
            "\"/tmp/a/b.stl\""
        );
        assert!(path("a//b", "p").is_err());
        assert!(path("a/../b", "p").is_err());
        assert!(path("a/#include", "p").is_err());
        assert!(word("a..b", "w").is_err());
        assert!(file_name(".hidden", "f").is_err());
        assert!(file_name("-rf", "f").is_err());
        let long = "a".repeat(200);
        assert!(matches!(word(&long, "w"), Err(FormatError::TooLong { .. })));
    }
}
