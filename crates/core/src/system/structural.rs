//! Natural vibration of the structure (plate + patch, no flow, no control):
//! K phi = omega^2 M phi, solved as the symmetric problem
//! L^-1 K L^-T u = omega^2 u with M = L L^T (faer's Cholesky and
//! self-adjoint eigen-decomposition), block by block where the model
//! decouples.

use crate::discretization::Matrices;
use crate::error::{Error, Result};
use crate::linalg::lanczos::{lowest_modes, LanczosOptions};
use crate::linalg::op::Op;
use crate::linalg::partition::{partition, COUPLING_TOLERANCE};
use faer::Mat;

/// The structural modes: frequencies ascending, M-orthonormal shapes.
#[derive(Debug, Clone)]
pub struct StructuralModes {
    /// Circular frequencies omega_k (rad/s), ascending.
    pub omega: Vec<f64>,
    /// Mode shapes as columns in the sine basis, phi^T M phi = I.
    pub phi: Mat<f64>,
    /// Dominant sine mode (p, q) of each shape, by the discretization's
    /// rule ([`Matrices::labels_of`]).
    pub labels: Vec<(usize, usize)>,
}

impl StructuralModes {
    /// Solve the structural eigenproblem of `mats`; keep the lowest
    /// `retained` modes (all when `None`).
    pub fn compute(mats: &Matrices, retained: Option<usize>) -> Result<Self> {
        Self::compute_in_blocks(mats, &Self::blocks(mats), retained)
    }

    /// The independent blocks of the generalised coordinates of a dense
    /// discretization (e.g. even and odd j with a patch centred in y), from
    /// the coupling pattern of every matrix, the active ones included: each
    /// block is solved alone, so its modes have exact zeros outside it and
    /// the aeroelastic blocks stay visible downstream. Empty for sparse
    /// storage (its modes come from Lanczos on the whole space).
    pub(crate) fn blocks(mats: &Matrices) -> Vec<Vec<usize>> {
        let all = [&mats.m, &mats.k, &mats.mp, &mats.kp, &mats.ax, &mats.ad];
        let dense: Option<Vec<&Mat<f64>>> = all.iter().map(|o| o.as_dense()).collect();
        let Some(dense) = dense else { return Vec::new() };
        let tol: Vec<f64> = all.iter().map(|m| m.max_abs() * COUPLING_TOLERANCE).collect();
        partition(mats.dof(), |i, j| dense.iter().zip(&tol).any(|(m, t)| m[(i, j)].abs() > *t))
    }

    /// [`StructuralModes::compute`] on the given independent blocks
    /// ([`StructuralModes::blocks`] of `mats`): the modes depend on M and K
    /// and on these blocks alone, so discretizations that differ only in
    /// their active matrices and share the blocks share the modes.
    pub(crate) fn compute_in_blocks(mats: &Matrices, groups: &[Vec<usize>], retained: Option<usize>) -> Result<Self> {
        let (m, k) = match (&mats.m, &mats.k) {
            (Op::Dense(m), Op::Dense(k)) => (m, k),
            _ => return Self::sparse(mats, retained),
        };
        let n = mats.dof();
        let mut found: Vec<(f64, usize, Vec<f64>)> = Vec::with_capacity(n);
        for idx in groups {
            let nb = idx.len();
            let mb = Mat::from_fn(nb, nb, |i, j| m[(idx[i], idx[j])]);
            let kb = Mat::from_fn(nb, nb, |i, j| k[(idx[i], idx[j])]);
            // QR, not divide and conquer: see `eigen::symmetric_eigen`.
            let (values, shapes) = crate::linalg::eigen::pencil_eigen(kb.as_ref(), mb.as_ref(), "mass matrix M")?;
            for c in 0..nb {
                let w2 = values[c];
                if w2.is_nan() || w2 <= 0.0 {
                    return Err(Error::NotPositiveDefinite {
                        matrix: "stiffness matrix K".into(),
                        pivot: None,
                        value: Some(w2),
                    });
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
        let labels = mats.labels_of(phi.as_ref());
        Ok(StructuralModes { omega, phi, labels })
    }

    /// The lowest `retained` (all when `None`) modes of sparse matrices by
    /// shift-invert block Lanczos ([`lowest_modes`]), labelled by the
    /// discretization's rule.
    fn sparse(mats: &Matrices, retained: Option<usize>) -> Result<Self> {
        let n = mats.dof();
        let count = retained.unwrap_or(n).min(n);
        let pairs = lowest_modes(&mats.k.sparse_view(), &mats.m.sparse_view(), count, &LanczosOptions::default())?;
        let mut omega = Vec::with_capacity(count);
        for &w2 in &pairs.values {
            if w2.is_nan() || w2 <= 0.0 {
                // The edges leave a rigid-body mode.
                return Err(Error::NotPositiveDefinite {
                    matrix: "stiffness matrix K (the edges leave a rigid-body mode)".into(),
                    pivot: None,
                    value: Some(w2),
                });
            }
            omega.push(w2.sqrt());
        }
        let labels = mats.labels_of(pairs.vectors.as_ref());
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
