//! Independent blocks of the aeroelastic state matrix.
//!
//! When the model is symmetric (for example a patch and sensor centred in y,
//! so that modes with even and odd j never couple), the modal matrices of
//! [`AeroelasticSystem`] are block diagonal after a permutation. The blocks
//! are found from the matrices' coupling pattern, not assumed: two modal
//! coordinates are coupled when any of (I + Phi^T Mp Phi)^-1 (Omega^2 + Phi^T Kp Phi),
//! its Ax or its Ad projection links them by more than 1e-12 of that matrix's
//! largest entry. Each block's eigenvalues are then those of a
//! 2n_b x 2n_b state matrix, solved alone: about (N / n_b)^2 times cheaper
//! per block. Dropped entries below 1e-12 move eigenvalues by rounding-level
//! amounts only.

use crate::error::Result;
use crate::linalg::eigen::real_eigen;
use crate::linalg::partition::{max_abs, partition, COUPLING_TOLERANCE};
use crate::linalg::sensitivity::{eigenvalue_slope, right_null_vector, singularity, Quadratic};
use crate::system::aeroelastic::AeroelasticSystem;
use faer::{c64, Mat};

/// The partition of the modal coordinates into independent blocks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Blocks {
    /// Modal-coordinate indices of each block, ascending; blocks ordered by
    /// their lowest index.
    pub members: Vec<Vec<usize>>,
}

/// (dzeta/dMa, dmu/dMa) of first-order piston theory
/// ([`crate::model::piston::Piston`]): with beta^2 = Ma^2 - 1,
/// dzeta/dMa = rho c^2 Ma (Ma^2 - 2) / beta^3 and
/// dmu/dMa = rho c (Ma^2 + 2) / beta^5 (zero without aerodynamic damping).
pub fn piston_rates(flow: &crate::model::Flow, mach: f64) -> (f64, f64) {
    let beta2 = mach * mach - 1.0;
    let (rho, c) = (flow.air_density, flow.speed_of_sound);
    let dzeta = rho * c * c * mach * (mach * mach - 2.0) / beta2.powf(1.5);
    let dmu = if flow.aerodynamic_damping { rho * c * (mach * mach + 2.0) / beta2.powf(2.5) } else { 0.0 };
    (dzeta, dmu)
}

impl Blocks {
    /// Find the blocks of `sys` from its coupling pattern (union-find).
    pub fn find(sys: &AeroelasticSystem) -> Self {
        let (gk, ga, gd) = sys.reduced();
        let n = gk.nrows();
        let (tk, ta, td) =
            (max_abs(gk) * COUPLING_TOLERANCE, max_abs(ga) * COUPLING_TOLERANCE, max_abs(gd) * COUPLING_TOLERANCE);
        let gc = sys.reduced_damping();
        let tc = gc.map_or(0.0, |g| max_abs(g) * COUPLING_TOLERANCE);
        let members = partition(n, |i, j| {
            gk[(i, j)].abs() > tk
                || ga[(i, j)].abs() > ta
                || gd[(i, j)].abs() > td
                || gc.is_some_and(|g| g[(i, j)].abs() > tc)
        });
        Blocks { members }
    }

    /// The scaled 2n_b x 2n_b state matrix of block `b` at `mach` (the rows
    /// and columns of [`AeroelasticSystem::state_matrix`] of that block).
    pub fn state_matrix(&self, sys: &AeroelasticSystem, b: usize, mach: f64) -> Mat<f64> {
        let p = sys.piston(mach);
        sys.scaled_state(&self.members[b], p.zeta, p.mu)
    }

    /// All 2N eigenvalues lambda (1/s) at `mach`, block by block (no vectors).
    pub fn eigenvalues(&self, sys: &AeroelasticSystem, mach: f64) -> Result<Vec<c64>> {
        let mut out = Vec::with_capacity(2 * sys.dof());
        for b in 0..self.members.len() {
            let (v, _) = real_eigen(self.state_matrix(sys, b, mach).as_ref(), false)?;
            out.extend(v.into_iter().map(|z| z * sys.time_scale()));
        }
        Ok(out)
    }

    /// The eigenvalues lambda (1/s) with Im >= 0 at `mach`, block by block,
    /// each with its derivative dlambda/dMa (1/s per unit Mach number) by
    /// first-order perturbation of the block's quadratic eigenproblem
    /// (lambda^2 I + lambda mu Gd + Gk + zeta Ga) q = 0 in the modal
    /// coordinates ([`crate::linalg::sensitivity`]), with dzeta/dMa and
    /// dmu/dMa of first-order piston theory ([`piston_rates`]). `None` for
    /// an eigenvalue whose derivative is not finite (a defective one, at a
    /// coalescence).
    pub fn eigenvalues_with_slopes(&self, sys: &AeroelasticSystem, mach: f64) -> Result<Vec<(c64, Option<c64>)>> {
        let p = sys.piston(mach);
        let (dzeta, dmu) = piston_rates(sys.model().flow(), mach);
        let (gk, ga, gd) = sys.reduced();
        let mut out = Vec::with_capacity(sys.dof());
        for idx in &self.members {
            let (v, _) = real_eigen(sys.scaled_state(idx, p.zeta, p.mu).as_ref(), false)?;
            let n = idx.len();
            let at =
                |m: &Mat<f64>, f: f64| -> Vec<f64> { (0..n * n).map(|e| f * m[(idx[e / n], idx[e % n])]).collect() };
            let (c, dc, dk) = (sys.damping_block(idx, p.mu), at(gd, dmu), at(ga, dzeta));
            let k: Vec<f64> =
                (0..n * n).map(|e| gk[(idx[e / n], idx[e % n])] + p.zeta * ga[(idx[e / n], idx[e % n])]).collect();
            let q = Quadratic { n, c: &c, k: &k, dc: &dc, dk: &dk };
            for z in v.into_iter().filter(|z| z.im >= 0.0) {
                let lam = z * sys.time_scale();
                out.push((lam, eigenvalue_slope(&q, lam)));
            }
        }
        Ok(out)
    }

    /// dlambda/dMa (1/s per unit Mach number) of the one eigenvalue `lambda`
    /// (1/s) at `mach`, as in [`Self::eigenvalues_with_slopes`]: the block
    /// whose quadratic pencil is singular at `lambda` is found by
    /// [`crate::linalg::sensitivity::singularity`] (one LU of each block),
    /// then one slope. `None` if the slope is not finite.
    pub fn eigenvalue_slope(&self, sys: &AeroelasticSystem, mach: f64, lambda: c64) -> Option<c64> {
        let p = sys.piston(mach);
        let (dzeta, dmu) = piston_rates(sys.model().flow(), mach);
        let (gk, ga, gd) = sys.reduced();
        let mats = |idx: &[usize]| {
            let n = idx.len();
            let at =
                |m: &Mat<f64>, f: f64| -> Vec<f64> { (0..n * n).map(|e| f * m[(idx[e / n], idx[e % n])]).collect() };
            let k: Vec<f64> =
                (0..n * n).map(|e| gk[(idx[e / n], idx[e % n])] + p.zeta * ga[(idx[e / n], idx[e % n])]).collect();
            (sys.damping_block(idx, p.mu), k, at(gd, dmu), at(ga, dzeta))
        };
        let mut best: Option<(f64, usize)> = None;
        for (b, idx) in self.members.iter().enumerate() {
            let (c, k, _, _) = mats(idx);
            let sing = singularity(idx.len(), &c, &k, lambda);
            if best.is_none_or(|(s, _)| sing < s) {
                best = Some((sing, b));
            }
        }
        let idx = &self.members[best?.1];
        let (c, k, dc, dk) = mats(idx);
        let n = idx.len();
        eigenvalue_slope(&Quadratic { n, c: &c, k: &k, dc: &dc, dk: &dk }, lambda)
    }

    /// The least stable eigenvalue (Im >= 0, largest real part, 1/s) at
    /// `mach` and its mode in modal coordinates (length `sys.dof()`, zero
    /// outside its block, unit length): eigenvalues of every block, then the
    /// mode q of the one block that holds it as the null vector of that
    /// block's quadratic pencil lambda^2 I + lambda mu Gd + Gk + zeta Ga
    /// ([`crate::linalg::sensitivity::right_null_vector`]; the modal part
    /// of the state eigenvector, up to a factor). `None` when no eigenvalue
    /// has Im >= 0.
    pub fn critical_mode(&self, sys: &AeroelasticSystem, mach: f64) -> Result<Option<(c64, Vec<c64>)>> {
        let p = sys.piston(mach);
        self.least_stable_mode(sys, p.zeta, p.mu)
    }

    /// [`Self::critical_mode`] for piston coefficients zeta (Pa) and mu
    /// (Pa s/m); zeta = mu = 0 is the structure in vacuo with its controller.
    pub fn least_stable_mode(&self, sys: &AeroelasticSystem, zeta: f64, mu: f64) -> Result<Option<(c64, Vec<c64>)>> {
        self.select_mode(sys, zeta, mu, |z, best| z.re > best.re)
    }

    /// The eigenvalue (Im >= 0, 1/s) that `better(candidate, best)` picks
    /// over all blocks at piston coefficients zeta and mu (scaled
    /// eigenvalues are compared), with its mode in modal coordinates as in
    /// [`Self::critical_mode`]; `None` when no eigenvalue has Im >= 0.
    pub fn select_mode(
        &self,
        sys: &AeroelasticSystem,
        zeta: f64,
        mu: f64,
        better: impl Fn(c64, c64) -> bool,
    ) -> Result<Option<(c64, Vec<c64>)>> {
        struct P {
            zeta: f64,
            mu: f64,
        }
        let p = P { zeta, mu };
        let mut best: Option<(usize, c64)> = None;
        for (b, idx) in self.members.iter().enumerate() {
            let (v, _) = real_eigen(sys.scaled_state(idx, p.zeta, p.mu).as_ref(), false)?;
            for z in v.into_iter().filter(|z| z.im >= 0.0) {
                if best.is_none_or(|(_, w)| better(z, w)) {
                    best = Some((b, z));
                }
            }
        }
        let Some((b, z)) = best else { return Ok(None) };
        let lam = z * sys.time_scale();
        let idx = &self.members[b];
        let n = idx.len();
        let (gk, ga, _) = sys.reduced();
        let c = sys.damping_block(idx, p.mu);
        let k: Vec<f64> =
            (0..n * n).map(|e| gk[(idx[e / n], idx[e % n])] + p.zeta * ga[(idx[e / n], idx[e % n])]).collect();
        let Some(x) = right_null_vector(n, &c, &k, lam) else { return Ok(None) };
        let mut q = vec![c64::new(0.0, 0.0); sys.dof()];
        for (i, &m) in idx.iter().enumerate() {
            q[m] = x[i];
        }
        Ok(Some((lam, q)))
    }
}
