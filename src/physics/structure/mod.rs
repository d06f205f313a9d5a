//! Structural model of the wing: a spanwise beam with piecewise-constant properties and its
//! Rayleigh-Ritz discretisation (paper eq. 2-4), plus the 2-DOF typical section.
//!
//! Coordinates (Wright & Cooper, paper Fig. 1): x chordwise aft of the leading edge, y spanwise
//! from the root, z positive down. The displacement of a point is
//! z(x, y, t) = Σ φ_i(y) q_i(t) + (x − x_f) Σ ψ_j(y) q_{nb+j}(t), so the plunge of the elastic
//! axis is h = Σ φ_i q_i (down positive) and the pitch θ = Σ ψ_j q_j is nose up positive.
//! Generalised coordinates are ordered bending first, then torsion.
//!
//! From inputs to the modal model:
//!
//! - a wing gives a [`Beam`] of [`Segment`]s: [`uniform`] (one segment, `uniform.rs`) or
//!   [`telescopic`] (three sections whose stiffness ratios come from the [`BoxSection`],
//!   `telescopic.rs`, `box_section.rs`), checked in `beam.rs`;
//! - [`assemble`] (`assembly.rs`) integrates the beam with the assumed modes (`mode_shapes.rs`)
//!   by Gauss-Legendre quadrature (`quadrature.rs`) into the mass and stiffness [`Matrix`]
//!   (`matrix.rs`) and the spanwise integrals of the strip aerodynamics;
//! - [`normal_modes`] (`normal_modes.rs`, through a Cholesky factor) and the [`Damping`]
//!   (`damping.rs`) complete the [`ModalModel`] (`modal.rs`) the flutter solver takes;
//! - [`mode_names`] (`mode_names.rs`) names the in-vacuo modes "1B", "1T", … from where their
//!   strain energy sits;
//! - the [`TypicalSection`] (`typical_section.rs`) gives a 2-DOF modal model directly.
//!
//! Every input error is a [`StructureError`] (`error.rs`).

mod assembly;
mod beam;
mod box_section;
mod damping;
mod error;
mod matrix;
mod modal;
mod mode_names;
mod mode_shapes;
mod normal_modes;
mod quadrature;
mod telescopic;
mod typical_section;
mod uniform;

pub use assembly::assemble;
pub use beam::{Beam, Segment};
pub use box_section::{BoxProperties, BoxSection};
pub use damping::Damping;
pub use error::StructureError;
pub use matrix::Matrix;
pub use modal::ModalModel;
pub use mode_names::{ModeName, Motion, bending_share, mode_names};
pub use mode_shapes::{ModeFamily, ModeSet, clamped_free_root};
pub use normal_modes::normal_modes;
pub use quadrature::gauss_legendre;
pub use telescopic::{
    ChordwiseMass, TelescopicStiffness, TelescopicWing, section_ii_mass, telescopic,
};
pub use typical_section::TypicalSection;
pub use uniform::{UniformWing, uniform};
