//! The 2-DOF typical section (Hodges & Pierce) as a modal model for the same p-k solver.

use serde::Serialize;

use super::damping::Damping;
use super::error::{StructureError, positive};
use super::matrix::Matrix;
use super::modal::{Discretised, ModalModel};

/// The 2-DOF typical section (Hodges & Pierce, ch. 5) in dimensional form, so it goes through
/// the same p-k code: plunge h (down) and pitch θ (nose up) about the elastic axis at a·b aft of
/// mid-chord; m = μπρb², S_θ = m b x_θ, I_θ = m b² r², k_h = m ω_h², k_θ = I_θ ω_θ², σ = ω_h/ω_θ.
/// Use the same `density` in the flight condition; speeds then scale with b ω_θ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TypicalSection {
    /// Elastic axis aft of mid-chord, semi-chords.
    pub a: f64,
    /// Centre of mass aft of the elastic axis, semi-chords.
    pub x_theta: f64,
    /// Mass ratio μ = m/(πρb²).
    pub mu: f64,
    /// Squared radius of gyration about the elastic axis, r² (semi-chords²).
    pub r2: f64,
    /// Frequency ratio σ = ω_h/ω_θ.
    pub sigma: f64,
    /// Semi-chord b, m.
    pub semichord: f64,
    /// Uncoupled pitch frequency ω_θ, rad/s.
    pub omega_theta: f64,
    /// Air density the mass ratio refers to, kg/m³.
    pub density: f64,
}

impl TypicalSection {
    /// Hodges & Pierce's example: a = −1/5, x_θ = 1/10, μ = 20, r² = 6/25, σ = 2/5, with b = 1 m,
    /// ω_θ = 1 rad/s, ρ = 1 kg/m³ so that speeds are V/(b ω_θ).
    pub fn hodges_pierce() -> Self {
        Self {
            a: -0.2,
            x_theta: 0.1,
            mu: 20.0,
            r2: 6.0 / 25.0,
            sigma: 0.4,
            semichord: 1.0,
            omega_theta: 1.0,
            density: 1.0,
        }
    }

    /// The modal model (q = [h, θ], unit span).
    pub fn to_modal(&self, damping: &Damping) -> Result<ModalModel, StructureError> {
        let b = positive("semichord", self.semichord)?;
        let mu = positive("mu", self.mu)?;
        let r2 = positive("r2", self.r2)?;
        let sigma = positive("sigma", self.sigma)?;
        let wt = positive("omega_theta", self.omega_theta)?;
        let rho = positive("density", self.density)?;
        if !(self.a > -1.0 && self.a < 1.0) {
            return Err(StructureError::OutOfRange {
                name: "a",
                value: self.a,
                range: "(-1, 1)",
            });
        }
        // A = [[m, S_θ], [S_θ, I_θ]], E = diag(m ω_h², I_θ ω_θ²) with m = μπρb², ω_h = σ ω_θ.
        let m = mu * std::f64::consts::PI * rho * b * b;
        let mut a = Matrix::zeros(2);
        *a.at(0, 0) = m;
        *a.at(0, 1) = m * b * self.x_theta;
        *a.at(1, 0) = m * b * self.x_theta;
        *a.at(1, 1) = m * b * b * r2;
        let mut e = Matrix::zeros(2);
        *e.at(0, 0) = m * (sigma * wt).powi(2);
        *e.at(1, 1) = m * b * b * r2 * wt * wt;
        let mut i_hh = Matrix::zeros(2);
        *i_hh.at(0, 0) = 1.0;
        let mut i_ha = Matrix::zeros(2);
        *i_ha.at(0, 1) = 1.0;
        let mut i_aa = Matrix::zeros(2);
        *i_aa.at(1, 1) = 1.0;
        Discretised {
            n_bending: 1,
            n_torsion: 1,
            mass: a,
            stiffness: e,
            integrals: [i_hh, i_ha, i_aa],
            chord: 2.0 * b,
            x_f: (1.0 + self.a) * b,
            semi_span: 1.0,
        }
        .into_modal(damping)
    }
}
