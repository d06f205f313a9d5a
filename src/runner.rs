//! runner (under construction)
