//! The commands on a study spec (one with a `study` section): every case is resolved and
//! checked like a single run before anything starts; `run` runs them (shared work once,
//! `--jobs` at a time), `status` and `clean` cover all cases or one (`--case`).

use std::path::Path;

use anyhow::{Context, Result, bail};

use pipeline::pipeline::Pipeline;
use pipeline::pipeline::setup::Setup;
use pipeline::spec::{Spec, Study};
use pipeline::study::{CaseRun, CaseStatus, StudyOptions, StudyRun, case_dir};

use super::{AeroArg, Command, WorkDirArg, backend, work_dir};

/// Handle `cmd` when its spec is a study; `Ok(false)` for a single pipeline.
pub(super) fn dispatch(cmd: &Command) -> Result<bool> {
    let (file, case) = match cmd {
        Command::Run { file, case, .. }
        | Command::Status { file, case, .. }
        | Command::Clean { file, case, .. } => (file, case.case.as_deref()),
        Command::Validate { file, .. } => (file, None),
    };
    let Some(study) = Spec::load_study(file)? else {
        if case.is_some() {
            bail!("--case applies to study specs only (a spec with a `study` section)");
        }
        if matches!(cmd, Command::Run { jobs: Some(_), .. }) {
            bail!("--jobs applies to study specs only (a spec with a `study` section)");
        }
        return Ok(false);
    };
    match cmd {
        Command::Validate {
            work, aero, large, ..
        } => {
            let s = prepare(&study, file, work, aero, Some(large.allow_large))?;
            println!(
                "{}: ok (a study of {} case(s), {} shared stage group(s)): {}",
                file.display(),
                s.cases.len(),
                s.share.stores.len(),
                s.cases
                    .iter()
                    .map(|c| c.id.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        Command::Run {
            work,
            aero,
            force,
            quiet,
            json,
            large,
            jobs,
            ..
        } => {
            let s = prepare(&study, file, work, aero, Some(large.allow_large))?;
            let opts = StudyOptions {
                force: force.clone(),
                case: case.map(str::to_string),
                jobs: jobs.map_or(0, |j| j as usize),
                catch_signals: true,
            };
            run(&s, &opts, *quiet, *json)?;
        }
        Command::Status { work, aero, .. } => {
            let s = prepare(&study, file, work, aero, None)?;
            print!("{}", s.status_text(case)?);
        }
        Command::Clean { work, .. } => {
            let root = work_dir(&study.base, work);
            let dir = case.map_or_else(|| root.clone(), |id| case_dir(&root, id));
            if let Some(id) = case
                && study.case(id).is_none()
            {
                bail!("no case `{id}` in the study");
            }
            if pipeline::study::clean(&root, case)
                .with_context(|| format!("cannot clean {}", dir.display()))?
            {
                println!("removed {}", dir.display());
            } else {
                println!("nothing to clean: {} does not exist", dir.display());
            }
        }
    }
    Ok(true)
}

/// Resolve every case (with the checks of a run when `allow_large` is given, else as
/// `status` does) and plan what they share.
fn prepare(
    study: &Study,
    file: &Path,
    work: &WorkDirArg,
    aero: &AeroArg,
    allow_large: Option<bool>,
) -> Result<StudyRun> {
    let root = work_dir(&study.base, work);
    let command: Vec<String> = std::env::args().collect();
    let mut cases = Vec::new();
    for case in &study.cases {
        let dir = case_dir(&root, &case.id);
        if aero.aero.is_some() && case.spec.cfd.is_none() {
            bail!(
                "{}: --aero applies to pipelines with a `cfd` section only",
                file.display()
            );
        }
        let context = || format!("case `{}`", case.id);
        let setup = match allow_large {
            Some(allow) => super::setup(&case.spec, file, backend(aero, None), &dir, allow)
                .with_context(context)?,
            None => {
                Setup::resolve(&case.spec, file, backend(aero, Some(&dir))).with_context(context)?
            }
        };
        let pipeline = Pipeline::new(setup, &dir, command.clone()).with_context(context)?;
        cases.push(CaseRun {
            id: case.id.clone(),
            values: case.values.clone(),
            pipeline,
        });
    }
    let index = |id: &str| study.cases.iter().position(|c| c.id == id);
    let pairs = study
        .alpha_pairs()
        .into_iter()
        .filter_map(|(a, b)| Some((index(&a.id)?, index(&b.id)?)))
        .collect();
    let paths = study.paths().into_iter().map(String::from).collect();
    StudyRun::new(&study.base.name, &root, paths, cases, pairs, &command)
        .with_context(|| file.display().to_string())
}

/// Run the study and print its key numbers: a table, or with `json` one JSON document on
/// stdout (the study, and per case its values, status, work directory and per variant the
/// lowest flutter speed during the morph and the settled one).
fn run(s: &StudyRun, opts: &StudyOptions, quiet: bool, json: bool) -> Result<()> {
    let t0 = std::time::Instant::now();
    let progress: Box<dyn std::io::Write + Send> = if quiet {
        Box::new(std::io::sink())
    } else {
        Box::new(std::io::stderr())
    };
    let statuses = s
        .run(opts, progress)
        .with_context(|| format!("study `{}` failed", s.name))?;
    let keys: Vec<Vec<KeyNumbers>> = s
        .cases
        .iter()
        .zip(&statuses)
        .map(|(c, st)| key_numbers(c, st))
        .collect();
    if json {
        print_json(s, &statuses, &keys, t0.elapsed().as_secs_f64())?;
    } else if !quiet {
        print_table(s, &statuses, &keys);
        println!(
            "{}: {} case(s) in {:.2} s; results in {}",
            s.name,
            s.cases.len(),
            t0.elapsed().as_secs_f64(),
            s.root.join("results").display()
        );
    }
    Ok(())
}

/// One variant's key numbers of a case, m/s.
#[derive(Debug, serde::Serialize)]
struct KeyNumbers {
    variant: String,
    lowest_flutter_speed_morph_m_s: Option<f64>,
    settled_flutter_speed_m_s: Option<f64>,
}

/// The key numbers of each variant of a case that is done (none otherwise).
fn key_numbers(c: &CaseRun, status: &CaseStatus) -> Vec<KeyNumbers> {
    if *status != CaseStatus::Done {
        return Vec::new();
    }
    let results = c.pipeline.work().join("results");
    let rows: Vec<pipeline::results::FlutterTimeRow> =
        pipeline::results::read_rows(&results).unwrap_or_default();
    if rows.is_empty() {
        return analytical_key_numbers(&results);
    }
    let mut variants: Vec<String> = Vec::new();
    for r in &rows {
        if !variants.contains(&r.variant) {
            variants.push(r.variant.clone());
        }
    }
    variants
        .into_iter()
        .map(|v| {
            let (lo, settled) = pipeline::study::combine::key_numbers(&rows, &v);
            KeyNumbers {
                variant: v,
                lowest_flutter_speed_morph_m_s: lo,
                settled_flutter_speed_m_s: settled,
            }
        })
        .collect()
}

/// An analytical case's key numbers: per variant the lowest flutter speed over its morph
/// states and the flutter speed of its last (most extended) state.
fn analytical_key_numbers(results: &Path) -> Vec<KeyNumbers> {
    let rows: Vec<pipeline::results::SummaryRow> =
        pipeline::results::read_rows(results).unwrap_or_default();
    let mut out: Vec<KeyNumbers> = Vec::new();
    for r in &rows {
        if !out.iter().any(|k| k.variant == r.variant) {
            let mine = rows.iter().filter(|x| x.variant == r.variant);
            let lowest = mine
                .clone()
                .filter_map(|x| x.flutter_speed_m_s)
                .min_by(f64::total_cmp);
            let last = mine.max_by(|a, b| a.p.total_cmp(&b.p));
            out.push(KeyNumbers {
                variant: r.variant.clone(),
                lowest_flutter_speed_morph_m_s: lowest,
                settled_flutter_speed_m_s: last.and_then(|x| x.flutter_speed_m_s),
            });
        }
    }
    out
}

fn print_table(s: &StudyRun, statuses: &[CaseStatus], keys: &[Vec<KeyNumbers>]) {
    println!(
        "{:<40} {:<10} {:<18} {:>14} {:>14}",
        "case", "status", "variant", "min V_F morph", "settled V_F"
    );
    let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2}"));
    for ((c, st), k) in s.cases.iter().zip(statuses).zip(keys) {
        let first = k.first();
        println!(
            "{:<40} {:<10} {:<18} {:>14} {:>14}",
            c.id,
            st.word(),
            first.map_or("", |k| k.variant.as_str()),
            f(first.and_then(|k| k.lowest_flutter_speed_morph_m_s)),
            f(first.and_then(|k| k.settled_flutter_speed_m_s))
        );
    }
}

fn print_json(
    s: &StudyRun,
    statuses: &[CaseStatus],
    keys: &[Vec<KeyNumbers>],
    seconds: f64,
) -> Result<()> {
    let cases: Vec<serde_json::Value> = s
        .cases
        .iter()
        .zip(statuses)
        .zip(keys)
        .map(|((c, st), k)| {
            serde_json::json!({
                "case": c.id,
                "values": c.values.iter().cloned().collect::<serde_json::Map<_, _>>(),
                "status": st.word(),
                "work_dir": c.pipeline.work(),
                "variants": k,
            })
        })
        .collect();
    let v = serde_json::json!({
        "study": s.name,
        "work_dir": s.root,
        "results": s.root.join("results"),
        "seconds": seconds,
        "cases": cases,
    });
    println!("{}", serde_json::to_string_pretty(&v)?);
    Ok(())
}
