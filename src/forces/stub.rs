//! Synthetic aero backend (under construction).
