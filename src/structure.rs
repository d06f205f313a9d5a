//! structure (under construction)
