//! The concrete stages of a pipeline, built from its spec.
//!
//! An analytical pipeline has two stages: `flutter` (p-k at every morph state) and `report`.
//! A CFD pipeline (a spec with `cfd`) has, with the `openfoam` backend,
//! `geometry → mesh → init → morph → settle → forces → slopes → flutter → report`; with the
//! `canned` or `stub` backends the OpenFOAM stages are absent and `forces` materialises the
//! recorded or synthesised force files instead. Each stage declares the part of the spec it
//! reads (its fingerprint inputs), so changing only a flutter setting reruns only `flutter`
//! and `report`. The generic engine ([`crate::engine`]) decides what runs and why.

pub mod analysis;
pub mod model;
pub mod setup;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::cfd::foam::case::{self as foamcase, MORPH_FIELDS, SETTLE_FIELDS, STEADY_FIELDS};
use crate::cfd::foam::version::{self, Installation};
use crate::cfd::foam::{Case, CaseParams, MeshParams, Stage as FoamStage};
use crate::cfd::forces::{self, ForceQuery};
use crate::cfd::geometry::WingGeometry;
use crate::cfd::slopes::{self, EvalTimes, SlopeConfig};
use crate::engine::fingerprint::{canonical_json, sha256_hex};
use crate::engine::runner::{Job, ProgressHub};
use crate::engine::{
    Decision, Engine, EngineError, FnStage, Outputs, RunReport, Stage, StageContext, StageError,
    StatusReport, Versions,
};
use crate::spec::{AeroBackend, CfdSpec, MeshPreset, Spec};

/// Errors before the engine starts.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The OpenFOAM backend was chosen but no OpenFOAM was found.
    #[error("the `openfoam` aero backend needs OpenFOAM: {0}; or run with --aero canned")]
    NoOpenFoam(version::VersionError),
    /// The case parameters are inconsistent.
    #[error(transparent)]
    Case(#[from] foamcase::CaseError),
    /// The engine failed.
    #[error(transparent)]
    Engine(#[from] EngineError),
}

/// How a run was asked for.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Override of the spec's `cfd.backend`.
    pub backend: Option<AeroBackend>,
    /// Stages to rerun with their dependents.
    pub force: Vec<String>,
    /// Show progress bars / periodic progress lines.
    pub progress: bool,
    /// Install Ctrl-C / SIGTERM handlers.
    pub catch_signals: bool,
}

/// A pipeline ready to run: spec, work directory, resolved backend and OpenFOAM.
pub struct Pipeline<'a> {
    spec: &'a Spec,
    spec_dir: PathBuf,
    work: PathBuf,
    backend: Option<AeroBackend>,
    foam: Option<Installation>,
    case: Option<Case>,
}

/// Canonical hash of a JSON value (stage resume keys).
fn key_of(v: &Value) -> String {
    sha256_hex(canonical_json(v).as_bytes())
}

impl<'a> Pipeline<'a> {
    /// Resolve the backend (spec, overridden by `backend`) and, for `openfoam`, detect the
    /// installation and validate the case.
    pub fn new(
        spec: &'a Spec,
        spec_path: &Path,
        work: &Path,
        backend: Option<AeroBackend>,
    ) -> Result<Self, PlanError> {
        let spec_dir = spec_path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        let backend = spec.cfd.as_ref().map(|c| backend.unwrap_or(c.backend));
        let mut me = Pipeline {
            spec,
            spec_dir,
            work: work.to_path_buf(),
            backend,
            foam: None,
            case: None,
        };
        if let Some(cfd) = &spec.cfd {
            // The case is validated for every backend (it defines the morph), but only the
            // openfoam backend needs an installation.
            let names = if backend == Some(AeroBackend::Openfoam) {
                let inst = version::detect().map_err(PlanError::NoOpenFoam)?;
                let names = inst.version.names();
                me.foam = Some(inst);
                names
            } else {
                // Without OpenFOAM the names only shape files nobody runs.
                version::FoamVersion {
                    fork: version::Fork::Esi,
                    number: 1912,
                }
                .names()
            };
            me.case = Some(Case::new(case_params(cfd), names, work)?);
        }
        Ok(me)
    }

    fn versions(&self) -> Versions {
        Versions {
            program: env!("CARGO_PKG_VERSION").to_string(),
            openfoam: self
                .foam
                .as_ref()
                .map_or("none".to_string(), |i| i.version.tag()),
        }
    }

    /// The stages of this pipeline.
    fn stages(&self) -> Vec<FnStage<'_>> {
        let spec = self.spec;
        let flutter_inputs = json!({
            "wing": spec.wing, "modes": spec.modes, "damping": spec.damping, "aero": spec.aero,
            "flight": spec.flight, "morph": spec.morph, "flutter": spec.flutter,
        });
        let Some(cfd) = &spec.cfd else {
            return vec![
                FnStage::new("flutter", &[], flutter_inputs, move |ctx| {
                    self.flutter_analytical(ctx)
                })
                .with_check(files_exist),
                FnStage::new("report", &["flutter"], json!({}), move |ctx| {
                    self.report_analytical(ctx)
                })
                .with_check(files_exist),
            ];
        };
        let backend = self.backend.unwrap_or(cfd.backend);
        let mut stages = Vec::new();
        let mut forces_deps: Vec<&str> = Vec::new();
        if backend == AeroBackend::Openfoam {
            let geometry = json!({ "wing": cfd.wing });
            let mesh = json!({ "wing": cfd.wing, "final_semi_span": cfd.morph.final_semi_span, "mesh": cfd.mesh });
            let init = json!({ "flow": cfd.flow, "init_iterations": cfd.solver.init_iterations,
                               "parallel": cfd.parallel, "binary": cfd.solver.binary });
            let morph = json!({ "morph": { "final_semi_span": cfd.morph.final_semi_span, "duration": cfd.morph.duration },
                                "flow": cfd.flow, "solver": cfd.solver, "parallel": cfd.parallel });
            let settle = json!({ "settle": cfd.morph.settle, "solver": cfd.solver, "parallel": cfd.parallel });
            let with = with_templates;
            stages.push(FnStage::new("geometry", &[], geometry, move |ctx| {
                self.geometry(ctx)
            }));
            stages.push(with(
                FnStage::new("mesh", &["geometry"], mesh, move |ctx| self.mesh(ctx)),
                &[
                    "blockMeshDict",
                    "snappyHexMeshDict",
                    "surfaceFeatureExtractDict",
                    "surfaceFeaturesDict",
                ],
            ));
            stages.push(with(
                FnStage::new("init", &["mesh"], init, move |ctx| {
                    self.solve(ctx, FoamStage::Init)
                }),
                &[
                    "controlDict",
                    "fvSchemes",
                    "fvSolution",
                    "U",
                    "p",
                    "nut",
                    "nuTilda",
                    "turbulenceProperties",
                    "transportProperties",
                    "decomposeParDict",
                ],
            ));
            stages.push(with(
                FnStage::new("morph", &["init"], morph, move |ctx| {
                    self.solve(ctx, FoamStage::Morph)
                }),
                &[
                    "controlDict",
                    "fvSchemes",
                    "fvSolution",
                    "dynamicMeshDict",
                    "pointMotionU",
                ],
            ));
            stages.push(with(
                FnStage::new("settle", &["morph"], settle, move |ctx| {
                    self.solve(ctx, FoamStage::Settle)
                }),
                &["controlDict", "dynamicMeshDict"],
            ));
            forces_deps.push("settle");
        }
        let forces_inputs = match backend {
            AeroBackend::Openfoam => json!({ "backend": "openfoam" }),
            AeroBackend::Canned => {
                let rec = self.recording();
                json!({ "backend": "canned", "recording": rec, "content": recording_hash(&rec) })
            }
            AeroBackend::Stub => json!({ "backend": "stub", "wing": cfd.wing, "morph": cfd.morph,
                                         "flow": cfd.flow, "time_step": cfd.solver.time_step }),
        };
        stages.push(FnStage::new(
            "forces",
            &forces_deps,
            forces_inputs,
            move |ctx| self.forces(ctx, backend),
        ));
        let slopes_inputs =
            json!({ "wing": cfd.wing, "morph": cfd.morph, "flow": cfd.flow, "slopes": cfd.slopes });
        stages.push(FnStage::new(
            "slopes",
            &["forces"],
            slopes_inputs,
            move |ctx| self.slopes(ctx),
        ));
        stages.push(FnStage::new(
            "flutter",
            &["slopes"],
            flutter_inputs,
            move |ctx| self.flutter_cfd(ctx),
        ));
        stages.push(FnStage::new(
            "report",
            &["flutter", "slopes"],
            json!({}),
            move |ctx| self.report_cfd(ctx),
        ));
        stages
            .into_iter()
            .map(|s| s.with_check(files_exist))
            .collect()
    }

    fn engine<'s>(
        &self,
        stages: &'s [FnStage<'_>],
        opts: &Options,
    ) -> Result<Engine<'s>, PlanError> {
        let refs: Vec<&dyn Stage> = stages.iter().map(|s| s as &dyn Stage).collect();
        let mut engine = Engine::new(refs, &self.work, self.versions())?;
        engine.catch_signals = opts.catch_signals;
        if opts.progress {
            engine.supervision.progress = ProgressHub::auto();
        }
        Ok(engine)
    }

    /// Run the pipeline, explaining each stage decision on `out`.
    pub fn run(&self, opts: &Options, out: &mut dyn Write) -> Result<RunReport, PlanError> {
        let stages = self.stages();
        Ok(self.engine(&stages, opts)?.run(&opts.force, out)?)
    }

    /// The status of every stage.
    pub fn status(&self) -> Result<StatusReport, PlanError> {
        let stages = self.stages();
        Ok(self.engine(&stages, &Options::default())?.status()?)
    }

    fn results_dir(&self) -> PathBuf {
        self.work.join("results")
    }

    /// A path inside the work directory as recorded in the manifest: relative to the work
    /// directory, so a moved or copied work directory stays consistent.
    fn relative(&self, p: &Path) -> PathBuf {
        p.strip_prefix(&self.work)
            .map_or_else(|_| p.to_path_buf(), Path::to_path_buf)
    }

    /// The `files` entry of a stage's outputs: what must still exist for the stage to count
    /// as done (checked by [`files_exist`]).
    fn files(&self, paths: &[&PathBuf]) -> Value {
        json!(paths.iter().map(|p| self.relative(p)).collect::<Vec<_>>())
    }

    fn cfd(&self) -> &CfdSpec {
        self.spec
            .cfd
            .as_ref()
            .expect("CFD stages exist only for CFD specs")
    }

    fn case(&self) -> &Case {
        self.case
            .as_ref()
            .expect("CFD stages exist only for CFD specs")
    }

    /// The recording of the canned backend: the spec's `cfd.recording` (relative to the spec
    /// file's directory) or `<spec dir>/../openfoam_cases/<name>`.
    fn recording(&self) -> PathBuf {
        match self.spec.cfd.as_ref().and_then(|c| c.recording.clone()) {
            Some(p) if p.is_absolute() => p,
            Some(p) => self.spec_dir.join(p),
            None => self
                .spec_dir
                .join("..")
                .join("openfoam_cases")
                .join(&self.spec.name),
        }
    }

    /// What the report pages say about the run.
    fn run_info(&self) -> crate::report::pages::RunInfo<'_> {
        crate::report::pages::RunInfo {
            name: &self.spec.name,
            description: self.spec.description.as_deref(),
        }
    }

    // ---- analytical stages ------------------------------------------------------------

    fn flutter_analytical(&self, _ctx: &StageContext) -> Result<Outputs, StageError> {
        let t0 = std::time::Instant::now();
        let results = analysis::sweep(self.spec).map_err(failed)?;
        for w in results.iter().flat_map(|v| &v.warnings) {
            eprintln!("flutter: warning: {w}");
        }
        let seconds = t0.elapsed().as_secs_f64();
        let written = analysis::write(&self.results_dir(), self.spec, &results).map_err(failed)?;
        let rows = crate::results::summary::one_per_state(&analysis::summary_rows(&results));
        Ok(json!({
            "solve_seconds": seconds,
            "files": self.files(&[
                &written.summary_csv,
                &written.vg_csv,
                &written.summary_json,
                &written.f06,
            ]),
            "baseline": rows.iter().filter(|r| r.p == rows[0].p).map(|r| json!({"variant": r.variant, "flutter_speed_m_s": r.flutter_speed_m_s})).collect::<Vec<_>>(),
        }))
    }

    fn report_analytical(&self, _ctx: &StageContext) -> Result<Outputs, StageError> {
        let dir = self.results_dir();
        let rows: Vec<crate::results::SummaryRow> = read_csv(&dir.join("flutter_summary.csv"))?;
        let summary = crate::results::summary::one_per_state(&rows);
        let vg: Vec<crate::results::VgRow> = read_csv(&dir.join("vg.csv"))?;
        let path = crate::report::pages::analytical::write(&dir, self.run_info(), &summary, &vg)
            .map_err(failed)?;
        Ok(json!({ "files": self.files(&[&path]) }))
    }

    // ---- OpenFOAM stages ----------------------------------------------------------------

    fn geometry(&self, _ctx: &StageContext) -> Result<Outputs, StageError> {
        let g = &self.case().params.geometry;
        let surface = g.surface().map_err(failed)?;
        surface
            .check_closed()
            .map_err(|e| StageError::Failed(format!("wing surface is not closed: {e}")))?;
        let path = self.work.join("geometry").join("wing.stl");
        crate::atomic::write_str(&path, &surface.to_ascii_stl()).map_err(|source| {
            StageError::Io {
                path: path.clone(),
                source,
            }
        })?;
        Ok(
            json!({ "files": self.files(&[&path]), "triangles": surface.triangle_count(), "planform_area_m2": g.planform_area() }),
        )
    }

    fn mesh(&self, ctx: &StageContext) -> Result<Outputs, StageError> {
        let case = self.case();
        // A new mesh invalidates everything computed on the old one.
        remove_dir(&case.layout.root)?;
        case.prepare(FoamStage::Mesh).map_err(failed)?;
        let mut cells = None;
        for cmd in case.commands(FoamStage::Mesh) {
            let finished = ctx.run_job(&self.job(ctx, &cmd, None))?;
            if cmd.app == "checkMesh" {
                let log =
                    std::fs::read_to_string(&finished.log).map_err(|source| StageError::Io {
                        path: finished.log.clone(),
                        source,
                    })?;
                cells = Some(foamcase::check_mesh_log(&log).map_err(failed)?);
            }
        }
        Ok(
            json!({ "cells": cells, "files": self.files(&[&case.layout.steady.join("constant/polyMesh/faces")]) }),
        )
    }

    /// init, morph or settle: fresh start or resume from the latest complete time.
    fn solve(&self, ctx: &StageContext, stage: FoamStage) -> Result<Outputs, StageError> {
        let case = self.case();
        let cfd = self.cfd();
        let l = &case.layout;
        let (dir, fields, start, end) = match stage {
            FoamStage::Init => (
                &l.steady,
                STEADY_FIELDS,
                0.0,
                f64::from(cfd.solver.init_iterations),
            ),
            FoamStage::Morph => (&l.unsteady, MORPH_FIELDS, 0.0, cfd.morph.duration),
            FoamStage::Settle => (
                &l.unsteady,
                SETTLE_FIELDS,
                cfd.morph.duration,
                cfd.morph.duration + cfd.morph.settle,
            ),
            FoamStage::Mesh => unreachable!("the mesh stage has its own runner"),
        };
        // Resume only work that was interrupted (killed, cancelled, failed) with the very same
        // case parameters; a forced, stale or new stage starts afresh.
        let marker = l.root.join(format!(".{}.key", ctx.name));
        let key = key_of(&json!({ "stage": ctx.name, "params": case.params }));
        let interrupted = matches!(
            ctx.decision,
            Decision::Interrupted | Decision::Cancelled | Decision::Failed(_)
        );
        let resuming =
            interrupted && std::fs::read_to_string(&marker).is_ok_and(|k| k.trim() == key);
        if resuming {
            let grid = match stage {
                FoamStage::Init => f64::from(cfd.solver.init_iterations),
                _ => cfd.solver.write_interval,
            };
            let (from, dropped) =
                foamcase::rewind_to_write_grid(dir, fields, start, grid).map_err(failed)?;
            for d in dropped {
                eprintln!(
                    "{}: discarded {} (restarting from t = {from})",
                    ctx.name,
                    d.display()
                );
            }
        } else {
            match stage {
                FoamStage::Init => {
                    foamcase::remove_times_after(&l.steady, 0.0).map_err(failed)?;
                    remove_dir(&l.steady.join("postProcessing"))?;
                    remove_dir(&l.unsteady)?;
                }
                FoamStage::Morph => remove_dir(&l.unsteady)?,
                FoamStage::Settle => {
                    foamcase::remove_times_after(&l.unsteady, start).map_err(failed)?;
                }
                FoamStage::Mesh => {}
            }
            crate::atomic::write_str(&marker, &key).map_err(|source| StageError::Io {
                path: marker.clone(),
                source,
            })?;
        }
        case.prepare(stage).map_err(failed)?;
        let cmds = if resuming {
            case.resume_commands(stage).map_err(failed)?
        } else {
            case.commands(stage)
        };
        let mut last = None;
        for cmd in cmds {
            let is_solver = cmd.app == case.names.steady_solver.app
                || cmd.app == case.names.unsteady_solver.app;
            let f = ctx.run_job(&self.job(ctx, &cmd, is_solver.then_some((start, end))))?;
            if is_solver {
                last = f.last_time;
            }
        }
        let reached = foamcase::latest_complete_time(dir, fields)
            .map_err(failed)?
            .map(|(t, _)| t);
        let converged_early = stage == FoamStage::Init && reached.is_some_and(|t| t < end);
        match reached {
            Some(t) if t >= end - 1e-9 * end.max(1.0) || converged_early => {}
            other => {
                return Err(StageError::Failed(format!(
                    "{}: the solver ended at t = {} without reaching the end time {end} (last complete time {:?})",
                    ctx.name,
                    last.map_or("?".into(), |t| t.to_string()),
                    other
                )));
            }
        }
        let last = reached.and_then(|t| {
            foamcase::time_dirs(dir)
                .ok()?
                .into_iter()
                .find(|(x, _)| *x == t)
        });
        let files: Vec<PathBuf> = last.map(|(_, n)| dir.join(n)).into_iter().collect();
        Ok(
            json!({ "end_time": reached, "resumed": resuming, "files": self.files(&files.iter().collect::<Vec<_>>()) }),
        )
    }

    /// A supervised job for one OpenFOAM command, in the caller's environment plus what the
    /// installation needs.
    /// `span`: the simulated (start, end) times of a solver, for progress.
    fn job(
        &self,
        ctx: &StageContext,
        cmd: &crate::cfd::foam::FoamCommand,
        span: Option<(f64, f64)>,
    ) -> Job {
        let args: Vec<&str> = cmd.args.iter().map(String::as_str).collect();
        let mut job = Job::new(&cmd.app, &args, &cmd.cwd, &ctx.log_dir);
        job.env = std::env::vars().collect();
        if let Some(inst) = &self.foam {
            job.env.extend(inst.env.iter().cloned());
        }
        job = job
            .label(&format!("{}/{}", ctx.name, cmd.app))
            .mpi(cmd.ranks as usize);
        if let Some((start, end)) = span {
            job = job.start_time(start).end_time(end);
        }
        job
    }

    // ---- forces, slopes, coupling ----------------------------------------------------------

    fn forces(&self, _ctx: &StageContext, backend: AeroBackend) -> Result<Outputs, StageError> {
        let cfd = self.cfd();
        let case = self.case();
        let dir = match backend {
            AeroBackend::Openfoam => case.layout.unsteady.clone(),
            AeroBackend::Canned => {
                let dir = self.work.join("forces").join("canned");
                remove_dir(&dir)?;
                let replayed =
                    forces::canned::materialise(&dir, &self.recording()).map_err(failed)?;
                eprintln!(
                    "forces: replaying {} ({}, {})",
                    replayed.provenance_file.display(),
                    replayed.provenance.openfoam_version,
                    replayed.provenance.mesh
                );
                dir
            }
            AeroBackend::Stub => {
                let dir = self.work.join("forces").join("stub");
                remove_dir(&dir)?;
                let cfg = forces::stub::StubConfig {
                    rho: cfd.flow.density,
                    speed: cfd.flow.speed,
                    mean_chord: mean_chord(&case.params.geometry),
                    alpha_deg: cfd.wing.alpha_deg,
                    section_slope: crate::pipeline::model::THIN_AIRFOIL_SLOPE,
                    cd0: 0.01,
                    dt: cfd.solver.time_step,
                    t_end: cfd.morph.duration + cfd.morph.settle,
                    function_object: "forces".into(),
                };
                forces::stub::materialise(&dir, &case.params.schedule(), &cfg).map_err(failed)?;
                dir
            }
        };
        let history = forces::read_case(&dir, &ForceQuery::default()).map_err(failed)?;
        let warnings: Vec<String> = history.warnings.iter().map(|w| w.to_string()).collect();
        for w in &warnings {
            eprintln!("forces: warning: {w}");
        }
        Ok(json!({
            "case": self.relative(&dir), "rows": history.len(), "segments": history.segments.len(),
            "first_time": history.time.first(), "last_time": history.time.last(), "warnings": warnings,
        }))
    }

    fn slope_config(&self) -> SlopeConfig {
        let cfd = self.cfd();
        let case = self.case();
        SlopeConfig {
            rho: cfd.flow.density,
            speed: cfd.flow.speed,
            mean_chord: mean_chord(&case.params.geometry),
            schedule: case.params.schedule(),
            alpha_deg: cfd.wing.alpha_deg,
            lift_direction: [0.0, 0.0, 1.0],
            window_s: cfd.slopes.window.unwrap_or(0.02),
            eval: EvalTimes::Every(
                cfd.slopes
                    .evaluate_every
                    .unwrap_or(cfd.morph.duration / 16.0),
            ),
        }
    }

    fn slopes(&self, ctx: &StageContext) -> Result<Outputs, StageError> {
        let dir = self.work.join(upstream_path(ctx, "forces", "case")?);
        let history = forces::read_case(&dir, &ForceQuery::default()).map_err(failed)?;
        let derived = slopes::derive(&history, &self.slope_config(), None).map_err(failed)?;
        let results = self.results_dir();
        crate::results::write_csv(&results.join("forces.csv"), &derived.forces).map_err(failed)?;
        crate::results::write_csv(&results.join("slopes.csv"), &derived.slopes).map_err(failed)?;
        Ok(
            json!({ "files": self.files(&[&results.join("forces.csv"), &results.join("slopes.csv")]),
                   "evaluations": derived.slopes.len() }),
        )
    }

    fn flutter_cfd(&self, _ctx: &StageContext) -> Result<Outputs, StageError> {
        let results = self.results_dir();
        let slopes: Vec<crate::results::SlopeRow> = read_csv(&results.join("slopes.csv"))?;
        let case = self.case();
        let cfg = self.slope_config();
        let rows = analysis::flutter_vs_time(
            self.spec,
            &case.params.schedule(),
            cfg.rho,
            cfg.speed,
            cfg.mean_chord,
            &slopes,
        )
        .map_err(failed)?;
        let path = results.join("flutter_vs_time.csv");
        crate::results::write_csv(&path, &rows).map_err(failed)?;
        Ok(json!({ "files": self.files(&[&path]), "rows": rows.len() }))
    }

    fn report_cfd(&self, _ctx: &StageContext) -> Result<Outputs, StageError> {
        let dir = self.results_dir();
        let forces: Vec<crate::results::ForceRow> = read_csv(&dir.join("forces.csv"))?;
        let flutter: Vec<crate::results::FlutterTimeRow> =
            read_csv(&dir.join("flutter_vs_time.csv"))?;
        let path = crate::report::pages::cfd::write(
            &dir,
            self.run_info(),
            self.cfd().morph.duration,
            &forces,
            &flutter,
        )
        .map_err(failed)?;
        Ok(json!({ "files": self.files(&[&path]) }))
    }
}

/// The recorded `files` of a done stage still exist (else the stage reruns).
fn files_exist(outputs: &Outputs, work: &Path) -> Result<(), String> {
    let files = outputs
        .get("files")
        .and_then(Value::as_array)
        .into_iter()
        .flatten();
    for f in files.filter_map(Value::as_str) {
        if !work.join(f).exists() {
            return Err(format!("{f} is missing"));
        }
    }
    Ok(())
}

/// Add the named case templates (and the shared macros) to a stage's fingerprint.
fn with_templates<'s>(mut s: FnStage<'s>, names: &[&str]) -> FnStage<'s> {
    let templates = crate::cfd::foam::render::TEMPLATES.iter();
    for (n, t) in templates.filter(|(n, _)| *n == "_macros" || names.contains(n)) {
        s = s.with_template(n, t);
    }
    s
}

/// Mean chord of a linearly tapered wing, m.
fn mean_chord(g: &WingGeometry) -> f64 {
    0.5 * g.chord * (1.0 + g.taper)
}

/// The case parameters of a CFD spec.
pub fn case_params(cfd: &CfdSpec) -> CaseParams {
    let mut mesh = match cfd.mesh.preset {
        MeshPreset::Workstation => MeshParams::c1(),
        MeshPreset::Smoke => MeshParams::smoke(),
    };
    let m = &cfd.mesh;
    if let Some(v) = m.cell_size {
        mesh.cell_size = v;
    }
    if let Some(v) = m.surface_level {
        mesh.surface_level = v;
    }
    if let Some(v) = m.feature_level {
        mesh.feature_level = v;
    }
    if let Some(v) = m.box_level {
        mesh.box_level = v;
    }
    if let Some(v) = m.layers {
        mesh.layers = v;
    }
    let w = &cfd.wing;
    CaseParams {
        geometry: WingGeometry {
            naca: w.naca.clone(),
            chord: w.chord,
            span: w.semi_span,
            alpha_deg: w.alpha_deg,
            taper: w.taper.unwrap_or(1.0),
            sweep_deg: w.sweep_deg.unwrap_or(0.0),
            root_extension: 0.1 * w.chord / 0.6,
            chord_panels: w.chord_panels.unwrap_or(60),
            span_panels: w.span_panels.unwrap_or(30),
        },
        span_end: cfd.morph.final_semi_span,
        morph_time: cfd.morph.duration,
        settle_time: cfd.morph.settle,
        speed: cfd.flow.speed,
        density: cfd.flow.density,
        nu: cfd.flow.viscosity,
        mesh,
        steady_iterations: cfd.solver.init_iterations,
        delta_t: cfd.solver.time_step,
        write_interval: cfd.solver.write_interval,
        n_procs: cfd.parallel.as_ref().map_or(1, |p| p.np),
        log_forces: cfd.solver.log_forces,
        binary: cfd.solver.binary,
    }
}

/// Content hash of a recording directory (file names, sizes and bytes), so a changed
/// recording reruns the forces stage.
fn recording_hash(dir: &Path) -> Option<String> {
    let mut entries: BTreeMap<String, String> = BTreeMap::new();
    for e in walkdir::WalkDir::new(dir)
        .into_iter()
        .filter_map(Result::ok)
    {
        if e.file_type().is_file() {
            let rel = e
                .path()
                .strip_prefix(dir)
                .ok()?
                .to_string_lossy()
                .into_owned();
            let bytes = std::fs::read(e.path()).ok()?;
            entries.insert(rel, sha256_hex(&bytes));
        }
    }
    if entries.is_empty() {
        return None;
    }
    Some(key_of(&json!(entries)))
}

fn failed(e: impl std::fmt::Display) -> StageError {
    StageError::Failed(e.to_string())
}

fn remove_dir(dir: &Path) -> Result<(), StageError> {
    match std::fs::remove_dir_all(dir) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(StageError::Io {
            path: dir.to_path_buf(),
            source,
        }),
    }
}

/// A path recorded in an upstream stage's outputs.
fn upstream_path(ctx: &StageContext, stage: &str, key: &str) -> Result<PathBuf, StageError> {
    ctx.output(stage)
        .and_then(|o| o.get(key))
        .and_then(Value::as_str)
        .map(PathBuf::from)
        .ok_or_else(|| {
            StageError::Failed(format!(
                "stage `{stage}` recorded no `{key}`; run with --force {stage}"
            ))
        })
}

/// Read a CSV file written by an upstream stage.
fn read_csv<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, StageError> {
    crate::results::read_csv(path).map_err(failed)
}
