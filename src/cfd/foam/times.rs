//! Time directories. OpenFOAM names every written time of a case, and every output segment
//! of a function object (`postProcessing/<fo>/<start time>/`), by its time: `0`, `0.8`,
//! `1e-05`. Every listing of times in the program (resume in the case directories, stitching
//! of force segments) goes through [`time_dirs_of`].

use std::ffi::{OsStr, OsString};
use std::io;
use std::path::{Path, PathBuf};

/// The time a directory name stands for: a finite number (`0`, `0.8`, `1e-05`), else `None`.
pub fn time_of(name: &OsStr) -> Option<f64> {
    let t = name.to_str()?.parse::<f64>().ok()?;
    t.is_finite().then_some(t)
}

/// The time directories among the entries of one directory, given as (name, whether it is a
/// directory): (time, name), ascending by time.
pub fn time_dirs_of(entries: impl IntoIterator<Item = (OsString, bool)>) -> Vec<(f64, String)> {
    let mut v: Vec<(f64, String)> = entries
        .into_iter()
        .filter(|(_, is_dir)| *is_dir)
        .filter_map(|(name, _)| Some((time_of(&name)?, name.into_string().ok()?)))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// The time directories of `dir` on disk: (time, name), ascending; none when `dir` does not
/// exist.
pub fn time_dirs(dir: &Path) -> io::Result<Vec<(f64, String)>> {
    let rd = match std::fs::read_dir(dir) {
        Ok(rd) => rd,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e),
    };
    let mut entries = Vec::new();
    for e in rd {
        let e = e?;
        entries.push((e.file_name(), e.path().is_dir()));
    }
    Ok(time_dirs_of(entries))
}

/// Whether two times are the same time: equal within 1e-9 relative (1e-9 absolute below 1).
pub fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

/// The time directory of `dir` at time `t` (see [`same_time`]), if there is one.
pub fn time_dir_at(dir: &Path, t: f64) -> io::Result<Option<PathBuf>> {
    Ok(time_dirs(dir)?
        .into_iter()
        .find(|(x, _)| same_time(*x, t))
        .map(|(_, n)| dir.join(n)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numeric_directories_only_in_time_order() {
        let d = tempfile::tempdir().unwrap();
        for n in ["0", "0.8", "1e-05", "10", "constant", "nan", "inf"] {
            std::fs::create_dir(d.path().join(n)).unwrap();
        }
        std::fs::write(d.path().join("0.5"), "a file, not a time").unwrap();
        let names: Vec<String> = time_dirs(d.path())
            .unwrap()
            .into_iter()
            .map(|(_, n)| n)
            .collect();
        assert_eq!(names, ["0", "1e-05", "0.8", "10"]);
        assert!(time_dirs(&d.path().join("absent")).unwrap().is_empty());
        assert_eq!(
            time_dir_at(d.path(), 0.8 + 1e-12).unwrap(),
            Some(d.path().join("0.8"))
        );
    }
}
