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
        self.require(ok, field, format!("expected a positive number, found {v}"))
    }

    /// A finite value in the open interval (lo, hi).
    pub fn inside(&mut self, field: &str, v: f64, lo: f64, hi: f64, what: &str) -> bool {
        let ok = v.is_finite() && v > lo && v < hi;
        self.require(
            ok,
            field,
            format!("expected {what} (between {lo} and {hi}, exclusive), found {v}"),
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
