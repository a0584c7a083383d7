//! The first-crossing search behind the critical Mach number, written over
//! any spectrum-valued function of Ma so that it can be tested on
//! manufactured spectra (humps, near-degenerate branches).
//!
//! # Guarantees and their limits
//! 1. **Scan.** From `mach_min`, g(Ma) = max Re(lambda) is sampled with a
//!    step that adapts to how well the last two samples predicted the next
//!    (halved when the linear prediction of g misses by more than a quarter
//!    of the stability margin, doubled when it is within 5 %), never above
//!    `mach_step` (the first step) nor below `mach_step / 64`. When g rises, the step is also
//!    capped at 1.2 times the secant's predicted distance to g = 0: the scan
//!    lands just past a predicted crossing, so the bracket it finds is short.
//! 2. **Branch guard.** At every new sample each eigenvalue (upper half
//!    plane) is matched to its nearest neighbour at the two previous samples,
//!    and the parabola through its three real parts is checked on the
//!    interval just stepped over. A branch whose parabola reaches the
//!    instability threshold there (a hump: unstable and stable again between
//!    samples) makes the search sample the parabola's peak; an unstable peak
//!    brackets the crossing.
//! 3. **Local-maximum guard.** A local maximum of g over three samples that
//!    stands out of rounding is searched by golden section for an unstable
//!    peak (down to `mach_step / 200`).
//! 4. **Refinement.** The bracket [stable, unstable] is closed by the ITP
//!    method (Oliveira and Takahashi 2020): never more evaluations than
//!    bisection plus one, superlinear on smooth crossings.
//!
//! What can still be missed: an unstable excursion both narrower than the
//! local step and invisible in the three-sample parabola of every branch
//! (a branch that rises and falls entirely between two samples while staying
//! far below zero at them). Smaller `mach_step` shrinks that window.

use crate::error::Result;
use faer::c64;

/// Settings of one search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    /// Lowest Mach number searched.
    pub mach_min: f64,
    /// Highest Mach number searched.
    pub mach_max: f64,
    /// Largest scan step.
    pub mach_step: f64,
    /// Width of the final bracket.
    pub tolerance: f64,
    /// Re(lambda) above which a point counts as unstable (same units as the spectrum).
    pub threshold: f64,
}

/// Where the first crossing is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Unstable already at `mach_min`.
    BelowRange,
    /// Stable up to `mach_max`.
    NoneInRange,
    /// Stable at `lo`, unstable at `hi`, hi - lo <= tolerance.
    Crossing {
        /// Last stable Mach number.
        lo: f64,
        /// First unstable Mach number.
        hi: f64,
    },
}

/// The outcome and its cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchReport {
    /// Where the first crossing is.
    pub outcome: Outcome,
    /// Number of spectrum evaluations spent.
    pub evaluations: usize,
}

struct Sample {
    mach: f64,
    g: f64,
    upper: Vec<c64>,
}

struct Evaluator<F> {
    f: F,
    evaluations: usize,
    threshold: f64,
    stable_seen: Vec<f64>,
    memo: Vec<(f64, f64)>,
}

impl<F: FnMut(f64) -> Result<Vec<c64>>> Evaluator<F> {
    fn sample(&mut self, mach: f64) -> Result<Sample> {
        self.evaluations += 1;
        let spectrum = (self.f)(mach)?;
        let g = spectrum.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        self.memo.push((mach, g));
        if g <= self.threshold {
            self.stable_seen.push(mach);
        }
        let upper = spectrum.into_iter().filter(|z| z.im >= 0.0).collect();
        Ok(Sample { mach, g, upper })
    }
    /// g at `mach`, from an earlier sample when there is one.
    fn g_at(&mut self, mach: f64) -> Result<f64> {
        match self.memo.iter().find(|m| m.0 == mach) {
            Some(&(_, g)) => Ok(g),
            None => Ok(self.sample(mach)?.g),
        }
    }
    fn unstable(&self, s: &Sample) -> bool {
        s.g > self.threshold
    }
    fn last_stable_below(&self, mach: f64, floor: f64) -> f64 {
        self.stable_seen.iter().copied().filter(|&m| m < mach).fold(floor, f64::max)
    }
}

fn nearest(z: c64, set: &[c64]) -> Option<c64> {
    set.iter().copied().min_by(|a, b| (a - z).norm_sqr().total_cmp(&(b - z).norm_sqr()))
}

/// Peak of the parabola through (x0,y0), (x1,y1), (x2,y2) on [x1, x2].
fn parabola_peak(x: [f64; 3], y: [f64; 3]) -> (f64, f64) {
    let d01 = (y[1] - y[0]) / (x[1] - x[0]);
    let d12 = (y[2] - y[1]) / (x[2] - x[1]);
    let a = (d12 - d01) / (x[2] - x[0]);
    let b = d01 - a * (x[0] + x[1]);
    let eval = |t: f64| y[0] + (t - x[0]) * (d01 + a * (t - x[1]));
    let mut best = if y[1] > y[2] { (x[1], y[1]) } else { (x[2], y[2]) };
    if a < 0.0 {
        let v = -b / (2.0 * a);
        if v > x[1] && v < x[2] && eval(v) > best.1 {
            best = (v, eval(v));
        }
    }
    best
}

/// Find the first Ma in [mach_min, mach_max] where max Re of `spectrum(Ma)` exceeds the threshold.
pub fn first_crossing(spectrum: impl FnMut(f64) -> Result<Vec<c64>>, s: &SearchSettings) -> Result<SearchReport> {
    let mut ev =
        Evaluator { f: spectrum, evaluations: 0, threshold: s.threshold, stable_seen: Vec::new(), memo: Vec::new() };
    let first = ev.sample(s.mach_min)?;
    if ev.unstable(&first) {
        return Ok(SearchReport { outcome: Outcome::BelowRange, evaluations: ev.evaluations });
    }
    let h_min = s.mach_step / 64.0;
    let mut h = s.mach_step;
    let mut hist: Vec<Sample> = vec![first];
    let bracket = loop {
        let cur = &hist[hist.len() - 1];
        if cur.mach >= s.mach_max {
            return Ok(SearchReport { outcome: Outcome::NoneInRange, evaluations: ev.evaluations });
        }
        let mut step = h;
        let slope = if hist.len() >= 2 {
            let p = &hist[hist.len() - 2];
            Some((cur.g - p.g) / (cur.mach - p.mach))
        } else {
            None
        };
        if let Some(sl) = slope {
            if sl > 0.0 {
                step = step.min(1.2 * (s.threshold - cur.g) / sl).max(h_min);
            }
        }
        let next_m = (cur.mach + step).min(s.mach_max);
        let next = ev.sample(next_m)?;
        let cur = &hist[hist.len() - 1];
        if ev.unstable(&next) {
            break (cur.mach, next.mach);
        }
        // Step control from the prediction error of g.
        if let Some(sl) = slope {
            let predicted = cur.g + sl * (next.mach - cur.mach);
            let margin = (s.threshold - next.g).abs().max(f64::MIN_POSITIVE);
            let err = (next.g - predicted).abs();
            if err > 0.25 * margin {
                h = (h / 2.0).max(h_min);
            } else if err < 0.05 * margin {
                h = (2.0 * h).min(s.mach_step);
            }
        } else {
            h = (2.0 * h).min(s.mach_step);
        }
        if hist.len() >= 2 {
            let prev = &hist[hist.len() - 2];
            // Branch guard over [cur, next].
            let mut peak: Option<(f64, f64)> = None;
            for &z in &next.upper {
                let (Some(zc), Some(zp)) = (nearest(z, &cur.upper), nearest(z, &prev.upper)) else { continue };
                let (t, v) = parabola_peak([prev.mach, cur.mach, next.mach], [zp.re, zc.re, z.re]);
                if v > s.threshold && t < next.mach && peak.is_none_or(|p| v > p.1) {
                    peak = Some((t, v));
                }
            }
            if let Some((t, _)) = peak {
                let probe = ev.sample(t)?;
                if ev.unstable(&probe) {
                    let lo = ev.last_stable_below(t, s.mach_min);
                    break (lo, t);
                }
            }
            // Local-maximum guard around cur.
            if cur.g > prev.g + s.threshold && cur.g > next.g + s.threshold {
                if let Some(b) = hump(&mut ev, prev.mach, next.mach, s.mach_step / 200.0)? {
                    break b;
                }
            }
        }
        hist.push(next);
        if hist.len() > 3 {
            hist.remove(0);
        }
    };
    let (lo, hi) = refine(&mut ev, bracket, s)?;
    Ok(SearchReport { outcome: Outcome::Crossing { lo, hi }, evaluations: ev.evaluations })
}

fn hump<F: FnMut(f64) -> Result<Vec<c64>>>(
    ev: &mut Evaluator<F>,
    lo: f64,
    hi: f64,
    resolution: f64,
) -> Result<Option<(f64, f64)>> {
    let r = 0.618_033_988_749_895;
    let (mut a, mut b) = (lo, hi);
    let (mut x1, mut x2) = (b - r * (b - a), a + r * (b - a));
    let (mut s1, mut s2) = (ev.sample(x1)?, ev.sample(x2)?);
    loop {
        for s in [&s1, &s2] {
            if ev.unstable(s) {
                return Ok(Some((ev.last_stable_below(s.mach, lo), s.mach)));
            }
        }
        if b - a < resolution {
            return Ok(None);
        }
        if s1.g > s2.g {
            b = x2;
            x2 = x1;
            s2 = s1;
            x1 = b - r * (b - a);
            s1 = ev.sample(x1)?;
        } else {
            a = x1;
            x1 = x2;
            s1 = s2;
            x2 = a + r * (b - a);
            s2 = ev.sample(x2)?;
        }
    }
}

/// ITP refinement of a [stable, unstable] bracket to the tolerance.
fn refine<F: FnMut(f64) -> Result<Vec<c64>>>(
    ev: &mut Evaluator<F>,
    (mut a, mut b): (f64, f64),
    s: &SearchSettings,
) -> Result<(f64, f64)> {
    let eps = s.tolerance / 2.0;
    if b - a <= 2.0 * eps {
        return Ok((a, b));
    }
    let mut ya = ev.g_at(a)? - s.threshold;
    let mut yb = ev.g_at(b)? - s.threshold;
    let n_half = ((b - a) / (2.0 * eps)).log2().ceil().max(0.0) as i32;
    let n_max = n_half + 1;
    let k1 = 0.2 / (b - a);
    let mut j = 0;
    while b - a > 2.0 * eps {
        let x_half = 0.5 * (a + b);
        let r = eps * 2f64.powi(n_max - j) - 0.5 * (b - a);
        let delta = k1 * (b - a) * (b - a);
        let x_f = if yb > ya { (yb * a - ya * b) / (yb - ya) } else { x_half };
        let sigma = (x_half - x_f).signum();
        let x_t = if delta <= (x_half - x_f).abs() { x_f + sigma * delta } else { x_half };
        let x = if (x_t - x_half).abs() <= r { x_t } else { x_half - sigma * r };
        let y = ev.sample(x)?.g - s.threshold;
        if y > 0.0 {
            b = x;
            yb = y;
        } else {
            a = x;
            ya = y;
        }
        j += 1;
    }
    Ok((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> SearchSettings {
        SearchSettings { mach_min: 1.5, mach_max: 10.0, mach_step: 0.25, tolerance: 1e-6, threshold: 1e-9 }
    }

    /// A spectrum of two well-damped branches and one that crosses at `mc`.
    fn smooth(mc: f64) -> impl FnMut(f64) -> Result<Vec<c64>> {
        move |m| Ok(vec![c64::new(-3.0, 10.0), c64::new(-1.0 - 0.1 * m, 20.0), c64::new(0.8 * (m - mc), 15.0)])
    }

    #[test]
    fn smooth_crossing_found_to_tolerance_in_few_evaluations() {
        let r = first_crossing(smooth(4.321), &settings()).unwrap();
        let Outcome::Crossing { lo, hi } = r.outcome else { panic!("{r:?}") };
        // g crosses the threshold 1e-9 at 4.321 + 1e-9 / 0.8: the bracket holds it.
        let exact = 4.321 + 1e-9 / 0.8;
        assert!(hi - lo <= 1e-6 && lo <= exact + 1e-12 && hi >= exact - 1e-12, "{lo} {hi}");
        assert!(r.evaluations < 30, "{}", r.evaluations);
    }

    #[test]
    fn below_and_none() {
        assert_eq!(first_crossing(smooth(1.2), &settings()).unwrap().outcome, Outcome::BelowRange);
        assert_eq!(first_crossing(smooth(12.0), &settings()).unwrap().outcome, Outcome::NoneInRange);
    }

    fn hump_case(centre: f64, width: f64, step: f64) {
        // A branch unstable only where exp(-((m - centre)/width)^2) > 1/2,
        // then the main crossing at 6.
        let f = move |m: f64| {
            let hump = -0.5 + (-((m - centre) / width).powi(2)).exp();
            Ok(vec![c64::new(hump, 30.0), c64::new(0.5 * (m - 6.0), 12.0), c64::new(-2.0, 5.0)])
        };
        let r = first_crossing(f, &SearchSettings { mach_step: step, ..settings() }).unwrap();
        let Outcome::Crossing { lo, hi } = r.outcome else { panic!("{r:?}") };
        let edge = centre - width * (2f64.ln()).sqrt();
        assert!((lo - edge).abs() < 2e-6 && hi - lo <= 1e-6, "centre {centre} width {width}: {lo} vs {edge}");
    }

    #[test]
    fn a_hump_as_wide_as_the_step_is_found() {
        // Unstable over 0.83 step lengths, at several phases against the samples.
        for centre in [2.93, 3.0, 3.07, 3.111, 3.2] {
            hump_case(centre, 0.25, 0.25);
        }
    }

    #[test]
    fn a_narrow_hump_needs_a_finer_step_and_is_then_found() {
        // Unstable over 0.083 in Ma: found with mach_step = 0.05.
        for centre in [2.93, 3.0, 3.07, 3.111] {
            hump_case(centre, 0.05, 0.05);
        }
    }

    #[test]
    fn near_degenerate_branches_do_not_confuse_the_guard() {
        // Two branches whose frequencies nearly coincide (10 and 10 + 1e-6),
        // one crossing at 5; the match by nearest neighbour may swap them.
        let f = |m: f64| Ok(vec![c64::new(-0.2 - 0.01 * m, 10.0), c64::new(0.3 * (m - 5.0), 10.0 + 1e-6)]);
        let r = first_crossing(f, &settings()).unwrap();
        let Outcome::Crossing { lo, hi } = r.outcome else { panic!("{r:?}") };
        assert!((lo - 5.0).abs() < 1e-6 && (hi - 5.0).abs() < 1e-6);
    }

    #[test]
    fn neutral_then_sqrt_growth_like_the_undamped_problem() {
        // Re = 0 (plus rounding) below 3.7, sqrt growth after: the classical
        // coalescence flutter without aerodynamic damping.
        let f = |m: f64| {
            let re = if m > 3.7 { (m - 3.7).sqrt() } else { 1e-14 * (m * 1e3).sin() };
            Ok(vec![c64::new(re, 8.0), c64::new(-re.max(0.0), 8.0)])
        };
        let r = first_crossing(f, &settings()).unwrap();
        let Outcome::Crossing { lo, hi } = r.outcome else { panic!("{r:?}") };
        assert!(lo <= 3.7 + 1e-6 && hi >= 3.7 && hi - lo <= 1e-6, "{lo} {hi}");
    }
}
