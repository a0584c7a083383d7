//! Closed-loop stability without flow (spillover, MODEL.md section 13): the
//! controlled structure in vacuo, (M + Mp) r_tt + Cp r_t + (K + Kp) r = 0.
//!
//! Collocated, dual sensors (the patch's own strain) make Kp and Cp
//! symmetric positive semi-definite, and such a loop can never be unstable.
//! A point sensor makes them non-symmetric: a gain that stiffens the
//! modes it targets can drive a higher structural mode unstable before
//! any flow acts. Every result that involves control reports this check.

use crate::analysis::search::INSTABILITY_THRESHOLD;
use crate::error::Result;
use crate::system::aeroelastic::AeroelasticSystem;
use crate::system::blocks::Blocks;
use faer::c64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The in-vacuo closed loop's stability.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spillover {
    /// Whether every eigenvalue of the controlled structure without flow has
    /// Re(lambda) <= 1e-9 omega_1 (the flutter search's threshold).
    pub stable: bool,
    /// The largest Re(lambda) (1/s): the growth rate of the least stable
    /// closed-loop mode (zero or below for a stable loop without damping).
    pub max_growth_rate: f64,
    /// When unstable: the structural mode (dominant (p, q) label) that
    /// carries the first (lowest-frequency) unstable closed-loop mode.
    pub unstable_mode: Option<(usize, usize)>,
    /// When unstable: its frequency Im(lambda) / 2 pi (Hz).
    pub unstable_frequency_hz: Option<f64>,
}

impl AeroelasticSystem {
    /// The spillover check of the model's controller ([`Spillover`]);
    /// `None` without a nonzero gain.
    pub fn spillover(&self) -> Result<Option<Spillover>> {
        if !self.model().control().is_some_and(|c| c.is_active()) {
            return Ok(None);
        }
        let blocks = Blocks::find(self);
        let Some((top, _)) = blocks.least_stable_mode(self, 0.0, 0.0)? else { return Ok(None) };
        let threshold = INSTABILITY_THRESHOLD * self.time_scale();
        let stable = top.re <= threshold;
        let (mut unstable_mode, mut unstable_frequency_hz) = (None, None);
        // The first (lowest-frequency) unstable mode, in the solver's scaled
        // eigenvalues (lambda / omega_1).
        let t = INSTABILITY_THRESHOLD;
        let first = |z: c64, best: c64| z.re > t && (best.re <= t || z.im < best.im);
        if let (false, Some((lam, q))) = (stable, blocks.select_mode(self, 0.0, 0.0, first)?) {
            unstable_mode = self.by_energy(&q, lam).first().map(|&k| self.modes().labels[k]);
            unstable_frequency_hz = Some(lam.im / (2.0 * PI));
        }
        Ok(Some(Spillover { stable, max_growth_rate: top.re, unstable_mode, unstable_frequency_hz }))
    }
}
