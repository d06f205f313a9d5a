//! The assumed modes of the Rayleigh-Ritz model: Wright & Cooper polynomials or clamped-free
//! beam eigenfunctions, with the roots of the clamped-free frequency equation.

use serde::Serialize;

/// Assumed-mode families for the Rayleigh-Ritz model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeFamily {
    /// Wright & Cooper polynomials φ_i = (y/L)^(i+1), ψ_j = (y/L)^j.
    Polynomial,
    /// Clamped-free beam eigenfunctions: bending cosh/cos form, torsion sin((2j − 1)πy/2L).
    BeamEigen,
}

/// Which assumed modes, and how many of each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct ModeSet {
    /// Mode family.
    pub family: ModeFamily,
    /// Number of bending modes.
    pub bending: usize,
    /// Number of torsion modes.
    pub torsion: usize,
}

/// Roots of cos(x) cosh(x) = −1 (clamped-free beam), by Newton from (2i − 1)π/2.
pub fn clamped_free_root(i: usize) -> f64 {
    let mut x = match i {
        1 => 1.875,
        2 => 4.694,
        _ => (2.0 * i as f64 - 1.0) * std::f64::consts::FRAC_PI_2,
    };
    // f = cos x + 1/cosh x, stable for large x; f' = −sin x − tanh x / cosh x.
    for _ in 0..50 {
        let f = x.cos() + 1.0 / x.cosh();
        let df = -x.sin() - x.tanh() / x.cosh();
        let dx = f / df;
        x -= dx;
        if dx.abs() < 1e-15 * x {
            break;
        }
    }
    x
}

/// Clamped-free bending eigenfunction φ(ξ) = cosh βy − cos βy − σ(sinh βy − sin βy) and its
/// second derivative d²φ/dy², with σ = (cosh βL + cos βL)/(sinh βL + sin βL). The growing
/// exponentials are cancelled analytically: cosh x − σ sinh x = ½eˣ(1 − σ) + ½e⁻ˣ(1 + σ) with
/// 1 − σ = (sin βL − cos βL − e^(−βL))/(sinh βL + sin βL), so it stays accurate for high modes.
pub(super) fn beam_bending(beta_l: f64, y: f64, l: f64) -> (f64, f64) {
    let bl = beta_l;
    let x = bl * y / l;
    let beta = bl / l;
    let e = (-bl).exp();
    // D = sinh βL + sin βL = ½ e^{βL} (1 − e^{−2βL} + 2 e^{−βL} sin βL).
    let dn = 1.0 - e * e + 2.0 * e * bl.sin();
    let one_minus_sigma_half_ex = (x - bl).exp() * (bl.sin() - bl.cos() - e) / dn;
    let sigma = 1.0 - 2.0 * (bl.sin() - bl.cos() - e) * e / dn;
    let hyper = one_minus_sigma_half_ex + 0.5 * (-x).exp() * (1.0 + sigma);
    let trig_value = -x.cos() + sigma * x.sin();
    let trig_curv = x.cos() - sigma * x.sin();
    (hyper + trig_value, beta * beta * (hyper + trig_curv))
}

// Bending shape i (1-based): value and second derivative at y of a beam of length L.
pub(super) fn bending_shape(
    family: ModeFamily,
    i: usize,
    y: f64,
    l: f64,
    roots: &[f64],
) -> (f64, f64) {
    match family {
        ModeFamily::Polynomial => {
            let e = (i + 1) as i32;
            let eta = y / l;
            (
                eta.powi(e),
                (e * (e - 1)) as f64 * eta.powi(e - 2) / (l * l),
            )
        }
        ModeFamily::BeamEigen => beam_bending(roots[i - 1], y, l),
    }
}

// Torsion shape j (1-based): value and first derivative.
pub(super) fn torsion_shape(family: ModeFamily, j: usize, y: f64, l: f64) -> (f64, f64) {
    match family {
        ModeFamily::Polynomial => {
            let e = j as i32;
            let eta = y / l;
            (eta.powi(e), e as f64 * eta.powi(e - 1) / l)
        }
        ModeFamily::BeamEigen => {
            let w = (2.0 * j as f64 - 1.0) * std::f64::consts::PI / (2.0 * l);
            ((w * y).sin(), w * (w * y).cos())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamped_free_roots_match_tables() {
        // Blevins, Formulas for natural frequency and mode shape, table 8-1.
        let table = [
            1.875_104_07,
            4.694_091_13,
            7.854_757_44,
            10.995_540_73,
            14.137_168_39,
        ];
        for (i, r) in table.iter().enumerate() {
            assert!((clamped_free_root(i + 1) - r).abs() < 1e-7);
        }
    }

    #[test]
    fn beam_eigenfunction_tip_value_is_two_and_root_clamped() {
        for i in 1..=12 {
            let bl = clamped_free_root(i);
            let (v0, _) = beam_bending(bl, 0.0, 1.0);
            let (vl, curv_tip) = beam_bending(bl, 1.0, 1.0);
            assert!(v0.abs() < 1e-10, "mode {i}: φ(0) = {v0}");
            assert!((vl.abs() - 2.0).abs() < 1e-8, "mode {i}: φ(L) = {vl}");
            // Free tip: zero bending moment.
            assert!(
                curv_tip.abs() < 1e-6 * bl * bl,
                "mode {i}: φ''(L) = {curv_tip}"
            );
        }
    }
}
