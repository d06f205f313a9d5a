//! Root finding at a new speed: continuation from the predicted root (inverse iteration, then
//! Newton), accepted when its eigenvector matches the previous speed's (MAC), with the full
//! eigen-solution as the fallback; and the first speed, started from the in-vacuo modes.

use faer::c64;

use super::error::FlutterError;
use super::linalg;
use super::settings::Tracking;
use super::system::{System, Work};
use super::tracks::{ModeIo, Root, pick_by_mac};
use crate::physics::aero::Aerodynamics;

impl<A: Aerodynamics> System<'_, A> {
    // Root of one mode at the first speed from its in-vacuo frequency and shape: one full
    // eigen-solution at the in-vacuo k picks the root by MAC, inverse iteration converges it
    // jointly with k; the full k iteration ([`Self::solve_full`]) when that fails.
    pub(super) fn solve_first(
        &self,
        v: f64,
        omega: f64,
        shape: &[c64],
        out: &mut [c64],
        w: &mut Work<A>,
    ) -> Result<Root, FlutterError> {
        let (k0, p_ref) = (omega * self.b / v, c64::new(0.0, omega));
        if self.settings.tracking == Tracking::Continuation {
            self.build(v, k0, w);
            let roots = self.eigen(v, w)?;
            if let Some(idx) = pick_by_mac(&roots, shape, p_ref) {
                let (p, q) = &roots[idx];
                let k = self.k_of(*p, v);
                let mut io = ModeIo {
                    previous: q,
                    out: &mut *out,
                    slope: &mut None,
                };
                if let Some(r) = self.solve_inverse_iteration(v, *p, k, &mut io, w)
                    && linalg::mac(out, q) >= self.settings.mac_threshold
                {
                    return Ok(r);
                }
            }
        }
        self.solve_full(v, k0, shape, p_ref, out, w)
    }

    // Root of one mode at speed v from a predicted (p, k) and the previous eigenvector.
    pub(super) fn solve_tracked(
        &self,
        v: f64,
        p_pred: c64,
        io: &mut ModeIo,
        w: &mut Work<A>,
        fallbacks: &mut usize,
    ) -> Result<Root, FlutterError> {
        let k_pred = self.k_of(p_pred, v);
        if self.settings.tracking == Tracking::Continuation {
            let oscillatory = p_pred.im > 0.0 && p_pred.im * p_pred.im > 1e-12 * p_pred.norm_sqr();
            if !oscillatory {
                // A real prediction: follow the real root first (k = 0, so C(0) = 1 and the
                // system is real); when that root is gone, the nudged start below finds the pair.
                let real = c64::new(p_pred.re, 0.0);
                if let Some(r) = self.solve_inverse_iteration(v, real, 0.0, io, w)
                    && linalg::mac(io.out, io.previous) >= self.settings.mac_threshold
                {
                    return Ok(r);
                }
            }
            // A real prediction is nudged off the axis so Newton can reach a complex root too.
            let start = if oscillatory {
                p_pred
            } else {
                p_pred + c64::new(0.0, 1e-3 * p_pred.norm().max(1e-9))
            };
            let found = self
                .solve_inverse_iteration(v, start, k_pred, io, w)
                .or_else(|| self.solve_newton_joint(v, start, k_pred, io.out, w))
                .or_else(|| self.solve_newton(v, start, k_pred, io.out, w));
            if let Some(r) = found
                && linalg::mac(io.out, io.previous) >= self.settings.mac_threshold
            {
                return Ok(r);
            }
            *fallbacks += 1;
        }
        self.solve_full(v, k_pred, io.previous, p_pred, io.out, w)
    }
}
