//! Studies by continuation: the finer levels' critical points of a study's
//! finished points, kept so that the next point continues its finer levels
//! from its nearest finished neighbour's instead of from its own coarsest
//! level's point.
//!
//! A convergence report searches only its coarsest level and continues
//! that critical point to each finer level by Newton on the whole-space
//! equations T(i omega, Ma) r = 0 (`crate::analysis::refine`), at one LU
//! of T per level. A neighbouring point's level has almost the same
//! critical point and mode: Newton started there (the neighbour's point
//! moved by the change of the coarsest level's, and its mode) needs no
//! inverse iterations and starts about 4e-8 from the point instead of
//! 5e-5; it still makes its one LU. Every point still searches its coarsest level
//! itself, so the guarantee of the first crossing (no lower instability)
//! is the point's own; a neighbour is taken only when that coarsest level
//! found the same branch (status and coalescing modes), and its outcome
//! only when it lands where the neighbour's level difference predicts
//! ([`Seeds::agrees`]). Otherwise the level continues from the point's own
//! coarsest level, as a single run does: a fall-back that is detected,
//! never guessed, and that the row shows (`method`).

use crate::analysis::flutter::{FlutterResult, FlutterStatus};
use crate::analysis::refine::{CriticalPoint, Seed, STEP_TOLERANCE};
use crate::discretization::{same, Discretization};
use std::sync::{Arc, Mutex, PoisonError};

/// The branch a point's coarsest level found: its coalescing modes (by
/// number and by (p, q)). Neighbours continue one another only on the
/// same branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Branch {
    numbers: Option<[usize; 2]>,
    modes: Option<[(usize, usize); 2]>,
}

impl Branch {
    /// The branch of a coarsest level's result, when it flutters at a
    /// critical point.
    pub fn of(coarsest: &FlutterResult) -> Option<(Branch, f64, f64)> {
        match (coarsest.status, coarsest.critical_mach, coarsest.critical_eigenvalue) {
            (FlutterStatus::Flutter, Some(mach), Some(lam)) => Some((
                Branch { numbers: coarsest.coalescing_mode_numbers, modes: coarsest.coalescing_modes },
                mach,
                lam.im,
            )),
            _ => None,
        }
    }
}

/// One finished point's level.
#[derive(Debug, Clone)]
struct Kept {
    discretization: Arc<dyn Discretization>,
    /// The point's position in the study
    /// ([`crate::studies::study::Study::position_of`]).
    position: Vec<f64>,
    branch: Branch,
    /// The point's coarsest level's critical point (Ma, omega).
    coarsest: (f64, f64),
    seed: Seed,
}

/// The levels kept of a study's finished points: at most
/// [`SEEDS_PER_LEVEL`] per discretization (the most recent; each holds a
/// mode, one complex vector of the level's size).
#[derive(Debug, Default)]
pub struct Seeds {
    list: Mutex<Vec<Kept>>,
}

/// Finished points kept per discretization.
pub const SEEDS_PER_LEVEL: usize = 2;

/// Where to start a level from a neighbour: its seed and the start
/// (Ma, omega), the neighbour's level point moved by the change of the
/// coarsest level's point between the two study points.
#[derive(Debug, Clone)]
pub struct Start {
    /// The neighbour's level.
    pub seed: Seed,
    /// Start Ma.
    pub mach: f64,
    /// Start omega.
    pub omega: f64,
    /// The neighbour's distance from its coarsest level's point on this
    /// level (relative in Ma and omega, the larger): the scale
    /// [`Seeds::agrees`] measures a landing against.
    gap: f64,
}

impl Seeds {
    /// The nearest kept point's level on `discretization` (by position),
    /// on the same `branch`, for a point whose coarsest level's critical
    /// point is (`mach0`, `omega0`).
    pub fn start(
        &self,
        discretization: &dyn Discretization,
        position: &[f64],
        branch: Branch,
        mach0: f64,
        omega0: f64,
    ) -> Option<Start> {
        let list = self.list.lock().unwrap_or_else(PoisonError::into_inner);
        let distance = |p: &[f64]| -> f64 {
            if p.len() != position.len() {
                return f64::INFINITY;
            }
            p.iter().zip(position).map(|(a, b)| (a - b) * (a - b)).sum()
        };
        let k = list
            .iter()
            .filter(|k| k.branch == branch && same(k.discretization.as_ref(), discretization))
            .min_by(|a, b| distance(&a.position).total_cmp(&distance(&b.position)))?;
        let p = k.seed.point;
        let gap = ((p.mach - k.coarsest.0) / p.mach).abs().max(((p.omega - k.coarsest.1) / p.omega).abs());
        Some(Start {
            seed: k.seed.clone(),
            mach: p.mach + (mach0 - k.coarsest.0),
            omega: p.omega + (omega0 - k.coarsest.1),
            gap,
        })
    }

    /// Whether `landed`, continued from `start`, is the neighbour's branch
    /// continued: within a quarter of the neighbour's coarse-to-fine gap
    /// (relative), or 10 Newton step tolerances, of the predicted start.
    /// Newton that ran onto another critical point of the level lands
    /// farther off than the levels differ.
    pub fn agrees(start: &Start, landed: &CriticalPoint) -> bool {
        let bound = (0.25 * start.gap).max(10.0 * STEP_TOLERANCE);
        ((landed.mach - start.mach) / start.mach).abs() <= bound
            && ((landed.omega - start.omega) / start.omega).abs() <= bound
    }

    /// Keep a finished point's level.
    pub fn keep(
        &self,
        discretization: Arc<dyn Discretization>,
        position: Vec<f64>,
        branch: Branch,
        coarsest: (f64, f64),
        seed: Seed,
    ) {
        let mut list = self.list.lock().unwrap_or_else(PoisonError::into_inner);
        let of_level: Vec<usize> =
            (0..list.len()).filter(|&i| same(list[i].discretization.as_ref(), discretization.as_ref())).collect();
        if of_level.len() >= SEEDS_PER_LEVEL {
            list.remove(of_level[0]);
        }
        list.push(Kept { discretization, position, branch, coarsest, seed });
    }

    /// Number of levels kept.
    pub fn len(&self) -> usize {
        self.list.lock().unwrap_or_else(PoisonError::into_inner).len()
    }

    /// Whether none is kept.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
