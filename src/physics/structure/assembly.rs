//! Rayleigh-Ritz assembly of a beam with the assumed modes (paper eq. 2-4): the mass and
//! stiffness matrices and the spanwise integrals the strip aerodynamics needs.

use super::beam::{Beam, Segment};
use super::damping::Damping;
use super::error::StructureError;
use super::matrix::Matrix;
use super::modal::{Discretised, ModalModel};
use super::mode_shapes::{ModeFamily, ModeSet, bending_shape, clamped_free_root, torsion_shape};
use super::quadrature::gauss_legendre;

/// Rayleigh-Ritz assembly (paper eq. 2-4) of the beam with the chosen assumed modes.
///
/// A = ∫[m ΦΦᵀ + m(x_cg − x_f)(ΦΨᵀ + ΨΦᵀ) + I_θ ΨΨᵀ] dy, E = ∫[EI Φ''Φ''ᵀ + GJ Ψ'Ψ'ᵀ] dy,
/// integrated by 16-point Gauss-Legendre on sub-intervals of at most L/32 inside each segment
/// (exact for the polynomial family and far below 1e-12 for the beam functions used here).
pub fn assemble(
    beam: &Beam,
    modes: &ModeSet,
    damping: &Damping,
) -> Result<ModalModel, StructureError> {
    beam.validate()?;
    let (nb, nt) = (modes.bending, modes.torsion);
    if nb + nt == 0 {
        return Err(StructureError::NoModes);
    }
    let l = beam.span();
    let mut sums = RitzSums::new(modes, l);
    let gl = gauss_legendre(16);
    for seg in &beam.segments {
        let pieces = ((seg.y1 - seg.y0) / l * 32.0).ceil().max(1.0) as usize;
        let h = (seg.y1 - seg.y0) / pieces as f64;
        let s_cg = seg.mass_per_length * (seg.x_cg - beam.x_f);
        for piece in 0..pieces {
            let ya = seg.y0 + piece as f64 * h;
            for &(xi, wgt) in &gl {
                sums.evaluate_shapes(ya + 0.5 * h * (xi + 1.0));
                sums.add_node(0.5 * h * wgt, seg, s_cg);
            }
        }
    }
    Discretised {
        n_bending: nb,
        n_torsion: nt,
        mass: sums.a,
        stiffness: sums.e,
        integrals: [sums.i_hh, sums.i_ha, sums.i_aa],
        chord: beam.chord,
        x_f: beam.x_f,
        semi_span: l,
    }
    .into_modal(damping)
}

// The running quadrature sums of the assembly and the shape values at the current node.
struct RitzSums {
    family: ModeFamily,
    nb: usize,
    nt: usize,
    span: f64,
    // Clamped-free roots β_i L of the bending shapes.
    roots: Vec<f64>,
    a: Matrix,
    e: Matrix,
    i_hh: Matrix,
    i_ha: Matrix,
    i_aa: Matrix,
    // Φ, Ψ, Φ'' and Ψ' at the node, each of length n (Φ, Φ'' zero on torsion coordinates,
    // Ψ, Ψ' zero on bending ones).
    phi: Vec<f64>,
    psi: Vec<f64>,
    curv: Vec<f64>,
    twist: Vec<f64>,
}

impl RitzSums {
    // Zero sums for n = bending + torsion coordinates, the roots β_i L of the bending shapes.
    fn new(modes: &ModeSet, span: f64) -> Self {
        let (nb, nt) = (modes.bending, modes.torsion);
        let n = nb + nt;
        Self {
            family: modes.family,
            nb,
            nt,
            span,
            roots: (1..=nb).map(clamped_free_root).collect(),
            a: Matrix::zeros(n),
            e: Matrix::zeros(n),
            i_hh: Matrix::zeros(n),
            i_ha: Matrix::zeros(n),
            i_aa: Matrix::zeros(n),
            phi: vec![0.0; n],
            psi: vec![0.0; n],
            curv: vec![0.0; n],
            twist: vec![0.0; n],
        }
    }

    // φ_i(y), φ_i''(y) of the bending shapes and ψ_j(y), ψ_j'(y) of the torsion shapes.
    fn evaluate_shapes(&mut self, y: f64) {
        let (nb, l) = (self.nb, self.span);
        for i in 0..nb {
            let (v, d2) = bending_shape(self.family, i + 1, y, l, &self.roots);
            self.phi[i] = v;
            self.curv[i] = d2;
        }
        for j in 0..self.nt {
            let (v, d1) = torsion_shape(self.family, j + 1, y, l);
            self.psi[nb + j] = v;
            self.twist[nb + j] = d1;
        }
    }

    // One node of eq. 2-4 with weight w: A += w[m ΦΦᵀ + S_cg(ΦΨᵀ + ΨΦᵀ) + I_θ ΨΨᵀ],
    // E += w[EI Φ''Φ''ᵀ + GJ Ψ'Ψ'ᵀ], and the integrals of ΦΦᵀ, ΦΨᵀ, ΨΨᵀ.
    fn add_node(&mut self, w: f64, seg: &Segment, s_cg: f64) {
        let n = self.phi.len();
        let (phi, psi, curv, twist) = (&self.phi, &self.psi, &self.curv, &self.twist);
        for r in 0..n {
            for c in 0..n {
                let hh = phi[r] * phi[c];
                let ha = phi[r] * psi[c];
                let ah = psi[r] * phi[c];
                let aa = psi[r] * psi[c];
                *self.a.at(r, c) +=
                    w * (seg.mass_per_length * hh + s_cg * (ha + ah) + seg.pitch_inertia * aa);
                *self.e.at(r, c) += w * (seg.ei * curv[r] * curv[c] + seg.gj * twist[r] * twist[c]);
                *self.i_hh.at(r, c) += w * hh;
                *self.i_ha.at(r, c) += w * ha;
                *self.i_aa.at(r, c) += w * aa;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::structure::{UniformWing, uniform};

    #[test]
    fn uniform_beam_eigen_modes_give_exact_frequencies() {
        // Uniform cantilever: ω_i = (β_i L)² sqrt(EI/(m L⁴)), ω_j = (2j−1)π/(2L) sqrt(GJ/I).
        let w = UniformWing {
            semi_span: 2.0,
            chord: 1.0,
            x_f: 0.5,
            mass_per_length: 3.0,
            x_cg: 0.5,
            pitch_inertia: 0.4,
            ei: 1.0e4,
            gj: 2.0e3,
        };
        let beam = uniform(&w).unwrap();
        let modes = ModeSet {
            family: ModeFamily::BeamEigen,
            bending: 3,
            torsion: 2,
        };
        let m = assemble(&beam, &modes, &Damping::None).unwrap();
        let mut expected: Vec<f64> = (1..=3)
            .map(|i| clamped_free_root(i).powi(2) * (1.0e4 / (3.0 * 16.0f64)).sqrt())
            .chain((1..=2).map(|j| {
                (2.0 * j as f64 - 1.0) * std::f64::consts::PI / 4.0 * (2.0e3f64 / 0.4).sqrt()
            }))
            .collect();
        expected.sort_by(f64::total_cmp);
        for (got, want) in m.natural_frequencies.iter().zip(&expected) {
            assert!((got / want - 1.0).abs() < 1e-10, "{got} vs {want}");
        }
    }
}
