//! slopes (under construction)
