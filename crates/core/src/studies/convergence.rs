//! How converged a result is in the size of the sine basis.
//!
//! The sine series converges slowly once a stiff patch is bonded: the
//! curvature jumps at the patch edges and the critical Mach number's error
//! falls only like m^-1 with the number of x-modes m (issue 8's measurements;
//! without a patch it converges fast). A result is therefore computed on a
//! sequence of bases at a fixed x:y ratio, the convergence order p is fitted
//! to the sequence (not assumed), and the value is extrapolated to m -> inf
//! (Richardson):
//!
//! ```text
//! v(m) = L + C m^-p   through three successive levels,
//! ```
//!
//! with the error estimate the larger of |L - L_previous| (the previous
//! triple's limit) and |L - L_int| (the two-point limit with p rounded to
//! the nearest integer >= 1).
//!
//! Assumptions and where they fail: the levels must be in the asymptotic
//! range (monotone differences of one sign); an oscillating sequence gets
//! no extrapolation (order `None`) and the spread of its last three levels
//! as the error estimate; a
//! sequence converged to rounding gets order `None`, the finest value as the
//! limit and the last difference as the error.

use crate::analysis::flutter::{FlutterResult, FlutterStatus};
use crate::discretization::sine::alignment::{gcd, lcm};
use crate::error::{Error, Result};
use crate::input::config::{Config, MAX_MODES};

/// Scale factors of the basis levels, relative to the requested (x, y).
pub const LEVELS: [f64; 4] = [0.25, 0.5, 0.75, 1.0];

/// A fitted extrapolation of a sequence v(m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extrapolation {
    /// The extrapolated limit L.
    pub limit: f64,
    /// The fitted order p of v(m) = L + C m^-p (`None`: converged to rounding,
    /// or not monotone).
    pub order: Option<f64>,
    /// Estimated error of `limit`.
    pub error: f64,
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

/// Richardson extrapolation of `values` at basis sizes `m` (ascending, at
/// least three).
pub fn extrapolate(m: &[f64], values: &[f64]) -> Option<Extrapolation> {
    let n = values.len();
    if n < 3 || m.len() != n {
        return None;
    }
    let last = values[n - 1];
    // Spread of the last three levels: the error of a non-monotone sequence.
    let spread = values[n - 3..].iter().fold(0.0f64, |s, v| s.max((v - last).abs()));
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

/// The convergence report of a critical Mach number.
#[derive(Debug, Clone, PartialEq)]
pub struct FlutterConvergence {
    /// (x, y) sine modes and Ma_c of each level, coarsest first; the last is
    /// the requested basis.
    pub sequence: Vec<((usize, usize), f64)>,
    /// The extrapolation, when the sequence allows one.
    pub extrapolation: Option<Extrapolation>,
    /// The (x, y) periods of the basis in the patch edges' sine phase
    /// ([`crate::discretization::sine::alignment`]), when the edges have them.
    pub periods: Option<(usize, usize)>,
    /// Whether every level is a multiple of those periods (a smooth
    /// sequence); when not, the levels can oscillate about their trend.
    pub aligned: bool,
    /// The truncation effect of `modes.retained` on the requested basis:
    /// the retained count used, the doubled count, and Ma_c with the
    /// doubled count (`None` without a reduction, or when doubling reaches
    /// the full basis and the full model flutters nowhere).
    pub retained_check: Option<RetainedCheck>,
}

/// Ma_c of the requested basis with twice the retained structural modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RetainedCheck {
    /// Structural modes retained in the result.
    pub retained: usize,
    /// The doubled count (at most the full basis).
    pub doubled: usize,
    /// Ma_c with `doubled` modes.
    pub critical_mach: f64,
}

impl FlutterConvergence {
    /// Ma_c at the next smaller basis.
    pub fn previous(&self) -> Option<((usize, usize), f64)> {
        self.sequence.iter().rev().nth(1).copied()
    }
    /// Estimated relative error of the requested basis's value,
    /// |v - L| / L.
    pub fn relative_error_of_value(&self) -> Option<f64> {
        let (_, v) = *self.sequence.last()?;
        self.extrapolation.map(|e| (v - e.limit).abs() / e.limit.abs())
    }
    /// Relative change of Ma_c when the retained modes are doubled,
    /// |Ma(2k) - Ma(k)| / Ma(k).
    pub fn retained_effect(&self) -> Option<f64> {
        let (_, v) = *self.sequence.last()?;
        self.retained_check.map(|c| (c.critical_mach - v).abs() / v.abs())
    }
}

/// The basis levels of a convergence report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Levels {
    /// (x, y) of each level, coarsest first, the requested basis last.
    pub sizes: Vec<(usize, usize)>,
    /// Every level is a multiple of the basis periods.
    pub aligned: bool,
}

/// The aligned unit of (x, y): the smallest k0 (bx, by), with (bx, by) the
/// reduced x:y ratio, whose components are multiples of `periods`, and how
/// many units (x, y) holds; `None` when (x, y) is not a whole number of units.
fn aligned_unit(x: usize, y: usize, periods: Option<(usize, usize)>) -> Option<((usize, usize), usize)> {
    let (px, py) = periods?;
    let g = gcd(x, y).max(1);
    let (bx, by) = (x / g, y / g);
    let k0 = lcm(px / gcd(px, bx), py / gcd(py, by));
    (k0 > 0 && g.is_multiple_of(k0)).then_some(((k0 * bx, k0 * by), g / k0))
}

/// The basis levels for a requested (x, y) with the basis `periods`
/// ([`crate::discretization::sine::alignment::basis_periods`]). When (x, y) holds n >= 3 aligned
/// units, the levels are round(n s) units for s in [`LEVELS`] (so each level
/// has exactly the x:y ratio and the patch edges' phase). Otherwise they are
/// multiples k (x/g, y/g) of the reduced ratio (g = gcd(x, y)) with
/// k = round(g s), and when g is too small for three distinct levels, x and
/// y scaled and rounded separately; `aligned` says which.
pub fn levels(x: usize, y: usize, periods: Option<(usize, usize)>) -> Levels {
    if let Some(((ux, uy), n)) = aligned_unit(x, y, periods).filter(|u| u.1 >= 3) {
        let mut sizes: Vec<(usize, usize)> = Vec::new();
        for s in LEVELS {
            let k = ((n as f64) * s).round().max(1.0) as usize;
            if sizes.last().is_none_or(|p| p.0 < k * ux) {
                sizes.push((k * ux, k * uy));
            }
        }
        if sizes.len() >= 3 {
            return Levels { sizes, aligned: true };
        }
    }
    let g = gcd(x, y).max(1);
    let (bx, by) = (x / g, y / g);
    let mut out: Vec<(usize, usize)> = Vec::new();
    for s in LEVELS {
        let k = ((g as f64) * s).round().max(1.0) as usize;
        if out.last().is_none_or(|p| p.0 < k * bx) {
            out.push((k * bx, k * by));
        }
    }
    if out.len() < 3 {
        out.clear();
        for s in LEVELS {
            let l = (((x as f64) * s).round().max(2.0) as usize, ((y as f64) * s).round().max(1.0) as usize);
            if out.last().is_none_or(|p| p.0 < l.0) {
                out.push(l);
            }
        }
    }
    if out.last() != Some(&(x, y)) {
        out.pop();
        out.push((x, y));
    }
    let aligned =
        periods.is_some_and(|(px, py)| out.iter().all(|&(lx, ly)| lx.is_multiple_of(px) && ly.is_multiple_of(py)));
    Levels { sizes: out, aligned }
}

/// The critical Mach number of `cfg` on its basis, and its convergence
/// report from the coarser [`levels`] at the same x:y ratio (each level
/// keeps `modes.retained` where it is smaller than the level's basis), with
/// the truncation effect of `retained` measured by doubling it on the
/// requested basis.
pub fn critical_mach_converged(cfg: &Config) -> Result<(FlutterResult, FlutterConvergence)> {
    let (x, y) = (cfg.modes.x, cfg.modes.y);
    let periods = crate::discretization::sine::alignment::basis_periods(cfg);
    let lv = levels(x, y, periods);
    let mut sequence = Vec::new();
    let mut finest = None;
    // The requested basis with twice its retained modes: assembled once,
    // its lowest k modes give the result itself.
    let check = cfg.modes.retained.filter(|&k| k < x * y).map(|k| (k, (2 * k).min(x * y)));
    let mut doubled_system = None;
    for &(lx, ly) in &lv.sizes {
        let mut c = cfg.clone();
        c.modes.x = lx;
        c.modes.y = ly;
        c.modes.retained = cfg.modes.retained.filter(|&k| k < lx * ly);
        let r = match check.filter(|_| (lx, ly) == (x, y)) {
            Some((k, doubled)) => {
                c.modes.retained = Some(doubled);
                let big = c.validate()?.system()?;
                let r = big.truncated(k)?.critical_mach()?;
                doubled_system = Some(big);
                r
            }
            None => c.validate()?.system()?.critical_mach()?,
        };
        if (lx, ly) == (x, y) {
            finest = Some(r.clone());
        }
        if let (FlutterStatus::Flutter, Some(m)) = (r.status, r.critical_mach) {
            sequence.push(((lx, ly), m));
        }
    }
    let result = finest.ok_or_else(|| Error::Solver("the requested basis was not computed".into()))?;
    if result.status != FlutterStatus::Flutter {
        sequence.clear();
    }
    let mut retained_check = None;
    if let (Some((k, doubled)), Some(big), FlutterStatus::Flutter) = (check, &doubled_system, result.status) {
        let r2 = big.critical_mach()?;
        if let Some(m) = r2.critical_mach.filter(|_| r2.status == FlutterStatus::Flutter) {
            retained_check = Some(RetainedCheck { retained: k, doubled, critical_mach: m });
        }
    }
    let ms: Vec<f64> = sequence.iter().map(|s| s.0 .0 as f64).collect();
    let vs: Vec<f64> = sequence.iter().map(|s| s.1).collect();
    let extrapolation = extrapolate(&ms, &vs);
    Ok((result, FlutterConvergence { sequence, extrapolation, periods, aligned: lv.aligned, retained_check }))
}

/// Growth factor of the basis between attempts of [`critical_mach_to_target`].
pub const GROWTH: f64 = 1.25;

/// The next basis of [`critical_mach_to_target`]: at least [`GROWTH`] times
/// (x, y), a whole number of aligned units when (x, y) is one.
pub fn grown(x: usize, y: usize, periods: Option<(usize, usize)>) -> (usize, usize) {
    match aligned_unit(x, y, periods) {
        Some(((ux, uy), n)) => {
            let n2 = (((n as f64) * GROWTH).ceil() as usize).max(n + 1);
            (n2 * ux, n2 * uy)
        }
        None => (((x as f64) * GROWTH).ceil() as usize, ((y as f64) * GROWTH).ceil() as usize),
    }
}

/// Grow the basis from `cfg`'s (x, y) by [`grown`] at the same ratio until
/// the extrapolated critical Mach number's estimated relative error meets
/// `modes.target` (or the next basis would pass [`MAX_MODES`]); without a
/// target, [`critical_mach_converged`] on the basis as given. Returns the
/// last attempt's result and report.
pub fn critical_mach_to_target(cfg: &Config) -> Result<(FlutterResult, FlutterConvergence)> {
    let Some(target) = cfg.modes.target else { return critical_mach_converged(cfg) };
    let periods = crate::discretization::sine::alignment::basis_periods(cfg);
    let mut c = cfg.clone();
    loop {
        let (r, conv) = critical_mach_converged(&c)?;
        let met = conv.extrapolation.is_some_and(|e| e.error <= target.relative_error * e.limit.abs());
        let (nx, ny) = grown(c.modes.x, c.modes.y, periods);
        if met || r.status != FlutterStatus::Flutter || nx * ny > MAX_MODES {
            return Ok((r, conv));
        }
        c.modes.x = nx;
        c.modes.y = ny;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_keep_the_ratio() {
        let plain = |x, y| levels(x, y, None).sizes;
        assert_eq!(plain(30, 12), vec![(10, 4), (15, 6), (25, 10), (30, 12)]);
        assert_eq!(plain(40, 16), vec![(10, 4), (20, 8), (30, 12), (40, 16)]);
        assert_eq!(plain(10, 1), vec![(3, 1), (5, 1), (8, 1), (10, 1)]);
    }

    #[test]
    fn levels_keep_the_patch_phase_when_they_can() {
        // The built-in plate's periods (6, 4): 48 x 16 is four units of 12 x 4.
        let l = levels(48, 16, Some((6, 4)));
        assert_eq!(l, Levels { sizes: vec![(12, 4), (24, 8), (36, 12), (48, 16)], aligned: true });
        // 96 x 32: eight units, levels at 2, 4, 6, 8.
        assert_eq!(levels(96, 32, Some((6, 4))).sizes, vec![(24, 8), (48, 16), (72, 24), (96, 32)]);
        // 40 x 16 is no whole number of aligned units: the plain levels, flagged.
        let l = levels(40, 16, Some((6, 4)));
        assert_eq!(l.sizes, levels(40, 16, None).sizes);
        assert!(!l.aligned);
        // Growth keeps whole units.
        assert_eq!(grown(48, 16, Some((6, 4))), (60, 20));
        assert_eq!(grown(40, 16, Some((6, 4))), (50, 20));
    }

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
