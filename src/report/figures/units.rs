//! How quantities are shown: speeds and frequencies in SI units or non-dimensional (a typical
//! section), frequencies in Hz or rad/s, damping as NASTRAN's g = 2 Re p/Im p or as the ratio ζ.
//! Figures and report pages take these settings from their caller and format every value and
//! label through them.

use serde::Serialize;

/// Units of speeds and frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub enum Units {
    /// Speeds in m/s, frequencies in Hz or rad/s, spans in m.
    #[default]
    Si,
    /// A typical section: speeds as V/(bω_θ) and frequencies as ω/ω_θ; it has no span.
    Nondimensional {
        /// Semi-chord b, m.
        semi_chord_m: f64,
        /// Pitch frequency ω_θ, rad/s.
        omega_theta_rad_s: f64,
    },
}

/// Unit of frequencies in SI (the data are always in Hz).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum FrequencyUnit {
    /// Hertz.
    #[default]
    Hz,
    /// Radians per second (ω = 2π f).
    RadPerS,
}

/// How damping is shown (the data are always the ratio ζ = −Re(p)/|p|).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum DampingAxis {
    /// NASTRAN's damping g = 2 Re(p)/Im(p) = −2ζ/√(1 − ζ²) (positive: unstable; ≈ −2ζ for
    /// light damping), as in a SOL 145 flutter summary and `vg.csv`'s `damping_g`.
    #[default]
    G,
    /// The damping ratio ζ in percent (negative: unstable).
    Zeta,
}

impl DampingAxis {
    /// The shown value of damping ratio `zeta` of an oscillatory root: g = −2ζ/√(1 − ζ²),
    /// or 100ζ %.
    pub fn value(self, zeta: f64) -> f64 {
        match self {
            // g = 2 Re p/Im p with Re p = −ζ|p| and Im p = |p|√(1 − ζ²).
            DampingAxis::G => -2.0 * zeta / (1.0 - zeta * zeta).max(0.0).sqrt(),
            DampingAxis::Zeta => 100.0 * zeta,
        }
    }

    /// The largest |damping| the axis shows: |g| = 2 (ζ ≈ 0.71), |ζ| = 100 %.
    pub fn limit(self) -> f64 {
        match self {
            DampingAxis::G => 2.0,
            DampingAxis::Zeta => 100.0,
        }
    }

    /// The sign of the shown damping of an unstable root: +1 for g, −1 for ζ.
    pub fn unstable_sign(self) -> f64 {
        match self {
            DampingAxis::G => 1.0,
            DampingAxis::Zeta => -1.0,
        }
    }

    /// The axis description.
    pub fn axis(self) -> &'static str {
        match self {
            DampingAxis::G => "damping g (> 0 unstable)",
            DampingAxis::Zeta => "damping ratio ζ % (< 0 unstable)",
        }
    }

    /// The quantity in a sentence ("damping g", "damping ratio ζ").
    pub fn name(self) -> &'static str {
        match self {
            DampingAxis::G => "damping g = 2 Re p/Im p",
            DampingAxis::Zeta => "damping ratio ζ",
        }
    }
}

impl Units {
    /// Whether speeds and frequencies are non-dimensional.
    pub fn is_nondimensional(self) -> bool {
        matches!(self, Units::Nondimensional { .. })
    }

    /// The shown value of speed `v_m_s`: V in m/s, or V/(bω_θ).
    pub fn speed(self, v_m_s: f64) -> f64 {
        match self {
            Units::Si => v_m_s,
            Units::Nondimensional {
                semi_chord_m,
                omega_theta_rad_s,
            } => v_m_s / (semi_chord_m * omega_theta_rad_s),
        }
    }

    /// The speed axis description.
    pub fn speed_axis(self) -> &'static str {
        match self {
            Units::Si => "airspeed V (m/s)",
            Units::Nondimensional { .. } => "reduced speed V/(bω_θ)",
        }
    }

    /// A speed with its unit: "136.9 m/s", or "2.170".
    pub fn speed_value(self, v_m_s: f64) -> String {
        match self {
            Units::Si => format!("{v_m_s:.1} m/s"),
            Units::Nondimensional { .. } => format!("{:.3}", self.speed(v_m_s)),
        }
    }

    /// A named speed: "V_F = 136.9 m/s", or "V_F/(bω_θ) = 2.170" (`sub` = "F").
    pub fn named_speed(self, sub: &str, v_m_s: f64) -> String {
        match self {
            Units::Si => format!("V_{sub} = {}", self.speed_value(v_m_s)),
            Units::Nondimensional { .. } => {
                format!("V_{sub}/(bω_θ) = {}", self.speed_value(v_m_s))
            }
        }
    }

    /// A speed in a phrase: "136.9 m/s", or "V/(bω_θ) = 2.170".
    pub fn speed_phrase(self, v_m_s: f64) -> String {
        match self {
            Units::Si => self.speed_value(v_m_s),
            Units::Nondimensional { .. } => format!("V/(bω_θ) = {}", self.speed_value(v_m_s)),
        }
    }

    /// A table header for a named speed: "V_F m/s", or "V_F/(bω_θ)".
    pub fn speed_header(self, sub: &str) -> String {
        match self {
            Units::Si => format!("V_{sub} m/s"),
            Units::Nondimensional { .. } => format!("V_{sub}/(bω_θ)"),
        }
    }

    /// The shown value of frequency `f_hz`: f in Hz, ω in rad/s, or ω/ω_θ.
    pub fn frequency(self, unit: FrequencyUnit, f_hz: f64) -> f64 {
        let omega = std::f64::consts::TAU * f_hz;
        match (self, unit) {
            (
                Units::Nondimensional {
                    omega_theta_rad_s, ..
                },
                _,
            ) => omega / omega_theta_rad_s,
            (Units::Si, FrequencyUnit::Hz) => f_hz,
            (Units::Si, FrequencyUnit::RadPerS) => omega,
        }
    }

    /// The frequency axis description.
    pub fn frequency_axis(self, unit: FrequencyUnit) -> &'static str {
        match (self, unit) {
            (Units::Nondimensional { .. }, _) => "frequency ratio ω/ω_θ",
            (Units::Si, FrequencyUnit::Hz) => "frequency f (Hz)",
            (Units::Si, FrequencyUnit::RadPerS) => "frequency ω (rad/s)",
        }
    }

    /// The unit symbol of shown frequencies: "Hz", "rad/s", or "" (non-dimensional).
    pub fn frequency_symbol(self, unit: FrequencyUnit) -> &'static str {
        match (self, unit) {
            (Units::Nondimensional { .. }, _) => "",
            (Units::Si, FrequencyUnit::Hz) => "Hz",
            (Units::Si, FrequencyUnit::RadPerS) => "rad/s",
        }
    }

    /// A frequency with its unit: "11.14 Hz", "70.02 rad/s", or "0.644".
    pub fn frequency_value(self, unit: FrequencyUnit, f_hz: f64) -> String {
        let v = self.frequency(unit, f_hz);
        match self.frequency_symbol(unit) {
            "" => format!("{v:.3}"),
            symbol => format!("{v:.2} {symbol}"),
        }
    }

    /// A frequency in a phrase: "11.14 Hz", "70.02 rad/s", or "ω/ω_θ = 0.644".
    pub fn frequency_phrase(self, unit: FrequencyUnit, f_hz: f64) -> String {
        match self {
            Units::Si => self.frequency_value(unit, f_hz),
            Units::Nondimensional { .. } => {
                format!("ω/ω_θ = {}", self.frequency_value(unit, f_hz))
            }
        }
    }

    /// A named frequency: "f_F = 11.14 Hz", "ω_F = 70.02 rad/s", or "ω_F/ω_θ = 0.644".
    pub fn named_frequency(self, unit: FrequencyUnit, sub: &str, f_hz: f64) -> String {
        let v = self.frequency_value(unit, f_hz);
        match (self, unit) {
            (Units::Nondimensional { .. }, _) => format!("ω_{sub}/ω_θ = {v}"),
            (Units::Si, FrequencyUnit::Hz) => format!("f_{sub} = {v}"),
            (Units::Si, FrequencyUnit::RadPerS) => format!("ω_{sub} = {v}"),
        }
    }

    /// A table header for a named frequency: "f_F Hz", "ω_F rad/s", or "ω_F/ω_θ".
    pub fn frequency_header(self, unit: FrequencyUnit, sub: &str) -> String {
        match (self, unit) {
            (Units::Nondimensional { .. }, _) => format!("ω_{sub}/ω_θ"),
            (Units::Si, FrequencyUnit::Hz) => format!("f_{sub} Hz"),
            (Units::Si, FrequencyUnit::RadPerS) => format!("ω_{sub} rad/s"),
        }
    }
}

/// `x` to `digits` significant digits, without an exponent ("36.7", "279", "1750", "0.0123").
pub fn significant(x: f64, digits: u32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let scale = 10f64.powi(magnitude + 1 - digits as i32);
    let rounded = (x / scale).round() * scale;
    format!("{rounded:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    const SECTION: Units = Units::Nondimensional {
        semi_chord_m: 2.0,
        omega_theta_rad_s: 5.0,
    };

    #[test]
    fn si_texts_carry_units() {
        let u = Units::Si;
        assert_eq!(u.named_speed("F", 136.94), "V_F = 136.9 m/s");
        assert_eq!(
            u.named_frequency(FrequencyUnit::Hz, "F", 11.144),
            "f_F = 11.14 Hz"
        );
        assert_eq!(u.frequency_value(FrequencyUnit::RadPerS, 1.0), "6.28 rad/s");
        assert_eq!(u.speed_header("div"), "V_div m/s");
    }

    #[test]
    fn nondimensional_values_are_scaled_and_unitless() {
        // V/(bω_θ) = 20/(2·5) = 2; ω/ω_θ = 2π·(5/2π)/5 = 1.
        assert!((SECTION.speed(20.0) - 2.0).abs() < 1e-12);
        let f = 5.0 / std::f64::consts::TAU;
        assert!((SECTION.frequency(FrequencyUnit::Hz, f) - 1.0).abs() < 1e-12);
        assert_eq!(SECTION.named_speed("F", 20.0), "V_F/(bω_θ) = 2.000");
        assert_eq!(
            SECTION.named_frequency(FrequencyUnit::Hz, "F", f),
            "ω_F/ω_θ = 1.000"
        );
        for text in [
            SECTION.speed_axis(),
            SECTION.frequency_axis(FrequencyUnit::Hz),
        ] {
            assert!(!text.contains("m/s") && !text.contains("Hz"), "{text}");
        }
    }

    #[test]
    fn damping_as_g_or_zeta() {
        // g = −2ζ/√(1 − ζ²): 0.06/√0.9991.
        assert!((DampingAxis::G.value(-0.03) - 0.06 / 0.9991f64.sqrt()).abs() < 1e-15);
        assert_eq!(DampingAxis::Zeta.value(-0.03), -3.0);
        assert_eq!(DampingAxis::default(), DampingAxis::G);
    }

    #[test]
    fn significant_digits() {
        assert_eq!(significant(36.71, 3), "36.7");
        assert_eq!(significant(279.4, 3), "279");
        assert_eq!(significant(1754.0, 3), "1750");
        assert_eq!(significant(0.012345, 3), "0.0123");
    }
}
