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
use crate::system::aeroelastic::AeroelasticSystem;
use faer::{c64, Mat};

/// The partition of the modal coordinates into independent blocks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Blocks {
    /// Modal-coordinate indices of each block, ascending; blocks ordered by
    /// their lowest index.
    pub members: Vec<Vec<usize>>,
}

impl Blocks {
    /// Find the blocks of `sys` from its coupling pattern (union-find).
    pub fn find(sys: &AeroelasticSystem) -> Self {
        let (gk, ga, gd) = sys.reduced();
        let n = gk.nrows();
        let (tk, ta, td) =
            (max_abs(gk) * COUPLING_TOLERANCE, max_abs(ga) * COUPLING_TOLERANCE, max_abs(gd) * COUPLING_TOLERANCE);
        let members = partition(n, |i, j| gk[(i, j)].abs() > tk || ga[(i, j)].abs() > ta || gd[(i, j)].abs() > td);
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

    /// The least stable eigenvalue (Im >= 0, largest real part, 1/s) at
    /// `mach` and its mode in modal coordinates (length `sys.dof()`, zero
    /// outside its block): eigenvalues of every block, then eigenvectors of
    /// the one block that holds it. `None` when no eigenvalue has Im >= 0.
    pub fn critical_mode(&self, sys: &AeroelasticSystem, mach: f64) -> Result<Option<(c64, Vec<c64>)>> {
        let mut best: Option<(usize, f64)> = None;
        for b in 0..self.members.len() {
            let (v, _) = real_eigen(self.state_matrix(sys, b, mach).as_ref(), false)?;
            let g = v.iter().filter(|z| z.im >= 0.0).map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
            if g > f64::NEG_INFINITY && best.is_none_or(|(_, gb)| g > gb) {
                best = Some((b, g));
            }
        }
        let Some((b, _)) = best else { return Ok(None) };
        let (values, vectors) = real_eigen(self.state_matrix(sys, b, mach).as_ref(), true)?;
        let Some(vectors) = vectors else { return Ok(None) };
        let Some(i) =
            (0..values.len()).filter(|&i| values[i].im >= 0.0).max_by(|&x, &y| values[x].re.total_cmp(&values[y].re))
        else {
            return Ok(None);
        };
        let idx = &self.members[b];
        let mut y = vec![c64::new(0.0, 0.0); 2 * sys.dof()];
        for (k, &m) in idx.iter().enumerate() {
            y[m] = vectors[(k, i)];
            y[sys.dof() + m] = vectors[(idx.len() + k, i)];
        }
        Ok(Some((values[i] * sys.time_scale(), sys.modal_of_state(&y))))
    }
}
