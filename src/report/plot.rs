//! Plots (under construction)
