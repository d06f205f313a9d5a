//! Exact C(k) by quintic Hermite interpolation in a table of exact values, C' and C'' (64 nodes
//! per octave of k), far cheaper than the Bessel functions in the p-k inner loop.

// Comparisons are written `!(x > 0.0)` on purpose so that NaN fails them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use faer::c64;

use super::exact::{theodorsen_exact, theodorsen_exact_derivatives};

/// Octaves of k covered by [`theodorsen_tabulated`]: 2⁻³⁰ ≈ 9·10⁻¹⁰ to 2¹⁰ = 1024.
const TABLE_OCTAVES: (i32, i32) = (-30, 10);
/// Nodes per octave of the table (uniform in k within an octave: spacing 2^e/64).
const TABLE_PER_OCTAVE: usize = 64;

/// Exact C(k), C'(k), C''(k) at the table's nodes k_j = 2^e (1 + i/64), built on first use
/// (2 561 nodes, 123 kB, about 0.3 ms).
struct TheodorsenTable {
    nodes: Vec<[c64; 3]>,
}

impl TheodorsenTable {
    // [C, C', C''] exact at k_j = 2^e (1 + i/64), e from the first octave to the last.
    fn build() -> Self {
        let (lo, hi) = TABLE_OCTAVES;
        let m = TABLE_PER_OCTAVE;
        let count = (hi - lo) as usize * m + 1;
        let nodes = (0..count)
            .map(|j| {
                let e = lo + (j / m) as i32;
                let k = 2f64.powi(e) * (1.0 + (j % m) as f64 / m as f64);
                let (c, c1, c2) = theodorsen_exact_derivatives(k)
                    .expect("C(k) is finite and smooth for 1e-9 < k < 2e3");
                [c, c1, c2]
            })
            .collect();
        Self { nodes }
    }
}

/// C(k) as [`theodorsen_exact`], by quintic Hermite interpolation (C, C', C'' at both ends of
/// the interval) in the table of exact values, from the Bessel functions outside its range.
/// Error ≤ h⁶ max|C⁽⁶⁾|/46080 with h = k/64 to k/128: below 10⁻¹³ relative (see the test).
pub fn theodorsen_tabulated(k: f64) -> c64 {
    static TABLE: std::sync::OnceLock<TheodorsenTable> = std::sync::OnceLock::new();
    let (lo, hi) = TABLE_OCTAVES;
    // k = 2^e (1 + f), f in [0, 1), read off the bits (normal numbers only: e ≥ −1022).
    let bits = k.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32 - 1023;
    if !(k > 0.0) || e < lo || e >= hi {
        return theodorsen_exact(k);
    }
    let m = TABLE_PER_OCTAVE as f64;
    let f = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52)) - 1.0;
    let s = f * m;
    let i = (s as usize).min(TABLE_PER_OCTAVE - 1);
    let t = s - i as f64;
    let j = (e - lo) as usize * TABLE_PER_OCTAVE + i;
    let table = TABLE.get_or_init(TheodorsenTable::build);
    let ([c0, d0, s0], [c1, d1, s1]) = (table.nodes[j], table.nodes[j + 1]);
    let h = 2f64.powi(e) / m;
    quintic_hermite(t, h, (c0, d0, s0), (c1, d1, s1))
}

// Quintic Hermite interpolant on [x₀, x₀ + h] at x₀ + th from values, first and second
// derivatives at both ends.
fn quintic_hermite(t: f64, h: f64, a: (c64, c64, c64), b: (c64, c64, c64)) -> c64 {
    let (t2, t3) = (t * t, t * t * t);
    let (t4, t5) = (t3 * t, t3 * t2);
    let h00 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5;
    let h10 = t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5;
    let h20 = 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5);
    let h01 = 1.0 - h00;
    let h11 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5;
    let h21 = 0.5 * (t3 - 2.0 * t4 + t5);
    a.0 * h00
        + a.1 * (h10 * h)
        + a.2 * (h20 * h * h)
        + b.0 * h01
        + b.1 * (h11 * h)
        + b.2 * (h21 * h * h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabulated_matches_bessel_to_1e13() {
        // Dense pseudo-random sample over the whole table range and across octave edges.
        let mut worst: f64 = 0.0;
        let mut x = 0.5f64;
        for i in 0..200_000 {
            x = (x * 3.987654321 + 0.123456789).fract();
            let k = 2f64.powf(-30.0 + 40.0 * x);
            let exact = theodorsen_exact(k);
            let err = (theodorsen_tabulated(k) - exact).norm() / exact.norm();
            worst = worst.max(err);
            if i % 1000 == 0 {
                // Exactly on a node and just below an octave edge.
                let node = 2f64.powi((i / 1000) % 40 - 30);
                for kk in [node, node * (1.0 - 1e-15), node * 1.015625] {
                    let e = theodorsen_exact(kk);
                    worst = worst.max((theodorsen_tabulated(kk) - e).norm() / e.norm());
                }
            }
        }
        // Measured 1.7e-14 (interpolation-limited: 1.0e-12 with 32 nodes per octave, ∝ h⁶).
        assert!(worst <= 1e-13, "worst relative error {worst:e}");
        // Outside the table: the Bessel functions themselves.
        for k in [0.0, 1e-12, 1024.0, 1e5] {
            assert_eq!(theodorsen_tabulated(k), theodorsen_exact(k));
        }
        assert!(theodorsen_tabulated(f64::NAN).re.is_nan());
    }
}
