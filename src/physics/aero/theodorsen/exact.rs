//! The exact Theodorsen function from the Bessel functions of `libm`, with its derivatives.

// Comparisons are written `!(x > 0.0)` on purpose so that NaN fails them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use faer::c64;

/// Theodorsen's function C(k) = H₁⁽²⁾(k)/(H₁⁽²⁾(k) + i H₀⁽²⁾(k)), H_n⁽²⁾ = J_n − iY_n; C(0) = 1.
pub fn theodorsen_exact(k: f64) -> c64 {
    if k <= 0.0 {
        return c64::new(1.0, 0.0);
    }
    let h1 = c64::new(libm::j1(k), -libm::y1(k));
    let h0 = c64::new(libm::j0(k), -libm::y0(k));
    h1 / (h1 + c64::new(0.0, 1.0) * h0)
}

/// C(k) with its first two derivatives (C, dC/dk, d²C/dk²) for k > 0, from H₀' = −H₁ and
/// H₁' = H₀ − H₁/k: C' = i N/D², C'' = i (N'D − 2ND')/D³ with D = H₁ + iH₀,
/// N = H₀² − H₀H₁/k + H₁², N' = (2H₀H₁/k − H₀² − H₁²)/k, D' = H₀ − H₁/k − iH₁.
/// `None` for k ≤ 0 or a non-finite result (the logarithmic singularity at k = 0).
pub fn theodorsen_exact_derivatives(k: f64) -> Option<(c64, c64, c64)> {
    if !(k > 0.0) {
        return None;
    }
    let i = c64::new(0.0, 1.0);
    let h1 = c64::new(libm::j1(k), -libm::y1(k));
    let h0 = c64::new(libm::j0(k), -libm::y0(k));
    let d = h1 + i * h0;
    let n = h0 * h0 - h0 * h1 / k + h1 * h1;
    let dn = (2.0 * h0 * h1 / k - h0 * h0 - h1 * h1) / k;
    let dd = h0 - h1 / k - i * h1;
    let c = h1 / d;
    let c1 = i * n / (d * d);
    let c2 = i * (dn * d - 2.0 * n * dd) / (d * d * d);
    let finite = |z: c64| z.re.is_finite() && z.im.is_finite();
    (finite(c) && finite(c1) && finite(c2)).then_some((c, c1, c2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_derivatives_match_finite_differences() {
        for &k in &[1e-3, 0.05, 0.4, 1.7, 2.5, 10.0] {
            let (c, c1, c2) = theodorsen_exact_derivatives(k).unwrap();
            assert_eq!(c, theodorsen_exact(k));
            // Central differences, step 1e-4 k: truncation ~1e-8 relative.
            let h = 1e-4 * k;
            let fd1 = (theodorsen_exact(k + h) - theodorsen_exact(k - h)) / (2.0 * h);
            let fd2 = (theodorsen_exact(k + h) - 2.0 * c + theodorsen_exact(k - h)) / (h * h);
            assert!(
                (fd1 - c1).norm() <= 1e-6 * c1.norm(),
                "k = {k}: {fd1} vs {c1}"
            );
            assert!(
                (fd2 - c2).norm() <= 1e-3 * c2.norm(),
                "k = {k}: {fd2} vs {c2}"
            );
        }
        assert!(theodorsen_exact_derivatives(0.0).is_none());
    }

    #[test]
    fn exact_high_frequency_limit_is_one_half() {
        assert!((theodorsen_exact(200.0) - c64::new(0.5, 0.0)).norm() < 1e-3);
    }
}
