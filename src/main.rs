//! The `pipeline` command line: thin over the library; errors get `anyhow` context and
//! end in one line on stderr with a non-zero exit code.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};

use pipeline::pipeline::{Options, Pipeline};
use pipeline::results::SummaryRow;
use pipeline::spec::{AeroBackend, Spec};

/// Flutter of a span-morphing wing, from strip theory or from OpenFOAM simulations of the morph.
#[derive(Debug, Parser)]
#[command(name = "pipeline", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a pipeline (skips stages that are already done and unchanged).
    Run {
        /// The pipeline spec (YAML).
        file: PathBuf,
        #[command(flatten)]
        work: WorkDirArg,
        /// Override the spec's aerodynamic backend for the CFD stages.
        #[arg(long, value_enum)]
        aero: Option<AeroBackendArg>,
        /// Rerun this stage and everything downstream of it (repeatable).
        #[arg(long, value_name = "STAGE")]
        force: Vec<String>,
    },
    /// Check a pipeline spec without running anything.
    Validate {
        /// The pipeline spec (YAML).
        file: PathBuf,
    },
    /// Show each stage of a run: done, stale (and why), pending or failed.
    Status {
        /// The pipeline spec (YAML).
        file: PathBuf,
        #[command(flatten)]
        work: WorkDirArg,
    },
    /// Remove a run's work directory.
    Clean {
        /// The pipeline spec (YAML).
        file: PathBuf,
        #[command(flatten)]
        work: WorkDirArg,
    },
}

#[derive(Debug, clap::Args)]
struct WorkDirArg {
    /// Work directory of the run [default: runs/<pipeline name>].
    #[arg(long, value_name = "DIR")]
    work_dir: Option<PathBuf>,
}

/// Where the force histories of the CFD stages come from.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum AeroBackendArg {
    /// Replay recorded OpenFOAM force files (CI, quick start).
    Canned,
    /// Synthesise a lifting-line lift history written in OpenFOAM's format (CI).
    Stub,
    /// Run the real OpenFOAM chain.
    Openfoam,
}

fn main() -> ExitCode {
    // Die quietly on a closed pipe (`pipeline status … | head`), like other Unix tools,
    // instead of panicking in println!.
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the outermost context and its causes.
            let mut line = format!("error: {e}");
            for cause in e.chain().skip(1) {
                line.push_str(&format!(": {cause}"));
            }
            eprintln!("{line}");
            ExitCode::FAILURE
        }
    }
}

fn work_dir(spec: &Spec, arg: &WorkDirArg) -> PathBuf {
    arg.work_dir
        .clone()
        .unwrap_or_else(|| Path::new("runs").join(&spec.name))
}

impl From<AeroBackendArg> for AeroBackend {
    fn from(a: AeroBackendArg) -> Self {
        match a {
            AeroBackendArg::Canned => AeroBackend::Canned,
            AeroBackendArg::Stub => AeroBackend::Stub,
            AeroBackendArg::Openfoam => AeroBackend::Openfoam,
        }
    }
}

fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Validate { file } => {
            let spec = Spec::load(&file)?;
            println!(
                "{}: ok ({} aerodynamic variant(s), {} morph state(s), {} speeds{})",
                file.display(),
                spec.aero.len(),
                spec.extensions().len(),
                spec.speeds().len(),
                spec.cfd.as_ref().map_or(String::new(), |c| format!(
                    ", CFD backend {:?}",
                    c.backend
                )
                .to_lowercase())
            );
            Ok(())
        }
        Command::Run {
            file,
            work,
            aero,
            force,
        } => {
            let spec = Spec::load(&file)?;
            let dir = work_dir(&spec, &work);
            if aero.is_some() && spec.cfd.is_none() {
                anyhow::bail!(
                    "{}: --aero applies to pipelines with a `cfd` section only",
                    file.display()
                );
            }
            let t0 = std::time::Instant::now();
            let pipeline = Pipeline::new(&spec, &file, &dir, aero.map(Into::into))
                .with_context(|| file.display().to_string())?;
            let opts = Options {
                backend: aero.map(Into::into),
                force,
                progress: true,
                catch_signals: true,
            };
            let mut out = std::io::stdout();
            let report = pipeline
                .run(&opts, &mut out)
                .with_context(|| format!("pipeline `{}` failed", spec.name))?;
            let results = dir.join("results");
            if spec.cfd.is_none() && report.ran.iter().any(|s| s == "flutter") {
                print_summary(&results.join("flutter_summary.csv"))?;
            }
            println!(
                "{}: {} stage(s) ran, {} skipped in {:.2} s; results in {}",
                spec.name,
                report.ran.len(),
                report.skipped.len(),
                t0.elapsed().as_secs_f64(),
                results.display()
            );
            Ok(())
        }
        Command::Status { file, work } => {
            let spec = Spec::load(&file)?;
            let dir = work_dir(&spec, &work);
            let pipeline = Pipeline::new(&spec, &file, &dir, None)
                .with_context(|| file.display().to_string())?;
            let status = pipeline.status()?;
            if let Some(h) = &status.running {
                println!(
                    "a run is active: pid {} on {} since {}",
                    h.pid.map_or("?".to_string(), |p| p.to_string()),
                    h.host,
                    h.started
                );
            }
            for s in &status.plan.stages {
                println!("{:<10} {}", s.name, s.decision);
            }
            Ok(())
        }
        Command::Clean { file, work } => {
            let spec = Spec::load(&file)?;
            let dir = work_dir(&spec, &work);
            if pipeline::engine::clean(&dir)
                .with_context(|| format!("cannot clean {}", dir.display()))?
            {
                println!("removed {}", dir.display());
            } else {
                println!("nothing to clean: {} does not exist", dir.display());
            }
            Ok(())
        }
    }
}

/// A compact flutter summary from `flutter_summary.csv`: every state when there are few,
/// else about ten per variant.
fn print_summary(path: &Path) -> Result<()> {
    let mut reader =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    let rows: Vec<SummaryRow> = reader
        .deserialize()
        .collect::<Result<_, _>>()
        .with_context(|| format!("cannot read {}", path.display()))?;
    let rows = pipeline::results::summary::one_per_state(&rows);
    let opt = |v: Option<f64>, prec: usize| v.map_or("-".to_string(), |x| format!("{x:.prec$}"));
    println!(
        "{:<18} {:>6} {:>9} {:>11} {:>9} {:>11} {:>9} {:>5}",
        "variant", "p", "span m", "V_F m/s", "f_F Hz", "V_div m/s", "dV_F %", "mode"
    );
    let variants = pipeline::results::summary::variants(&rows);
    for v in variants {
        let mine: Vec<&SummaryRow> = rows.iter().filter(|r| r.variant == v).collect();
        let n = mine.len();
        let stride = if n > 12 { n.div_ceil(10) } else { 1 };
        for (i, r) in mine.iter().enumerate() {
            if i % stride != 0 && i + 1 != n {
                continue;
            }
            println!(
                "{:<18} {:>6.3} {:>9.3} {:>11} {:>9} {:>11} {:>9} {:>5}",
                r.variant,
                r.p,
                r.span_m,
                opt(r.flutter_speed_m_s, 3),
                opt(r.flutter_frequency_hz, 3),
                opt(r.divergence_speed_m_s, 3),
                opt(r.change_from_baseline_pct, 2),
                r.critical_mode.as_deref().unwrap_or("-")
            );
        }
    }
    Ok(())
}
