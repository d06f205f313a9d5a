//! OpenFOAM case writing: the only part of the program that knows dictionary syntax and
//! version differences.
//!
//! - [`format`]: THE value formatter (every value that enters a dictionary);
//! - [`version`]: installed version detection and the fork/version names table;
//! - [`polymesh`]: polyMesh reader (ASCII and binary) and patch point lists;
//! - [`render`]: the minijinja templates (strict undefined);
//! - [`case`]: case layout, per-stage files, commands and file steps, resume.

pub mod case;
pub mod format;
pub mod polymesh;
pub mod render;
pub mod version;

pub use case::{Case, CaseError, CaseParams, FileStep, FoamCommand, Layout, MeshParams, Stage};
