//! Richardson extrapolation of a sequence computed on growing bases: the
//! pure maths of a convergence report ([`crate::studies::convergence`]
//! runs the levels).
//!
//! ```text
//! v(m) = L + C m^-p   through three successive levels,
//! ```
//!
//! the order p fitted to the sequence (not assumed), with the error estimate
//! the larger of |L - L_previous| (the previous triple's limit) and
//! |L - L_int| (the two-point limit with p rounded to the nearest
//! integer >= 1).
//!
//! Assumptions and where they fail: the levels must be in the asymptotic
//! range (monotone differences of one sign); an oscillating sequence gets
//! no extrapolation (order `None`) and the spread of its last three levels
//! as the error estimate; a
//! sequence converged to rounding gets order `None`, the finest value as the
//! limit and the last difference as the error.

use serde::{Deserialize, Serialize};

/// A fitted extrapolation of a sequence v(m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extrapolation {
    /// The extrapolated limit L.
    pub limit: f64,
    /// The fitted order p of v(m) = L + C m^-p (`None`: converged to rounding,
    /// or not monotone).
    pub order: Option<f64>,
    /// Estimated error of `limit`.
    pub error: f64,
}

/// The estimate of a sequence on meshes that are not scaled copies of one
/// another (`Refinement::meshes` and not `aligned`): they scatter about
/// their trend, and a fitted order can then claim far too much (measured:
/// 12, 16, 20, 24 spans on the built-in case fit order 5.4 and +- 2e-6,
/// 2e-4 from the converged value). No extrapolation is claimed: the finest
/// value itself, with the distance to the limit of an order-1 law through
/// the coarsest and finest levels (every order measured on scaled meshes
/// is above 1, so this over-estimates the trend's tail) plus the spread of
/// the last three levels (the scatter). (The sine basis' unaligned levels
/// keep their fit: its oscillation is measured in its own tests.) `None`
/// for fewer than two levels.
pub fn unscaled_meshes(m: &[f64], values: &[f64]) -> Option<Extrapolation> {
    let (&first, &last) = (values.first()?, values.last()?);
    let (m0, m1) = (*m.first()?, *m.last()?);
    if values.len() < 2 || m1 == m0 {
        return None;
    }
    let tail = (first - last).abs() * m0 / (m1 - m0);
    Some(Extrapolation { limit: last, order: None, error: tail + spread_of_last_three(values) })
}

fn triple(m: [f64; 3], v: [f64; 3]) -> Option<(f64, f64)> {
    let (d12, d23) = (v[0] - v[1], v[1] - v[2]);
    let r = d12 / d23;
    if !(r.is_finite() && r > 0.0) {
        return None;
    }
    let h = |p: f64| (m[0].powf(-p) - m[1].powf(-p)) / (m[1].powf(-p) - m[2].powf(-p));
    let (mut lo, mut hi) = (0.05f64, 30.0f64);
    if r < h(lo) || r > h(hi) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if h(mid) < r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let p = 0.5 * (lo + hi);
    let limit = v[2] - d23 * m[2].powf(-p) / (m[1].powf(-p) - m[2].powf(-p));
    Some((limit, p))
}

/// The largest distance of the last three of `values` (fewer when there
/// are fewer) from the last one.
fn spread_of_last_three(values: &[f64]) -> f64 {
    let last = values.last().copied().unwrap_or(0.0);
    values[values.len().saturating_sub(3)..].iter().fold(0.0f64, |s, v| s.max((v - last).abs()))
}

/// Richardson extrapolation of `values` at basis sizes `m` (ascending, at
/// least three).
pub fn extrapolate(m: &[f64], values: &[f64]) -> Option<Extrapolation> {
    let n = values.len();
    if n < 3 || m.len() != n {
        return None;
    }
    let last = values[n - 1];
    // Spread of the last three levels: the error of a non-monotone sequence.
    let spread = spread_of_last_three(values);
    if (values[n - 2] - last).abs() <= 1e-9 * last.abs().max(1e-300) {
        return Some(Extrapolation { limit: last, order: None, error: (values[n - 2] - last).abs() });
    }
    let fit = |k: usize| triple([m[k], m[k + 1], m[k + 2]], [values[k], values[k + 1], values[k + 2]]);
    match fit(n - 3) {
        None => Some(Extrapolation { limit: last, order: None, error: spread }),
        Some((l, p)) => {
            // Two independent looks at the error: the previous triple's
            // limit, and the two-point limit with the order rounded to the
            // nearest integer (>= 1); the estimate is the larger discrepancy.
            let pi = p.round().max(1.0);
            let (m1, m2) = (m[n - 2].powf(-pi), m[n - 1].powf(-pi));
            let l_int = (values[n - 1] * m1 - values[n - 2] * m2) / (m1 - m2);
            let mut error = (l - l_int).abs();
            match (n >= 4).then(|| fit(n - 4)).flatten() {
                Some((l_prev, _)) => error = error.max((l - l_prev).abs()),
                None => error = error.max(0.5 * (l - last).abs()),
            }
            Some(Extrapolation { limit: l, order: Some(p), error })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn manufactured_first_order_sequence() {
        let m = [16.0, 24.0, 32.0, 40.0];
        let v: Vec<f64> = m.iter().map(|m| 3.88 + 5.0 / m).collect();
        let e = extrapolate(&m, &v).unwrap();
        assert!((e.limit - 3.88).abs() < 1e-9, "{e:?}");
        assert!((e.order.unwrap() - 1.0).abs() < 1e-6);
        assert!(e.error < 1e-9);
    }

    #[test]
    fn manufactured_mixed_orders_give_an_honest_error() {
        // v = L + 5/m + 30/m^2: the fitted order drifts toward 1 and the
        // error estimate must cover the true error of the extrapolated value.
        let m = [16.0, 24.0, 32.0, 40.0];
        let v: Vec<f64> = m.iter().map(|m| 3.88 + 5.0 / m + 30.0 / (m * m)).collect();
        let e = extrapolate(&m, &v).unwrap();
        assert!((e.limit - 3.88).abs() <= e.error, "{e:?}");
        assert!(e.error < 0.05);
        assert!(e.order.unwrap() > 1.0 && e.order.unwrap() < 2.0);
    }

    #[test]
    fn converged_and_oscillating_sequences() {
        let e = extrapolate(&[4.0, 6.0, 8.0], &[512.6, 512.6, 512.6]).unwrap();
        assert_eq!(e.order, None);
        assert_eq!(e.limit, 512.6);
        let e = extrapolate(&[2.0, 4.0, 6.0, 8.0], &[9.0, 4.0, 4.2, 4.1]).unwrap();
        assert_eq!(e.order, None);
        assert!((e.error - 0.1).abs() < 1e-12);
        assert!(extrapolate(&[4.0, 6.0], &[1.0, 2.0]).is_none());
    }
}
