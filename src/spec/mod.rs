//! The pipeline spec: a YAML file, parsed strictly and validated physically.
//!
//! One file per section of the spec: [`wing`], [`modes`] (with `damping`), [`aero`],
//! [`flight`] (with `morph` and `flutter`), [`cfd`]; [`range`] is the `from`/`to`/`step`
//! range they share. Parsing ([`yaml`]: serde-saphyr and serde_path_to_error, kept behind this
//! module) of the text [`source`] read stops at the first syntax or schema error; physical validation then collects every
//! problem ([`check`]), each located in the text ([`locate`]). The rest of the program sees
//! only [`Spec`] and [`SpecErrors`]: every problem is one line,
//! `file:line:col: field `path`: what was expected`.

mod check;
mod error;
mod locate;
mod source;
mod yaml;

pub mod aero;
pub mod cfd;
pub mod flight;
pub mod modes;
pub mod range;
pub mod report;
pub mod study;
pub mod wing;

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use aero::{AeroModel, AeroSpec, LiftSlopeSpec, TheodorsenFunction};
pub use cfd::{
    AeroBackend, CfdMorphSpec, CfdRun, CfdSolverSpec, CfdSpec, CfdWingSpec, FlowSpec, MeshPreset,
    MeshSpec, ParallelSpec, SettleSpec, SettleUntil, SlopesSpec,
};
pub use error::{SpecError, SpecErrors};
pub use flight::{FlightSpec, FlutterSettingsSpec, MorphSpec};
pub use modes::{DampingSpec, ModeShapes, ModesSpec};
pub use range::RangeSpec;
pub use report::{DampingChoice, F06States, FrequencyChoice, ReportSpec};
pub use source::MAX_SPEC_BYTES;
pub use study::{Combine, Study, StudyCase, StudySpec};
pub use wing::{
    BoxBeamSpec, MassFractionsSpec, TelescopicWingSpec, TypicalSectionSpec, UniformWingSpec,
    WingSpec,
};

use check::Checks;

/// A whole pipeline.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Name of the pipeline; the default work directory is `runs/<name>`.
    pub name: String,
    /// Free text shown in reports.
    #[serde(default)]
    pub description: Option<String>,
    /// The wing structure.
    pub wing: WingSpec,
    /// Assumed modes of the Rayleigh-Ritz model.
    pub modes: ModesSpec,
    /// Optional modal structural damping.
    #[serde(default)]
    pub damping: Option<DampingSpec>,
    /// Aerodynamic variants; each is solved for every morph state.
    pub aero: Vec<AeroSpec>,
    /// Flight condition and speed sweep.
    pub flight: FlightSpec,
    /// Morph states of a telescopic wing (span extension fractions p).
    #[serde(default)]
    pub morph: Option<MorphSpec>,
    /// p-k solver settings.
    #[serde(default)]
    pub flutter: FlutterSettingsSpec,
    /// The CFD study of the morph (paper section 5); absent for analytical pipelines.
    #[serde(default)]
    pub cfd: Option<CfdSpec>,
    /// How results are shown (damping and frequency units, the F06 states).
    #[serde(default)]
    pub report: ReportSpec,
    /// A parameter study: the cases are this spec with the listed values substituted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub study: Option<StudySpec>,
}

impl Spec {
    /// Read and validate a spec file.
    pub fn load(path: &Path) -> Result<Spec, SpecErrors> {
        let text = source::read(path)?;
        Spec::parse(&text, path)
    }

    /// Parse and validate spec text; `file` is used in error messages.
    pub fn parse(text: &str, file: &Path) -> Result<Spec, SpecErrors> {
        let spec: Spec = yaml::parse_yaml(text, file)?;
        let mut checks = Checks::default();
        spec.check(&mut checks);
        if checks.problems.is_empty() {
            return Ok(spec);
        }
        let located = checks.problems.into_iter().map(|p| {
            let (line, column) = locate::locate(text, &p.field);
            SpecError {
                file: file.to_path_buf(),
                line,
                column,
                field: Some(p.field),
                message: p.message,
            }
        });
        Err(SpecErrors::new(located.collect()))
    }

    /// Read and validate a study spec and expand it into its cases, each validated as a
    /// whole; `Ok(None)` for a spec without a `study` section.
    pub fn load_study(path: &Path) -> Result<Option<Study>, SpecErrors> {
        let text = source::read(path)?;
        let base = Spec::parse(&text, path)?;
        if base.study.is_none() {
            return Ok(None);
        }
        Study::expand(&base, &text, path).map(Some)
    }

    /// The speeds of the sweep, m/s.
    pub fn speeds(&self) -> Vec<f64> {
        self.flight.speeds.values()
    }

    /// Morph states p (a single state p = 0 when the spec has none).
    pub fn extensions(&self) -> Vec<f64> {
        self.morph
            .as_ref()
            .map(|m| m.extension.values())
            .unwrap_or_else(|| vec![0.0])
    }

    /// The largest span extension p any stage builds the structure at, with the field that
    /// sets it: `morph.extension.to`, or S1/S0 − 1 of the CFD morph.
    fn largest_extension(&self) -> Option<(f64, &'static str)> {
        let analytical = self
            .morph
            .as_ref()
            .map(|m| (m.extension.to, "morph.extension.to"));
        let cfd = self.cfd.as_ref().map(|c| {
            (
                c.morph.final_semi_span / c.wing.semi_span - 1.0,
                "cfd.morph.final_semi_span",
            )
        });
        [analytical, cfd]
            .into_iter()
            .flatten()
            .filter(|(p, _)| p.is_finite() && (0.0..1.0).contains(p))
            .max_by(|a, b| a.0.total_cmp(&b.0))
    }

    fn check(&self, c: &mut Checks) {
        if c.require(
            is_pipeline_name(&self.name),
            "name",
            "expected a non-empty name of letters, digits, `_`, `-` or `.` (it names the work directory)",
        ) {
            c.name_length("name", &self.name);
        }
        self.wing.check(c);
        self.modes.check(c, &self.wing);
        if let Some(d) = &self.damping {
            d.check(c);
        }
        aero::check_all(&self.aero, self.flight.speeds.to, c);
        self.flight.check(c);
        let telescopic = matches!(self.wing, WingSpec::Telescopic(_));
        if let Some(m) = &self.morph {
            m.check(c, telescopic);
        }
        self.flutter.check(c);
        if let WingSpec::Telescopic(w) = &self.wing {
            w.check_section_masses(c, self.largest_extension());
        }
        if let Some(cfd) = &self.cfd {
            c.require(
                telescopic,
                "wing",
                "a pipeline with `cfd` needs a `telescopic` wing (its span follows the morph)",
            );
            cfd.check(c);
            let chord = match &self.wing {
                WingSpec::Telescopic(w) => Some(w.chord),
                _ => None,
            };
            cfd.check_against(c, self.flight.density, chord);
        }
        if let Some(s) = &self.study {
            s.check(c);
        }
    }
}

impl SpecError {
    /// A problem found after validation (by a check on the resolved spec, such as the work
    /// estimate), located at the first of `fields` that the spec file gives explicitly (the
    /// file is read again; without a located field the error names the first field only).
    pub fn at_fields(file: &Path, fields: &[&str], message: impl Into<String>) -> SpecError {
        let text = source::read(file).unwrap_or_default();
        let found = fields.iter().find_map(|f| match locate::locate(&text, f) {
            (Some(line), column) => Some((f, line, column)),
            _ => None,
        });
        let (field, line, column) = match found {
            Some((f, line, column)) => (Some(f.to_string()), Some(line), column),
            None => (fields.first().map(|f| f.to_string()), None, None),
        };
        SpecError {
            file: file.to_path_buf(),
            line,
            column,
            field,
            message: message.into(),
        }
    }
}

/// A pipeline name: letters, digits, `_`, `-`, `.`, not starting with `.`.
fn is_pipeline_name(name: &str) -> bool {
    !name.trim().is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "\
name: t
wing:
  uniform:
    semi_span: 6.096
    chord: 1.8288
    elastic_axis: 0.33
    mass_per_length: 35.71
    centre_of_mass: 0.43
    pitch_inertia: 8.64
    ei: 9.77e6
    gj: 0.987e6
modes: {bending: 2, torsion: 2}
aero:
  - name: theo
    model: theodorsen
flight:
  density: 1.225
  speeds: {from: 100, to: 180, count: 81}
";

    fn err(text: &str) -> SpecError {
        Spec::parse(text, Path::new("s.yaml"))
            .unwrap_err()
            .first()
            .clone()
    }

    #[test]
    fn good_spec_parses() {
        let s = Spec::parse(GOOD, Path::new("s.yaml")).unwrap();
        assert_eq!(s.speeds().len(), 81);
        assert!((s.speeds()[80] - 180.0).abs() < 1e-9);
        assert_eq!(s.extensions(), vec![0.0]);
    }

    #[test]
    fn validation_errors_are_located() {
        let e = err(&GOOD.replace("chord: 1.8288", "chord: -1.8288"));
        assert_eq!(e.field.as_deref(), Some("wing.uniform.chord"));
        assert_eq!((e.line, e.column), (Some(5), Some(12)), "{e}");
        let e = err(&GOOD.replace("count: 81", "count: 0"));
        assert_eq!(e.field.as_deref(), Some("flight.speeds.count"));
        assert_eq!(e.line, Some(18), "{e}");
    }

    #[test]
    fn parse_errors_are_located() {
        let e = err(&GOOD.replace("model: theodorsen", "model: vortex"));
        assert_eq!(e.field.as_deref(), Some("aero[0].model"));
        assert_eq!(e.line, Some(15));
        assert!(e.message.contains("unknown variant"), "{e}");
        let e = err(&GOOD.replace("name: t\n", "name: t\nname: u\n"));
        assert_eq!(e.line, Some(2));
        assert!(e.message.contains("duplicate"), "{e}");
    }

    #[test]
    fn ranges() {
        let r = RangeSpec {
            from: 0.0,
            to: 0.9,
            step: Some(0.01),
            count: None,
        };
        let v = r.values();
        assert_eq!(v.len(), 91);
        assert!((v[90] - 0.9).abs() < 1e-12);
    }
}

#[cfg(test)]
mod collected {
    use super::*;

    #[test]
    fn every_validation_problem_is_reported_in_file_order() {
        let text = "\
name: t
wing:
  uniform: {semi_span: -6.0, chord: 1.8, elastic_axis: 0.33, mass_per_area: 10.0, ei: 1.0e6, gj: -1.0}
modes: {bending: 1, torsion: 1}
aero: [{name: a, model: theodorsen}]
flight: {density: 0.0, speeds: {from: 100, to: 180, count: 81}}
";
        let e = Spec::parse(text, Path::new("s.yaml")).unwrap_err();
        let fields: Vec<_> = e.all().iter().map(|p| p.field.clone().unwrap()).collect();
        assert_eq!(
            fields,
            [
                "wing.uniform.semi_span",
                "wing.uniform.gj",
                "flight.density"
            ],
            "{e}"
        );
        assert_eq!(e.to_string().lines().count(), 3, "{e}");
        assert!(e.to_string().starts_with("s.yaml:3:"), "{e}");
    }
}
