//! Compressibility of the circulatory loads: none (incompressible strip theory) or the
//! Prandtl-Glauert correction, and the guards on the Mach number of a result.
//!
//! With Prandtl-Glauert the circulatory loads (those proportional to the lift-curve slope) at
//! speed V are scaled by β⁻¹ = 1/√(1 − M²), M = V/a, i.e. the slope a_W becomes a_W/β at the
//! Mach number of that speed. The p-k solution at V therefore uses the correction at V, so the
//! flutter point found is consistent with its own Mach number. The apparent-mass terms and the
//! quasi-steady pitch damping M_θ̇ are not scaled. The correction is applied through
//! [`CompressibleStrip`], an [`Aerodynamics`] that scales the per-speed operators of
//! [`StripTheory`]: the solver is unchanged and, without compressibility, the operators are
//! exactly the strip-theory ones.
//!
//! The linear correction fails as M → 1; above M = 0.7 ([`MACH_LIMIT`]) it is refused. An
//! incompressible result above M = 0.3 ([`MACH_WARNING`]) is flagged ([`MachWarning`]).

use faer::c64;
use serde::Serialize;

use super::aerodynamics::{Aerodynamics, BuildAerodynamics};
use super::error::AeroError;
use super::strip::{AeroSettings, SpeedOperators, StripTheory};
use crate::physics::structure::{Matrix, ModalModel};

/// Highest Mach number at which the Prandtl-Glauert correction is applied.
pub const MACH_LIMIT: f64 = 0.7;
/// Mach number above which an incompressible result is flagged.
pub const MACH_WARNING: f64 = 0.3;
/// Speed of sound of the standard sea-level atmosphere, m/s.
pub const SEA_LEVEL_SPEED_OF_SOUND: f64 = 340.3;

/// How the circulatory loads depend on the Mach number.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Compressibility {
    /// Incompressible: no correction.
    None,
    /// Prandtl-Glauert: circulatory loads × 1/√(1 − M²).
    PrandtlGlauert,
}

/// The compressibility model and the speed of sound it uses (also for the Mach warning of an
/// incompressible result).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CompressibilitySettings {
    /// None or Prandtl-Glauert.
    pub model: Compressibility,
    /// Speed of sound a, m/s.
    pub speed_of_sound: f64,
}

impl Default for CompressibilitySettings {
    fn default() -> Self {
        Self {
            model: Compressibility::None,
            speed_of_sound: SEA_LEVEL_SPEED_OF_SOUND,
        }
    }
}

/// A flutter speed at a Mach number where an incompressible slope is doubtful.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MachWarning {
    /// The speed, m/s.
    pub speed: f64,
    /// Its Mach number V/a.
    pub mach: f64,
}

impl std::fmt::Display for MachWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "flutter speed {:.2} m/s is at Mach {:.3} > {MACH_WARNING} with an incompressible \
             lift slope (consider `compressibility: prandtl_glauert`)",
            self.speed, self.mach
        )
    }
}

/// Prandtl-Glauert factor β⁻¹ = 1/√(1 − M²).
pub fn prandtl_glauert_factor(mach: f64) -> f64 {
    1.0 / (1.0 - mach * mach).sqrt()
}

impl CompressibilitySettings {
    /// Mach number M = V/a.
    pub fn mach(&self, v: f64) -> f64 {
        v / self.speed_of_sound
    }

    /// The factor on the circulatory loads at speed V (exactly 1 without compressibility).
    pub fn factor(&self, v: f64) -> f64 {
        match self.model {
            Compressibility::None => 1.0,
            Compressibility::PrandtlGlauert => prandtl_glauert_factor(self.mach(v)),
        }
    }

    /// Refuses a speed of sound that is not positive and, with Prandtl-Glauert, speeds up to
    /// `max_speed` above M = 0.7.
    pub fn check(&self, max_speed: f64) -> Result<(), AeroError> {
        if !(self.speed_of_sound > 0.0 && self.speed_of_sound.is_finite()) {
            return Err(AeroError::NotPositive {
                name: "speed_of_sound",
                value: self.speed_of_sound,
            });
        }
        let mach = self.mach(max_speed);
        if self.model == Compressibility::PrandtlGlauert && mach > MACH_LIMIT {
            return Err(AeroError::MachTooHigh {
                speed: max_speed,
                mach,
            });
        }
        Ok(())
    }

    /// A warning if an incompressible result at `speed` lies above M = 0.3.
    pub fn mach_warning(&self, speed: f64) -> Option<MachWarning> {
        let mach = self.mach(speed);
        (self.model == Compressibility::None && mach > MACH_WARNING)
            .then_some(MachWarning { speed, mach })
    }
}

/// Strip-theory settings with a compressibility model: builds [`CompressibleStrip`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompressibleSettings {
    /// The strip-theory settings.
    pub strip: AeroSettings,
    /// The compressibility model.
    pub compressibility: CompressibilitySettings,
}

/// Strip theory with its circulatory loads corrected for compressibility at each speed.
#[derive(Debug, Clone)]
pub struct CompressibleStrip {
    /// The incompressible operators.
    pub strip: StripTheory,
    /// The correction.
    pub compressibility: CompressibilitySettings,
}

impl BuildAerodynamics for CompressibleSettings {
    type Model = CompressibleStrip;

    // The strip-theory operators with the compressibility model (its speed of sound checked).
    fn build(&self, modal: &ModalModel) -> Result<CompressibleStrip, AeroError> {
        self.compressibility.check(0.0)?;
        Ok(CompressibleStrip {
            strip: StripTheory::new(modal, &self.strip)?,
            compressibility: self.compressibility,
        })
    }
}

impl Aerodynamics for CompressibleStrip {
    type AtSpeed = SpeedOperators;

    fn semichord(&self) -> f64 {
        self.strip.semichord()
    }

    // The incompressible slope (the correction varies with the speed).
    fn lift_slope(&self) -> f64 {
        self.strip.lift_slope()
    }

    fn depends_on_k(&self) -> bool {
        self.strip.depends_on_k()
    }

    fn add_mass(&self, rho: f64, m: &mut [f64]) {
        self.strip.add_mass(rho, m);
    }

    // The strip operators at V with their circulatory parts × β⁻¹(V/a).
    fn speed_operators(&self, rho: f64, v: f64, out: &mut SpeedOperators) {
        self.strip.speed_operators(rho, v, out);
        if self.compressibility.model == Compressibility::None {
            return;
        }
        let f = self.compressibility.factor(v);
        for x in out.damping_circ.iter_mut().chain(&mut out.stiffness_circ) {
            *x *= f;
        }
    }

    fn add_at_k(&self, at: &SpeedOperators, k: f64, c: &mut [c64], kk: &mut [c64]) {
        self.strip.add_at_k(at, k, c, kk);
    }

    fn static_stiffness(&self) -> Matrix {
        self.strip.static_stiffness()
    }

    // β⁻¹(V/a): the static stiffness is circulatory.
    fn static_scale(&self, v: f64) -> f64 {
        self.compressibility.factor(v)
    }

    // ρV²β⁻¹(V) = ρV0²: V⁴ = V0⁴(1 − V²/a²), V² = (−V0⁴/a² + √(V0⁸/a⁴ + 4V0⁴))/2.
    fn static_speed(&self, v0: f64) -> f64 {
        match self.compressibility.model {
            Compressibility::None => v0,
            Compressibility::PrandtlGlauert => {
                let a2 = self.compressibility.speed_of_sound.powi(2);
                let v04 = v0.powi(4);
                (0.5 * (-v04 / a2 + (v04 * v04 / (a2 * a2) + 4.0 * v04).sqrt())).sqrt()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_and_guards() {
        let pg = CompressibilitySettings {
            model: Compressibility::PrandtlGlauert,
            speed_of_sound: 340.0,
        };
        assert_eq!(CompressibilitySettings::default().factor(300.0), 1.0);
        // M = 0.6: β = 0.8.
        assert!((pg.factor(204.0) - 1.25).abs() < 1e-12);
        assert!(pg.check(238.0).is_ok());
        assert!(matches!(
            pg.check(240.0),
            Err(AeroError::MachTooHigh { .. })
        ));
        let none = CompressibilitySettings::default();
        assert!(none.check(1000.0).is_ok());
        assert!(none.mach_warning(100.0).is_none());
        let w = none.mach_warning(120.0).unwrap();
        assert!((w.mach - 120.0 / 340.3).abs() < 1e-12);
        assert!(pg.mach_warning(200.0).is_none());
    }
}
