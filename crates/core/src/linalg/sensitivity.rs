//! First-order sensitivity of a simple eigenvalue of a quadratic
//! eigenproblem Q(lambda, p) x = (lambda^2 I + lambda C(p) + K(p)) x = 0 to
//! a parameter p: with x and y the right and left null vectors of
//! Q(lambda) (Q x = 0, y^H Q = 0),
//!
//! ```text
//! dlambda/dp = - y^H (lambda dC/dp + dK/dp) x / y^H (2 lambda I + C) x
//! ```
//!
//! the quadratic form of dlambda = y^H (dA/dp) x / (y^H x) for the companion
//! linearisation A of Q. Both null vectors come from one LU factorisation
//! of the n x n complex matrix Q(lambda) with partial pivoting: one
//! inverse-iteration step with U for x, one with U^H and L^H for y.

use faer::c64;

/// The real n x n matrices (row-major) of a quadratic eigenproblem
/// lambda^2 I + lambda C + K and their derivatives with respect to one parameter.
#[derive(Debug, Clone, Copy)]
pub struct Quadratic<'a> {
    /// Order n.
    pub n: usize,
    /// Damping matrix C, row-major.
    pub c: &'a [f64],
    /// Stiffness matrix K, row-major.
    pub k: &'a [f64],
    /// dC/dp, row-major.
    pub dc: &'a [f64],
    /// dK/dp, row-major.
    pub dk: &'a [f64],
}

/// dlambda/dp of the simple eigenvalue `lambda` of `q` (see the module
/// docs), or `None` when the denominator y^H (2 lambda I + C) x vanishes
/// (a defective eigenvalue: its derivative is infinite).
pub fn eigenvalue_slope(q: &Quadratic<'_>, lambda: c64) -> Option<c64> {
    let n = q.n;
    let (m, perm, scale) = factor(n, q.c, q.k, lambda);
    let mut x = right_solve(n, &m);
    // Left: U^H w = 1, then L^H z = w, y = P^T z.
    let mut w = vec![c64::new(1.0, 0.0); n];
    for i in 0..n {
        let mut s = w[i];
        for j in 0..i {
            s -= m[j * n + i].conj() * w[j];
        }
        w[i] = s / m[i * n + i].conj();
    }
    for i in (0..n).rev() {
        let mut s = w[i];
        for j in i + 1..n {
            s -= m[j * n + i].conj() * w[j];
        }
        w[i] = s;
    }
    let mut y = vec![c64::new(0.0, 0.0); n];
    for i in 0..n {
        y[perm[i]] = w[i];
    }
    // Normalise both (the ratio is scale-free; this keeps it finite).
    for v in [&mut x, &mut y] {
        let s = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if !(s > 0.0 && s.is_finite()) {
            return None;
        }
        v.iter_mut().for_each(|z| *z /= s);
    }
    let (mut num, mut den) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
    for i in 0..n {
        let (mut a, mut b) = (c64::new(0.0, 0.0), 2.0 * lambda * x[i]);
        for (j, xj) in x.iter().enumerate() {
            a += (lambda * q.dc[i * n + j] + q.dk[i * n + j]) * xj;
            b += q.c[i * n + j] * xj;
        }
        num += y[i].conj() * a;
        den += y[i].conj() * b;
    }
    let d = -num / den;
    (den.norm() > f64::EPSILON * (2.0 * lambda.norm() + scale.sqrt()) && d.re.is_finite() && d.im.is_finite())
        .then_some(d)
}

/// LU factorisation with partial pivoting of lambda^2 I + lambda C + K
/// (row-major, in place; L unit lower, U upper with pivots no smaller than
/// eps times the largest entry): (factors, row permutation, largest entry).
fn factor(n: usize, c: &[f64], k: &[f64], lambda: c64) -> (Vec<c64>, Vec<usize>, f64) {
    let l2 = lambda * lambda;
    let mut m: Vec<c64> = (0..n * n).map(|e| lambda * c[e] + k[e]).collect();
    let mut scale = 0.0f64;
    for i in 0..n {
        m[i * n + i] += l2;
    }
    for z in &m {
        scale = scale.max(z.norm());
    }
    let floor = scale.max(f64::MIN_POSITIVE) * f64::EPSILON;
    // LU with partial pivoting, in place: row-major, perm[i] = original row of row i.
    let mut perm: Vec<usize> = (0..n).collect();
    for k in 0..n {
        let p = (k..n).max_by(|&a, &b| m[a * n + k].norm_sqr().total_cmp(&m[b * n + k].norm_sqr())).unwrap_or(k);
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            perm.swap(k, p);
        }
        if m[k * n + k].norm() < floor {
            m[k * n + k] = c64::new(floor, 0.0);
        }
        let inv = c64::new(1.0, 0.0) / m[k * n + k];
        for i in k + 1..n {
            let f = m[i * n + k] * inv;
            m[i * n + k] = f;
            if f != c64::new(0.0, 0.0) {
                for j in k + 1..n {
                    let u = m[k * n + j];
                    m[i * n + j] -= f * u;
                }
            }
        }
    }
    (m, perm, scale)
}

/// One inverse-iteration step with U: U x = (1, ..., 1).
fn right_solve(n: usize, m: &[c64]) -> Vec<c64> {
    let mut x = vec![c64::new(1.0, 0.0); n];
    for i in (0..n).rev() {
        let mut s = x[i];
        for j in i + 1..n {
            s -= m[i * n + j] * x[j];
        }
        x[i] = s / m[i * n + i];
    }
    x
}

/// The right null vector x of lambda^2 I + lambda C + K (C, K real n x n,
/// row-major) at its eigenvalue `lambda`, normalised to unit length: the
/// mode shape of that eigenvalue, from one LU factorisation and one
/// inverse-iteration step. `None` if the iteration gives no finite vector.
pub fn right_null_vector(n: usize, c: &[f64], k: &[f64], lambda: c64) -> Option<Vec<c64>> {
    let (m, _, _) = factor(n, c, k, lambda);
    let mut x = right_solve(n, &m);
    let s = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    if !(s > 0.0 && s.is_finite()) {
        return None;
    }
    x.iter_mut().for_each(|z| *z /= s);
    Some(x)
}

/// How nearly singular lambda^2 I + lambda C + K is: its smallest LU pivot
/// over its largest entry (rounding level, ~1e-16, at an eigenvalue of the
/// pencil; O(1) far from one). Tells which of several pencils owns `lambda`.
pub fn singularity(n: usize, c: &[f64], k: &[f64], lambda: c64) -> f64 {
    let (m, _, scale) = factor(n, c, k, lambda);
    (0..n).map(|i| m[i * n + i].norm()).fold(f64::INFINITY, f64::min) / scale.max(f64::MIN_POSITIVE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn roots(c: f64, k: f64) -> [c64; 2] {
        // lambda^2 + c lambda + k = 0
        let d = c64::new(c * c - 4.0 * k, 0.0).sqrt();
        [(-c + d) / 2.0, (-c - d) / 2.0]
    }

    #[test]
    fn scalar_quadratic_by_hand() {
        // lambda^2 + c(p) lambda + k(p), c = 0.3 p, k = 4 + p^2 at p = 1.5.
        let p = 1.5;
        let (c, k, dc, dk) = (0.3 * p, 4.0 + p * p, 0.3, 2.0 * p);
        let q = Quadratic { n: 1, c: &[c], k: &[k], dc: &[dc], dk: &[dk] };
        let lam = roots(c, k)[0];
        let h = 1e-6;
        let fd = (roots(0.3 * (p + h), 4.0 + (p + h) * (p + h))[0] - roots(0.3 * (p - h), 4.0 + (p - h) * (p - h))[0])
            / (2.0 * h);
        let d = eigenvalue_slope(&q, lam).unwrap();
        assert!((d - fd).norm() < 1e-8, "{d} vs {fd}");
    }

    #[test]
    fn non_symmetric_matrices_against_finite_differences() {
        // A 3 x 3 non-symmetric stiffness (flutter-like) and damping.
        let k0 = [4.0, 0.5, 0.0, -0.7, 9.0, 0.3, 0.0, -0.4, 16.0];
        let ka = [0.0, 1.0, 0.2, -1.0, 0.0, 1.1, -0.2, -1.1, 0.0];
        let cd = [0.1, 0.02, 0.0, 0.02, 0.12, 0.01, 0.0, 0.01, 0.15];
        let at = |p: f64| -> (Vec<f64>, Vec<f64>) {
            (cd.iter().map(|v| v * p).collect(), k0.iter().zip(&ka).map(|(a, b)| a + p * p * b).collect())
        };
        // Eigenvalues by the companion matrix, via the crate's own solver.
        let eig = |p: f64| -> Vec<c64> {
            let (c, k) = at(p);
            let a = faer::Mat::<f64>::from_fn(6, 6, |r, s| match (r < 3, s < 3) {
                (true, true) => 0.0,
                (true, false) => f64::from(u8::from(s - 3 == r)),
                (false, true) => -k[(r - 3) * 3 + s],
                (false, false) => -c[(r - 3) * 3 + s - 3],
            });
            crate::linalg::eigen::real_eigen(a.as_ref(), false).unwrap().0
        };
        let p = 1.3;
        let (c, k) = at(p);
        let dc: Vec<f64> = cd.to_vec();
        let dk: Vec<f64> = ka.iter().map(|b| 2.0 * p * b).collect();
        let q = Quadratic { n: 3, c: &c, k: &k, dc: &dc, dk: &dk };
        let h = 1e-6;
        let (lo, hi) = (eig(p - h), eig(p + h));
        for lam in eig(p) {
            let near =
                |set: &[c64]| *set.iter().min_by(|a, b| (*a - lam).norm().total_cmp(&(*b - lam).norm())).unwrap();
            let fd = (near(&hi) - near(&lo)) / (2.0 * h);
            let d = eigenvalue_slope(&q, lam).unwrap();
            assert!((d - fd).norm() < 1e-6 * (1.0 + fd.norm()), "{lam}: {d} vs {fd}");
        }
    }
}
