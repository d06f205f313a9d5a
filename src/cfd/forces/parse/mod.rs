//! Streaming parser for one force/coefficient file of any OpenFOAM dialect.
//!
//! The file is read line by line from a [`BufRead`] with one reused line buffer (no
//! whole-file load, no allocation per row). Columns are mapped by the names on the last
//! `# Time ...` comment line, never by position:
//!
//! | header item | expands to |
//! |---|---|
//! | `(total_x total_y total_z)` (ESI ≤ v2112) or `total_x` (ESI ≥ v2206) | vector columns of the file's quantity (`# Force` / `# Moment`) |
//! | `forces(pressure viscous porous)`, `moment(s)(…)`, `localForces(…)`, `localMoments(…)` (Foundation; commas in 2.x) | 3 columns per group member |
//! | `CofR` (Foundation v12 `movingForces`) | 3 columns |
//! | `Cd`, `Cl(f)`, `CmPitch`, … | one scalar column each |
//!
//! Data rows are split on blanks, tabs, parentheses and commas, which covers every layout
//! (including 2.1's nested `(((p) (v)) ((p) (v)))`); the number count must match the header.
//!
//! - [`reader`]: the buffer loop and the per-line state ([`parse_reader`]);
//! - [`header`]: the `# Time` header, the file kind and the [`Dialect`];
//! - [`columns`]: what a header column is ([`Column`]);
//! - [`resolve`]: what the caller keeps ([`Request`]) mapped onto the columns;
//! - [`row`]: splitting a data row into fields; [`number`]: the fast number parser;
//! - [`fuzz`]: the fuzzing harness.

pub mod columns;
#[doc(hidden)]
pub mod fuzz;
pub mod header;
pub mod number;
pub mod reader;
pub mod resolve;
pub mod row;

pub use columns::{Column, Component, Quantity};
#[doc(hidden)]
pub use fuzz::fuzz_one;
pub use header::{Dialect, Header};
pub use reader::{FileSummary, LINE_LIMIT, META_LIMIT, parse_reader};
pub use resolve::Request;

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::cfd::forces::ForceError;

    type Rows = Vec<(f64, Vec<f64>)>;

    fn run(text: &str, name: &str, req: &Request) -> Result<(FileSummary, Rows), ForceError> {
        let mut rows = Vec::new();
        let s = parse_reader(text.as_bytes(), Path::new(name), req, |t, v| {
            rows.push((t, v.to_vec()))
        })?;
        Ok((s, rows))
    }

    #[test]
    fn real_v1912_force_row() {
        // A row v1912 wrote (writePrecision 8): total = pressure + viscous to the printed precision.
        let text = "# Force         \n# CofR          : (1.50000000e-01 0.00000000e+00 0.00000000e+00)\n#\n# Time          \t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n0.001           \t(1.22761255e+01 1.02661584e-01 5.68342768e+01)\t(1.06296169e+01 1.27450757e-01 5.68207150e+01)\t(1.64650860e+00 -2.47891723e-02 1.35618151e-02)\n";
        let (s, rows) = run(text, "force.dat", &Request::force()).unwrap();
        let h = s.header.unwrap();
        assert_eq!(h.dialect, Dialect::EsiVectorParenthesised);
        assert_eq!(h.columns.len(), 9);
        assert_eq!(
            rows,
            vec![(0.001, vec![12.2761255, 0.102661584, 56.8342768])]
        );
        assert_eq!(h.meta[0].0, "CofR");
    }

    #[test]
    fn header_parenthesised_coefficient_names_stay_whole() {
        let text = "# Time\tCd\tCs\tCl\tCmRoll\tCmPitch\tCmYaw\tCd(f)\tCd(r)\tCs(f)\tCs(r)\tCl(f)\tCl(r)\n";
        let (s, _) = run(text, "coefficient.dat", &Request::default()).unwrap();
        let h = s.header.unwrap();
        assert_eq!(h.dialect, Dialect::EsiCoefficientV1906);
        assert_eq!(h.columns[6], Column::Scalar("Cd(f)".into()));
    }

    #[test]
    fn unbalanced_header_is_a_located_error() {
        let e = run("# Time (total_x total_y\n", "force.dat", &Request::force()).unwrap_err();
        assert!(matches!(e, ForceError::BadHeader { line: 1, .. }), "{e}");
    }

    const V1912: &str = "# Force\n# CofR : (0 0 0)\n#\n# Time\t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n0.001\t(1 2 3)\t(0.5 1 1.5)\t(0.5 1 1.5)\n0.002\t(4 5 6)\t(2 2.5 3)\t(2 2.5 3)\n";

    #[test]
    fn tiny_buffers_give_the_same_rows() {
        // Lines straddling buffer refills take the copy path; CRLF is accepted.
        let crlf = V1912.replace('\n', "\r\n");
        for cap in [1, 2, 7, 64, 4096] {
            for text in [V1912, crlf.as_str()] {
                let mut rows = Vec::new();
                let r = std::io::BufReader::with_capacity(cap, text.as_bytes());
                let s = parse_reader(r, Path::new("force.dat"), &Request::force(), |t, v| {
                    rows.push((t, v.to_vec()))
                })
                .unwrap();
                assert!(s.warnings.is_empty());
                assert_eq!(
                    rows,
                    vec![(0.001, vec![1.0, 2.0, 3.0]), (0.002, vec![4.0, 5.0, 6.0])],
                    "cap {cap}"
                );
            }
        }
    }

    #[test]
    fn located_errors_for_bad_rows() {
        let req = Request::force();
        // Garbage in a column that is not kept is still an error.
        let t = V1912.replace("(2 2.5 3)", "(2 x 3)");
        let e = run(&t, "force.dat", &req).unwrap_err();
        assert!(
            matches!(&e, ForceError::BadNumber { line: 6, field: 5, name, .. } if name == "force_pressure_y"),
            "{e}"
        );
        let t = V1912.replace("(4 5 6)", "(4 5)");
        let e = run(&t, "force.dat", &req).unwrap_err();
        assert!(
            matches!(
                e,
                ForceError::FieldCount {
                    line: 6,
                    expected: 10,
                    found: 9,
                    ..
                }
            ),
            "{e}"
        );
        let e = run("0.1 1 2 3\n", "force.dat", &req).unwrap_err();
        assert!(
            matches!(e, ForceError::MissingHeader { line: 1, .. }),
            "{e}"
        );
        let t = V1912.replace("0.002", "0.0005");
        let e = run(&t, "force.dat", &req).unwrap_err();
        assert!(
            matches!(e, ForceError::TimeBackwards { line: 6, .. }),
            "{e}"
        );
        let t = V1912.replace("(0.5 1 1.5)", "(0.5 inf 1.5)");
        let e = run(&t, "force.dat", &req).unwrap_err();
        assert!(matches!(e, ForceError::NonFinite { line: 5, .. }), "{e}");
    }

    #[test]
    fn moment_request_on_a_force_file_names_the_columns() {
        let req = Request {
            moment: true,
            ..Default::default()
        };
        let e = run(V1912, "force.dat", &req).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("force.dat:4:") && m.contains("force_total_x"),
            "{m}"
        );
    }

    #[test]
    fn reading_stops_after_until() {
        let req = Request {
            until: Some(0.001),
            ..Request::force()
        };
        // The row after `until` is garbage beyond its time: it is never parsed further.
        let text = format!("{V1912}0.003\t(x)\n");
        let (s, rows) = run(&text, "force.dat", &req).unwrap();
        assert_eq!(rows, vec![(0.001, vec![1.0, 2.0, 3.0])]);
        assert_eq!((s.rows, s.past_until), (1, Some(0.002)));
        // What was read ends where the row after `until` starts.
        let kept = &text[..s.bytes as usize];
        assert!(
            kept.ends_with("\n") && text[kept.len()..].starts_with("0.002"),
            "{kept}"
        );
        // Within round-off of `until`, a row still counts.
        let req = Request {
            until: Some(0.0019999999999999),
            ..Request::force()
        };
        let (s, _) = run(V1912, "force.dat", &req).unwrap();
        assert_eq!(
            (s.rows, s.past_until, s.bytes),
            (2, None, V1912.len() as u64)
        );
    }

    #[test]
    fn a_repeated_time_keeps_the_later_row_and_warns_when_it_differs() {
        let last = "0.002\t(4 5 6)\t(2 2.5 3)\t(2 2.5 3)\n";
        // runTimeControl's duplicate final row: one row kept, nothing to warn about.
        let (s, rows) = run(&format!("{V1912}{last}"), "force.dat", &Request::force()).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!((s.rows, s.repeated_time_rows), (2, 1));
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
        // Other values at the same time: the later row is kept, with a warning naming its line.
        let other = "0.002\t(7 8 9)\t(3 4 4.5)\t(4 4 4.5)\n";
        let (s, rows) = run(&format!("{V1912}{other}"), "force.dat", &Request::force()).unwrap();
        assert_eq!(rows[1], (0.002, vec![7.0, 8.0, 9.0]));
        assert_eq!(s.warnings.len(), 1);
        assert_eq!(s.warnings[0].line, Some(7));
        assert!(
            s.warnings[0].message.contains("later row"),
            "{:?}",
            s.warnings
        );
    }

    #[test]
    fn an_overlong_line_is_refused_without_holding_it() {
        // A line straddling buffer refills (carried) and one inside one buffer fill.
        let long = "1".repeat(LINE_LIMIT);
        for cap in [64, 1 << 17] {
            let text = format!("{V1912}0.003 {long}\n");
            let r = std::io::BufReader::with_capacity(cap, text.as_bytes());
            let e =
                parse_reader(r, Path::new("force.dat"), &Request::force(), |_, _| {}).unwrap_err();
            assert!(
                matches!(e, ForceError::LineTooLong { line: 7, .. }),
                "cap {cap}: {e}"
            );
        }
        // A line just under the limit is read (and fails as a row, not as a line).
        let text = format!("{V1912}0.003 {}\n", "1 ".repeat((LINE_LIMIT - 7) / 2));
        let e = run(&text, "force.dat", &Request::force()).unwrap_err();
        assert!(matches!(e, ForceError::FieldCount { line: 7, .. }), "{e}");
    }

    #[test]
    fn rows_beyond_the_limit_are_refused() {
        let req = Request {
            row_limit: Some(1),
            ..Request::force()
        };
        let e = run(V1912, "force.dat", &req).unwrap_err();
        assert!(
            matches!(
                e,
                ForceError::TooManyRows {
                    line: 6,
                    limit: 1,
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.to_string().contains("force.dat:6: more than 1 rows"),
            "{e}"
        );
        // The limit counts rows handed on: a repeated time is not one more.
        let req = Request {
            row_limit: Some(2),
            ..Request::force()
        };
        let last = "0.002\t(4 5 6)\t(2 2.5 3)\t(2 2.5 3)\n";
        let (s, _) = run(&format!("{V1912}{last}"), "force.dat", &req).unwrap();
        assert_eq!(s.rows, 2);
    }

    #[test]
    fn header_entries_are_capped() {
        let many: String = (0..1000).map(|i| format!("# k{i} : v\n")).collect();
        let (s, rows) = run(&format!("{many}{V1912}"), "force.dat", &Request::force()).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(s.header.unwrap().meta.len(), META_LIMIT);
    }
}
