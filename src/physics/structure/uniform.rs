//! The uniform wing: one segment from root to tip (Goland's, Wright & Cooper's).

use serde::Serialize;

use super::beam::{Beam, Segment};
use super::error::{StructureError, positive};

/// A uniform wing (one segment), e.g. Goland's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UniformWing {
    /// Semi-span s, m.
    pub semi_span: f64,
    /// Chord c, m.
    pub chord: f64,
    /// Elastic axis x_f, m aft of the leading edge.
    pub x_f: f64,
    /// Mass per unit span, kg/m.
    pub mass_per_length: f64,
    /// Centre of mass, m aft of the leading edge.
    pub x_cg: f64,
    /// Pitch inertia about the elastic axis per unit span, kg·m.
    pub pitch_inertia: f64,
    /// Bending stiffness, N·m².
    pub ei: f64,
    /// Torsional stiffness, N·m².
    pub gj: f64,
}

impl UniformWing {
    /// Wright & Cooper's wing: mass `mass_per_area` (kg/m²) spread uniformly over the chord, so
    /// x_cg = c/2 and I_θ = m (c³/3 − c² x_f + c x_f²) per unit span (∫₀ᶜ m (x − x_f)² dx).
    pub fn from_mass_per_area(
        semi_span: f64,
        chord: f64,
        x_f: f64,
        mass_per_area: f64,
        ei: f64,
        gj: f64,
    ) -> Self {
        let c = chord;
        Self {
            semi_span,
            chord,
            x_f,
            mass_per_length: mass_per_area * c,
            x_cg: 0.5 * c,
            pitch_inertia: mass_per_area * (c.powi(3) / 3.0 - c * c * x_f + c * x_f * x_f),
            ei,
            gj,
        }
    }
}

/// The single-segment beam of a uniform wing.
pub fn uniform(w: &UniformWing) -> Result<Beam, StructureError> {
    positive("semi_span", w.semi_span)?;
    let beam = Beam {
        chord: w.chord,
        x_f: w.x_f,
        segments: vec![Segment {
            y0: 0.0,
            y1: w.semi_span,
            mass_per_length: w.mass_per_length,
            x_cg: w.x_cg,
            pitch_inertia: w.pitch_inertia,
            ei: w.ei,
            gj: w.gj,
        }],
    };
    beam.validate()?;
    Ok(beam)
}
