//! report (under construction)
pub mod html;
pub mod plot;
