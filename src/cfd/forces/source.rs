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
    /// The converged steady state before the morph (t = 0), when the source has it.
    pub steady: Option<SteadyForce>,
    /// Where it came from.
    pub origin: Origin,
}

/// The total force of the converged steady initialisation: the state at t = 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct SteadyForce {
    /// Total force (x, y, z), N.
    pub force: [f64; 3],
    /// The steady solver's last iteration (its "time"); 0 for the stub.
    pub iteration: f64,
}

/// Most rows of a steady force history (one per SIMPLE iteration).
pub const STEADY_ROW_LIMIT: usize = 200_000;

impl SteadyForce {
    /// The last row of a steady history (the converged iteration), if it has rows.
    pub fn last_of(history: &History) -> Result<Option<SteadyForce>, ForceError> {
        let Some(&iteration) = history.time.last() else {
            return Ok(None);
        };
        let col = |name: &str| {
            history
                .columns
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| {
                    ForceError::Input(format!("steady force history has no column `{name}`"))
                })
        };
        let (ix, iy, iz) = (col("Fx")?, col("Fy")?, col("Fz")?);
        let r = history.row(history.len() - 1);
        Ok(Some(SteadyForce {
            force: [r[ix], r[iy], r[iz]],
            iteration,
        }))
    }

    /// The query of a steady history: the function object `query` names, every iteration
    /// (bounded by [`STEADY_ROW_LIMIT`]).
    pub fn query(query: &ForceQuery) -> ForceQuery {
        ForceQuery {
            function_object: query.function_object.clone(),
            moments: false,
            until: None,
            row_limit: Some(STEADY_ROW_LIMIT),
        }
    }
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
    /// The steady initialisation's case directory (`<work>/case/steady`), if it is read.
    pub steady_dir: Option<PathBuf>,
}

impl ForceSource for OpenFoamCase {
    fn read(&self, query: &ForceQuery) -> Result<SourcedHistory, ForceError> {
        let steady = match &self.steady_dir {
            Some(dir) => SteadyForce::last_of(&read_case(dir, &SteadyForce::query(query))?)?,
            None => None,
        };
        Ok(SourcedHistory {
            history: read_case(&self.case_dir, query)?,
            steady,
            origin: Origin::Openfoam {
                case_dir: self.case_dir.clone(),
            },
        })
    }
}
