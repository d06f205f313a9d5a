//! flutter (under construction)
