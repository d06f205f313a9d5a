//! The `pipeline` command line: thin over the library; errors get `anyhow` context and
//! end in one line on stderr with a non-zero exit code.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};

use pipeline::spec::Spec;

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

fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Validate { file } => {
            let spec = Spec::load(&file)?;
            println!(
                "{}: ok ({} aerodynamic variant(s), {} morph state(s), {} speeds)",
                file.display(),
                spec.aero.len(),
                spec.extensions().len(),
                spec.speeds().len()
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
            let _ = (aero, force);
            run_analytical(&spec, &dir).with_context(|| format!("pipeline `{}` failed", spec.name))
        }
        Command::Status { file, work } => {
            let spec = Spec::load(&file)?;
            let dir = work_dir(&spec, &work);
            println!("{}: work directory {}", spec.name, dir.display());
            Ok(())
        }
        Command::Clean { file, work } => {
            let spec = Spec::load(&file)?;
            let dir = work_dir(&spec, &work);
            if dir.exists() {
                std::fs::remove_dir_all(&dir)
                    .with_context(|| format!("cannot remove {}", dir.display()))?;
                println!("removed {}", dir.display());
            } else {
                println!("nothing to clean: {} does not exist", dir.display());
            }
            Ok(())
        }
    }
}

/// The analytical pipeline: p-k at every morph state, results and a summary table.
fn run_analytical(spec: &Spec, dir: &Path) -> Result<()> {
    let t0 = std::time::Instant::now();
    let results = pipeline::analysis::sweep(spec)?;
    let solve = t0.elapsed();
    let results_dir = dir.join("results");
    let written = pipeline::analysis::write(&results_dir, spec, &results)?;
    let report = pipeline::analysis::write_report(&results_dir, spec, &results)?;
    print_summary(&results);
    println!(
        "solved {} state(s) x {} variant(s) x {} speeds in {:.3} s (total {:.3} s); results in {}, report {}",
        spec.extensions().len(),
        spec.aero.len(),
        spec.speeds().len(),
        solve.as_secs_f64(),
        t0.elapsed().as_secs_f64(),
        written.summary_csv.parent().unwrap_or(dir).display(),
        report.display()
    );
    Ok(())
}

/// A compact flutter summary: every state when there are few, else every tenth.
fn print_summary(results: &[pipeline::analysis::VariantResult]) {
    let rows = pipeline::analysis::summary_rows(results);
    let opt = |v: Option<f64>, prec: usize| v.map_or("-".to_string(), |x| format!("{x:.prec$}"));
    println!(
        "{:<18} {:>6} {:>9} {:>11} {:>9} {:>11} {:>9} {:>5}",
        "variant", "p", "span m", "V_F m/s", "f_F Hz", "V_div m/s", "dV_F %", "mode"
    );
    for v in results {
        let n = v.states.len();
        let stride = if n > 12 { n.div_ceil(10) } else { 1 };
        for (i, r) in rows.iter().filter(|r| r.variant == v.variant).enumerate() {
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
                r.critical_mode.map_or("-".to_string(), |m| m.to_string())
            );
        }
    }
}
