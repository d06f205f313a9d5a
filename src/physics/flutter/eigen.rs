//! The full state-space eigen-solution: every root of the system at one (V, k), and the k
//! iteration that picks one mode's root among them by MAC (the `FullEigen` tracking and the
//! fallback of continuation).

use faer::c64;

use super::error::FlutterError;
use super::k_iteration::KIteration;
use super::linalg;
use super::system::{System, Work};
use super::tracks::{Root, pick_by_mac};
use crate::physics::aero::Aerodynamics;

impl<A: Aerodynamics> System<'_, A> {
    // All roots with Im p ≥ 0 of the state-space matrix [[0, I], [−M⁻¹K, −M⁻¹C]], with q-parts.
    pub(super) fn eigen(&self, v: f64, w: &Work<A>) -> Result<Vec<(c64, Vec<c64>)>, FlutterError> {
        let n = self.n;
        // M⁻¹ by solving M X = I.
        let mut minv = vec![0.0; n * n];
        for i in 0..n {
            minv[i * n + i] = 1.0;
        }
        if !linalg::solve_real(&w.m, n, &mut minv, n) {
            return Err(FlutterError::SingularMass { speed: v });
        }
        let prod = |a: &[c64], i: usize, j: usize| -> c64 {
            let mut s = c64::new(0.0, 0.0);
            for l in 0..n {
                s += minv[i * n + l] * a[l * n + j];
            }
            s
        };
        let zero = c64::new(0.0, 0.0);
        let s = faer::Mat::from_fn(2 * n, 2 * n, |i, j| {
            if i < n {
                if j == i + n { c64::new(1.0, 0.0) } else { zero }
            } else if j < n {
                -prod(&w.k, i - n, j)
            } else {
                -prod(&w.c, i - n, j - n)
            }
        });
        let evd = s.eigen().map_err(|e| FlutterError::Eigen {
            speed: v,
            reason: format!("{e:?}"),
        })?;
        let vals = evd.S().column_vector();
        let vecs = evd.U();
        let mut out = Vec::with_capacity(2 * n);
        for r in 0..2 * n {
            let p = vals[r];
            if p.im < -1e-12 * p.norm() {
                continue;
            }
            let q: Vec<c64> = (0..n).map(|i| vecs[(i, r)]).collect();
            out.push((c64::new(p.re, p.im.max(0.0)), q));
        }
        Ok(out)
    }

    // Full eigen-solution per k iteration, root chosen by MAC with `reference` (ties: nearest p).
    pub(super) fn solve_full(
        &self,
        v: f64,
        k_start: f64,
        reference: &[c64],
        p_ref: c64,
        out: &mut [c64],
        w: &mut Work<A>,
    ) -> Result<Root, FlutterError> {
        let mut k = k_start;
        let mut best = None;
        let mut kit = KIteration::default();
        for _ in 0..self.settings.max_iterations {
            self.build(v, k, w);
            let roots = self.eigen(v, w)?;
            let Some(idx) = pick_by_mac(&roots, reference, p_ref) else {
                return Err(FlutterError::Eigen {
                    speed: v,
                    reason: "no eigenvalue with Im p ≥ 0".into(),
                });
            };
            let (p, q) = &roots[idx];
            let (p, k_new) = (*p, self.k_of(*p, v));
            let done = !self.aero.depends_on_k() || self.k_close(k_new, k);
            out.copy_from_slice(q);
            best = Some(Root {
                p,
                k: k_new,
                converged: done,
            });
            if done {
                break;
            }
            k = kit.next(k, k_new);
        }
        best.ok_or(FlutterError::Eigen {
            speed: v,
            reason: "no iteration ran (max_iterations = 0)".into(),
        })
    }
}
