//! Ruhe's nonlinear inverse iteration on Z(p) = p²M + pC + K, converged jointly with k: the
//! first try of continuation (one complex LU per step, the eigenvector comes with it).

use faer::c64;

use super::k_iteration::SettledKUpdate;
use super::linalg;
use super::newton::onto_upper_half_plane;
use super::system::{System, Work};
use super::tracks::{ModeIo, Root};
use crate::physics::aero::Aerodynamics;

// The eigenvector iterate x, normalised to 1 at its entry s, and the work vector u.
struct Iterate<'x> {
    x: &'x mut [c64],
    u: &'x mut [c64],
    s: usize,
}

impl<A: Aerodynamics> System<'_, A> {
    // Ruhe's nonlinear inverse iteration (Newton for the eigenpair), jointly with k ← Im(p)·b/V:
    // u = Z(p)⁻¹ Z'(p) x, p ← p − x_s/u_s, x ← u/u_s with x normalised at its largest entry s.
    // One LU per step and the eigenvector comes with it. None when it does not settle.
    pub(super) fn solve_inverse_iteration(
        &self,
        v: f64,
        p0: c64,
        k0: f64,
        io: &mut ModeIo,
        w: &mut Work<A>,
    ) -> Option<Root> {
        let n = self.n;
        let (x0, x) = (io.previous, &mut *io.out);
        let s = (0..n).max_by(|&a, &b| x0[a].norm_sqr().total_cmp(&x0[b].norm_sqr()))?;
        if x0[s].norm_sqr() == 0.0 {
            return None;
        }
        let scale = x0[s].inv();
        for (xi, &c) in x.iter_mut().zip(x0) {
            *xi = c * scale;
        }
        let mut u = std::mem::take(&mut w.u);
        u.clear();
        u.resize(n, c64::new(0.0, 0.0));
        let mut it = Iterate { x, u: &mut u, s };
        let found = self.inverse_iteration_steps(v, (p0, k0), &mut it, io.slope, w);
        w.u = u;
        found.map(|(p, k)| Root {
            p,
            k,
            converged: true,
        })
    }

    // The steps of [`Self::solve_inverse_iteration`] from (p0, k0); the converged (p, k) or None.
    fn inverse_iteration_steps(
        &self,
        v: f64,
        (p0, k0): (c64, f64),
        it: &mut Iterate,
        slope: &mut Option<c64>,
        w: &mut Work<A>,
    ) -> Option<(c64, f64)> {
        let (mut p, mut k) = (p0, k0);
        let mut built_k = f64::NAN;
        let mut k_update = SettledKUpdate::default();
        let unsteady = self.aero.depends_on_k();
        for _ in 0..16 {
            if built_k != k {
                self.build(v, k, w);
                built_k = k;
            }
            let d = self.ruhe_step(p, it, w);
            p -= d;
            p = onto_upper_half_plane(p)?;
            let k_new = self.k_of(p, v);
            let dn = d.norm_sqr();
            // Quadratic convergence: after a step of relative size 1e-6 the error is ~1e-12.
            if dn <= 1e-12 * p.norm_sqr() && (!unsteady || self.k_close(k_new, k)) {
                return Some((p, k_new));
            }
            // Secant on k once the p step is below 1 % (its error is then ~1e-4 of the k
            // change): near k → 0 the plain substitution k ← k_new contracts only by ~0.7 per
            // step because of C(k)'s logarithmic slope, and would run out of iterations.
            if dn > 1e-4 * p.norm_sqr() || !unsteady {
                k = k_new;
                continue;
            }
            (p, k) = k_update.next((self.b, v), (p, k), k_new, slope);
        }
        None
    }

    // One step at p: Z(p) into w.z, u = Z(p)⁻¹ Z'(p) x with Z' = 2pM + C, x ← u/u_s; returns
    // the correction 1/u_s of p (0 when Z is singular or u_s = 0, x then unchanged).
    fn ruhe_step(&self, p: c64, it: &mut Iterate, w: &mut Work<A>) -> c64 {
        let n = self.n;
        let (x, u) = (&mut *it.x, &mut *it.u);
        let (p2, p_twice) = (p * p, 2.0 * p);
        let rows =
            w.z.chunks_exact_mut(n)
                .zip(w.m.chunks_exact(n))
                .zip(w.c.chunks_exact(n).zip(w.k.chunks_exact(n)));
        for (((zr, mr), (cr, kr)), ui) in rows.zip(u.iter_mut()) {
            let mut acc = c64::new(0.0, 0.0);
            for ((z, &m), ((&c, &kk), &xj)) in
                zr.iter_mut().zip(mr).zip(cr.iter().zip(kr).zip(x.iter()))
            {
                *z = p2 * m + p * c + kk;
                acc += (p_twice * m + c) * xj;
            }
            *ui = acc;
        }
        if linalg::solve_complex(&mut w.z, u, n) && u[it.s].norm_sqr() > 0.0 {
            let inv = u[it.s].inv();
            for (xi, ui) in x.iter_mut().zip(u.iter()) {
                *xi = ui * inv;
            }
            inv
        } else {
            c64::new(0.0, 0.0)
        }
    }
}
