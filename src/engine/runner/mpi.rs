//! MPI wrapping (`mpirun -np N program args...`) and a core budget so independent cases
//! can run concurrently without oversubscribing the machine.
//!
//! Open MPI's `mpirun` forwards SIGUSR1 and SIGUSR2 to every rank, answers SIGTERM by sending
//! the ranks SIGTERM (then SIGKILL after a few seconds), and its ranks exit by themselves when
//! `mpirun` is killed (checked with Open MPI 4.1); as root it needs `--allow-run-as-root`. A
//! program's own flag for a parallel run is the caller's business: it belongs in the
//! program's arguments.

use std::sync::Arc;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

/// True when the program runs as root (Open MPI then needs `--allow-run-as-root`).
pub fn running_as_root() -> bool {
    // SAFETY: geteuid has no preconditions and cannot fail.
    unsafe { libc::geteuid() == 0 }
}

/// The launcher: `srun` when `PIPELINE_MPI_LAUNCHER=srun` (a Slurm job of a run whose spec
/// says `slurm.mpi_launcher: srun`), else Open MPI's `mpirun`.
pub fn launcher() -> &'static str {
    match std::env::var("PIPELINE_MPI_LAUNCHER").as_deref() {
        Ok("srun") => "srun",
        _ => "mpirun",
    }
}

/// Program and arguments for `np` ranks: unchanged for `np <= 1`, otherwise
/// `mpirun -np N [--allow-run-as-root] app args...` (or `srun --ntasks=N app args...`, see
/// [`launcher`]).
pub fn mpi_command(np: usize, app: &str, args: &[String], as_root: bool) -> (String, Vec<String>) {
    if np <= 1 {
        return (app.to_string(), args.to_vec());
    }
    if launcher() == "srun" {
        let mut out = vec![format!("--ntasks={np}"), app.to_string()];
        out.extend(args.iter().cloned());
        return ("srun".to_string(), out);
    }
    let mut out = vec!["-np".to_string(), np.to_string()];
    if as_root {
        out.push("--allow-run-as-root".to_string());
    }
    out.push(app.to_string());
    out.extend(args.iter().cloned());
    ("mpirun".to_string(), out)
}

/// A budget of cores shared by concurrently running solvers.
#[derive(Debug, Clone)]
pub struct CoreBudget {
    total: usize,
    sem: Arc<Semaphore>,
}

impl CoreBudget {
    /// A budget of `total` cores (at least 1).
    pub fn new(total: usize) -> Self {
        let total = total.max(1);
        Self {
            total,
            sem: Arc::new(Semaphore::new(total)),
        }
    }

    /// The machine's available parallelism.
    pub fn machine() -> Self {
        Self::new(std::thread::available_parallelism().map_or(1, |n| n.get()))
    }

    pub fn total(&self) -> usize {
        self.total
    }

    /// Cores free right now.
    pub fn available(&self) -> usize {
        self.sem.available_permits()
    }

    /// Wait for `cores` cores (clamped to the budget so a large job cannot wait forever).
    pub async fn acquire(&self, cores: usize) -> OwnedSemaphorePermit {
        let n = cores.clamp(1, self.total) as u32;
        // The semaphore is never closed, so acquisition cannot fail.
        match self.sem.clone().acquire_many_owned(n).await {
            Ok(p) => p,
            Err(_) => unreachable!("core budget semaphore is never closed"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serial_is_unchanged_and_parallel_is_wrapped() {
        let args = vec!["-case".to_string(), "c".to_string()];
        assert_eq!(
            mpi_command(1, "solver", &args, true),
            ("solver".into(), args.clone())
        );
        let (p, a) = mpi_command(2, "solver", &args, true);
        assert_eq!(p, "mpirun");
        assert_eq!(
            a,
            ["-np", "2", "--allow-run-as-root", "solver", "-case", "c"]
        );
        let (_, a) = mpi_command(4, "solver", &[], false);
        assert_eq!(a, ["-np", "4", "solver"]);
    }

    #[tokio::test]
    async fn budget_clamps_and_releases() {
        let b = CoreBudget::new(2);
        let p = b.acquire(5).await;
        assert_eq!(b.available(), 0);
        drop(p);
        assert_eq!(b.available(), 2);
    }
}
