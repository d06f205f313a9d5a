//! `canned` aero backend: replay force files recorded from real OpenFOAM runs.
//!
//! A recording is a directory (by default `openfoam_cases/<case>/`) holding a
//! `postProcessing/` tree as OpenFOAM wrote it and a provenance file, `provenance.json` or
//! `provenance.yaml`, with at least `openfoam_version`, `mesh`, `command` and `date`. The
//! format fixtures under `openfoam_cases/fixtures/<dialect>/` (whose provenance files say
//! they are synthetic) are recordings too.
//!
//! A [`Recording`] is read in place and never trusted: only its provenance file and the force
//! files of its `postProcessing/` tree are opened, through a [`Confined`] tree (no symbolic
//! link is followed, nothing outside the recording is listed or opened), and each read is
//! bounded (the provenance file by [`PROVENANCE_LIMIT`], force files by the parser's line
//! limit and the query's `until`).

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::coverage::RunTimes;
use super::read::read_output;
use super::source::{ForceSource, Origin, SourcedHistory, SteadyForce};
use super::tree::{Confined, Tree};
use super::{ForceError, ForceQuery};

/// Largest provenance file read, bytes (a real one is under 1 KiB).
pub const PROVENANCE_LIMIT: u64 = 1 << 20;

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
    /// The resolved CFD inputs the recording was made from (matched against a spec before a
    /// replay; their shape is the pipeline's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<serde_json::Value>,
}

/// A recorded run: the force source of the `canned` backend.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    tree: Confined,
}

impl Recording {
    /// The recording in directory `root`.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Recording {
            tree: Confined::new(root),
        }
    }

    /// The recording directory.
    pub fn root(&self) -> &Path {
        self.tree.root()
    }

    /// Its `postProcessing/` directory, which must exist (and not be a link).
    pub fn post_processing(&self) -> Result<PathBuf, ForceError> {
        let pp = self.root().join("postProcessing");
        if !self.tree.is_dir(&pp)? {
            return Err(ForceError::NotFound {
                path: self.root().to_path_buf(),
                what: "recording has no postProcessing/ directory".into(),
            });
        }
        Ok(pp)
    }

    /// Read and check the provenance file: (what it says, its path).
    pub fn provenance(&self) -> Result<(Provenance, PathBuf), ForceError> {
        let json = self.root().join("provenance.json");
        let yaml = self.root().join("provenance.yaml");
        let (path, parsed) = if self.tree.metadata(&json)?.is_some() {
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
        } else if self.tree.metadata(&yaml)?.is_some() {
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
                path: self.root().to_path_buf(),
                what: "no provenance.json or provenance.yaml (OpenFOAM version, mesh, command, date) in this recording".into(),
            });
        };
        let p = parsed?;
        check_provenance(&p, &path)?;
        Ok((p, path))
    }

    /// The first `len` bytes of a file of the recording (the part a read parsed).
    fn read_prefix(&self, path: &Path, len: u64) -> Result<Vec<u8>, ForceError> {
        let mut bytes = Vec::new();
        self.open(path)?
            .take(len)
            .read_to_end(&mut bytes)
            .map_err(|e| ForceError::io(path, e))?;
        Ok(bytes)
    }

    /// A whole file of the recording (at most [`PROVENANCE_LIMIT`] bytes), as text.
    fn read_text(&self, path: &Path) -> Result<String, ForceError> {
        let mut text = String::new();
        self.open(path)?
            .take(PROVENANCE_LIMIT + 1)
            .read_to_string(&mut text)
            .map_err(|e| ForceError::io(path, e))?;
        if text.len() as u64 > PROVENANCE_LIMIT {
            return Err(ForceError::Input(format!(
                "{}: longer than {PROVENANCE_LIMIT} bytes; expected a short provenance file (openfoam_version, mesh, command, date)",
                path.display()
            )));
        }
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
        self.tree.entries(dir)
    }

    /// The one place where a file of a recording is opened.
    fn open(&self, path: &Path) -> Result<Self::File, ForceError> {
        self.tree.open(path)
    }
}

impl ForceSource for Recording {
    /// The provenance, then the history of `postProcessing/` (nothing else is read).
    fn read(&self, query: &ForceQuery) -> Result<SourcedHistory, ForceError> {
        let (provenance, provenance_file) = self.provenance()?;
        let history = read_output(self, &self.post_processing()?, query)?;
        // `steady/postProcessing/`: the steady initialisation, when it was recorded.
        let steady_pp = self.root().join("steady").join("postProcessing");
        let steady = if self.tree.is_dir(&steady_pp)? {
            SteadyForce::last_of(&read_output(self, &steady_pp, &SteadyForce::query(query))?)?
        } else {
            None
        };
        Ok(SourcedHistory {
            history,
            steady,
            origin: Origin::Canned {
                recording: self.root().to_path_buf(),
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

/// Replay a recording into `case_dir/postProcessing/` for a run of times `run`: the recording
/// is read as the run needs it ([`RunTimes::query`]) and checked to cover the run's phases
/// (so the errors name the recording's files), then exactly what that read parsed is copied:
/// the force files it opened, each up to where reading stopped (rows after the run's end
/// time are not copied). The function-object directory they come from replaces the case's
/// directory of that name (so stale segments of an earlier run cannot mix in); others are
/// left alone.
pub fn materialise(
    case_dir: &Path,
    recording: &Path,
    run: &RunTimes,
) -> Result<Replayed, ForceError> {
    let rec = Recording::new(recording);
    let (provenance, provenance_file) = rec.provenance()?;
    let history = read_output(&rec, &rec.post_processing()?, &run.query())?;
    run.check(&history)?;
    let mut files = Vec::new();
    let mut replaced = BTreeSet::new();
    for seg in &history.segments {
        let rel = seg
            .path
            .strip_prefix(recording)
            .map_err(|_| ForceError::OutsideRoot {
                path: seg.path.clone(),
                root: recording.to_path_buf(),
            })?;
        // rel = postProcessing/<fo>/<time>/<file>
        let fo_dir = case_dir.join(rel.iter().take(2).collect::<PathBuf>());
        if replaced.insert(fo_dir.clone()) && fo_dir.exists() {
            std::fs::remove_dir_all(&fo_dir).map_err(|source| ForceError::Write {
                path: fo_dir.clone(),
                source,
            })?;
        }
        let to = case_dir.join(rel);
        let bytes = rec.read_prefix(&seg.path, seg.bytes)?;
        crate::atomic::write(&to, &bytes)
            .map_err(|source| ForceError::Write { path: to, source })?;
        files.push(rel.to_path_buf());
    }
    Ok(Replayed {
        provenance,
        provenance_file,
        files,
    })
}
