//! Resolve once: the spec and the command line become one typed [`Setup`] before any stage is
//! built. Defaults are filled here, derived quantities computed here, and cross-checks between
//! sections made here; stage bodies read the setup, never the raw spec.

pub mod cfd;
pub mod estimate;
pub mod physics;
pub mod ranks;
pub mod recording;
pub mod work_dir;

use std::path::{Path, PathBuf};

use serde::Serialize;

pub use cfd::{CfdInputs, CfdSetup, Execution, Recording};
pub use physics::{FlutterSetup, Structure, Variant};

use crate::physics::structure::StructureError;
use crate::spec::{AeroBackend, Spec};

/// Errors of the resolution (the spec is valid; what fails here is a derived quantity).
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The structural model cannot be built from the spec's values.
    #[error("{file}: wing: {source}")]
    Structure {
        /// The spec file.
        file: PathBuf,
        /// The cause.
        #[source]
        source: StructureError,
    },
}

/// A pipeline resolved from its spec.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Setup {
    /// The pipeline's name (the default work directory is `runs/<name>`).
    pub name: String,
    /// Free text shown in reports.
    pub description: Option<String>,
    /// The spec file as given.
    pub spec_file: PathBuf,
    /// The flutter problem.
    pub flutter: FlutterSetup,
    /// The CFD study, for a spec with a `cfd` section.
    pub cfd: Option<CfdSetup>,
    /// How the results are shown.
    pub report: crate::spec::ReportSpec,
}

impl Setup {
    /// The checks that read files: a canned replay's recording must have been made from the
    /// spec's CFD inputs.
    pub fn check_inputs(&self) -> Result<(), recording::RecordingError> {
        match &self.cfd {
            Some(c) if c.backend == AeroBackend::Canned => {
                recording::check(&c.recording.dir, &c.inputs)
            }
            _ => Ok(()),
        }
    }

    /// Resolve a validated spec read from `spec_file`; `backend` overrides the spec's
    /// `cfd.backend`.
    pub fn resolve(
        spec: &Spec,
        spec_file: &Path,
        backend: Option<AeroBackend>,
    ) -> Result<Setup, SetupError> {
        let spec_dir = spec_file
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let flutter = FlutterSetup::resolve(spec).map_err(|source| SetupError::Structure {
            file: spec_file.to_path_buf(),
            source,
        })?;
        Ok(Setup {
            name: spec.name.clone(),
            description: spec.description.clone(),
            spec_file: spec_file.to_path_buf(),
            flutter,
            cfd: spec
                .cfd
                .as_ref()
                .map(|c| CfdSetup::resolve(c, &spec.name, spec_dir, backend)),
            report: spec.report,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(name: &str) -> (Spec, PathBuf) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("pipelines")
            .join(format!("{name}.yaml"));
        (Spec::load(&path).unwrap(), path)
    }

    #[test]
    fn shipped_cfd_specs_find_their_recordings() {
        for name in ["span_extension", "span_extension_smoke"] {
            let (spec, path) = shipped(name);
            let cfd = Setup::resolve(&spec, &path, None).unwrap().cfd.unwrap();
            assert_eq!(
                cfd.recording.dir,
                path.parent().unwrap().join("../openfoam_cases").join(name)
            );
        }
    }

    #[test]
    fn analytical_specs_resolve() {
        for name in [
            "goland",
            "hodges_pierce",
            "thin_airfoil_sweep",
            "wright_cooper",
        ] {
            let (spec, path) = shipped(name);
            let setup = Setup::resolve(&spec, &path, None).unwrap();
            assert!(setup.cfd.is_none());
            let p = *setup.flutter.extensions.last().unwrap();
            let w = setup.flutter.modal_model(p).unwrap().natural_frequencies;
            assert!(!w.is_empty(), "{name}");
            assert!(w.windows(2).all(|x| x[0] <= x[1]), "{name}: {w:?}");
        }
    }
}
