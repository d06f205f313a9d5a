//! Structural damping of the modal model: Rayleigh or modal viscous damping.

use serde::Serialize;

use super::matrix::Matrix;

/// Modal structural damping.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Damping {
    /// No structural damping.
    None,
    /// Rayleigh damping D = α A + β E.
    Proportional {
        /// Mass coefficient α, 1/s.
        mass: f64,
        /// Stiffness coefficient β, s.
        stiffness: f64,
    },
    /// Damping ratio per in-vacuo normal mode (ascending frequency; the last value repeats):
    /// D = A Φ diag(2 ζ_r ω_r) Φᵀ A with mass-normalised modes Φ.
    ModalRatio {
        /// Damping ratios ζ_r.
        ratios: Vec<f64>,
    },
    /// Structural damping g on every mode, as viscous ζ_r = g/2 at the natural frequency.
    Structural {
        /// Structural damping coefficient g.
        g: f64,
    },
}

impl Damping {
    /// The damping matrix D of mass A, stiffness E, natural frequencies ω and mass-normalised
    /// shapes Φ: zero, α A + β E, or the modal form with ζ_r (ratios) or ζ_r = g/2.
    pub fn matrix(&self, a: &Matrix, e: &Matrix, omega: &[f64], shapes: &Matrix) -> Matrix {
        match self {
            Damping::None => Matrix::zeros(a.n),
            Damping::Proportional { mass, stiffness } => a.scaled(*mass).add_scaled(*stiffness, e),
            Damping::ModalRatio { ratios } => modal_damping(a, omega, shapes, |r| {
                ratios.get(r).or(ratios.last()).copied().unwrap_or(0.0)
            }),
            Damping::Structural { g } => modal_damping(a, omega, shapes, |_| 0.5 * g),
        }
    }
}

// D = A Φ diag(2 ζ_r ω_r) Φᵀ A for mass-normalised Φ (modal viscous damping).
fn modal_damping(
    a: &Matrix,
    omega: &[f64],
    shapes: &Matrix,
    zeta: impl Fn(usize) -> f64,
) -> Matrix {
    let n = a.n;
    let mut diag = Matrix::zeros(n);
    for (r, &w) in omega.iter().enumerate() {
        *diag.at(r, r) = 2.0 * zeta(r) * w;
    }
    let aphi = a.mul(shapes);
    aphi.mul(&diag).mul(&aphi.transpose())
}
