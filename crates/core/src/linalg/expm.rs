//! The exact discrete propagator of a linear time-invariant system
//! dz/dt = A z: the matrix exponential exp(A h), by scaling and squaring
//! with a diagonal Pade approximant (Higham, "The scaling and squaring
//! method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl.
//! 26 (2005) 1179-1193, Algorithm 2.3).
//!
//! The degree m in {3, 5, 7, 9, 13} and the number of squarings s are
//! chosen from the 1-norm of A h so that the Pade approximant's backward
//! error is below the unit roundoff: exp(A h) is exact to rounding for any
//! step h, whatever the spectrum (a defective matrix needs no fallback, unlike
//! modal superposition). A time response built from it is therefore exact at
//! every sample: the sampling step is an output choice, not an accuracy knob.

use crate::error::{Error, Result};
use faer::prelude::*;
use faer::{Mat, MatRef};

/// Pade coefficients b_0..b_m of degree 3, 5, 7, 9 and 13 (Higham 2005, eq. 2.9 / Table 2.3).
const B3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const B5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const B7: [f64; 8] = [17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0];
const B9: [f64; 10] =
    [17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0, 2162160.0, 110880.0, 3960.0, 90.0, 1.0];
const B13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// theta_m: the largest 1-norm of A for which the degree-m approximant is
/// accurate to the unit roundoff of IEEE double (Higham 2005, Table 2.3),
/// written with the paper's 16 digits.
#[allow(clippy::excessive_precision)]
const THETA: [(usize, f64); 5] = [
    (3, 1.495585217958292e-2),
    (5, 2.539398330063230e-1),
    (7, 9.504178996162932e-1),
    (9, 2.097847961257068e0),
    (13, 5.371920351148152e0),
];

/// Operator 1-norm: the largest absolute column sum.
pub fn norm1(a: MatRef<'_, f64>) -> f64 {
    a.col_iter().map(|c| c.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// U and V of the degree-m approximant r_m(A) = (V - U)^-1 (V + U), for
/// m <= 9: U = A sum_k b_{2k+1} A^{2k}, V = sum_k b_{2k} A^{2k}.
fn pade_low(a: &Mat<f64>, b: &[f64]) -> (Mat<f64>, Mat<f64>) {
    let n = a.nrows();
    let a2 = a * a;
    let mut power = Mat::<f64>::identity(n, n);
    let mut u = Mat::<f64>::zeros(n, n);
    let mut v = Mat::<f64>::zeros(n, n);
    let mut k = 0;
    while 2 * k < b.len() {
        if k > 0 {
            power = &power * &a2;
        }
        v += &power * b[2 * k];
        if 2 * k + 1 < b.len() {
            u += &power * b[2 * k + 1];
        }
        k += 1;
    }
    (a * &u, v)
}

/// U and V of the degree-13 approximant, with Higham's six-product scheme.
fn pade13(a: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
    let b = &B13;
    let n = a.nrows();
    let id = Mat::<f64>::identity(n, n);
    let a2 = a * a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let inner_u = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9]);
    let u = a * (inner_u + &a6 * b[7] + &a4 * b[5] + &a2 * b[3] + &id * b[1]);
    let inner_v = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8]);
    let v = inner_v + &a6 * b[6] + &a4 * b[4] + &a2 * b[2] + &id * b[0];
    (u, v)
}

/// exp(A), a square real matrix, to rounding (Higham 2005, Algorithm 2.3).
///
/// Errors: a non-square or non-finite A, or a norm so large that the
/// exponential cannot be represented (more than 1000 squarings).
pub fn expm(a: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(Error::NotSquare { what: "argument of the matrix exponential".into(), rows: n, cols: a.ncols() });
    }
    if a.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(Error::NonFinite { what: "argument of the matrix exponential".into() });
    }
    if n == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    let a = a.to_owned();
    let norm = norm1(a.as_ref());
    let low = [&B3[..], &B5[..], &B7[..], &B9[..]];
    for (k, &(_, theta)) in THETA.iter().take(4).enumerate() {
        if norm <= theta {
            let (u, v) = pade_low(&a, low[k]);
            return solve_pade(&u, &v);
        }
    }
    let theta13 = THETA[4].1;
    let s = if norm > theta13 { (norm / theta13).log2().ceil() as i32 } else { 0 };
    if s > 1000 {
        return Err(overflow(norm));
    }
    let scaled = &a * 0.5f64.powi(s);
    let (u, v) = pade13(&scaled);
    let mut r = solve_pade(&u, &v)?;
    for _ in 0..s {
        r = &r * &r;
    }
    if r.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(overflow(norm));
    }
    Ok(r)
}

/// The overflow of exp(A) for an A of 1-norm `norm`.
fn overflow(norm: f64) -> Error {
    Error::Overflow { what: "the matrix exponential".into(), quantity: "1-norm of its argument".into(), value: norm }
}

/// r = (V - U)^-1 (V + U).
fn solve_pade(u: &Mat<f64>, v: &Mat<f64>) -> Result<Mat<f64>> {
    let p = v + u;
    let q = v - u;
    let r = q.partial_piv_lu().solve(&p);
    if r.col_iter().any(|c| c.iter().any(|x| !x.is_finite())) {
        return Err(Error::Singular { matrix: "Pade denominator V - U of the matrix exponential".into(), mach: None });
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn max_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
        let mut d: f64 = 0.0;
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                d = d.max((a[(i, j)] - b[(i, j)]).abs());
            }
        }
        d
    }

    /// A rotation generator: exp([[0, w], [-w, 0]] t) = [[cos, sin], [-sin, cos]],
    /// over every Pade degree and with squarings.
    #[test]
    fn rotation_at_every_degree() {
        for &wt in &[1e-3, 0.1, 0.5, 1.5, 4.0, 37.0, 1000.0] {
            let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 1) => wt,
                (1, 0) => -wt,
                _ => 0.0,
            });
            let e = expm(a.as_ref()).expect("finite input");
            let exact = Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 0) | (1, 1) => wt.cos(),
                (0, 1) => wt.sin(),
                _ => -wt.sin(),
            });
            // exp of a norm-w matrix is accurate to about w * eps.
            assert!(max_diff(&e, &exact) < 4.0 * f64::EPSILON * wt.max(1.0), "wt = {wt}");
        }
    }

    /// A defective (Jordan) block, where modal superposition fails:
    /// exp([[l, 1], [0, l]]) = e^l [[1, 1], [0, 1]].
    #[test]
    fn jordan_block() {
        for &l in &[-3.0, -0.2, 0.0, 0.7, 6.0] {
            let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 1) => 1.0,
                (0, 0) | (1, 1) => l,
                _ => 0.0,
            });
            let e = expm(a.as_ref()).expect("finite input");
            let el = f64::exp(l);
            let exact = Mat::from_fn(2, 2, |i, j| if i > j { 0.0 } else { el });
            assert!(max_diff(&e, &exact) < 1e-14 * el.max(1.0) * 10.0, "l = {l}");
        }
    }

    #[test]
    fn refuses_non_finite() {
        let a = Mat::from_fn(2, 2, |i, _| if i == 0 { f64::NAN } else { 0.0 });
        assert!(expm(a.as_ref()).is_err());
    }
}
