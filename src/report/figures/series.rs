//! Named (x, y) series whose missing or non-finite values are gaps.

use serde::Serialize;

/// One named curve; `y = None` (or a non-finite value) is a gap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points in drawing order.
    pub points: Vec<(f64, Option<f64>)>,
}

impl Series {
    /// A series from complete (x, y) pairs.
    pub fn from_xy(label: impl Into<String>, xy: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points: xy.into_iter().map(|(x, y)| (x, Some(y))).collect(),
        }
    }
}

/// Split a series into runs of consecutive finite points (a gap ends a run).
pub fn finite_runs(points: &[(f64, Option<f64>)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for &(x, y) in points {
        match y {
            Some(y) if x.is_finite() && y.is_finite() => cur.push((x, y)),
            _ => {
                if !cur.is_empty() {
                    runs.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// ΔV_F/V_F0 = 100 (V_F − V_F0)/V_F0 %, with V_F0 the finite point at the smallest x.
pub fn percent_change(series: &Series) -> Series {
    let base = series
        .points
        .iter()
        .filter_map(|&(x, y)| y.filter(|y| y.is_finite() && x.is_finite()).map(|y| (x, y)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, y)| y);
    let points = series
        .points
        .iter()
        .map(|&(x, y)| {
            let change = match (y, base) {
                (Some(v), Some(b)) if b != 0.0 => Some(100.0 * (v - b) / b),
                _ => None,
            };
            (x, change.filter(|c| c.is_finite()))
        })
        .collect();
    Series {
        label: series.label.clone(),
        points,
    }
}

/// The x of every finite point of the series.
pub(super) fn finite_xs(series: &[Series]) -> impl Iterator<Item = f64> + '_ {
    series
        .iter()
        .flat_map(|s| finite_runs(&s.points))
        .flatten()
        .map(|p| p.0)
}

/// The y of every finite point of the series.
pub(super) fn finite_ys(series: &[Series]) -> impl Iterator<Item = f64> + '_ {
    series
        .iter()
        .flat_map(|s| finite_runs(&s.points))
        .flatten()
        .map(|p| p.1)
}

/// Whether any series has a finite point.
pub(super) fn has_finite(series: &[Series]) -> bool {
    finite_xs(series).next().is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_break_at_gaps() {
        let pts = [
            (0.0, Some(1.0)),
            (1.0, None),
            (2.0, Some(2.0)),
            (3.0, Some(f64::NAN)),
            (4.0, Some(3.0)),
            (5.0, Some(4.0)),
        ];
        let runs = finite_runs(&pts);
        assert_eq!(
            runs,
            vec![
                vec![(0.0, 1.0)],
                vec![(2.0, 2.0)],
                vec![(4.0, 3.0), (5.0, 4.0)]
            ]
        );
    }

    #[test]
    fn percent_change_uses_smallest_extension_as_baseline() {
        // 27 m/s at p = 0 and 18.9 m/s at p = 40 % is the paper's "almost 30 %" reduction.
        let s = Series {
            label: "qs".into(),
            points: vec![(40.0, Some(18.9)), (0.0, Some(27.0)), (80.0, None)],
        };
        let c = percent_change(&s);
        assert!((c.points[0].1.unwrap() + 30.0).abs() < 1e-9);
        assert_eq!(c.points[1].1, Some(0.0));
        assert_eq!(c.points[2].1, None);
    }
}
