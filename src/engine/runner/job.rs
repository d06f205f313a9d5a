//! One program to run under supervision, and the settings of its run: environment, log name,
//! simulated time span for progress, the [`LogWatcher`] that reads its log, the signal that
//! asks it to stop cleanly, and MPI.

use super::mpi::{mpi_command, running_as_root};
use super::watch::LogWatcher;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Which processes receive the stop signal ([`Job::stop_signal`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GracefulTarget {
    /// The whole process group (a plain program and whatever it started).
    Group,
    /// Only the leader: an MPI launcher forwards the signal to its ranks, and a rank that
    /// also got it directly would see it twice (a program whose handler is reset after the
    /// first signal is killed by the second).
    Leader,
}

/// One program to run under supervision.
#[derive(Debug, Clone)]
pub struct Job {
    /// Short label for messages and progress, e.g. `morph/pimpleFoam`.
    pub label: String,
    pub program: String,
    pub args: Vec<String>,
    /// The complete environment of the child (nothing is inherited).
    pub env: Vec<(String, String)>,
    pub cwd: PathBuf,
    /// Directory of this job's logs, e.g. `<work>/log/morph`.
    pub log_dir: PathBuf,
    /// Log name stem, usually the program's file name.
    pub app: String,
    /// Simulated start time (0 unless set), for the progress percentage.
    pub start_time: f64,
    /// Simulated end time, for progress and ETA.
    pub end_time: Option<f64>,
    /// Reads the log as it grows: steps, monitored values, failures. `None`: the log is
    /// only written (no progress, failures only from the exit status).
    pub watcher: Option<Arc<dyn LogWatcher>>,
    /// The signal that asks the program to stop cleanly when the run is cancelled (for
    /// example one that makes it save its state first); SIGTERM follows after
    /// [`super::Supervision::stop_grace`]. `None`: cancellation sends SIGTERM at once.
    pub stop_signal: Option<libc::c_int>,
    /// Who gets the stop signal (SIGTERM and SIGKILL always go to the whole group).
    pub graceful: GracefulTarget,
    /// Cores it occupies in a [`super::CoreBudget`] (the number of MPI ranks).
    pub cores: usize,
}

impl Job {
    /// A job running `program` in `cwd`, logging to `log_dir/<program>.N.log`, empty
    /// environment, no watcher, no stop signal.
    pub fn new(program: &str, args: &[&str], cwd: &Path, log_dir: &Path) -> Self {
        let app = Path::new(program)
            .file_name()
            .map_or_else(|| program.to_string(), |n| n.to_string_lossy().into_owned());
        Job {
            label: app.clone(),
            program: program.to_string(),
            args: args.iter().map(|s| s.to_string()).collect(),
            env: Vec::new(),
            cwd: cwd.to_path_buf(),
            log_dir: log_dir.to_path_buf(),
            app,
            start_time: 0.0,
            end_time: None,
            watcher: None,
            stop_signal: None,
            graceful: GracefulTarget::Group,
            cores: 1,
        }
    }

    pub fn env(mut self, key: &str, value: &str) -> Self {
        self.env.push((key.to_string(), value.to_string()));
        self
    }

    /// This process's environment plus `extra` (e.g. what an installation needs); `extra`
    /// wins on a clash.
    pub fn inherit_env(mut self, extra: &[(String, String)]) -> Self {
        self.env = std::env::vars()
            .filter(|(k, _)| !extra.iter().any(|(e, _)| e == k))
            .collect();
        self.env.extend(extra.iter().cloned());
        self
    }

    /// Log name stem (default: the program's file name), e.g. `pimpleFoam.aoa4` for one of
    /// several concurrent cases of a stage.
    pub fn log_name(mut self, name: &str) -> Self {
        self.app = name.to_string();
        self
    }

    pub fn end_time(mut self, t: f64) -> Self {
        self.end_time = Some(t);
        self
    }

    /// The simulated time the job starts from (progress counts from it).
    pub fn start_time(mut self, t: f64) -> Self {
        self.start_time = t;
        self
    }

    pub fn label(mut self, label: &str) -> Self {
        self.label = label.to_string();
        self
    }

    /// Read the log with `watcher`.
    pub fn watch(mut self, watcher: impl LogWatcher + 'static) -> Self {
        self.watcher = Some(Arc::new(watcher));
        self
    }

    /// Ask the program to stop cleanly with `signal` on cancellation (see
    /// [`Job::stop_signal`]).
    pub fn stop_signal(mut self, signal: libc::c_int) -> Self {
        self.stop_signal = Some(signal);
        self
    }

    /// Run on `np` MPI ranks: `mpirun -np N program args...` (the program's own flag for a
    /// parallel run belongs in `args`); the stop signal then goes to `mpirun` only, which
    /// forwards it. Unchanged for `np <= 1`.
    pub fn mpi(mut self, np: usize) -> Self {
        if np > 1 {
            let (program, args) = mpi_command(np, &self.program, &self.args, running_as_root());
            self.program = program;
            self.args = args;
            self.graceful = GracefulTarget::Leader;
            self.cores = np;
        }
        self
    }
}
