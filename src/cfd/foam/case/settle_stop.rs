//! The settle's end on its criterion, as the case's `runTimeControl` function object carries
//! it: forceCoeffs' `Cl` (fixed reference area: proportional to lift while the span is held)
//! must stay within `lift_change·|Cl(T)|` of its mean over the window, `Cl(T)` being the
//! morph's last value, read from the morph's `forces` output.

use serde::Serialize;

use super::{Case, CaseError};
use crate::cfd::foam::version::SettleStopper;
use crate::cfd::forces::{ForceQuery, read_case};

/// What the `runTimeControl` entry of the settle's controlDict says.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SettleStop {
    /// forceCoeffs' Cl at the end of the morph.
    pub cl_morph_end: f64,
    /// Absolute tolerance on Cl: `lift_change·|Cl(T)|`.
    pub tolerance: f64,
    /// The averaging window, s: half a step more than `over`, so that the N = over/Δt
    /// latest values stay in the window whatever the round-off of their summed ages
    /// (v1912 drops a value once its age exceeds the window).
    pub window: f64,
    /// `nIterStartUp`: v1912 tests the condition from its (nIterStartUp + 3)-th evaluation
    /// on (`iter_` starts at −1 and the test is `iter_ > nIterStartUp` before the
    /// increment), so N − 3 makes the first test at the N-th settle step, when the window
    /// is full.
    pub start_up: i64,
}

impl Case {
    /// The `runTimeControl` entry of the settle, when the settle has a criterion and the
    /// version ends it by itself; reads Cl(T) from the morph's forces (so the morph must
    /// have run).
    pub fn settle_stop(&self) -> Result<Option<SettleStop>, CaseError> {
        let p = &self.params;
        let Some(until) = p.settle_until else {
            return Ok(None);
        };
        if self.names.settle_stopper != SettleStopper::RunTimeControl {
            return Ok(None);
        }
        let lift = self.morph_end_lift()?;
        let q = 0.5 * p.density * p.speed * p.speed;
        let cl = lift / (q * p.geometry.planform_area());
        let n = until.window_steps(p.delta_t);
        Ok(Some(SettleStop {
            cl_morph_end: cl,
            tolerance: until.tolerance(cl),
            window: n as f64 * p.delta_t + 0.5 * p.delta_t,
            start_up: n as i64 - 3,
        }))
    }

    /// The lift (Fz of the `forces` function object) at the end of the morph, N.
    fn morph_end_lift(&self) -> Result<f64, CaseError> {
        let t = self.params.morph_time;
        let query = ForceQuery {
            function_object: Some("forces".into()),
            until: Some(t),
            ..ForceQuery::default()
        };
        let missing = |why: String| CaseError::Invalid {
            field: "cfd.morph.settle.until",
            message: format!("the lift at the end of the morph (t = {t} s) is needed: {why}"),
        };
        let h = read_case(&self.layout.unsteady, &query).map_err(|e| missing(e.to_string()))?;
        let fz = h.columns.iter().position(|c| c == "Fz");
        let last = h.time.len().checked_sub(1);
        match (fz, last) {
            (Some(col), Some(i)) if (h.time[i] - t).abs() <= 1e-9 * t.max(1.0) => Ok(h.row(i)[col]),
            _ => Err(missing(format!(
                "the morph's force history ends at {:?} s",
                h.time.last()
            ))),
        }
    }
}
