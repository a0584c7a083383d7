//! Flutter on the spline discretization: the structure reduced to its lowest
//! k spline modes r = Phi q (Phi^T M Phi = I), the same scaled state matrix
//! as crates/core/src/system.rs,
//! (I + Phi^T Mp Phi) q_tt + mu Phi^T Ad Phi q_t + (Omega^2 + Phi^T Kp Phi + zeta Phi^T Ax Phi) q = 0
//! (MODEL.md section 6), and the critical-Mach search of [`crate::analysis::search`]
//! with the threshold of [`crate::analysis::flutter`].

use super::assembly::SplineMatrices;
use super::labels::SplineModes;
use super::lanczos::spmv;
use crate::analysis::flutter::INSTABILITY_THRESHOLD;
use crate::analysis::search::{first_crossing, Outcome, SearchSettings};
use crate::error::{Error, Result};
use crate::model::piston::Piston;
use crate::model::Model;
use faer::prelude::*;
use faer::sparse::SparseColMat;
use faer::{c64, Mat};

/// The modal aeroelastic system of a spline model.
#[derive(Debug, Clone)]
pub struct SplineAeroelastic {
    /// Structural frequencies omega_k (rad/s) of the retained modes.
    pub omega: Vec<f64>,
    /// (I + Phi^T Mp Phi)^-1 (Omega^2 + Phi^T Kp Phi).
    pub gk: Mat<f64>,
    /// (I + Phi^T Mp Phi)^-1 Phi^T Ax Phi.
    pub ga: Mat<f64>,
    /// (I + Phi^T Mp Phi)^-1 Phi^T Ad Phi.
    pub gd: Mat<f64>,
    model: Model,
}

/// Phi^T A Phi for a sparse A.
fn project(a: &SparseColMat<usize, f64>, phi: &Mat<f64>) -> Mat<f64> {
    let (n, k) = (phi.nrows(), phi.ncols());
    let mut ap = Mat::<f64>::zeros(n, k);
    let mut y = vec![0.0; n];
    for c in 0..k {
        let x: Vec<f64> = (0..n).map(|r| phi[(r, c)]).collect();
        spmv(a, &x, &mut y);
        for r in 0..n {
            ap[(r, c)] = y[r];
        }
    }
    phi.transpose() * ap
}

impl SplineAeroelastic {
    /// Project `mats` of `model` onto `modes` (all the modes given are kept).
    pub fn new(model: &Model, mats: &SplineMatrices, modes: &SplineModes) -> Result<Self> {
        let phi = &modes.phi;
        let k = modes.omega.len();
        let mut mt = project(&mats.mp, phi);
        let mut kt = project(&mats.kp, phi);
        for i in 0..k {
            mt[(i, i)] += 1.0;
            kt[(i, i)] += modes.omega[i] * modes.omega[i];
        }
        if let Some(c) = model.control() {
            let u = phi.transpose() * faer::Col::from_fn(mats.k2.len(), |i| mats.k2[i]);
            let v = phi.transpose() * faer::Col::from_fn(mats.w0.len(), |i| mats.w0[i]);
            let det = 1.0 - c.ka * (0..k).map(|i| u[i] * v[i]).sum::<f64>();
            if det.is_nan() || det <= 1e-8 {
                return Err(Error::invalid("control.ka", c.ka, "makes the closed-loop mass matrix M + Mp singular"));
            }
        }
        let lu = mt.partial_piv_lu();
        Ok(SplineAeroelastic {
            omega: modes.omega.clone(),
            gk: lu.solve(&kt),
            ga: lu.solve(project(&mats.ax, phi)),
            gd: lu.solve(project(&mats.ad, phi)),
            model: model.clone(),
        })
    }

    /// The 2k x 2k state matrix in y = [Omega q; q_t] and tau = omega_1 t
    /// (as [`crate::AeroelasticSystem::state_matrix`]): eigenvalues lambda / omega_1.
    pub fn state_matrix(&self, mach: f64) -> Mat<f64> {
        let p = Piston::new(self.model.flow(), mach);
        let (n, w) = (self.omega.len(), &self.omega);
        let s = 1.0 / w[0];
        Mat::from_fn(2 * n, 2 * n, |r, c| match (r < n, c < n) {
            (true, true) => 0.0,
            (true, false) => {
                if c - n == r {
                    w[r] * s
                } else {
                    0.0
                }
            }
            (false, true) => -(self.gk[(r - n, c)] + p.zeta * self.ga[(r - n, c)]) / w[c] * s,
            (false, false) => -p.mu * self.gd[(r - n, c - n)] * s,
        })
    }

    /// The eigenvalues lambda (1/s) at `mach`.
    pub fn eigenvalues(&self, mach: f64) -> Result<Vec<c64>> {
        crate::AeroelasticSystem::check_mach(mach)?;
        let (v, _) = crate::linalg::eigen::real_eigen(self.state_matrix(mach).as_ref(), false)?;
        Ok(v.into_iter().map(|z| z * self.omega[0]).collect())
    }

    /// The critical Mach number: the first Ma in the model's search range at
    /// which max Re(lambda) exceeds 1e-9 omega_1 ([`crate::analysis::search::first_crossing`]);
    /// `None` when stable throughout, `mach_min` when unstable there.
    pub fn critical_mach(&self) -> Result<Option<f64>> {
        let s = &self.model.search();
        let settings = SearchSettings {
            mach_min: s.mach_min,
            mach_max: s.mach_max,
            mach_step: s.mach_step,
            tolerance: s.tolerance,
            threshold: INSTABILITY_THRESHOLD,
        };
        let report = first_crossing(
            |mach| {
                let (v, _) = crate::linalg::eigen::real_eigen(self.state_matrix(mach).as_ref(), false)?;
                Ok(v)
            },
            &settings,
        )?;
        Ok(match report.outcome {
            Outcome::BelowRange => Some(s.mach_min),
            Outcome::NoneInRange => None,
            Outcome::Crossing { lo, hi } => Some(0.5 * (lo + hi)),
        })
    }
}
