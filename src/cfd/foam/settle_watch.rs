//! The program's own end of a settle on its criterion, for an OpenFOAM without
//! `runTimeControl` (or when `cfd.solver.settle_stopper: supervisor` asks for it).
//!
//! [`SettleWatch`] reads the settle solver's log as [`FoamLog`] does (progress, Courant
//! number, failures) and, at a new time step (at most every [`CHECK_EVERY`] of wall time),
//! reads the case's `forces` output and tests [`settled_at`] on the lift of the settle's
//! steps, the same test `runTimeControl` makes. Once it holds, the watcher answers
//! [`LineEvent::Done`]: the supervisor sends the solver its stop signal
//! (`stopAtWriteNowSignal`), the solver finishes the step under way, writes that time and
//! exits, and the run counts as a success that stopped early.
//!
//! The solver writes a step's forces at the end of the step, before the next `Time =` line,
//! so the test sees every step up to the one before the current; with the time the stop
//! signal takes, the settle ends one or a few steps after the first settled step (a
//! `runTimeControl` ends it on that step). A read that fails (a row half written, a file not
//! yet there) is retried at the next check.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use super::log::FoamLog;
use crate::cfd::forces::{ForceQuery, read_case};
use crate::cfd::settle::settled_at;
use crate::engine::runner::{Failure, LineEvent, LogWatcher};

/// Least wall time between two reads of the force output.
pub const CHECK_EVERY: Duration = Duration::from_millis(100);

/// The settle solver's log watcher when the program ends the settle.
#[derive(Debug)]
pub struct SettleWatch {
    log: FoamLog,
    case_dir: PathBuf,
    morph_end: f64,
    window: usize,
    tolerance: f64,
    state: Mutex<State>,
}

/// The settle's times and lift (Fz of the `forces` function object) after the morph's end
/// `morph_end`, as the case in `case_dir` has them now (None when unreadable).
pub fn settle_lift(case_dir: &Path, morph_end: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let query = ForceQuery {
        function_object: Some("forces".into()),
        ..ForceQuery::default()
    };
    let h = read_case(case_dir, &query).ok()?;
    let fz = h.columns.iter().position(|c| c == "Fz")?;
    let after = morph_end + 1e-9 * morph_end.max(1.0);
    Some(
        (0..h.time.len())
            .filter(|&i| h.time[i] > after)
            .map(|i| (h.time[i], h.row(i)[fz]))
            .unzip(),
    )
}

#[derive(Debug, Default)]
struct State {
    last_check: Option<Instant>,
    settled: Option<f64>,
}

impl SettleWatch {
    /// Watch the settle of the case in `case_dir` after the morph's end `morph_end` (s): the
    /// lift must stay within `tolerance` (N) of its mean over `window` steps.
    pub fn new(case_dir: &Path, morph_end: f64, window: usize, tolerance: f64) -> Self {
        SettleWatch {
            log: FoamLog::default(),
            case_dir: case_dir.to_path_buf(),
            morph_end,
            window,
            tolerance,
            state: Mutex::new(State::default()),
        }
    }

    /// The first settled time of the settle's lift as the force output has it now.
    pub fn check(&self) -> Option<f64> {
        let (times, lift) = settle_lift(&self.case_dir, self.morph_end)?;
        settled_at(&times, &lift, self.window, self.tolerance)
    }

    /// The settled time the watcher found (and stopped the solver on), if any.
    pub fn settled(&self) -> Option<f64> {
        self.state.lock().ok().and_then(|s| s.settled)
    }

    /// Whether a check is due at a new step: not settled yet, and the last check is at least
    /// [`CHECK_EVERY`] ago.
    fn due(&self, state: &mut State) -> bool {
        let now = Instant::now();
        let due = state.settled.is_none()
            && state
                .last_check
                .is_none_or(|t| now.duration_since(t) >= CHECK_EVERY);
        if due {
            state.last_check = Some(now);
        }
        due
    }
}

impl LogWatcher for SettleWatch {
    fn line(&self, line: &str) -> LineEvent {
        let event = self.log.line(line);
        if !matches!(event, LineEvent::Time(_)) {
            return event;
        }
        let Ok(mut state) = self.state.lock() else {
            return event;
        };
        if !self.due(&mut state) {
            return event;
        }
        match self.check() {
            Some(t) => {
                state.settled = Some(t);
                LineEvent::Done
            }
            None => event,
        }
    }

    fn monitor_name(&self) -> &str {
        self.log.monitor_name()
    }

    fn conclude(&self, failure: Failure, tail: &str) -> Failure {
        self.log.conclude(failure, tail)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A v1912 `forces` output in `dir`: lift `fz(t)` at t = 0.001 … n·0.001.
    fn write_forces(dir: &Path, n: usize, fz: impl Fn(f64) -> f64) {
        let fo = dir.join("postProcessing/forces/0");
        std::fs::create_dir_all(&fo).unwrap();
        let mut text = "# Force\n# CofR : (0.15 0 0)\n#\n# Time\t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n".to_string();
        for i in 1..=n {
            let t = i as f64 * 1e-3;
            let z = fz(t);
            text += &format!("{t}\t(11.4 1.07 {z})\t(10 1 {z})\t(1.4 0 0)\n");
        }
        std::fs::write(fo.join("force.dat"), text).unwrap();
    }

    #[test]
    fn done_once_the_settle_lift_has_settled() {
        let d = tempfile::tempdir().unwrap();
        // Morph to 0.01 s, then a lift decaying as 70 + 5·exp(−(t − 0.01)/0.002).
        let lift = |t: f64| 70.0 + 5.0 * (-(t - 0.01f64).max(0.0) / 0.002).exp();
        write_forces(d.path(), 40, lift);
        let w = SettleWatch::new(d.path(), 0.01, 5, 0.07);
        // Independently: the first settle step whose lift is within 0.07 N of the mean of
        // the 5 values up to it.
        let times: Vec<f64> = (11..=40).map(|i| i as f64 * 1e-3).collect();
        let expected = times
            .windows(5)
            .find(|win| {
                let mean = win.iter().map(|&t| lift(t)).sum::<f64>() / 5.0;
                (lift(win[4]) - mean).abs() <= 0.07
            })
            .map(|win| win[4])
            .unwrap();
        assert!((w.check().unwrap() - expected).abs() < 1e-12);
        assert!(matches!(w.line("Time = 0.041"), LineEvent::Done));
        assert_eq!(w.settled(), Some(expected));
        // Done is said once; later steps are steps.
        assert!(matches!(w.line("Time = 0.042"), LineEvent::Time(_)));
    }

    #[test]
    fn a_lift_still_moving_or_no_output_is_not_done() {
        let d = tempfile::tempdir().unwrap();
        let w = SettleWatch::new(d.path(), 0.01, 5, 0.07);
        assert!(matches!(w.line("Time = 0.011"), LineEvent::Time(_)));
        write_forces(d.path(), 40, |t| 70.0 + 100.0 * t);
        assert_eq!(w.check(), None);
        std::thread::sleep(CHECK_EVERY);
        assert!(matches!(w.line("Time = 0.041"), LineEvent::Time(_)));
        assert_eq!(w.settled(), None);
        // Other lines are FoamLog's.
        assert!(matches!(
            w.line("--> FOAM FATAL ERROR: "),
            LineEvent::Failure(_)
        ));
    }
}
