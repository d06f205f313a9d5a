//! The parser and stitcher on every dialect fixture (openfoam_cases/fixtures/README.md gives
//! the analytic values the fixtures were written from).

use std::path::PathBuf;

use pipeline::cfd::forces::tree::Disk;
use pipeline::cfd::forces::{self, Dialect, ForceError, ForceQuery, Request, stitch};

fn fixture(name: &str) -> PathBuf {
    crate::util::repo()
        .join("openfoam_cases/fixtures")
        .join(name)
}

/// Analytic total force of the fixtures, N.
fn force(t: f64) -> [f64; 3] {
    [
        2.0 + 0.5 * t,
        0.05 * (10.0 * t).sin() - 0.01,
        50.02 + 30.0 * t,
    ]
}

/// Analytic moment M = r × F, r = (0.1, 0.6, 0) m.
fn moment(t: f64) -> [f64; 3] {
    let f = force(t);
    [0.6 * f[2], -0.1 * f[2], 0.1 * f[1] - 0.6 * f[0]]
}

/// Print rounding of `digits` significant digits on each of `parts` summed terms, plus 1e-12.
fn tol(x: f64, digits: i32, parts: f64) -> f64 {
    parts * 0.5 * 10f64.powi(1 - digits) * x.abs().max(1.0) + 1e-12
}

fn check_history(h: &forces::History, digits: i32, with_moments: bool) {
    assert_eq!(h.len(), 25, "rows {:?}", h.time);
    for (i, &t) in h.time.iter().enumerate() {
        let expect_t = 0.01 * (i + 1) as f64;
        assert!((t - expect_t).abs() < 1e-12, "row {i}: t {t}");
        let f = force(t);
        let row = h.row(i);
        for k in 0..3 {
            // Parts (pressure, viscous, porous) are printed separately: up to 3 rounding errors.
            assert!(
                (row[k] - f[k]).abs() <= tol(f[k], digits, 3.0),
                "t {t} F[{k}] {} vs {} (segment {:?})",
                row[k],
                f[k],
                h.segment_of(i).map(|s| &s.path)
            );
        }
        if with_moments {
            let m = moment(t);
            for k in 0..3 {
                assert!(
                    (row[3 + k] - m[k]).abs() <= tol(m[k], digits, 6.0),
                    "t {t} M[{k}] {} vs {}",
                    row[3 + k],
                    m[k]
                );
            }
        }
    }
}

fn read(name: &str, moments: bool) -> forces::History {
    forces::read_case(
        &fixture(name),
        &ForceQuery {
            function_object: None,
            moments,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn every_force_dialect_stitches_to_the_analytic_history() {
    let cases: &[(&str, i32, Dialect)] = &[
        ("esi-v1812", 7, Dialect::EsiVectorParenthesised),
        ("esi-v1912", 9, Dialect::EsiVectorParenthesised),
        ("esi-v2406", 7, Dialect::EsiVectorPlain),
        ("org-v2.1", 7, Dialect::FoundationForcesComma),
        ("org-v2.2", 7, Dialect::FoundationForcesComma),
        ("org-v4", 7, Dialect::FoundationForces3Group),
        ("org-v8", 7, Dialect::FoundationForces3Group),
        ("org-v11", 7, Dialect::FoundationForces2Group),
        ("org-v12-moving", 7, Dialect::FoundationMovingForces),
        ("crlf", 9, Dialect::EsiVectorParenthesised),
        ("precision12", 13, Dialect::EsiVectorParenthesised),
    ];
    for &(name, digits, dialect) in cases {
        // The pathological fixtures have force.dat only.
        let moments = !matches!(name, "crlf" | "precision12");
        let h = read(name, moments);
        check_history(&h, digits, moments);
        assert!(
            h.segments.len() >= 2,
            "{name}: {} segments",
            h.segments.len()
        );
        for s in &h.segments {
            assert_eq!(s.dialect, Some(dialect), "{name}: {}", s.path.display());
        }
        // Only the Foundation <= v4 fixture repeats times (its local-coordinate rows).
        let repeated = h.warnings.iter().any(|w| w.message.contains("repeated"));
        assert_eq!(repeated, name == "org-v4", "{name}: {:?}", h.warnings);
    }
}

#[test]
fn newer_segment_wins_and_provenance_is_kept() {
    let h = read("esi-v1912", false);
    // 0/force.dat (superseded entirely by the rerun 0/force_0.dat), then 0.1/force.dat.
    let names: Vec<String> = h
        .segments
        .iter()
        .map(|s| {
            s.path
                .strip_prefix(fixture("esi-v1912"))
                .unwrap()
                .display()
                .to_string()
        })
        .collect();
    assert_eq!(
        names,
        [
            "postProcessing/forces/0/force.dat",
            "postProcessing/forces/0/force_0.dat",
            "postProcessing/forces/0.1/force.dat"
        ]
    );
    let kept: Vec<usize> = h.segments.iter().map(|s| s.rows_kept).collect();
    let rows_read: Vec<usize> = h.segments.iter().map(|s| s.rows_read).collect();
    assert_eq!(rows_read, [5, 14, 15]);
    assert_eq!(kept, [0, 10, 15]);
    assert_eq!(h.segment_of(9).unwrap().suffix, Some(0.0));
    assert_eq!(h.segment_of(10).unwrap().dir_time, 0.1);

    // Foundation v9+: the restart file starts at its start time, the old row at 0.1 goes.
    let h = read("org-v11", false);
    let kept: Vec<usize> = h.segments.iter().map(|s| s.rows_kept).collect();
    assert_eq!(kept, [9, 16]);
    // ESI same-time rerun: 0.1/force_0.1.dat replaces 0.1/force.dat completely.
    let h = read("esi-v2406", false);
    let kept: Vec<usize> = h.segments.iter().map(|s| s.rows_kept).collect();
    assert_eq!(kept, [10, 0, 15]);
}

#[test]
fn truncated_last_line_is_dropped_with_a_warning() {
    let h = read("truncated", false);
    assert_eq!(h.len(), 24);
    assert!((h.time[23] - 0.24).abs() < 1e-12);
    let w: Vec<String> = h.warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("0.1/force.dat:19:") && w[0].contains("no newline"),
        "{w:?}"
    );
}

#[test]
fn nan_row_fails_naming_file_line_and_field() {
    let e = forces::read_case(&fixture("nan"), &ForceQuery::default()).unwrap_err();
    match &e {
        ForceError::NonFinite {
            path,
            line,
            field,
            name,
            ..
        } => {
            assert!(path.ends_with("0.1/force.dat"), "{e}");
            assert_eq!(*line, 9);
            assert_eq!(*field, 3);
            assert_eq!(name, "force_total_z");
        }
        other => panic!("expected NonFinite, got {other}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("force.dat:9:") && msg.contains("-nan"),
        "{msg}"
    );
}

fn coefficients(name: &str, fo_rel: &str, stem: &str, names: &[&str]) -> forces::History {
    let req = Request {
        force: false,
        moment: false,
        coefficients: names.iter().map(|s| s.to_string()).collect(),
        ..Default::default()
    };
    stitch::stitch(&Disk, &fixture(name).join(fo_rel), stem, &req).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn coefficient_layouts_map_by_name() {
    // (fixture, fo dir, stem, pitch-moment column name, dialect)
    let cases = [
        (
            "esi-v1812",
            "postProcessing/forceCoeffs",
            "coefficient",
            "Cm",
            Dialect::EsiCoefficientV1606,
        ),
        (
            "esi-v1912",
            "postProcessing/forceCoeffs",
            "coefficient",
            "CmPitch",
            Dialect::EsiCoefficientV1906,
        ),
        (
            "org-v4",
            "postProcessing/forceCoeffs",
            "forceCoeffs",
            "Cm",
            Dialect::FoundationForceCoeffsDuplicatedHeader,
        ),
        (
            "org-v8",
            "postProcessing/forceCoeffs",
            "forceCoeffs",
            "Cm",
            Dialect::FoundationForceCoeffs,
        ),
    ];
    for (name, fo, stem, cm, dialect) in cases {
        let h = coefficients(name, fo, stem, &["Cl", "Cd", cm, "Cl(f)", "Cl(r)"]);
        assert_eq!(h.len(), 25, "{name}");
        assert_eq!(h.segments[0].dialect, Some(dialect), "{name}");
        for i in 0..h.len() {
            let t = h.time[i];
            let r = h.row(i);
            let digits = if name == "esi-v1912" { 9 } else { 7 };
            assert!(
                (r[0] - (0.3 + 0.2 * t)).abs() <= tol(r[0], digits, 1.0),
                "{name} Cl"
            );
            assert!(
                (r[1] - (0.05 + 0.01 * t)).abs() <= tol(r[1], digits, 1.0),
                "{name} Cd"
            );
            assert!(
                (r[2] - (-0.01 - 0.02 * t)).abs() <= tol(r[2], digits, 1.0),
                "{name} Cm"
            );
            // Front/rear split: Cl(f) = Cl/2 + Cm, Cl(r) = Cl/2 - Cm.
            assert!(
                (r[3] - (r[0] / 2.0 + r[2])).abs() <= tol(1.0, digits, 3.0),
                "{name} Cl(f)"
            );
            assert!(
                (r[4] - (r[0] / 2.0 - r[2])).abs() <= tol(1.0, digits, 3.0),
                "{name} Cl(r)"
            );
        }
    }
    // v2206+: a sorted, user-selected subset.
    let h = coefficients(
        "esi-v2406",
        "postProcessing/forceCoeffs",
        "coefficient",
        &["CmPitch", "Cl"],
    );
    assert_eq!(h.segments[0].dialect, Some(Dialect::EsiCoefficientV2206));
    assert!((h.row(24)[1] - 0.35).abs() < 1e-6 && (h.row(24)[0] + 0.015).abs() < 1e-6);
    // A coefficient the file does not have is a located error listing what it has.
    let req = Request {
        coefficients: vec!["CmRoll".into()],
        ..Default::default()
    };
    let e = stitch::stitch(
        &Disk,
        &fixture("esi-v2406").join("postProcessing/forceCoeffs"),
        "coefficient",
        &req,
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("coefficient.dat:13:") && msg.contains("Cd Cl CmPitch"),
        "{msg}"
    );
}

#[test]
fn several_function_objects_need_a_name() {
    // esi-v1812 has forces/ and forceCoeffs/; only forces/ has force output, so no ambiguity.
    let h = forces::read_case(
        &fixture("esi-v1812"),
        &ForceQuery {
            function_object: Some("forces".into()),
            moments: false,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(h.columns, ["Fx", "Fy", "Fz"]);
    let e = forces::read_case(
        &fixture("esi-v1812"),
        &ForceQuery {
            function_object: Some("forceCoeffs".into()),
            moments: false,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, ForceError::NotFound { .. }), "{e}");
}
