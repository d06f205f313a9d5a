//! `slopes`: C_L smoothed over a window and the lift-curve slope a(t) = C_L/α at the evaluation
//! times, from `results/forces.csv`, into `results/slopes.csv`.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::cfd::slopes::{self, SlopeConfig};
use crate::engine::{Outputs, Stage, StageContext, StageError};
use crate::results::{ForceRow, SlopeRow};

use super::{Env, failed, inputs_under};

/// The `slopes` stage.
pub struct Slopes<'a> {
    pub env: Env<'a>,
}

/// What `slopes` read.
#[derive(Serialize)]
struct Inputs<'a> {
    slopes: &'a SlopeConfig,
}

/// What `slopes` produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SlopesOutput {
    /// Evaluation times (rows of `slopes.csv`).
    pub evaluations: usize,
}

impl Stage for Slopes<'_> {
    fn name(&self) -> &str {
        "slopes"
    }
    fn deps(&self) -> &[&str] {
        &["forces"]
    }
    fn inputs(&self) -> Value {
        let i = self.env.cfd().ok().map(|c| Inputs { slopes: &c.slopes });
        inputs_under("cfd", &i)
    }
    fn run(&self, _ctx: &StageContext) -> Result<Outputs, StageError> {
        let cfg = &self.env.cfd()?.slopes;
        let dir = self.env.results_dir();
        let forces: Vec<ForceRow> = crate::results::read_rows(&dir).map_err(failed)?;
        let rows: Vec<SlopeRow> = slopes::slope_rows(&forces, cfg, None).map_err(failed)?;
        let path = crate::results::write_rows(&dir, &rows).map_err(failed)?;
        let out = SlopesOutput {
            evaluations: rows.len(),
        };
        Ok(Outputs::of(&out)?.with_files([path]))
    }
}
