//! Discretizations: the Mach-independent matrices of a model in some set
//! of generalised coordinates. The sine basis (Kirchhoff and Mindlin) is
//! the paper's.

pub mod sine;
