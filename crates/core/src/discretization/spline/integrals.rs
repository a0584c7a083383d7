//! One-dimensional integrals of the B-splines over an interval made of knot
//! spans, by Gauss-Legendre on each span (p + 2 points: exact for the
//! degree-2p products). Every plate integral of the tensor-product space is
//! a product of two of these (the section properties are constant on the
//! plate and on the patch, whose edges are breakpoints).

use super::bspline::BSplineBasis;
use super::quadrature::{gauss_legendre, on_interval};
use faer::Mat;

/// `G[a][b]_ik = int_lo^hi N_i^(a) N_k^(b) dx` (a, b = 0, 1, 2 derivative
/// orders) and the moments `m[a]_i = int_lo^hi N_i^(a) dx`.
#[derive(Debug, Clone)]
pub struct Gram {
    /// The products, n x n each (banded: zero for |i - k| > p).
    pub g: [[Mat<f64>; 3]; 3],
    /// The moments.
    pub m: [Vec<f64>; 3],
}

impl Gram {
    /// The integrals over [lo, hi], which must be a union of knot spans
    /// (a span is included when its midpoint lies in [lo, hi]).
    pub fn new(basis: &BSplineBasis, lo: f64, hi: f64) -> Self {
        let n = basis.len();
        let p = basis.degree;
        let rule = gauss_legendre(p + 2);
        let mut g: [[Mat<f64>; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| Mat::zeros(n, n)));
        let mut m: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n]);
        for (s, u0, u1) in basis.spans() {
            let mid = 0.5 * (u0 + u1);
            if mid < lo || mid > hi {
                continue;
            }
            for (x, w) in on_interval(&rule, u0, u1) {
                let d = basis.ders_on_span(s, x);
                let first = s - p;
                for (r, dr) in d.iter().enumerate() {
                    for a in 0..3 {
                        m[a][first + r] += w * dr[a];
                    }
                    for (c, dc) in d.iter().enumerate() {
                        for a in 0..3 {
                            for b in 0..3 {
                                g[a][b][(first + r, first + c)] += w * dr[a] * dc[b];
                            }
                        }
                    }
                }
            }
        }
        Gram { g, m }
    }
}

/// int_0^L N_i(x) sin(k pi x / L) dx for k = 1..=kmax (rows) and every
/// function i (columns), by Gauss-Legendre with p + 12 points per span.
pub fn sine_moments(basis: &BSplineBasis, length: f64, kmax: usize) -> Mat<f64> {
    let p = basis.degree;
    let rule = gauss_legendre(p + 12);
    let mut out = Mat::zeros(kmax, basis.len());
    for (s, u0, u1) in basis.spans() {
        for (x, w) in on_interval(&rule, u0, u1) {
            let d = basis.ders_on_span(s, x);
            for k in 0..kmax {
                let sk = ((k + 1) as f64 * std::f64::consts::PI * x / length).sin();
                for (r, dr) in d.iter().enumerate() {
                    out[(k, s - p + r)] += w * dr[0] * sk;
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discretization::spline::knots::{axis_basis, SplineSpec};

    #[test]
    fn grams_reproduce_polynomial_integrals() {
        // sum_i N_i = 1, sum_i i-independent: int (sum N_i)(sum N_k) = L over
        // the interval; int (sum N_i')(...) = 0; sum of moments = length.
        let spec = SplineSpec { degree: 4, spans: 7, levels: 2, grading: 0.3 };
        let b = axis_basis(0.6, &[0.2, 0.4], &spec, 3);
        for (lo, hi) in [(0.0, 0.6), (0.2, 0.4)] {
            let gr = Gram::new(&b, lo, hi);
            let n = b.len();
            let total: f64 = (0..n).flat_map(|i| (0..n).map(move |k| (i, k))).map(|(i, k)| gr.g[0][0][(i, k)]).sum();
            assert!((total - (hi - lo)).abs() < 1e-14);
            let d: f64 = (0..n).flat_map(|i| (0..n).map(move |k| (i, k))).map(|(i, k)| gr.g[1][0][(i, k)]).sum();
            assert!(d.abs() < 1e-12);
            assert!((gr.m[0].iter().sum::<f64>() - (hi - lo)).abs() < 1e-14);
            // G[1][0] is the transpose of G[0][1].
            for i in 0..n {
                for k in 0..n {
                    assert!((gr.g[1][0][(i, k)] - gr.g[0][1][(k, i)]).abs() < 1e-14);
                }
            }
        }
    }
}
