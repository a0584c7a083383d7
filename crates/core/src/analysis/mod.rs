//! The analyses of an assembled system: spectra, the critical-Mach search,
//! branch tracking over Mach (with the sweep's flutter marker), the time
//! response and response series over several cases and Mach numbers; and linear buckling
//! under the in-plane prestress.

pub mod buckling;
pub mod excitation;
pub mod flutter;
pub mod nonlinear;
pub mod refine;
pub mod resolution;
pub mod response;
pub mod search;
pub mod sensitivity;
pub mod series;
pub mod spectrum;
pub mod spillover;
pub mod sweep;
pub mod tracking;
