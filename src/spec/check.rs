//! Physical validation after parsing: every failure is a field path and a message, collected
//! (not stopped at the first) and located in the YAML text by [`super::locate`].

/// One validation failure, before its line and column are looked up.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Problem {
    /// Dotted field path such as `aero[1].lift_slope`.
    pub field: String,
    /// What is wrong and what was expected.
    pub message: String,
}

/// The failures found so far.
#[derive(Debug, Default)]
pub(crate) struct Checks {
    pub problems: Vec<Problem>,
}

impl Checks {
    /// Record a failure.
    pub fn fail(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem {
            field: field.into(),
            message: message.into(),
        });
    }

    /// Record `message` unless `ok`; returns `ok`.
    pub fn require(
        &mut self,
        ok: bool,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> bool {
        if !ok {
            self.fail(field, message);
        }
        ok
    }

    /// A finite positive value.
    pub fn positive(&mut self, field: &str, v: f64) -> bool {
        let ok = v.is_finite() && v > 0.0;
        let v = num(v);
        self.require(ok, field, format!("expected a positive number, found {v}"))
    }

    /// A finite positive value at most `max` (in `unit`); `why` says where the bound comes
    /// from (beyond it results and plots stop being finite or meaningful).
    pub fn bounded(&mut self, field: &str, v: f64, max: f64, unit: &str, why: &str) -> bool {
        if !self.positive(field, v) {
            return false;
        }
        self.require(
            v <= max,
            field,
            format!(
                "expected at most {}{}{unit} ({why}), found {}",
                num(max),
                if unit.is_empty() { "" } else { " " },
                num(v)
            ),
        )
    }

    /// A finite value in the open interval (lo, hi).
    pub fn inside(&mut self, field: &str, v: f64, lo: f64, hi: f64, what: &str) -> bool {
        let ok = v.is_finite() && v > lo && v < hi;
        self.require(
            ok,
            field,
            format!(
                "expected {what} (between {lo} and {hi}, exclusive), found {}",
                num(v)
            ),
        )
    }

    /// A name that becomes a file or directory name: at most [`limits::NAME_CHARS`] characters.
    pub fn name_length(&mut self, field: &str, name: &str) -> bool {
        let n = name.chars().count();
        self.require(
            n <= limits::NAME_CHARS,
            field,
            format!(
                "a name of {n} characters is too long to serve as a file name (at most {})",
                limits::NAME_CHARS
            ),
        )
    }

    /// A finite number.
    pub fn finite(&mut self, field: &str, v: f64) -> bool {
        self.require(v.is_finite(), field, "expected a finite number")
    }

    /// Whether nothing failed since `mark` (a count of problems taken earlier).
    pub fn clean_since(&self, mark: usize) -> bool {
        self.problems.len() == mark
    }

    /// The current number of problems, for [`Self::clean_since`].
    pub fn mark(&self) -> usize {
        self.problems.len()
    }
}

/// A number for a message: plain when short, in exponent form when very large or small (so
/// 1e300 is not printed with 300 digits).
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Physical bounds shared by the sections: beyond them a result, a plot axis or a file name
/// stops being finite or meaningful.
pub(crate) mod limits {
    /// Densities, kg/m³: 1000 kg/m³ is water, far beyond any air.
    pub const DENSITY: f64 = 1e3;
    /// Speeds, m/s: 10 km/s is beyond orbital speed, far outside strip theory.
    pub const SPEED: f64 = 1e4;
    /// Lengths (spans, chords, box dimensions), m.
    pub const LENGTH: f64 = 1e3;
    /// Mass per length, kg/m.
    pub const MASS_PER_LENGTH: f64 = 1e6;
    /// Mass per area, kg/m².
    pub const MASS_PER_AREA: f64 = 1e6;
    /// Bending and torsional stiffness, N·m².
    pub const STIFFNESS: f64 = 1e15;
    /// Elastic moduli, Pa (diamond is about 1.2e12 Pa).
    pub const MODULUS: f64 = 1e13;
    /// Pitch inertia per length, kg·m.
    pub const PITCH_INERTIA: f64 = 1e9;
    /// Kinematic viscosity, m²/s (air is 1.5e-5, glycerine about 1e-3).
    pub const VISCOSITY: f64 = 1.0;
    /// Lift-curve slope, per radian (thin-airfoil theory gives 2π).
    pub const LIFT_SLOPE: f64 = 100.0;
    /// Characters of a name that becomes a file or directory name (file systems allow 255 bytes).
    pub const NAME_CHARS: usize = 100;
}
