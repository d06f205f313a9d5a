//! Theodorsen's function C(k), the lift deficiency of a harmonically oscillating thin aerofoil:
//! exact from the Hankel functions (`exact.rs`), served by a quintic Hermite table of exact
//! values (`table.rs`), or R.T. Jones' approximation with its time-domain twin, Wagner's
//! indicial function (`jones.rs`).

mod exact;
mod jones;
mod table;

use faer::c64;
use serde::Serialize;

pub use exact::{theodorsen_exact, theodorsen_exact_derivatives};
pub use jones::{JONES_TERMS, theodorsen_jones, wagner};
pub use table::theodorsen_tabulated;

/// Which approximation of Theodorsen's function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TheodorsenFunction {
    /// Exact C(k) from Hankel functions (served by [`theodorsen_tabulated`], ≤ 10⁻¹³ from them).
    Exact,
    /// R.T. Jones' two-lag approximation.
    Jones,
}

impl TheodorsenFunction {
    /// C(k) for reduced frequency k ≥ 0.
    pub fn eval(self, k: f64) -> c64 {
        match self {
            TheodorsenFunction::Exact => theodorsen_tabulated(k),
            TheodorsenFunction::Jones => theodorsen_jones(k),
        }
    }
}
