//! The stop sequence of one run: what to signal, to whom, and how long to wait, as a failure
//! is seen in the log, the run is cancelled (once, or twice), or a grace period ends.
//!
//! Cancelled: the job's stop signal (to the group, or to the leader of an MPI run), then
//! SIGTERM to the group after `stop_grace`, then SIGKILL after `term_grace`; a second cancel
//! skips to SIGTERM. A failure in the log: a program that exits by itself gets `fatal_grace`
//! to finish its log, any other one SIGTERM at once; SIGKILL follows as above.

use super::Supervision;
use super::job::{GracefulTarget, Job};
use super::process::{signal_group, signal_pid};
use std::time::Duration;
use tokio::time::Instant;

/// Where the sequence is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Running,
    /// The stop signal was sent, or a program that exits by itself is given time to.
    Graceful,
    Term,
    Kill,
}

/// The stop sequence of one run.
#[derive(Debug)]
pub struct StopSequence<'a> {
    pid: libc::pid_t,
    job: &'a Job,
    sup: &'a Supervision,
    phase: Phase,
    deadline: Instant,
    /// Cancelled at least once.
    pub cancelled: bool,
    /// A failure was seen in the log.
    pub failing: bool,
    /// The watcher said the work is done and the stop signal was sent for it.
    pub finishing: bool,
}

impl<'a> StopSequence<'a> {
    /// The sequence for the group led by `pid`.
    pub fn new(pid: libc::pid_t, job: &'a Job, sup: &'a Supervision) -> Self {
        StopSequence {
            pid,
            job,
            sup,
            phase: Phase::Running,
            deadline: Instant::now() + Duration::from_secs(365 * 86400),
            cancelled: false,
            failing: false,
            finishing: false,
        }
    }

    /// A failure in the log.
    pub fn failure(&mut self, exits_by_itself: bool) {
        self.failing = true;
        if self.phase == Phase::Running {
            if exits_by_itself {
                self.wait(Phase::Graceful, self.sup.fatal_grace);
            } else {
                self.terminate();
            }
        }
    }

    /// The run was cancelled: the stop signal, or SIGTERM when the job has none.
    pub fn cancel(&mut self) {
        self.cancelled = true;
        if self.phase != Phase::Running {
            return;
        }
        if !self.graceful_stop() {
            self.terminate();
        }
    }

    /// The watcher found the work done: the stop signal, as for a cancellation, but the
    /// clean exit that follows is a success. Nothing for a job without a stop signal (it
    /// runs to its own end).
    pub fn finish(&mut self) {
        if self.phase == Phase::Running && self.graceful_stop() {
            self.finishing = true;
        }
    }

    /// Send the job's stop signal and wait for it; false when the job has none.
    fn graceful_stop(&mut self) -> bool {
        let Some(sig) = self.job.stop_signal else {
            return false;
        };
        match self.job.graceful {
            GracefulTarget::Group => signal_group(self.pid, sig),
            GracefulTarget::Leader => signal_pid(self.pid, sig),
        }
        self.wait(Phase::Graceful, self.sup.stop_grace);
        true
    }

    /// Whether a second cancel would shorten the wait (the graceful wait of a cancelled run).
    pub fn can_escalate(&self) -> bool {
        self.cancelled && self.phase == Phase::Graceful
    }

    /// A second cancel: do not wait for the graceful stop.
    pub fn escalate(&mut self) {
        self.terminate();
    }

    /// Whether a deadline is pending (the sequence started and SIGKILL was not sent yet).
    pub fn waiting(&self) -> bool {
        matches!(self.phase, Phase::Graceful | Phase::Term)
    }

    pub fn deadline(&self) -> Instant {
        self.deadline
    }

    /// The deadline passed: after the graceful wait SIGTERM, after SIGTERM SIGKILL.
    pub fn deadline_passed(&mut self) {
        if self.phase == Phase::Graceful {
            self.terminate();
        } else {
            signal_group(self.pid, libc::SIGKILL);
            self.phase = Phase::Kill;
        }
    }

    fn terminate(&mut self) {
        signal_group(self.pid, libc::SIGTERM);
        self.wait(Phase::Term, self.sup.term_grace);
    }

    fn wait(&mut self, phase: Phase, grace: Duration) {
        self.phase = phase;
        self.deadline = Instant::now() + grace;
    }
}
