//! What the p-k solution of one morph state returns: V-g points, flutter crossings, divergence.

use serde::Serialize;

/// One point of the V-g / V-ω curves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VgPoint {
    /// Tracked mode index (0-based, ordered by in-vacuo frequency).
    pub mode: usize,
    /// Airspeed V, m/s.
    pub speed: f64,
    /// Damping ratio ζ = −Re(p)/|p| (positive is stable; structural g ≈ 2ζ).
    pub damping: f64,
    /// Frequency Im(p), rad/s.
    pub frequency_rad_s: f64,
    /// Reduced frequency k = Im(p)·b/V.
    pub k: f64,
    /// Whether the k iteration converged.
    pub converged: bool,
}

/// A zero crossing of an oscillatory mode's damping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    /// Flutter speed, m/s.
    pub speed: f64,
    /// Flutter frequency, rad/s.
    pub frequency_rad_s: f64,
    /// Reduced frequency at flutter.
    pub k: f64,
    /// Mode that goes unstable.
    pub mode: usize,
}

/// Results of one morph state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateResult {
    /// V-g/V-ω points, speed-major (all modes at the first speed, then the next speed, …).
    pub points: Vec<VgPoint>,
    /// Lowest flutter crossing, if any within the speed range.
    pub flutter: Option<Crossing>,
    /// First crossing of every mode that has one, by ascending speed.
    pub crossings: Vec<Crossing>,
    /// Divergence inside the speed range: a real root through zero, i.e. det of the k = 0
    /// stiffness E + ρV²K_s changing sign, refined by bisection.
    pub divergence: Option<f64>,
    /// Lowest static divergence speed anywhere: eigenvalues μ < 0 of E⁻¹K_s give V = √(−1/ρμ).
    pub divergence_static: Option<f64>,
    /// Points whose k iteration did not converge.
    pub unconverged: usize,
    /// In-vacuo natural frequencies, rad/s.
    pub natural_frequencies_rad_s: Vec<f64>,
    /// Lift-curve slope used, 1/rad.
    pub lift_slope: f64,
    /// Points solved by full eigen-solution because continuation was rejected (diagnostic).
    pub fallbacks: usize,
}
