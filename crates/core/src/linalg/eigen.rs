//! Dense eigen-decompositions: real symmetric (the structural modes) and
//! real non-symmetric (the state matrix), faer's solvers run sequentially
//! (parallelism belongs to the studies, over points) and the vector-free QR
//! of [`crate::linalg::hqr`] for small blocks.

use crate::error::{Error, Result};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{
    evd_real, evd_scratch, self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors, SelfAdjointEvdParams,
};
use faer::{c64, Mat, MatRef, Par};

/// The eigenpairs of the symmetric-definite pencil A x = lambda B x (B
/// positive definite): Cholesky B = L L^T, then [`symmetric_eigen`] of
/// the symmetrised L^-1 A L^-T. Returns the eigenvalues (ascending) and
/// the B-orthonormal eigenvectors x = L^-T u (columns). `b_name` names B
/// in the error when it is not positive definite.
pub fn pencil_eigen(a: MatRef<'_, f64>, b: MatRef<'_, f64>, b_name: &str) -> Result<(Vec<f64>, Mat<f64>)> {
    let n = a.nrows();
    let llt = b.llt(faer::Side::Lower).map_err(|e| Error::from_llt(b_name, e))?;
    let mut linv = Mat::<f64>::identity(n, n);
    llt.L().solve_lower_triangular_in_place(linv.as_mut());
    let s = &linv * a * linv.transpose();
    // Symmetrise against rounding before the self-adjoint solver.
    let s = Mat::from_fn(n, n, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
    let (values, u) = symmetric_eigen(s.as_ref())?;
    Ok((values, linv.transpose() * u))
}

/// Eigenvalues (ascending) and orthonormal eigenvectors (columns) of a real
/// symmetric matrix (its lower triangle is read), by Householder
/// tridiagonalisation and the implicit QR algorithm.
///
/// faer's default above 128 rows, divide and conquer, is not used: on the
/// clustered thickness-shear spectrum of a Mindlin plate it returned
/// eigenpairs with residuals ||S u - lambda u|| ~ 3e-5 ||S|| (a fundamental
/// frequency 6 % low on a 30 x 12 basis, tests/mindlin.rs), where the QR
/// algorithm gives ~1e-15 ||S|| at about twice the cost.
pub fn symmetric_eigen(a: MatRef<'_, f64>) -> Result<(Vec<f64>, Mat<f64>)> {
    let n = a.nrows();
    if a.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(Error::NonFinite { what: "symmetric matrix".into() });
    }
    let mut params: SelfAdjointEvdParams = faer::Auto::<f64>::auto();
    params.recursion_threshold = usize::MAX;
    let mut s = Diag::<f64>::zeros(n);
    let mut u = Mat::<f64>::zeros(n, n);
    let mut mem = MemBuffer::new(self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::Yes, Par::Seq, params.into()));
    self_adjoint_evd(a, s.as_mut(), Some(u.as_mut()), Par::Seq, MemStack::new(&mut mem), params.into()).map_err(
        |_| Error::NoConvergence { what: "symmetric eigen-decomposition (implicit QR)".into(), iterations: None },
    )?;
    let s = s.column_vector();
    Ok(((0..n).map(|i| s[i]).collect(), u))
}

/// Largest order for which eigenvalues alone are computed by the
/// vector-free Francis double-shift QR of [`crate::linalg::hqr`] rather than faer's
/// blocked solver: below it the QR without vectors is the faster of the
/// two on aeroplate's state matrices (the timings that set it:
/// docs/RESULTS.md).
pub const SMALL_EIGEN: usize = 100;

/// Eigenvalues of a small real matrix by [`crate::linalg::hqr`]; `None` if its QR
/// iteration does not converge (the caller then uses faer).
fn small_eigenvalues(a: MatRef<'_, f64>) -> Option<Vec<c64>> {
    let v = crate::linalg::hqr::eigenvalues(a.nrows(), |i, j| a[(i, j)])?;
    Some(v.into_iter().map(|(re, im)| c64::new(re, im)).collect())
}

/// Eigenvalues (and optionally right eigenvectors) of a real square matrix:
/// eigenvalues alone of an n <= [`SMALL_EIGEN`] matrix by [`crate::linalg::hqr`],
/// everything else by faer ([`faer_eigen`]).
pub fn real_eigen(a: MatRef<'_, f64>, vectors: bool) -> Result<(Vec<c64>, Option<Mat<c64>>)> {
    check_finite(a)?;
    if !vectors && a.nrows() <= SMALL_EIGEN {
        if let Some(v) = small_eigenvalues(a) {
            return Ok((v, None));
        }
    }
    dense_eigen(a, vectors)
}

fn check_finite(a: MatRef<'_, f64>) -> Result<()> {
    if a.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(Error::NonFinite { what: "state matrix".into() });
    }
    Ok(())
}

/// Eigenvalues (and optionally right eigenvectors) of a real square matrix
/// by faer's dense solver (`evd_real`, sequential), whatever its size; the
/// complex eigenvectors are unpacked from faer's real pairs.
pub fn faer_eigen(a: MatRef<'_, f64>, vectors: bool) -> Result<(Vec<c64>, Option<Mat<c64>>)> {
    check_finite(a)?;
    dense_eigen(a, vectors)
}

/// faer's solve of a matrix already checked finite.
fn dense_eigen(a: MatRef<'_, f64>, vectors: bool) -> Result<(Vec<c64>, Option<Mat<c64>>)> {
    let n = a.nrows();
    let mut re = Diag::<f64>::zeros(n);
    let mut im = Diag::<f64>::zeros(n);
    let want = if vectors { ComputeEigenvectors::Yes } else { ComputeEigenvectors::No };
    let mut u = if vectors { Some(Mat::<f64>::zeros(n, n)) } else { None };
    let mut mem = MemBuffer::new(evd_scratch::<f64>(n, ComputeEigenvectors::No, want, Par::Seq, Default::default()));
    evd_real(
        a,
        re.as_mut(),
        im.as_mut(),
        None,
        u.as_mut().map(|m| m.as_mut()),
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .map_err(|_| Error::NoConvergence { what: "eigenvalue iteration (Francis QR)".into(), iterations: None })?;
    let (re, im) = (re.column_vector(), im.column_vector());
    let values: Vec<c64> = (0..n).map(|i| c64::new(re[i], im[i])).collect();
    let vecs = u.map(|u| {
        let mut v = Mat::<c64>::zeros(n, n);
        let mut j = 0;
        while j < n {
            if im[j] == 0.0 || j + 1 == n {
                for i in 0..n {
                    v[(i, j)] = c64::new(u[(i, j)], 0.0);
                }
                j += 1;
            } else {
                for i in 0..n {
                    v[(i, j)] = c64::new(u[(i, j)], u[(i, j + 1)]);
                    v[(i, j + 1)] = c64::new(u[(i, j)], -u[(i, j + 1)]);
                }
                j += 2;
            }
        }
        v
    });
    Ok((values, vecs))
}
