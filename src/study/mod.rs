//! Studies of many cases: what they share and what they tell together. [`gci`] estimates the
//! discretisation uncertainty of a mesh-refinement study.

pub mod gci;
