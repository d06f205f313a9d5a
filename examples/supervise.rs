//! Run OpenFOAM applications one after another under the pipeline supervisor.
//!
//! `supervise CASE LOGDIR APP [APP ...]` runs each APP (no arguments) in CASE with the minimal
//! OpenFOAM environment, logging to `LOGDIR/<app>.N.log`, its log read by the OpenFOAM watcher
//! (`cfd::foam::log::FoamLog`) for progress and failures (`SUPERVISE_PROGRESS=off` disables
//! the display, `=plain` prints a line a second). Ctrl-C stops the solver gracefully (SIGUSR1,
//! OpenFOAM's `stopAtWriteNowSignal`).
//! Used by `benches/supervisor.sh` to measure the supervisor's overhead.

use pipeline::cfd::foam::log::FoamLog;
use pipeline::engine::runner::{
    CancelToken, Job, ProgressHub, Supervision, cancel_on_signals, supervise,
};
use std::path::PathBuf;
use std::process::ExitCode;

#[tokio::main(flavor = "multi_thread", worker_threads = 2)]
async fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 3 {
        eprintln!("usage: supervise CASE LOGDIR APP [APP ...]");
        return ExitCode::from(2);
    }
    let case = PathBuf::from(&args[0]);
    let log_dir = PathBuf::from(&args[1]);
    let cancel = CancelToken::new();
    if let Err(e) = cancel_on_signals(cancel.clone()) {
        eprintln!("supervise: cannot install signal handlers: {e}");
        return ExitCode::from(2);
    }
    let progress = match std::env::var("SUPERVISE_PROGRESS").as_deref() {
        Ok("off") => ProgressHub::Off,
        Ok("plain") => ProgressHub::Plain {
            every: std::time::Duration::from_secs(1),
        },
        _ => ProgressHub::auto(),
    };
    let sup = Supervision {
        progress,
        ..Supervision::default()
    };
    for app in &args[2..] {
        let mut job = FoamLog::default().attach(
            Job::new(app, &[], &case, &log_dir)
                .inherit_env(&pipeline::cfd::foam::version::environment()),
        );
        if let Some(end) = end_time(&case) {
            job = job.end_time(end);
        }
        match supervise(&job, &sup, &cancel).await {
            Ok(f) => eprintln!(
                "{app}: ok, {} steps, last time {:?}, {:.2} s, log {}",
                f.steps,
                f.last_time,
                f.wall.as_secs_f64(),
                f.log.display()
            ),
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::from(1);
            }
        }
    }
    let (me, kids) = (
        cpu_seconds(libc::RUSAGE_SELF),
        cpu_seconds(libc::RUSAGE_CHILDREN),
    );
    eprintln!("supervisor CPU {me:.3} s (user+sys), children CPU {kids:.3} s");
    ExitCode::SUCCESS
}

/// `endTime` of `CASE/system/controlDict`, for the progress display.
fn end_time(case: &std::path::Path) -> Option<f64> {
    let text = std::fs::read_to_string(case.join("system/controlDict")).ok()?;
    text.lines().find_map(|l| {
        let v = l.trim().strip_prefix("endTime")?.trim().strip_suffix(';')?;
        v.trim().parse().ok()
    })
}

/// User + system CPU seconds of `who` (getrusage).
fn cpu_seconds(who: libc::c_int) -> f64 {
    // SAFETY: getrusage fills the zeroed struct we pass.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(who, &mut ru) } != 0 {
        return f64::NAN;
    }
    let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
    t(ru.ru_utime) + t(ru.ru_stime)
}
