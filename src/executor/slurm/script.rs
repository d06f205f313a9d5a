//! The batch script of a job, rendered from `templates/slurm/stage.sbatch` (compiled in).

use std::path::{Path, PathBuf};

use minijinja::{Environment, UndefinedBehavior, context};

use super::SlurmError;
use super::plan::JobSpec;
use crate::spec::SlurmSpec;

const TEMPLATE: &str = include_str!("../../../templates/slurm/stage.sbatch");

/// What every job of a run shares.
#[derive(Debug, Clone)]
pub struct Context {
    /// The run's work directory (absolute).
    pub root: PathBuf,
    /// Where the jobs start (absolute; the submitter's directory).
    pub cwd: PathBuf,
    /// The `pipeline` program and the arguments every job's command starts with
    /// (`run <spec> --work-dir <root> --executor local`, `--aero`, `--allow-large`).
    pub command: Vec<String>,
    /// The spec's `slurm` section.
    pub slurm: SlurmSpec,
    /// `PIPELINE_CORES` of the jobs.
    pub cores: u32,
}

/// A job's name, script and log: `pl.<dir>.<stages>` with `[A-Za-z0-9._-]` only.
pub fn name(job: &JobSpec) -> String {
    let what = if job.stages.is_empty() {
        job.key.clone()
    } else {
        format!("{}.{}", job.dir.display(), job.stages.join("+"))
    };
    let clean: String = what
        .chars()
        .map(|c| match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '.' | '_' | '-' => c,
            '+' => '_',
            _ => '.',
        })
        .collect();
    format!("pl.{}", clean.trim_start_matches(['.', '/']))
}

/// `<root>/slurm/<name>.sbatch` and the output pattern `<root>/slurm/log/<name>.%j.out`.
pub fn paths(root: &Path, job: &JobSpec) -> (PathBuf, PathBuf) {
    let n = name(job);
    let dir = root.join("slurm");
    (
        dir.join(format!("{n}.sbatch")),
        dir.join("log").join(format!("{n}.%j.out")),
    )
}

/// Single-quoted for the shell.
pub fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"/._-=:+,@".contains(&b))
    {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// `D-HH:MM:00` for minutes.
pub fn time(minutes: u64) -> String {
    let (d, h, m) = (minutes / 1440, minutes % 1440 / 60, minutes % 60);
    format!("{d}-{h:02}:{m:02}:00")
}

/// The warning's margin before the time limit: 5 minutes, or a third of a shorter limit.
pub fn signal_seconds(minutes: u64) -> u64 {
    (minutes * 60 / 3).clamp(60, 300)
}

/// The job's command line.
fn command(ctx: &Context, job: &JobSpec) -> String {
    let mut args = ctx.command.clone();
    if let Some(c) = &job.case {
        args.extend(["--case".to_string(), c.clone()]);
    }
    for s in &job.stages {
        args.extend(["--only".to_string(), s.clone()]);
    }
    args.iter().map(|a| quote(a)).collect::<Vec<_>>().join(" ")
}

/// Render the script and write it; returns its path and the output pattern.
pub fn write(ctx: &Context, job: &JobSpec) -> Result<(PathBuf, PathBuf), SlurmError> {
    let (script, output) = paths(&ctx.root, job);
    let mut env = Environment::new();
    env.set_undefined_behavior(UndefinedBehavior::Strict);
    let s = &ctx.slurm;
    let text = env
        .render_str(
            TEMPLATE,
            context! {
                label => &job.label, script => script.display().to_string(), name => name(job),
                output => output.display().to_string(), ntasks => job.ntasks,
                time => time(job.minutes), signal_seconds => signal_seconds(job.minutes),
                partition => &s.partition, account => &s.account, sbatch_args => &s.sbatch_args,
                cwd => quote(&ctx.cwd.display().to_string()), cores => ctx.cores,
                launcher => s.mpi_launcher.program(), command => command(ctx, job),
            },
        )
        .map_err(|e| SlurmError::Template(e.to_string()))?
        + "\n";
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| SlurmError::Io { path, source }
    };
    std::fs::create_dir_all(output.parent().unwrap_or(&ctx.root)).map_err(io(&output))?;
    crate::atomic::write_str(&script, &text).map_err(io(&script))?;
    Ok((script, output))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_quotes_and_times() {
        let job = JobSpec {
            key: "cases/d-0.4:forces+slopes".into(),
            label: "case d-0.4: forces, slopes".into(),
            dir: "cases/d-0.4".into(),
            case: Some("d-0.4".into()),
            stages: vec!["forces".into(), "slopes".into()],
            ntasks: 1,
            minutes: 90,
            after: vec![],
        };
        assert_eq!(name(&job), "pl.cases.d-0.4.forces_slopes");
        assert_eq!(quote("a b'c"), r"'a b'\''c'");
        assert_eq!(quote("/x/y.yaml"), "/x/y.yaml");
        assert_eq!(time(90), "0-01:30:00");
        assert_eq!(time(1441), "1-00:01:00");
        assert_eq!(signal_seconds(10), 200);
        assert_eq!(signal_seconds(600), 300);
        let d = tempfile::tempdir().unwrap();
        let ctx = Context {
            root: d.path().to_path_buf(),
            cwd: d.path().to_path_buf(),
            command: vec!["pipeline".into(), "run".into(), "s.yaml".into()],
            slurm: SlurmSpec {
                partition: Some("short".into()),
                sbatch_args: vec!["--qos=low".into()],
                ..SlurmSpec::default()
            },
            cores: 2,
        };
        let (script, _) = write(&ctx, &job).unwrap();
        let text = std::fs::read_to_string(script).unwrap();
        for want in [
            "#SBATCH --ntasks=1\n",
            "#SBATCH --time=0-01:30:00\n",
            "#SBATCH --signal=B:USR1@300\n",
            "#SBATCH --partition=short\n#SBATCH --qos=low\n",
            "exec pipeline run s.yaml --case d-0.4 --only forces --only slopes\n",
        ] {
            assert!(text.contains(want), "{want:?} not in\n{text}");
        }
        assert!(!text.contains("--account"), "{text}");
    }
}
