//! Wing surface for the CFD case: NACA 4-digit sections on a straight (optionally tapered and
//! swept) planform, written as an ASCII STL with two solids, `wing` (skin and root cap) and
//! `tip` (the flat cap at y = S0).
//!
//! Axes (CFD convention): x chordwise aft of the root leading edge, y spanwise from
//! the root (symmetry plane y = 0), z up; the flow is along +x and lift is +z. The angle of
//! attack is applied by pitching every section nose-up about its quarter chord, so the morph
//! motion stays purely spanwise (+y). The skin starts below the root (y = −root_extension) so
//! snappyHexMesh cuts it cleanly at the symmetry plane.

use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt::Write as _;

/// Geometry input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WingGeometry {
    /// NACA 4-digit designation, e.g. "0012".
    pub naca: String,
    /// Root chord, m.
    pub chord: f64,
    /// Semi-span at the start of the morph S0, m.
    pub span: f64,
    /// Angle of attack, degrees (nose-up pitch about c/4).
    pub alpha_deg: f64,
    /// Tip chord / root chord (1 = rectangular).
    #[serde(default = "one")]
    pub taper: f64,
    /// Leading-edge sweep, degrees.
    #[serde(default)]
    pub sweep_deg: f64,
    /// How far the skin continues below the root plane, m.
    #[serde(default = "root_ext")]
    pub root_extension: f64,
    /// Chordwise intervals per surface (cosine spaced).
    #[serde(default = "chord_n")]
    pub chord_panels: usize,
    /// Spanwise intervals between root and tip.
    #[serde(default = "span_n")]
    pub span_panels: usize,
}

impl WingGeometry {
    /// The paper's section-5 wing: NACA 0012, chord 0.6 m, semi-span 1.5 m, at the 4° angle
    /// of attack of `pipelines/span_extension.yaml`, 0.1 m root extension, 60 × 30 surface
    /// panels.
    pub fn paper() -> Self {
        WingGeometry {
            naca: "0012".into(),
            chord: 0.6,
            span: 1.5,
            alpha_deg: 4.0,
            taper: 1.0,
            sweep_deg: 0.0,
            root_extension: 0.1,
            chord_panels: 60,
            span_panels: 30,
        }
    }
}

fn one() -> f64 {
    1.0
}
fn root_ext() -> f64 {
    0.1
}
fn chord_n() -> usize {
    60
}
fn span_n() -> usize {
    30
}

/// Invalid geometry input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error(
        "geometry.naca: {0:?} is not a NACA 4-digit designation (expected 4 digits, e.g. \"0012\")"
    )]
    Naca(String),
    #[error(
        "geometry.naca: {0:?} has zero thickness (its last two digits are the thickness in % of the chord)"
    )]
    NacaZeroThickness(String),
    #[error(
        "geometry.naca: {0:?} gives camber without its position or a position without camber (the first two digits are both zero or both non-zero)"
    )]
    NacaCamber(String),
    #[error("geometry.{field}: {value} out of range (expected {expected})")]
    Range {
        field: &'static str,
        value: f64,
        expected: &'static str,
    },
}

/// NACA 4-digit parameters: max camber m, its position p (chord fractions), thickness t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Naca4 {
    pub m: f64,
    pub p: f64,
    pub t: f64,
}

impl Naca4 {
    /// Parse "MPTT".
    pub fn parse(s: &str) -> Result<Self, GeometryError> {
        let d: Vec<u32> = s.chars().filter_map(|c| c.to_digit(10)).collect();
        if s.len() != 4 || d.len() != 4 {
            return Err(GeometryError::Naca(s.into()));
        }
        let m = d[0] as f64 / 100.0;
        let p = d[1] as f64 / 10.0;
        let t = (d[2] * 10 + d[3]) as f64 / 100.0;
        if t == 0.0 {
            return Err(GeometryError::NacaZeroThickness(s.into()));
        }
        if (m > 0.0) != (p > 0.0) {
            return Err(GeometryError::NacaCamber(s.into()));
        }
        Ok(Self { m, p, t })
    }

    /// Half thickness, closed trailing edge: y_t = 5t(0.2969√x − 0.1260x − 0.3516x² + 0.2843x³ − 0.1036x⁴).
    pub fn half_thickness(&self, x: f64) -> f64 {
        5.0 * self.t
            * (0.2969 * x.sqrt() - 0.1260 * x - 0.3516 * x * x + 0.2843 * x.powi(3)
                - 0.1036 * x.powi(4))
    }

    /// Mean camber line and its slope (NACA 4-digit two-parabola camber).
    pub fn camber(&self, x: f64) -> (f64, f64) {
        let (m, p) = (self.m, self.p);
        if m == 0.0 {
            (0.0, 0.0)
        } else if x < p {
            (
                m / (p * p) * (2.0 * p * x - x * x),
                2.0 * m / (p * p) * (p - x),
            )
        } else {
            let q = (1.0 - p) * (1.0 - p);
            (
                m / q * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x),
                2.0 * m / q * (p - x),
            )
        }
    }

    /// Upper and lower surface points (unit chord) at chord station x, thickness applied
    /// normal to the camber line.
    pub fn surface(&self, x: f64) -> ([f64; 2], [f64; 2]) {
        let yt = self.half_thickness(x);
        let (yc, dyc) = self.camber(x);
        let th = dyc.atan();
        let (s, c) = th.sin_cos();
        ([x - yt * s, yc + yt * c], [x + yt * s, yc - yt * c])
    }
}

/// Cosine-spaced chord stations x_i = (1 − cos(πi/n))/2, i = 0..=n.
pub fn cosine_stations(n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| 0.5 * (1.0 - (std::f64::consts::PI * i as f64 / n as f64).cos()))
        .collect()
}

/// Closed section loop in unit chord: trailing edge, upper surface to the leading edge, lower
/// surface back (2n points; the TE and LE points are shared by both surfaces).
pub fn section_loop(naca: &Naca4, n: usize) -> Vec<[f64; 2]> {
    let xs = cosine_stations(n);
    let mut pts = Vec::with_capacity(2 * n);
    pts.push([1.0, naca.camber(1.0).0]);
    for i in (1..n).rev() {
        pts.push(naca.surface(xs[i]).0);
    }
    pts.push([0.0, 0.0]);
    for &x in xs.iter().take(n).skip(1) {
        pts.push(naca.surface(x).1);
    }
    pts
}

/// An indexed triangle surface with named solids.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    pub vertices: Vec<[f64; 3]>,
    /// (solid name, triangles as vertex indices, counter-clockwise seen from outside).
    pub solids: Vec<(String, Vec<[usize; 3]>)>,
}

/// Pitch a section point nose-up by α about the quarter chord (x_q, 0):
/// x' = x_q + (x−x_q)cos α + z sin α, z' = −(x−x_q) sin α + z cos α.
pub fn pitch(x: f64, z: f64, xq: f64, alpha: f64) -> (f64, f64) {
    let (s, c) = alpha.sin_cos();
    (xq + (x - xq) * c + z * s, -(x - xq) * s + z * c)
}

impl WingGeometry {
    fn validate(&self) -> Result<Naca4, GeometryError> {
        let naca = Naca4::parse(&self.naca)?;
        let checks: [(&'static str, f64, bool, &'static str); 6] = [
            ("chord", self.chord, self.chord > 0.0, "a chord > 0"),
            ("span", self.span, self.span > 0.0, "a span > 0"),
            (
                "taper",
                self.taper,
                self.taper > 0.0 && self.taper <= 10.0,
                "0 < taper <= 10",
            ),
            (
                "alpha_deg",
                self.alpha_deg,
                self.alpha_deg.abs() < 30.0,
                "|alpha| < 30 deg",
            ),
            (
                "sweep_deg",
                self.sweep_deg,
                self.sweep_deg.abs() < 70.0,
                "|sweep| < 70 deg",
            ),
            (
                "root_extension",
                self.root_extension,
                self.root_extension > 0.0,
                "a length > 0",
            ),
        ];
        for (field, value, ok, expected) in checks {
            if !value.is_finite() || !ok {
                return Err(GeometryError::Range {
                    field,
                    value,
                    expected,
                });
            }
        }
        if self.chord_panels < 4 || self.span_panels < 1 {
            return Err(GeometryError::Range {
                field: "chord_panels/span_panels",
                value: self.chord_panels.min(self.span_panels) as f64,
                expected: "chord_panels >= 4 and span_panels >= 1",
            });
        }
        Ok(naca)
    }

    /// Local chord c(y) = c_root(1 + (λ−1)·y/S0) for y ≥ 0, c_root below the root.
    pub fn chord_at(&self, y: f64) -> f64 {
        self.chord * (1.0 + (self.taper - 1.0) * (y.max(0.0) / self.span))
    }

    /// Leading-edge x offset y·tan Λ for y ≥ 0.
    pub fn le_at(&self, y: f64) -> f64 {
        y.max(0.0) * self.sweep_deg.to_radians().tan()
    }

    /// Planform (projected, unpitched) area of the semi-wing, m²: S0·c_root(1+λ)/2.
    pub fn planform_area(&self) -> f64 {
        self.span * self.chord * (1.0 + self.taper) / 2.0
    }

    /// Bounding box of the surface (min, max).
    pub fn bounds(&self) -> Result<([f64; 3], [f64; 3]), GeometryError> {
        let s = self.surface()?;
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for v in &s.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        Ok((lo, hi))
    }

    /// Build the closed, outward-oriented triangle surface.
    pub fn surface(&self) -> Result<Surface, GeometryError> {
        let naca = self.validate()?;
        let n = self.chord_panels;
        let lp = 2 * n; // points per section loop
        let sec = section_loop(&naca, n);
        let alpha = self.alpha_deg.to_radians();
        let mut ys = vec![-self.root_extension];
        ys.extend((0..=self.span_panels).map(|j| self.span * j as f64 / self.span_panels as f64));
        let mut vertices = Vec::with_capacity(ys.len() * lp);
        for &y in &ys {
            let c = self.chord_at(y);
            let le = self.le_at(y);
            for p in &sec {
                let (x, z) = pitch(le + c * p[0], c * p[1], le + 0.25 * c, alpha);
                vertices.push([x, y, z]);
            }
        }
        let id = |j: usize, k: usize| j * lp + (k % lp);
        let mut wing = Vec::new();
        for j in 0..ys.len() - 1 {
            for k in 0..lp {
                // Loop tangent t runs TE→upper→LE→lower; (P_jk, P_j+1,k, P_j,k+1) has normal ŷ×t, outward.
                wing.push([id(j, k), id(j + 1, k), id(j, k + 1)]);
                wing.push([id(j, k + 1), id(j + 1, k), id(j + 1, k + 1)]);
            }
        }
        // Caps: strips between upper(i) = n−i and lower(i) = n+i (mod 2n), x_i increasing.
        let upper = |i: usize| (n - i) % lp;
        let lower = |i: usize| (n + i) % lp;
        let mut cap = Vec::new();
        for i in 0..n {
            let tri1 = [upper(i), upper(i + 1), lower(i)];
            let tri2 = [upper(i + 1), lower(i + 1), lower(i)];
            for t in [tri1, tri2] {
                if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                    cap.push(t);
                }
            }
        }
        let last = ys.len() - 1;
        let tip: Vec<[usize; 3]> = cap
            .iter()
            .map(|t| [id(last, t[0]), id(last, t[1]), id(last, t[2])])
            .collect();
        // Root cap faces −y: reversed orientation.
        wing.extend(cap.iter().map(|t| [id(0, t[0]), id(0, t[2]), id(0, t[1])]));
        Ok(Surface {
            vertices,
            solids: vec![("wing".into(), wing), ("tip".into(), tip)],
        })
    }
}

/// Unit normal of triangle (a, b, c): (b−a)×(c−a)/|·|.
pub fn triangle_normal(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if l > 0.0 {
        [n[0] / l, n[1] / l, n[2] / l]
    } else {
        [0.0; 3]
    }
}

impl Surface {
    /// ASCII STL, one `solid <name> ... endsolid <name>` per solid.
    pub fn to_ascii_stl(&self) -> String {
        let mut s = String::new();
        for (name, tris) in &self.solids {
            let _ = writeln!(s, "solid {name}");
            for t in tris {
                let [a, b, c] = [
                    self.vertices[t[0]],
                    self.vertices[t[1]],
                    self.vertices[t[2]],
                ];
                let nrm = triangle_normal(a, b, c);
                let _ = writeln!(s, "  facet normal {:e} {:e} {:e}", nrm[0], nrm[1], nrm[2]);
                s.push_str("    outer loop\n");
                for v in [a, b, c] {
                    let _ = writeln!(s, "      vertex {:e} {:e} {:e}", v[0], v[1], v[2]);
                }
                s.push_str("    endloop\n  endfacet\n");
            }
            let _ = writeln!(s, "endsolid {name}");
        }
        s
    }

    /// Number of triangles over all solids.
    pub fn triangle_count(&self) -> usize {
        self.solids.iter().map(|(_, t)| t.len()).sum()
    }

    /// Closed and consistently oriented: every directed edge occurs exactly once and its
    /// reverse exactly once (edge-manifold, no holes, no flipped triangle).
    pub fn check_closed(&self) -> Result<(), String> {
        let mut edges: HashMap<(usize, usize), usize> = HashMap::new();
        for (_, tris) in &self.solids {
            for t in tris {
                for k in 0..3 {
                    *edges.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
                }
            }
        }
        for (&(a, b), &n) in &edges {
            if n != 1 {
                return Err(format!("directed edge {a}->{b} used {n} times"));
            }
            if edges.get(&(b, a)) != Some(&1) {
                return Err(format!(
                    "edge {a}-{b} has no opposite (hole or flipped triangle)"
                ));
            }
        }
        Ok(())
    }

    /// Enclosed volume by the divergence theorem, Σ a·(b×c)/6 (positive when outward).
    pub fn volume(&self) -> f64 {
        let mut v = 0.0;
        for (_, tris) in &self.solids {
            for t in tris {
                let [a, b, c] = [
                    self.vertices[t[0]],
                    self.vertices[t[1]],
                    self.vertices[t[2]],
                ];
                v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0]);
            }
        }
        v / 6.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> WingGeometry {
        WingGeometry::paper()
    }

    #[test]
    fn naca_thickness_and_closed_te() {
        let n = Naca4::parse("0012").unwrap();
        // NACA 0012 maximum thickness 12 % at x ≈ 0.30 (Abbott & von Doenhoff).
        let tmax = (0..=1000)
            .map(|i| 2.0 * n.half_thickness(i as f64 / 1000.0))
            .fold(0.0, f64::max);
        assert!((tmax - 0.12).abs() < 2e-4, "{tmax}");
        assert!(n.half_thickness(1.0).abs() < 1e-15);
        let c = Naca4::parse("4412").unwrap();
        assert!((c.camber(0.4).0 - 0.04).abs() < 1e-15);
        assert!(Naca4::parse("12").is_err());
        assert!(Naca4::parse("0a12").is_err());
    }

    #[test]
    fn surface_is_closed_and_outward_with_the_right_volume() {
        for g in [
            paper(),
            WingGeometry {
                taper: 0.5,
                sweep_deg: 20.0,
                ..paper()
            },
            WingGeometry {
                naca: "4412".into(),
                ..paper()
            },
        ] {
            let s = g.surface().unwrap();
            s.check_closed().unwrap();
            // Section area of NACA 00tt ≈ 0.685·t·c² (integral of the thickness formula).
            let naca = Naca4::parse(&g.naca).unwrap();
            let a_unit: f64 = {
                let n = 20000;
                (0..n)
                    .map(|i| 2.0 * naca.half_thickness((i as f64 + 0.5) / n as f64) / n as f64)
                    .sum()
            };
            // Volume = ∫ A_unit c(y)² dy over [−ext, S0].
            let c0 = g.chord;
            let ct = g.chord * g.taper;
            let v_expect = a_unit
                * (c0 * c0 * g.root_extension + g.span * (c0 * c0 + c0 * ct + ct * ct) / 3.0);
            let v = s.volume();
            // Camber-normal thickness changes the area at second order (≈ 0.3 % for 4412).
            let tol = if naca.m > 0.0 { 5e-3 } else { 1e-3 };
            assert!(
                (v / v_expect - 1.0).abs() < tol,
                "{}: {v} vs {v_expect}",
                g.naca
            );
        }
    }

    #[test]
    fn pitch_is_nose_up_about_quarter_chord() {
        let s = paper().surface().unwrap();
        let n = 60;
        // Section at the root station y = 0 (index 1): LE (loop index n) is raised by c/4·sin α.
        let le = s.vertices[2 * n + n];
        let te = s.vertices[2 * n];
        let a = 4f64.to_radians();
        assert!((le[2] - 0.15 * a.sin()).abs() < 1e-12, "{le:?}");
        assert!((te[2] + 0.45 * a.sin()).abs() < 1e-12, "{te:?}");
        assert_eq!(le[1], 0.0);
        let tip_y: Vec<f64> = s.solids[1]
            .1
            .iter()
            .flatten()
            .map(|&i| s.vertices[i][1])
            .collect();
        assert!(tip_y.iter().all(|&y| y == 1.5));
        let stl = s.to_ascii_stl();
        assert!(stl.starts_with("solid wing\n"));
        assert!(stl.contains("endsolid wing\nsolid tip\n"));
        assert!(stl.trim_end().ends_with("endsolid tip"));
    }

    #[test]
    fn bad_input_is_typed() {
        let g = WingGeometry {
            chord: -1.0,
            ..paper()
        };
        assert!(matches!(
            g.surface(),
            Err(GeometryError::Range { field: "chord", .. })
        ));
        let g = WingGeometry {
            naca: "00x2".into(),
            ..paper()
        };
        assert!(matches!(g.surface(), Err(GeometryError::Naca(_))));
    }
}
