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
    /// The accuracy (1/s) of the computed Re(lambda), given when the largest
    /// growth rate is above the flutter search's threshold but within it:
    /// the growth rate is then rounding, not an instability, and the loop
    /// is judged stable ([`eigenvalue_accuracy`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub within_rounding: Option<f64>,
}

/// The accuracy of the computed eigenvalues of the scaled state matrices
/// `blocks` (in their scaled units): a backward-stable eigen-solver returns
/// the exact eigenvalues of A + E with ||E||_F about n eps ||A||_F, n the
/// order, so a well-conditioned eigenvalue is known to that much; the
/// largest bound over the blocks.
pub fn eigenvalue_accuracy(blocks: &[faer::Mat<f64>]) -> f64 {
    blocks.iter().map(|a| a.nrows() as f64 * f64::EPSILON * a.norm_l2()).fold(0.0, f64::max)
}

impl AeroelasticSystem {
    /// The spillover check of the model's controller ([`Spillover`]);
    /// `None` without a nonzero gain.
    pub fn spillover(&self) -> Result<Option<Spillover>> {
        if !self.model().control().is_some_and(|c| c.is_active()) {
            return Ok(None);
        }
        if let Some(comp) = self.model().compensator() {
            return self.joined_spillover(comp).map(Some);
        }
        let blocks = Blocks::find(self);
        let Some((top, _)) = blocks.least_stable_mode(self, 0.0, 0.0)? else { return Ok(None) };
        let states: Vec<_> = blocks.members.iter().map(|idx| self.scaled_state(idx, 0.0, 0.0)).collect();
        let accuracy = eigenvalue_accuracy(&states) * self.time_scale();
        let (stable, within_rounding) = judged(top.re, accuracy, self.time_scale());
        let (mut unstable_mode, mut unstable_frequency_hz) = (None, None);
        // The first (lowest-frequency) unstable mode, in the solver's scaled
        // eigenvalues (lambda / omega_1).
        let t = INSTABILITY_THRESHOLD;
        let t = t.max(accuracy / self.time_scale());
        let first = |z: c64, best: c64| z.re > t && (best.re <= t || z.im < best.im);
        if let (false, Some((lam, q))) = (stable, blocks.select_mode(self, 0.0, 0.0, first)?) {
            unstable_mode = self.by_energy(&q, lam).first().map(|&k| self.modes().labels[k]);
            unstable_frequency_hz = Some(lam.im / (2.0 * PI));
        }
        Ok(Some(Spillover { stable, max_growth_rate: top.re, unstable_mode, unstable_frequency_hz, within_rounding }))
    }

    /// The spillover check of the system joined with the LQG compensator
    /// `comp` (its 2N + n_c eigenvalues without flow, the same rules).
    fn joined_spillover(&self, comp: &crate::model::compensator::Compensator) -> Result<Spillover> {
        let ((values, q), state) = self.joined(comp).modes(0.0, 0.0, true)?;
        let q = q.unwrap_or_default();
        let ts = self.time_scale();
        let accuracy = eigenvalue_accuracy(&[state]) * ts;
        let top = values.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        let (stable, within_rounding) = judged(top, accuracy, ts);
        let t = (INSTABILITY_THRESHOLD * ts).max(accuracy);
        let first = (0..values.len())
            .filter(|&k| values[k].re > t && values[k].im >= 0.0)
            .min_by(|&i, &j| values[i].im.total_cmp(&values[j].im));
        let (mut unstable_mode, mut unstable_frequency_hz) = (None, None);
        if let (false, Some(k)) = (stable, first) {
            unstable_mode =
                q.get(k).and_then(|v| self.by_energy(v, values[k]).first().map(|&m| self.modes().labels[m]));
            unstable_frequency_hz = Some(values[k].im / (2.0 * PI));
        }
        Ok(Spillover { stable, max_growth_rate: top, unstable_mode, unstable_frequency_hz, within_rounding })
    }
}

/// The verdict of the check on a closed loop whose largest growth rate
/// is `top` (1/s), its eigenvalues known to `accuracy` (1/s), omega_1 =
/// `ts`: stable when `top` is at most the flutter search's threshold or
/// within that accuracy (a growth rate within the eigenvalues' own
/// accuracy is rounding), and the accuracy when it decided.
fn judged(top: f64, accuracy: f64, ts: f64) -> (bool, Option<f64>) {
    let threshold = INSTABILITY_THRESHOLD * ts;
    let within_rounding = (top > threshold && top <= accuracy).then_some(accuracy);
    (top <= threshold.max(accuracy), within_rounding)
}
