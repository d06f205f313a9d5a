//! Flutter crossings: the speed where an oscillatory mode's damping changes sign, refined on the
//! p-k solution itself.

use faer::c64;

use super::error::FlutterError;
use super::results::Crossing;
use super::system::{System, Work};
use super::tracks::{ModeIo, Root, Track};
use crate::physics::aero::Aerodynamics;

/// Flutter crossings: each mode's first change from positive to non-positive damping while
/// oscillatory, refined; sorted by ascending speed. `slopes` are the modes' last dp/dk.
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
            let oscillatory = lo.p.im > 0.0 && hi.p.im > 0.0;
            if oscillatory && lo.damping() > 0.0 && hi.damping() <= 0.0 {
                let mut slope = slopes[r];
                let c = refine_crossing(
                    sys,
                    r,
                    (speeds[j - 1], lo, track.vector(j - 1)),
                    (speeds[j], hi),
                    &mut slope,
                    w,
                )?;
                crossings.push(c);
                break;
            }
        }
    }
    crossings.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(crossings)
}

// Illinois (modified regula falsi) on ζ(V) = 0 of one mode, each evaluation a p-k solution.
fn refine_crossing<A: Aerodynamics>(
    sys: &System<A>,
    mode: usize,
    lo: (f64, &Root, &[c64]),
    hi: (f64, &Root),
    slope: &mut Option<c64>,
    w: &mut Work<A>,
) -> Result<Crossing, FlutterError> {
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
    Ok(Crossing {
        speed: best_v,
        frequency_rad_s: best.p.im,
        k: best.k,
        mode,
    })
}
