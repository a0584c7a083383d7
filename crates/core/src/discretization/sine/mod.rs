//! The simply supported sine basis (MODEL.md section 2): closed-form modal
//! integrals, Kirchhoff and Mindlin assembly, and the refinement levels
//! aligned with the patch edges.

pub mod alignment;
pub mod basis;
pub mod integrals;
pub mod kirchhoff;
pub mod mindlin;
