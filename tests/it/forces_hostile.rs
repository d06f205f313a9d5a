//! Recordings read, never trusted: a symbolic link inside a recording is refused, never
//! followed, and nothing of it is copied; a corrupt force history (a gap, a missing phase, an
//! overlong line) fails naming the file and what is wrong; rows past the run's end time are
//! neither read nor copied; OpenFOAM's repeated final row is taken once, silently. Each case
//! is a copy of the shipped smoke recording (rows every 0.001 s, `forces/0/` for the morph
//! 0.001..0.02 s, `forces/0.02/` for the settle 0.021..0.04 s), broken in a scratch directory.

use std::os::unix::fs::symlink;
use std::path::{Path, PathBuf};

use pipeline::cfd::forces::{self, ForceError, RunTimes, canned};

use crate::util::{BIN, copy_dir, describe, repo, scratch, text};

/// The smoke run's times (`pipelines/span_extension_smoke.yaml`).
const SMOKE: RunTimes = RunTimes {
    duration: 0.02,
    settle: 0.02,
    time_step: 0.001,
};

/// A scratch copy of the smoke recording: (scratch dir, recording dir inside it).
fn smoke_copy(name: &str) -> (tempfile::TempDir, PathBuf) {
    let tmp = scratch(name);
    let rec = tmp.path().join("recording");
    copy_dir(
        &repo().join("openfoam_cases").join("span_extension_smoke"),
        &rec,
    );
    (tmp, rec)
}

/// The morph and settle force files of a smoke recording.
fn morph_file(rec: &Path) -> PathBuf {
    rec.join("postProcessing/forces/0/force.dat")
}
fn settle_file(rec: &Path) -> PathBuf {
    rec.join("postProcessing/forces/0.02/force.dat")
}

/// Keep the header and the rows of `path` with time ≤ `last` (a file truncated mid-way).
fn truncate_after(path: &Path, last: f64) {
    let text = std::fs::read_to_string(path).unwrap();
    let kept: String = text
        .lines()
        .filter(|l| {
            l.starts_with('#')
                || l.split_whitespace()
                    .next()
                    .and_then(|t| t.parse::<f64>().ok())
                    .is_some_and(|t| t <= last)
        })
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(path, kept).unwrap();
}

/// Replay `rec` into a fresh case directory: the error (it must fail).
fn replay_error(rec: &Path) -> ForceError {
    let case = tempfile::tempdir().unwrap();
    let e = canned::materialise(case.path(), rec, &SMOKE).unwrap_err();
    // Nothing was copied from a recording that failed its checks.
    assert!(
        !case.path().join("postProcessing").exists(),
        "{e}: files were copied"
    );
    e
}

/// `pipeline run` of the smoke spec on the recording `rec` with the canned backend: it must
/// fail with exit 1; its stderr.
fn run_fails(tmp: &Path, rec: &Path) -> String {
    let spec = std::fs::read_to_string(repo().join("pipelines/span_extension_smoke.yaml"))
        .unwrap()
        .replace("cfd:\n", &format!("cfd:\n  recording: {}\n", rec.display()));
    let spec_path = tmp.join("span_extension_smoke.yaml");
    std::fs::write(&spec_path, spec).unwrap();
    let out = std::process::Command::new(BIN)
        .arg("run")
        .arg(&spec_path)
        .args(["--aero", "canned", "--work-dir"])
        .arg(tmp.join("work"))
        .env("PATH", "/usr/bin:/bin")
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", describe(&out));
    text(&out.stderr)
}

#[test]
fn a_link_to_the_root_directory_is_refused_and_nothing_is_copied() {
    let (tmp, rec) = smoke_copy("link_root");
    let link = rec.join("postProcessing/forces/0/host");
    symlink("/", &link).unwrap();
    let e = replay_error(&rec);
    assert!(matches!(e, ForceError::Symlink { .. }), "{e}");
    let m = e.to_string();
    assert!(
        m.contains(&link.display().to_string()) && m.contains("symbolic link (to `/`)"),
        "{m}"
    );
    // Through the binary: exit 1, the link named, nothing of the host in the work directory.
    let err = run_fails(tmp.path(), &rec);
    assert!(
        err.contains(&link.display().to_string()) && err.contains("symbolic link"),
        "{err}"
    );
    let copied = walk(&tmp.path().join("work"));
    assert!(
        copied
            .iter()
            .all(|p| !p.ends_with("shadow") && !p.ends_with("passwd") && !p.ends_with("host")),
        "{copied:?}"
    );
}

/// Every path under `dir` (links not followed).
fn walk(dir: &Path) -> Vec<PathBuf> {
    walkdir::WalkDir::new(dir)
        .into_iter()
        .filter_map(Result::ok)
        .map(|e| e.path().to_path_buf())
        .collect()
}

#[test]
fn a_force_file_linked_from_outside_is_refused() {
    let (tmp, rec) = smoke_copy("link_file");
    // The real bytes, outside the recording: a link to them must not be read.
    let outside = tmp.path().join("elsewhere.dat");
    std::fs::rename(settle_file(&rec), &outside).unwrap();
    symlink(&outside, settle_file(&rec)).unwrap();
    let e = replay_error(&rec);
    let m = e.to_string();
    assert!(
        m.contains(&settle_file(&rec).display().to_string())
            && m.contains(&format!("symbolic link (to `{}`)", outside.display())),
        "{m}"
    );
    // A linked function-object directory or provenance file: refused the same way.
    for (victim, what) in [
        (
            rec.join("postProcessing/forces"),
            "function-object directory",
        ),
        (rec.join("provenance.json"), "provenance file"),
    ] {
        let (_t, rec2) = smoke_copy("link_dir");
        let victim = rec2.join(victim.strip_prefix(&rec).unwrap());
        let moved = tmp
            .path()
            .join(format!("moved_{}", victim.file_name().unwrap().display()));
        std::fs::rename(&victim, &moved).unwrap();
        symlink(&moved, &victim).unwrap();
        let e = replay_error(&rec2);
        assert!(
            matches!(&e, ForceError::Symlink { link, .. } if *link == victim),
            "{what}: {e}"
        );
        std::fs::remove_dir_all(&moved)
            .or_else(|_| std::fs::remove_file(&moved))
            .unwrap();
    }
}

#[test]
fn a_fifo_is_not_opened_as_a_force_file() {
    let (_tmp, rec) = smoke_copy("fifo");
    std::fs::remove_file(settle_file(&rec)).unwrap();
    let st = std::process::Command::new("mkfifo")
        .arg(settle_file(&rec))
        .status()
        .unwrap();
    assert!(st.success());
    let e = replay_error(&rec);
    assert!(
        matches!(&e, ForceError::NotRegular { path } if *path == settle_file(&rec)),
        "{e}"
    );
}

#[test]
fn a_truncated_segment_is_a_gap_naming_its_times_and_files() {
    let (tmp, rec) = smoke_copy("gap");
    truncate_after(&morph_file(&rec), 0.009);
    let m = replay_error(&rec).to_string();
    let expected = [
        "gap in the morph phase (0 to 0.02 s)".to_string(),
        format!("from t = 0.009 s (in {})", morph_file(&rec).display()),
        format!("to t = 0.021 s (in {})", settle_file(&rec).display()),
        "0.012 s apart, more than the 0.003 s allowed".to_string(),
    ];
    for x in &expected {
        assert!(m.contains(x.as_str()), "`{x}` not in: {m}");
    }
    let err = run_fails(tmp.path(), &rec);
    assert!(expected.iter().all(|x| err.contains(x.as_str())), "{err}");
}

#[test]
fn a_history_ending_early_is_a_gap_to_the_phase_end() {
    let (_tmp, rec) = smoke_copy("short");
    truncate_after(&settle_file(&rec), 0.03);
    let m = replay_error(&rec).to_string();
    assert!(
        m.contains("gap in the settle phase (0.02 to 0.04 s)")
            && m.contains(&format!(
                "from t = 0.03 s (in {})",
                settle_file(&rec).display()
            ))
            && m.contains("to t = 0.04 s (the phase end; the history stops before it)"),
        "{m}"
    );
}

#[test]
fn an_empty_first_segment_is_a_missing_morph_phase() {
    for (name, body) in [("header_only", None), ("empty_file", Some(""))] {
        let (tmp, rec) = smoke_copy(name);
        match body {
            None => truncate_after(&morph_file(&rec), -1.0),
            Some(b) => std::fs::write(morph_file(&rec), b).unwrap(),
        }
        let e = replay_error(&rec);
        assert!(
            matches!(e, ForceError::PhaseNotCovered { phase: "morph", .. }),
            "{name}: {e}"
        );
        let m = e.to_string();
        let expected = [
            "no row in the morph phase (0 to 0.02 s)".to_string(),
            format!("{} (no rows)", morph_file(&rec).display()),
            "rows from 0.021 to 0.04 s".to_string(),
        ];
        for x in &expected {
            assert!(m.contains(x.as_str()), "{name}: `{x}` not in: {m}");
        }
        if body.is_none() {
            let err = run_fails(tmp.path(), &rec);
            assert!(expected.iter().all(|x| err.contains(x.as_str())), "{err}");
        }
    }
}

#[test]
fn an_overlong_line_is_refused_naming_file_and_line() {
    let (_tmp, rec) = smoke_copy("long_line");
    let mut text = std::fs::read_to_string(morph_file(&rec)).unwrap();
    text.insert_str(
        text.find("\n0.002").unwrap() + 1,
        &format!("0.0015 {}\n", "1".repeat(1 << 20)),
    );
    std::fs::write(morph_file(&rec), text).unwrap();
    let m = replay_error(&rec).to_string();
    assert!(
        m.contains(&format!(
            "{}:6: line longer than",
            morph_file(&rec).display()
        )),
        "{m}"
    );
}

/// A force row at time `t`, in the recording's layout.
fn row(t: f64) -> String {
    format!(
        "{t:<18}\t(1.0e+01 1.0e+00 6.0e+01)\t(9.0e+00 1.0e+00 6.0e+01)\t(1.0e+00 0.0e+00 0.0e+00)\n"
    )
}

#[test]
fn rows_past_the_end_time_are_neither_read_nor_copied() {
    let (_tmp, rec) = smoke_copy("past_end");
    let original = std::fs::read(settle_file(&rec)).unwrap();
    let expected = forces::read_run(&rec, &SMOKE).unwrap();
    // 200 000 rows after the end time, then garbage that would fail if it were parsed.
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(settle_file(&rec))
        .unwrap();
    use std::io::Write;
    for i in 1..=200_000 {
        f.write_all(row(0.04 + i as f64 * 1e-3).as_bytes()).unwrap();
    }
    f.write_all(b"not a row\n").unwrap();
    drop(f);
    let case = tempfile::tempdir().unwrap();
    let out = canned::materialise(case.path(), &rec, &SMOKE).unwrap();
    // Only what the run parses is copied: the force files, up to the end time.
    let mut files: Vec<String> = out.files.iter().map(|p| p.display().to_string()).collect();
    files.sort();
    assert_eq!(
        files,
        [
            "postProcessing/forces/0.02/force.dat",
            "postProcessing/forces/0/force.dat"
        ]
    );
    let copied = std::fs::read(case.path().join("postProcessing/forces/0.02/force.dat")).unwrap();
    assert!(
        copied == original,
        "the settle file was not copied exactly up to the end time"
    );
    let replayed = forces::read_run(case.path(), &SMOKE).unwrap();
    assert_eq!(replayed.time, expected.time);
    assert_eq!(replayed.values, expected.values);
    let read = forces::read_run(&rec, &SMOKE).unwrap();
    assert_eq!(read.time, expected.time);
    assert_eq!(read.segments[1].past_until, Some(0.041));
}

#[test]
fn a_repeated_final_row_is_taken_once_without_a_warning() {
    let (_tmp, rec) = smoke_copy("repeated_last");
    let expected = forces::read_run(&rec, &SMOKE).unwrap();
    let text = std::fs::read_to_string(settle_file(&rec)).unwrap();
    let last = text.lines().last().unwrap().to_string();
    std::fs::write(settle_file(&rec), format!("{text}{last}\n")).unwrap();
    let read = forces::read_run(&rec, &SMOKE).unwrap();
    assert_eq!(read.time, expected.time);
    assert_eq!(read.values, expected.values);
    assert!(read.warnings.is_empty(), "{:?}", read.warnings);
    let case = tempfile::tempdir().unwrap();
    canned::materialise(case.path(), &rec, &SMOKE).unwrap();
    let replayed = forces::read_run(case.path(), &SMOKE).unwrap();
    assert_eq!(replayed.values, expected.values);
}

#[test]
fn rows_denser_than_the_time_step_are_refused() {
    let (_tmp, rec) = smoke_copy("dense");
    let text = std::fs::read_to_string(morph_file(&rec)).unwrap();
    let header: String = text.lines().take(4).map(|l| format!("{l}\n")).collect();
    // A million rows would fit before the end time at 1e-8 s apart; the limit is twice the
    // run's 40 steps, plus 16.
    let rows: String = (1..=1000).map(|i| row(i as f64 * 1e-8)).collect();
    std::fs::write(morph_file(&rec), format!("{header}{rows}")).unwrap();
    let e = replay_error(&rec);
    assert!(
        matches!(e, ForceError::TooManyRows { limit: 96, .. }),
        "{e}"
    );
    let m = e.to_string();
    assert!(
        m.contains(&format!(
            "{}:101: more than 96 rows up to the run's end time 0.04 s",
            morph_file(&rec).display()
        )),
        "{m}"
    );
}
