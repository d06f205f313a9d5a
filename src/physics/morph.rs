//! Morph kinematics of the span extension: the tip moves rigidly, the rest of the wing
//! stretches between the fixed root and the tip (paper section 5).
//!
//! The semi-span follows S(t) = S0 + (S1 − S0)·φ(t/T) with the profile φ of
//! [`MorphProfile`]: `constant` (φ = τ, the paper's constant tip speed), `cosine` or
//! `minimum_jerk` (zero tip speed at both ends). Every point keeps its fractional span
//! position η = y/S(t): its spanwise velocity is v_y = y·Ṡ/S. For the constant profile that
//! is V_tip·y0/S0, constant in time, so one time-constant velocity list is exact for the whole
//! morph. This module is the single source of that kinematics for the case writer
//! (pointMotionU), the force reduction (instantaneous area), the stub backend and the
//! coupling.

use serde::{Deserialize, Serialize};

/// How the semi-span goes from S0 to S1: S(t) = S0 + (S1 − S0)·φ(t/T).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MorphProfile {
    /// φ = τ: the tip at constant speed (the paper's morph; infinite acceleration at both ends).
    #[default]
    Constant,
    /// φ = (1 − cos πτ)/2: zero tip speed at both ends.
    Cosine,
    /// φ = 10τ³ − 15τ⁴ + 6τ⁵: zero tip speed and acceleration at both ends.
    MinimumJerk,
}

impl MorphProfile {
    /// The paper's constant tip speed (the default; left out of serialisations, so a spec
    /// without a profile keeps its fingerprints).
    pub fn is_constant(&self) -> bool {
        *self == MorphProfile::Constant
    }

    /// The law S(t) of the profile, as text (τ = t/T).
    pub fn formula(self) -> &'static str {
        match self {
            MorphProfile::Constant => "S(t) = S0 + (S1 − S0)·τ",
            MorphProfile::Cosine => "S(t) = S0 + (S1 − S0)·(1 − cos πτ)/2",
            MorphProfile::MinimumJerk => "S(t) = S0 + (S1 − S0)·(10τ³ − 15τ⁴ + 6τ⁵)",
        }
    }

    /// The profile's name, as the spec spells it.
    pub fn name(self) -> &'static str {
        match self {
            MorphProfile::Constant => "constant",
            MorphProfile::Cosine => "cosine",
            MorphProfile::MinimumJerk => "minimum_jerk",
        }
    }
}

/// Fraction of the extension done at τ = t/T ∈ [0, 1] (clamped), φ(0) = 0, φ(1) = 1.
pub fn profile_fraction(profile: MorphProfile, tau: f64) -> f64 {
    let x = tau.clamp(0.0, 1.0);
    match profile {
        // Constant tip speed: φ = τ.
        MorphProfile::Constant => x,
        // Cosine (half-period) ramp: φ = (1 − cos πτ)/2.
        MorphProfile::Cosine => 0.5 * (1.0 - (std::f64::consts::PI * x).cos()),
        // Minimum-jerk polynomial (Flash & Hogan 1985): φ = 10τ³ − 15τ⁴ + 6τ⁵.
        MorphProfile::MinimumJerk => x * x * x * (10.0 + x * (-15.0 + 6.0 * x)),
    }
}

/// Its derivative dφ/dτ at τ ∈ [0, 1] (0 outside: the morph has not started or is over).
pub fn profile_rate(profile: MorphProfile, tau: f64) -> f64 {
    if !(0.0..=1.0).contains(&tau) {
        return 0.0;
    }
    let x = tau;
    match profile {
        // dφ/dτ = 1.
        MorphProfile::Constant => 1.0,
        // dφ/dτ = (π/2)·sin πτ.
        MorphProfile::Cosine => 0.5 * std::f64::consts::PI * (std::f64::consts::PI * x).sin(),
        // dφ/dτ = 30τ² − 60τ³ + 30τ⁴ = 30τ²(1 − τ)².
        MorphProfile::MinimumJerk => 30.0 * x * x * (1.0 - x) * (1.0 - x),
    }
}

/// A span extension from `span0` to `span1` over `[0, duration]` along `profile`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MorphSchedule {
    /// Semi-span at the start of the morph, m.
    pub span0: f64,
    /// Semi-span at the end of the morph, m.
    pub span1: f64,
    /// Morph duration, s.
    pub duration: f64,
    /// How the span goes from `span0` to `span1` (default constant tip speed).
    #[serde(skip_serializing_if = "MorphProfile::is_constant")]
    pub profile: MorphProfile,
}

/// The mesh motion of one time step ([`MorphSchedule::step_rates`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRate {
    /// The time the step ends at, s.
    pub end: f64,
    /// Tip speed over the step, m/s.
    pub tip_speed: f64,
    /// Stretch rate h = (S_{n+1} − S_n)/(S_n·dt) over the step, 1/s.
    pub stretch_rate: f64,
}

/// Phase of the flow at a given time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// The steady flow before the morph starts (t = 0, from the steady initialisation).
    Initial,
    /// Span extending (structure and aerodynamics vary).
    Morph,
    /// Span fixed, flow settling (only the aerodynamics vary).
    Settle,
}

impl Phase {
    /// The phase's name, as in the CSV files (`initial`, `morph`, `settle`).
    pub fn name(self) -> &'static str {
        match self {
            Phase::Initial => "initial",
            Phase::Morph => "morph",
            Phase::Settle => "settle",
        }
    }
}

impl MorphSchedule {
    /// A constant-speed extension (the paper's morph).
    pub fn constant(span0: f64, span1: f64, duration: f64) -> Self {
        MorphSchedule {
            span0,
            span1,
            duration,
            profile: MorphProfile::Constant,
        }
    }

    /// Mean tip speed V_tip = (S1 − S0)/T, m/s (the tip speed of the constant profile).
    pub fn tip_speed(&self) -> f64 {
        (self.span1 - self.span0) / self.duration
    }

    /// Semi-span S(t) = S0 + (S1 − S0)·φ(t/T), m (constant profile: S0 + V_tip·clamp(t, 0, T)).
    pub fn span(&self, t: f64) -> f64 {
        match self.profile {
            MorphProfile::Constant => self.span0 + self.tip_speed() * t.clamp(0.0, self.duration),
            p => self.span0 + (self.span1 - self.span0) * profile_fraction(p, t / self.duration),
        }
    }

    /// Tip speed Ṡ(t) = (S1 − S0)·φ'(t/T)/T, m/s (0 outside the morph).
    pub fn tip_velocity(&self, t: f64) -> f64 {
        self.tip_speed() * profile_rate(self.profile, t / self.duration)
    }

    /// Span extension fraction p(t) = S(t)/S0 − 1 (the morph state Θ of the paper).
    pub fn extension(&self, t: f64) -> f64 {
        self.span(t) / self.span0 - 1.0
    }

    /// Spanwise velocity of a stretching-wing point at initial span station y0:
    /// v_y = Ṡ(t)·y0/S0 during the morph (V_tip·y0/S0 for the constant profile), 0 after it.
    pub fn point_velocity(&self, y0: f64, t: f64) -> f64 {
        if !(0.0..=self.duration).contains(&t) {
            0.0
        } else if self.profile.is_constant() {
            self.tip_speed() * y0 / self.span0
        } else {
            self.tip_velocity(t) * y0 / self.span0
        }
    }

    /// The mesh motion of a morph in fixed steps of `dt`, step n+1 taking the span from
    /// S_n = S(n·dt) to S_{n+1}: per step, the tip's mean speed (S_{n+1} − S_n)/dt and the
    /// stretch rate h_n = (S_{n+1} − S_n)/(S_n·dt), so that a point at y_n moved by
    /// dt·h_n·y_n lands on y_n·S_{n+1}/S_n (η = y/S kept exactly at every step).
    pub fn step_rates(&self, dt: f64) -> Vec<StepRate> {
        let n = (self.duration / dt).round().max(1.0) as usize;
        (0..n)
            .map(|k| {
                let (a, b) = (self.span(k as f64 * dt), self.span((k + 1) as f64 * dt));
                StepRate {
                    end: (k + 1) as f64 * dt,
                    tip_speed: (b - a) / dt,
                    stretch_rate: (b - a) / (a * dt),
                }
            })
            .collect()
    }

    /// Phase at time t (the morph owns its end instant).
    pub fn phase(&self, t: f64) -> Phase {
        if t <= self.duration {
            Phase::Morph
        } else {
            Phase::Settle
        }
    }

    /// Planform area of one semi-wing S(t)·c̄ for mean chord c̄, m².
    pub fn planform_area(&self, mean_chord: f64, t: f64) -> f64 {
        self.span(t) * mean_chord
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> MorphSchedule {
        MorphSchedule::constant(1.5, 2.0, 0.8)
    }

    #[test]
    fn paper_case_kinematics() {
        let m = paper();
        assert!((m.tip_speed() - 0.625).abs() < 1e-12);
        assert!((m.span(0.4) - 1.75).abs() < 1e-12);
        assert!((m.span(5.0) - 2.0).abs() < 1e-12);
        assert!((m.extension(0.8) - 1.0 / 3.0).abs() < 1e-12);
        assert!((m.planform_area(0.6, 0.8) - 1.2).abs() < 1e-12);
        assert_eq!(m.phase(0.8), Phase::Morph);
        assert_eq!(m.phase(0.8001), Phase::Settle);
    }

    #[test]
    fn stretching_points_keep_their_fraction_of_span() {
        // y(t) = y0 + v·t must equal η·S(t) with η = y0/S0, for every point and time.
        let m = paper();
        for &y0 in &[0.0, 0.3, 1.0, 1.5] {
            for &t in &[0.0, 0.2, 0.8] {
                let y = y0 + m.point_velocity(y0, t) * t;
                assert!((y - y0 / m.span0 * m.span(t)).abs() < 1e-12);
            }
        }
    }
}
