//! The corpus of invalid specs (`tests/invalid_specs/`, one problem per file, each a shipped
//! pipeline with one edit, named after what is wrong): `pipeline validate` exits 1 and the
//! first line of stderr locates the problem, `file:line:col`, with the field its header
//! comment `# field: …` names (`-` for a syntax error, located but fieldless). A few of them
//! also fail `pipeline run` the same way before any stage runs.

use std::path::{Path, PathBuf};

use crate::util::{describe, pipeline, repo, scratch, text};

/// Every corpus file, sorted.
fn corpus() -> Vec<PathBuf> {
    let dir = repo().join("tests").join("invalid_specs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    files
}

/// The field a corpus file's header names (`None` for `-`).
fn expected_field(file: &Path) -> Option<String> {
    let text = std::fs::read_to_string(file).unwrap();
    let first = text.lines().next().unwrap_or_default();
    let field = first
        .strip_prefix("# field: ")
        .unwrap_or_else(|| panic!("{}: no `# field:` header", file.display()))
        .trim();
    (field != "-").then(|| field.to_string())
}

/// Whether `line` holds `file:L:C: ` with numbers L and C, then (when given) the field.
fn located(line: &str, file: &Path, field: Option<&str>) -> bool {
    let prefix = format!("{}:", file.display());
    let Some(at) = line.find(&prefix) else {
        return false;
    };
    let mut rest = line[at + prefix.len()..].splitn(3, ':');
    let numbers = [rest.next(), rest.next()]
        .iter()
        .all(|n| n.is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())));
    let tail = rest.next().unwrap_or_default();
    numbers && field.is_none_or(|f| tail.starts_with(&format!(" field `{f}`")))
}

/// Check one failure: exit 1, no panic, a located first line with the field.
fn check(args: &[&str], file: &Path) -> Result<(), String> {
    let out = pipeline(args);
    let stderr = text(&out.stderr);
    let first = stderr.lines().next().unwrap_or_default();
    let field = expected_field(file);
    if out.status.code() != Some(1) || stderr.contains("panicked") {
        return Err(format!("{}: {}", file.display(), describe(&out)));
    }
    if !located(first, file, field.as_deref()) {
        return Err(format!(
            "{}: expected `file:line:col: field `{}``, got: {first}",
            file.display(),
            field.unwrap_or_default()
        ));
    }
    Ok(())
}

#[test]
fn the_corpus_is_large_and_each_file_is_one_problem() {
    let files = corpus();
    assert!(files.len() >= 60, "{} files", files.len());
    for f in &files {
        expected_field(f);
    }
}

#[test]
fn validate_locates_every_problem_of_the_corpus() {
    let work = scratch("corpus_validate");
    let failures: Vec<String> = corpus()
        .iter()
        .filter_map(|f| {
            let dir = work.path().join("w");
            let args = [
                "validate",
                f.to_str().unwrap(),
                "--work-dir",
                dir.to_str().unwrap(),
            ];
            check(&args, f).err()
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn run_fails_the_same_way_before_any_stage() {
    for name in [
        "naca_0000_zero_thickness",
        "work_time_step_1e-12",
        "work_cell_size_1e-6",
        "work_1e7_speeds_by_1e7_states",
        "mass_fractions_leave_section_ii_massless",
        "k_tolerance_1e-300",
    ] {
        let f = repo()
            .join("tests")
            .join("invalid_specs")
            .join(format!("{name}.yaml"));
        let work = scratch("corpus_run");
        let dir = work.path().join("w");
        let args = [
            "run",
            f.to_str().unwrap(),
            "--work-dir",
            dir.to_str().unwrap(),
        ];
        check(&args, &f).unwrap();
        assert!(!dir.exists(), "{name}: the run created its work directory");
    }
}

#[test]
fn allow_large_accepts_a_large_but_valid_spec() {
    let f = repo()
        .join("tests")
        .join("invalid_specs")
        .join("work_time_step_1e-6.yaml");
    let work = scratch("corpus_large");
    let dir = work.path().join("w");
    let out = pipeline(&[
        "validate",
        f.to_str().unwrap(),
        "--work-dir",
        dir.to_str().unwrap(),
        "--aero",
        "stub",
        "--allow-large",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", describe(&out));
}

#[test]
fn a_work_directory_openfoam_cannot_use_is_refused_up_front() {
    let spec = crate::util::shipped("span_extension_smoke");
    let work = scratch("corpus_workdir");
    let dir = work.path().join("my runs");
    for command in ["validate", "run"] {
        let out = pipeline(&[
            command,
            spec.to_str().unwrap(),
            "--work-dir",
            dir.to_str().unwrap(),
            "--aero",
            "openfoam",
        ]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{}", describe(&out));
        assert!(
            stderr.contains("OpenFOAM cannot use a path containing a space"),
            "{stderr}"
        );
        assert!(!dir.exists(), "{command} created the work directory");
    }
    // The stub backend never hands the path to OpenFOAM.
    let out = pipeline(&[
        "validate",
        spec.to_str().unwrap(),
        "--work-dir",
        dir.to_str().unwrap(),
        "--aero",
        "stub",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", describe(&out));
}
