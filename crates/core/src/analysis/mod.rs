//! The analyses of an assembled system: spectra, the critical-Mach search,
//! branch tracking over Mach and the time response; and linear buckling
//! under the in-plane prestress.

pub mod buckling;
pub mod excitation;
pub mod flutter;
pub mod refine;
pub mod response;
pub mod search;
pub mod spectrum;
pub mod spillover;
pub mod tracking;
