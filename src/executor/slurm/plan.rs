//! What to submit: a run's work directories ("units": a single run's, or a study's stores
//! and cases) split into jobs of consecutive stages, each job after the one before it in its
//! unit (or after the last job of the unit it is seeded from), and a final job after all of
//! them that runs `pipeline run` (flutter, report, a study's combined results). A job is
//! submitted only when its stages are not all done and no job of the same key is queued or
//! running; it depends only on jobs just submitted or seen queued or running (a dependency
//! on a forgotten job id would be taken as satisfied).

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::SlurmError;
use super::cli::JobStatus;
use super::jobs::Jobs;

/// Stages left to the final job.
pub const FINAL_STAGES: &[&str] = &["flutter", "report"];
/// Stages that end a job (each runs OpenFOAM, and takes its time).
const SOLVERS: &[&str] = &["mesh", "init", "morph", "settle"];
/// Stages that run on the case's MPI ranks.
pub const PARALLEL: &[&str] = &["init", "morph", "settle"];

/// One stage of a unit.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitStage {
    pub name: String,
    /// Done and fresh in the unit's manifest.
    pub done: bool,
    /// Its time limit, minutes.
    pub minutes: u64,
}

/// A work directory whose stages are submitted.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// For people: `case X`, `shared mesh-…`, or the pipeline's name.
    pub label: String,
    /// Relative to the run's work directory (`.` for a single run).
    pub dir: PathBuf,
    /// The `--case` a job of this unit is run with (a store's: its first case).
    pub case: Option<String>,
    /// The unit's own stages, in order.
    pub stages: Vec<UnitStage>,
    /// The unit it is seeded from (index), whose last job it waits for.
    pub after: Option<usize>,
    /// The MPI ranks of its solvers.
    pub np: u32,
}

/// A job to submit.
#[derive(Debug, Clone, PartialEq)]
pub struct JobSpec {
    pub key: String,
    pub label: String,
    pub dir: PathBuf,
    pub case: Option<String>,
    /// `--only` stages (empty for the final job).
    pub stages: Vec<String>,
    pub ntasks: u32,
    pub minutes: u64,
    /// Job ids it runs after.
    pub after: Vec<String>,
}

/// What became of a job.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Action {
    /// Submitted now, with this id.
    Submitted(String),
    /// Already queued or running, with this id.
    Queued(String),
}

impl Action {
    pub fn id(&self) -> &str {
        match self {
            Action::Submitted(i) | Action::Queued(i) => i,
        }
    }
}

/// Submits and cancels jobs (Slurm itself, or a fake in tests).
pub trait Submitter {
    fn submit(&mut self, job: &JobSpec) -> Result<String, SlurmError>;
    fn cancel(&mut self, id: &str) -> Result<(), SlurmError>;
}

/// The jobs of one unit: consecutive stages up to and including each solver stage, the rest
/// (before the final stages) in one more job; jobs whose stages are all done are left out.
pub fn groups(unit: &Unit) -> Vec<(Vec<String>, u32, u64)> {
    let mut out = Vec::new();
    let mut cur: Vec<&UnitStage> = Vec::new();
    let own = unit
        .stages
        .iter()
        .filter(|s| !FINAL_STAGES.contains(&s.name.as_str()));
    for s in own {
        cur.push(s);
        if SOLVERS.contains(&s.name.as_str()) {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out.into_iter()
        .filter(|g| g.iter().any(|s| !s.done))
        .map(|g| {
            let parallel = g.iter().any(|s| PARALLEL.contains(&s.name.as_str()));
            let ntasks = if parallel { unit.np.max(1) } else { 1 };
            let minutes = g.iter().map(|s| s.minutes).sum::<u64>().max(1);
            (g.iter().map(|s| s.name.clone()).collect(), ntasks, minutes)
        })
        .collect()
}

/// The key of a unit's job.
pub fn key(dir: &std::path::Path, stages: &[String]) -> String {
    format!("{}:{}", dir.display(), stages.join("+"))
}

/// Submit what is neither done nor queued: every unit's jobs in order, then the final job
/// (unless everything is done). `final_minutes` is the final job's time limit.
pub fn schedule(
    units: &[Unit],
    final_minutes: u64,
    jobs: &Jobs,
    states: &BTreeMap<String, JobStatus>,
    sub: &mut dyn Submitter,
) -> Result<Vec<(JobSpec, Action)>, SlurmError> {
    let queued = |k: &str| {
        jobs.get(k)
            .filter(|r| states.get(&r.id).is_some_and(|s| s.state.active()))
            .map(|r| r.id.clone())
    };
    let mut out: Vec<(JobSpec, Action)> = Vec::new();
    let mut last: Vec<Option<String>> = Vec::with_capacity(units.len());
    for u in units {
        let mut prev = u.after.and_then(|a| last.get(a).cloned().flatten());
        for (stages, ntasks, minutes) in groups(u) {
            let key = key(&u.dir, &stages);
            let spec = JobSpec {
                label: format!("{}: {}", u.label, stages.join(", ")),
                key: key.clone(),
                dir: u.dir.clone(),
                case: u.case.clone(),
                stages,
                ntasks,
                minutes,
                after: prev.iter().cloned().collect(),
            };
            let action = match queued(&key) {
                Some(id) => Action::Queued(id),
                None => Action::Submitted(sub.submit(&spec)?),
            };
            prev = Some(action.id().to_string());
            out.push((spec, action));
        }
        last.push(prev);
    }
    let all_done = units.iter().all(|u| u.stages.iter().all(|s| s.done));
    if all_done {
        return Ok(out);
    }
    let fresh = out.iter().any(|(_, a)| matches!(a, Action::Submitted(_)));
    let spec = JobSpec {
        key: "final".into(),
        label: "final".into(),
        dir: ".".into(),
        case: None,
        stages: Vec::new(),
        ntasks: 1,
        minutes: final_minutes,
        after: out.iter().map(|(_, a)| a.id().to_string()).collect(),
    };
    let action = match queued("final") {
        Some(id) if !fresh => Action::Queued(id),
        old => {
            if let Some(id) = old {
                // It waits for older jobs only: replaced by one that waits for the new ones.
                sub.cancel(&id)?;
            }
            Action::Submitted(sub.submit(&spec)?)
        }
    };
    out.push((spec, action));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::cli::JobState;
    use super::super::jobs::JobRecord;
    use super::*;

    #[derive(Default)]
    struct Fake {
        next: u32,
        submitted: Vec<JobSpec>,
        cancelled: Vec<String>,
    }

    impl Submitter for Fake {
        fn submit(&mut self, job: &JobSpec) -> Result<String, SlurmError> {
            self.next += 1;
            self.submitted.push(job.clone());
            Ok(self.next.to_string())
        }
        fn cancel(&mut self, id: &str) -> Result<(), SlurmError> {
            self.cancelled.push(id.to_string());
            Ok(())
        }
    }

    fn unit(label: &str, stages: &[(&str, bool)], after: Option<usize>) -> Unit {
        Unit {
            label: label.into(),
            dir: label.into(),
            case: Some(label.into()),
            stages: stages
                .iter()
                .map(|(n, d)| UnitStage {
                    name: n.to_string(),
                    done: *d,
                    minutes: 10,
                })
                .collect(),
            after,
            np: 2,
        }
    }

    #[test]
    fn a_shared_store_is_submitted_once_and_cases_wait_for_it() {
        let store = unit(
            "s",
            &[("geometry", false), ("mesh", false), ("init", false)],
            None,
        );
        let a = unit(
            "a",
            &[
                ("morph", false),
                ("settle", false),
                ("forces", false),
                ("slopes", false),
                ("flutter", false),
                ("report", false),
            ],
            Some(0),
        );
        let b = unit(
            "b",
            &[
                ("morph", true),
                ("settle", true),
                ("forces", true),
                ("slopes", true),
                ("flutter", false),
                ("report", false),
            ],
            Some(0),
        );
        let mut fake = Fake::default();
        let out = schedule(
            &[store, a, b],
            30,
            &Jobs::default(),
            &BTreeMap::new(),
            &mut fake,
        )
        .unwrap();
        let labels: Vec<(&str, Vec<String>, u32)> = fake
            .submitted
            .iter()
            .map(|j| (j.label.as_str(), j.after.clone(), j.ntasks))
            .collect();
        let ids = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            labels,
            [
                ("s: geometry, mesh", ids(&[]), 1),
                ("s: init", ids(&["1"]), 2),
                ("a: morph", ids(&["2"]), 2),
                ("a: settle", ids(&["3"]), 2),
                ("a: forces, slopes", ids(&["4"]), 1),
                ("final", ids(&["1", "2", "3", "4", "5"]), 1),
            ]
        );
        assert_eq!(out.len(), 6);
    }

    #[test]
    fn queued_jobs_are_not_submitted_again_and_done_runs_submit_nothing() {
        let a = unit(
            "a",
            &[("forces", false), ("slopes", false), ("flutter", false)],
            None,
        );
        let mut jobs = Jobs::default();
        for (key, id) in [("a:forces+slopes", "7"), ("final", "8")] {
            jobs.put(JobRecord {
                key: key.into(),
                id: id.into(),
                label: key.into(),
                work_dir: "a".into(),
                stages: vec![],
                script: "x".into(),
                log: "y".into(),
                after: vec![],
            });
        }
        let running = |id: &str, s: JobState| {
            (
                id.to_string(),
                JobStatus {
                    state: s,
                    reason: "None".into(),
                },
            )
        };
        let states: BTreeMap<_, _> = [
            running("7", JobState::Running),
            running("8", JobState::Pending),
        ]
        .into();
        let mut fake = Fake::default();
        let out = schedule(std::slice::from_ref(&a), 30, &jobs, &states, &mut fake).unwrap();
        assert!(fake.submitted.is_empty());
        assert_eq!(out[0].1, Action::Queued("7".into()));
        // The stage job is gone (it failed): resubmitted, and the final job replaced.
        let states: BTreeMap<_, _> = [
            running("7", JobState::Ended("FAILED".into())),
            running("8", JobState::Pending),
        ]
        .into();
        schedule(std::slice::from_ref(&a), 30, &jobs, &states, &mut fake).unwrap();
        assert_eq!(fake.cancelled, ["8"]);
        assert_eq!(fake.submitted.len(), 2);
        // Everything done: nothing at all.
        let done = unit("a", &[("forces", true), ("flutter", true)], None);
        let mut fake = Fake::default();
        assert!(
            schedule(&[done], 30, &Jobs::default(), &BTreeMap::new(), &mut fake)
                .unwrap()
                .is_empty()
        );
        assert!(fake.submitted.is_empty());
    }
}
