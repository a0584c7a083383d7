//! Gauss-Legendre quadrature on [-1, 1] and on one knot span (the rule of
//! tests/support/lib.rs, copied: the core does not depend on the tests).

/// Gauss-Legendre nodes and weights on [-1, 1] with `n` points, by Newton's
/// method on the three-term Legendre recurrence; exact for polynomials of
/// degree <= 2n - 1.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let legendre = |x: f64| {
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
            p0 = p1;
            p1 = p2;
        }
        (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
    };
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(x);
            let dx = p / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let (_, dp) = legendre(x);
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// The rule `g` (on [-1, 1]) mapped to [lo, hi]: points and weights.
pub fn on_interval(g: &[(f64, f64)], lo: f64, hi: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
    let (c, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    g.iter().map(move |&(x, w)| (c + h * x, h * w))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_degree_2n_minus_1() {
        // int_0^2 x^k dx = 2^(k+1) / (k+1), k <= 2n - 1 (Gauss-Legendre's degree of exactness).
        for n in 1..8 {
            let g = gauss_legendre(n);
            for k in 0..2 * n {
                let s: f64 = on_interval(&g, 0.0, 2.0).map(|(x, w)| w * x.powi(k as i32)).sum();
                let exact = 2f64.powi(k as i32 + 1) / (k as f64 + 1.0);
                assert!((s / exact - 1.0).abs() < 1e-14, "n = {n}, k = {k}");
            }
        }
    }
}
