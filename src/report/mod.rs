//! report (under construction)
pub mod plot;
