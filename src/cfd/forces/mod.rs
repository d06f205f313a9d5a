//! Force histories from the function-object output of any OpenFOAM fork and version, and the
//! sources the forces stage takes them from.
//!
//! * [`source`]: the [`ForceSource`] seam: the real OpenFOAM case output
//!   ([`OpenFoamCase`]), a recorded run ([`canned::Recording`]) or the synthetic stub
//!   ([`stub::Stub`]), each giving the stitched [`History`] and its [`Origin`].
//! * [`read`]: a case's output: which function object, which file family, stitched and joined.
//! * [`stitch`]: every `postProcessing/<fo>/<time>/` directory and every `<file>_<t>.dat`
//!   sibling, in time order, newer segment winning in overlaps, provenance kept per segment.
//! * [`parse`]: a streaming, line-by-line parser that maps columns by their header names
//!   (ESI `force.dat`/`moment.dat`/`coefficient.dat` in all their layouts, Foundation
//!   `forces.dat` 2.x–v13 including `movingForces`, `forceCoeffs.dat`), with dialect detection
//!   from the header.
//! * [`coverage`]: whether a history covers every simulated phase without a gap.
//! * [`tree`]: where the files are listed and opened (a directory read without trusting it,
//!   no link followed; the disk as named; memory for the stub).
//! * [`stub`] and [`canned`]: the CI aero backends; `materialise` writes their
//!   `postProcessing/...` into a case directory (until the forces stage reads the sources).

pub mod canned;
pub mod coverage;
mod error;
pub mod parse;
pub mod read;
pub mod source;
pub mod stitch;
pub mod stub;
pub mod tree;

use std::fmt;
use std::path::PathBuf;

use serde::Serialize;

pub use coverage::{PhaseSpan, RunTimes, check_coverage};
pub use error::ForceError;
pub use parse::{Dialect, Request};
pub use read::{read_case, read_run};
pub use source::{ForceSource, OpenFoamCase, Origin, SourcedHistory, SteadyForce};
pub use stitch::{History, Segment};

/// Something the reader accepted but the user should know (a truncated last line, a segment
/// with no rows). Returned, never printed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// File the warning is about.
    pub path: PathBuf,
    /// Line (1-based), where there is one.
    pub line: Option<usize>,
    /// What happened and what was done about it.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.path.display(), l, self.message),
            None => write!(f, "{}: {}", self.path.display(), self.message),
        }
    }
}

/// Which force output of a case to read.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ForceQuery {
    /// Name of the function object (`postProcessing/<name>`); `None` = the only one that has
    /// force output.
    pub function_object: Option<String>,
    /// Also read the total moment (about the function object's CofR) as `Mx My Mz`.
    pub moments: bool,
    /// Last time the run needs, s (the pipeline passes morph duration + settle): each file is
    /// read up to its first row after it, and rows after it are neither stored nor read.
    /// `None`: every row.
    pub until: Option<f64>,
    /// Most rows one file may hold up to `until` (the pipeline passes twice the run's time
    /// steps: OpenFOAM writes a row a step); more is an error. `None`: no limit.
    pub row_limit: Option<usize>,
}
