//! What an answer must meet: the range and tolerance of the critical-Mach
//! search, and the convergence target a result is grown to.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Settings of the critical-Mach search (`[analysis]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// Lowest Mach number searched.
    pub mach_min: f64,
    /// Highest Mach number searched.
    pub mach_max: f64,
    /// Largest scan step.
    pub mach_step: f64,
    /// Tolerance on the critical Mach number.
    pub tolerance: f64,
}

/// `[modes] target`: the convergence a result must reach.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConvergenceTarget {
    /// Largest accepted estimated relative error of the extrapolated value.
    pub relative_error: f64,
}
