//! Ending the settle when the lift has settled.
//!
//! The criterion `{lift_change, over}` holds at a time step when the lift differs from its
//! mean over the last `over` seconds (the N = over/Δt values up to and including this step)
//! by at most `lift_change` times the lift at the end of the morph. It is tested from the
//! N-th step of the settle on, when the window is full.
//!
//! This is the test OpenFOAM's `runTimeControl` function object makes with an `average`
//! condition and `windowType exact` (ESI v1912, `averageConditionTemplates.C`): it compares
//! the current value with the mean of the values in the window, with an absolute
//! tolerance. The case writer hands it the forceCoeffs `Cl` (fixed reference area, so Cl is
//! proportional to lift while the span is held) and the tolerance `lift_change·|Cl(T)|`.
//! [`settled_at`] is the same test on a recorded history, for a solver that has no such
//! function object and to check what OpenFOAM did.

use serde::{Deserialize, Serialize};

/// Who should end a settle on its criterion (`cfd.solver.settle_stopper`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopperChoice {
    /// OpenFOAM's own `runTimeControl` where the version has it, else the program.
    #[default]
    Auto,
    /// OpenFOAM's `runTimeControl` (an error on a version without it).
    RunTimeControl,
    /// The program: it follows the force output and sends the solver its stop signal.
    Supervisor,
}

impl StopperChoice {
    pub fn is_auto(&self) -> bool {
        *self == StopperChoice::Auto
    }
}

/// When the flow counts as settled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SettleCriterion {
    /// Largest change of lift, as a fraction of the lift at the end of the morph.
    pub lift_change: f64,
    /// Averaging window, s (a multiple of the time step).
    pub over: f64,
}

impl SettleCriterion {
    /// Time steps in the window, N = over/Δt (at least 1).
    pub fn window_steps(&self, time_step: f64) -> usize {
        let n = (self.over / time_step).round();
        if n.is_finite() && n >= 1.0 {
            n as usize
        } else {
            1
        }
    }

    /// The absolute tolerance on a quantity proportional to lift whose value at the end of
    /// the morph is `at_morph_end`.
    pub fn tolerance(&self, at_morph_end: f64) -> f64 {
        self.lift_change * at_morph_end.abs()
    }
}

/// The first time at which a settle history has settled: `values[i]` at `times[i]` are the
/// values of the settle's time steps in order (the first one step after the morph end);
/// `window` values form the mean; `tolerance` is absolute. `None`: never settled.
pub fn settled_at(times: &[f64], values: &[f64], window: usize, tolerance: f64) -> Option<f64> {
    let window = window.max(1);
    let mut sum = 0.0;
    for (i, (&t, &v)) in times.iter().zip(values).enumerate() {
        sum += v;
        if i >= window {
            sum -= values[i - window];
        }
        if i + 1 >= window {
            let mean = sum / window as f64;
            if (v - mean).abs() <= tolerance {
                return Some(t);
            }
        }
    }
    None
}

/// The largest distance of the last `window` values from their mean, max |v_j − v̄| (the
/// band the settled lift stays in). The criterion of [`settled_at`] tests the latest value
/// alone, |v − v̄| ≤ tol, which a lift oscillating about a drifting mean meets at a crossing;
/// this band shows whether the whole window was settled. `None` with fewer values.
pub fn window_spread(values: &[f64], window: usize) -> Option<f64> {
    let window = window.max(1);
    let last = values.get(values.len().checked_sub(window)?..)?;
    let mean = last.iter().sum::<f64>() / window as f64;
    Some(last.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spread_of_a_drift_exceeds_its_end_test() {
        // A lift falling 1 % per window while it oscillates by ±0.6 %: the end test holds at
        // a crossing of the window's mean, the band of that window is ten times wider.
        let v: Vec<f64> = (0..600)
            .map(|i| {
                let i = i as f64;
                100.0 - i / 200.0 + 0.6 * (2.0 * std::f64::consts::PI * i / 67.0).sin()
            })
            .collect();
        let t: Vec<f64> = (0..600).map(|i| i as f64).collect();
        let at = settled_at(&t, &v, 200, 0.1).expect("a crossing") as usize;
        let spread = window_spread(&v[..=at], 200).unwrap();
        assert!(spread > 10.0 * 0.1, "{spread}");
        assert_eq!(window_spread(&[1.0, 3.0], 2), Some(1.0));
        assert_eq!(window_spread(&[1.0], 2), None);
    }

    #[test]
    fn window_and_tolerance() {
        let c = SettleCriterion {
            lift_change: 1e-3,
            over: 0.2,
        };
        assert_eq!(c.window_steps(0.001), 200);
        assert_eq!(c.window_steps(0.2), 1);
        assert!((c.tolerance(-0.5) - 5e-4).abs() < 1e-15);
    }

    /// An exponential decay L(t) = L∞ + A e^(−t/τ): the difference between the value and the
    /// mean of the last N values is A e^(−t/τ)·(1 − (1/N) Σ_{k<N} e^(kΔt/τ)) in magnitude,
    /// so the first settled step follows in closed form.
    #[test]
    fn exponential_decay_settles_where_the_closed_form_says() {
        let (dt, tau, a, l_inf) = (0.001_f64, 0.01_f64, 2.0_f64, 76.0_f64);
        let n = 5;
        let times: Vec<f64> = (1..=200).map(|k| k as f64 * dt).collect();
        let lift: Vec<f64> = times.iter().map(|t| l_inf + a * (-t / tau).exp()).collect();
        let tol = 1e-3 * 78.0;
        let factor: f64 =
            ((0..n).map(|k| (k as f64 * dt / tau).exp()).sum::<f64>() / n as f64) - 1.0;
        // a e^(−t/τ)·factor ≤ tol ⇔ t ≥ τ ln(a·factor/tol); the first step at or after it,
        // and not before the window is full.
        let t_exact = tau * (a * factor / tol).ln();
        let first_step = ((t_exact / dt).ceil() as usize).max(n);
        let got = settled_at(&times, &lift, n, tol).unwrap();
        assert!(
            (got - first_step as f64 * dt).abs() < 1e-12,
            "{got} vs {first_step}"
        );
        // A tolerance never met.
        assert_eq!(settled_at(&times, &lift, n, 0.0), None);
    }

    #[test]
    fn not_before_the_window_is_full() {
        let times = [0.1, 0.2, 0.3, 0.4];
        let constant = [1.0; 4];
        assert_eq!(settled_at(&times, &constant, 3, 0.0), Some(0.3));
        assert_eq!(settled_at(&times, &constant, 5, 1.0), None);
        assert_eq!(settled_at(&[], &[], 1, 1.0), None);
    }
}
