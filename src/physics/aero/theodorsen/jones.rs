//! R.T. Jones' two-lag approximation of Theodorsen's function and the same fit of Wagner's
//! indicial lift function.

use faer::c64;

/// R.T. Jones' two-term fit (A_k, b_k), shared by his C(k) and by Wagner's indicial function.
pub const JONES_TERMS: [(f64, f64); 2] = [(0.165, 0.0455), (0.335, 0.3)];

/// R.T. Jones: C(k) ≈ 1 − Σ A_k/(1 − i b_k/k) = 1 − 0.165/(1 − 0.0455 i/k) − 0.335/(1 − 0.3 i/k).
pub fn theodorsen_jones(k: f64) -> c64 {
    if k <= 0.0 {
        return c64::new(1.0, 0.0);
    }
    JONES_TERMS.iter().fold(c64::new(1.0, 0.0), |c, &(a, b)| {
        c - a / c64::new(1.0, -b / k)
    })
}

/// Wagner's indicial lift function (R.T. Jones' fit): φ(s) = 1 − Σ A_k e^(−b_k s),
/// s = 2Ut/c semi-chords travelled; the step response of the lift that C(k) describes in frequency.
pub fn wagner(s: f64) -> f64 {
    JONES_TERMS
        .iter()
        .fold(1.0, |phi, &(a, b)| phi - a * (-b * s).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wagner_function_textbook_values() {
        // φ(0) = 1/2 (half the steady lift at once), φ → 1.
        assert!((wagner(0.0) - 0.5).abs() < 1e-12);
        assert!((wagner(1e4) - 1.0).abs() < 1e-12);
        // Jones' fit at s = 10 semi-chords: 1 − 0.165e^−0.455 − 0.335e^−3 ≈ 0.8786.
        assert!((wagner(10.0) - 0.8786).abs() < 1e-4);
    }

    #[test]
    fn jones_limits() {
        assert!((theodorsen_jones(1e-9) - c64::new(1.0, 0.0)).norm() < 1e-6);
        assert!((theodorsen_jones(1e9) - c64::new(0.5, 0.0)).norm() < 1e-6);
    }
}
