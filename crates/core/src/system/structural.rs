//! Natural vibration of the structure (plate + patch, no flow, no control):
//! K phi = omega^2 M phi, solved as the symmetric problem
//! L^-1 K L^-T u = omega^2 u with M = L L^T (faer's Cholesky and
//! self-adjoint eigen-decomposition), block by block where the model
//! decouples.

use crate::discretization::spline::labels::labels;
use crate::discretization::spline::{lowest_modes, LanczosOptions, SplineMatrices};
use crate::discretization::Matrices;
use crate::error::{Error, Result};
use crate::linalg::partition::{max_abs, partition, COUPLING_TOLERANCE};
use faer::{Mat, Side};

/// Largest half-wave count a spline mode's label may show.
pub const MAX_LABEL_WAVES: usize = 24;

/// The structural modes: frequencies ascending, M-orthonormal shapes.
#[derive(Debug, Clone)]
pub struct StructuralModes {
    /// Circular frequencies omega_k (rad/s), ascending.
    pub omega: Vec<f64>,
    /// Mode shapes as columns in the sine basis, phi^T M phi = I.
    pub phi: Mat<f64>,
    /// Dominant sine mode (p, q) of each shape: the largest mass-weighted
    /// component |phi_n|^2 M_nn among the w coordinates.
    pub labels: Vec<(usize, usize)>,
}

impl StructuralModes {
    /// Solve the structural eigenproblem of `mats`; keep the lowest
    /// `retained` modes (all when `None`).
    pub fn compute(mats: &Matrices, retained: Option<usize>) -> Result<Self> {
        if let Some(s) = &mats.sparse {
            return Self::sparse(s, retained);
        }
        Self::compute_in_blocks(mats, &Self::blocks(mats), retained)
    }

    /// The independent blocks of the generalised coordinates of a dense
    /// discretization (e.g. even and odd j with a patch centred in y), from
    /// the coupling pattern of every matrix, the active ones included: each
    /// block is solved alone, so its modes have exact zeros outside it and
    /// the aeroelastic blocks stay visible downstream. Empty for a sparse
    /// discretization (its modes come from Lanczos on the whole space).
    pub(crate) fn blocks(mats: &Matrices) -> Vec<Vec<usize>> {
        if mats.sparse.is_some() {
            return Vec::new();
        }
        let all = [&mats.m, &mats.k, &mats.mp, &mats.kp, &mats.ax, &mats.ad];
        let tol: Vec<f64> = all.iter().map(|m| max_abs(m) * COUPLING_TOLERANCE).collect();
        partition(mats.dof(), |i, j| all.iter().zip(&tol).any(|(m, t)| m[(i, j)].abs() > *t))
    }

    /// [`StructuralModes::compute`] on the given independent blocks
    /// ([`StructuralModes::blocks`] of `mats`): the modes depend on M and K
    /// and on these blocks alone, so discretizations that differ only in
    /// their active matrices and share the blocks share the modes.
    pub(crate) fn compute_in_blocks(mats: &Matrices, groups: &[Vec<usize>], retained: Option<usize>) -> Result<Self> {
        if let Some(s) = &mats.sparse {
            return Self::sparse(s, retained);
        }
        let n = mats.dof();
        let mut found: Vec<(f64, usize, Vec<f64>)> = Vec::with_capacity(n);
        for idx in groups {
            let nb = idx.len();
            let mb = Mat::from_fn(nb, nb, |i, j| mats.m[(idx[i], idx[j])]);
            let kb = Mat::from_fn(nb, nb, |i, j| mats.k[(idx[i], idx[j])]);
            let llt = mb
                .llt(Side::Lower)
                .map_err(|e| Error::Solver(format!("the mass matrix is not positive definite ({e:?})")))?;
            let mut linv = Mat::<f64>::identity(nb, nb);
            llt.L().solve_lower_triangular_in_place(linv.as_mut());
            let sm = &linv * &kb * linv.transpose();
            // Symmetrise against rounding before the self-adjoint solver.
            let sm = Mat::from_fn(nb, nb, |i, j| 0.5 * (sm[(i, j)] + sm[(j, i)]));
            // QR, not divide and conquer: see `eigen::symmetric_eigen`.
            let (values, vectors) = crate::linalg::eigen::symmetric_eigen(sm.as_ref())?;
            let shapes = linv.transpose() * &vectors;
            for c in 0..nb {
                let w2 = values[c];
                if w2.is_nan() || w2 <= 0.0 {
                    return Err(Error::Solver(format!(
                        "the stiffness matrix is not positive definite (omega^2 = {w2:e})"
                    )));
                }
                let mut col = vec![0.0; n];
                for (r, &g) in idx.iter().enumerate() {
                    col[g] = shapes[(r, c)];
                }
                found.push((w2.sqrt(), c, col));
            }
        }
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let keep = retained.unwrap_or(n).min(n);
        found.truncate(keep);
        let omega: Vec<f64> = found.iter().map(|f| f.0).collect();
        let phi = Mat::from_fn(n, keep, |r, c| found[c].2[r]);
        let labels = (0..keep)
            .map(|c| {
                let best = (0..n)
                    .filter(|&x| mats.is_w[x])
                    .max_by(|&x, &y| {
                        let wx = phi[(x, c)].powi(2) * mats.m[(x, x)];
                        let wy = phi[(y, c)].powi(2) * mats.m[(y, y)];
                        wx.total_cmp(&wy)
                    })
                    .unwrap_or(0);
                mats.labels[best]
            })
            .collect();
        Ok(StructuralModes { omega, phi, labels })
    }

    /// The lowest `retained` (all when `None`) modes of a sparse
    /// discretization by shift-invert block Lanczos
    /// ([`crate::discretization::spline::lowest_modes`]), labelled by their
    /// half-wave counts ([`crate::discretization::spline::labels::labels`]).
    fn sparse(s: &SplineMatrices, retained: Option<usize>) -> Result<Self> {
        let n = s.dof();
        let count = retained.unwrap_or(n).min(n);
        let pairs = lowest_modes(&s.k, &s.m, count, &LanczosOptions::default())?;
        let mut omega = Vec::with_capacity(count);
        for &w2 in &pairs.values {
            if w2.is_nan() || w2 <= 0.0 {
                return Err(Error::Solver(format!(
                    "the stiffness matrix is not positive definite (omega^2 = {w2:e}): the edges leave a rigid-body mode"
                )));
            }
            omega.push(w2.sqrt());
        }
        let labels = labels(&s.space, pairs.vectors.as_ref(), MAX_LABEL_WAVES);
        Ok(StructuralModes { omega, phi: pairs.vectors, labels })
    }

    /// The lowest `k` of these modes (all when `k` is not smaller): what
    /// [`StructuralModes::compute`] returns with `retained = Some(k)`, since
    /// both keep the same ascending list.
    pub fn lowest(&self, k: usize) -> StructuralModes {
        let k = k.min(self.omega.len());
        StructuralModes {
            omega: self.omega[..k].to_vec(),
            phi: self.phi.subcols(0, k).to_owned(),
            labels: self.labels[..k].to_vec(),
        }
    }
}
