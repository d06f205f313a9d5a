//! aero (under construction)
