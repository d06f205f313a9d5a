//! A cloneable cancellation token: Ctrl-C, SIGTERM or a failure elsewhere cancels it, and
//! every supervised child then stops gracefully. Cancelling a second time (a second Ctrl-C)
//! escalates: the supervisors skip the rest of the graceful wait and terminate their solvers.

use std::sync::Arc;
use std::sync::atomic::{AtomicI32, AtomicUsize, Ordering};
use tokio::sync::Notify;

#[derive(Debug, Default)]
struct Inner {
    count: AtomicUsize,
    /// The signal that cancelled first (0: none, or cancelled without a signal).
    signal: AtomicI32,
    notify: Notify,
}

/// Cancellation shared by every clone.
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<Inner>);

impl CancelToken {
    pub fn new() -> Self {
        Self::default()
    }

    /// Cancel (the first call) or escalate (later calls); wakes every waiting task.
    pub fn cancel(&self) {
        self.0.count.fetch_add(1, Ordering::SeqCst);
        self.0.notify.notify_waiters();
    }

    /// Cancel because the process received `signal` (recorded if it is the first cause).
    pub fn cancel_by_signal(&self, signal: i32) {
        let _ = self
            .0
            .signal
            .compare_exchange(0, signal, Ordering::SeqCst, Ordering::SeqCst);
        self.cancel();
    }

    /// The signal that cancelled the token first, if a signal did.
    pub fn signal(&self) -> Option<i32> {
        Some(self.0.signal.load(Ordering::SeqCst)).filter(|&s| s != 0)
    }

    pub fn is_cancelled(&self) -> bool {
        self.level() >= 1
    }

    /// True after a second cancellation: stop now, do not wait for a graceful stop.
    pub fn is_escalated(&self) -> bool {
        self.level() >= 2
    }

    fn level(&self) -> usize {
        self.0.count.load(Ordering::SeqCst)
    }

    async fn reached(&self, level: usize) {
        loop {
            let notified = self.0.notify.notified();
            if self.level() >= level {
                return;
            }
            notified.await;
        }
    }

    /// Resolves once the token is cancelled.
    pub async fn cancelled(&self) {
        self.reached(1).await
    }

    /// Resolves once the token is cancelled a second time.
    pub async fn escalated(&self) {
        self.reached(2).await
    }
}

/// Cancel `token` on Ctrl-C (SIGINT), SIGTERM or SIGUSR1 (the warning a batch scheduler sends
/// before a time limit, e.g. Slurm's `--signal=B:USR1@300`); a second signal escalates. Must be
/// called inside a tokio runtime; the returned task runs until the runtime ends.
pub fn cancel_on_signals(token: CancelToken) -> std::io::Result<tokio::task::JoinHandle<()>> {
    use tokio::signal::unix::{SignalKind, signal};
    let mut int = signal(SignalKind::interrupt())?;
    let mut term = signal(SignalKind::terminate())?;
    let mut usr1 = signal(SignalKind::user_defined1())?;
    Ok(tokio::spawn(async move {
        loop {
            let (name, number) = tokio::select! {
                _ = int.recv() => ("interrupted", libc::SIGINT),
                _ = term.recv() => ("SIGTERM", libc::SIGTERM),
                _ = usr1.recv() => ("SIGUSR1", libc::SIGUSR1),
            };
            if !token.is_cancelled() {
                eprintln!(
                    "pipeline: {name}; asking the solvers to write and stop \
                     (signal again to terminate them now)"
                );
            } else if !token.is_escalated() {
                eprintln!("pipeline: {name} again; terminating the solvers");
            }
            token.cancel_by_signal(number);
        }
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn levels() {
        let t = CancelToken::new();
        assert!(!t.is_cancelled());
        let t2 = t.clone();
        let waiter = tokio::spawn(async move { t2.escalated().await });
        t.cancel();
        t.cancelled().await;
        assert!(t.is_cancelled() && !t.is_escalated());
        t.cancel();
        waiter.await.unwrap();
        assert!(t.is_escalated());
        assert_eq!(t.signal(), None);
        let s = CancelToken::new();
        s.cancel_by_signal(libc::SIGTERM);
        s.cancel_by_signal(libc::SIGINT);
        assert_eq!(s.signal(), Some(libc::SIGTERM), "the first signal is kept");
    }
}
