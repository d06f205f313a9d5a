//! How many MPI ranks an OpenFOAM run takes when the spec does not say (`cfd.parallel`
//! absent): parallel where it pays, serial where the decomposition would cost more than it
//! saves.
//!
//! Measured on this project's 2-core machine (v1912, 2026-12-18; `pipeline run` of the smoke
//! and workstation meshes at np 1 and 2, same steps, one after the other on a quiet machine):
//! the solver's time per step halves at np 2 (workstation, 42.5 k cells: 0.347 → 0.189 s per
//! morph step; smoke, 12.8 k cells: 0.13 → 0.07 s), while decomposePar, reconstructPar and the
//! MPI start cost 1.6 s (smoke) to 2.8 s (workstation) per solver stage. With ~3.7·10⁻⁶ s saved
//! per cell and step, the decomposition pays from about 5·10⁵-8·10⁵ cell-steps; below
//! [`MIN_CELL_STEPS`] a run stays serial (the 40-step smoke case: 5·10⁵). Ranks beyond 2 were
//! not measured here: at most one per [`MIN_CELLS_PER_RANK`] cells (6.4 k cells per rank still
//! halved the step time).

use serde::Serialize;

/// Cell-steps (cells × time steps of morph and settle) from which a run goes parallel.
pub const MIN_CELL_STEPS: f64 = 1e6;
/// Fewest cells per rank.
pub const MIN_CELLS_PER_RANK: f64 = 5_000.0;

/// The ranks chosen, and why (printed once when a run starts).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RankChoice {
    /// MPI ranks (1 = serial).
    pub np: u32,
    /// Why, in words.
    pub reason: String,
}

/// The cores the choice counts: `PIPELINE_CORES` when set (the Slurm executor sets it in
/// every job of a run, so that each job, whatever its allocation, chooses the ranks, and so
/// the fingerprints, the submitter chose), else `SLURM_NTASKS` inside a Slurm job, else the
/// machine's.
pub fn cores() -> usize {
    let var = |name: &str| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.trim().parse::<usize>().ok())
            .filter(|&n| n > 0)
    };
    var("PIPELINE_CORES")
        .or_else(|| var("SLURM_NTASKS"))
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
}

/// np = min(cores, ⌊cells / 5000⌋) when cells × steps ≥ 10⁶, else 1.
pub fn choose(cells: f64, steps: f64, cores: usize) -> RankChoice {
    let cell_steps = cells * steps;
    let by_cells = (cells / MIN_CELLS_PER_RANK).floor().max(1.0);
    let np = if cell_steps >= MIN_CELL_STEPS && cores > 1 {
        by_cells.min(cores as f64) as u32
    } else {
        1
    };
    let size = format!(
        "an estimated {:.0} k cells × {steps:.0} steps = {cell_steps:.1e} cell-steps",
        cells / 1e3
    );
    let reason = if np > 1 {
        format!("{np} MPI ranks ({size} ≥ {MIN_CELL_STEPS:.0e}, {cores} cores)")
    } else if cores <= 1 {
        format!("serial (1 core; {size})")
    } else if cell_steps < MIN_CELL_STEPS {
        format!("serial ({size} < {MIN_CELL_STEPS:.0e}: decomposing would cost more than it saves)")
    } else {
        format!("serial ({size}: fewer than {MIN_CELLS_PER_RANK:.0} cells per rank otherwise)")
    };
    RankChoice {
        np,
        reason: format!("{reason}; set cfd.parallel.np to choose"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_case_goes_parallel_and_the_smoke_case_stays_serial() {
        // Workstation: ~42.5 k cells, 3 000 steps; smoke: 12.8 k cells, 40 steps.
        let paper = choose(42_500.0, 3_000.0, 2);
        assert_eq!(paper.np, 2, "{}", paper.reason);
        let smoke = choose(12_800.0, 40.0, 2);
        assert_eq!(smoke.np, 1, "{}", smoke.reason);
        assert!(smoke.reason.contains("serial"), "{}", smoke.reason);
        // The smoke mesh over the paper's 3 000 steps pays: 2 ranks of 6.4 k cells.
        assert_eq!(choose(12_800.0, 3_000.0, 2).np, 2);
        // Never more ranks than cores, nor ranks of fewer than 5 000 cells.
        assert_eq!(choose(42_500.0, 3_000.0, 64).np, 8);
        assert_eq!(choose(42_500.0, 3_000.0, 1).np, 1);
        assert_eq!(choose(7_000.0, 3_000.0, 4).np, 1);
    }
}
