//! Read access to a directory tree of function-object output. Every listing and every open
//! of a force file goes through a [`Tree`], so a force source decides where its files come
//! from: the file system ([`Disk`]), a recording read in place (`canned::Recording`), or
//! files held in memory ([`Memory`], the synthetic stub).

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::fs::File;
use std::io::{BufRead, BufReader, Cursor};
use std::path::{Path, PathBuf};

use super::ForceError;
use crate::cfd::foam::times;

/// A directory tree of force output, read only.
pub trait Tree {
    /// A file opened for reading.
    type File: BufRead;
    /// The entries of `dir`: (name, whether it is a directory, symlinks followed).
    fn entries(&self, dir: &Path) -> Result<Vec<(OsString, bool)>, ForceError>;
    /// Open the file at `path` for reading.
    fn open(&self, path: &Path) -> Result<Self::File, ForceError>;
}

/// The start-time directories of `dir` (a function object's output), as (time, path),
/// ascending.
pub fn time_dirs<T: Tree + ?Sized>(
    tree: &T,
    dir: &Path,
) -> Result<Vec<(f64, PathBuf)>, ForceError> {
    let times = times::time_dirs_of(tree.entries(dir)?);
    Ok(times.into_iter().map(|(t, n)| (t, dir.join(n))).collect())
}

/// The file system as it is.
#[derive(Debug, Clone, Copy, Default)]
pub struct Disk;

impl Tree for Disk {
    type File = BufReader<File>;

    fn entries(&self, dir: &Path) -> Result<Vec<(OsString, bool)>, ForceError> {
        let rd = std::fs::read_dir(dir).map_err(|e| ForceError::io(dir, e))?;
        let mut out = Vec::new();
        for entry in rd {
            let entry = entry.map_err(|e| ForceError::io(dir, e))?;
            out.push((entry.file_name(), entry.path().is_dir()));
        }
        Ok(out)
    }

    fn open(&self, path: &Path) -> Result<Self::File, ForceError> {
        let f = File::open(path).map_err(|e| ForceError::io(path, e))?;
        Ok(BufReader::with_capacity(1 << 17, f))
    }
}

/// Files held in memory, by path; the directories are those the paths imply.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Memory {
    files: BTreeMap<PathBuf, Vec<u8>>,
}

impl Memory {
    /// Add (or replace) the file at `path`.
    pub fn insert(&mut self, path: PathBuf, bytes: Vec<u8>) {
        self.files.insert(path, bytes);
    }

    /// Every file, in path order.
    pub fn files(&self) -> impl Iterator<Item = (&Path, &[u8])> {
        self.files.iter().map(|(p, b)| (p.as_path(), b.as_slice()))
    }
}

impl Tree for Memory {
    type File = Cursor<Vec<u8>>;

    fn entries(&self, dir: &Path) -> Result<Vec<(OsString, bool)>, ForceError> {
        let mut out: Vec<(OsString, bool)> = Vec::new();
        for path in self.files.keys() {
            let Ok(rest) = path.strip_prefix(dir) else {
                continue;
            };
            let mut parts = rest.components();
            let Some(first) = parts.next() else { continue };
            let entry = (first.as_os_str().to_os_string(), parts.next().is_some());
            if !out.contains(&entry) {
                out.push(entry);
            }
        }
        if out.is_empty() {
            return Err(ForceError::io(dir, std::io::ErrorKind::NotFound.into()));
        }
        Ok(out)
    }

    fn open(&self, path: &Path) -> Result<Self::File, ForceError> {
        match self.files.get(path) {
            Some(b) => Ok(Cursor::new(b.clone())),
            None => Err(ForceError::io(path, std::io::ErrorKind::NotFound.into())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_lists_implied_directories() {
        let mut m = Memory::default();
        m.insert("pp/forces/0/force.dat".into(), b"a".to_vec());
        m.insert("pp/forces/0.8/force.dat".into(), b"b".to_vec());
        m.insert("pp/forces/0.8/moment.dat".into(), b"c".to_vec());
        let fo = Path::new("pp/forces");
        let dirs = time_dirs(&m, fo).unwrap();
        assert_eq!(dirs, [(0.0, fo.join("0")), (0.8, fo.join("0.8"))]);
        let names: Vec<_> = m.entries(&fo.join("0.8")).unwrap();
        assert_eq!(
            names,
            [("force.dat".into(), false), ("moment.dat".into(), false)]
        );
        let mut text = String::new();
        std::io::Read::read_to_string(&mut m.open(&fo.join("0/force.dat")).unwrap(), &mut text)
            .unwrap();
        assert_eq!(text, "a");
        assert!(m.entries(Path::new("nowhere")).is_err());
        assert!(m.open(Path::new("pp/forces/0/moment.dat")).is_err());
    }
}
