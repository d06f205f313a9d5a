//! The telescopic (span-morphing) wing: three spar sections whose lengths follow the span
//! extension p, their stiffnesses from the box section and their masses from eq. 10.

use serde::Serialize;

use super::beam::{Beam, Segment};
use super::box_section::BoxSection;
use super::error::{StructureError, positive};

/// How the combined (section II) stiffnesses of the telescopic spar are given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum TelescopicStiffness {
    /// EI_c and GJ_c given directly (Table 1: 80 000 and 6 570.8 N·m²).
    Direct {
        /// EI of section II, N·m².
        ei: f64,
        /// GJ of section II, N·m².
        gj: f64,
    },
    /// From the material: EI_c = E·I_c (eq. 7/8), GJ_c = G·J_c (Bredt-Batho).
    Material {
        /// Young's modulus E, Pa.
        youngs_modulus: f64,
        /// Shear modulus G, Pa.
        shear_modulus: f64,
    },
}

/// Chordwise mass distribution of the telescopic wing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum ChordwiseMass {
    /// Mass spread uniformly over the chord: x_cg = c/2, I_θ = m (c²/3 − c x_f + x_f²).
    UniformChord,
    /// Centre of mass and radius of gyration about the elastic axis given: I_θ = m r².
    Explicit {
        /// Centre of mass, m aft of the leading edge.
        x_cg: f64,
        /// Radius of gyration about the elastic axis, m.
        radius_of_gyration: f64,
    },
}

impl ChordwiseMass {
    // (x_cg, I_θ) for mass per length m: the first and second moments ∫ m(x)(x − x_f)^k dx.
    fn moments(&self, m: f64, chord: f64, x_f: f64) -> (f64, f64) {
        match *self {
            ChordwiseMass::UniformChord => (
                0.5 * chord,
                m * (chord * chord / 3.0 - chord * x_f + x_f * x_f),
            ),
            ChordwiseMass::Explicit {
                x_cg,
                radius_of_gyration,
            } => (x_cg, m * radius_of_gyration * radius_of_gyration),
        }
    }
}

/// The telescopic (span-morphing) wing of paper section 3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TelescopicWing {
    /// Baseline semi-span S, m (the paper does not state it).
    pub semi_span: f64,
    /// Chord c, m (Table: 0.3 m).
    pub chord: f64,
    /// Elastic axis, m aft of the leading edge (paper: 0.25 c).
    pub x_f: f64,
    /// Box spar geometry (Table 1).
    pub box_section: BoxSection,
    /// Section II stiffnesses, direct or from the material.
    pub stiffness: TelescopicStiffness,
    /// Baseline mass per length M_B, kg/m (Table 1: 17.65).
    pub mass_baseline: f64,
    /// m_I / M_B (paper: 0.5).
    pub mass_fraction_outer: f64,
    /// m_III / M_B (paper: 0.5).
    pub mass_fraction_inner: f64,
    /// Chordwise mass distribution (default uniform over the chord).
    pub chordwise: ChordwiseMass,
}

impl TelescopicWing {
    /// Table 1 with the paper's defaults (E = 200 GPa, G = 5 GPa, b = 200 mm, d = 30 mm,
    /// t = 3.8 mm, EI = 80 000 N·m², GJ = 6 570.8 N·m², M_B = 17.65 kg/m, chord 0.3 m,
    /// elastic axis 0.25 c, m_I = m_III = 0.5 M_B, mass uniform over the chord).
    pub fn table1(semi_span: f64) -> Self {
        Self {
            semi_span,
            chord: 0.3,
            x_f: 0.25 * 0.3,
            box_section: BoxSection {
                breadth: 0.2,
                depth: 0.03,
                thickness: 0.0038,
            },
            stiffness: TelescopicStiffness::Direct {
                ei: 80_000.0,
                gj: 6_570.8,
            },
            mass_baseline: 17.65,
            mass_fraction_outer: 0.5,
            mass_fraction_inner: 0.5,
            chordwise: ChordwiseMass::UniformChord,
        }
    }

    /// Mass per length of sections I, II, III at extension p (eq. 10): m_I = f_I M_B,
    /// m_III = f_III M_B and m_II from m_I pS + m_II (1 − p)S + m_III pS = M_B S, so that
    /// m_II = M_B (1 − (f_I + f_III) p)/(1 − p) (= M_B for the paper's f_I = f_III = 0.5).
    pub fn section_masses(&self, p: f64) -> Result<[f64; 3], StructureError> {
        check_extension(p)?;
        let mb = positive("mass_baseline", self.mass_baseline)?;
        let fo = positive("mass_fraction_outer", self.mass_fraction_outer)?;
        let fi = positive("mass_fraction_inner", self.mass_fraction_inner)?;
        let m2 = section_ii_mass(mb, fo, fi, p);
        if m2 <= 0.0 {
            return Err(StructureError::OutOfRange {
                name: "extension p (section II mass would be non-positive)",
                value: p,
                range: "p < 1/(f_I + f_III)",
            });
        }
        Ok([fo * mb, m2, fi * mb])
    }

    /// EI and GJ of section II.
    pub fn combined_stiffness(&self) -> Result<(f64, f64), StructureError> {
        let props = self.box_section.properties()?;
        let (ei, gj) = match self.stiffness {
            TelescopicStiffness::Direct { ei, gj } => (ei, gj),
            TelescopicStiffness::Material {
                youngs_modulus,
                shear_modulus,
            } => (
                positive("youngs_modulus", youngs_modulus)? * props.i_combined,
                positive("shear_modulus", shear_modulus)? * props.j_combined,
            ),
        };
        Ok((positive("EI", ei)?, positive("GJ", gj)?))
    }
}

/// Section II mass per length at extension p (eq. 10): m_II = M_B (1 − (f_I + f_III) p)/(1 − p);
/// section II has mass only while it is positive.
pub fn section_ii_mass(mass_baseline: f64, f_outer: f64, f_inner: f64, p: f64) -> f64 {
    mass_baseline * (1.0 - (f_outer + f_inner) * p) / (1.0 - p)
}

// The span extension p must lie in [0, 1).
fn check_extension(p: f64) -> Result<(), StructureError> {
    if p.is_finite() && (0.0..1.0).contains(&p) {
        Ok(())
    } else {
        Err(StructureError::OutOfRange {
            name: "span extension p",
            value: p,
            range: "[0, 1)",
        })
    }
}

/// The beam of the telescopic wing at extension p (paper section 3): section I [0, pS] outer box
/// only, section II [pS, S] both boxes, section III [S, (1 + p)S] inner box only. Sections of
/// zero length (p = 0) are omitted.
pub fn telescopic(w: &TelescopicWing, p: f64) -> Result<Beam, StructureError> {
    check_extension(p)?;
    let s = positive("semi_span", w.semi_span)?;
    let (ei_c, gj_c) = w.combined_stiffness()?;
    let (ei_o, ei_i) = w.box_section.bending_ratios()?;
    let (gj_o, gj_i) = w.box_section.torsion_ratios()?;
    let masses = w.section_masses(p)?;
    let ranges = [(0.0, p * s), (p * s, s), (s, (1.0 + p) * s)];
    let stiff = [
        (ei_c * ei_o, gj_c * gj_o),
        (ei_c, gj_c),
        (ei_c * ei_i, gj_c * gj_i),
    ];
    let mut segments = Vec::with_capacity(3);
    for k in 0..3 {
        let (y0, y1) = ranges[k];
        if y1 - y0 <= 1e-12 * s {
            continue;
        }
        let m = masses[k];
        let (x_cg, i_theta) = w.chordwise.moments(m, w.chord, w.x_f);
        segments.push(Segment {
            y0,
            y1,
            mass_per_length: m,
            x_cg,
            pitch_inertia: i_theta,
            ei: stiff[k].0,
            gj: stiff[k].1,
        });
    }
    let beam = Beam {
        chord: w.chord,
        x_f: w.x_f,
        segments,
    };
    beam.validate()?;
    Ok(beam)
}
