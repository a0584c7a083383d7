//! The convergence of the natural frequencies over a discretization's own
//! refinement sequence ([`crate::Discretization::refinement`], the levels
//! of the flutter report): each natural mode of the requested basis is
//! found on every level by its (p, q) label, and its circular frequency
//! omega is extrapolated over the levels by
//! [`crate::studies::extrapolation::extrapolate`] (on meshes that are not
//! scaled copies, [`unscaled_meshes`]: no order claimed).

use crate::analysis::spectrum::NaturalMode;
use crate::error::Result;
use crate::studies::extrapolation::{extrapolate, unscaled_meshes, Extrapolation};
use crate::AeroelasticSystem;
use serde::Serialize;

/// The estimated error of each natural frequency of a system.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyConvergence {
    /// The (x, y) size of each level, coarsest first; the last is the
    /// requested basis.
    pub levels: Vec<(usize, usize)>,
    /// For each natural mode of the requested basis, in its order: the
    /// extrapolated omega (rad/s) and its estimated error, when the mode's
    /// (p, q) is found on at least three levels (else `None`).
    pub modes: Vec<Option<Extrapolation>>,
}

impl FrequencyConvergence {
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
    let modes = mine
        .iter()
        .map(|m| {
            let (ms, vs): (Vec<f64>, Vec<f64>) = measures
                .iter()
                .zip(&spectra)
                .filter_map(|(&x, s)| s.iter().find(|n| (n.p, n.q) == (m.p, m.q)).map(|n| (x, n.omega)))
                .unzip();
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
