//! `slurm`: how `pipeline run --executor slurm` submits the stages of a run to a Slurm
//! cluster (partition, account, time limits per stage kind, extra `sbatch` arguments, the MPI
//! launcher inside a job). Every field is optional; the section does not change any result.

use serde::{Deserialize, Serialize};

use super::check::Checks;

/// The `slurm` section.
#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SlurmSpec {
    /// `sbatch --partition` [default: the cluster's default partition].
    #[serde(default)]
    pub partition: Option<String>,
    /// `sbatch --account` [default: the user's default account].
    #[serde(default)]
    pub account: Option<String>,
    /// Time limits per stage kind, Slurm's `--time` formats (`MM`, `HH:MM:SS`,
    /// `D-HH:MM:SS`) [default: an estimate from the case size].
    #[serde(default)]
    pub time: SlurmTimes,
    /// Further `sbatch` arguments, each one word (e.g. `--qos=short`).
    #[serde(default)]
    pub sbatch_args: Vec<String>,
    /// How a job starts MPI ranks: `mpirun` (default) or `srun`.
    #[serde(default)]
    pub mpi_launcher: MpiLauncher,
    /// The cores of one compute node, for the ranks chosen without `cfd.parallel`
    /// [default: the cores of the submitting machine].
    #[serde(default)]
    pub cores: Option<u32>,
}

/// Time limits per stage kind (each optional).
#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SlurmTimes {
    pub mesh: Option<String>,
    pub init: Option<String>,
    pub morph: Option<String>,
    pub settle: Option<String>,
    /// The other stages (geometry, forces, slopes) and the final job.
    pub other: Option<String>,
}

impl SlurmTimes {
    /// The limit given for a stage kind, if any.
    pub fn get(&self, stage: &str) -> Option<&str> {
        match stage {
            "mesh" => self.mesh.as_deref(),
            "init" => self.init.as_deref(),
            "morph" => self.morph.as_deref(),
            "settle" => self.settle.as_deref(),
            _ => self.other.as_deref(),
        }
        .map(str::trim)
    }
}

/// The MPI launcher inside a Slurm job.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MpiLauncher {
    /// Open MPI's `mpirun` (reads the allocation from the job's environment).
    #[default]
    Mpirun,
    /// Slurm's `srun` (needs Slurm's MPI plugin for the site's MPI).
    Srun,
}

impl MpiLauncher {
    /// The program's name.
    pub fn program(self) -> &'static str {
        match self {
            MpiLauncher::Mpirun => "mpirun",
            MpiLauncher::Srun => "srun",
        }
    }
}

/// Minutes of a Slurm time limit: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S` (seconds
/// rounded up); `None` if the text is none of these or is zero.
pub fn minutes(text: &str) -> Option<u64> {
    let (days, rest) = match text.split_once('-') {
        Some((d, r)) => (Some(number(d)?), r),
        None => (None, text),
    };
    let parts: Vec<u64> = rest.split(':').map(number).collect::<Option<_>>()?;
    let seconds = match (days, parts.as_slice()) {
        (None, [m]) => m * 60,
        (None, [m, s]) => m * 60 + s,
        (None, [h, m, s]) | (Some(_), [h, m, s]) => h * 3600 + m * 60 + s,
        (Some(_), [h]) => h * 3600,
        (Some(_), [h, m]) => h * 3600 + m * 60,
        _ => return None,
    };
    let total = days.unwrap_or(0) * 86_400 + seconds;
    (total > 0).then(|| total.div_ceil(60))
}

fn number(s: &str) -> Option<u64> {
    (!s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()))
        .then(|| s.parse().ok())
        .flatten()
}

/// A value that goes onto an `sbatch` line or into `#SBATCH`: printable, no spaces.
fn word(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_graphic() && c != '\'' && c != '"')
}

impl SlurmSpec {
    pub(super) fn check(&self, c: &mut Checks) {
        for (field, v) in [("partition", &self.partition), ("account", &self.account)] {
            if let Some(v) = v {
                c.require(
                    word(v),
                    format!("slurm.{field}"),
                    format!("expected one word without spaces or quotes, found `{v}`"),
                );
            }
        }
        for stage in ["mesh", "init", "morph", "settle", "other"] {
            if let Some(t) = self.time.get(stage) {
                c.require(
                    minutes(t).is_some(),
                    format!("slurm.time.{stage}"),
                    format!("expected a Slurm time limit such as `90`, `01:30:00` or `1-00:00:00`, found `{t}`"),
                );
            }
        }
        for (i, a) in self.sbatch_args.iter().enumerate() {
            c.require(
                word(a) && a.starts_with('-'),
                format!("slurm.sbatch_args[{i}]"),
                format!("expected one sbatch option such as `--qos=short` (no spaces or quotes), found `{a}`"),
            );
        }
        if let Some(n) = self.cores {
            c.require(n > 0, "slurm.cores", "expected at least 1 core");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_time_formats_in_minutes() {
        assert_eq!(minutes("90"), Some(90));
        assert_eq!(minutes("01:30:00"), Some(90));
        assert_eq!(minutes("10:30"), Some(11));
        assert_eq!(minutes("1-00:00:00"), Some(1440));
        assert_eq!(minutes("2-3"), Some(2 * 1440 + 180));
        for bad in ["", "0", "1h", "1:2:3:4", "-5", "1-", "00:00:00"] {
            assert_eq!(minutes(bad), None, "{bad}");
        }
    }
}
