//! The spanwise beam: segments of constant properties per unit span tiling [0, span].

// Comparisons are written `!(x > 0.0)` on purpose so that NaN fails them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::Serialize;

use super::error::{StructureError, positive};

/// One spanwise segment with constant properties per unit span.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Segment {
    /// Inboard end, m from the root.
    pub y0: f64,
    /// Outboard end, m from the root.
    pub y1: f64,
    /// Mass per unit span, kg/m.
    pub mass_per_length: f64,
    /// Chordwise centre of mass, m aft of the leading edge.
    pub x_cg: f64,
    /// Pitch moment of inertia about the elastic axis per unit span, kg·m.
    pub pitch_inertia: f64,
    /// Bending stiffness EI, N·m².
    pub ei: f64,
    /// Torsional stiffness GJ, N·m².
    pub gj: f64,
}

/// A straight, untapered cantilever wing: chord, elastic axis and spanwise segments.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Beam {
    /// Chord c, m (constant along the span).
    pub chord: f64,
    /// Elastic (flexural) axis x_f, m aft of the leading edge.
    pub x_f: f64,
    /// Segments from root to tip, tiling [0, span] without gaps.
    pub segments: Vec<Segment>,
}

impl Beam {
    /// Semi-span (tip station), m.
    pub fn span(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.y1)
    }

    /// Total mass of the semi-span, kg.
    pub fn total_mass(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| s.mass_per_length * (s.y1 - s.y0))
            .sum()
    }

    /// Check positivity and that segments tile [0, span] contiguously.
    pub fn validate(&self) -> Result<(), StructureError> {
        positive("chord", self.chord)?;
        if !(self.x_f.is_finite() && self.x_f >= 0.0 && self.x_f <= self.chord) {
            return Err(StructureError::OutOfRange {
                name: "elastic axis x_f",
                value: self.x_f,
                range: "[0, chord]",
            });
        }
        if self.segments.is_empty() {
            return Err(StructureError::BadSegment {
                index: 0,
                reason: "the beam has no segments".into(),
            });
        }
        let mut y = 0.0;
        for (index, s) in self.segments.iter().enumerate() {
            let bad = |reason: String| StructureError::BadSegment { index, reason };
            if (s.y0 - y).abs() > 1e-12 * (1.0 + y.abs()) {
                return Err(bad(format!(
                    "starts at y = {} m, expected {} m (segments must be contiguous from the root)",
                    s.y0, y
                )));
            }
            if !(s.y1 > s.y0) || !s.y1.is_finite() {
                return Err(bad(format!("end y1 = {} must exceed start {}", s.y1, s.y0)));
            }
            for (name, v) in [
                ("mass_per_length", s.mass_per_length),
                ("pitch_inertia", s.pitch_inertia),
                ("ei", s.ei),
                ("gj", s.gj),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(format!("{name} must be positive and finite, got {v}")));
                }
            }
            if !s.x_cg.is_finite() {
                return Err(bad(format!("x_cg must be finite, got {}", s.x_cg)));
            }
            y = s.y1;
        }
        Ok(())
    }
}
