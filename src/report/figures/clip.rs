//! Clipping polylines to a chart's ranges (plotters draws lines outside the plotting area
//! over the captions and labels, so curves leaving a zoomed axis are cut at its edges).

use std::ops::Range;

/// The part of segment a→b inside the rectangle, as parameters 0 ≤ t0 ≤ t1 ≤ 1 along it
/// (Liang-Barsky: intersect the parameter intervals of the four half-planes).
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    xr: &Range<f64>,
    yr: &Range<f64>,
) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    // Each half-plane as p·t ≤ q.
    for (p, q) in [
        (-dx, a.0 - xr.start),
        (dx, xr.end - a.0),
        (-dy, a.1 - yr.start),
        (dy, yr.end - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// Split a polyline into the runs that lie inside x ∈ `xr`, y ∈ `yr`, cutting its segments at
/// the edges; a single point inside is a run of one.
pub(super) fn clip_polyline(
    points: &[(f64, f64)],
    xr: &Range<f64>,
    yr: &Range<f64>,
) -> Vec<Vec<(f64, f64)>> {
    let within = |v: f64, r: &Range<f64>| r.start <= v && v <= r.end;
    let inside = |p: (f64, f64)| within(p.0, xr) && within(p.1, yr);
    if points.len() == 1 {
        return if inside(points[0]) {
            vec![points.to_vec()]
        } else {
            Vec::new()
        };
    }
    // The point at t along a→b; the end points themselves when not cut.
    let at = |a: (f64, f64), b: (f64, f64), t: f64| match t {
        0.0 => a,
        1.0 => b,
        _ => (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)),
    };
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let Some((t0, t1)) = clip_segment(a, b, xr, yr) else {
            open = false;
            continue;
        };
        if !(open && t0 == 0.0) {
            runs.push(vec![at(a, b, t0)]);
        }
        if let Some(run) = runs.last_mut() {
            run.push(at(a, b, t1));
        }
        open = t1 == 1.0;
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuts_at_the_top_and_resumes() {
        // Up through y = 1, back down: two runs, each ending or starting on the edge.
        let pts = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 0.5)];
        let runs = clip_polyline(&pts, &(0.0..10.0), &(-1.0..1.0));
        assert_eq!(
            runs,
            vec![
                vec![(0.0, 0.0), (0.5, 1.0)],
                vec![(1.5, 1.0), (2.0, 0.0), (3.0, 0.5)]
            ]
        );
    }

    #[test]
    fn outside_points_and_single_points() {
        let r = clip_polyline(&[(0.0, 5.0), (1.0, 6.0)], &(0.0..10.0), &(0.0..1.0));
        assert!(r.is_empty());
        let r = clip_polyline(&[(0.5, 0.5)], &(0.0..1.0), &(0.0..1.0));
        assert_eq!(r, vec![vec![(0.5, 0.5)]]);
        // Entirely inside: one run, unchanged.
        let pts = [(0.1, 0.1), (0.2, 0.3), (0.9, 0.2)];
        assert_eq!(
            clip_polyline(&pts, &(0.0..1.0), &(0.0..1.0)),
            vec![pts.to_vec()]
        );
    }
}
