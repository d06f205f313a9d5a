//! The concrete stages of a pipeline, a file per stage. Each stage is a struct over the
//! resolved [`Setup`](super::setup::Setup): its fingerprint inputs are the serialisation of the
//! typed inputs it reads (nested under `cfd` or `flutter`, so explanations name them as
//! `cfd.mesh.surface_level`), and its outputs a serde struct that dependents read back with
//! [`StageContext::upstream`](crate::engine::StageContext::upstream).
//!
//! An analytical pipeline: `flutter → report`. A CFD pipeline with the `openfoam` backend:
//! `geometry → mesh → init → morph → settle → forces → slopes → flutter → report`; with the
//! `canned` or `stub` backends the OpenFOAM stages are absent and `forces` reads the recorded
//! or synthesised history instead. With `cfd.run: steady` the chain stops after `init` and
//! `forces` keeps the steady state at t = 0 alone.

mod flutter;
mod forces;
mod geometry;
mod mesh;
mod provenance;
mod report;
mod slopes;
mod solve;

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::Value;

use crate::cfd::foam::Case;
use crate::cfd::foam::version::Installation;
use crate::engine::{Stage, StageError};
use crate::spec::{AeroBackend, CfdRun};

use super::setup::{CfdSetup, Setup};

pub use flutter::{CoupledFlutter, FlutterOutput};
pub use forces::ForcesOutput;
pub use geometry::GeometryOutput;
pub use mesh::MeshOutput;
pub use report::ReportOutput;
pub use slopes::SlopesOutput;
pub use solve::SolveOutput;

/// What every stage of one pipeline shares.
#[derive(Clone, Copy)]
pub struct Env<'a> {
    /// The resolved pipeline.
    pub setup: &'a Setup,
    /// The work directory.
    pub work: &'a Path,
    /// The OpenFOAM installation (the `openfoam` backend only).
    pub foam: Option<&'a Installation>,
    /// The OpenFOAM case writer (CFD pipelines only).
    pub case: Option<&'a Case>,
    /// How the run was started (recorded in the provenance, not fingerprinted).
    pub command: &'a [String],
}

impl<'a> Env<'a> {
    /// `<work>/results`.
    pub fn results_dir(&self) -> PathBuf {
        self.work.join("results")
    }

    /// The CFD setup; CFD stages exist only for CFD pipelines.
    fn cfd(&self) -> Result<&'a CfdSetup, StageError> {
        self.setup
            .cfd
            .as_ref()
            .ok_or_else(|| StageError::Failed("this pipeline has no `cfd` section".into()))
    }

    /// The case writer; CFD stages exist only for CFD pipelines.
    fn case(&self) -> Result<&'a Case, StageError> {
        self.case
            .ok_or_else(|| StageError::Failed("this pipeline has no OpenFOAM case".into()))
    }
}

/// The stages of the pipeline in `env`.
pub fn build<'a>(env: Env<'a>) -> Vec<Box<dyn Stage + 'a>> {
    let Some(cfd) = &env.setup.cfd else {
        return vec![
            Box::new(flutter::Analytical { env }),
            Box::new(report::Report::analytical(env)),
        ];
    };
    let mut stages: Vec<Box<dyn Stage + 'a>> = Vec::new();
    if cfd.backend == AeroBackend::Openfoam {
        stages.push(Box::new(geometry::Geometry { env }));
        stages.push(Box::new(mesh::Mesh { env }));
        let solvers = match cfd.run {
            CfdRun::Full => &solve::SOLVER_STAGES[..],
            CfdRun::Steady => &solve::SOLVER_STAGES[..1],
        };
        for &stage in solvers {
            stages.push(Box::new(solve::Solve { env, stage }));
        }
    }
    stages.push(Box::new(forces::Forces { env }));
    stages.push(Box::new(slopes::Slopes { env }));
    stages.push(Box::new(flutter::Coupled { env }));
    stages.push(Box::new(report::Report::cfd(env)));
    stages
}

/// Fingerprint inputs: the typed inputs `v` under the section name `section`.
fn inputs_under<T: Serialize>(section: &str, v: &T) -> Value {
    let mut map = serde_json::Map::new();
    map.insert(
        section.to_string(),
        serde_json::to_value(v).unwrap_or(Value::Null),
    );
    Value::Object(map)
}

/// A failure with its typed cause.
fn failed(e: impl std::error::Error + Send + Sync + 'static) -> StageError {
    StageError::other(e)
}

/// Remove a directory tree if it exists.
fn remove_dir(dir: &Path) -> Result<(), StageError> {
    match std::fs::remove_dir_all(dir) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(StageError::Io {
            path: dir.to_path_buf(),
            source,
        }),
    }
}

/// Read a CSV file written by an upstream stage.
fn read_csv<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, StageError> {
    crate::results::read_csv(path).map_err(failed)
}
