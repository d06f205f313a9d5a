//! Following a log file while the program appends to it: a thread reads what was appended in
//! batches every [`POLL`], splits it into lines and hands each to the job's [`LogWatcher`];
//! steps and monitored values go to the shared [`Live`] state, the first failure to the
//! supervisor at once.
//!
//! The program writes straight into its log file (as with a shell redirection, so its writes
//! cost exactly what they cost without a supervisor); reading in batches means 20 cheap
//! wake-ups a second whatever the output rate, and failures are seen within [`POLL`].

use super::progress::Live;
use super::watch::{Failure, LineEvent, LogWatcher};
use std::fs::File;
use std::io::{self, Read};
use std::sync::Arc;
use std::sync::mpsc::{self as std_mpsc, RecvTimeoutError, TryRecvError};
use std::time::Duration;
use tokio::sync::{mpsc, oneshot};

/// How often the follower looks for new log text.
pub const POLL: Duration = Duration::from_millis(50);

/// How long [`Follower::finish`] waits for the last read of the log.
const FINISH_TIMEOUT: Duration = Duration::from_secs(5);

/// What the follower tells the supervisor at once.
#[derive(Debug, Clone)]
pub enum Alert {
    /// The first failure in the log.
    Failure(Failure),
    /// The watcher's [`LineEvent::Done`] (sent once).
    Done,
}

/// What the follower found.
#[derive(Debug, Default)]
pub struct Summary {
    /// The first failure in the log.
    pub failure: Option<Failure>,
    /// Reading the log failed (the run's result is then an error too).
    pub io_error: Option<io::Error>,
}

/// The follower thread of one run.
pub struct Follower {
    stop: std_mpsc::Sender<()>,
    done: oneshot::Receiver<Summary>,
}

impl Follower {
    /// Follow `log` (opened for reading at its start) with `watcher`; the first failure and
    /// the first [`LineEvent::Done`] are also sent on `alerts`.
    pub fn start(
        log: File,
        watcher: Arc<dyn LogWatcher>,
        live: Arc<Live>,
        alerts: mpsc::UnboundedSender<Alert>,
    ) -> Self {
        let (stop, stop_rx) = std_mpsc::channel();
        let (done_tx, done) = oneshot::channel();
        std::thread::spawn(move || {
            let sink = Sink {
                watcher,
                live,
                alerts,
                done: false,
                summary: Summary::default(),
            };
            let _ = done_tx.send(follow(log, &stop_rx, sink));
        });
        Follower { stop, done }
    }

    /// The program and its group are gone: read the rest of the log and return what was
    /// found (nothing if the thread does not answer within a few seconds).
    pub async fn finish(self) -> Summary {
        let _ = self.stop.send(());
        tokio::time::timeout(FINISH_TIMEOUT, self.done)
            .await
            .ok()
            .and_then(Result::ok)
            .unwrap_or_default()
    }
}

/// The follower loop: drain, sleep [`POLL`] (or until `stop`), repeat; after `stop` one last
/// drain, then the unterminated last line.
fn follow(mut log: File, stop: &std_mpsc::Receiver<()>, mut sink: Sink) -> Summary {
    let mut buf = vec![0u8; 256 * 1024];
    let mut lines = Lines::default();
    loop {
        // Decide before draining, so the last drain happens after the program is gone.
        let last = !matches!(stop.try_recv(), Err(TryRecvError::Empty));
        if let Err(e) = drain(&mut log, &mut buf, &mut lines, &mut sink) {
            sink.summary.io_error = Some(e);
            return sink.summary;
        }
        if last {
            break;
        }
        if !matches!(stop.recv_timeout(POLL), Err(RecvTimeoutError::Timeout)) {
            // Stop requested: one more drain, then finish.
            let _ = drain(&mut log, &mut buf, &mut lines, &mut sink);
            break;
        }
    }
    lines.finish(&mut |l| sink.line(l));
    sink.summary
}

/// Read everything appended since the last call and hand its complete lines to `sink`.
fn drain(log: &mut File, buf: &mut [u8], lines: &mut Lines, sink: &mut Sink) -> io::Result<()> {
    loop {
        match log.read(buf) {
            Ok(0) => return Ok(()),
            Ok(n) => lines.feed(&buf[..n], &mut |l| sink.line(l)),
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
}

/// Splits a byte stream into lines, keeping an incomplete last line for the next batch.
#[derive(Debug, Default)]
struct Lines {
    partial: Vec<u8>,
}

impl Lines {
    /// Call `f` for each line completed by `bytes` (without its `\n`).
    fn feed(&mut self, mut bytes: &[u8], f: &mut impl FnMut(&[u8])) {
        while let Some(i) = memchr::memchr(b'\n', bytes) {
            if self.partial.is_empty() {
                f(&bytes[..i]);
            } else {
                self.partial.extend_from_slice(&bytes[..i]);
                f(&std::mem::take(&mut self.partial));
            }
            bytes = &bytes[i + 1..];
        }
        self.partial.extend_from_slice(bytes);
    }

    /// The unterminated last line, if any.
    fn finish(self, f: &mut impl FnMut(&[u8])) {
        if !self.partial.is_empty() {
            f(&self.partial);
        }
    }
}

/// Where classified lines go.
struct Sink {
    watcher: Arc<dyn LogWatcher>,
    live: Arc<Live>,
    alerts: mpsc::UnboundedSender<Alert>,
    /// [`Alert::Done`] was sent.
    done: bool,
    summary: Summary,
}

impl Sink {
    fn line(&mut self, line: &[u8]) {
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let Ok(text) = std::str::from_utf8(line) else {
            return;
        };
        match self.watcher.line(text) {
            LineEvent::None => {}
            LineEvent::Time(t) => self.live.step(t),
            LineEvent::Monitor(v) => self.live.monitor(v),
            LineEvent::Failure(f) => {
                if self.summary.failure.is_none() {
                    let _ = self.alerts.send(Alert::Failure(f.clone()));
                    self.summary.failure = Some(f);
                }
            }
            LineEvent::Done => {
                if !self.done {
                    self.done = true;
                    let _ = self.alerts.send(Alert::Done);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn split(chunks: &[&str]) -> Vec<String> {
        let mut out = Vec::new();
        let mut lines = Lines::default();
        let mut f = |l: &[u8]| out.push(String::from_utf8_lossy(l).into_owned());
        for c in chunks {
            lines.feed(c.as_bytes(), &mut f);
        }
        lines.finish(&mut f);
        out
    }

    #[test]
    fn lines_across_batches() {
        assert_eq!(split(&["a\nb", "c\n", "\nd"]), ["a", "bc", "", "d"]);
        assert_eq!(split(&["x\n"]), ["x"]);
        assert!(split(&[""]).is_empty());
    }
}
