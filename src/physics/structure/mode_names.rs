//! Names of the in-vacuo modes from their shapes: "1B", "1T", "2B", … for the first bending,
//! first torsion, second bending mode.
//!
//! Each mode is classified by where its strain energy sits: U = φᵀEφ split into the part in
//! the bending coordinates (φ_Bᵀ E_BB φ_B) and the part in the torsion coordinates
//! (φ_Tᵀ E_TT φ_T); the larger one names the family. The strain energy is used rather than the
//! kinetic energy because the stiffness of every model here is uncoupled between bending and
//! torsion (E_BT = 0), whereas the mass couples them through the offset of the centre of mass,
//! so the split of φᵀEφ is exact. Within its family a mode's order is its rank by in-vacuo
//! frequency.
//!
//! The 2-DOF typical section follows the same rule with plunge h as its bending coordinate and
//! pitch α as its torsion coordinate: the plunge-dominated mode is "1B" (the h mode) and the
//! pitch-dominated one "1T" (the α mode). None of the models has chordwise (in-plane)
//! coordinates; [`Motion::Chordwise`] ("C") is the letter such a model would use.

use std::fmt;

use serde::Serialize;

use super::modal::ModalModel;

/// The family of motion that dominates a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// Out-of-plane bending (plunge for the typical section): "B".
    Bending,
    /// Torsion (pitch for the typical section): "T".
    Torsion,
    /// Chordwise (in-plane) bending: "C" (no model here has such coordinates).
    Chordwise,
}

impl Motion {
    /// The letter of the family in a mode name.
    pub fn letter(self) -> char {
        match self {
            Motion::Bending => 'B',
            Motion::Torsion => 'T',
            Motion::Chordwise => 'C',
        }
    }
}

/// A mode's name: its dominant family and its order (1-based) within that family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct ModeName {
    /// Dominant family.
    pub motion: Motion,
    /// 1 for the lowest-frequency mode of the family, 2 for the next, …
    pub order: usize,
}

impl fmt::Display for ModeName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.order, self.motion.letter())
    }
}

/// Strain energy of shape column `r` in coordinates `range`: Σ φ_i E_ij φ_j over i, j in range.
fn strain_energy(modal: &ModalModel, r: usize, range: std::ops::Range<usize>) -> f64 {
    let phi = |i: usize| modal.mode_shapes.get(i, r);
    range
        .clone()
        .flat_map(|i| range.clone().map(move |j| (i, j)))
        .map(|(i, j)| phi(i) * modal.stiffness.get(i, j) * phi(j))
        .sum()
}

/// Share of mode `r`'s strain energy in the bending coordinates: U_B/(U_B + U_T).
pub fn bending_share(modal: &ModalModel, r: usize) -> f64 {
    let nb = modal.n_bending;
    let u_b = strain_energy(modal, r, 0..nb);
    let u_t = strain_energy(modal, r, nb..nb + modal.n_torsion);
    u_b / (u_b + u_t)
}

/// The dominant family of mode `r`: bending if at least half its strain energy is in bending.
fn classify(modal: &ModalModel, r: usize) -> Motion {
    if bending_share(modal, r) >= 0.5 {
        Motion::Bending
    } else {
        Motion::Torsion
    }
}

/// The name of every in-vacuo mode, in the model's order (ascending frequency).
pub fn mode_names(modal: &ModalModel) -> Vec<ModeName> {
    let mut count = [0usize; 3];
    (0..modal.n())
        .map(|r| {
            let motion = classify(modal, r);
            let c = &mut count[motion as usize];
            *c += 1;
            ModeName { motion, order: *c }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::structure::{Damping, TypicalSection};

    fn names(modal: &ModalModel) -> Vec<String> {
        mode_names(modal).iter().map(ToString::to_string).collect()
    }

    #[test]
    fn typical_section_plunge_is_1b_and_pitch_is_1t() {
        // Hodges & Pierce: σ = ω_h/ω_θ = 0.4, so the plunge mode is the lower one.
        let hp = TypicalSection::hodges_pierce();
        let modal = hp.to_modal(&Damping::None).unwrap();
        assert_eq!(names(&modal), ["1B", "1T"]);
        // σ = 2: the pitch mode is now the lower one and keeps its name.
        let stiff = TypicalSection { sigma: 2.0, ..hp };
        let modal = stiff.to_modal(&Damping::None).unwrap();
        assert_eq!(names(&modal), ["1T", "1B"]);
        assert!(bending_share(&modal, 0) < 0.1 && bending_share(&modal, 1) > 0.9);
    }
}
