//! `pipeline`: flutter of a span-morphing (telescopic) wing, from strip theory or from
//! OpenFOAM simulations of the morph.
//!
//! Data flows one way: [`spec`] (the YAML pipeline) → the physics inputs ([`structure`],
//! [`aero`], [`morph`]) → [`flutter`] (p-k) → [`report`]. The CFD path adds
//! [`geometry`] and [`foam`] (case writing), [`runner`] (supervised solvers), [`forces`]
//! (force histories) and [`slopes`] (lift-curve slopes), orchestrated by [`stages`].

pub mod aero;
pub mod analysis;
pub mod atomic;
pub mod flutter;
pub mod foam;
pub mod forces;
pub mod geometry;
pub mod model;
pub mod morph;
pub mod plan;
pub mod report;
pub mod runner;
pub mod slopes;
pub mod spec;
pub mod stages;
pub mod structure;
