//! Phase alignment of the sine basis with the patch edges.
//!
//! A patch edge at x_e couples the sine modes through sin(i pi x_e / a) and
//! cos(i pi x_e / a) (the closed-form patch integrals, MODEL.md section 4).
//! When x_e / a = P / Q, these repeat in the mode number i with period 2Q,
//! and a shift by Q multiplies them by (-1)^P. The truncation error of a
//! basis of m modes is quadratic in the couplings of the modes beyond m, so
//! it repeats its *phase* whenever m grows by the period:
//!
//! ```text
//! period = Q    if every edge (and sensor) P_k / Q has P_k of one parity,
//!          2 Q  otherwise.
//! ```
//!
//! Between aligned sizes the critical Mach number oscillates about its
//! smooth 1/m trend (the built-in plate's x edges at a/3 and 2a/3 give
//! period 6; steps of 3 modes alternate by 15-70 %), which spoils a
//! Richardson fit; on sizes that are multiples of the period the sequence
//! is smooth (the fitted orders on 48 x 16 ... 84 x 28: docs/RESULTS.md).
//! Points at the plate's edges (0 or 1) do not couple and are
//! ignored; a point with no fraction P / Q, Q <= [`MAX_DENOMINATOR`], has no
//! period.

use crate::model::control::Sensor;
use crate::model::structure::Structure;

/// Largest denominator Q searched for an edge position x_e / a = P / Q.
pub const MAX_DENOMINATOR: usize = 60;

/// Greatest common divisor (gcd(a, 0) = a).
pub(crate) fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Least common multiple (0 when either is 0).
pub(crate) fn lcm(a: usize, b: usize) -> usize {
    if a == 0 || b == 0 {
        0
    } else {
        a / gcd(a, b) * b
    }
}

/// The fraction P / Q (lowest terms, Q <= [`MAX_DENOMINATOR`]) equal to `t`
/// to 1e-9, if any.
fn fraction(t: f64) -> Option<(usize, usize)> {
    (1..=MAX_DENOMINATOR).find_map(|q| {
        let p = (t * q as f64).round();
        ((t * q as f64 - p).abs() <= 1e-9 * q as f64 && p >= 0.0).then_some((p as usize, q))
    })
}

/// The period in the mode number that keeps the sine phase of every point
/// `t` (fractions of the plate's side); 1 when no point lies inside (0, 1);
/// `None` when some point has no small fraction.
pub fn period(points: &[f64]) -> Option<usize> {
    let mut fr = Vec::new();
    for &t in points {
        if t <= 1e-12 || t >= 1.0 - 1e-12 {
            continue;
        }
        fr.push(fraction(t)?);
    }
    let q = fr.iter().fold(1, |acc, &(_, q)| lcm(acc, q));
    let parities: Vec<usize> = fr.iter().map(|&(p, qk)| (p * (q / qk)) % 2).collect();
    let mixed = parities.windows(2).any(|w| w[0] != w[1]);
    Some(if mixed { 2 * q } else { q })
}

/// The (x, y) periods of the sine basis of `s`: every patch's edges, and
/// each point sensor that a nonzero gain reads; (1, 1) without a patch;
/// `None` when an edge sits at no fraction with a small denominator.
pub fn basis_periods(s: &Structure) -> Option<(usize, usize)> {
    if s.patches.is_empty() {
        return Some((1, 1));
    }
    let (a, b) = (s.length(), s.width());
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for p in &s.patches {
        xs.extend([p.rect.x[0] / a, p.rect.x[1] / a]);
        ys.extend([p.rect.y[0] / b, p.rect.y[1] / b]);
    }
    if let Some(c) = s.control.as_ref() {
        for (j, sensor) in c.sensors.iter().enumerate() {
            if let (Sensor::Point(pt), true) = (sensor, c.sensor_used(j)) {
                xs.push(pt[0] / a);
                ys.push(pt[1] / b);
            }
        }
    }
    Some((period(&xs)?, period(&ys)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::config::Config;

    #[test]
    fn periods_of_simple_edges() {
        // a/3 and 2a/3: P = 1, 2 of mixed parity -> 2 Q = 6.
        assert_eq!(period(&[1.0 / 3.0, 2.0 / 3.0]), Some(6));
        // b/4 and 3b/4: P = 1, 3 of one parity -> Q = 4.
        assert_eq!(period(&[0.25, 0.75]), Some(4));
        // A centred sensor adds 1/2 = 2/4: P = 2 is even -> 8.
        assert_eq!(period(&[0.25, 0.75, 0.5]), Some(8));
        // Edges on the plate's boundary do not couple.
        assert_eq!(period(&[0.0, 1.0]), Some(1));
        assert_eq!(period(&[0.0, 0.5]), Some(2));
        assert_eq!(period(&[std::f64::consts::FRAC_1_PI]), None);
    }

    #[test]
    fn the_built_in_case() {
        assert_eq!(basis_periods(Config::default().validate().unwrap().structure()), Some((6, 4)));
        // A gain brings in the centred sensor: x 1/2 = 3/6 (P = 2, 4, 3
        // mixed) -> 12, y 2/4 -> 8.
        let c = Config::default().with_value("control.kd", "1000").unwrap();
        assert_eq!(basis_periods(c.validate().unwrap().structure()), Some((12, 8)));
    }

    #[test]
    fn the_period_is_a_symmetry_of_the_edge_sines() {
        // sin(i pi P/Q) shifted by the period: equal, or all negated together.
        for pts in [vec![1.0 / 3.0, 2.0 / 3.0], vec![0.25, 0.75], vec![0.2, 0.6], vec![0.125, 0.5]] {
            let n = period(&pts).unwrap();
            for i in 1..40 {
                let s = |k: usize, t: f64| (k as f64 * std::f64::consts::PI * t).sin();
                let ratio: Vec<f64> = pts.iter().map(|&t| s(i + n, t) - s(i, t)).collect();
                let flip: Vec<f64> = pts.iter().map(|&t| s(i + n, t) + s(i, t)).collect();
                assert!(
                    ratio.iter().all(|d| d.abs() < 1e-9) || flip.iter().all(|d| d.abs() < 1e-9),
                    "{pts:?} i {i} n {n}"
                );
            }
        }
    }
}
