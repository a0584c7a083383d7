//! The continuous-time algebraic Riccati equation (CARE) of LQR state feedback
//! and Kalman filter design, for small dense systems (n <= [`MAX_ORDER`] states).
//!
//! Method: the stabilising solution spans the stable invariant subspace of the
//! Hamiltonian H = [[A, -G], [-Q, -A^T]], G = B R^-1 B^T, G and Q first scaled
//! to equal norms (Laub, "A Schur method for solving algebraic Riccati
//! equations", IEEE TAC 24 (1979) 913-921). faer 0.24 exposes no (ordered) real
//! Schur form, so the subspace is spanned by the eigenvectors of H (faer's
//! `evd_real`, through [`real_eigen`]) of its n eigenvalues in Re < 0,
//! orthonormalised by a QR; X = U2 U1^-1, symmetrised. Newton-Kleinman steps
//! (Kleinman, "On an iterative technique for Riccati equation computations",
//! IEEE TAC 13 (1968) 114-115) then polish X while the relative residual keeps
//! halving. Their Lyapunov equations are solved in Kronecker form on the
//! n (n + 1) / 2 unknowns of a symmetric X by a dense LU: O(n^6 / 24) work and
//! (n (n + 1) / 2)^2 doubles (5.4 MB at n = 40), hence the limit.

use crate::error::{approx, Error, Result};
use crate::linalg::eigen::real_eigen;
use faer::prelude::*;
use faer::{c64, Mat, MatRef, Side};

/// Largest number of states of [`care`] and [`lyapunov`] (the dense Kronecker solve).
pub const MAX_ORDER: usize = 40;
/// Largest relative residual of the Riccati equation [`care`] accepts.
pub const RESIDUAL_LIMIT: f64 = 1e-8;
/// Most Newton-Kleinman refinement steps of [`care`].
pub const MAX_NEWTON_STEPS: usize = 5;
/// An eigenvalue s of H with |Re s| <= AXIS_TOL ||H||_F counts as on the imaginary axis.
const AXIS_TOL: f64 = 1e-8;
/// Largest relative asymmetry max|M - M^T| / max|M| accepted in R, Q and C.
const SYMMETRY_TOL: f64 = 1e-10;

/// The stabilising solution of the CARE and the figures that check it.
#[derive(Debug, Clone)]
pub struct Riccati {
    /// X = X^T, the optimal cost-to-go: the least cost from the initial state x0 is x0^T X x0.
    pub x: Mat<f64>,
    /// The optimal state-feedback gain K = R^-1 B^T X (m x n): u = -K x makes A - B K Hurwitz.
    pub gain: Mat<f64>,
    /// ||A^T X + X A - X G X + Q||_F / (||A^T X||_F + ||X A||_F + ||X G X||_F + ||Q||_F).
    pub residual: f64,
    /// Newton-Kleinman steps accepted after the Hamiltonian eigenvector solution.
    pub newton_steps: usize,
}

/// The LQR Riccati equation A^T X + X A - X B R^-1 B^T X + Q = 0: its stabilising
/// solution X (every pole of the closed loop A - B K, K = R^-1 B^T X, in Re < 0), which
/// minimises the integral of x^T Q x + u^T R u subject to dx/dt = A x + B u. Kalman filter
/// design is the dual: with A^T, C^T and the process and measurement noise intensities W, V
/// for A, B, Q, R, X is the error covariance and K^T = X C^T V^-1 the filter gain.
/// A is n x n (n <= [`MAX_ORDER`]), B n x m, Q n x n symmetric, R m x m symmetric
/// positive definite.
///
/// Errors: mismatched shapes, an asymmetric Q, R not symmetric positive definite,
/// non-finite entries, no stabilising solution ((A, B) not stabilisable, or a mode on
/// the imaginary axis unobserved through Q), a residual above [`RESIDUAL_LIMIT`].
pub fn care(a: &Mat<f64>, b: &Mat<f64>, q: &Mat<f64>, r: &Mat<f64>) -> Result<Riccati> {
    let (n, m) = (a.nrows(), b.ncols());
    check(a, "A", "state matrix A", n, n)?;
    check(b, "B", "input matrix B", n, m)?;
    check(q, "Q", "state weight Q", n, n)?;
    check(r, "R", "input weight R", m, m)?;
    if asymmetry(r.as_ref()) > SYMMETRY_TOL {
        let matrix = format!("input weight R (max|R - R^T| / max|R| = {})", approx(asymmetry(r.as_ref())));
        return Err(Error::NotPositiveDefinite { matrix, pivot: None, value: None });
    }
    symmetric(q, "Q", "state weight Q")?;
    let llt = sym(r.as_ref()).llt(Side::Lower).map_err(|e| Error::from_llt("input weight R", e))?;
    if n == 0 {
        return Ok(Riccati { x: Mat::zeros(0, 0), gain: Mat::zeros(m, 0), residual: 0.0, newton_steps: 0 });
    }
    let g = sym((b * llt.solve(b.transpose())).as_ref());
    // X = alpha Y balances the blocks of H: A^T Y + Y A - Y (alpha G) Y + Q / alpha = 0.
    let alpha = if g.norm_l2() > 0.0 && q.norm_l2() > 0.0 { (q.norm_l2() / g.norm_l2()).sqrt() } else { 1.0 };
    let h = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => -alpha * g[(i, j - n)],
        (false, true) => -q[(i - n, j)] / alpha,
        (false, false) => -a[(j - n, i - n)],
    });
    let (values, vectors) = real_eigen(h.as_ref(), true)?;
    let vectors = vectors.ok_or_else(|| Error::Internal("eigenvectors of the Hamiltonian not returned".into()))?;
    let (tol, stable) = (AXIS_TOL * h.norm_l2(), (0..2 * n).filter(|&j| values[j].re < 0.0).collect::<Vec<_>>());
    let s = values.iter().copied().min_by(|s, t| s.re.abs().total_cmp(&t.re.abs())).unwrap_or_default();
    if s.re.abs() <= tol || stable.len() != n {
        let (s, tol, k) = (complex(s), approx(tol), stable.len());
        let matrix = format!(
            "Hamiltonian H - s I at s = {s} (no stabilising solution: an eigenvalue of H on the imaginary axis, \
             |Re s| <= {tol}; {k} of {} in Re < 0)",
            2 * n
        );
        return Err(Error::Singular { matrix, mach: None });
    }
    // A real basis of the stable subspace: Re and Im of each conjugate pair.
    let part = |v: c64, s: c64| if s.im < 0.0 { v.im } else { v.re };
    let u = Mat::from_fn(2 * n, n, |i, k| part(vectors[(i, stable[k])], values[stable[k]]));
    let basis = u.qr().compute_thin_Q();
    let (u1, u2) = (basis.subrows(0, n), basis.subrows(n, n));
    let sv = u1.singular_values().map_err(|_| Error::NoConvergence { what: "SVD of U1".into(), iterations: None })?;
    let smin = sv.last().copied().unwrap_or(0.0);
    if smin.is_nan() || smin <= 1e-10 {
        let matrix = format!(
            "block U1 of the stable subspace [U1; U2] of H (no stabilising solution: an unstable mode is \
             uncontrollable; least singular value of U1 {})",
            approx(smin)
        );
        return Err(Error::Singular { matrix, mach: None });
    }
    let mut x = sym(u1.transpose().partial_piv_lu().solve(u2.transpose()).transpose()) * alpha;
    // Newton-Kleinman in correction form: (A - G X)^T D + D (A - G X) + Res(X) = 0, X <- X + D.
    let (mut residual, mut newton_steps) = (relative_residual(a, &g, q, &x), 0);
    while newton_steps < MAX_NEWTON_STEPS && residual > f64::EPSILON {
        let Ok(d) = lyapunov(&(a - &g * &x), &sym(riccati_lhs(a, &g, q, &x).as_ref())) else { break };
        let next = sym((&x + d).as_ref());
        let r_next = relative_residual(a, &g, q, &next);
        let halved = r_next <= 0.5 * residual;
        if r_next < residual {
            (x, residual, newton_steps) = (next, r_next, newton_steps + 1);
        }
        if !halved {
            break;
        }
    }
    if residual.is_nan() || residual > RESIDUAL_LIMIT {
        let what = format!("stabilising Riccati solution X after {newton_steps} Newton steps");
        return Err(Error::Residual { what, value: residual, limit: RESIDUAL_LIMIT });
    }
    let gain = llt.solve(b.transpose() * &x);
    let poles = real_eigen((a - b * &gain).as_ref(), false)?.0;
    if let Some(s) = poles.iter().find(|s| s.re.is_nan() || s.re >= 0.0) {
        let what = format!("Riccati solve to the stabilising X (closed-loop pole {} of A - B K)", complex(*s));
        return Err(Error::NoConvergence { what, iterations: Some(newton_steps) });
    }
    Ok(Riccati { x, gain, residual, newton_steps })
}

/// The Lyapunov equation A^T X + X A + C = 0 for the symmetric X (n x n, n <=
/// [`MAX_ORDER`]): for A Hurwitz and C = C^T >= 0, X is the quadratic cost (the
/// observability Gramian for C = C_o^T C_o) of the free response dx/dt = A x, the
/// integral of exp(A^T t) C exp(A t) dt. Solved in Kronecker form,
/// (I (x) A^T + A^T (x) I) vec X = -vec C, on the n (n + 1) / 2 unknowns X_ij, i <= j,
/// by a dense LU.
///
/// Errors: shapes, non-finite entries, an asymmetric C, n > [`MAX_ORDER`], and a
/// singular equation (two eigenvalues of A that sum to zero, e.g. A not Hurwitz).
pub fn lyapunov(a: &Mat<f64>, c: &Mat<f64>) -> Result<Mat<f64>> {
    let n = a.nrows();
    check(a, "A", "state matrix A", n, n)?;
    check(c, "C", "constant term C of the Lyapunov equation", n, n)?;
    symmetric(c, "C", "constant term C")?;
    let poles = real_eigen(a.as_ref(), false)?.0;
    let pairs = poles.iter().flat_map(|s| poles.iter().map(move |t| (*s, *t)));
    if let Some((s, t)) = pairs.min_by(|x, y| (x.0 + x.1).norm().total_cmp(&(y.0 + y.1).norm())) {
        if (s + t).norm().is_nan() || (s + t).norm() <= 1e-12 * a.norm_l2() {
            let matrix =
                format!("Lyapunov operator X -> A^T X + X A (eigenvalues {} and {} of A)", complex(s), complex(t));
            return Err(Error::Singular { matrix, mach: None });
        }
    }
    // Unknown X_ij = X_ji at idx(i, j); the equations (i, j), i <= j, in the same order.
    let idx = |i: usize, j: usize| i.min(j) + i.max(j) * (i.max(j) + 1) / 2;
    let mut k = Mat::<f64>::zeros(n * (n + 1) / 2, n * (n + 1) / 2);
    let mut rhs = Mat::<f64>::zeros(n * (n + 1) / 2, 1);
    for j in 0..n {
        for i in 0..=j {
            for p in 0..n {
                k[(idx(i, j), idx(p, j))] += a[(p, i)]; // (A^T X)_ij
                k[(idx(i, j), idx(i, p))] += a[(p, j)]; // (X A)_ij
            }
            rhs[(idx(i, j), 0)] = -0.5 * (c[(i, j)] + c[(j, i)]);
        }
    }
    let v = k.partial_piv_lu().solve(&rhs);
    let x = Mat::from_fn(n, n, |i, j| v[(idx(i, j), 0)]);
    if x.col_iter().any(|col| col.iter().any(|e| !e.is_finite())) {
        return Err(Error::Singular { matrix: "Lyapunov operator X -> A^T X + X A".into(), mach: None });
    }
    Ok(x)
}

/// A^T X + X A - X G X + Q.
fn riccati_lhs(a: &Mat<f64>, g: &Mat<f64>, q: &Mat<f64>, x: &Mat<f64>) -> Mat<f64> {
    a.transpose() * x + x * a - x * g * x + q
}

/// The relative residual of [`Riccati::residual`] (the absolute one when all terms vanish).
fn relative_residual(a: &Mat<f64>, g: &Mat<f64>, q: &Mat<f64>, x: &Mat<f64>) -> f64 {
    let scale = (a.transpose() * x).norm_l2() + (x * a).norm_l2() + (x * g * x).norm_l2() + q.norm_l2();
    riccati_lhs(a, g, q, x).norm_l2() / if scale > 0.0 { scale } else { 1.0 }
}

/// The shape `rows x cols` (A square, at most [`MAX_ORDER`]) and finite entries of the argument `key`, the `what`.
fn check(m: &Mat<f64>, key: &str, what: &str, rows: usize, cols: usize) -> Result<()> {
    if key == "A" && m.nrows() != m.ncols() {
        return Err(Error::NotSquare { what: what.into(), rows: m.nrows(), cols: m.ncols() });
    }
    if key == "A" && m.nrows() > MAX_ORDER {
        let reason = format!("the dense Kronecker Lyapunov solve takes at most {MAX_ORDER} states");
        return Err(Error::invalid(key, format!("{rows} x {cols}"), reason));
    }
    if (m.nrows(), m.ncols()) != (rows, cols) {
        let shape = format!("{} x {}", m.nrows(), m.ncols());
        return Err(Error::invalid(
            key,
            shape,
            format!("the {what} must be {rows} x {cols} (n x n for A, n x m for B, m x m for R)"),
        ));
    }
    if m.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(Error::NonFinite { what: what.into() });
    }
    Ok(())
}

/// An error unless the square `m` is symmetric to [`SYMMETRY_TOL`].
fn symmetric(m: &Mat<f64>, key: &str, what: &str) -> Result<()> {
    let asym = asymmetry(m.as_ref());
    if asym > SYMMETRY_TOL {
        return Err(Error::invalid(key, approx(asym), format!("the {what} must be symmetric (max|M - M^T| / max|M|)")));
    }
    Ok(())
}

/// max|M - M^T| / max|M| of a square M (0 for a zero matrix).
fn asymmetry(m: MatRef<'_, f64>) -> f64 {
    let d = Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] - m[(j, i)]).norm_max();
    d / m.norm_max().max(f64::MIN_POSITIVE)
}

/// (M + M^T) / 2 of a square M.
fn sym(m: MatRef<'_, f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

/// `re + im i` in four digits.
fn complex(s: c64) -> String {
    format!("{} {} {}i", approx(s.re), if s.im < 0.0 { '-' } else { '+' }, approx(s.im.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::eigen::symmetric_eigen;

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        Mat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
    }

    #[test]
    fn scalar_matches_the_positive_root() {
        // 2 a x - (b^2 / r) x^2 + q = 0: x = (a r + sqrt(a^2 r^2 + b^2 q r)) / b^2 = q r / (sqrt(..) - a r).
        for (a, b, q, r) in [(2.0f64, 3.0, 5.0, 0.7), (-1.5, 0.4, 2.0, 3.0), (0.0, 1.0, 1.0, 1.0)] {
            let s = (a * a * r * r + b * b * q * r).sqrt();
            let exact = if a > 0.0 { (a * r + s) / (b * b) } else { q * r / (s - a * r) };
            let sol = care(&mat(&[&[a]]), &mat(&[&[b]]), &mat(&[&[q]]), &mat(&[&[r]])).unwrap();
            let err = (sol.x[(0, 0)] - exact).abs() / exact;
            assert!(err < 1e-12, "a = {a}: x = {}, relative error {err:.2e}", sol.x[(0, 0)]);
            assert!((sol.gain[(0, 0)] - b * exact / r).abs() < 1e-12 * (b * exact / r), "a = {a}: K = {:?}", sol.gain);
        }
    }

    #[test]
    fn double_integrator() {
        let (a, b) = (mat(&[&[0.0, 1.0], &[0.0, 0.0]]), mat(&[&[0.0], &[1.0]]));
        let sol = care(&a, &b, &Mat::identity(2, 2), &mat(&[&[1.0]])).unwrap();
        let r3 = 3f64.sqrt();
        let err = (&sol.x - mat(&[&[r3, 1.0], &[1.0, r3]])).norm_max();
        assert!(err < 1e-12, "max error {err:.2e}, residual {:.2e}", sol.residual);
        assert!((&sol.gain - mat(&[&[1.0, r3]])).norm_max() < 1e-12, "K = {:?}", sol.gain);
    }

    #[test]
    fn twelve_states_three_inputs() {
        let n = 12;
        let k = |i: usize, j: usize| (i * n + j) as f64;
        let a = Mat::from_fn(n, n, |i, j| (0.37 * k(i, j) * k(i, j) + k(i, j)).sin() - if i == j { 0.3 } else { 0.0 });
        let b = Mat::from_fn(n, 3, |i, j| (0.61 * k(i, j) * k(i, j) + 2.0).cos());
        let q = Mat::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 } + 0.3 * (i as f64).sin() * (j as f64).sin());
        let r = mat(&[&[2.0, 0.3, 0.0], &[0.3, 1.0, -0.2], &[0.0, -0.2, 0.5]]);
        let open = real_eigen(a.as_ref(), false).unwrap().0;
        assert!(open.iter().any(|s| s.re > 0.0) && open.iter().any(|s| s.re < 0.0));
        let sol = care(&a, &b, &q, &r).unwrap();
        let poles = real_eigen((&a - &b * &sol.gain).as_ref(), false).unwrap().0;
        let max_re = poles.iter().map(|s| s.re).fold(f64::NEG_INFINITY, f64::max);
        let min_x = symmetric_eigen(sol.x.as_ref()).unwrap().0[0];
        assert!(sol.residual < 1e-12, "residual {:.2e} after {} steps", sol.residual, sol.newton_steps);
        assert!(max_re < 0.0, "closed-loop pole with Re = {max_re}");
        assert!(asymmetry(sol.x.as_ref()) == 0.0 && min_x >= -1e-12 * sol.x.norm_max(), "least eigenvalue {min_x}");
    }

    #[test]
    fn lyapunov_closed_form_and_manufactured() {
        // A = [[-1, 2], [0, -3]], C = I: by hand x11 = 1/2, x12 = 1/4, x22 = 1/3.
        let x = lyapunov(&mat(&[&[-1.0, 2.0], &[0.0, -3.0]]), &Mat::identity(2, 2)).unwrap();
        let err = (&x - mat(&[&[0.5, 0.25], &[0.25, 1.0 / 3.0]])).norm_max();
        // A 7 x 7 Hurwitz A, a chosen X, C = -(A^T X + X A).
        let n = 7;
        let a = Mat::from_fn(n, n, |i, j| (0.5 * (i + 3 * j) as f64).cos() - if i == j { 4.0 } else { 0.0 });
        let f = Mat::from_fn(n, n, |i, j| ((i * j) as f64 + 0.5).sin());
        let exact = f.transpose() * &f + Mat::<f64>::identity(n, n);
        let c = sym((a.transpose() * &exact + &exact * &a).as_ref()) * -1.0;
        let err7 = (lyapunov(&a, &c).unwrap() - &exact).norm_max() / exact.norm_max();
        assert!(err < 1e-15 && err7 < 1e-12, "2 x 2 max error {err:.2e}, 7 x 7 relative error {err7:.2e}");
    }

    #[test]
    fn bad_inputs_are_errors() {
        let (a, b, q, r) = (Mat::<f64>::identity(2, 2), mat(&[&[0.0], &[1.0]]), Mat::identity(2, 2), mat(&[&[1.0]]));
        let kind = |res: Result<Riccati>| res.map(|_| ()).unwrap_err();
        let cases = [
            ("invalid_parameter", kind(care(&a, &mat(&[&[1.0]]), &q, &r))),
            ("not_positive_definite", kind(care(&a, &Mat::identity(2, 2), &q, &mat(&[&[1.0, 0.0], &[0.0, -1.0]])))),
            ("not_positive_definite", kind(care(&a, &Mat::identity(2, 2), &q, &mat(&[&[1.0, 0.5], &[0.0, 1.0]])))),
            ("non_finite", kind(care(&a, &b, &q, &mat(&[&[f64::NAN]])))),
            // diag(1, -1): the unstable mode is not reached by B.
            ("singular", kind(care(&mat(&[&[1.0, 0.0], &[0.0, -1.0]]), &b, &q, &r))),
            // An undamped oscillator unobserved by Q = 0: Hamiltonian eigenvalues on the imaginary axis.
            ("singular", kind(care(&mat(&[&[0.0, 1.0], &[-1.0, 0.0]]), &b, &Mat::zeros(2, 2), &r))),
            ("singular", lyapunov(&mat(&[&[1.0, 0.0], &[0.0, -1.0]]), &q).unwrap_err()),
        ];
        for (want, e) in cases {
            assert_eq!(e.kind(), want, "{e}");
        }
    }
}
