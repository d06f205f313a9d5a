//! What a stage's `run` gets: where it works, why it runs, the typed outputs of the stages
//! before it, and supervised jobs within the run's core budget and cancellation.

use super::outputs::{self, UpstreamError};
use super::planner::Decision;
use super::runner::{self, CancelToken, CoreBudget, Finished, Job, RunError, Supervision};
use serde::de::DeserializeOwned;
use serde_json::Value;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a stage's `run` gets.
pub struct StageContext<'a> {
    pub name: &'a str,
    pub work: &'a Path,
    /// Why the engine runs this stage (e.g. a stage interrupted earlier may resume its work).
    pub decision: &'a Decision,
    /// The last attempt of this stage stopped before it completed, with the very same
    /// fingerprint: its partial work (e.g. a solver's written time directories) may be
    /// continued instead of redone.
    pub resumable: bool,
    /// `<work>/log/<stage>`.
    pub log_dir: PathBuf,
    /// Recorded outputs of every completed stage (dependencies included).
    upstream: &'a BTreeMap<String, Value>,
    rt: &'a tokio::runtime::Runtime,
    cancel: &'a CancelToken,
    supervision: &'a Supervision,
    budget: &'a CoreBudget,
    logs: RefCell<Vec<PathBuf>>,
}

/// The run-wide parts of a [`StageContext`].
pub(super) struct Shared<'a> {
    pub work: &'a Path,
    pub rt: &'a tokio::runtime::Runtime,
    pub cancel: &'a CancelToken,
    pub supervision: &'a Supervision,
    pub budget: &'a CoreBudget,
}

impl<'a> StageContext<'a> {
    pub(super) fn new(
        shared: &Shared<'a>,
        name: &'a str,
        decision: &'a Decision,
        resumable: bool,
        upstream: &'a BTreeMap<String, Value>,
    ) -> Self {
        StageContext {
            name,
            work: shared.work,
            decision,
            resumable,
            log_dir: shared.work.join("log").join(name),
            upstream,
            rt: shared.rt,
            cancel: shared.cancel,
            supervision: shared.supervision,
            budget: shared.budget,
            logs: RefCell::default(),
        }
    }

    /// The outputs of the completed stage `stage` as its output struct `T`; an error names
    /// the stage when it recorded none or something that does not fit `T`.
    pub fn upstream<T: DeserializeOwned>(&self, stage: &str) -> Result<T, UpstreamError> {
        outputs::read(stage, self.upstream.get(stage))
    }

    /// The recorded outputs of the completed stage `stage`, as JSON.
    pub fn output(&self, stage: &str) -> Option<&Value> {
        self.upstream.get(stage)
    }

    /// Whether the run was cancelled (a stage doing long work of its own should stop).
    pub fn is_cancelled(&self) -> bool {
        self.cancel.is_cancelled()
    }

    /// Run one job under supervision (waits for its cores in the budget). Its log is
    /// recorded with the stage.
    pub fn run_job(&self, job: &Job) -> Result<Finished, RunError> {
        let r = self.rt.block_on(async {
            let _cores = self.budget.acquire(job.cores).await;
            runner::supervise(job, self.supervision, self.cancel).await
        });
        let log = match &r {
            Ok(f) => Some(&f.log),
            Err(RunError::Failed(f)) => Some(&f.log),
            Err(RunError::Cancelled { log, .. }) => Some(log),
            Err(_) => None,
        };
        if let Some(l) = log {
            self.logs.borrow_mut().push(l.clone());
        }
        r
    }

    /// The logs of the jobs run so far, in order.
    pub(super) fn take_logs(&self) -> Vec<PathBuf> {
        self.logs.take()
    }
}
