//! `report`: how the figures and tables show their values, and which states the NASTRAN-like
//! flutter summary (`flutter_summary.f06`) lists.

use serde::{Deserialize, Serialize};

/// Presentation settings of a run's results.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct ReportSpec {
    /// Damping in the V-g figures: `g` (NASTRAN's g = 2 Re(p)/Im(p), default) or `zeta`
    /// (the damping ratio ζ). `vg.csv` carries both.
    #[serde(default)]
    pub damping: DampingChoice,
    /// Frequencies in figures and tables: `hz` (default) or `rad_s`.
    #[serde(default)]
    pub frequency: FrequencyChoice,
    /// States in `flutter_summary.f06` (a subcase per variant and state): `first` (default),
    /// `last` or `all`.
    #[serde(default)]
    pub f06: F06States,
}

/// How damping is shown.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DampingChoice {
    /// NASTRAN's structural damping g.
    #[default]
    G,
    /// The damping ratio ζ.
    Zeta,
}

/// The unit of frequencies.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FrequencyChoice {
    /// Hertz.
    #[default]
    Hz,
    /// Radians per second.
    RadS,
}

/// Which states of each variant `flutter_summary.f06` lists.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum F06States {
    /// The first state (the baseline, or the first CFD evaluation).
    #[default]
    First,
    /// The last state (the largest extension, or the end of the settle).
    Last,
    /// Every state.
    All,
}

impl F06States {
    /// The indices of the listed states among `n`.
    pub fn pick(self, n: usize) -> std::ops::Range<usize> {
        match (self, n) {
            (_, 0) => 0..0,
            (F06States::First, _) => 0..1,
            (F06States::Last, n) => n - 1..n,
            (F06States::All, n) => 0..n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_names() {
        let r: ReportSpec = serde_saphyr::from_str("{}").unwrap();
        assert_eq!(r, ReportSpec::default());
        let r: ReportSpec =
            serde_saphyr::from_str("{damping: zeta, frequency: rad_s, f06: all}").unwrap();
        assert_eq!(r.damping, DampingChoice::Zeta);
        assert_eq!(r.frequency, FrequencyChoice::RadS);
        assert_eq!(r.f06.pick(3), 0..3);
        assert_eq!(F06States::Last.pick(3), 2..3);
        assert_eq!(F06States::First.pick(0), 0..0);
    }
}
