//! The settle's end on its criterion, as the case's `runTimeControl` function object carries
//! it: forceCoeffs' `Cl` (fixed reference area: proportional to lift while the span is held)
//! must stay within `lift_change·|Cl(T)|` of its mean over the window, `Cl(T)` being the
//! morph's last value, read from the morph's `forces` output.

use serde::Serialize;

use super::{Case, CaseError};
use crate::cfd::foam::settle_watch::SettleWatch;
use crate::cfd::foam::version::SettleStopper;
use crate::cfd::forces::{ForceQuery, read_case};
#[cfg(doc)]
use crate::cfd::settle::settled_at;

/// What the `runTimeControl` entry of the settle's controlDict says.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SettleStop {
    /// The lift (the `forces` function object's Fz) at the end of the morph, N.
    pub lift_morph_end: f64,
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
    /// The settle's stop on its criterion, when it has one; reads Cl(T) from the morph's
    /// forces (so the morph must have run).
    pub fn settle_stop(&self) -> Result<Option<SettleStop>, CaseError> {
        let p = &self.params;
        let Some(until) = p.settle_until else {
            return Ok(None);
        };
        let lift = self.morph_end_lift()?;
        let q = 0.5 * p.density * p.speed * p.speed;
        let cl = lift / (q * p.geometry.planform_area());
        let n = until.window_steps(p.delta_t);
        Ok(Some(SettleStop {
            lift_morph_end: lift,
            cl_morph_end: cl,
            tolerance: until.tolerance(cl),
            window: n as f64 * p.delta_t + 0.5 * p.delta_t,
            start_up: n as i64 - 3,
        }))
    }

    /// The `runTimeControl` entry of the settle's controlDict: the settle stop when OpenFOAM
    /// ends the settle itself.
    pub fn run_time_control(&self) -> Result<Option<SettleStop>, CaseError> {
        match self.stopper {
            SettleStopper::RunTimeControl => self.settle_stop(),
            SettleStopper::Supervisor => Ok(None),
        }
    }

    /// The log watcher of the settle's solver when the program ends the settle: it follows
    /// the `forces` output and asks the solver to stop once [`settled_at`] holds.
    pub fn settle_watch(&self) -> Result<Option<SettleWatch>, CaseError> {
        if self.stopper != SettleStopper::Supervisor {
            return Ok(None);
        }
        let (Some(stop), Some(until)) = (self.settle_stop()?, self.params.settle_until) else {
            return Ok(None);
        };
        Ok(Some(SettleWatch::new(
            &self.layout.unsteady,
            self.params.morph_time,
            until.window_steps(self.params.delta_t),
            until.tolerance(stop.lift_morph_end),
        )))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cfd::foam::CaseParams;
    use crate::cfd::foam::Stage;
    use crate::cfd::foam::version::FoamVersion;
    use crate::cfd::settle::SettleCriterion;

    /// A v1912 smoke case in `dir` whose morph wrote a lift of `fz` N at its end.
    fn case_with_morph_end_lift(dir: &std::path::Path, fz: f64) -> Case {
        let mut p = CaseParams::smoke();
        p.settle_until = Some(SettleCriterion {
            lift_change: 1e-3,
            over: 0.005,
        });
        let names = FoamVersion::parse("v1912").unwrap().names();
        let c = Case::new(p, names, dir).unwrap();
        let fo = c.layout.unsteady.join("postProcessing/forces/0");
        std::fs::create_dir_all(&fo).unwrap();
        let row = |t: f64, z: f64| format!("{t}\t(11.4 1.07 {z})\t(10 1 {z})\t(1.4 0 0)\n");
        let text = "# Force\n# CofR : (0.15 0 0)\n#\n# Time\t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n".to_string()
            + &row(0.019, 67.8)
            + &row(0.02, fz);
        std::fs::write(fo.join("force.dat"), text).unwrap();
        c
    }

    #[test]
    fn the_settle_control_dict_ends_on_the_criterion_last() {
        let d = tempfile::tempdir().unwrap();
        let c = case_with_morph_end_lift(d.path(), 67.9078);
        let stop = c.settle_stop().unwrap().unwrap();
        // Cl(T) = L/(½ρU²·A_ref), A_ref = 1.5 m × 0.6 m, q = ½·1.225·20² = 245 Pa.
        let cl = 67.9078 / (245.0 * 0.9);
        assert!((stop.cl_morph_end - cl).abs() < 1e-12 * cl);
        assert!((stop.tolerance - 1e-3 * cl).abs() < 1e-15);
        assert!((stop.window - 0.0055).abs() < 1e-15);
        assert_eq!(stop.start_up, 2);
        let files = c.files(Stage::Settle).unwrap();
        let (_, cd) = files
            .iter()
            .find(|(p, _)| p.ends_with("system/controlDict"))
            .unwrap();
        for line in [
            "type            runTimeControl;",
            "windowType      exact;",
            "nIterStartUp    2;",
            "window          0.0055;",
            "fields          (Cl);",
            "functionObject  forceCoeffs;",
        ] {
            assert!(cd.contains(line), "{line} missing:\n{cd}");
        }
        assert!(cd.find("type            forceCoeffs;") < cd.find("runTimeControl"));
        // The morph runs to its end.
        let morph = c.files(Stage::Morph).unwrap();
        assert!(!morph.iter().any(|(_, t)| t.contains("runTimeControl")));
    }

    #[test]
    fn without_the_morph_end_the_settle_cannot_be_written() {
        let d = tempfile::tempdir().unwrap();
        let c = case_with_morph_end_lift(d.path(), 67.9);
        let dat = c.layout.unsteady.join("postProcessing/forces/0/force.dat");
        let text = std::fs::read_to_string(&dat).unwrap();
        let cut = text.rfind("0.02\t").unwrap();
        std::fs::write(&dat, &text[..cut]).unwrap();
        let e = c.settle_stop().unwrap_err().to_string();
        assert!(
            e.starts_with("cfd.morph.settle.until: the lift at the end of the morph"),
            "{e}"
        );
    }
}
