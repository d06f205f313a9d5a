//! `canned` aero backend: replay force files recorded from real OpenFOAM runs.
//!
//! A recording is a directory (by default `openfoam_cases/<case>/`) holding a
//! `postProcessing/` tree as OpenFOAM wrote it and a provenance file, `provenance.json` or
//! `provenance.yaml`, with at least `openfoam_version`, `mesh`, `command` and `date`. The
//! format fixtures under `openfoam_cases/fixtures/<dialect>/` (whose provenance files say
//! they are synthetic) are recordings too.
//!
//! A [`Recording`] is read in place: only its provenance file and its `postProcessing/`
//! tree, every file opened by [`Recording::open`].

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::read::read_output;
use super::source::{ForceSource, Origin, SourcedHistory};
use super::tree::{Disk, Tree};
use super::{ForceError, ForceQuery};

/// Where a recording came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// OpenFOAM fork and version, e.g. `v1912 (ESI, Debian 1912.200626-1)`.
    pub openfoam_version: String,
    /// Mesh description (generator, cell count).
    pub mesh: String,
    /// Command(s) that produced the files.
    pub command: String,
    /// Date of the run (ISO 8601).
    pub date: String,
    /// Free-form notes.
    #[serde(default)]
    pub notes: Option<String>,
}

/// A recorded run: the force source of the `canned` backend.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    root: PathBuf,
}

impl Recording {
    /// The recording in directory `root`.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Recording { root: root.into() }
    }

    /// The recording directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Its `postProcessing/` directory, which must exist.
    pub fn post_processing(&self) -> Result<PathBuf, ForceError> {
        let pp = self.root.join("postProcessing");
        if !pp.is_dir() {
            return Err(ForceError::NotFound {
                path: self.root.clone(),
                what: "recording has no postProcessing/ directory".into(),
            });
        }
        Ok(pp)
    }

    /// Read and check the provenance file: (what it says, its path).
    pub fn provenance(&self) -> Result<(Provenance, PathBuf), ForceError> {
        let json = self.root.join("provenance.json");
        let yaml = self.root.join("provenance.yaml");
        let (path, parsed) = if json.is_file() {
            let text = self.read_text(&json)?;
            let p = serde_json::from_str::<Provenance>(&text).map_err(|e| {
                ForceError::Input(format!(
                    "{}:{}:{}: {e}; expected openfoam_version, mesh, command, date",
                    json.display(),
                    e.line(),
                    e.column()
                ))
            });
            (json, p)
        } else if yaml.is_file() {
            let text = self.read_text(&yaml)?;
            let p = serde_saphyr::from_str::<Provenance>(&text).map_err(|e| {
                ForceError::Input(format!(
                    "{}: {e}; expected openfoam_version, mesh, command, date",
                    yaml.display()
                ))
            });
            (yaml, p)
        } else {
            return Err(ForceError::NotFound {
                path: self.root.clone(),
                what: "no provenance.json or provenance.yaml (OpenFOAM version, mesh, command, date) in this recording".into(),
            });
        };
        let p = parsed?;
        check_provenance(&p, &path)?;
        Ok((p, path))
    }

    /// A whole file of the recording, as text.
    fn read_text(&self, path: &Path) -> Result<String, ForceError> {
        let mut text = String::new();
        self.open(path)?
            .read_to_string(&mut text)
            .map_err(|e| ForceError::io(path, e))?;
        Ok(text)
    }
}

/// Every required provenance entry has a value.
fn check_provenance(p: &Provenance, path: &Path) -> Result<(), ForceError> {
    for (k, v) in [
        ("openfoam_version", &p.openfoam_version),
        ("mesh", &p.mesh),
        ("command", &p.command),
        ("date", &p.date),
    ] {
        if v.trim().is_empty() {
            return Err(ForceError::Input(format!(
                "{}: `{k}` is empty; expected a value",
                path.display()
            )));
        }
    }
    Ok(())
}

impl Tree for Recording {
    type File = BufReader<File>;

    fn entries(&self, dir: &Path) -> Result<Vec<(std::ffi::OsString, bool)>, ForceError> {
        Disk.entries(dir)
    }

    /// The one place where a file of a recording is opened.
    fn open(&self, path: &Path) -> Result<Self::File, ForceError> {
        Disk.open(path)
    }
}

impl ForceSource for Recording {
    /// The provenance, then the history of `postProcessing/` (nothing else is read).
    fn read(&self, query: &ForceQuery) -> Result<SourcedHistory, ForceError> {
        let (provenance, provenance_file) = self.provenance()?;
        let history = read_output(self, &self.post_processing()?, query)?;
        Ok(SourcedHistory {
            history,
            origin: Origin::Canned {
                recording: self.root.clone(),
                provenance_file,
                provenance,
            },
        })
    }
}

/// What [`materialise`] did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Replayed {
    /// The recording's provenance.
    pub provenance: Provenance,
    /// Provenance file read.
    pub provenance_file: PathBuf,
    /// Files written into the case, relative to it.
    pub files: Vec<PathBuf>,
}

/// Replay `recording/postProcessing/<fo>/...` into `case_dir/postProcessing/`. Each
/// function-object directory the recording has replaces the case's directory of that name
/// (so stale segments of an earlier run cannot mix in); others are left alone.
pub fn materialise(case_dir: &Path, recording: &Path) -> Result<Replayed, ForceError> {
    let rec = Recording::new(recording);
    let (provenance, provenance_file) = rec.provenance()?;
    let src = rec.post_processing()?;
    let dst = case_dir.join("postProcessing");
    let mut files = Vec::new();
    let rd = std::fs::read_dir(&src).map_err(|e| ForceError::io(&src, e))?;
    let mut fos: Vec<_> = rd
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| ForceError::io(&src, e))?;
    fos.sort_by_key(|e| e.file_name());
    for fo in fos {
        if !fo.path().is_dir() {
            continue;
        }
        let target = dst.join(fo.file_name());
        if target.exists() {
            std::fs::remove_dir_all(&target).map_err(|source| ForceError::Write {
                path: target.clone(),
                source,
            })?;
        }
        let rel = Path::new("postProcessing").join(fo.file_name());
        copy_tree(&rec, &fo.path(), &target, &rel, &mut files)?;
    }
    Ok(Replayed {
        provenance,
        provenance_file,
        files,
    })
}

/// Copy the regular files under `src` to `dst` (recursively), noting each copied file as
/// `rel/...` in `files`.
fn copy_tree(
    rec: &Recording,
    src: &Path,
    dst: &Path,
    rel: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<(), ForceError> {
    let rd = std::fs::read_dir(src).map_err(|e| ForceError::io(src, e))?;
    let mut entries: Vec<_> = rd
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| ForceError::io(src, e))?;
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let from = entry.path();
        let name = entry.file_name();
        let to = dst.join(&name);
        let ft = entry.file_type().map_err(|e| ForceError::io(&from, e))?;
        if ft.is_dir() {
            copy_tree(rec, &from, &to, &rel.join(&name), files)?;
        } else if ft.is_file() {
            let mut bytes = Vec::new();
            rec.open(&from)?
                .read_to_end(&mut bytes)
                .map_err(|e| ForceError::io(&from, e))?;
            crate::atomic::write(&to, &bytes).map_err(|source| ForceError::Write {
                path: to.clone(),
                source,
            })?;
            files.push(rel.join(&name));
        }
    }
    Ok(())
}
