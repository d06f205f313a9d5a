//! How the settle after the morph ended: the `settle` object of the settle stage's outputs
//! (in the manifest), of `summary.json`, and the settle line of the report.

use serde::{Deserialize, Serialize};

/// How the settle ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SettleOutcome {
    /// The latest end the settle could reach, T + `max`, s.
    pub max_end_time_s: f64,
    /// The end time it reached, s.
    pub end_time_s: f64,
    /// The criterion's largest relative change of lift (none: no criterion).
    pub lift_change: Option<f64>,
    /// The criterion's averaging window, s.
    pub over_s: Option<f64>,
    /// Whether the criterion was met (the settle ended at `end_time_s` because of it).
    pub criterion_met: bool,
    /// Who tests the criterion: `run_time_control` (OpenFOAM's function object) or
    /// `supervisor` (the program); none without a criterion.
    pub stopper: Option<String>,
    /// Simulated time saved, `max_end_time_s − end_time_s`, s.
    pub saved_s: f64,
    /// forceCoeffs' Cl at the end of the morph (fixed reference area), when the settle has a
    /// criterion.
    pub cl_morph_end: Option<f64>,
    /// The absolute tolerance on that Cl, `lift_change·|Cl(T)|`.
    pub cl_tolerance: Option<f64>,
    /// The first settled step, when the program (`supervisor`) ended the settle: its stop
    /// lands a few steps later, at `end_time_s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settled_at_s: Option<f64>,
}

impl SettleOutcome {
    /// The outcome in words, for the report and the terminal.
    pub fn describe(&self) -> String {
        let criterion = match (self.lift_change, self.over_s) {
            (Some(c), Some(w)) => format!("lift change ≤ {c} over {w} s"),
            _ => "no criterion".into(),
        };
        if self.criterion_met {
            let stopped = match self.settled_at_s {
                Some(t) if t != self.end_time_s => {
                    format!("{t} s ({criterion}), stopped at t = {} s", self.end_time_s)
                }
                _ => format!("{} s ({criterion})", self.end_time_s),
            };
            format!(
                "settled at t = {stopped}, {} s of the {} s maximum saved",
                self.saved_s, self.max_end_time_s
            )
        } else if self.lift_change.is_some() {
            format!(
                "ran to t = {} s: criterion ({criterion}) not met",
                self.end_time_s
            )
        } else {
            format!("ran to t = {} s ({criterion})", self.end_time_s)
        }
    }
}
