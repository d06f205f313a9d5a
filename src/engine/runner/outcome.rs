//! How a supervised run ended: [`Finished`], or a [`RunError`] (could not start, could not
//! log, [`FailedRun`] with its [`Reason`], or cancelled).

use super::watch::Failure;
use std::fmt;
use std::io;
use std::os::unix::process::ExitStatusExt;
use std::path::PathBuf;
use std::process::ExitStatus;
use std::time::Duration;

/// Why a supervised run failed.
#[derive(Debug, Clone)]
pub enum Reason {
    /// A failure the job's watcher recognised in the log.
    Log(Failure),
    /// Non-zero exit code.
    Exit(i32),
    /// Floating point exception: killed by SIGFPE, or exit code 136 through a shell.
    FloatingPointExit,
    /// Killed by a signal (other than SIGFPE).
    Signal(i32),
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::Log(x) => x.fmt(f),
            Reason::Exit(134) => write!(f, "exit code 134 (aborted)"),
            Reason::Exit(c) => write!(f, "exit code {c}"),
            Reason::FloatingPointExit => write!(f, "floating point exception (SIGFPE, exit 136)"),
            Reason::Signal(s) => write!(f, "killed by signal {s}"),
        }
    }
}

/// Failure reason of an exit status, `None` for success (exit 136 = 128 + SIGFPE).
pub fn exit_reason(status: ExitStatus) -> Option<Reason> {
    if let Some(sig) = status.signal() {
        return Some(if sig == libc::SIGFPE {
            Reason::FloatingPointExit
        } else {
            Reason::Signal(sig)
        });
    }
    match status.code() {
        Some(0) => None,
        Some(136) => Some(Reason::FloatingPointExit),
        Some(c) => Some(Reason::Exit(c)),
        None => Some(Reason::Exit(-1)),
    }
}

/// Errors of a supervised run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("cannot start {program} in {cwd}: {source}")]
    Spawn {
        program: String,
        cwd: PathBuf,
        source: io::Error,
    },
    #[error("cannot create the log {path}: {source}")]
    Log { path: PathBuf, source: io::Error },
    #[error(transparent)]
    Failed(Box<FailedRun>),
    #[error("{label} cancelled ({}) at t = {}; log: {log}",
        if *graceful { "wrote and stopped" } else { "terminated" },
        last_time.map_or("?".to_string(), |t| t.to_string()))]
    Cancelled {
        label: String,
        /// The program exited with status 0 after the stop signal.
        graceful: bool,
        last_time: Option<f64>,
        log: PathBuf,
    },
}

/// The last value of the watcher's monitored quantity, e.g. `Courant max 812`.
#[derive(Debug, Clone, PartialEq)]
pub struct Monitored {
    /// [`super::LogWatcher::monitor_name`].
    pub name: String,
    pub value: f64,
}

impl fmt::Display for Monitored {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.name, self.value)
    }
}

/// ` at t = 0.35 (Courant max 812)`, or less when unknown.
fn where_(t: Option<f64>, monitored: &Option<Monitored>) -> String {
    match (t, monitored) {
        (Some(t), Some(m)) => format!(" at t = {t} ({m})"),
        (Some(t), None) => format!(" at t = {t}"),
        _ => String::new(),
    }
}

/// A failed run: why, when, where its log is and how the log ends.
#[derive(Debug, thiserror::Error)]
#[error("{label} failed{}: {reason}\n  log: {log}\n  last lines:\n{tail}",
    where_(*last_time, last_monitored), log = log.display())]
pub struct FailedRun {
    pub label: String,
    pub reason: Reason,
    /// Last simulated time seen ([`super::LineEvent::Time`]), when known.
    pub last_time: Option<f64>,
    /// Last monitored value seen ([`super::LineEvent::Monitor`]), when known.
    pub last_monitored: Option<Monitored>,
    pub log: PathBuf,
    /// The last [`super::Supervision::tail_lines`] lines of the log.
    pub tail: String,
}

/// A run that ended normally.
#[derive(Debug, Clone)]
pub struct Finished {
    pub log: PathBuf,
    /// Last simulated time seen in the log.
    pub last_time: Option<f64>,
    /// Number of steps ([`super::LineEvent::Time`]) seen.
    pub steps: u64,
    pub wall: Duration,
    /// The program was asked to stop because its watcher found the work done
    /// ([`super::LineEvent::Done`]), and it exited cleanly.
    pub stopped_early: bool,
}
