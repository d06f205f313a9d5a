//! The seam between an aerodynamic model and the p-k flutter solver.
//!
//! The solver ([`crate::physics::flutter`]) finds the roots p of one morph state's
//! Z(p) q̄ = [p²(A + ρM_a) + p(D + ρB_a(V, k)) + (E + ρK_a(V, k))] q̄ = 0,
//! with A, D, E the structural mass, damping and stiffness of the modal model and the
//! aerodynamic generalised forces written Q = −ρ(M_a q̈ + B_a q̇ + K_a q). It reaches the
//! aerodynamics only through [`Aerodynamics`], so another model (a doublet lattice, loads derived
//! from CFD) is one more implementation and no change to the solver. Strip theory
//! ([`super::StripTheory`], quasi-steady or Theodorsen) is the implementation today.
//!
//! What a new model must provide, in the generalised coordinates of the
//! [`crate::physics::structure::ModalModel`] (bending first, then torsion; every matrix n × n,
//! row-major, ρ-scaled, i.e. the term of the equation of motion itself):
//!
//! - [`Aerodynamics::add_mass`]: ρM_a, added once per state (it may not depend on V or k; a
//!   model without a separate apparent mass adds nothing);
//! - [`Aerodynamics::speed_operators`]: whatever depends on V only, built once per speed into the
//!   model's own [`Aerodynamics::AtSpeed`] (the solver keeps one and reuses its buffers);
//! - [`Aerodynamics::add_at_k`]: ρB_a(V, k) and ρK_a(V, k) added into the complex damping and
//!   stiffness, from that speed's operators at reduced frequency k = ωb/V. This is the hot path:
//!   it runs in every k iteration of every mode at every speed, so it should do no allocation
//!   and little more than one pass over the matrices;
//! - [`Aerodynamics::depends_on_k`]: whether the loads depend on k at all (if not, the solver
//!   skips the k iteration and solves each speed once);
//! - [`Aerodynamics::static_stiffness`]: K_s, the k = 0 aerodynamic stiffness per ρV², so that
//!   E + ρV²K_s is singular at static divergence;
//! - [`Aerodynamics::static_scale`] and [`Aerodynamics::static_speed`] (defaults: none) when the
//!   static loads depend on V other than through ρV² (a compressibility correction);
//! - [`Aerodynamics::semichord`]: the reference length b of the reduced frequency;
//! - [`Aerodynamics::lift_slope`]: the lift-curve slope, reported with the results.
//!
//! The loads are evaluated at a root p = σ + iω with k = |ω|b/V; at σ = 0 they must be the
//! harmonic loads of the model at that k (the flutter point is such a root). A tabulated model
//! (generalised forces Q(ik) of a doublet lattice, say) interpolates its table in k inside
//! [`Aerodynamics::add_at_k`].
//!
//! [`BuildAerodynamics`] builds a model from settings and a modal model, once per morph state,
//! so that the solver's entry points take the settings of any model.

use faer::c64;

use super::error::AeroError;
use crate::physics::structure::{Matrix, ModalModel};

/// The aerodynamic loads of one morph state as the p-k solver uses them (see the module
/// documentation for what an implementation must provide).
pub trait Aerodynamics {
    /// The operators at one speed, built by [`Self::speed_operators`] and evaluated at every k
    /// of that speed.
    type AtSpeed: Default;

    /// Reference semi-chord b of the reduced frequency k = ωb/V, m.
    fn semichord(&self) -> f64;

    /// Lift-curve slope the model uses, 1/rad (reported with the results).
    fn lift_slope(&self) -> f64;

    /// Whether the loads depend on the reduced frequency k.
    fn depends_on_k(&self) -> bool;

    /// m += ρM_a, the apparent mass (independent of V and k).
    fn add_mass(&self, rho: f64, m: &mut [f64]);

    /// The operators at speed V and density ρ, into `out` (its buffers are reused).
    fn speed_operators(&self, rho: f64, v: f64, out: &mut Self::AtSpeed);

    /// c += ρB_a(V, k), kk += ρK_a(V, k) from the operators of speed V.
    fn add_at_k(&self, at: &Self::AtSpeed, k: f64, c: &mut [c64], kk: &mut [c64]);

    /// K_s, the static (k = 0) aerodynamic stiffness per ρV²: E + ρV²K_s is singular at
    /// divergence.
    fn static_stiffness(&self) -> Matrix;

    /// The factor s(V) on K_s at speed V when the static loads depend on the speed other than
    /// through ρV² (compressibility): E + ρV²s(V)K_s is singular at divergence. Default 1.
    fn static_scale(&self, _v: f64) -> f64 {
        1.0
    }

    /// The divergence speed V with ρV²s(V) = ρV0², from the divergence speed V0 of K_s alone.
    /// Default V0 (s ≡ 1).
    fn static_speed(&self, v0: f64) -> f64 {
        v0
    }
}

/// Settings that build the [`Aerodynamics`] of a modal model (one model per morph state).
pub trait BuildAerodynamics {
    /// The model built.
    type Model: Aerodynamics;

    /// The model of this modal model.
    fn build(&self, modal: &ModalModel) -> Result<Self::Model, AeroError>;
}
