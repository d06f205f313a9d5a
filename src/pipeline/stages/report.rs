//! `report`: the figures and `report.html` from the result files.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::engine::{Outputs, Stage, StageContext, StageError};
use crate::report::pages::{self, RunInfo};
use crate::results::{FlutterTimeRow, ForceRow, SummaryRow, VgRow};

use super::{Env, failed, inputs_under, read_csv};

/// The `report` stage of an analytical or a CFD pipeline.
pub struct Report<'a> {
    env: Env<'a>,
    cfd: bool,
}

/// What `report` read beyond the result files: the words on the page.
#[derive(Serialize)]
struct Inputs<'a> {
    name: &'a str,
    description: Option<&'a str>,
}

/// What `report` produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReportOutput {
    /// The page, relative to the work directory.
    pub page: std::path::PathBuf,
}

impl<'a> Report<'a> {
    /// The report of an analytical pipeline (after `flutter`).
    pub fn analytical(env: Env<'a>) -> Self {
        Report { env, cfd: false }
    }

    /// The report of a CFD pipeline (after `flutter` and `forces`).
    pub fn cfd(env: Env<'a>) -> Self {
        Report { env, cfd: true }
    }

    fn info(&self) -> RunInfo<'a> {
        RunInfo {
            name: &self.env.setup.name,
            description: self.env.setup.description.as_deref(),
        }
    }
}

impl Stage for Report<'_> {
    fn name(&self) -> &str {
        "report"
    }
    fn deps(&self) -> &[&str] {
        if self.cfd {
            &["flutter", "forces"]
        } else {
            &["flutter"]
        }
    }
    fn inputs(&self) -> Value {
        let s = self.env.setup;
        inputs_under(
            "report",
            &Inputs {
                name: &s.name,
                description: s.description.as_deref(),
            },
        )
    }
    fn run(&self, _ctx: &StageContext) -> Result<Outputs, StageError> {
        let dir = self.env.results_dir();
        let page = if self.cfd {
            let cfd = self.env.cfd()?;
            let forces: Vec<ForceRow> = read_csv(&dir.join("forces.csv"))?;
            let flutter: Vec<FlutterTimeRow> = read_csv(&dir.join("flutter_vs_time.csv"))?;
            pages::cfd::write(
                &dir,
                self.info(),
                cfd.inputs.morph.duration,
                &forces,
                &flutter,
            )
        } else {
            let summary: Vec<SummaryRow> = read_csv(&dir.join("flutter_summary.csv"))?;
            let vg: Vec<VgRow> = read_csv(&dir.join("vg.csv"))?;
            pages::analytical::write(&dir, self.info(), &summary, &vg)
        }
        .map_err(failed)?;
        let rel = page
            .strip_prefix(self.env.work)
            .map_or_else(|_| page.clone(), std::path::Path::to_path_buf);
        Ok(Outputs::of(&ReportOutput { page: rel })?.with_files([page]))
    }
}
