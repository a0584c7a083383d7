//! Many analyses of related models: the convergence report over a
//! discretization's refinement sequence, parameter studies, and what the
//! points of a study share.

pub mod convergence;
pub mod reuse;
pub mod study;
