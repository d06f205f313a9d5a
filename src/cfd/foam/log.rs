//! What an OpenFOAM application's log tells its supervisor: [`FoamLog`] is the
//! [`LogWatcher`] of every OpenFOAM job. It reads progress from `Time = t` lines, follows the
//! maximum Courant number, and recognises the failures: `FOAM FATAL [IO] ERROR`, a floating
//! point exception trapped by OpenFOAM (`Foam::sigFpe::sigHandler` in the stack trace), a NaN
//! anywhere in the output, and a Courant number above the limit (a diverging run). The first
//! two are printed on the way out (OpenFOAM exits by itself); the others come from a solver
//! that would keep going, so the supervisor stops it.
//!
//! Every check is a prefix test or a plain substring search; no regex, no allocation for
//! ordinary lines, so verbose solver output stays cheap to follow.
//!
//! The graceful stop of an OpenFOAM job is [`STOP_SIGNAL`]: the case's controlDict sets
//! `OptimisationSwitches { stopAtWriteNowSignal 10; }`, so on SIGUSR1 the application writes
//! the current time and stops, and a rerun resumes from it.

use crate::engine::runner::{Failure, Job, LineEvent, LogWatcher};

/// The signal of `stopAtWriteNowSignal 10` (SIGUSR1 on Linux): write the current time, stop.
pub const STOP_SIGNAL: libc::c_int = libc::SIGUSR1;

/// A failure recognised in an OpenFOAM log.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LogFailure {
    /// `--> FOAM FATAL ERROR` or `--> FOAM FATAL IO ERROR`: the line that said so, or once
    /// the application has exited, its message ([`fatal_message`]).
    // The text itself says `FOAM FATAL [IO] ERROR: ...`.
    #[error("{0}")]
    FoamFatal(String),
    /// A floating point exception trapped by OpenFOAM (`Foam::sigFpe::sigHandler` in the stack).
    #[error("floating point exception (sigFpe): {0}")]
    FloatingPoint(String),
    /// A NaN in a residual, a force or any other number printed by the solver.
    #[error("NaN in solver output: {0}")]
    NotANumber(String),
    /// `Courant Number mean: .. max: X` with X above the configured limit.
    #[error("runaway Courant number: max {max} above the limit {limit}")]
    Courant { max: f64, limit: f64 },
}

/// The log watcher of OpenFOAM applications; `courant_limit: None` disables the Courant check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoamLog {
    pub courant_limit: Option<f64>,
}

impl Default for FoamLog {
    /// A Courant number above 100 is a diverging run.
    fn default() -> Self {
        FoamLog {
            courant_limit: Some(100.0),
        }
    }
}

impl FoamLog {
    /// `job` as an OpenFOAM job: its log read by this watcher, [`STOP_SIGNAL`] as its stop.
    pub fn attach(self, job: Job) -> Job {
        job.watch(self).stop_signal(STOP_SIGNAL)
    }

    /// The failure a line shows, if any (the Courant check is in [`LogWatcher::line`]).
    fn failure(line: &str) -> Option<Failure> {
        if line.contains("FOAM FATAL") {
            return Some(Failure::exiting(LogFailure::FoamFatal(
                line.trim().to_string(),
            )));
        }
        if line.contains("sigFpe::sigHandler") {
            return Some(Failure::exiting(LogFailure::FloatingPoint(
                line.trim().to_string(),
            )));
        }
        if (line.contains("nan") || line.contains("NaN") || line.contains("NAN"))
            && has_nan_token(line)
        {
            return Some(Failure::terminate(LogFailure::NotANumber(
                line.trim().to_string(),
            )));
        }
        None
    }
}

impl LogWatcher for FoamLog {
    fn line(&self, line: &str) -> LineEvent {
        if let Some(t) = parse_time_line(line) {
            return LineEvent::Time(t);
        }
        if let Some(max) = parse_courant_max(line) {
            return match self.courant_limit {
                Some(limit) if max.is_nan() || max > limit => {
                    LineEvent::Failure(Failure::terminate(LogFailure::Courant { max, limit }))
                }
                _ => LineEvent::Monitor(max),
            };
        }
        Self::failure(line).map_or(LineEvent::None, LineEvent::Failure)
    }

    fn monitor_name(&self) -> &str {
        "Courant max"
    }

    /// A fatal error quotes OpenFOAM's own message, the lines after the FATAL banner.
    fn conclude(&self, failure: Failure, tail: &str) -> Failure {
        match failure.downcast_ref::<LogFailure>() {
            Some(LogFailure::FoamFatal(_)) => match fatal_message(tail) {
                Some(message) => Failure::exiting(LogFailure::FoamFatal(message)),
                None => failure,
            },
            _ => failure,
        }
    }
}

/// `Time = 0.001` (ESI, Foundation <= v10) or `Time = 0.001s` (Foundation v11+ user-time unit).
pub fn parse_time_line(line: &str) -> Option<f64> {
    let rest = line.strip_prefix("Time = ")?.trim();
    if let Ok(t) = rest.parse::<f64>() {
        return Some(t);
    }
    // Strip a trailing unit (s, ms, CAD, deg ...): letters after the number.
    let number = rest.trim_end_matches(|c: char| c.is_ascii_alphabetic() || c == '°');
    number
        .trim_end()
        .parse::<f64>()
        .ok()
        .filter(|t| t.is_finite())
}

/// Maximum of `Courant Number mean: <m> max: <M>`.
pub fn parse_courant_max(line: &str) -> Option<f64> {
    let rest = line.strip_prefix("Courant Number mean:")?;
    let after = &rest[rest.find("max:")? + 4..];
    after.split_whitespace().next()?.parse::<f64>().ok()
}

/// True when some token of the line is `nan` (any case, optional sign), tokens being split on
/// whitespace and the punctuation OpenFOAM prints around numbers.
pub fn has_nan_token(line: &str) -> bool {
    line.split(|c: char| c.is_whitespace() || matches!(c, ',' | '(' | ')' | '=' | ';' | ':'))
        .any(|tok| {
            let tok = tok.trim_start_matches(['-', '+']);
            tok.eq_ignore_ascii_case("nan")
        })
}

/// Whether a solver log (its end) shows a `runTimeControl` function object ending the run on
/// its condition: v1912 prints `    average: <condition> condition satisfied`, then
/// `    Stopping calculation` (and then writes the current time and ends).
pub fn run_time_control_stopped(text: &str) -> bool {
    let mut satisfied = false;
    for line in text.lines() {
        let l = line.trim();
        if l.ends_with("condition satisfied") {
            satisfied = true;
        } else if satisfied && l == "Stopping calculation" {
            return true;
        }
    }
    false
}

/// The message of the last OpenFOAM fatal error in `text`: the `FOAM FATAL [IO] ERROR` line
/// (without `-->`) joined with the lines after it up to the first blank line, e.g.
/// `FOAM FATAL ERROR: cannot find file "0/p"`.
pub fn fatal_message(text: &str) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let start = lines.iter().rposition(|l| l.contains("FOAM FATAL"))?;
    let head = lines[start].trim().trim_start_matches("-->").trim();
    let mut msg = head.trim_end_matches(':').trim().to_string();
    msg.push(':');
    let body: Vec<&str> = lines[start + 1..]
        .iter()
        .map(|l| l.trim())
        .skip_while(|l| l.is_empty())
        .take_while(|l| !l.is_empty() && !l.starts_with("From function"))
        .collect();
    if body.is_empty() {
        msg.pop();
    } else {
        msg.push(' ');
        msg.push_str(&body.join(" "));
    }
    Some(msg)
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: FoamLog = FoamLog {
        courant_limit: Some(50.0),
    };

    /// The OpenFOAM failure of a line and whether OpenFOAM exits by itself after it.
    fn failure(w: &FoamLog, line: &str) -> Option<(LogFailure, bool)> {
        match w.line(line) {
            LineEvent::Failure(f) => Some((
                f.downcast_ref::<LogFailure>().unwrap().clone(),
                f.exits_by_itself(),
            )),
            _ => None,
        }
    }

    fn quiet(line: &str) -> bool {
        matches!(W.line(line), LineEvent::None)
    }

    #[test]
    fn time_lines_of_both_forks() {
        assert_eq!(parse_time_line("Time = 0.001"), Some(0.001));
        assert_eq!(parse_time_line("Time = 0.001s"), Some(0.001));
        assert_eq!(parse_time_line("Time = 1e-3s"), Some(1e-3));
        assert_eq!(parse_time_line("Time = 42"), Some(42.0));
        assert_eq!(parse_time_line("Time = 12.5 CAD"), Some(12.5));
        assert_eq!(
            parse_time_line("ExecutionTime = 0.5 s  ClockTime = 1 s"),
            None
        );
        assert_eq!(parse_time_line("deltaT = 0.001"), None);
        assert_eq!(parse_time_line("Time = abc"), None);
        assert!(matches!(W.line("Time = 0.5"), LineEvent::Time(t) if t == 0.5));
    }

    #[test]
    fn courant_max_and_limit() {
        let l = "Courant Number mean: 0.0123 max: 1.05";
        assert_eq!(parse_courant_max(l), Some(1.05));
        assert!(matches!(W.line(l), LineEvent::Monitor(c) if c == 1.05));
        let l = "Courant Number mean: 3.2 max: 812.5";
        assert_eq!(
            failure(&W, l),
            Some((
                LogFailure::Courant {
                    max: 812.5,
                    limit: 50.0
                },
                false
            ))
        );
        let off = FoamLog {
            courant_limit: None,
        };
        assert!(matches!(off.line(l), LineEvent::Monitor(c) if c == 812.5));
        assert_eq!(W.monitor_name(), "Courant max");
    }

    #[test]
    fn failure_signatures() {
        let fatal = |l| matches!(failure(&W, l), Some((LogFailure::FoamFatal(_), true)));
        assert!(fatal("--> FOAM FATAL ERROR: "));
        assert!(fatal("--> FOAM FATAL IO ERROR: "));
        assert!(matches!(
            failure(&W, "#1  Foam::sigFpe::sigHandler(int) at ??:?"),
            Some((LogFailure::FloatingPoint(_), true))
        ));
        // The start-up banner mentions sigFpe but is not a failure.
        assert!(quiet(
            "sigFpe : Enabling floating point exception trapping (FOAM_SIGFPE)."
        ));
        let nan = |l| matches!(failure(&W, l), Some((LogFailure::NotANumber(_), false)));
        assert!(nan(
            "smoothSolver:  Solving for Ux, Initial residual = nan, Final residual = nan, No Iterations 1000"
        ));
        assert!(nan("    Total    : (-nan 1.0 NaN)"));
        // Words containing "nan" are not NaN.
        assert!(quiet("dynamicFvMesh resonance nonuniform nano"));
        assert!(quiet(
            "smoothSolver:  Solving for Ux, Initial residual = 0.2, Final residual = 1e-6, No Iterations 3"
        ));
    }

    #[test]
    fn run_time_control_stop_lines() {
        let stopped = "Time = 0.035\n\nrunTimeControl settled output:\n    average: liftSettled averages:\n        ClMean: 0.2, delta: 1e-05\n\n    average: liftSettled condition satisfied\n    Stopping calculation\n    Writing fields\n\nEnd\n";
        assert!(run_time_control_stopped(stopped));
        let not_met = "runTimeControl settled output:\n    average: liftSettled averages:\n    Conditions not met\n\nEnd\n";
        assert!(!run_time_control_stopped(not_met));
        assert!(!run_time_control_stopped("    Stopping calculation\n"));
    }

    #[test]
    fn fatal_message_joins_the_lines_after_the_banner() {
        let log = "Create time\n\n--> FOAM FATAL ERROR: \ncannot find file \"/c/0/p\"\n\n    From function Foam::read\n    in file a.C at line 3.\n\nFOAM exiting\n";
        assert_eq!(
            fatal_message(log).unwrap(),
            "FOAM FATAL ERROR: cannot find file \"/c/0/p\""
        );
        let io = "--> FOAM FATAL IO ERROR: \nkeyword nu is undefined in dictionary \"t\"\n\nfile: t from line 1 to line 2.\n";
        assert_eq!(
            fatal_message(io).unwrap(),
            "FOAM FATAL IO ERROR: keyword nu is undefined in dictionary \"t\""
        );
        assert_eq!(
            fatal_message("--> FOAM FATAL ERROR:").unwrap(),
            "FOAM FATAL ERROR"
        );
        assert_eq!(fatal_message("all good"), None);
    }

    #[test]
    fn conclude_quotes_the_fatal_message() {
        let LineEvent::Failure(f) = W.line("--> FOAM FATAL ERROR: ") else {
            panic!()
        };
        let tail = "--> FOAM FATAL ERROR: \ncannot find file \"0/U\"\n\nFOAM exiting\n";
        let f = W.conclude(f, tail);
        assert_eq!(f.to_string(), "FOAM FATAL ERROR: cannot find file \"0/U\"");
        assert!(f.exits_by_itself());
        // Other failures are unchanged.
        let LineEvent::Failure(f) = W.line("x = nan") else {
            panic!()
        };
        assert_eq!(
            W.conclude(f, tail).to_string(),
            "NaN in solver output: x = nan"
        );
    }
}
