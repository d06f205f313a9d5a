//! The modal model: the discretised structure the flutter solver and the aerodynamics use.

use serde::Serialize;

use super::damping::Damping;
use super::error::StructureError;
use super::matrix::Matrix;
use super::normal_modes::normal_modes;

/// The discretised structure plus the spanwise integrals the strip aerodynamics needs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalModel {
    /// Number of bending coordinates (first in q).
    pub n_bending: usize,
    /// Number of torsion coordinates (after the bending ones).
    pub n_torsion: usize,
    /// Mass matrix A, from T = ½∬ m ż² dx dy.
    pub mass: Matrix,
    /// Structural damping D.
    pub damping: Matrix,
    /// Stiffness matrix E, from U = ½∫EI h''² dy + ½∫GJ θ'² dy.
    pub stiffness: Matrix,
    /// ∫ Φ Φᵀ dy (plunge-plunge), m.
    pub i_hh: Matrix,
    /// ∫ Φ Ψᵀ dy (plunge-pitch), m.
    pub i_ha: Matrix,
    /// ∫ Ψ Ψᵀ dy (pitch-pitch), m.
    pub i_aa: Matrix,
    /// Chord c, m.
    pub chord: f64,
    /// Elastic axis x_f, m aft of the leading edge.
    pub x_f: f64,
    /// Semi-span, m (the aspect ratio uses it).
    pub semi_span: f64,
    /// In-vacuo natural frequencies, rad/s, ascending.
    pub natural_frequencies: Vec<f64>,
    /// In-vacuo mode shapes in q (column r is mode r, mass-normalised).
    pub mode_shapes: Matrix,
}

impl ModalModel {
    /// Number of generalised coordinates.
    pub fn n(&self) -> usize {
        self.mass.n
    }
    /// Semi-chord b = c/2, m.
    pub fn semichord(&self) -> f64 {
        0.5 * self.chord
    }
    /// Elastic axis position aft of mid-chord in semi-chords: a = x_f/b − 1.
    pub fn ea_position(&self) -> f64 {
        self.x_f / self.semichord() - 1.0
    }
}

/// The discretised structure before its normal modes are known: what the Rayleigh-Ritz
/// assembly and the typical section produce.
pub(super) struct Discretised {
    /// Number of bending coordinates.
    pub n_bending: usize,
    /// Number of torsion coordinates.
    pub n_torsion: usize,
    /// Mass matrix A.
    pub mass: Matrix,
    /// Stiffness matrix E.
    pub stiffness: Matrix,
    /// ∫ΦΦᵀ dy, ∫ΦΨᵀ dy, ∫ΨΨᵀ dy.
    pub integrals: [Matrix; 3],
    /// Chord c, m.
    pub chord: f64,
    /// Elastic axis x_f, m aft of the leading edge.
    pub x_f: f64,
    /// Semi-span, m.
    pub semi_span: f64,
}

impl Discretised {
    /// The modal model: natural frequencies and mass-normalised shapes of E x = ω² A x, and
    /// the damping matrix D built from them.
    pub fn into_modal(self, damping: &Damping) -> Result<ModalModel, StructureError> {
        let (omega, shapes) = normal_modes(&self.mass, &self.stiffness)?;
        let d = damping.matrix(&self.mass, &self.stiffness, &omega, &shapes);
        let [i_hh, i_ha, i_aa] = self.integrals;
        Ok(ModalModel {
            n_bending: self.n_bending,
            n_torsion: self.n_torsion,
            mass: self.mass,
            damping: d,
            stiffness: self.stiffness,
            i_hh,
            i_ha,
            i_aa,
            chord: self.chord,
            x_f: self.x_f,
            semi_span: self.semi_span,
            natural_frequencies: omega,
            mode_shapes: shapes,
        })
    }
}
