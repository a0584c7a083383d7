//! The convergence of the natural frequencies over a discretization's own
//! refinement sequence ([`crate::Discretization::refinement`], the levels
//! of the flutter report): the i-th natural frequency of the requested
//! basis is matched with the i-th of every level, and omega_i is
//! extrapolated over the levels by
//! [`crate::studies::extrapolation::extrapolate`] (on meshes that are not
//! scaled copies, [`unscaled_meshes`]: no order claimed). The bases are
//! conforming (Rayleigh-Ritz), so by the min-max principle each level's
//! i-th frequency lies above the exact i-th and falls to it as the level
//! grows. Matching by the (p, q) label instead went wrong where a coarse
//! level swaps the labels of two modes of near frequencies: on a clamped
//! aluminium square, (3,1) and (1,3), 0.5 % apart, reported 4.7e-3 on 24
//! spans, where the error is 2e-7.
//!
//! Under `[discretization] kind = "auto"`, a plate without patches on the
//! spline basis (clamped or free edges, bending-twist coupling) with no
//! spline key of the case's own: [`frequencies_to_target`] grows the basis
//! ([`crate::Discretization::grown`]) until the lowest
//! [`FREQUENCY_TARGET_MODES`] frequencies each report a relative error of
//! at most [`FREQUENCY_TARGET`] (a clamped [0/90]2s square: from 12 x 12 to
//! 20 x 20 functions, 0.4 s). On the sine basis of an SSSS plate the modes
//! of a plain plate are exact, and the basis is kept. A patch case keeps
//! its basis: the patch's edges limit its levels to an order near 1.4, and
//! the built-in case still reports 4.5e-6 after six growths (158 x 158
//! functions, 70 s), so its report gives each frequency's error instead.

use crate::analysis::spectrum::NaturalMode;
use crate::error::Result;
use crate::model::Model;
use crate::studies::extrapolation::{extrapolate, unscaled_meshes, Extrapolation};
use crate::system::cost::Request;
use crate::AeroelasticSystem;
use serde::Serialize;

/// The relative error of each of the lowest [`FREQUENCY_TARGET_MODES`]
/// natural frequencies that [`frequencies_to_target`] grows the basis to.
pub const FREQUENCY_TARGET: f64 = 1e-6;

/// How many of the lowest natural frequencies [`FREQUENCY_TARGET`] holds for.
pub const FREQUENCY_TARGET_MODES: usize = 8;

/// At most this many growths of the basis in [`frequencies_to_target`].
pub const MAX_GROWTHS: usize = 6;

/// The estimated error of each natural frequency of a system.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyConvergence {
    /// The (x, y) size of each level, coarsest first; the last is the
    /// requested basis.
    pub levels: Vec<(usize, usize)>,
    /// For each natural mode of the requested basis, in its order: the
    /// extrapolated omega (rad/s) and its estimated error, when at least
    /// three levels have that many modes (else `None`).
    pub modes: Vec<Option<Extrapolation>>,
}

impl FrequencyConvergence {
    /// Whether the lowest `count` modes (of natural frequencies `omega`)
    /// each have an estimated relative error of at most `target`.
    pub fn meets(&self, omega: &[f64], count: usize, target: f64) -> bool {
        omega.iter().take(count).enumerate().all(|(i, &w)| self.relative_error(i, w).is_some_and(|e| e <= target))
    }

    /// The estimated relative error of mode `i`'s omega on the requested
    /// basis: |omega - L| + error, over L (`None` without an estimate).
    pub fn relative_error(&self, i: usize, omega: f64) -> Option<f64> {
        let e = self.modes.get(i)?.as_ref()?;
        Some(((omega - e.limit).abs() + e.error) / e.limit.abs())
    }
}

/// The natural modes of `sys` on every level of its discretization's
/// refinement, and the extrapolation of each mode's omega over them (module
/// docs). Each coarser level keeps `modes.retained` (at most its own
/// coordinates); a level that fails is left out of `levels`.
pub fn frequencies_converged(sys: &AeroelasticSystem) -> Result<FrequencyConvergence> {
    let model = sys.model();
    let refinement = model.discretization().refinement(model.structure());
    let mine = sys.natural_modes();
    let mut levels = Vec::new();
    let mut measures = Vec::new();
    let mut spectra: Vec<Vec<NaturalMode>> = Vec::new();
    for level in &refinement.levels {
        let same = level.size == model.discretization().size();
        let modes = if same {
            mine.clone()
        } else {
            // A coarser level that cannot be solved (refused by a limit,
            // say) leaves no values: the modes it would give are then
            // extrapolated over the others, or not at all.
            let dof = level.discretization.dof(model.structure());
            let retained = model.retained().map(|k| k.min(dof));
            match model.with_discretization(level.discretization.clone(), retained).system() {
                Ok(sys) => sys.natural_modes(),
                Err(_) => continue,
            }
        };
        levels.push(level.size);
        measures.push(level.measure);
        spectra.push(modes);
    }
    let modes = (0..mine.len())
        .map(|i| {
            let (ms, vs): (Vec<f64>, Vec<f64>) =
                measures.iter().zip(&spectra).filter_map(|(&x, s)| s.get(i).map(|n| (x, n.omega))).unzip();
            if vs.len() < 3 {
                return None;
            }
            if refinement.meshes && !refinement.aligned {
                unscaled_meshes(&ms, &vs)
            } else {
                extrapolate(&ms, &vs)
            }
        })
        .collect();
    Ok(FrequencyConvergence { levels, modes })
}

/// The natural modes of `model` and their convergence, the basis grown
/// under `kind = "auto"` on the spline basis until the lowest
/// [`FREQUENCY_TARGET_MODES`] frequencies meet [`FREQUENCY_TARGET`] (module
/// docs): at most [`MAX_GROWTHS`] growths, each taken only while its
/// system's cost stays within the model's limits. The system returned is
/// the last one measured, and its report says how far from the target it is.
pub fn frequencies_to_target(model: &Model) -> Result<(AeroelasticSystem, FrequencyConvergence)> {
    frequencies_to_target_from(model.system()?)
}

/// [`frequencies_to_target`] from the model's system `sys`, already assembled.
pub fn frequencies_to_target_from(mut sys: AeroelasticSystem) -> Result<(AeroelasticSystem, FrequencyConvergence)> {
    let model = sys.model().clone();
    let c = model.config();
    let grows = c.discretization.kind == crate::input::discretization::Kind::Auto
        && !c.discretization.has_spline_keys()
        && model.patches().is_empty()
        && model.discretization().shape(model.structure()).sparse;
    let mut growth = 0;
    loop {
        let conv = frequencies_converged(&sys)?;
        let omega: Vec<f64> = sys.natural_modes().iter().map(|m| m.omega).collect();
        if !grows || growth == MAX_GROWTHS || conv.meets(&omega, FREQUENCY_TARGET_MODES, FREQUENCY_TARGET) {
            return Ok((sys, conv));
        }
        let m = sys.model();
        let next = m
            .discretization()
            .grown(m.structure())
            .map(|d| m.with_discretization(d, m.retained()))
            .filter(|g| g.check_cost(&Request::System).is_ok());
        match next {
            Some(g) => sys = g.system()?,
            None => return Ok((sys, conv)),
        }
        growth += 1;
    }
}
