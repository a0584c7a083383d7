//! One-dimensional B-splines on an open knot vector: the Cox-de Boor values
//! and first and second derivatives of the p + 1 functions that do not vanish
//! on a knot span (Piegl & Tiller, *The NURBS Book*, algorithms A2.1, A2.3).

/// A B-spline basis of degree `degree` on a non-decreasing knot vector with
/// `degree + 1` equal knots at each end (open, so the first and the last
/// function are 1 at their end and all others vanish there).
#[derive(Debug, Clone, PartialEq)]
pub struct BSplineBasis {
    /// Polynomial degree p.
    pub degree: usize,
    /// Knots u_0 <= ... <= u_{n+p}.
    pub knots: Vec<f64>,
}

/// Values and derivatives [N, N', N''] of the functions `first..=first + p`
/// at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Local {
    /// Index of the first function that does not vanish there.
    pub first: usize,
    /// [N_i, N_i', N_i''] for i = first, ..., first + p.
    pub ders: Vec<[f64; 3]>,
}

impl BSplineBasis {
    /// The basis of degree `degree` on `knots` (open knot vector).
    pub fn new(degree: usize, knots: Vec<f64>) -> Self {
        assert!(knots.len() >= 2 * (degree + 1), "an open knot vector has at least 2 (p + 1) knots");
        BSplineBasis { degree, knots }
    }

    /// Number of functions n = len(knots) - p - 1.
    pub fn len(&self) -> usize {
        self.knots.len() - self.degree - 1
    }

    /// True when the basis holds no function (never, for a valid knot vector).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The knot span s with u_s <= x < u_{s+1}, p <= s <= n - 1 (the last
    /// non-empty span for x at the right end) (A2.1).
    pub fn find_span(&self, x: f64) -> usize {
        let (p, n, u) = (self.degree, self.len(), &self.knots);
        if x >= u[n] {
            let mut s = n - 1;
            while s > p && u[s] == u[s + 1] {
                s -= 1;
            }
            return s;
        }
        if x <= u[p] {
            return p;
        }
        let (mut lo, mut hi) = (p, n);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if x < u[mid] {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        lo
    }

    /// The non-empty knot spans (u_s, u_{s+1}) as (s, u_s, u_{s+1}).
    pub fn spans(&self) -> Vec<(usize, f64, f64)> {
        let (p, n, u) = (self.degree, self.len(), &self.knots);
        (p..n).filter(|&s| u[s + 1] > u[s]).map(|s| (s, u[s], u[s + 1])).collect()
    }

    /// [N, N', N''] of the p + 1 functions span - p, ..., span at x in
    /// span `span`: Cox-de Boor's triangle and its derivatives (A2.3).
    pub fn ders_on_span(&self, span: usize, x: f64) -> Vec<[f64; 3]> {
        let p = self.degree;
        let u = &self.knots;
        let nd = 2usize.min(p);
        let mut ndu = vec![vec![0.0; p + 1]; p + 1];
        let mut left = vec![0.0; p + 1];
        let mut right = vec![0.0; p + 1];
        ndu[0][0] = 1.0;
        for j in 1..=p {
            left[j] = x - u[span + 1 - j];
            right[j] = u[span + j] - x;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = ndu[r][j - 1] / ndu[j][r];
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        let mut ders = vec![[0.0; 3]; p + 1];
        for (j, d) in ders.iter_mut().enumerate() {
            d[0] = ndu[j][p];
        }
        let mut a = [vec![0.0; p + 1], vec![0.0; p + 1]];
        for r in 0..=p {
            let (mut s1, mut s2) = (0usize, 1usize);
            a[0][0] = 1.0;
            for k in 1..=nd {
                let mut d = 0.0;
                let rk = r as isize - k as isize;
                let pk = p - k;
                if r >= k {
                    let rk = rk as usize;
                    a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                    d = a[s2][0] * ndu[rk][pk];
                }
                let j1 = if rk >= -1 { 1usize } else { (-rk) as usize };
                let j2 = if r as isize - 1 <= pk as isize { k - 1 } else { p - r };
                for j in j1..=j2 {
                    let idx = (rk + j as isize) as usize;
                    a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                    d += a[s2][j] * ndu[idx][pk];
                }
                if r <= pk {
                    a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                    d += a[s2][k] * ndu[r][pk];
                }
                ders[r][k] = d;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        let mut f = p as f64;
        for k in 1..=nd {
            for d in ders.iter_mut() {
                d[k] *= f;
            }
            f *= (p - k) as f64;
        }
        ders
    }

    /// [N, N', N''] of the functions that do not vanish at x (clamped to
    /// the knot vector's range).
    pub fn eval(&self, x: f64) -> Local {
        let s = self.find_span(x);
        Local { first: s - self.degree, ders: self.ders_on_span(s, x) }
    }

    /// All n functions' k-th derivative at x (zero outside their support).
    pub fn all(&self, x: f64, k: usize) -> Vec<f64> {
        let l = self.eval(x);
        let mut out = vec![0.0; self.len()];
        for (i, d) in l.ders.iter().enumerate() {
            out[l.first + i] = d[k];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn basis() -> BSplineBasis {
        // Degree 4, interior knots 0.3 (simple), 0.5 (triple), 0.8 (simple).
        let mut k = vec![0.0; 5];
        k.extend([0.3, 0.5, 0.5, 0.5, 0.8]);
        k.extend([1.2; 5]);
        BSplineBasis::new(4, k)
    }

    #[test]
    fn partition_of_unity_and_derivatives_by_differences() {
        let b = basis();
        for i in 0..=40 {
            let x = 1.2 * i as f64 / 40.0;
            let v = b.all(x, 0);
            assert!((v.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!(b.all(x, 1).iter().sum::<f64>().abs() < 1e-12);
            assert!(v.iter().all(|&v| v >= -1e-15));
        }
        // Central differences of values and slopes, away from the knots.
        let hh = 1e-5;
        for &x in &[0.1, 0.41, 0.62, 0.95, 1.1] {
            let (vm, vp) = (b.all(x - hh, 0), b.all(x + hh, 0));
            let (dm, dp) = (b.all(x - hh, 1), b.all(x + hh, 1));
            let (d1, d2) = (b.all(x, 1), b.all(x, 2));
            for i in 0..b.len() {
                assert!(((vp[i] - vm[i]) / (2.0 * hh) - d1[i]).abs() < 1e-7 * (1.0 + d1[i].abs()));
                assert!(((dp[i] - dm[i]) / (2.0 * hh) - d2[i]).abs() < 1e-5 * (1.0 + d2[i].abs()));
            }
        }
    }

    #[test]
    fn open_ends_and_spans() {
        let b = basis();
        assert_eq!(b.len(), 10);
        let v0 = b.all(0.0, 0);
        assert_eq!(v0[0], 1.0);
        assert!(v0[1..].iter().all(|&v| v == 0.0));
        let v1 = b.all(1.2, 0);
        assert!((v1[9] - 1.0).abs() < 1e-15);
        // Only the first two functions have a slope at x = 0.
        let d0 = b.all(0.0, 1);
        assert!(d0[0] != 0.0 && d0[1] != 0.0 && d0[2..].iter().all(|&v| v == 0.0));
        assert_eq!(b.spans().len(), 4);
        assert_eq!(b.find_span(1.2), 9);
        assert_eq!(b.find_span(0.5), 8);
    }
}
