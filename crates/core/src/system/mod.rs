//! The aeroelastic system: a discretization's matrices projected onto the
//! structural modes, in the scaled coordinates the eigen-solver sees, and
//! its independent blocks.

pub mod aeroelastic;
pub mod blocks;
pub mod structural;
