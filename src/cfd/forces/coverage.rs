//! Whether a force history covers the simulated phases: every phase (morph [0, T], settle
//! [T, T + settle]) from its start to its end, with no gap between consecutive rows (or between
//! a phase's start or end and its nearest row) longer than a stated tolerance. The same check
//! serves real OpenFOAM output, recordings and the stub; its errors name the phase, the gap's
//! times and the files on either side.

use serde::Serialize;

use super::error::secs;
use super::{ForceError, ForceQuery, History};
use crate::physics::morph::Phase;

/// Largest gap allowed between consecutive rows, in solver time steps. OpenFOAM writes a
/// force row every time step, and one step passes between a phase's start and its first
/// row; three leave room for round-off in the printed times and nothing more.
pub const GAP_STEPS: f64 = 3.0;

/// The times a run simulated, from its spec: what its force history must cover.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunTimes {
    /// Morph duration T, s.
    pub duration: f64,
    /// Settle time after the morph, s (0: none).
    pub settle: f64,
    /// Solver time step, s.
    pub time_step: f64,
}

impl RunTimes {
    /// The last simulated time, T + settle, s.
    pub fn end(&self) -> f64 {
        self.duration + self.settle
    }

    /// The phases the history must cover.
    pub fn phases(&self) -> Vec<PhaseSpan> {
        PhaseSpan::of_run(self.duration, self.settle)
    }

    /// The largest gap allowed between rows, s: [`GAP_STEPS`] time steps.
    pub fn max_gap(&self) -> f64 {
        GAP_STEPS * self.time_step
    }

    /// Most rows one file of the run may hold: twice its time steps, plus a few (OpenFOAM
    /// writes a row a time step; a denser file is not this run's, and reading it would take
    /// memory the spec does not need).
    pub fn row_limit(&self) -> usize {
        let steps = self.end() / self.time_step;
        if steps.is_finite() && steps >= 0.0 {
            (2.0 * steps.ceil()).min(usize::MAX as f64 / 2.0) as usize + 16
        } else {
            usize::MAX
        }
    }

    /// The query that reads what the run needs: the total force up to its end time, at most
    /// [`RunTimes::row_limit`] rows a file.
    pub fn query(&self) -> ForceQuery {
        ForceQuery {
            until: Some(self.end()),
            row_limit: Some(self.row_limit()),
            ..ForceQuery::default()
        }
    }

    /// Check that `history` covers every phase of the run ([`check_coverage`]).
    pub fn check(&self, history: &History) -> Result<(), ForceError> {
        check_coverage(history, &self.phases(), self.max_gap())
    }
}

/// One simulated phase the history must cover, times in s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhaseSpan {
    /// Which phase.
    pub phase: Phase,
    /// Its start time, s.
    pub start: f64,
    /// Its end time, s.
    pub end: f64,
}

impl PhaseSpan {
    /// The phases of a run: the morph [0, duration], then the settle [duration, duration +
    /// settle] when there is one.
    pub fn of_run(duration: f64, settle: f64) -> Vec<PhaseSpan> {
        let mut v = vec![PhaseSpan {
            phase: Phase::Morph,
            start: 0.0,
            end: duration,
        }];
        if settle > 0.0 {
            v.push(PhaseSpan {
                phase: Phase::Settle,
                start: duration,
                end: duration + settle,
            });
        }
        v
    }

    /// The phase's name in messages.
    fn name(&self) -> &'static str {
        self.phase.name()
    }
}

/// Check that `history` covers every phase of `phases` with no gap longer than `max_gap` s.
///
/// A phase's rows are those with start ≤ t ≤ end; the gaps checked are those between
/// consecutive rows, from the phase start (or the row before it) to the first, and from the
/// last to the phase end (or the row after it). OpenFOAM writes a run's first row one time
/// step after its start, so `max_gap` must be at least the time step (the pipeline passes a
/// few time steps). Times within a relative 1e-9 count as equal (round-off of T + settle).
pub fn check_coverage(
    history: &History,
    phases: &[PhaseSpan],
    max_gap: f64,
) -> Result<(), ForceError> {
    if !(max_gap.is_finite() && max_gap > 0.0) {
        return Err(ForceError::Input(format!(
            "coverage tolerance {max_gap} s: expected a positive number of seconds"
        )));
    }
    for span in phases {
        check_phase(history, span, max_gap)?;
    }
    Ok(())
}

/// [`check_coverage`] for one phase.
fn check_phase(history: &History, span: &PhaseSpan, max_gap: f64) -> Result<(), ForceError> {
    let (a, b) = (span.start, span.end);
    if !(a.is_finite() && b.is_finite() && a <= b) {
        return Err(ForceError::Input(format!(
            "{} phase from {a} to {b} s: expected finite times, start before end",
            span.name()
        )));
    }
    let t = &history.time;
    let eps = 1e-9 * a.abs().max(b.abs()).max(1.0);
    let first = t.partition_point(|&x| x < a - eps);
    let end = t.partition_point(|&x| x <= b + eps);
    if first >= end {
        return Err(ForceError::PhaseNotCovered {
            phase: span.name(),
            start: a,
            end: b,
            held: holdings(history),
        });
    }
    let file = |row: usize| history.segment_of(row).map(|s| s.path.clone());
    let gap = |from: f64, before, to: f64, after| {
        if to - from > max_gap + eps {
            return Err(ForceError::Gap {
                phase: span.name(),
                phase_start: a,
                phase_end: b,
                from,
                to,
                max_gap,
                before,
                after,
            });
        }
        Ok(())
    };
    match first.checked_sub(1) {
        Some(p) => gap(t[p], file(p), t[first], file(first))?,
        None => gap(a, None, t[first], file(first))?,
    }
    for i in first..end - 1 {
        gap(t[i], file(i), t[i + 1], file(i + 1))?;
    }
    match t.get(end) {
        Some(&next) => gap(t[end - 1], file(end - 1), next, file(end)),
        None => gap(t[end - 1], file(end - 1), b, None),
    }
}

/// What a history holds, for messages: its time range and each segment's.
fn holdings(history: &History) -> String {
    let range = match (history.time.first(), history.time.last()) {
        (Some(f), Some(l)) => format!("rows from {} to {} s", secs(*f), secs(*l)),
        _ => "no rows".into(),
    };
    let segments: Vec<String> = history
        .segments
        .iter()
        .map(|s| {
            if s.rows_read == 0 {
                format!("{} (no rows)", s.path.display())
            } else {
                format!(
                    "{} ({} to {} s, {} of {} rows kept)",
                    s.path.display(),
                    secs(s.t_first),
                    secs(s.t_last),
                    s.rows_kept,
                    s.rows_read
                )
            }
        })
        .collect();
    format!("{range}, from {}", segments.join(", "))
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::cfd::forces::Segment;

    /// A history of one column from `files`: (path, row times).
    fn history(files: &[(&str, &[f64])]) -> History {
        let mut h = History {
            columns: vec!["Fz".into()],
            time: vec![],
            values: vec![],
            segments: vec![],
            warnings: vec![],
        };
        for (index, (path, times)) in files.iter().enumerate() {
            h.segments.push(Segment {
                index,
                path: PathBuf::from(path),
                dir_time: 0.0,
                suffix: None,
                dialect: None,
                rows_read: times.len(),
                rows_kept: times.len(),
                first_row: h.time.len(),
                t_first: times.first().copied().unwrap_or(f64::NAN),
                t_last: times.last().copied().unwrap_or(f64::NAN),
                past_until: None,
                bytes: 0,
            });
            h.time.extend_from_slice(times);
            h.values.extend(times.iter().map(|_| 1.0));
        }
        h
    }

    fn steps(from: usize, to: usize) -> Vec<f64> {
        (from..=to).map(|i| i as f64 * 1e-3).collect()
    }

    #[test]
    fn contiguous_segments_cover_both_phases() {
        let (a, b) = (steps(1, 20), steps(21, 40));
        let h = history(&[("0/force.dat", &a), ("0.02/force.dat", &b)]);
        check_coverage(&h, &PhaseSpan::of_run(0.02, 0.02), 3e-3).unwrap();
        // The history stopping 5 steps before the end is a gap up to the phase end.
        let e = check_coverage(&h, &PhaseSpan::of_run(0.02, 0.025), 3e-3).unwrap_err();
        assert!(
            matches!(
                &e,
                ForceError::Gap {
                    phase: "settle",
                    after: None,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn a_gap_names_its_times_and_files() {
        let (a, b) = (steps(1, 9), steps(21, 40));
        let h = history(&[("0/force.dat", &a), ("0.02/force.dat", &b)]);
        let e = check_coverage(&h, &PhaseSpan::of_run(0.02, 0.02), 3e-3).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("morph phase (0 to 0.02 s)")
                && m.contains("from t = 0.009 s (in 0/force.dat)")
                && m.contains("to t = 0.021 s (in 0.02/force.dat)")
                && m.contains("0.012 s apart"),
            "{m}"
        );
    }

    #[test]
    fn a_phase_without_rows_is_named() {
        let b = steps(21, 40);
        let h = history(&[("0/force.dat", &[]), ("0.02/force.dat", &b)]);
        let e = check_coverage(&h, &PhaseSpan::of_run(0.02, 0.02), 3e-3).unwrap_err();
        let m = e.to_string();
        assert!(matches!(
            e,
            ForceError::PhaseNotCovered { phase: "morph", .. }
        ));
        assert!(
            m.contains("0/force.dat (no rows)") && m.contains("rows from 0.021 to 0.04 s"),
            "{m}"
        );
        // A late first row is a gap from the phase start.
        let c = steps(5, 20);
        let h = history(&[("0/force.dat", &c)]);
        let e = check_coverage(&h, &PhaseSpan::of_run(0.02, 0.0), 3e-3).unwrap_err();
        assert!(
            e.to_string().contains("from t = 0 s (the phase start)"),
            "{e}"
        );
        assert!(check_coverage(&h, &PhaseSpan::of_run(0.02, 0.0), 0.0).is_err());
    }
}
