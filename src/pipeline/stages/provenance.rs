//! The provenance of a run's results, assembled from the setup, the installation and the
//! recorded outputs of the stages before.

use crate::engine::StageContext;
use crate::results::Provenance;
use crate::spec::AeroBackend;

use super::Env;
use super::forces::ForcesOutput;
use super::mesh::MeshOutput;
use super::solve::SolveOutput;

/// The provenance of results written now by a stage of `env`'s pipeline.
pub fn provenance(env: &Env<'_>, ctx: &StageContext) -> Provenance {
    let backend = match env.setup.cfd.as_ref().map(|c| c.backend) {
        None => "analytical",
        Some(AeroBackend::Openfoam) => "openfoam",
        Some(AeroBackend::Canned) => "canned",
        Some(AeroBackend::Stub) => "stub",
    };
    let mesh: Option<MeshOutput> = ctx.upstream("mesh").ok();
    let forces: Option<ForcesOutput> = ctx.upstream("forces").ok();
    let init: Option<SolveOutput> = ctx.upstream("init").ok();
    let recording = forces
        .map(|f| f.origin)
        .filter(|o| o.get("backend").and_then(|b| b.as_str()) == Some("canned"));
    let spec_file = &env.setup.spec_file;
    Provenance {
        backend: backend.into(),
        program: crate::build::identity(),
        openfoam: env.foam.map(|i| i.version.tag()),
        mesh_cells: mesh.as_ref().and_then(|m| m.cells),
        check_mesh: mesh.and_then(|m| m.check_mesh),
        y_plus: init.and_then(|i| i.y_plus),
        recording,
        spec_file: spec_file.display().to_string(),
        spec_sha256: std::fs::read(spec_file)
            .ok()
            .map(|b| crate::engine::fingerprint::sha256_hex(&b)),
        command: env.command.to_vec(),
        host: gethostname::gethostname().to_string_lossy().into_owned(),
        date: crate::engine::manifest::now_rfc3339(),
    }
}
