//! The rectangular box of the telescopic spar: bending and torsion constants of the outer box,
//! the inner box and both together, and the stiffness ratios of the three spar sections.

use serde::Serialize;

use super::error::{StructureError, positive};

/// The rectangular box of the telescopic spar (paper Fig. 3): outer breadth b, outer depth d = n t,
/// wall thickness t of each of the two nested boxes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoxSection {
    /// Breadth b (chordwise), m.
    pub breadth: f64,
    /// Depth d (vertical), m.
    pub depth: f64,
    /// Wall thickness t of a single box, m.
    pub thickness: f64,
}

/// Second moments and torsion constants of the three spar sections.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoxProperties {
    /// I_xx of both boxes together (section II), m⁴, eq. 7.
    pub i_combined: f64,
    /// I_xx of the outer box alone (section I), m⁴.
    pub i_outer: f64,
    /// I_xx of the inner box alone (section III), m⁴.
    pub i_inner: f64,
    /// Bredt-Batho torsion constant of the combined box, m⁴.
    pub j_combined: f64,
    /// Bredt-Batho torsion constant of the outer box, m⁴.
    pub j_outer: f64,
    /// Bredt-Batho torsion constant of the inner box, m⁴.
    pub j_inner: f64,
}

// Bredt-Batho torsion constant of a thin-walled rectangular tube: J = 4 A_m² t / ∮ds
// with A_m the area enclosed by the wall midline (outer dims bo × do, wall tw).
fn bredt_batho_rect(bo: f64, d_o: f64, tw: f64) -> f64 {
    let (bm, dm) = (bo - tw, d_o - tw);
    4.0 * (bm * dm).powi(2) * tw / (2.0 * (bm + dm))
}

impl BoxSection {
    /// Section constants of the nested boxes.
    ///
    /// Bending (paper eq. 7-9): the vertical walls are ignored and both boxes have breadth b, so
    /// I_c = b(d³ − (d − 4t)³)/12, I_o = b(d³ − (d − 2t)³)/12, I_i = b((d − 2t)³ − (d − 4t)³)/12,
    /// whose ratios are the paper's (n³ − (n−2)³)/(n³ − (n−4)³) and ((n−2)³ − (n−4)³)/(n³ − (n−4)³).
    ///
    /// Torsion ("similarly" in the paper): Bredt-Batho for closed thin-walled cells, with the
    /// boxes nested geometrically: outer box b × d with wall t; inner box (b − 2t) × (d − 2t)
    /// with wall t; the combined section (inner box bonded inside the outer one) is one cell
    /// b × d with wall 2t. With Table 1 (G = 5 GPa, b = 200 mm, d = 30 mm, t = 3.8 mm) the
    /// combined value G·J_c = 6 572 N·m² reproduces the paper's GJ = 6 570.8 N·m² to 0.03 %,
    /// which supports this reading; the outer and inner ratios are then 0.687 and 0.343.
    pub fn properties(&self) -> Result<BoxProperties, StructureError> {
        let b = positive("box breadth", self.breadth)?;
        let d = positive("box depth", self.depth)?;
        let t = positive("box wall thickness", self.thickness)?;
        if d <= 4.0 * t || b <= 4.0 * t {
            return Err(StructureError::BadBox(format!(
                "breadth {b} m and depth {d} m must both exceed 4 × wall thickness {t} m \
                 (two nested boxes)"
            )));
        }
        let cube = |x: f64| x * x * x;
        Ok(BoxProperties {
            i_combined: b * (cube(d) - cube(d - 4.0 * t)) / 12.0,
            i_outer: b * (cube(d) - cube(d - 2.0 * t)) / 12.0,
            i_inner: b * (cube(d - 2.0 * t) - cube(d - 4.0 * t)) / 12.0,
            j_combined: bredt_batho_rect(b, d, 2.0 * t),
            j_outer: bredt_batho_rect(b, d, t),
            j_inner: bredt_batho_rect(b - 2.0 * t, d - 2.0 * t, t),
        })
    }

    /// EI ratios (outer / combined, inner / combined) of eq. 9 with n = d/t.
    pub fn bending_ratios(&self) -> Result<(f64, f64), StructureError> {
        let p = self.properties()?;
        Ok((p.i_outer / p.i_combined, p.i_inner / p.i_combined))
    }

    /// GJ ratios (outer / combined, inner / combined), Bredt-Batho (see [`BoxSection::properties`]).
    pub fn torsion_ratios(&self) -> Result<(f64, f64), StructureError> {
        let p = self.properties()?;
        Ok((p.j_outer / p.j_combined, p.j_inner / p.j_combined))
    }
}
