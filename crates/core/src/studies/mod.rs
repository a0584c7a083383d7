//! Many analyses of related models: the convergence report over a
//! discretization's refinement sequence, and parameter studies.

pub mod convergence;
pub mod study;
