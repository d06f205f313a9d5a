//! The shipped recordings of real OpenFOAM runs (`openfoam_cases/<case>/`) replayed through
//! the canned backend reproduce the results of the real run they were recorded from
//! (`openfoam_cases/<case>/reference/`), and those results are physically sane.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::util::{BIN, repo};

/// Numeric CSV cells as f64 (non-numeric cells, e.g. `morph`, kept as text).
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// Every numeric cell equal within `rel` relative (1e-12 absolute floor), text cells equal.
fn assert_same(a: &Path, b: &Path, rel: f64) {
    let (ha, ra) = table(a);
    let (hb, rb) = table(b);
    assert_eq!(ha, hb, "{} vs {}: headers", a.display(), b.display());
    assert_eq!(
        ra.len(),
        rb.len(),
        "{} vs {}: row counts",
        a.display(),
        b.display()
    );
    for (i, (x, y)) in ra.iter().zip(&rb).enumerate() {
        for (j, (u, v)) in x.iter().zip(y).enumerate() {
            match (u.parse::<f64>(), v.parse::<f64>()) {
                (Ok(p), Ok(q)) => assert!(
                    (p - q).abs() <= rel * p.abs().max(q.abs()) + 1e-12,
                    "{} row {i} column {}: {p} vs {q}",
                    a.display(),
                    ha[j]
                ),
                _ => assert_eq!(u, v, "{} row {i} column {}", a.display(), ha[j]),
            }
        }
    }
}

fn replay(case: &str) -> Option<(tempfile::TempDir, PathBuf)> {
    let rec = repo().join("openfoam_cases").join(case);
    assert!(
        rec.join("provenance.json").is_file(),
        "the shipped recording {} is missing",
        rec.display()
    );
    let work = tempfile::tempdir().unwrap();
    let out = Command::new(BIN)
        .arg("run")
        .arg(repo().join("pipelines").join(format!("{case}.yaml")))
        .args(["--aero", "canned", "--work-dir"])
        .arg(work.path())
        .env("PATH", "/usr/bin:/bin") // no OpenFOAM needed
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "canned run of {case} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let results = work.path().join("results");
    Some((work, results))
}

fn replays_exactly(case: &str) {
    let Some((_work, results)) = replay(case) else {
        return;
    };
    let reference = repo().join("openfoam_cases").join(case).join("reference");
    for f in ["forces.csv", "slopes.csv", "flutter_vs_time.csv"] {
        // Same bytes in, same code: equal to round-off of the p-k refinement.
        assert_same(&results.join(f), &reference.join(f), 1e-9);
    }
    assert!(results.join("report.html").is_file());
    assert!(results.join("lift.png").is_file() && results.join("flutter_vs_time.svg").is_file());
}

#[test]
fn span_extension_recording_reproduces_the_real_run() {
    replays_exactly("span_extension");
}

#[test]
fn span_extension_smoke_recording_reproduces_the_real_run() {
    replays_exactly("span_extension_smoke");
}

/// The paper's case on the workstation mesh: lift grows with span during the morph, and the
/// lift-curve slope is close to lifting-line theory a = 2π/(1 + 2/AR), AR = 2S/c (the CFD
/// wing is a semi-span on a symmetry plane), within 25 % at every evaluation time.
#[test]
fn span_extension_recording_is_physically_sane() {
    let Some((_work, results)) = replay("span_extension") else {
        return;
    };
    let (h, rows) = table(&results.join("slopes.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let (t, s, a) = (col("time_s"), col("span_m"), col("slope_per_rad"));
    let chord = 0.6;
    for r in &rows {
        let span: f64 = r[s].parse().unwrap();
        let slope: f64 = r[a].parse().unwrap();
        let ar = 2.0 * span / chord;
        let ll = 2.0 * std::f64::consts::PI / (1.0 + 2.0 / ar);
        assert!(
            (slope - ll).abs() <= 0.25 * ll,
            "t = {}: slope {slope:.3}/rad vs lifting line {ll:.3}/rad",
            r[t]
        );
    }
    let (h, rows) = table(&results.join("flutter_vs_time.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let lift: Vec<(f64, String)> = rows
        .iter()
        .map(|r| (r[col("lift_n")].parse().unwrap(), r[col("phase")].clone()))
        .collect();
    let morph: Vec<f64> = lift
        .iter()
        .filter(|(_, p)| p == "morph")
        .map(|(l, _)| *l)
        .collect();
    assert!(morph.iter().all(|l| *l > 0.0));
    assert!(
        morph.windows(2).all(|w| w[1] > w[0]),
        "lift must grow with span: {morph:?}"
    );
    for r in &rows {
        for c in ["flutter_speed_cfd_m_s", "flutter_speed_thin_airfoil_m_s"] {
            let v: f64 = r[col(c)].parse().unwrap_or(f64::NAN);
            assert!(
                v.is_finite() && v > 0.0,
                "{c} = {} at t = {}",
                r[col(c)],
                r[0]
            );
        }
    }
}

/// `--aero canned` with a spec whose CFD inputs differ from the recording's fails before any
/// stage runs, naming each differing field with both values; `validate` says the same.
#[test]
fn a_recording_of_another_case_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("pipelines/span_extension.yaml")).unwrap();
    let edited = text
        .replace("alpha_deg: 4.0", "alpha_deg: 8.0")
        .replace("naca: \"0012\"", "naca: \"2412\"");
    assert_ne!(edited, text);
    let spec = d.path().join("span_extension.yaml");
    std::fs::write(&spec, edited).unwrap();
    let rec = repo().join("openfoam_cases/span_extension");
    let spec_text = std::fs::read_to_string(&spec).unwrap();
    std::fs::write(
        &spec,
        spec_text.replace(
            "  backend: openfoam",
            &format!("  backend: openfoam\n  recording: {}", rec.display()),
        ),
    )
    .unwrap();
    let work = d.path().join("work");
    for args in [
        vec![
            "run",
            "--aero",
            "canned",
            "--work-dir",
            work.to_str().unwrap(),
        ],
        vec!["validate", "--aero", "canned"],
    ] {
        let o = Command::new(BIN)
            .args(&args[..1])
            .arg(&spec)
            .args(&args[1..])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded: {err}");
        for line in [
            "cfd.wing.alpha_deg: spec 8.0, recording 4.0",
            "cfd.wing.naca: spec \"2412\", recording \"0012\"",
        ] {
            assert!(err.contains(line), "{args:?}: no `{line}` in: {err}");
        }
    }
    assert!(
        !work.exists(),
        "no stage ran, so no work directory was made"
    );
}
