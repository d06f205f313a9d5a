//! `stub` aero backend: a synthetic but physically sensible force history of the morphing
//! wing, written as OpenFOAM v1912 `force.dat`/`moment.dat` (morph run in `0/`, settle run in
//! `<T>/`, i.e. a restart split at the morph end), so the real parser and stitcher read it.
//!
//! Model (semi-span S(t) from the morph schedule, mean chord c̄, full-wing aspect ratio
//! AR = (2S)²/(2S c̄) = 2S/c̄ of the mirrored half model):
//! * quasi-steady lift coefficient from Prandtl's lifting line (elliptic loading):
//!   C_qs(t) = a(AR(t))·α, a = a₀/(1 + a₀/(π AR));
//! * unsteady lag by Duhamel superposition of Wagner's indicial function (Jones' fit)
//!   φ(s) = 1 − 0.165 e^(−0.0455 s) − 0.335 e^(−0.3 s), s = 2Ut/c̄ (semi-chords travelled):
//!   C_L(t) = C_qs(0) + ∫ φ(s(t) − s(τ)) dC_qs/dτ dτ, starting from the steady state at S0.
//!   The lift therefore lags the growing aspect ratio during the morph and keeps growing after
//!   the stop until C_L → a(AR(T))·α;
//! * forces: lift L = C_L q A(t) on z (pressure part), drag D = q A (C_D0 + C_L²/(π AR)) on x
//!   (viscous part C_D0, pressure part induced), q = ½ρU², A(t) = S(t)c̄;
//! * moments about (0, 0, 0): M = r × F with r = (c̄/4, 4S/(3π), 0) (quarter chord, centroid
//!   of the elliptic span loading).
//!
//! [`Stub`] computes that history in memory and reads it back through the parser;
//! [`materialise`] writes the same files into a case directory.

mod files;
mod model;

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::read::read_output;
use super::source::{ForceSource, Origin, SourcedHistory, SteadyForce};
use super::tree::Memory;
use super::{ForceError, ForceQuery};
use crate::physics::morph::MorphSchedule;

pub use model::{
    STUB_MESH_ERROR, discretisation_factor, lift_coefficient_history, quasi_steady_cl,
};

/// Inputs of the stub backend.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StubConfig {
    /// Air density ρ, kg/m³.
    pub rho: f64,
    /// Free-stream speed U, m/s.
    pub speed: f64,
    /// Mean chord c̄, m.
    pub mean_chord: f64,
    /// Angle of attack α, degrees.
    pub alpha_deg: f64,
    /// Section lift-curve slope a₀, 1/rad (thin airfoil: 2π).
    pub section_slope: f64,
    /// Zero-lift drag coefficient C_D0, -.
    pub cd0: f64,
    /// Output time step, s.
    pub dt: f64,
    /// End of the settle run, s (> morph duration).
    pub t_end: f64,
    /// Function-object name (`postProcessing/<name>`).
    pub function_object: String,
    /// The mesh refinement factor f of `cfd.mesh.refinement` (1 unrefined): the stub has no
    /// mesh, but models a second-order discretisation error so that a mesh study on it has
    /// something to converge (see [`model::discretisation_factor`]). Absent at 1.
    #[serde(skip_serializing_if = "is_one")]
    pub mesh_refinement: f64,
}

fn is_one(v: &f64) -> bool {
    *v == 1.0
}

impl StubConfig {
    /// The paper's CFD case (NACA 0012, chord 0.6 m, 1.5 → 2.0 m in 0.8 s) at 20 m/s and 4°:
    /// ρ = 1.225, c̄ = 0.6 m, a₀ = 2π, C_D0 = 0.01, 1 ms steps to 2.8 s.
    pub fn paper_case() -> Self {
        StubConfig {
            rho: 1.225,
            speed: 20.0,
            mean_chord: 0.6,
            alpha_deg: 4.0,
            section_slope: 2.0 * std::f64::consts::PI,
            cd0: 0.01,
            dt: 1e-3,
            t_end: 2.8,
            function_object: "forces".into(),
            mesh_refinement: 1.0,
        }
    }
}

/// What [`materialise`] wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StubOutput {
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Rows per segment (morph, settle).
    pub rows: [usize; 2],
}

fn check(schedule: &MorphSchedule, cfg: &StubConfig) -> Result<(), ForceError> {
    let bad = |what: &str, v: f64| {
        Err(ForceError::Input(format!(
            "stub backend: invalid {what} {v}; expected a finite value > 0"
        )))
    };
    for (what, v) in [
        ("rho (kg/m^3)", cfg.rho),
        ("speed (m/s)", cfg.speed),
        ("mean chord (m)", cfg.mean_chord),
        ("section slope (1/rad)", cfg.section_slope),
        ("dt (s)", cfg.dt),
        ("morph duration (s)", schedule.duration),
        ("initial semi-span (m)", schedule.span0),
        ("final semi-span (m)", schedule.span1),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return bad(what, v);
        }
    }
    if !(cfg.t_end.is_finite() && cfg.t_end > schedule.duration) {
        return Err(ForceError::Input(format!(
            "stub backend: t_end {} s must be after the morph end {} s",
            cfg.t_end, schedule.duration
        )));
    }
    if !cfg.alpha_deg.is_finite() || !cfg.cd0.is_finite() {
        return Err(ForceError::Input(
            "stub backend: alpha and cd0 must be finite".into(),
        ));
    }
    if cfg.function_object.is_empty() || cfg.function_object.contains(['/', '\\']) {
        return Err(ForceError::Input(format!(
            "stub backend: function object name `{}` must be a plain directory name",
            cfg.function_object
        )));
    }
    Ok(())
}

/// The synthetic history as v1912 files.
struct Rendered {
    /// (path relative to the case directory, text), in writing order.
    files: Vec<(PathBuf, String)>,
    /// Rows per segment (morph, settle).
    rows: [usize; 2],
}

/// The synthetic history as v1912 files, relative to the case directory:
/// `postProcessing/<fo>/0/{force,moment}.dat` (0 < t ≤ T) and `.../<T>/{force,moment}.dat`
/// (T < t ≤ t_end).
fn render(schedule: &MorphSchedule, cfg: &StubConfig) -> Result<Rendered, ForceError> {
    check(schedule, cfg)?;
    let n = (cfg.t_end / cfg.dt).round() as usize;
    // Steady state at t = 0 (the converged steady run), then the output times.
    let times: Vec<f64> = (0..=n).map(|i| i as f64 * cfg.dt).collect();
    let cl = lift_coefficient_history(schedule, cfg, &times);
    let fo = Path::new("postProcessing").join(&cfg.function_object);
    let split = times.partition_point(|&t| t <= schedule.duration + 1e-12 * schedule.duration);
    let segments = [(0.0, 1, split), (times[split - 1], split, times.len())];
    let mut out = Vec::new();
    let mut rows = [0; 2];
    for (k, &(start, lo, hi)) in segments.iter().enumerate() {
        let dir = fo.join(files::time_name(start));
        for (name, moment) in [("force.dat", false), ("moment.dat", true)] {
            let text = files::segment_text(schedule, cfg, &times, &cl, lo..hi, moment);
            out.push((dir.join(name), text));
        }
        rows[k] = hi - lo;
    }
    Ok(Rendered { files: out, rows })
}

/// Synthesise the history and write `case_dir/postProcessing/<fo>/0/{force,moment}.dat`
/// (0 < t ≤ T) and `.../<T>/{force,moment}.dat` (T < t ≤ t_end), v1912 layout, precision 8.
pub fn materialise(
    case_dir: &Path,
    schedule: &MorphSchedule,
    cfg: &StubConfig,
) -> Result<StubOutput, ForceError> {
    let rendered = render(schedule, cfg)?;
    let mut files = Vec::new();
    for (rel, text) in rendered.files {
        let path = case_dir.join(rel);
        crate::atomic::write(&path, text.as_bytes()).map_err(|source| ForceError::Write {
            path: path.clone(),
            source,
        })?;
        files.push(path);
    }
    Ok(StubOutput {
        files,
        rows: rendered.rows,
    })
}

/// The synthetic stub as a force source: the history of [`materialise`]'s files, computed
/// and parsed in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Stub {
    /// The morph the history is computed for.
    pub schedule: MorphSchedule,
    /// The stub's inputs.
    pub config: StubConfig,
}

impl ForceSource for Stub {
    fn read(&self, query: &ForceQuery) -> Result<SourcedHistory, ForceError> {
        let mut tree = Memory::default();
        for (rel, text) in render(&self.schedule, &self.config)?.files {
            tree.insert(rel, text.into_bytes());
        }
        // The steady state at t = 0 (the quasi-steady lift of the initial span).
        let c0 = model::quasi_steady_cl(&self.schedule, &self.config, 0.0);
        let [fp, fv, ..] = model::row_parts(&self.schedule, &self.config, 0.0, c0);
        let steady = Some(SteadyForce {
            force: [fp[0] + fv[0], fp[1] + fv[1], fp[2] + fv[2]],
            iteration: 0.0,
        });
        Ok(SourcedHistory {
            history: read_output(&tree, Path::new("postProcessing"), query)?,
            steady,
            origin: Origin::Stub {
                config: self.config.clone(),
                schedule: self.schedule,
            },
        })
    }
}
