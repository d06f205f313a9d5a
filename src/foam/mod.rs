//! OpenFOAM case writing (under construction)
