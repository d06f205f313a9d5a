//! `wing`: the structure, one of a uniform wing, the telescopic box-beam wing of the paper,
//! or a typical section.

use serde::{Deserialize, Serialize};

use super::check::{Checks, limits, num};
use crate::physics::structure::section_ii_mass;

/// Wing structure, one of several parametrisations.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum WingSpec {
    /// A uniform cantilever wing (Goland; Wright & Cooper).
    Uniform(UniformWingSpec),
    /// The telescopic box-beam wing of the paper (sections I-III).
    Telescopic(TelescopicWingSpec),
    /// A 2-DOF typical section (Hodges & Pierce), non-dimensional.
    TypicalSection(TypicalSectionSpec),
}

/// A uniform wing. Mass is given either per length (with centre of mass and pitch
/// inertia) or per area (uniform over the chord).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct UniformWingSpec {
    /// Semi-span s, m.
    pub semi_span: f64,
    /// Chord c, m.
    pub chord: f64,
    /// Elastic (flexural) axis x_f/c, fraction of chord aft of the leading edge.
    pub elastic_axis: f64,
    /// Mass per unit span, kg/m (with `centre_of_mass` and `pitch_inertia`).
    #[serde(default)]
    pub mass_per_length: Option<f64>,
    /// Centre of mass x_cg/c, fraction of chord aft of the leading edge.
    #[serde(default)]
    pub centre_of_mass: Option<f64>,
    /// Pitch inertia about the elastic axis per unit span, kg·m.
    #[serde(default)]
    pub pitch_inertia: Option<f64>,
    /// Mass per unit area, kg/m², uniform over the chord (instead of the three above).
    #[serde(default)]
    pub mass_per_area: Option<f64>,
    /// Bending stiffness EI, N·m².
    pub ei: f64,
    /// Torsional stiffness GJ, N·m².
    pub gj: f64,
}

/// The telescopic box-beam wing (paper section 3, Table 1).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TelescopicWingSpec {
    /// Baseline semi-span S (unextended), m. The paper does not give it.
    pub semi_span: f64,
    /// Chord c, m.
    pub chord: f64,
    /// Elastic axis x_f/c.
    pub elastic_axis: f64,
    /// Baseline mass per unit span M_B, kg/m.
    pub mass_per_length: f64,
    /// Centre of mass x_cg/c (with `radius_of_gyration`); default: mass uniform over the chord.
    #[serde(default)]
    pub centre_of_mass: Option<f64>,
    /// Radius of gyration about the elastic axis, m (with `centre_of_mass`).
    #[serde(default)]
    pub radius_of_gyration: Option<f64>,
    /// Mass per length of sections I and III as fractions of M_B; section II follows from
    /// mass conservation (eq. 10).
    #[serde(default)]
    pub mass_fractions: Option<MassFractionsSpec>,
    /// Box-beam geometry and material (Table 1).
    #[serde(rename = "box")]
    pub box_beam: BoxBeamSpec,
    /// Bending stiffness of the combined section (II), N·m²; default E·I from the box.
    #[serde(default)]
    pub ei: Option<f64>,
    /// Torsional stiffness of the combined section (II), N·m²; default from the box (Bredt-Batho).
    #[serde(default)]
    pub gj: Option<f64>,
}

/// Mass per length of the outer-only and inner-only telescopic sections relative to M_B.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MassFractionsSpec {
    /// Section I, outer beam only: m_I/M_B (paper: 0.5).
    pub outer: f64,
    /// Section III, inner beam only: m_III/M_B (paper: 0.5).
    pub inner: f64,
}

/// Box-beam cross-section (paper Fig. 3, Table 1).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoxBeamSpec {
    /// Breadth b, m.
    pub breadth: f64,
    /// Depth d of the combined box, m.
    pub depth: f64,
    /// Wall thickness t of a single box, m.
    pub thickness: f64,
    /// Young's modulus E, Pa (needed when `ei` is not given).
    #[serde(default)]
    pub youngs_modulus: Option<f64>,
    /// Shear modulus G, Pa (needed when `gj` is not given).
    #[serde(default)]
    pub shear_modulus: Option<f64>,
}

/// Hodges & Pierce typical section in non-dimensional form.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TypicalSectionSpec {
    /// Elastic axis position a (semi-chords aft of mid-chord), −1 < a < 1.
    pub a: f64,
    /// Centre of mass offset x_θ from the elastic axis, semi-chords.
    pub x_theta: f64,
    /// Mass ratio μ = m/(πρb²).
    pub mu: f64,
    /// Radius of gyration squared r² (semi-chords²).
    pub r2: f64,
    /// Frequency ratio σ = ω_h/ω_θ.
    pub sigma: f64,
    /// Semi-chord b, m (default 1: speeds are then in units of b·ω_θ).
    #[serde(default)]
    pub semi_chord: Option<f64>,
    /// Pitch frequency ω_θ, rad/s (default 1).
    #[serde(default)]
    pub omega_theta: Option<f64>,
}

impl WingSpec {
    pub(super) fn check(&self, c: &mut Checks) {
        match self {
            WingSpec::Uniform(w) => w.check(c),
            WingSpec::Telescopic(w) => w.check(c),
            WingSpec::TypicalSection(w) => w.check(c),
        }
    }
}

/// A length of the wing, m, positive and at most [`limits::LENGTH`].
fn length(c: &mut Checks, field: &str, v: f64) -> bool {
    c.bounded(field, v, limits::LENGTH, "m", "beyond any wing")
}

/// A bending or torsional stiffness, N·m².
fn stiffness(c: &mut Checks, field: &str, v: f64) -> bool {
    c.bounded(field, v, limits::STIFFNESS, "N·m²", "beyond any wing")
}

/// An elastic modulus, Pa.
fn modulus(c: &mut Checks, field: &str, v: f64) -> bool {
    c.bounded(field, v, limits::MODULUS, "Pa", "stiffer than diamond")
}

/// A mass per unit span, kg/m.
fn mass_per_length(c: &mut Checks, field: &str, v: f64) -> bool {
    c.bounded(field, v, limits::MASS_PER_LENGTH, "kg/m", "beyond any wing")
}

/// A fraction of the chord, strictly inside it.
fn chord_fraction(c: &mut Checks, field: &str, v: f64) -> bool {
    c.inside(field, v, 0.0, 1.0, "a fraction of the chord")
}

impl UniformWingSpec {
    fn check(&self, c: &mut Checks) {
        let f = "wing.uniform";
        length(c, &format!("{f}.semi_span"), self.semi_span);
        length(c, &format!("{f}.chord"), self.chord);
        chord_fraction(c, &format!("{f}.elastic_axis"), self.elastic_axis);
        stiffness(c, &format!("{f}.ei"), self.ei);
        stiffness(c, &format!("{f}.gj"), self.gj);
        match (self.mass_per_area, self.mass_per_length) {
            (Some(m), None) => {
                c.bounded(
                    &format!("{f}.mass_per_area"),
                    m,
                    limits::MASS_PER_AREA,
                    "kg/m²",
                    "beyond any wing",
                );
                c.require(
                    self.centre_of_mass.is_none() && self.pitch_inertia.is_none(),
                    format!("{f}.mass_per_area"),
                    "`mass_per_area` implies mass uniform over the chord: drop `centre_of_mass` and `pitch_inertia`",
                );
            }
            (None, Some(m)) => self.check_mass_per_length(c, m),
            (Some(_), Some(_)) => c.fail(
                f,
                "give either `mass_per_length` or `mass_per_area`, not both",
            ),
            (None, None) => c.fail(f, "missing field `mass_per_length` (or `mass_per_area`)"),
        }
    }

    // Mass per length with its centre of mass and pitch inertia about the elastic axis.
    fn check_mass_per_length(&self, c: &mut Checks, m: f64) {
        let f = "wing.uniform";
        let m_ok = mass_per_length(c, &format!("{f}.mass_per_length"), m);
        let Some(cg) = self.centre_of_mass else {
            return c.fail(
                f,
                "missing field `centre_of_mass` (needed with `mass_per_length`)",
            );
        };
        let cg_ok = chord_fraction(c, &format!("{f}.centre_of_mass"), cg);
        let Some(i) = self.pitch_inertia else {
            return c.fail(
                f,
                "missing field `pitch_inertia` (needed with `mass_per_length`)",
            );
        };
        let i_ok = c.bounded(
            &format!("{f}.pitch_inertia"),
            i,
            limits::PITCH_INERTIA,
            "kg·m",
            "beyond any wing",
        );
        if i_ok && m_ok && cg_ok {
            // I_EA = I_cg + m d² ≥ m d²: the inertia cannot be below the offset term.
            let d = (cg - self.elastic_axis) * self.chord;
            c.require(
                i >= m * d * d,
                format!("{f}.pitch_inertia"),
                format!(
                    "expected at least m·(x_cg − x_f)² = {:.4} kg·m (the parallel-axis term)",
                    m * d * d
                ),
            );
        }
    }
}

impl TelescopicWingSpec {
    fn check(&self, c: &mut Checks) {
        let f = "wing.telescopic";
        length(c, &format!("{f}.semi_span"), self.semi_span);
        let chord_ok = length(c, &format!("{f}.chord"), self.chord);
        let ea_ok = chord_fraction(c, &format!("{f}.elastic_axis"), self.elastic_axis);
        mass_per_length(c, &format!("{f}.mass_per_length"), self.mass_per_length);
        if chord_ok && ea_ok {
            self.check_chordwise_mass(c);
        }
        if let Some(m) = &self.mass_fractions {
            for (name, v) in [("outer", m.outer), ("inner", m.inner)] {
                c.bounded(
                    &format!("{f}.mass_fractions.{name}"),
                    v,
                    1e3,
                    "× M_B",
                    "a section a thousand times the baseline mass is not a telescopic spar",
                );
            }
        }
        self.box_beam.check(c, chord_ok.then_some(self.chord));
        self.check_stiffness(c);
    }

    /// Section II keeps a positive mass at the largest extension `largest` (p and the field
    /// that sets it), by the structure's own rule (eq. 10).
    pub(super) fn check_section_masses(&self, c: &mut Checks, largest: Option<(f64, &str)>) {
        let (Some(m), Some((p, from))) = (&self.mass_fractions, largest) else {
            return;
        };
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(m.outer) && ok(m.inner)) {
            return;
        }
        c.require(
            section_ii_mass(1.0, m.outer, m.inner, p) > 0.0,
            "wing.telescopic.mass_fractions",
            format!(
                "outer + inner = {} leaves section II without mass at p = {} (from `{from}`): m_II = M_B(1 − (f_I + f_III)p)/(1 − p) needs f_I + f_III < 1/p = {}",
                num(m.outer + m.inner),
                format!("{p:.4}").trim_end_matches('0').trim_end_matches('.'),
                num(1.0 / p)
            ),
        );
    }

    // Centre of mass and radius of gyration come together; r ≥ |x_cg − x_f|.
    fn check_chordwise_mass(&self, c: &mut Checks) {
        let f = "wing.telescopic";
        match (self.centre_of_mass, self.radius_of_gyration) {
            (Some(cg), Some(r)) => {
                let cg_ok = chord_fraction(c, &format!("{f}.centre_of_mass"), cg);
                if length(c, &format!("{f}.radius_of_gyration"), r) && cg_ok {
                    let d = (cg - self.elastic_axis) * self.chord;
                    c.require(
                        r >= d.abs(),
                        format!("{f}.radius_of_gyration"),
                        format!(
                            "expected at least |x_cg − x_f| = {:.4} m (parallel-axis term)",
                            d.abs()
                        ),
                    );
                }
            }
            (None, None) => {}
            (Some(_), None) => c.fail(
                f,
                "missing field `radius_of_gyration` (needed with `centre_of_mass`)",
            ),
            (None, Some(_)) => c.fail(
                f,
                "missing field `centre_of_mass` (needed with `radius_of_gyration`)",
            ),
        }
    }

    // EI and GJ each given, or derived from the box and its modulus.
    fn check_stiffness(&self, c: &mut Checks) {
        let f = "wing.telescopic";
        let b = &self.box_beam;
        match (self.ei, b.youngs_modulus) {
            (Some(ei), _) => drop(stiffness(c, &format!("{f}.ei"), ei)),
            (None, Some(e)) => drop(modulus(c, &format!("{f}.box.youngs_modulus"), e)),
            (None, None) => c.fail(
                f,
                "missing field `ei` (or `box.youngs_modulus` to derive it)",
            ),
        }
        match (self.gj, b.shear_modulus) {
            (Some(gj), _) => drop(stiffness(c, &format!("{f}.gj"), gj)),
            (None, Some(g)) => drop(modulus(c, &format!("{f}.box.shear_modulus"), g)),
            (None, None) => c.fail(
                f,
                "missing field `gj` (or `box.shear_modulus` to derive it)",
            ),
        }
    }
}

impl BoxBeamSpec {
    // Two nested boxes of wall t must fit: d > 4t, b > 4t, and the box inside the chord.
    fn check(&self, c: &mut Checks, chord: Option<f64>) {
        let f = "wing.telescopic.box";
        let b_ok = length(c, &format!("{f}.breadth"), self.breadth);
        let d_ok = length(c, &format!("{f}.depth"), self.depth);
        let t_ok = length(c, &format!("{f}.thickness"), self.thickness);
        if !(b_ok && d_ok && t_ok) {
            return;
        }
        c.require(
            self.depth > 4.0 * self.thickness,
            format!("{f}.thickness"),
            format!(
                "two nested boxes need depth > 4·thickness (depth {} m, thickness {} m)",
                self.depth, self.thickness
            ),
        );
        c.require(
            self.breadth > 4.0 * self.thickness,
            format!("{f}.thickness"),
            "two nested boxes need breadth > 4·thickness",
        );
        if let Some(chord) = chord {
            c.require(
                self.breadth <= chord,
                format!("{f}.breadth"),
                "the box must fit inside the chord",
            );
        }
    }
}

impl TypicalSectionSpec {
    fn check(&self, c: &mut Checks) {
        let f = "wing.typical_section";
        let a_ok = c.inside(
            &format!("{f}.a"),
            self.a,
            -1.0,
            1.0,
            "an elastic axis inside the chord",
        );
        if a_ok {
            c.require(
                self.x_theta.is_finite()
                    && self.a + self.x_theta > -1.0
                    && self.a + self.x_theta < 1.0,
                format!("{f}.x_theta"),
                "expected a centre of mass inside the chord (−1 < a + x_θ < 1)",
            );
        }
        c.bounded(
            &format!("{f}.mu"),
            self.mu,
            1e6,
            "",
            "a mass ratio beyond a million leaves no aerodynamic coupling",
        );
        if c.positive(&format!("{f}.r2"), self.r2) {
            c.require(
                self.r2 > self.x_theta * self.x_theta,
                format!("{f}.r2"),
                "expected r² > x_θ² (positive inertia about the centre of mass)",
            );
        }
        c.bounded(
            &format!("{f}.sigma"),
            self.sigma,
            1e3,
            "",
            "a frequency ratio beyond a thousand",
        );
        if let Some(b) = self.semi_chord {
            length(c, &format!("{f}.semi_chord"), b);
        }
        if let Some(w) = self.omega_theta {
            c.bounded(
                &format!("{f}.omega_theta"),
                w,
                1e6,
                "rad/s",
                "beyond any structural frequency",
            );
        }
    }
}
