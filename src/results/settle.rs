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
    /// When the criterion ended the settle: the largest distance of the lift over the last
    /// window from its mean there, relative to |lift(T)| (`cfd::settle::window_spread`). The
    /// criterion tests the latest value alone; above `lift_change` the lift was still moving
    /// within the window and the values at the end may not be settled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window_spread: Option<f64>,
}

impl SettleOutcome {
    /// The window's spread when it exceeds the criterion's `lift_change` (the settle ended on
    /// the criterion while the lift still moved within the window).
    pub fn drift(&self) -> Option<f64> {
        match (self.criterion_met, self.window_spread, self.lift_change) {
            (true, Some(w), Some(c)) if w > c => Some(w),
            _ => None,
        }
    }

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
            let mut text = format!(
                "settled at t = {stopped}, {} s of the {} s maximum saved",
                self.saved_s, self.max_end_time_s
            );
            if let Some(w) = self.drift() {
                text.push_str(&format!(
                    "; warning: over the last {} s the lift moved up to {:.2} % of its value at T \
                     from its mean (the criterion allows {:.2} %): it may still be drifting; \
                     a longer `over` or a full settle would tell",
                    self.over_s.unwrap_or(0.0),
                    100.0 * w,
                    100.0 * self.lift_change.unwrap_or(0.0)
                ));
            }
            text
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

#[cfg(test)]
mod tests {
    use super::*;

    fn ended(window_spread: Option<f64>) -> SettleOutcome {
        SettleOutcome {
            max_end_time_s: 3.0,
            end_time_s: 1.817,
            lift_change: Some(1e-3),
            over_s: Some(0.2),
            criterion_met: true,
            stopper: Some("run_time_control".into()),
            saved_s: 1.183,
            cl_morph_end: Some(0.35),
            cl_tolerance: Some(3.5e-4),
            settled_at_s: None,
            window_spread,
        }
    }

    #[test]
    fn a_window_wider_than_the_criterion_is_said() {
        let quiet = ended(Some(4e-4));
        assert_eq!(quiet.drift(), None);
        assert!(!quiet.describe().contains("warning"));
        let drifting = ended(Some(2.1e-3));
        assert_eq!(drifting.drift(), Some(2.1e-3));
        let text = drifting.describe();
        assert!(text.starts_with("settled at t = 1.817 s"), "{text}");
        assert!(
            text.contains("up to 0.21 %") && text.contains("allows 0.10 %"),
            "{text}"
        );
        assert_eq!(ended(None).drift(), None);
    }
}
