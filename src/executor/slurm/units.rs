//! The units of a run for the Slurm executor: a single run's work directory, or a study's
//! stores (each with its own stages, after the store it is seeded from) and cases (their own
//! stages, after their store); each stage with whether it is done and its time limit.

use std::path::{Path, PathBuf};

use super::plan::{Unit, UnitStage};
use crate::pipeline::setup::{Setup, estimate};
use crate::pipeline::{Pipeline, PlanError};
use crate::spec::SlurmSpec;
use crate::spec::slurm::minutes as parse_minutes;
use crate::study::{StudyError, StudyRun};

/// Seconds per cell and time step of one serial solver rank, with a margin: measured
/// 8.2e-6 s (42.5 k cells, 0.347 s per morph step, `src/pipeline/setup/ranks.rs`), × 3.
const SECONDS_PER_CELL_STEP: f64 = 2.5e-5;
/// Added to every estimate (start, decomposition, reconstruction, writes), minutes.
const BASE_MINUTES: u64 = 10;

/// A stage's time limit in minutes: the spec's `slurm.time.<kind>`, else an estimate from
/// the case size (cells × steps for the solvers), generous on purpose.
pub fn stage_minutes(stage: &str, setup: &Setup, slurm: &SlurmSpec) -> u64 {
    if let Some(m) = slurm.time.get(stage).and_then(parse_minutes) {
        return m;
    }
    let Some(cfd) = &setup.cfd else {
        return BASE_MINUTES;
    };
    let cells = estimate::cell_count(cfd).unwrap_or(1e5);
    let np = f64::from(cfd.execution.np.max(1));
    let steps = match stage {
        "init" => f64::from(cfd.inputs.solver.init_iterations),
        "morph" | "settle" => estimate::time_step_count(cfd),
        // snappyHexMesh: about one cell-step per cell and refinement level, serial.
        "mesh" => 10.0 * np,
        _ => 0.0,
    };
    let seconds = cells * steps * SECONDS_PER_CELL_STEP / np;
    BASE_MINUTES + (seconds / 60.0).ceil() as u64
}

/// The final job's time limit: the spec's `slurm.time.other`, else 10 minutes and one more
/// per case.
pub fn final_minutes(cases: usize, slurm: &SlurmSpec) -> u64 {
    slurm
        .time
        .get("final")
        .and_then(parse_minutes)
        .unwrap_or(BASE_MINUTES + cases as u64)
}

/// One unit over `pipeline`'s stages that are not in `skip` (stages seeded from a store).
fn unit(
    label: String,
    dir: PathBuf,
    case: Option<String>,
    pipeline: &Pipeline,
    skip: &[String],
    after: Option<usize>,
    slurm: &SlurmSpec,
) -> Result<Unit, PlanError> {
    let plan = pipeline.status()?.plan;
    let stages = plan
        .stages
        .iter()
        .filter(|s| !skip.contains(&s.name))
        .map(|s| UnitStage {
            name: s.name.clone(),
            done: !s.runs(),
            minutes: stage_minutes(&s.name, pipeline.setup(), slurm),
        })
        .collect();
    let np = pipeline.setup().cfd.as_ref().map_or(1, |c| c.execution.np);
    Ok(Unit {
        label,
        dir,
        case,
        stages,
        after,
        np,
    })
}

/// The unit of a single run.
pub fn single(name: &str, pipeline: &Pipeline, slurm: &SlurmSpec) -> Result<Vec<Unit>, PlanError> {
    Ok(vec![unit(
        name.to_string(),
        PathBuf::from("."),
        None,
        pipeline,
        &[],
        None,
        slurm,
    )?])
}

/// `dir` relative to `root` (itself when it is not under it).
fn relative(dir: &Path, root: &Path) -> PathBuf {
    dir.strip_prefix(root)
        .map_or_else(|_| dir.to_path_buf(), Path::to_path_buf)
}

/// The units of a study: its stores in order, then its cases.
pub fn study(s: &StudyRun, slurm: &SlurmSpec) -> Result<Vec<Unit>, StudyError> {
    let chain = |k: Option<usize>| -> Vec<String> {
        k.map_or_else(Vec::new, |k| {
            s.share.stores[k]
                .chain
                .iter()
                .map(|(n, _)| n.clone())
                .collect()
        })
    };
    let mut units = Vec::new();
    for (k, store) in s.share.stores.iter().enumerate() {
        let own: Vec<String> = store.chain.iter().map(|(n, _)| n.clone()).collect();
        let not_own: Vec<String> = s.cases[store.members[0]]
            .pipeline
            .fingerprints()?
            .into_iter()
            .map(|(n, _)| n)
            .filter(|n| !own.contains(n) || chain(store.from).contains(n))
            .collect();
        units.push(unit(
            format!(
                "shared {}",
                store
                    .dir
                    .file_name()
                    .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
            ),
            relative(&store.dir, &s.root),
            Some(s.cases[store.members[0]].id.clone()),
            s.store_pipeline(k),
            &not_own,
            store.from,
            slurm,
        )?);
    }
    for (c, case) in s.cases.iter().enumerate() {
        let seed = s.share.seed[c];
        units.push(unit(
            format!("case {}", case.id),
            relative(case.pipeline.work(), &s.root),
            Some(case.id.clone()),
            &case.pipeline,
            &chain(seed),
            seed,
            slurm,
        )?);
    }
    Ok(units)
}
