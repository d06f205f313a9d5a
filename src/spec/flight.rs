//! `flight`, `morph` and `flutter`: the flight condition and speed sweep, the morph states of a
//! telescopic wing, and the p-k solver settings.

use serde::{Deserialize, Serialize};

use super::check::Checks;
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

impl FlightSpec {
    pub(super) fn check(&self, c: &mut Checks) {
        c.positive("flight.density", self.density);
        let mark = c.mark();
        self.speeds.check(c, "flight.speeds");
        if c.clean_since(mark) {
            c.require(
                self.speeds.from > 0.0,
                "flight.speeds.from",
                "expected a positive first speed (the p-k method needs V > 0)",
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
            c.positive("flutter.k_tolerance", t);
        }
        c.require(
            self.max_iterations != Some(0),
            "flutter.max_iterations",
            "expected at least 1",
        );
        c.require(
            self.threads != Some(0),
            "flutter.threads",
            "expected at least 1",
        );
    }
}
