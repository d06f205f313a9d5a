//! Damping crossings: the speeds where an oscillatory mode's damping changes sign (onsets and
//! re-stabilisations), refined on the p-k solution itself.

use faer::c64;

use super::error::FlutterError;
use super::results::{Crossing, CrossingKind};
use super::system::{System, Work};
use super::tracks::{ModeIo, Root, Track};
use crate::physics::aero::Aerodynamics;

/// Every crossing of every mode: a change from positive to non-positive damping (onset) or
/// back (re-stabilisation) between two speeds where the mode is oscillatory, refined; sorted by
/// ascending speed. `slopes` are the modes' last dp/dk (each refinement starts from them).
pub(super) fn find_crossings<A: Aerodynamics>(
    sys: &System<A>,
    tracks: &[Track],
    speeds: &[f64],
    slopes: &[Option<c64>],
    w: &mut Work<A>,
) -> Result<Vec<Crossing>, FlutterError> {
    let mut crossings = Vec::new();
    for (r, track) in tracks.iter().enumerate() {
        for j in 1..speeds.len() {
            let (lo, hi) = (&track.roots[j - 1], &track.roots[j]);
            let Some(kind) = crossing_kind(lo, hi) else {
                continue;
            };
            let mut slope = slopes[r];
            let (speed, root) = refine_crossing(
                sys,
                (speeds[j - 1], lo, track.vector(j - 1)),
                (speeds[j], hi),
                &mut slope,
                w,
            )?;
            crossings.push(Crossing {
                speed,
                frequency_rad_s: root.p.im,
                k: root.k,
                mode: r,
                kind,
            });
        }
    }
    crossings.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(crossings)
}

/// The crossing between two successive roots of one mode, if both are oscillatory and the
/// damping changes sign (ζ ≤ 0 counts as unstable).
fn crossing_kind(lo: &Root, hi: &Root) -> Option<CrossingKind> {
    let oscillatory = lo.p.im > 0.0 && hi.p.im > 0.0;
    let (a, b) = (lo.damping() > 0.0, hi.damping() > 0.0);
    match (oscillatory, a, b) {
        (true, true, false) => Some(CrossingKind::Onset),
        (true, false, true) => Some(CrossingKind::Restabilisation),
        _ => None,
    }
}

// Illinois (modified regula falsi) on ζ(V) = 0 of one mode, each evaluation a p-k solution;
// the speed found and the root there.
fn refine_crossing<A: Aerodynamics>(
    sys: &System<A>,
    lo: (f64, &Root, &[c64]),
    hi: (f64, &Root),
    slope: &mut Option<c64>,
    w: &mut Work<A>,
) -> Result<(f64, Root), FlutterError> {
    let (va, ra, vec_a) = lo;
    let (vb, rb) = hi;
    let (mut a, mut fa) = (va, ra.damping());
    let (mut b, mut fb) = (vb, rb.damping());
    let mut best = *rb;
    let mut out = vec![c64::new(0.0, 0.0); vec_a.len()];
    let mut best_v = vb;
    let mut dummy = 0usize;
    let tol = sys.settings.refine_tolerance;
    for _ in 0..200 {
        let mut c = b - fb * (b - a) / (fb - fa);
        let (lo_v, hi_v) = (a.min(b), a.max(b));
        if !(c > lo_v && c < hi_v) {
            c = 0.5 * (a + b);
        }
        // Predictor: linear in V between the bracketing roots.
        let t = (c - va) / (vb - va);
        let p_pred = ra.p + (rb.p - ra.p) * t;
        let mut io = ModeIo {
            previous: vec_a,
            out: &mut out,
            slope: &mut *slope,
        };
        let root = sys.solve_tracked(c, p_pred, &mut io, w, &mut dummy)?;
        let fc = root.damping();
        best = root;
        best_v = c;
        if fc == 0.0 {
            break;
        }
        if fc * fb < 0.0 {
            a = b;
            fa = fb;
        } else {
            fa *= 0.5;
        }
        b = c;
        fb = fc;
        if (b - a).abs() <= tol * b {
            break;
        }
    }
    Ok((best_v, best))
}
