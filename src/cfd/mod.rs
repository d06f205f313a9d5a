//! The CFD side: the NACA wing surface ([`geometry`]), OpenFOAM case writing and the version
//! table ([`foam`]), force histories of every OpenFOAM dialect ([`forces`]) and lift-curve
//! slopes derived from them ([`slopes`]), and the criterion that ends the settle when the
//! lift has settled ([`settle`]).

pub mod foam;
pub mod forces;
pub mod geometry;
pub mod settle;
pub mod slopes;
