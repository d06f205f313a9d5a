//! The stub's model: the quasi-steady lift coefficient of the growing wing, its Wagner lag,
//! and the pressure and viscous parts of the force and moment of one row.

use super::StubConfig;
use crate::physics::aero::{JONES_TERMS, aspect_ratio, lifting_line_slope};
use crate::physics::morph::MorphSchedule;

/// Quasi-steady C_qs(t) = a(AR(t))·α.
pub fn quasi_steady_cl(schedule: &MorphSchedule, cfg: &StubConfig, t: f64) -> f64 {
    let ar = aspect_ratio(schedule.span(t), cfg.mean_chord);
    lifting_line_slope(cfg.section_slope, ar)
        * cfg.alpha_deg.to_radians()
        * discretisation_factor(cfg.mesh_refinement)
}

/// The stub's modelled discretisation error: the relative lift error of the unrefined mesh
/// against the mesh-converged limit is k/(1 − k) with k = [`STUB_MESH_ERROR`].
pub const STUB_MESH_ERROR: f64 = 0.05;

/// The lift of a mesh refined by f (cell sizes h = h₁/f) relative to the unrefined mesh's:
/// 1 − k(1 − f⁻²), exactly second order in h, 1 at f = 1 (the stub's lift as it always was),
/// 1 − k in the limit of an infinitely fine mesh.
pub fn discretisation_factor(f: f64) -> f64 {
    1.0 - STUB_MESH_ERROR * (1.0 - f.powi(-2))
}

/// C_L on the increasing `times` (from the steady state at `times[0]`): Duhamel integral of
/// Wagner's function, exact for C_qs piecewise linear between samples:
/// y_k ← y_k e^(−λ_k Δt) + A_k (ΔC/(λ_k Δt))(1 − e^(−λ_k Δt)), λ_k = 2U b_k/c̄, C_L = C_qs − Σ y_k.
pub fn lift_coefficient_history(
    schedule: &MorphSchedule,
    cfg: &StubConfig,
    times: &[f64],
) -> Vec<f64> {
    let mut out = Vec::with_capacity(times.len());
    let mut y = [0.0f64; 2];
    let mut prev: Option<(f64, f64)> = None;
    for &t in times {
        let c = quasi_steady_cl(schedule, cfg, t);
        if let Some((tp, cp)) = prev {
            let dt = t - tp;
            for (k, &(a, b)) in JONES_TERMS.iter().enumerate() {
                let lam = 2.0 * cfg.speed * b / cfg.mean_chord;
                let x = lam * dt;
                let decay = (-x).exp();
                let gain = if x > 1e-12 { (1.0 - decay) / x } else { 1.0 };
                y[k] = y[k] * decay + a * (c - cp) * gain;
            }
        }
        prev = Some((t, c));
        out.push(c - y[0] - y[1]);
    }
    out
}

/// Force (N) and moment (N·m) parts of one row: ([pressure, viscous] force, same for moment).
pub(super) fn row_parts(
    schedule: &MorphSchedule,
    cfg: &StubConfig,
    t: f64,
    cl: f64,
) -> [[f64; 3]; 4] {
    let q = 0.5 * cfg.rho * cfg.speed * cfg.speed;
    let s = schedule.span(t);
    let area = s * cfg.mean_chord;
    let ar = aspect_ratio(s, cfg.mean_chord);
    let induced = cl * cl / (std::f64::consts::PI * ar);
    let fp = [q * area * induced, 0.0, q * area * cl];
    let fv = [q * area * cfg.cd0, 0.0, 0.0];
    let r = [
        0.25 * cfg.mean_chord,
        4.0 * s / (3.0 * std::f64::consts::PI),
        0.0,
    ];
    [fp, fv, cross(r, fp), cross(r, fv)]
}

/// r × F.
fn cross(r: [f64; 3], f: [f64; 3]) -> [f64; 3] {
    [
        r[1] * f[2] - r[2] * f[1],
        r[2] * f[0] - r[0] * f[2],
        r[0] * f[1] - r[1] * f[0],
    ]
}
