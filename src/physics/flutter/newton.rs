//! Newton's method on det Z(p), inside the k iteration or jointly with it: the second and third
//! tries of continuation after inverse iteration.

use faer::c64;

use super::k_iteration::KIteration;
use super::linalg;
use super::system::{System, Work};
use super::tracks::Root;
use crate::physics::aero::Aerodynamics;

impl<A: Aerodynamics> System<'_, A> {
    // Newton on det Z(p) inside the k iteration; None when it fails (caller falls back).
    pub(super) fn solve_newton(
        &self,
        v: f64,
        p0: c64,
        k0: f64,
        out: &mut [c64],
        w: &mut Work<A>,
    ) -> Option<Root> {
        let n = self.n;
        let mut p = p0;
        let mut k = k0;
        let mut kit = KIteration::default();
        for _ in 0..self.settings.max_iterations {
            self.build(v, k, w);
            let mut ok = false;
            for _ in 0..40 {
                self.fill_z(p, w);
                match linalg::newton_step(&mut w.z, &mut w.dz, n) {
                    None => {
                        ok = true;
                        break;
                    }
                    Some(d) => {
                        p -= d;
                        if !(p.re.is_finite() && p.im.is_finite()) {
                            return None;
                        }
                        if d.norm_sqr() <= 1e-26 * p.norm_sqr() {
                            ok = true;
                            break;
                        }
                    }
                }
            }
            if !ok {
                return None;
            }
            // With complex aerodynamics a root below the real axis belongs to C(−k) = C̄(k), not
            // to this system: only a real root (Im p ≈ 0) is acceptable there.
            if p.im < 0.0 {
                if p.im.abs() <= 1e-9 * p.norm() {
                    p.im = 0.0;
                } else {
                    return None;
                }
            }
            let k_new = self.k_of(p, v);
            if !self.aero.depends_on_k() || self.k_close(k_new, k) {
                return Some(self.root_with_vector(p, k_new, out, w));
            }
            k = kit.next(k, k_new);
        }
        None
    }

    // Simultaneous iteration: one Newton step on det Z(p; k) per update k ← Im(p)·b/V. With a
    // good predictor both settle in a few steps; None when it does not (caller falls back).
    pub(super) fn solve_newton_joint(
        &self,
        v: f64,
        p0: c64,
        k0: f64,
        out: &mut [c64],
        w: &mut Work<A>,
    ) -> Option<Root> {
        let n = self.n;
        let mut p = p0;
        let mut k = k0;
        let mut built_k = f64::NAN;
        let mut kit = KIteration::default();
        for _ in 0..12 {
            if built_k != k {
                self.build(v, k, w);
                built_k = k;
            }
            self.fill_z(p, w);
            let d = linalg::newton_step(&mut w.z, &mut w.dz, n).unwrap_or(c64::new(0.0, 0.0));
            p -= d;
            p = onto_upper_half_plane(p)?;
            let k_new = self.k_of(p, v);
            let small_step = d.norm_sqr() <= 1e-22 * p.norm_sqr();
            if small_step && (!self.aero.depends_on_k() || self.k_close(k_new, k)) {
                return Some(self.root_with_vector(p, k_new, out, w));
            }
            // Secant on k once p has settled for this k, plain substitution before.
            k = if d.norm_sqr() <= 1e-12 * p.norm_sqr() {
                kit.next(k, k_new)
            } else {
                k_new
            };
        }
        None
    }

    // The converged root p at k with its eigenvector, the null vector of Z(p), into `out`.
    fn root_with_vector(&self, p: c64, k: f64, out: &mut [c64], w: &mut Work<A>) -> Root {
        self.fill_z(p, w);
        linalg::null_vector(&mut w.z, self.n, out);
        Root {
            p,
            k,
            converged: true,
        }
    }
}

// A root of Z(p) = p²M + pC + K is kept with Im p ≥ 0: one slightly below the real axis is
// the k → 0 limit of a real root and is put on the axis (k = 0 then makes the matrices real);
// one far below, or not finite, is rejected (None).
pub(super) fn onto_upper_half_plane(p: c64) -> Option<c64> {
    if !(p.re.is_finite() && p.im.is_finite()) || (p.im < 0.0 && p.im * p.im > 1e-6 * p.norm_sqr())
    {
        return None;
    }
    Some(c64::new(p.re, p.im.max(0.0)))
}
