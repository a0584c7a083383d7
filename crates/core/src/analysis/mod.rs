//! The analyses of an assembled system: spectra, the critical-Mach search,
//! branch tracking over Mach and the time response.

pub mod flutter;
pub mod response;
pub mod search;
pub mod spectrum;
pub mod spillover;
pub mod tracking;
