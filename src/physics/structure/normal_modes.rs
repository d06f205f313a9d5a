//! In-vacuo normal modes of the mass and stiffness matrices, through the Cholesky factor of the
//! mass matrix.

// Comparisons are written `!(x > 0.0)` on purpose so that NaN fails them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::error::StructureError;
use super::matrix::Matrix;

// Cholesky factor L of a symmetric positive definite matrix (A = L Lᵀ).
fn cholesky(a: &Matrix) -> Option<Matrix> {
    let n = a.n;
    let mut l = Matrix::zeros(n);
    for j in 0..n {
        let mut d = a.get(j, j);
        for k in 0..j {
            d -= l.get(j, k).powi(2);
        }
        if !(d > 0.0) {
            return None;
        }
        let djj = d.sqrt();
        *l.at(j, j) = djj;
        for i in j + 1..n {
            let mut s = a.get(i, j);
            for k in 0..j {
                s -= l.get(i, k) * l.get(j, k);
            }
            *l.at(i, j) = s / djj;
        }
    }
    Some(l)
}

/// In-vacuo normal modes of (A, E): E x = ω² A x, via A = L Lᵀ and the symmetric
/// L⁻¹ E L⁻ᵀ. Returns ascending ω (rad/s) and mass-normalised shapes as columns.
pub fn normal_modes(a: &Matrix, e: &Matrix) -> Result<(Vec<f64>, Matrix), StructureError> {
    let n = a.n;
    let l = cholesky(a).ok_or(StructureError::MassNotPositive)?;
    // Linv by forward substitution.
    let mut linv = Matrix::zeros(n);
    for c in 0..n {
        for i in 0..n {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for k in 0..i {
                s -= l.get(i, k) * linv.get(k, c);
            }
            *linv.at(i, c) = s / l.get(i, i);
        }
    }
    let s = linv.mul(e).mul(&linv.transpose());
    let sym = faer::Mat::from_fn(n, n, |i, j| 0.5 * (s.get(i, j) + s.get(j, i)));
    let evd = sym
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|err| StructureError::Eigen(format!("{err:?}")))?;
    let mut omega = Vec::with_capacity(n);
    let mut shapes = Matrix::zeros(n);
    let u = evd.U();
    let lam = evd.S();
    let lt_inv = linv.transpose();
    for r in 0..n {
        let w2 = lam.column_vector()[r];
        if !(w2 > 0.0) {
            return Err(StructureError::StiffnessNotPositive);
        }
        omega.push(w2.sqrt());
        for i in 0..n {
            let mut v = 0.0;
            for k in 0..n {
                v += lt_inv.get(i, k) * u[(k, r)];
            }
            *shapes.at(i, r) = v;
        }
    }
    Ok((omega, shapes))
}
