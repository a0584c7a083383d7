//! Half-wave labels (p, q) of spline modes: the dominant coefficient of the
//! mode's w field in the sine series w = sum c_pq sin(p pi x / a) sin(q pi y / b),
//! c_pq = 4 / (a b) int_A w sin sin dA (by Gauss quadrature per knot span),
//! so an SSSS plate gets the labels of the sine basis.

use super::integrals::sine_moments;
use super::space::SplineSpace;
use crate::discretization::matrices::{Matrices, ModeLabels};
use crate::error::Result;
use crate::linalg::lanczos::{lowest_modes, Eigenpairs, LanczosOptions};
use crate::linalg::op::Op;
use faer::{Mat, MatRef};

/// Largest half-wave count a spline mode's label may show.
pub const MAX_LABEL_WAVES: usize = 24;

/// The spline basis' rule for labelling mode shapes: the (p, q) of the
/// dominant sine coefficient of the shape's w field ([`half_waves`], p, q
/// up to [`MAX_LABEL_WAVES`]), so an SSSS plate's modes get the labels of
/// the sine basis.
#[derive(Debug, Clone)]
pub struct HalfWaves {
    /// The space the shapes are written in.
    pub space: SplineSpace,
}

impl ModeLabels for HalfWaves {
    fn labels(&self, _mats: &Matrices, shapes: MatRef<'_, f64>) -> Vec<(usize, usize)> {
        labels(&self.space, shapes, MAX_LABEL_WAVES)
    }
}

/// Sine coefficients c_pq (p = 1..=pmax rows, q = 1..=qmax columns) of the
/// w field of coordinate vector `r`.
pub fn sine_coefficients(space: &SplineSpace, r: &[f64], pmax: usize, qmax: usize) -> Mat<f64> {
    let [a, b] = space.size;
    let sx = sine_moments(&space.bx, a, pmax);
    let sy = sine_moments(&space.by, b, qmax);
    let w = &space.fields[0];
    // t[p][j] = sum_i sx[p][i] r_ij, then c_pq = sum_j t[p][j] sy[q][j].
    let mut c = Mat::<f64>::zeros(pmax, qmax);
    for p in 0..pmax {
        let mut t = vec![0.0; space.by.len()];
        for i in w.x.clone() {
            let s = sx[(p, i)];
            for j in w.y.clone() {
                t[j] += s * r[w.index(i, j)];
            }
        }
        for q in 0..qmax {
            c[(p, q)] = 4.0 / (a * b) * w.y.clone().map(|j| t[j] * sy[(q, j)]).sum::<f64>();
        }
    }
    c
}

/// (p, q) of the largest |c_pq| of [`sine_coefficients`] (both 1-based).
pub fn half_waves(space: &SplineSpace, r: &[f64], pmax: usize, qmax: usize) -> (usize, usize) {
    let c = sine_coefficients(space, r, pmax, qmax);
    let mut best = (1, 1, -1.0);
    for p in 0..pmax {
        for q in 0..qmax {
            if c[(p, q)].abs() > best.2 {
                best = (p + 1, q + 1, c[(p, q)].abs());
            }
        }
    }
    (best.0, best.1)
}

/// The labels of every column of `phi`, with p, q <= `max_waves`.
pub fn labels(space: &SplineSpace, phi: MatRef<'_, f64>, max_waves: usize) -> Vec<(usize, usize)> {
    (0..phi.ncols())
        .map(|c| {
            let r: Vec<f64> = (0..phi.nrows()).map(|i| phi[(i, c)]).collect();
            half_waves(space, &r, max_waves, max_waves)
        })
        .collect()
}

/// The structural modes in the spline space: omega ascending, shapes
/// Phi^T M Phi = I, labels and residuals.
#[derive(Debug, Clone)]
pub struct SplineModes {
    /// Circular frequencies omega (rad/s), ascending.
    pub omega: Vec<f64>,
    /// Mode shapes as columns (dof x k).
    pub phi: Mat<f64>,
    /// Dominant (p, q) half-waves of each shape ([`half_waves`]).
    pub labels: Vec<(usize, usize)>,
    /// ||K phi - omega^2 M phi|| / ||K phi|| of each.
    pub residuals: Vec<f64>,
    /// The rounding floor of each residual ([`Eigenpairs::floors`]).
    pub floors: Vec<f64>,
}

impl SplineModes {
    /// From eigenpairs of (K, M) in `space`: omega = sqrt(lambda) (a
    /// negative lambda, a rigid-body mode up to rounding, gives 0).
    pub fn from_pairs(space: &SplineSpace, pairs: Eigenpairs) -> Self {
        let labels = labels(space, pairs.vectors.as_ref(), 16);
        SplineModes {
            omega: pairs.values.iter().map(|&l| l.max(0.0).sqrt()).collect(),
            phi: pairs.vectors,
            labels,
            residuals: pairs.residuals,
            floors: pairs.floors,
        }
    }
}

/// The lowest `count` structural modes (plate + patch; no flow, no
/// control) of spline matrices `mats` in `space` by [`lowest_modes`],
/// labelled by [`half_waves`]. Errors when the matrices are not sparse.
pub fn modes(space: &SplineSpace, mats: &Matrices, count: usize, opts: &LanczosOptions) -> Result<SplineModes> {
    let (Op::Sparse(k), Op::Sparse(m)) = (&mats.k, &mats.m) else {
        return Err(crate::error::Error::invalid(
            "discretization.kind",
            "sine",
            "spline modes need the spline basis' sparse matrices",
        ));
    };
    let pairs = lowest_modes(k, m, count, opts)?;
    Ok(SplineModes::from_pairs(space, pairs))
}
