//! forces (under construction)
