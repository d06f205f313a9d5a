//! `modes` and `damping`: the assumed modes of the Rayleigh-Ritz model and modal damping.

use serde::{Deserialize, Serialize};

use super::check::Checks;
use super::wing::WingSpec;

/// Most bending (and most torsion) modes.
pub const MAX_MODES: usize = 12;

/// Assumed modes.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ModesSpec {
    /// Number of bending modes.
    pub bending: usize,
    /// Number of torsion modes.
    pub torsion: usize,
    /// Shape family.
    #[serde(default)]
    pub shapes: ModeShapes,
}

/// Families of assumed mode shapes.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ModeShapes {
    /// Wright & Cooper polynomials φ = (y/L)^(i+1), ψ = (y/L)^j.
    #[default]
    Polynomial,
    /// Clamped-free beam eigenfunctions (bending) and sines (torsion).
    Beam,
}

/// Modal structural damping.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// Viscous damping ratio ζ_s applied to every in-vacuo mode.
    pub ratio: f64,
}

impl ModesSpec {
    pub(super) fn check(&self, c: &mut Checks, wing: &WingSpec) {
        c.require(
            self.bending + self.torsion > 0,
            "modes",
            "expected at least one mode (bending + torsion ≥ 1)",
        );
        c.require(
            self.bending <= MAX_MODES && self.torsion <= MAX_MODES,
            "modes",
            format!("at most {MAX_MODES} bending and {MAX_MODES} torsion modes are supported"),
        );
        if let WingSpec::TypicalSection(_) = wing {
            c.require(
                self.bending == 1 && self.torsion == 1,
                "modes",
                "a typical section has exactly 1 plunge (bending) and 1 pitch (torsion) mode",
            );
        }
    }
}

impl DampingSpec {
    pub(super) fn check(&self, c: &mut Checks) {
        c.require(
            self.ratio.is_finite() && (0.0..1.0).contains(&self.ratio),
            "damping.ratio",
            format!("expected a damping ratio 0 ≤ ζ < 1, found {}", self.ratio),
        );
    }
}
