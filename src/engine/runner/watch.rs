//! What a supervised program's log tells the supervisor. A [`LogWatcher`], given per job,
//! turns each complete log line into a [`LineEvent`]: a new step at some simulated time (for
//! progress), the latest value of a monitored quantity (quoted when the run fails), a
//! [`Failure`] (with whether the program exits by itself), or nothing. The supervisor knows no
//! program's log format; the watchers do (e.g. OpenFOAM's in `cfd::foam::log`).

use std::error::Error;
use std::fmt;
use std::sync::Arc;

/// Number of log lines [`LogWatcher::conclude`] gets to finish a failure message.
pub const CONCLUDE_LINES: usize = 200;

/// Reads a program's log line by line as it is written.
///
/// Called for every line on the supervisor's log-following thread, so ordinary lines should
/// cost a few prefix or substring tests.
pub trait LogWatcher: fmt::Debug + Send + Sync {
    /// Classify one complete log line (without its line end; lines that are not UTF-8 are
    /// skipped).
    fn line(&self, line: &str) -> LineEvent;

    /// How failure messages name the quantity of [`LineEvent::Monitor`]: `failed at t = 0.3
    /// (<name> 40.3)`.
    fn monitor_name(&self) -> &str {
        "monitor"
    }

    /// The final form of a failure found in the log, once the program has stopped: `tail` is
    /// the end of the log (its last [`CONCLUDE_LINES`] lines), so that the message can quote
    /// what the program printed after the line that revealed the failure. Default: unchanged.
    fn conclude(&self, failure: Failure, _tail: &str) -> Failure {
        failure
    }
}

/// What one log line tells the supervisor.
#[derive(Debug, Clone)]
pub enum LineEvent {
    /// Nothing of interest.
    None,
    /// A new step started at simulated time `t` (counts a step; drives progress and ETA).
    Time(f64),
    /// The latest value of a monitored quantity that is within its limits (e.g. a maximum
    /// Courant number); the last one is quoted when the run fails.
    Monitor(f64),
    /// The line shows that the run failed.
    Failure(Failure),
    /// The program's work is done by the watcher's measure (e.g. a quantity it follows has
    /// settled): the supervisor asks it to stop with its stop signal, and a clean exit then
    /// counts as success ([`super::Finished::stopped_early`]). Ignored for a job without a
    /// stop signal.
    Done,
}

/// A failure recognised in a log: its typed cause (the watcher's own error type, reachable
/// through [`Failure::downcast_ref`]) and whether the program exits by itself.
#[derive(Debug, Clone)]
pub struct Failure {
    cause: Arc<dyn Error + Send + Sync>,
    exits_by_itself: bool,
}

impl Failure {
    /// A failure after which the program would keep running: the supervisor terminates it
    /// (SIGTERM, then SIGKILL).
    pub fn terminate(cause: impl Error + Send + Sync + 'static) -> Self {
        Failure {
            cause: Arc::new(cause),
            exits_by_itself: false,
        }
    }

    /// A failure the program reports on its way out (it prints the message, then exits): the
    /// supervisor lets it finish writing its log for [`super::Supervision::fatal_grace`]
    /// before it signals it.
    pub fn exiting(cause: impl Error + Send + Sync + 'static) -> Self {
        Failure {
            cause: Arc::new(cause),
            exits_by_itself: true,
        }
    }

    /// True when the program exits by itself after this failure.
    pub fn exits_by_itself(&self) -> bool {
        self.exits_by_itself
    }

    /// The watcher's error.
    pub fn cause(&self) -> &(dyn Error + Send + Sync + 'static) {
        &*self.cause
    }

    /// The watcher's error as its own type, if it is a `T`.
    pub fn downcast_ref<T: Error + 'static>(&self) -> Option<&T> {
        self.cause.downcast_ref::<T>()
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.cause.fmt(f)
    }
}
