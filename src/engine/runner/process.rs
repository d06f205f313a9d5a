//! Starting a program in its own process group, and signalling that group.
//!
//! The child is the leader of a new process group (`setpgid(0, 0)` between fork and exec), so
//! a Ctrl-C at the terminal, which the terminal sends to its foreground group, reaches only
//! the supervising process; the supervisor decides what the child gets. The child also asks
//! the kernel for SIGKILL when the supervising process dies (`PR_SET_PDEATHSIG`, Linux only):
//! Linux delivers it when the *thread* that forked the child exits, so supervise from the main
//! thread or from runtime worker threads that live as long as the run, never from a
//! short-lived thread. A [`GroupGuard`] kills the whole group when the supervising future is
//! dropped or panics.

use super::job::Job;
use std::fs::File;
use std::io;
use std::process::Stdio;

/// Kills the whole process group when dropped while armed (the supervising future was
/// dropped, or something panicked): no orphan survives its supervisor.
pub struct GroupGuard {
    pgid: libc::pid_t,
    armed: bool,
}

impl GroupGuard {
    /// The group is gone (or killed on purpose): nothing to do on drop.
    pub fn disarm(&mut self) {
        self.armed = false;
    }
}

impl Drop for GroupGuard {
    fn drop(&mut self) {
        if self.armed {
            signal_group(self.pgid, libc::SIGKILL);
        }
    }
}

/// Start `job` with stdout and stderr going to `out` and `err` (two descriptors of one open
/// log file, so they share its offset like `> log 2>&1`), stdin closed, only the job's
/// environment, in a new process group. Returns the child, its pid (= the group id) and
/// the guard of its group.
pub fn spawn(
    job: &Job,
    out: File,
    err: File,
) -> io::Result<(tokio::process::Child, libc::pid_t, GroupGuard)> {
    let mut cmd = tokio::process::Command::new(&job.program);
    cmd.args(&job.args)
        .env_clear()
        .envs(job.env.iter().map(|(k, v)| (k, v)));
    // Programs that read PWD (OpenFOAM warns "PWD is invalid") expect it to name the working
    // directory, as a shell would set it.
    if !job.env.iter().any(|(k, _)| k == "PWD")
        && let Ok(abs) = std::path::absolute(&job.cwd)
    {
        cmd.env("PWD", abs);
    }
    cmd.current_dir(&job.cwd)
        .stdin(Stdio::null())
        .stdout(Stdio::from(out))
        .stderr(Stdio::from(err))
        .process_group(0)
        .kill_on_drop(true);
    let parent = std::process::id() as libc::pid_t;
    // SAFETY: the closure runs between fork and exec and only makes async-signal-safe calls.
    unsafe {
        cmd.pre_exec(move || die_with_parent(parent));
    }
    let spawned = cmd.spawn();
    drop(cmd); // closes the parent's copies of the log's write descriptors
    let child = spawned?;
    let pid = child.id().map_or(0, |p| p as libc::pid_t);
    Ok((
        child,
        pid,
        GroupGuard {
            pgid: pid,
            armed: true,
        },
    ))
}

/// In the forked child: get SIGKILL when the supervising process dies, even by SIGKILL
/// (`PR_SET_PDEATHSIG`). Fails if the parent is already gone.
fn die_with_parent(parent: libc::pid_t) -> io::Result<()> {
    // SAFETY: prctl and getppid are async-signal-safe syscalls without memory arguments.
    unsafe {
        if libc::prctl(
            libc::PR_SET_PDEATHSIG,
            libc::SIGKILL as libc::c_ulong,
            0,
            0,
            0,
        ) != 0
        {
            return Err(io::Error::last_os_error());
        }
        if libc::getppid() != parent {
            return Err(io::Error::other(
                "the supervisor exited before the program started",
            ));
        }
    }
    Ok(())
}

/// kill(-pgid, sig); ESRCH (nobody left) is fine.
pub fn signal_group(pgid: libc::pid_t, sig: libc::c_int) {
    if pgid > 1 {
        // SAFETY: plain syscall on a process group we created.
        unsafe {
            libc::kill(-pgid, sig);
        }
    }
}

/// kill(pid, sig) on our own child; ESRCH is fine.
pub fn signal_pid(pid: libc::pid_t, sig: libc::c_int) {
    if pid > 1 {
        // SAFETY: plain syscall on our own child.
        unsafe {
            libc::kill(pid, sig);
        }
    }
}
