//! Where a run's stages run: locally, in this process (the engine and the study scheduler),
//! or as jobs of a Slurm cluster ([`slurm`]). The choice is [`crate::spec::Executor`]
//! (`--executor`, or a study's `study.executor`).

pub mod slurm;

pub use crate::spec::Executor;
