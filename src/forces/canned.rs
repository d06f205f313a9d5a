//! Canned aero backend (under construction).
