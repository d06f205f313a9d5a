//! Discretisation uncertainty from three systematically refined grids: the observed order,
//! Richardson extrapolation and the grid convergence index, following Celik, Ghia, Roache,
//! Freitas, Coleman & Raad (2008), "Procedure for estimation and reporting of uncertainty due
//! to discretization in CFD applications", J. Fluids Eng. 130(7), 078001 (its steps 1-5).
//!
//! Oscillatory convergence (the differences of successive grids change sign) is handled as the
//! procedure does: the sign s enters the equation of the order, and the classification is
//! reported with the numbers so a reader can judge them.

use serde::Serialize;

/// The factor of safety of a three-grid study (Celik et al., eq. 8).
pub const SAFETY_FACTOR: f64 = 1.25;

/// One grid's result: its cell count and the value of the quantity on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridValue {
    /// Number of cells N.
    pub cells: f64,
    /// The quantity φ on this grid.
    pub value: f64,
}

/// How the three values approach each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Convergence {
    /// Differences of one sign, shrinking with refinement.
    Monotonic,
    /// Differences of alternating sign, shrinking with refinement (s < 0).
    Oscillatory,
    /// Differences of one sign, growing with refinement: no extrapolation is meaningful.
    MonotonicDivergence,
    /// Differences of alternating sign, growing with refinement.
    OscillatoryDivergence,
}

impl Convergence {
    /// Whether the grids converge (the order and the index mean something).
    pub fn converges(self) -> bool {
        matches!(self, Convergence::Monotonic | Convergence::Oscillatory)
    }
}

/// The result of a three-grid study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridStudy {
    /// Refinement ratio r21 = h2/h1 (medium to fine).
    pub r21: f64,
    /// Refinement ratio r32 = h3/h2 (coarse to medium).
    pub r32: f64,
    /// How the values converge.
    pub convergence: Convergence,
    /// Observed (apparent) order p.
    pub order: f64,
    /// Richardson-extrapolated value φ_ext21.
    pub extrapolated: f64,
    /// Approximate relative error of the fine grid e_a21 = |(φ1 − φ2)/φ1|.
    pub approximate_error: f64,
    /// Extrapolated relative error e_ext21 = |(φ_ext21 − φ1)/φ_ext21|.
    pub extrapolated_error: f64,
    /// Fine-grid convergence index GCI_fine21 = 1.25 e_a21/(r21^p − 1), a fraction.
    pub gci_fine: f64,
    /// Fixed-point iterations the order took.
    pub iterations: u32,
}

/// Why a study could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GciError {
    /// The grids are not refined: cell counts must grow from coarse to fine.
    #[error(
        "expected cell counts growing from coarse to fine, found {coarse} ≥ {medium} or {medium} ≥ {fine}"
    )]
    NotRefined {
        /// Fine grid cells.
        fine: f64,
        /// Medium grid cells.
        medium: f64,
        /// Coarse grid cells.
        coarse: f64,
    },
    /// Two grids gave the same value: the order is undefined.
    #[error("two successive grids give the same value ({0}): the observed order is undefined")]
    NoDifference(f64),
    /// A value or a count is not a finite number.
    #[error("expected finite values and positive cell counts")]
    NotFinite,
    /// The fixed-point iteration of the order did not settle.
    #[error("the observed order did not converge in {0} iterations")]
    OrderDiverged(u32),
}

/// Representative cell size h = (1/N)^(1/D) of a grid of N cells in D dimensions (Celik eq. 1;
/// the domain volume cancels in every ratio).
pub fn cell_size(cells: f64, dimensions: u32) -> f64 {
    (1.0 / cells).powf(1.0 / f64::from(dimensions))
}

/// q(p) = ln((r21^p − s)/(r32^p − s)) (Celik eq. 3b).
fn q(p: f64, r21: f64, r32: f64, s: f64) -> f64 {
    ((r21.powf(p) - s) / (r32.powf(p) - s)).ln()
}

/// The observed order by fixed-point iteration of p = |ln|ε32/ε21| + q(p)| / ln r21 (Celik eq.
/// 3a), from p = 1; exact in one step for a constant ratio (q = 0).
fn observed_order(r21: f64, r32: f64, e21: f64, e32: f64) -> Result<(f64, u32), GciError> {
    const MAX_ITERATIONS: u32 = 200;
    let s = (e32 / e21).signum();
    let ln_ratio = (e32 / e21).abs().ln();
    let mut p = 1.0;
    for i in 1..=MAX_ITERATIONS {
        let next = (ln_ratio + q(p, r21, r32, s)).abs() / r21.ln();
        if !next.is_finite() {
            return Err(GciError::OrderDiverged(i));
        }
        if (next - p).abs() <= 1e-12 * next.max(1.0) {
            return Ok((next, i));
        }
        p = next;
    }
    Err(GciError::OrderDiverged(MAX_ITERATIONS))
}

/// Classify by the sign and size of ε32/ε21 (Celik: s < 0 is oscillatory; a ratio below 1 means
/// the differences grow with refinement).
fn classify(e21: f64, e32: f64) -> Convergence {
    let ratio = e32 / e21;
    match (ratio > 0.0, ratio.abs() > 1.0) {
        (true, true) => Convergence::Monotonic,
        (false, true) => Convergence::Oscillatory,
        (true, false) => Convergence::MonotonicDivergence,
        (false, false) => Convergence::OscillatoryDivergence,
    }
}

/// Evaluate a three-grid study in `dimensions` (2 or 3) dimensions.
pub fn three_grids(
    fine: GridValue,
    medium: GridValue,
    coarse: GridValue,
    dimensions: u32,
) -> Result<GridStudy, GciError> {
    let all = [fine, medium, coarse];
    if all
        .iter()
        .any(|g| !(g.value.is_finite() && g.cells.is_finite() && g.cells > 0.0))
    {
        return Err(GciError::NotFinite);
    }
    if !(fine.cells > medium.cells && medium.cells > coarse.cells) {
        return Err(GciError::NotRefined {
            fine: fine.cells,
            medium: medium.cells,
            coarse: coarse.cells,
        });
    }
    let [h1, h2, h3] = all.map(|g| cell_size(g.cells, dimensions));
    let (r21, r32) = (h2 / h1, h3 / h2);
    // ε21 = φ2 − φ1, ε32 = φ3 − φ2 (Celik eq. 2).
    let (e21, e32) = (medium.value - fine.value, coarse.value - medium.value);
    for e in [e21, e32] {
        if e == 0.0 {
            return Err(GciError::NoDifference(medium.value));
        }
    }
    let (order, iterations) = observed_order(r21, r32, e21, e32)?;
    let rp = r21.powf(order);
    // φ_ext21 = (r21^p φ1 − φ2)/(r21^p − 1) (Celik eq. 4).
    let extrapolated = (rp * fine.value - medium.value) / (rp - 1.0);
    // e_a21 = |(φ1 − φ2)/φ1|, e_ext21 = |(φ_ext21 − φ1)/φ_ext21|, GCI_fine21 = 1.25 e_a21/(r21^p − 1)
    // (Celik eq. 5-6).
    let approximate_error = ((fine.value - medium.value) / fine.value).abs();
    let extrapolated_error = ((extrapolated - fine.value) / extrapolated).abs();
    Ok(GridStudy {
        r21,
        r32,
        convergence: classify(e21, e32),
        order,
        extrapolated,
        approximate_error,
        extrapolated_error,
        gci_fine: SAFETY_FACTOR * approximate_error / (rp - 1.0),
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn g(cells: f64, value: f64) -> GridValue {
        GridValue { cells, value }
    }

    /// Celik et al. (2008), Table 1, first column (2D, N = 18 000, 8 000, 4 500):
    /// r21 = 1.5, r32 = 1.333, p = 1.53, φ_ext21 = 6.1685, e_a21 = 1.5 %, e_ext21 = 1.7 %,
    /// GCI_fine21 = 2.2 % (the paper's rounding).
    #[test]
    fn celik_table_1_monotonic_column() {
        let s = three_grids(g(18_000.0, 6.063), g(8_000.0, 5.972), g(4_500.0, 5.863), 2).unwrap();
        assert_eq!(s.convergence, Convergence::Monotonic);
        assert!((s.r21 - 1.5).abs() < 1e-12 && (s.r32 - 4.0 / 3.0).abs() < 1e-12);
        assert!((s.order - 1.53).abs() < 0.005, "p = {}", s.order);
        assert!((s.extrapolated - 6.1685).abs() < 5e-5, "{}", s.extrapolated);
        assert!((100.0 * s.approximate_error - 1.5).abs() < 0.05);
        assert!((100.0 * s.extrapolated_error - 1.7).abs() < 0.05);
        assert!((100.0 * s.gci_fine - 2.2).abs() < 0.05, "{}", s.gci_fine);
    }

    /// Celik et al. (2008), Table 1, third column (2D, N = 18 000, 4 500, 980), the oscillatory
    /// case: φ = 6.0042, 5.9624, 6.0909; φ_ext21 = 6.0269, e_a21 = 0.7 %, e_ext21 = 0.4 %,
    /// GCI_fine21 = 0.5 %.
    #[test]
    fn celik_table_1_oscillatory_column() {
        let s = three_grids(g(18_000.0, 6.0042), g(4_500.0, 5.9624), g(980.0, 6.0909), 2).unwrap();
        assert_eq!(s.convergence, Convergence::Oscillatory);
        assert!((s.r21 - 2.0).abs() < 1e-12);
        assert!((s.extrapolated - 6.0269).abs() < 5e-5, "{}", s.extrapolated);
        assert!((100.0 * s.approximate_error - 0.7).abs() < 0.05);
        assert!((100.0 * s.extrapolated_error - 0.4).abs() < 0.05);
        assert!((100.0 * s.gci_fine - 0.5).abs() < 0.05, "{}", s.gci_fine);
    }

    /// Celik et al. (2008), Table 1, second column (2D, N = 18 000, 4 500, 980), monotonic:
    /// φ = 10.7880, 10.7250, 10.6050; r21 = 2, r32 = 2.143, p = 0.75, φ_ext21 = 10.8801,
    /// e_a21 = 0.6 %, GCI_fine21 = 1.1 %. e_ext21 is checked against the paper's own φ_ext21 and
    /// φ1: (10.8801 − 10.7880)/10.8801 = 0.846 %.
    #[test]
    fn celik_table_1_second_column() {
        let s = three_grids(
            g(18_000.0, 10.7880),
            g(4_500.0, 10.7250),
            g(980.0, 10.6050),
            2,
        )
        .unwrap();
        assert_eq!(s.convergence, Convergence::Monotonic);
        assert!((s.r21 - 2.0).abs() < 1e-12 && (s.r32 - 2.143).abs() < 5e-4);
        assert!((s.order - 0.75).abs() < 0.005, "p = {}", s.order);
        assert!(
            (s.extrapolated - 10.8801).abs() < 5e-5,
            "{}",
            s.extrapolated
        );
        assert!((100.0 * s.approximate_error - 0.6).abs() < 0.05);
        let paper_e_ext = (10.8801 - 10.7880) / 10.8801;
        assert!((s.extrapolated_error - paper_e_ext).abs() < 5e-6);
        assert!((100.0 * s.gci_fine - 1.1).abs() < 0.05, "{}", s.gci_fine);
    }

    /// The oscillatory column's order: Celik eq. 3 with s = sign(ε32/ε21) = −1 and the absolute
    /// value, checked by its residual, against the order the paper's φ_ext21 = 6.0269 implies
    /// (r21^p = (φ2 − φ_ext)/(φ1 − φ_ext), p = 1.506 to the table's rounding), and against an
    /// order that ignored the sign (s = +1), which would differ.
    #[test]
    fn oscillatory_order_uses_the_sign_of_the_ratio() {
        let (phi1, phi2, phi3) = (6.0042, 5.9624, 6.0909);
        let s = three_grids(g(18_000.0, phi1), g(4_500.0, phi2), g(980.0, phi3), 2).unwrap();
        let (r21, r32) = (s.r21, s.r32);
        let (e21, e32) = (phi2 - phi1, phi3 - phi2);
        assert!(e32 / e21 < 0.0);
        let residual = |p: f64, sign: f64| {
            p - ((e32 / e21).abs().ln() + ((r21.powf(p) - sign) / (r32.powf(p) - sign)).ln()).abs()
                / r21.ln()
        };
        assert!(residual(s.order, -1.0).abs() < 1e-10, "{}", s.order);
        let implied = ((phi2 - 6.0269) / (phi1 - 6.0269)).log2();
        assert!((s.order - implied).abs() < 0.01, "{} vs {implied}", s.order);
        // With s = +1 the same equation has another root, far from this one.
        assert!(residual(s.order, 1.0).abs() > 0.05);
    }

    /// A second-order sequence with a constant ratio: φ_h = φ* + C h², r = 2 in 3D.
    #[test]
    fn exact_second_order_sequence_is_recovered() {
        let phi = |n: f64| 1.0 + 0.3 * cell_size(n, 3).powi(2);
        let (n1, n2, n3) = (512_000.0, 64_000.0, 8_000.0);
        let s = three_grids(g(n1, phi(n1)), g(n2, phi(n2)), g(n3, phi(n3)), 3).unwrap();
        assert!((s.order - 2.0).abs() < 1e-9, "{}", s.order);
        assert!((s.extrapolated - 1.0).abs() < 1e-12);
        assert_eq!(s.iterations, 2);
    }

    #[test]
    fn diverging_and_degenerate_studies_are_named() {
        let s = three_grids(g(8.0, 1.0), g(4.0, 1.1), g(2.0, 1.15), 1).unwrap();
        assert_eq!(s.convergence, Convergence::MonotonicDivergence);
        assert!(!s.convergence.converges());
        assert_eq!(
            three_grids(g(8.0, 1.0), g(4.0, 1.0), g(2.0, 1.1), 1),
            Err(GciError::NoDifference(1.0))
        );
        assert!(matches!(
            three_grids(g(4.0, 1.0), g(8.0, 1.1), g(2.0, 1.2), 1),
            Err(GciError::NotRefined { .. })
        ));
    }
}
