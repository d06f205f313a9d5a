//! Studies of many cases: what they share and what they tell together.
//!
//! - [`gci`]: the discretisation uncertainty of a mesh-refinement study;
//! - [`mesh_convergence`]: that study of the cases of a study over `cfd.mesh.refinement`;
//! - [`run`]: a parameter study (the spec's `study` section) run as one normal pipeline per
//!   case in `<work>/cases/<id>/`;
//! - [`share`]: stages with identical fingerprints in several cases run once;
//! - [`schedule`]: the cases on worker threads within a core budget, with progress;
//! - [`combine`]: the combined CSVs, figures and report in `<work>/results/`;
//! - [`par`]: the study's own work after its cases on the machine's cores.

mod analytical;
pub mod combine;
mod figures;
pub mod gci;
pub mod mesh_convergence;
mod par;
pub mod run;
pub mod schedule;
pub mod share;

pub use combine::{KeyNumbers, case_key_numbers};
pub use run::{CaseRun, CaseStatus, StudyError, StudyOptions, StudyRun, case_dir, clean};
