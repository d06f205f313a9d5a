//! The supervisor against fake solvers (`/bin/sh` scripts that print OpenFOAM-like logs,
//! watched by the OpenFOAM log watcher): progress parsing, each failure class with its log
//! tail, cancellation (the graceful stop signal, escalation to SIGKILL, dropped future), no
//! orphans, and log numbering across reruns; and the generic parts (a job without a watcher
//! or a stop signal, a watcher of another program). No OpenFOAM needed.

use pipeline::cfd::foam::log::{FoamLog, LogFailure};
use pipeline::engine::runner::{
    CancelToken, Failure, Job, LineEvent, LogWatcher, Reason, RunError, Supervision, log, supervise,
};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A fake OpenFOAM application: its log read by the OpenFOAM watcher (Courant limit 50),
/// SIGUSR1 as its stop signal.
fn sh(dir: &Path, script: &str) -> Job {
    let watcher = FoamLog {
        courant_limit: Some(50.0),
    };
    watcher.attach(plain(dir, script))
}

/// A program without a watcher or a stop signal.
fn plain(dir: &Path, script: &str) -> Job {
    Job::new("/bin/sh", &["-c", script], dir, &dir.join("log/test")).label("test/fake")
}

fn quick() -> Supervision {
    Supervision {
        stop_grace: Duration::from_millis(500),
        term_grace: Duration::from_millis(500),
        fatal_grace: Duration::from_millis(500),
        ..Supervision::default()
    }
}

/// The OpenFOAM failure of a reason, if it is one.
fn foam(reason: &Reason) -> Option<&LogFailure> {
    match reason {
        Reason::Log(f) => f.downcast_ref::<LogFailure>(),
        _ => None,
    }
}

/// Alive = kill(pid, 0) succeeds and the process is not a zombie.
fn alive(pid: i32) -> bool {
    // SAFETY: signal 0 only checks for existence.
    if unsafe { libc::kill(pid, 0) } != 0 {
        return false;
    }
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(s) => {
            s.rsplit(')')
                .next()
                .and_then(|r| r.split_whitespace().next())
                != Some("Z")
        }
        Err(_) => false,
    }
}

fn wait_gone(pid: i32) -> bool {
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(5) {
        if !alive(pid) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

fn read_pid(path: &Path) -> i32 {
    let t = Instant::now();
    loop {
        if let Ok(s) = std::fs::read_to_string(path)
            && s.ends_with('\n')
            && let Ok(p) = s.trim().parse()
        {
            return p;
        }
        assert!(
            t.elapsed() < Duration::from_secs(5),
            "no pid file {}",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Once the script has written `self.pid` into `dir`, cancel after each of `delays_ms` in turn.
fn cancel_after_start(dir: &Path, cancel: &CancelToken, delays_ms: &'static [u64]) {
    let (c2, dir) = (cancel.clone(), dir.to_path_buf());
    tokio::spawn(async move {
        tokio::task::spawn_blocking(move || read_pid(&dir.join("self.pid")))
            .await
            .unwrap();
        for ms in delays_ms {
            tokio::time::sleep(Duration::from_millis(*ms)).await;
            c2.cancel();
        }
    });
}

async fn failure_of(script: &str) -> (Reason, String, PathBuf, Duration) {
    let d = tempfile::tempdir().unwrap();
    let t = Instant::now();
    match supervise(&sh(d.path(), script), &quick(), &CancelToken::new()).await {
        Err(RunError::Failed(f)) => {
            assert!(f.log.exists(), "log {} missing", f.log.display());
            (f.reason, f.tail, f.log, t.elapsed())
        }
        other => panic!("expected a failure, got {other:?}"),
    }
}

#[tokio::test]
async fn progress_from_both_time_forms() {
    let d = tempfile::tempdir().unwrap();
    let script = "for t in 0.001 0.002 0.003; do echo \"Time = $t\"; echo 'Courant Number mean: 0.1 max: 1.2'; done; \
                  echo 'Time = 0.004s'; echo 'ExecutionTime = 1 s'; echo End";
    let job = sh(d.path(), script).end_time(0.004);
    let f = supervise(&job, &quick(), &CancelToken::new())
        .await
        .unwrap();
    assert_eq!(f.steps, 4);
    assert_eq!(f.last_time, Some(0.004));
    let text = std::fs::read_to_string(&f.log).unwrap();
    assert!(text.ends_with("End\n"), "{text}");
}

#[tokio::test]
async fn environment_is_explicit() {
    let d = tempfile::tempdir().unwrap();
    let job = sh(d.path(), "echo \"FOO=$FOO HOME=${HOME:-unset}\"").env("FOO", "bar");
    let f = supervise(&job, &quick(), &CancelToken::new())
        .await
        .unwrap();
    assert_eq!(
        std::fs::read_to_string(f.log).unwrap(),
        "FOO=bar HOME=unset\n"
    );
}

#[tokio::test]
async fn nonzero_exit_with_tail() {
    let (reason, tail, _, _) =
        failure_of("i=0; while [ $i -lt 30 ]; do echo line$i; i=$((i+1)); done; exit 3").await;
    assert!(matches!(reason, Reason::Exit(3)), "{reason:?}");
    // The last 20 lines: line10 .. line29.
    assert!(
        tail.starts_with("line10\n") && tail.ends_with("line29"),
        "{tail}"
    );
    assert_eq!(tail.lines().count(), 20);
}

#[tokio::test]
async fn foam_fatal_error_is_reported_with_its_message() {
    let (reason, tail, _, _) = failure_of(
        "echo 'Time = 0.001'; echo; echo '--> FOAM FATAL ERROR: '; echo 'cannot find file \"0/U\"'; \
         echo; echo '    From function Foam::IFstream'; echo 'FOAM exiting'; exit 1",
    )
    .await;
    assert_eq!(
        foam(&reason),
        Some(&LogFailure::FoamFatal(
            "FOAM FATAL ERROR: cannot find file \"0/U\"".into()
        ))
    );
    // The solver was allowed to finish writing its message.
    assert!(
        tail.contains("cannot find file") && tail.ends_with("FOAM exiting"),
        "{tail}"
    );
}

#[tokio::test]
async fn foam_fatal_io_error() {
    let (reason, _, _, _) =
        failure_of("echo '--> FOAM FATAL IO ERROR: '; echo 'keyword x is undefined'; exit 1").await;
    assert!(matches!(foam(&reason), Some(LogFailure::FoamFatal(l)) if l.contains("IO ERROR")));
}

#[tokio::test]
async fn sigfpe_in_log_and_exit_136_and_signal_8() {
    let (reason, tail, _, _) = failure_of(
        "echo 'Time = 0.5'; echo '#0  Foam::error::printStack(Foam::Ostream&) at ??:?'; \
         echo '#1  Foam::sigFpe::sigHandler(int) at ??:?'; kill -FPE $$",
    )
    .await;
    assert!(
        matches!(foam(&reason), Some(LogFailure::FloatingPoint(_))),
        "{reason:?}"
    );
    assert!(tail.contains("sigFpe::sigHandler"), "{tail}");
    let (reason, _, _, _) = failure_of("exit 136").await;
    assert!(matches!(reason, Reason::FloatingPointExit), "{reason:?}");
    let (reason, _, _, _) = failure_of("kill -FPE $$").await;
    assert!(matches!(reason, Reason::FloatingPointExit), "{reason:?}");
}

#[tokio::test]
async fn nan_residual_stops_a_solver_that_keeps_going() {
    let (reason, tail, _, took) = failure_of(
        "echo 'Time = 0.01'; \
         echo 'smoothSolver:  Solving for Ux, Initial residual = nan, Final residual = nan, No Iterations 1000'; \
         sleep 30",
    )
    .await;
    assert!(
        matches!(foam(&reason), Some(LogFailure::NotANumber(_))),
        "{reason:?}"
    );
    assert!(tail.contains("Initial residual = nan"), "{tail}");
    assert!(took < Duration::from_secs(10), "took {took:?}");
}

#[tokio::test]
async fn nan_force_is_a_failure() {
    let (reason, _, _, _) =
        failure_of("echo 'Sum of forces'; echo '    Total    : (nan 0 1.5)'; sleep 30").await;
    assert!(
        matches!(foam(&reason), Some(LogFailure::NotANumber(_))),
        "{reason:?}"
    );
}

#[tokio::test]
async fn runaway_courant_number_is_stopped() {
    let (reason, tail, _, took) = failure_of(
        "for m in 1.1 3.5 80.2; do echo \"Courant Number mean: 0.5 max: $m\"; echo 'Time = 1'; done; sleep 30",
    )
    .await;
    assert_eq!(
        foam(&reason),
        Some(&LogFailure::Courant {
            max: 80.2,
            limit: 50.0
        })
    );
    assert!(tail.contains("max: 80.2"), "{tail}");
    assert!(took < Duration::from_secs(10), "took {took:?}");
}

#[tokio::test]
async fn error_message_names_reason_log_and_tail() {
    let d = tempfile::tempdir().unwrap();
    let e = supervise(
        &sh(d.path(), "echo hello; exit 2"),
        &quick(),
        &CancelToken::new(),
    )
    .await
    .unwrap_err();
    let msg = e.to_string();
    assert!(msg.starts_with("test/fake failed: exit code 2\n"), "{msg}");
    assert!(
        msg.contains("log/test/sh.1.log") && msg.contains("hello"),
        "{msg}"
    );
}

#[tokio::test]
async fn sigusr1_graceful_stop_writes_and_exits_zero() {
    let d = tempfile::tempdir().unwrap();
    let script = "trap 'echo \"sigStopAtWriteNow : writing\"; mkdir 0.042; echo End; exit 0' USR1; \
                  echo $$ > self.pid; i=0; while true; do i=$((i+1)); echo \"Time = $i\"; sleep 0.05; done";
    let job = sh(d.path(), script);
    let cancel = CancelToken::new();
    cancel_after_start(d.path(), &cancel, &[300]);
    let sup = Supervision {
        stop_grace: Duration::from_secs(20),
        ..quick()
    };
    let t0 = Instant::now();
    match supervise(&job, &sup, &cancel).await {
        Err(RunError::Cancelled {
            graceful: true,
            last_time: Some(t),
            log,
            ..
        }) => {
            assert!(t >= 1.0);
            assert!(std::fs::read_to_string(log).unwrap().ends_with("End\n"));
        }
        other => panic!("expected a graceful cancellation, got {other:?}"),
    }
    assert!(
        t0.elapsed() < Duration::from_secs(10),
        "graceful stop must not wait for the grace period"
    );
    assert!(
        d.path().join("0.042").is_dir(),
        "the solver wrote its time directory"
    );
}

#[tokio::test]
async fn escalates_to_sigkill_and_leaves_no_orphan() {
    let d = tempfile::tempdir().unwrap();
    // Ignores USR1 and TERM, and forks a child that ignores them too.
    let script = "trap '' USR1 TERM; sleep 300 & echo $! > child.pid; echo $$ > self.pid; \
                  while true; do echo 'Time = 1'; sleep 0.1; done";
    let job = sh(d.path(), script);
    let cancel = CancelToken::new();
    let dir = d.path().to_path_buf();
    let c2 = cancel.clone();
    let pids = tokio::task::spawn_blocking(move || {
        let p = (
            read_pid(&dir.join("self.pid")),
            read_pid(&dir.join("child.pid")),
        );
        c2.cancel();
        p
    });
    let t = Instant::now();
    let r = supervise(&job, &quick(), &cancel).await;
    let (me, child) = pids.await.unwrap();
    assert!(
        matches!(
            r,
            Err(RunError::Cancelled {
                graceful: false,
                ..
            })
        ),
        "{r:?}"
    );
    // USR1 (0.5 s grace) -> TERM (0.5 s grace) -> KILL.
    assert!(
        t.elapsed() >= Duration::from_millis(1000),
        "{:?}",
        t.elapsed()
    );
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
    assert!(wait_gone(me), "solver {me} still alive");
    assert!(wait_gone(child), "grandchild {child} still alive");
}

/// Supervise `job` (cancelled by the caller) with a graceful wait of a minute: it must end
/// terminated, within seconds.
async fn terminated_without_the_graceful_wait(job: &Job, cancel: &CancelToken) {
    let sup = Supervision {
        stop_grace: Duration::from_secs(60),
        ..quick()
    };
    let t = Instant::now();
    let r = supervise(job, &sup, cancel).await;
    assert!(
        matches!(
            r,
            Err(RunError::Cancelled {
                graceful: false,
                ..
            })
        ),
        "{r:?}"
    );
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
}

#[tokio::test]
async fn a_second_cancel_skips_the_graceful_wait() {
    let d = tempfile::tempdir().unwrap();
    // Ignores USR1 (never stops gracefully) but dies on TERM.
    let script =
        "trap '' USR1; echo $$ > self.pid; while true; do echo 'Time = 1'; sleep 0.1; done";
    let job = sh(d.path(), script);
    let cancel = CancelToken::new();
    cancel_after_start(d.path(), &cancel, &[0, 300]);
    terminated_without_the_graceful_wait(&job, &cancel).await;
}

#[tokio::test]
async fn grandchild_left_behind_by_a_finished_solver_is_killed() {
    let d = tempfile::tempdir().unwrap();
    let script = "sleep 300 & echo $! > child.pid; echo done";
    let f = supervise(&sh(d.path(), script), &quick(), &CancelToken::new())
        .await
        .unwrap();
    assert!(f.log.exists());
    let child = read_pid(&d.path().join("child.pid"));
    assert!(wait_gone(child), "grandchild {child} survived its solver");
}

#[tokio::test]
async fn dropping_the_supervisor_kills_the_group() {
    let d = tempfile::tempdir().unwrap();
    let script =
        "trap '' USR1 TERM; sleep 300 & echo $! > child.pid; echo $$ > self.pid; sleep 300";
    let job = sh(d.path(), script);
    let sup = quick();
    let task = tokio::spawn(async move { supervise(&job, &sup, &CancelToken::new()).await });
    let dir = d.path().to_path_buf();
    let (me, child) = tokio::task::spawn_blocking(move || {
        (
            read_pid(&dir.join("self.pid")),
            read_pid(&dir.join("child.pid")),
        )
    })
    .await
    .unwrap();
    assert!(alive(me) && alive(child));
    task.abort();
    let _ = task.await;
    assert!(wait_gone(me), "solver {me} survived the dropped supervisor");
    assert!(
        wait_gone(child),
        "grandchild {child} survived the dropped supervisor"
    );
}

#[tokio::test]
async fn reruns_get_new_numbered_logs() {
    let d = tempfile::tempdir().unwrap();
    let f1 = supervise(&sh(d.path(), "echo first"), &quick(), &CancelToken::new())
        .await
        .unwrap();
    let f2 = supervise(&sh(d.path(), "echo second"), &quick(), &CancelToken::new())
        .await
        .unwrap();
    let dir = d.path().join("log/test");
    assert_eq!(f1.log, dir.join("sh.1.log"));
    assert_eq!(f2.log, dir.join("sh.2.log"));
    assert_eq!(std::fs::read_to_string(&f1.log).unwrap(), "first\n");
    assert_eq!(std::fs::read_to_string(&f2.log).unwrap(), "second\n");
    assert_eq!(
        std::fs::read_to_string(dir.join("sh.latest.log")).unwrap(),
        "second\n"
    );
    assert_eq!(log::latest_log(&dir, "sh").unwrap(), Some(f2.log));
}

#[tokio::test]
async fn missing_program_is_a_spawn_error() {
    let d = tempfile::tempdir().unwrap();
    let job = Job::new(
        "/nonexistent/simpleFoam",
        &[],
        d.path(),
        &d.path().join("log"),
    );
    let e = supervise(&job, &quick(), &CancelToken::new())
        .await
        .unwrap_err();
    assert!(matches!(e, RunError::Spawn { .. }), "{e:?}");
    assert!(e.to_string().contains("/nonexistent/simpleFoam"));
}

// ---- The supervising process itself dies (SIGKILL): the test binary re-runs itself. ----

const CHILD: &str = "PIPELINE_RUNNER_TEST_CHILD";

/// Child-process mode: supervise a fake solver that ignores USR1/TERM; a no-op normally.
#[test]
fn child_entry() {
    let Ok(dir) = std::env::var(CHILD) else {
        return;
    };
    let dir = PathBuf::from(dir);
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let script =
        "trap '' USR1 TERM; echo $$ > solver.pid; while true; do echo 'Time = 1'; sleep 0.1; done";
    let _ = rt.block_on(supervise(&sh(&dir, script), &quick(), &CancelToken::new()));
}

#[test]
fn sigkill_of_the_supervisor_takes_the_solver_with_it() {
    let d = tempfile::tempdir().unwrap();
    let mut sup = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "runner_supervise::child_entry",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD, d.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let solver = read_pid(&d.path().join("solver.pid"));
    assert!(alive(solver));
    sup.kill().unwrap(); // SIGKILL: no destructor runs in the supervisor
    sup.wait().unwrap();
    assert!(
        wait_gone(solver),
        "solver {solver} outlived its SIGKILLed supervisor"
    );
}

#[tokio::test]
async fn a_divergence_is_reported_with_time_and_last_courant_number() {
    let d = tempfile::tempdir().unwrap();
    let script = "for t in 0.1 0.2 0.3; do echo \"Courant Number mean: 0.5 max: 4$t\"; echo \"Time = $t\"; done; \
                  echo '#1  Foam::sigFpe::sigHandler(int) at ??:?'; kill -FPE $$";
    let e = supervise(&sh(d.path(), script), &quick(), &CancelToken::new())
        .await
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with("test/fake failed at t = 0.3 (Courant max 40.3): floating point exception"),
        "{msg}"
    );
}

// ---- The generic supervisor: no watcher, no stop signal, a watcher of another program. ----

#[tokio::test]
async fn without_a_watcher_the_log_is_only_written() {
    let d = tempfile::tempdir().unwrap();
    let f = supervise(
        &plain(
            d.path(),
            "echo 'Time = 1'; echo '--> FOAM FATAL ERROR: '; echo nan",
        ),
        &quick(),
        &CancelToken::new(),
    )
    .await
    .unwrap();
    assert_eq!((f.steps, f.last_time), (0, None));
    assert!(std::fs::read_to_string(&f.log).unwrap().ends_with("nan\n"));
}

#[tokio::test]
async fn without_a_stop_signal_cancelling_terminates_at_once() {
    let d = tempfile::tempdir().unwrap();
    // Would survive SIGUSR1 (its trap exits 0, as a graceful stop) but not SIGTERM.
    let script = "trap 'exit 0' USR1; echo $$ > self.pid; while true; do sleep 0.05; done";
    let cancel = CancelToken::new();
    cancel_after_start(d.path(), &cancel, &[0]);
    terminated_without_the_graceful_wait(&plain(d.path(), script), &cancel).await;
}

/// The error of [`Steps`].
#[derive(Debug, thiserror::Error)]
#[error("too hot: {0}")]
struct TooHot(f64);

/// A watcher of another log format: `step <t>`, `temp <x>`, and `temp` above 10 is a failure.
#[derive(Debug)]
struct Steps;

impl LogWatcher for Steps {
    fn line(&self, line: &str) -> LineEvent {
        let parse = |p| {
            line.strip_prefix(p)
                .and_then(|v: &str| v.parse::<f64>().ok())
        };
        if let Some(t) = parse("step ") {
            LineEvent::Time(t)
        } else if let Some(x) = parse("temp ") {
            if x > 10.0 {
                LineEvent::Failure(Failure::terminate(TooHot(x)))
            } else {
                LineEvent::Monitor(x)
            }
        } else {
            LineEvent::None
        }
    }

    fn monitor_name(&self) -> &str {
        "temperature"
    }
}

#[tokio::test]
async fn a_watcher_of_another_program() {
    let d = tempfile::tempdir().unwrap();
    let script = "echo 'step 1'; echo 'temp 4'; echo 'step 2'; echo 'temp 12'; sleep 30";
    let job = plain(d.path(), script).watch(Steps);
    let e = supervise(&job, &quick(), &CancelToken::new())
        .await
        .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("test/fake failed at t = 2 (temperature 4): too hot: 12\n"),
        "{e}"
    );
    match e {
        RunError::Failed(f) => match &f.reason {
            Reason::Log(l) => assert!(matches!(l.downcast_ref::<TooHot>(), Some(TooHot(12.0)))),
            other => panic!("{other:?}"),
        },
        other => panic!("{other:?}"),
    }
}
