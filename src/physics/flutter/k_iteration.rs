//! The update of the reduced frequency k in the p-k iteration: the root p(k) of each k gives
//! k_new = Im p(k)·b/V, and k is converged when g(k) = k_new − k vanishes.

// Comparisons are written `!(x > 0.0)` on purpose so that NaN fails them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use faer::c64;

/// The k update of the p-k iteration: a secant step on g(k) = Im(p(k))·b/V − k, clamped to
/// k ≥ 0, after a first fixed-point step. Plain fixed-point iteration diverges for heavily
/// damped, slow roots because C(k) has a logarithmic slope as k → 0 (dg/dk > 1 there).
#[derive(Default)]
pub(super) struct KIteration {
    last: Option<(f64, f64)>,
}

impl KIteration {
    // Secant k − g (k − k₀)/(g − g₀) on g = k_new − k; the fixed point k_new first.
    pub(super) fn next(&mut self, k: f64, k_new: f64) -> f64 {
        let g = k_new - k;
        let proposal = match self.last {
            Some((k0, g0)) if (g - g0).abs() > 0.0 => k - g * (k - k0) / (g - g0),
            _ => k_new,
        };
        self.last = Some((k, g));
        if proposal.is_finite() {
            proposal.max(0.0)
        } else {
            k_new
        }
    }
}

/// The k update of inverse iteration once p has settled for its k: a Newton step on
/// g(k) = Im p(k)·b/V − k with the mode's dp/dk (measured from two settled steps of this
/// iteration, or remembered from the previous speed), p moved along it; the secant of
/// [`KIteration`] while there is none or the Newton step is refused.
#[derive(Default)]
pub(super) struct SettledKUpdate {
    secant: KIteration,
    // (k, p) of the last step whose p had settled for its k: two of them give dp/dk.
    settled: Option<(f64, c64)>,
}

impl SettledKUpdate {
    // The next (p, k) from the settled p at k, k_new = Im p·b/V and the mode's dp/dk `slope`
    // (updated here when this iteration measures a new one).
    pub(super) fn next(
        &mut self,
        (b, v): (f64, f64),
        (p, k): (c64, f64),
        k_new: f64,
        slope: &mut Option<c64>,
    ) -> (c64, f64) {
        if let Some((ka, pa)) = self.settled
            && k != ka
        {
            *slope = Some((p - pa) / (k - ka));
        }
        self.settled = Some((k, p));
        match slope.and_then(|sl| k_newton(b, v, k, k_new, sl).map(|kn| (sl, kn))) {
            Some((sl, kn)) => {
                let mut p = p + sl * (kn - k);
                p.im = p.im.max(0.0);
                (p, kn)
            }
            None => (p, self.secant.next(k, k_new)),
        }
    }
}

// Newton step k − g/g' on g(k) = Im p(k)·b/V − k (g = k_new − k, g' = Im(dp/dk)·b/V − 1);
// None when g' is near zero, k would turn negative or move by more than 1 % (a stale
// slope far from the root); the secant takes over then.
fn k_newton(b: f64, v: f64, k: f64, k_new: f64, slope: c64) -> Option<f64> {
    let dg = slope.im * b / v - 1.0;
    if !(dg.abs() > 1e-3) {
        return None;
    }
    let kn = k - (k_new - k) / dg;
    (kn.is_finite() && kn >= 0.0 && (kn - k).abs() <= 0.01 * k.max(1e-6)).then_some(kn)
}
