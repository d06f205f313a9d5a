//! An inclusive range of values with a `step` or a `count` of points (speeds, morph states).

use serde::{Deserialize, Serialize};

use super::check::Checks;

/// Most points a single range may have.
pub const MAX_POINTS: usize = 10_000_000;

/// An inclusive range, with either a `step` or a `count` of points.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// First value.
    pub from: f64,
    /// Last value (inclusive).
    pub to: f64,
    /// Spacing (exclusive with `count`).
    #[serde(default)]
    pub step: Option<f64>,
    /// Number of points (exclusive with `step`).
    #[serde(default)]
    pub count: Option<usize>,
}

impl RangeSpec {
    /// The points of the range (call after validation). Decimal inputs give decimal points:
    /// `from: 0.0, step: 0.01` gives 0.35, not 0.35000000000000003, because the points are
    /// computed from integer multiples of the decimals' last digit and divided once.
    pub fn values(&self) -> Vec<f64> {
        let n = self.len();
        if n == 1 {
            return vec![self.from];
        }
        if let Some(g) = self.decimal_grid(n) {
            return (0..n)
                .map(|i| (g.first + g.step * i as f64) / g.scale)
                .collect();
        }
        let mut v: Vec<f64> = match self.step {
            Some(step) => (0..n).map(|i| self.from + step * i as f64).collect(),
            None => {
                let h = (self.to - self.from) / (n - 1) as f64;
                (0..n).map(|i| self.from + h * i as f64).collect()
            }
        };
        if self.step.is_none() {
            v[n - 1] = self.to;
        }
        v
    }

    /// Number of points (call after validation).
    pub fn len(&self) -> usize {
        match (self.step, self.count) {
            (Some(step), _) => match decimal_units(&[self.from, self.to, step]) {
                Some((units, _)) => ((units[1] - units[0]) / units[2]).floor() as usize + 1,
                None => ((self.to - self.from) / step + 1e-9).floor() as usize + 1,
            },
            (None, Some(c)) => c,
            (None, None) => 0,
        }
    }

    /// The range as integers over a power of ten, when its numbers are short decimals and the
    /// arithmetic stays exact.
    fn decimal_grid(&self, n: usize) -> Option<DecimalGrid> {
        let (units, scale) = match self.step {
            Some(step) => decimal_units(&[self.from, step])?,
            None => {
                let (u, scale) = decimal_units(&[self.from, self.to])?;
                let span = u[1] - u[0];
                let step = span / (n - 1) as f64;
                (step.fract() == 0.0).then_some(())?;
                (vec![u[0], step], scale)
            }
        };
        let last = units[0] + units[1] * (n - 1) as f64;
        (last.abs() < EXACT_INTEGERS).then_some(DecimalGrid {
            first: units[0],
            step: units[1],
            scale,
        })
    }
    /// Whether the range has no points (only before validation).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub(super) fn check(&self, c: &mut Checks, field: &str) {
        if !c.finite(&format!("{field}.from"), self.from) {
            return;
        }
        if !c.require(
            self.to.is_finite() && self.to >= self.from,
            format!("{field}.to"),
            format!(
                "expected a number ≥ `from` ({}), found {}",
                self.from, self.to
            ),
        ) {
            return;
        }
        match (self.step, self.count) {
            (Some(_), Some(_)) => c.fail(field, "give either `step` or `count`, not both"),
            (None, None) => c.fail(field, "expected `step` or `count`"),
            (Some(s), None) => {
                let f = format!("{field}.step");
                if c.require(
                    s.is_finite() && s > 0.0,
                    &f,
                    format!("expected a positive step, found {s}"),
                ) {
                    c.require(
                        (self.to - self.from) / s <= MAX_POINTS as f64,
                        f,
                        "too many points (more than 10 million)",
                    );
                }
            }
            (None, Some(n)) => {
                let f = format!("{field}.count");
                if c.require(n > 0, &f, "expected at least 1 point (the range is empty)") {
                    c.require(
                        n <= MAX_POINTS,
                        &f,
                        "too many points (more than 10 million)",
                    );
                    c.require(
                        n == 1 || self.to > self.from,
                        format!("{field}.to"),
                        "a range of several points needs `to` > `from`",
                    );
                }
            }
        }
    }
}

/// Integers below this are exact in an f64.
const EXACT_INTEGERS: f64 = 9_007_199_254_740_992.0; // 2^53

/// A range as `(first + step·i)/scale` with integer `first` and `step`.
struct DecimalGrid {
    first: f64,
    step: f64,
    scale: f64,
}

/// Digits after the decimal point of `x` as Rust prints it (the shortest text that reads back
/// as `x`).
fn decimals(x: f64) -> usize {
    let text = format!("{x}");
    text.split_once('.').map_or(0, |(_, f)| f.len())
}

/// `xs` as integers over one power of ten 10^d (d = the most decimals among them), with the
/// power, when every integer is exact.
fn decimal_units(xs: &[f64]) -> Option<(Vec<f64>, f64)> {
    let d = xs.iter().map(|&x| decimals(x)).max()?;
    if d > 15 {
        return None;
    }
    let scale = 10f64.powi(d as i32);
    let units: Vec<f64> = xs.iter().map(|&x| (x * scale).round()).collect();
    let exact = units
        .iter()
        .zip(xs)
        .all(|(&u, &x)| u.abs() < EXACT_INTEGERS && u / scale == x);
    exact.then_some((units, scale))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range(from: f64, to: f64, step: Option<f64>, count: Option<usize>) -> RangeSpec {
        RangeSpec {
            from,
            to,
            step,
            count,
        }
    }

    #[test]
    fn decimal_steps_give_the_decimals() {
        let v = range(0.0, 0.9, Some(0.01), None).values();
        assert_eq!(v.len(), 91);
        assert_eq!(v[35], 0.35);
        assert_eq!(v[57], 0.57);
        assert_eq!(v[90], 0.9);
        for (i, x) in v.iter().enumerate() {
            assert_eq!(format!("{x}"), format!("{}", i as f64 / 100.0), "{i}");
        }
        let v = range(0.5, 60.0, None, Some(120)).values();
        assert_eq!((v[1], v[119]), (1.0, 60.0));
    }

    #[test]
    fn other_ranges_fall_back_to_floating_point_and_end_on_to() {
        let v = range(0.0, 1.0, None, Some(4)).values();
        assert_eq!(v.len(), 4);
        assert!((v[1] - 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(v[3], 1.0);
        assert_eq!(range(5.0, 800.0, None, Some(800)).len(), 800);
        assert_eq!(range(0.0, 1.0, Some(0.3), None).len(), 4);
    }
}
