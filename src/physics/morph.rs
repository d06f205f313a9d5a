//! Morph kinematics of the span extension: the tip moves rigidly at constant speed, the
//! rest of the wing stretches between the fixed root and the tip (paper section 5).
//!
//! Every point keeps its fractional span position η = y/S(t), so its spanwise velocity
//! v_y = V_tip·y0/S0 is constant in time: one time-constant velocity list is exact for
//! the whole morph. This module is the single source of that kinematics for the case
//! writer (pointMotionU), the force reduction (instantaneous area) and the coupling.

use serde::{Deserialize, Serialize};

/// A constant-speed span extension from `span0` to `span1` over `[0, duration]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MorphSchedule {
    /// Semi-span at the start of the morph, m.
    pub span0: f64,
    /// Semi-span at the end of the morph, m.
    pub span1: f64,
    /// Morph duration, s.
    pub duration: f64,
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
    /// Tip speed V_tip = (S1 − S0)/T, m/s.
    pub fn tip_speed(&self) -> f64 {
        (self.span1 - self.span0) / self.duration
    }

    /// Semi-span S(t) = S0 + V_tip·clamp(t, 0, T), m.
    pub fn span(&self, t: f64) -> f64 {
        self.span0 + self.tip_speed() * t.clamp(0.0, self.duration)
    }

    /// Span extension fraction p(t) = S(t)/S0 − 1 (the morph state Θ of the paper).
    pub fn extension(&self, t: f64) -> f64 {
        self.span(t) / self.span0 - 1.0
    }

    /// Spanwise velocity of a stretching-wing point at initial span station y0:
    /// v_y = V_tip·y0/S0 during the morph, 0 after it.
    pub fn point_velocity(&self, y0: f64, t: f64) -> f64 {
        if (0.0..=self.duration).contains(&t) {
            self.tip_speed() * y0 / self.span0
        } else {
            0.0
        }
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
        MorphSchedule {
            span0: 1.5,
            span1: 2.0,
            duration: 0.8,
        }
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
