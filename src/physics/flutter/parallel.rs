//! Many independent morph states solved on worker threads.

use std::sync::atomic::{AtomicUsize, Ordering};

use serde::Serialize;

use super::error::FlutterError;
use super::results::StateResult;
use super::settings::{Flight, SolverSettings};
use super::state::solve_state;
use crate::physics::aero::{AeroSettings, BuildAerodynamics};
use crate::physics::structure::ModalModel;

/// One morph state to solve: its structure and the settings of its aerodynamic model (strip
/// theory by default).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateInput<S = AeroSettings> {
    /// The discretised structure.
    pub modal: ModalModel,
    /// The aerodynamic settings.
    pub aero: S,
}

type Solved = Result<StateResult, FlutterError>;

/// Solve independent morph states on `threads` worker threads (0: all available cores);
/// results are in input order.
pub fn solve_states<S: BuildAerodynamics + Sync>(
    states: &[StateInput<S>],
    flight: &Flight,
    settings: &SolverSettings,
    threads: usize,
) -> Vec<Solved> {
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    }
    .min(states.len().max(1));
    if threads <= 1 {
        return states
            .iter()
            .map(|s| solve_state(&s.modal, &s.aero, flight, settings))
            .collect();
    }
    let next = AtomicUsize::new(0);
    let chunks: Vec<Vec<(usize, Solved)>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| s.spawn(|| worker(states, &next, flight, settings)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_default())
            .collect()
    });
    let mut results: Vec<Option<Solved>> = vec![None; states.len()];
    for (i, r) in chunks.into_iter().flatten() {
        results[i] = Some(r);
    }
    results
        .into_iter()
        .map(|r| {
            r.unwrap_or_else(|| {
                Err(FlutterError::Eigen {
                    speed: 0.0,
                    reason: "worker thread panicked".into(),
                })
            })
        })
        .collect()
}

// One worker: takes the next unsolved state until none is left; its results with their indices.
fn worker<S: BuildAerodynamics>(
    states: &[StateInput<S>],
    next: &AtomicUsize,
    flight: &Flight,
    settings: &SolverSettings,
) -> Vec<(usize, Solved)> {
    let mut mine = Vec::new();
    loop {
        let i = next.fetch_add(1, Ordering::Relaxed);
        if i >= states.len() {
            break;
        }
        let st = &states[i];
        mine.push((i, solve_state(&st.modal, &st.aero, flight, settings)));
    }
    mine
}
