//! The errors of the stage engine: a stage's own ([`StageError`]), the stage graph's
//! ([`GraphError`]) and a run's ([`EngineError`]).

use super::outputs::UpstreamError;
use super::runner::RunError;
use super::{LockError, ManifestError};
use std::io;
use std::path::PathBuf;

/// An error and its causes as one line, `: `-joined, each cause once: a cause whose text the
/// line already holds (an error that quotes its source in its own message) is not repeated.
pub fn one_line(e: &(dyn std::error::Error + 'static)) -> String {
    let mut line = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        let text = c.to_string();
        if !line.contains(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
        cur = c.source();
    }
    line
}

/// Errors of a stage's own work.
#[derive(Debug, thiserror::Error)]
pub enum StageError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: io::Error },
    /// The recorded outputs of an upstream stage are missing or do not fit.
    #[error(transparent)]
    Upstream(#[from] UpstreamError),
    /// The stage's outputs could not be recorded as JSON.
    #[error("cannot record the outputs: {0}")]
    Outputs(#[source] serde_json::Error),
    /// Any other failure of the stage, with its typed cause ([`StageError::other`]); the
    /// message is the cause's own (one line), the cause its source (see [`one_line`]).
    #[error("{0}")]
    Other(#[source] Box<dyn std::error::Error + Send + Sync>),
    /// Any other stage-specific failure, already phrased for the user.
    #[error("{0}")]
    Failed(String),
    #[error("cancelled")]
    Cancelled,
}

impl StageError {
    /// A failure of the stage with its typed cause, e.g. `.map_err(StageError::other)`.
    pub fn other(cause: impl std::error::Error + Send + Sync + 'static) -> Self {
        StageError::Other(Box::new(cause))
    }

    /// The typed cause of an [`StageError::Other`], if it is a `T`.
    pub fn downcast_ref<T: std::error::Error + 'static>(&self) -> Option<&T> {
        match self {
            StageError::Other(cause) => cause.downcast_ref::<T>(),
            _ => None,
        }
    }

    /// Whether the stage stopped because the run was cancelled.
    pub(super) fn is_cancel(&self) -> bool {
        matches!(
            self,
            StageError::Cancelled | StageError::Run(RunError::Cancelled { .. })
        )
    }
}

/// Errors of the stage graph.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GraphError {
    #[error("stage {0} is defined twice")]
    Duplicate(String),
    #[error("stage {stage} depends on {dep}, which is not a stage")]
    UnknownDep { stage: String, dep: String },
    #[error("the stages {0} depend on each other in a cycle")]
    Cycle(String),
    #[error("--force {name}: no such stage (stages: {known})")]
    UnknownForce { name: String, known: String },
    #[error("--only {name}: no such stage (stages: {known})")]
    UnknownOnly { name: String, known: String },
}

/// Errors of the engine.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    #[error(transparent)]
    Graph(#[from] GraphError),
    #[error(transparent)]
    Manifest(#[from] ManifestError),
    #[error(transparent)]
    Lock(#[from] LockError),
    #[error("cannot start the async runtime: {0}")]
    Runtime(io::Error),
    #[error("cannot write progress output: {0}")]
    Output(io::Error),
    #[error("stage {stage} failed")]
    Stage {
        stage: String,
        source: Box<StageError>,
    },
    /// A stage failed, and recording its failure in the manifest failed too (e.g. a full
    /// disk): the stage's error is the cause shown, the manifest's is the note after it.
    #[error("stage {stage} failed (and the failure could not be recorded: {manifest})")]
    StageUnrecorded {
        stage: String,
        source: Box<StageError>,
        manifest: ManifestError,
    },
    /// `--only` named a stage whose upstream stage is not done.
    #[error("--only {stage}: its upstream stage {upstream} is not done ({decision}); run it first")]
    UpstreamNotDone {
        stage: String,
        upstream: String,
        decision: String,
    },
    #[error("stage {stage} cancelled; run again to continue")]
    Cancelled {
        stage: String,
        /// The signal that cancelled the run, if one did (exit with 128 + it).
        signal: Option<i32>,
    },
}

impl EngineError {
    /// The error of the stage that failed, if a stage failed (its `source()` is the boxed
    /// error, which does not downcast to [`StageError`] itself).
    pub fn stage_error(&self) -> Option<&StageError> {
        match self {
            EngineError::Stage { source, .. } | EngineError::StageUnrecorded { source, .. } => {
                Some(source)
            }
            _ => None,
        }
    }
}
