//! The seam between the forces stage and where its force history comes from: the real
//! OpenFOAM case output ([`OpenFoamCase`]), a recorded run (`canned::Recording`, read in
//! place), or the synthetic stub (`stub::Stub`, computed in memory). Each reads through the
//! same parser and stitcher, and says where its history came from ([`Origin`]).

use std::path::PathBuf;

use serde::Serialize;

use super::canned::Provenance;
use super::stub::StubConfig;
use super::{ForceError, ForceQuery, History, read_case};
use crate::physics::morph::MorphSchedule;

/// A source of force histories for the forces stage.
pub trait ForceSource {
    /// The stitched history `query` asks for, and where it came from.
    fn read(&self, query: &ForceQuery) -> Result<SourcedHistory, ForceError>;
}

/// A force history and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SourcedHistory {
    /// The stitched history.
    pub history: History,
    /// Where it came from.
    pub origin: Origin,
}

/// Where a force history came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "backend", rename_all = "lowercase")]
pub enum Origin {
    /// The function-object output of an OpenFOAM case.
    Openfoam {
        /// The case directory (holding `postProcessing/`).
        case_dir: PathBuf,
    },
    /// A recorded run, read in place.
    Canned {
        /// The recording directory.
        recording: PathBuf,
        /// Its provenance file.
        provenance_file: PathBuf,
        /// What the provenance file says.
        provenance: Provenance,
    },
    /// The synthetic stub.
    Stub {
        /// The stub's inputs.
        config: StubConfig,
        /// The morph it was computed for.
        schedule: MorphSchedule,
    },
}

/// The output of an OpenFOAM case as the solvers wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenFoamCase {
    /// The case directory (`<work>/case/unsteady`).
    pub case_dir: PathBuf,
}

impl ForceSource for OpenFoamCase {
    fn read(&self, query: &ForceQuery) -> Result<SourcedHistory, ForceError> {
        Ok(SourcedHistory {
            history: read_case(&self.case_dir, query)?,
            origin: Origin::Openfoam {
                case_dir: self.case_dir.clone(),
            },
        })
    }
}
