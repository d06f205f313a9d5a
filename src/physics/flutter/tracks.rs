//! Mode tracking: each mode's roots and eigenvectors over the speeds, the predictor of its
//! next root, and the choice of a root by eigenvector similarity (MAC).

use faer::c64;

use super::linalg;

// A mode's root at one speed; its eigenvector is written by the solvers into a slot the
// caller owns (a mode's vectors at all speeds live in one flat array, no allocation per point).
#[derive(Clone, Copy, Debug)]
pub(super) struct Root {
    pub p: c64,
    pub k: f64,
    pub converged: bool,
}

impl Root {
    // ζ = −Re p/|p|.
    pub(super) fn damping(&self) -> f64 {
        let m = self.p.norm();
        if m > 0.0 { -self.p.re / m } else { 0.0 }
    }
}

// One mode's roots over the speeds so far and its eigenvectors at every speed (flat, n each).
pub(super) struct Track {
    pub roots: Vec<Root>,
    vectors: Vec<c64>,
    n: usize,
}

impl Track {
    // An empty track with room for n-vectors at every speed.
    pub(super) fn new(n: usize, speeds: usize) -> Self {
        Self {
            roots: Vec::with_capacity(speeds),
            vectors: vec![c64::new(0.0, 0.0); n * speeds],
            n,
        }
    }

    // The eigenvector at speed index j.
    pub(super) fn vector(&self, j: usize) -> &[c64] {
        &self.vectors[j * self.n..(j + 1) * self.n]
    }

    // The eigenvector at speed j − 1 (empty for j = 0) and the slot for speed j's.
    pub(super) fn previous_and_slot(&mut self, j: usize) -> (&[c64], &mut [c64]) {
        let n = self.n;
        let (done, rest) = self.vectors.split_at_mut(j * n);
        (&done[done.len().saturating_sub(n)..], &mut rest[..n])
    }
}

// What a continuation step of one mode reads and writes: the eigenvector at the previous speed
// (start vector and MAC reference), the slot for the new one, and the mode's remembered dp/dk.
pub(super) struct ModeIo<'a> {
    pub previous: &'a [c64],
    pub out: &'a mut [c64],
    pub slope: &'a mut Option<c64>,
}

// The root whose eigenvector best matches `reference` (MAC; within 10⁻³ the one nearest
// `p_ref`), None if there is none.
pub(super) fn pick_by_mac(
    roots: &[(c64, Vec<c64>)],
    reference: &[c64],
    p_ref: c64,
) -> Option<usize> {
    let mut pick: Option<(f64, f64, usize)> = None;
    for (idx, (p, q)) in roots.iter().enumerate() {
        let m = linalg::mac(reference, q);
        let dist = (p - p_ref).norm();
        let better = match pick {
            None => true,
            Some((bm, bd, _)) => m > bm + 1e-3 || (m > bm - 1e-3 && dist < bd),
        };
        if better {
            pick = Some((m, dist, idx));
        }
    }
    pick.map(|(_, _, idx)| idx)
}

// Predictor p(V) from the last roots of a mode: cubic (Lagrange) through four, quadratic
// through three, linear through two.
pub(super) fn predict(hist: &[Root], speeds: &[f64], v: f64) -> c64 {
    let len = hist.len();
    let p = match len {
        0 => return c64::new(0.0, 0.0),
        1 => return hist[0].p,
        2 => {
            let (v0, v1) = (speeds[0], speeds[1]);
            hist[1].p + (hist[1].p - hist[0].p) * ((v - v1) / (v1 - v0))
        }
        3 => {
            let (x0, x1, x2) = (speeds[len - 3], speeds[len - 2], speeds[len - 1]);
            let (y0, y1, y2) = (hist[len - 3].p, hist[len - 2].p, hist[len - 1].p);
            let l0 = (v - x1) * (v - x2) / ((x0 - x1) * (x0 - x2));
            let l1 = (v - x0) * (v - x2) / ((x1 - x0) * (x1 - x2));
            let l2 = (v - x0) * (v - x1) / ((x2 - x0) * (x2 - x1));
            y0 * l0 + y1 * l1 + y2 * l2
        }
        _ => {
            // Cubic (Lagrange) through the last four.
            let x = [
                speeds[len - 4],
                speeds[len - 3],
                speeds[len - 2],
                speeds[len - 1],
            ];
            let mut acc = c64::new(0.0, 0.0);
            for i in 0..4 {
                let mut l = 1.0;
                for j in 0..4 {
                    if j != i {
                        l *= (v - x[j]) / (x[i] - x[j]);
                    }
                }
                acc += hist[len - 4 + i].p * l;
            }
            acc
        }
    };
    // Keep a predicted oscillatory root oscillatory.
    let last = hist[len - 1].p;
    if last.im > 0.0 && p.im <= 0.0 {
        c64::new(p.re, last.im)
    } else {
        p
    }
}
