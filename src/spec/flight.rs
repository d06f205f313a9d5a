//! `flight`, `morph` and `flutter`: the flight condition and speed sweep, the morph states of a
//! telescopic wing, and the p-k solver settings.

use serde::{Deserialize, Serialize};

use super::check::{Checks, limits, num};
use super::range::RangeSpec;

/// Flight condition.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FlightSpec {
    /// Air density ρ, kg/m³.
    pub density: f64,
    /// Speeds of the p-k sweep, m/s.
    pub speeds: RangeSpec,
}

/// Morph states of the telescopic wing.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MorphSpec {
    /// Span-extension fractions p, 0 ≤ p < 1.
    pub extension: RangeSpec,
}

/// p-k solver settings.
#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FlutterSettingsSpec {
    /// Convergence tolerance of the reduced-frequency iteration (default 1e-6).
    #[serde(default)]
    pub k_tolerance: Option<f64>,
    /// Maximum k iterations per mode and speed (default 50).
    #[serde(default)]
    pub max_iterations: Option<usize>,
    /// Threads for independent morph states (default: available cores).
    #[serde(default)]
    pub threads: Option<usize>,
}

/// The smallest k tolerance: relative changes below ~1e-14 are round-off of f64.
const MIN_K_TOLERANCE: f64 = 1e-14;
/// Most k iterations per mode and speed.
const MAX_ITERATIONS: usize = 10_000;
/// Most solver threads.
const MAX_THREADS: usize = 4096;

impl FlightSpec {
    pub(super) fn check(&self, c: &mut Checks) {
        c.bounded(
            "flight.density",
            self.density,
            limits::DENSITY,
            "kg/m³",
            "water's density; beyond it forces and plots overflow",
        );
        let mark = c.mark();
        self.speeds.check(c, "flight.speeds");
        if c.clean_since(mark) {
            c.require(
                self.speeds.from > 0.0,
                "flight.speeds.from",
                "expected a positive first speed (the p-k method needs V > 0)",
            );
            c.require(
                self.speeds.to <= limits::SPEED,
                "flight.speeds.to",
                format!(
                    "expected speeds of at most {} m/s (beyond orbital speed; results and plots would not stay finite), found {}",
                    num(limits::SPEED),
                    num(self.speeds.to)
                ),
            );
        }
    }
}

impl MorphSpec {
    pub(super) fn check(&self, c: &mut Checks, telescopic: bool) {
        let e = &self.extension;
        let mark = c.mark();
        e.check(c, "morph.extension");
        c.require(
            telescopic,
            "morph",
            "morph states apply to a `telescopic` wing only",
        );
        if c.clean_since(mark) {
            c.require(
                e.from >= 0.0,
                "morph.extension.from",
                format!("expected 0 ≤ p < 1, found {}", e.from),
            );
            c.require(
                e.to < 1.0,
                "morph.extension.to",
                format!("expected 0 ≤ p < 1, found {}", e.to),
            );
        }
    }
}

impl FlutterSettingsSpec {
    pub(super) fn check(&self, c: &mut Checks) {
        if let Some(t) = self.k_tolerance {
            c.require(
                t.is_finite() && (MIN_K_TOLERANCE..1.0).contains(&t),
                "flutter.k_tolerance",
                format!(
                    "expected a relative tolerance between {MIN_K_TOLERANCE:e} (near the round-off of f64; a smaller one never converges) and 1, found {}",
                    num(t)
                ),
            );
        }
        c.require(
            self.max_iterations
                .is_none_or(|n| (1..=MAX_ITERATIONS).contains(&n)),
            "flutter.max_iterations",
            format!(
                "expected between 1 and {MAX_ITERATIONS} iterations (the default 50 converges)"
            ),
        );
        c.require(
            self.threads.is_none_or(|n| (1..=MAX_THREADS).contains(&n)),
            "flutter.threads",
            format!("expected between 1 and {MAX_THREADS} threads"),
        );
    }
}
