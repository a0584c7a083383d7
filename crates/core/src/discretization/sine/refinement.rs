//! The refinement sequence of the sine basis: levels at the requested x:y
//! ratio, whole numbers of the patch edges' phase periods where the basis
//! holds enough of them ([`crate::discretization::sine::alignment`]).

use crate::discretization::sine::alignment::{gcd, lcm};

/// Scale factors of the basis levels, relative to the requested (x, y).
pub const LEVELS: [f64; 4] = [0.25, 0.5, 0.75, 1.0];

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

/// Growth factor of the basis between attempts of
/// [`critical_mach_to_target`](crate::studies::convergence::critical_mach_to_target).
pub const GROWTH: f64 = 1.25;

/// The next basis of
/// [`critical_mach_to_target`](crate::studies::convergence::critical_mach_to_target):
/// at least [`GROWTH`] times (x, y), a whole number of aligned units when (x, y) is one.
pub fn grown(x: usize, y: usize, periods: Option<(usize, usize)>) -> (usize, usize) {
    match aligned_unit(x, y, periods) {
        Some(((ux, uy), n)) => {
            let n2 = (((n as f64) * GROWTH).ceil() as usize).max(n + 1);
            (n2 * ux, n2 * uy)
        }
        None => (((x as f64) * GROWTH).ceil() as usize, ((y as f64) * GROWTH).ceil() as usize),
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
}
