//! Small dense linear algebra for the p-k inner loop (n ≤ a few tens, row-major slices), where
//! a general-purpose library's set-up cost would dominate.

// Comparisons are written `!(x > 0.0)` on purpose so that NaN fails them; the small dense
// matrix code indexes several arrays with one loop variable.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use faer::c64;
use smallvec::SmallVec;

/// Scratch copies of small matrices, on the stack up to 8 × 8 (the usual mode counts).
pub type Scratch<T> = SmallVec<[T; 64]>;

/// Solve `a x = rhs` in place for `ncols` right-hand sides stored row-major (n × ncols),
/// Gaussian elimination with partial pivoting on a copy of `a` (n × n). Returns false if
/// `a` is singular.
pub fn solve_real(a: &[f64], n: usize, rhs: &mut [f64], ncols: usize) -> bool {
    let mut m = a.to_vec();
    for col in 0..n {
        let (piv, best) = pivot(col, n, |r| m[r * n + col].abs());
        if !(best > 0.0) || !best.is_finite() {
            return false;
        }
        if piv != col {
            for j in 0..n {
                m.swap(col * n + j, piv * n + j);
            }
            for j in 0..ncols {
                rhs.swap(col * ncols + j, piv * ncols + j);
            }
        }
        let d = m[col * n + col];
        for r in col + 1..n {
            let f = m[r * n + col] / d;
            if f == 0.0 {
                continue;
            }
            for j in col..n {
                m[r * n + j] -= f * m[col * n + j];
            }
            for j in 0..ncols {
                rhs[r * ncols + j] -= f * rhs[col * ncols + j];
            }
        }
    }
    for col in (0..n).rev() {
        let d = m[col * n + col];
        for j in 0..ncols {
            let mut s = rhs[col * ncols + j];
            for k in col + 1..n {
                s -= m[col * n + k] * rhs[k * ncols + j];
            }
            rhs[col * ncols + j] = s / d;
        }
    }
    true
}

// Partial pivoting: the row r ≥ col whose entry in column col is largest by `size`, and that
// size (the first such row on ties).
#[inline(always)]
fn pivot(col: usize, n: usize, size: impl Fn(usize) -> f64) -> (usize, f64) {
    let mut piv = col;
    let mut best = size(col);
    for r in col + 1..n {
        let v = size(r);
        if v > best {
            best = v;
            piv = r;
        }
    }
    (piv, best)
}

/// Determinant of a real matrix (partial-pivot LU on a copy).
pub fn det_real(a: &[f64], n: usize) -> f64 {
    let mut m: Scratch<f64> = SmallVec::from_slice(a);
    let mut det = 1.0;
    for col in 0..n {
        let (piv, _) = pivot(col, n, |r| m[r * n + col].abs());
        if m[piv * n + col] == 0.0 {
            return 0.0;
        }
        if piv != col {
            for j in 0..n {
                m.swap(col * n + j, piv * n + j);
            }
            det = -det;
        }
        let d = m[col * n + col];
        det *= d;
        for r in col + 1..n {
            let f = m[r * n + col] / d;
            for j in col..n {
                m[r * n + j] -= f * m[col * n + j];
            }
        }
    }
    det
}

/// Newton correction for a root of det Z(p): returns 1/tr(Z⁻¹ Z') (so p ← p − that), using
/// d(ln det Z)/dp = tr(Z⁻¹ Z'). `z` is overwritten by its LU factors, `dz` by Z⁻¹Z'.
/// Returns None if Z is exactly singular (p is then a root).
pub fn newton_step(z: &mut [c64], dz: &mut [c64], n: usize) -> Option<c64> {
    for col in 0..n {
        let (piv, best) = pivot(col, n, |r| z[r * n + col].norm_sqr());
        if best == 0.0 {
            return None;
        }
        if piv != col {
            for j in 0..n {
                z.swap(col * n + j, piv * n + j);
                dz.swap(col * n + j, piv * n + j);
            }
        }
        let inv = z[col * n + col].inv();
        for r in col + 1..n {
            let f = z[r * n + col] * inv;
            for j in col + 1..n {
                let t = z[col * n + j];
                z[r * n + j] -= f * t;
            }
            for j in 0..n {
                let t = dz[col * n + j];
                dz[r * n + j] -= f * t;
            }
        }
    }
    // Back substitution: only the diagonal of Z⁻¹Z' is needed, but all columns are coupled
    // through the triangular solve, so solve fully (n is small).
    let mut trace = c64::new(0.0, 0.0);
    for col in (0..n).rev() {
        let inv = z[col * n + col].inv();
        for j in 0..n {
            let mut s = dz[col * n + j];
            for k in col + 1..n {
                s -= z[col * n + k] * dz[k * n + j];
            }
            dz[col * n + j] = s * inv;
        }
        trace += dz[col * n + col];
    }
    if trace.norm_sqr() == 0.0 || !trace.re.is_finite() || !trace.im.is_finite() {
        return None;
    }
    Some(trace.inv())
}

/// Solve `z x = rhs` in place (complex, partial pivoting; `z` is destroyed). Returns false if
/// `z` is exactly singular.
pub fn solve_complex(z: &mut [c64], rhs: &mut [c64], n: usize) -> bool {
    // Fixed sizes let the compiler unroll the small loops (the usual mode counts).
    match n {
        2 => solve_complex_fixed::<2>(z, rhs),
        3 => solve_complex_fixed::<3>(z, rhs),
        4 => solve_complex_fixed::<4>(z, rhs),
        5 => solve_complex_fixed::<5>(z, rhs),
        6 => solve_complex_fixed::<6>(z, rhs),
        8 => solve_complex_fixed::<8>(z, rhs),
        _ => solve_complex_any(z, rhs, n),
    }
}

fn solve_complex_fixed<const N: usize>(z: &mut [c64], rhs: &mut [c64]) -> bool {
    solve_complex_any(z, rhs, N)
}

// Gaussian elimination with partial pivoting, forward elimination then back substitution.
#[inline(always)]
fn solve_complex_any(z: &mut [c64], rhs: &mut [c64], n: usize) -> bool {
    if z.len() < n * n || rhs.len() < n {
        return false;
    }
    let z = &mut z[..n * n];
    let rhs = &mut rhs[..n];
    for col in 0..n {
        let (piv, best) = pivot(col, n, |r| z[r * n + col].norm_sqr());
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if piv != col {
            for j in col..n {
                z.swap(col * n + j, piv * n + j);
            }
            rhs.swap(col, piv);
        }
        // Eliminate below the pivot; the pivot's reciprocal is kept on the diagonal for the
        // back substitution.
        let (top, bottom) = z.split_at_mut((col + 1) * n);
        let inv = top[col * n + col].inv();
        top[col * n + col] = inv;
        let pivot_row = &top[col * n + col + 1..col * n + n];
        let (rhs_top, rhs_bottom) = rhs.split_at_mut(col + 1);
        let rc = rhs_top[col];
        for (row, b) in bottom.chunks_exact_mut(n).zip(rhs_bottom.iter_mut()) {
            let f = row[col] * inv;
            for (a, &t) in row[col + 1..].iter_mut().zip(pivot_row) {
                *a -= f * t;
            }
            *b -= f * rc;
        }
    }
    for col in (0..n).rev() {
        let row = &z[col * n..col * n + n];
        let mut s = rhs[col];
        for (a, x) in row[col + 1..].iter().zip(&rhs[col + 1..]) {
            s -= a * x;
        }
        rhs[col] = s * row[col];
    }
    true
}

/// A null vector of a (numerically) singular complex matrix: full-pivot LU, the smallest
/// pivot is last; solve U y = 0 with y_last = 1 and undo the column permutation.
pub fn null_vector(z: &mut [c64], n: usize, out: &mut [c64]) {
    let mut colperm: SmallVec<[usize; 8]> = (0..n).collect();
    for step in 0..n {
        let (mut pr, mut pc, mut best) = (step, step, -1.0);
        for r in step..n {
            for c in step..n {
                let v = z[r * n + c].norm_sqr();
                if v > best {
                    best = v;
                    pr = r;
                    pc = c;
                }
            }
        }
        if pr != step {
            for j in 0..n {
                z.swap(step * n + j, pr * n + j);
            }
        }
        if pc != step {
            for i in 0..n {
                z.swap(i * n + step, i * n + pc);
            }
            colperm.swap(step, pc);
        }
        if step + 1 == n || best == 0.0 {
            continue;
        }
        let inv = z[step * n + step].inv();
        for r in step + 1..n {
            let f = z[r * n + step] * inv;
            for j in step + 1..n {
                let t = z[step * n + j];
                z[r * n + j] -= f * t;
            }
        }
    }
    // Rank n−1: y_{n−1} = 1, back-substitute rows n−2 … 0 (rows with zero pivot get 0).
    let mut y: SmallVec<[c64; 8]> = smallvec::smallvec![c64::new(0.0, 0.0); n];
    y[n - 1] = c64::new(1.0, 0.0);
    for i in (0..n - 1).rev() {
        let mut s = c64::new(0.0, 0.0);
        for k in i + 1..n {
            s -= z[i * n + k] * y[k];
        }
        let d = z[i * n + i];
        y[i] = if d.norm_sqr() > 0.0 {
            s / d
        } else {
            c64::new(0.0, 0.0)
        };
    }
    for i in 0..n {
        out[colperm[i]] = y[i];
    }
}

/// Modal assurance criterion |uᴴv|²/((uᴴu)(vᴴv)) of two complex vectors.
pub fn mac(u: &[c64], v: &[c64]) -> f64 {
    let mut uv = c64::new(0.0, 0.0);
    let (mut uu, mut vv) = (0.0, 0.0);
    for (a, b) in u.iter().zip(v) {
        uv += a.conj() * b;
        uu += a.norm_sqr();
        vv += b.norm_sqr();
    }
    if uu == 0.0 || vv == 0.0 {
        return 0.0;
    }
    uv.norm_sqr() / (uu * vv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_solve_and_det() {
        let a = [4.0, 1.0, 2.0, 3.0];
        let mut rhs = [1.0, 2.0];
        assert!(solve_real(&a, 2, &mut rhs, 1));
        assert!((4.0 * rhs[0] + rhs[1] - 1.0).abs() < 1e-14);
        assert!((2.0 * rhs[0] + 3.0 * rhs[1] - 2.0).abs() < 1e-14);
        assert!((det_real(&a, 2) - 10.0).abs() < 1e-14);
    }

    #[test]
    fn newton_finds_root_of_diagonal_pencil() {
        // Z(p) = diag(p − 2, p + 1): from p = 1.9 Newton lands on 2.
        let mut p = c64::new(1.9, 0.1);
        for _ in 0..20 {
            let mut z = vec![p - 2.0, c64::new(0.0, 0.0), c64::new(0.0, 0.0), p + 1.0];
            let mut dz = vec![
                c64::new(1.0, 0.0),
                c64::new(0.0, 0.0),
                c64::new(0.0, 0.0),
                c64::new(1.0, 0.0),
            ];
            match newton_step(&mut z, &mut dz, 2) {
                Some(d) => p -= d,
                None => break,
            }
        }
        assert!((p - c64::new(2.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn null_vector_of_rank_one() {
        let mut z = vec![
            c64::new(1.0, 0.0),
            c64::new(2.0, 0.0),
            c64::new(2.0, 0.0),
            c64::new(4.0, 0.0),
        ];
        let mut v = vec![c64::new(0.0, 0.0); 2];
        null_vector(&mut z, 2, &mut v);
        assert!((v[0] + 2.0 * v[1]).norm() < 1e-14 * v[1].norm());
    }
}
