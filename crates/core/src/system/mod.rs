//! The aeroelastic system: a discretization's matrices projected onto the
//! structural modes, in the scaled coordinates the eigen-solver sees, and
//! its independent blocks, and the parts of it that models differing only
//! in their feedback gains share.

pub mod aeroelastic;
pub mod blocks;
pub mod buckling;
pub mod cost;
pub mod lqg;
pub mod nonlinear;
pub mod shared;
pub mod structural;
