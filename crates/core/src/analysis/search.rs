//! The first-crossing search behind the critical Mach number, written over
//! any spectrum-valued function of Ma so that it can be tested on
//! manufactured spectra (humps, near-degenerate branches).
//!
//! Each spectrum evaluation gives the eigenvalues lambda_k (Im >= 0) and,
//! when the caller can compute them, their sensitivities dlambda_k/dMa
//! ([`first_crossing_with_slopes`]; [`crate::system::blocks::Blocks::eigenvalues_with_slopes`]
//! computes them by first-order perturbation). Without them
//! ([`first_crossing`]) a branch's slope at a sample is the derivative of the
//! parabola through its values at that sample and its two neighbours (one
//! neighbour: the secant), so the guarantees below hold with those slopes.
//! Branches are matched between neighbouring samples by nearest neighbour
//! to the first-order prediction lambda + (dlambda/dMa) dMa.
//!
//! # What the search does
//! 1. **Scan with a predicted step.** From `mach_min` the step is the
//!    smallest Delta with r_k + s_k Delta + c_k Delta^2 / 2 = threshold over
//!    the branches k (r_k = Re lambda_k, s_k its slope, c_k the change of
//!    s_k over the last step divided by that step; only the roots with
//!    Delta > 0), times [`SearchTuning::overshoot`], so that the scan lands
//!    just past a predicted crossing. It is capped by `mach_step` and by a
//!    cap halved when the first-order prediction of g = max Re lambda misses
//!    the new sample by more than [`SearchTuning::halve_cap_above`] of its
//!    distance to the threshold (doubled again, up to `mach_step`, when
//!    within [`SearchTuning::double_cap_below`]); it is never below
//!    `mach_step` / [`SearchTuning::min_step_divisor`].
//! 2. **Hermite model between samples.** On every interval between two
//!    neighbouring samples each branch's Re lambda is modelled by the cubic
//!    Hermite interpolant of its two values and two slopes. When that cubic
//!    has an interior maximum above `threshold - b (peak - max(end values))`,
//!    b = [`SearchTuning::bulge_margin`] (a predicted hump, or one within
//!    that fraction of its own height of the threshold) the search samples
//!    the peak (at most [`SearchTuning::max_probes`] per interval); an
//!    unstable peak brackets the crossing, a stable one splits the interval
//!    and both halves are modelled again (down to the resolution `mach_step`
//!    / [`SearchTuning::resolution_divisor`]). Without exact slopes an
//!    interval is modelled again once the sample after it gives its right
//!    end a central slope, and a local maximum of g over three samples that
//!    stands out of rounding is also searched by golden section (down to the
//!    same resolution).
//! 3. **Refinement.** The bracket [stable, unstable] is closed by a
//!    safeguarded Newton iteration on Re lambda - threshold of the branch
//!    that is unstable at the bracket's unstable end, started from the end
//!    nearer the threshold, each Newton point moved past the predicted root
//!    by [`SearchTuning::newton_overshoot`] `tolerance` so that the next
//!    sample lands on the other side; bisection when Newton leaves the
//!    bracket or two steps have not shrunk it to
//!    [`SearchTuning::stall_ratio`] of its width. Every sample keeps the
//!    bracket [stable, unstable].
//!
//! The numbers of these rules are [`SearchTuning`]'s, documented there
//! once; [`SearchTuning::default`] is the search every analysis runs.
//!
//! # Guarantees and their limits
//! - The bracket returned always holds a change from stable to unstable
//!   (g <= threshold at `lo`, g > threshold at `hi`, hi - lo <= `tolerance`),
//!   and no sample below `lo` was unstable.
//! - No two scan samples are more than `mach_step` apart, and every interval
//!   between neighbouring samples has had each branch's Hermite cubic
//!   checked. A hump of one branch is therefore found whenever its Re lambda
//!   on the interval it lies in is a cubic polynomial (the model is then
//!   exact), and more generally whenever the model's error, at most
//!   h^4 max|d^4 Re lambda / dMa^4| / 384 on an interval of length h, is
//!   below the margin the probe rule leaves (the excess of the predicted peak
//!   over the threshold, plus a quarter of the predicted bulge).
//! - In terms of the sensitivities seen: on an interval of length h where a
//!   branch has values r_0, r_1 below the threshold and slopes s_0, s_1, the
//!   Hermite cubic's value at the midpoint is (r_0 + r_1) / 2 + h (s_0 - s_1) / 8,
//!   so a hump is always probed when (r_0 + r_1) / 2 + h (s_0 - s_1) / 8
//!   exceeds the threshold (and, at its interior maximum, whenever it comes
//!   within a quarter of its bulge of it). It can be missed only if it rises
//!   and falls between two samples by more than the cubic built from the
//!   sensitivities seen there predicts: with |d^4 Re lambda / dMa^4| <= D on
//!   the interval, only when the threshold exceeds that cubic's maximum by at
//!   most h^4 D / 384 (h <= `mach_step`); for a Gaussian hump of height H
//!   and width w, D ~ 12 H / w^4, so it is found whenever
//!   w > h (H / (32 (threshold - cubic max)))^(1/4). On the
//!   manufactured Gaussian humps of the tests, a hump unstable over two
//!   thirds of `mach_step` is found at every phase against the samples, with
//!   exact or with neighbour slopes (the default tuning). Smaller
//!   `mach_step` shrinks the window.
//! - Neighbour slopes (no perturbation) make the right end of the newest
//!   interval one-sided until the next sample: that interval's model is
//!   the parabola through the last three samples, and it is modelled again
//!   with central slopes one sample later.
//! - Two crossings closer than the tolerance are not told apart.

use crate::error::Result;
use faer::c64;

/// Relative threshold on max Re(lambda) / omega_1 above which a point is
/// unstable (the flutter search's and the spillover check's).
pub const INSTABILITY_THRESHOLD: f64 = 1e-9;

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
    /// The numbers of the search's rules ([`SearchTuning::default`]).
    pub tuning: SearchTuning,
}

/// The tuning numbers of the first-crossing search (module docs: where
/// each rule uses them). [`SearchTuning::default`] is the search of every
/// analysis; its values are those the search's tests (this module's, and
/// the manufactured humps and spectra of `tests/search_cost.rs`) were
/// written against. A change of any of them changes every critical Mach
/// number in its last digits (and the eigen-solve counts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchTuning {
    /// The predicted scan step is this times the smallest positive root of
    /// the branches' quadratic prediction, so that the scan lands just past
    /// a predicted crossing (default 1.1).
    pub overshoot: f64,
    /// The smallest scan step is `mach_step` / this (default 64).
    pub min_step_divisor: f64,
    /// The Hermite guard and the golden-section hump search stop below a
    /// width of `mach_step` / this (default 200).
    pub resolution_divisor: f64,
    /// The step cap is halved when the first-order prediction of g misses
    /// the new sample by more than this fraction of its distance to the
    /// threshold (default 0.25).
    pub halve_cap_above: f64,
    /// The step cap is doubled again (up to `mach_step`) when the miss is
    /// below this fraction of that distance (default 0.05).
    pub double_cap_below: f64,
    /// A branch's Hermite peak is sampled when it comes within this fraction
    /// of its bulge (peak minus the larger end value) of the threshold
    /// (default 0.25).
    pub bulge_margin: f64,
    /// Most peaks sampled per scan interval by the Hermite guard (default 32).
    pub max_probes: usize,
    /// Each Newton point is moved past the predicted root by this times the
    /// tolerance, so that the next sample lands on the other side (default 0.4).
    pub newton_overshoot: f64,
    /// The refinement bisects when the bracket, two steps on, is wider than
    /// this fraction of its width then (default 0.5: two steps must halve it).
    pub stall_ratio: f64,
}

impl Default for SearchTuning {
    fn default() -> SearchTuning {
        SearchTuning {
            overshoot: 1.1,
            min_step_divisor: 64.0,
            resolution_divisor: 200.0,
            halve_cap_above: 0.25,
            double_cap_below: 0.05,
            bulge_margin: 0.25,
            max_probes: 32,
            newton_overshoot: 0.4,
            stall_ratio: 0.5,
        }
    }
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

/// One eigenvalue of a spectrum evaluation: lambda (Im >= 0) and, when
/// known, its derivative dlambda/dMa.
pub type Eigen = (c64, Option<c64>);

struct Sample {
    mach: f64,
    g: f64,
    values: Vec<c64>,
    slopes: Vec<Option<c64>>,
}

/// The exact slope dlambda/dMa of the eigenvalue lambda at Ma, on request.
type SlopeOf<'a> = Box<dyn FnMut(f64, c64) -> Option<c64> + 'a>;

/// Partner maps between pairs of samples, by (from, to).
type PartnerMaps = std::collections::HashMap<(usize, usize), std::rc::Rc<Vec<usize>>>;

struct Evaluator<'a, F> {
    f: F,
    /// Exact slopes of single eigenvalues, for the refinement (when given).
    slope_of: Option<SlopeOf<'a>>,
    evaluations: usize,
    threshold: f64,
    /// Every sample taken, in the order taken.
    samples: Vec<Sample>,
    /// Partner maps already computed: (i, j) -> the branch of sample j of
    /// each branch of sample i.
    partners: std::cell::RefCell<PartnerMaps>,
}

impl<F: FnMut(f64) -> Result<Vec<Eigen>>> Evaluator<'_, F> {
    /// Index of the sample at `mach` (evaluated now unless it exists).
    fn sample(&mut self, mach: f64) -> Result<usize> {
        if let Some(i) = self.samples.iter().position(|s| s.mach == mach) {
            return Ok(i);
        }
        self.evaluations += 1;
        let spectrum = (self.f)(mach)?;
        let g = spectrum.iter().map(|z| z.0.re).fold(f64::NEG_INFINITY, f64::max);
        let (values, slopes) = spectrum.into_iter().filter(|z| z.0.im >= 0.0).unzip();
        self.samples.push(Sample { mach, g, values, slopes });
        Ok(self.samples.len() - 1)
    }
    fn mach(&self, i: usize) -> f64 {
        self.samples[i].mach
    }
    fn unstable(&self, i: usize) -> bool {
        self.samples[i].g > self.threshold
    }
    fn exact(&self, i: usize) -> bool {
        self.samples[i].slopes.iter().all(Option::is_some)
    }
    fn last_stable_below(&self, mach: f64, floor: f64) -> f64 {
        self.samples.iter().filter(|s| s.mach < mach && s.g <= self.threshold).map(|s| s.mach).fold(floor, f64::max)
    }
    /// Nearest samples below and above sample `i`.
    fn neighbours(&self, i: usize) -> (Option<usize>, Option<usize>) {
        let m = self.mach(i);
        let (mut lo, mut hi): (Option<usize>, Option<usize>) = (None, None);
        for (j, s) in self.samples.iter().enumerate() {
            if s.mach < m && lo.is_none_or(|l| s.mach > self.mach(l)) {
                lo = Some(j);
            }
            if s.mach > m && hi.is_none_or(|h| s.mach < self.mach(h)) {
                hi = Some(j);
            }
        }
        (lo, hi)
    }
    /// The branch of sample `j` that continues branch `k` of sample `i`:
    /// nearest to its first-order prediction (the value itself without a slope).
    fn partner(&self, i: usize, k: usize, j: usize) -> Option<usize> {
        self.partner_map(i, j).get(k).copied()
    }
    /// [`Self::partner`] of every branch of sample `i` (computed once per pair).
    fn partner_map(&self, i: usize, j: usize) -> std::rc::Rc<Vec<usize>> {
        if let Some(m) = self.partners.borrow().get(&(i, j)) {
            return m.clone();
        }
        let (si, sj) = (&self.samples[i], &self.samples[j]);
        let h = sj.mach - si.mach;
        let map: Vec<usize> = (0..si.values.len())
            .filter_map(|k| {
                let pred = si.values[k] + si.slopes[k].unwrap_or_default() * h;
                (0..sj.values.len())
                    .min_by(|&a, &b| (sj.values[a] - pred).norm_sqr().total_cmp(&(sj.values[b] - pred).norm_sqr()))
            })
            .collect();
        let map = std::rc::Rc::new(map);
        self.partners.borrow_mut().insert((i, j), map.clone());
        map
    }
    /// Set the exact slope of branch `k` of sample `i` (and forget the
    /// partner maps that used its previous prediction).
    fn set_slope(&mut self, i: usize, k: usize, d: Option<c64>) {
        self.samples[i].slopes[k] = d;
        self.partners.borrow_mut().retain(|key, _| key.0 != i);
    }
    /// d Re(lambda)/dMa of branch `k` at sample `i`: exact when given, else
    /// the derivative of the parabola through the branch at `i` and its
    /// neighbours (secant with one neighbour, 0 with none).
    fn slope(&self, i: usize, k: usize) -> f64 {
        if let Some(d) = self.samples[i].slopes[k] {
            return d.re;
        }
        let x1 = self.mach(i);
        let y1 = self.samples[i].values[k].re;
        let at = |j: usize| self.partner(i, k, j).map(|p| (self.mach(j), self.samples[j].values[p].re));
        match self.neighbours(i) {
            (Some(l), Some(r)) => match (at(l), at(r)) {
                (Some((x0, y0)), Some((x2, y2))) => {
                    let (d01, d12) = ((y1 - y0) / (x1 - x0), (y2 - y1) / (x2 - x1));
                    // Derivative at x1 of the parabola through the three points.
                    (d01 * (x2 - x1) + d12 * (x1 - x0)) / (x2 - x0)
                }
                _ => 0.0,
            },
            (Some(j), None) | (None, Some(j)) => at(j).map_or(0.0, |(x0, y0)| (y1 - y0) / (x1 - x0)),
            (None, None) => 0.0,
        }
    }
}

/// Interior maximum (t, p(t)) on (x0, x1) of the cubic Hermite interpolant of
/// values y0, y1 and slopes d0, d1, when it exceeds both end values.
pub fn hermite_peak(x0: f64, x1: f64, y0: f64, y1: f64, d0: f64, d1: f64) -> Option<(f64, f64)> {
    let h = x1 - x0;
    let dy = y1 - y0;
    // p(s) = y0 + a s + b s^2 + c s^3 on s in [0, 1].
    let (a, b, c) = (h * d0, 3.0 * dy - 2.0 * h * d0 - h * d1, h * d0 + h * d1 - 2.0 * dy);
    let p = |s: f64| y0 + s * (a + s * (b + s * c));
    // p'(s) = a + 2 b s + 3 c s^2.
    let mut roots = Vec::with_capacity(2);
    if c.abs() <= 1e-14 * (a.abs() + b.abs()) {
        if b != 0.0 {
            roots.push(-a / (2.0 * b));
        }
    } else {
        let disc = b * b - 3.0 * a * c;
        if disc >= 0.0 {
            let q = -(b + b.signum() * disc.sqrt());
            roots.push(q / (3.0 * c));
            if q != 0.0 {
                roots.push(a / q);
            }
        }
    }
    let top = y0.max(y1);
    roots
        .into_iter()
        .filter(|s| *s > 0.0 && *s < 1.0 && p(*s) > top)
        .map(|s| (x0 + s * h, p(s)))
        .max_by(|u, v| u.1.total_cmp(&v.1))
}

/// Find the first Ma in [mach_min, mach_max] where max Re of `spectrum(Ma)`
/// exceeds the threshold, the slopes of the branches estimated from
/// neighbouring samples (see the module docs).
pub fn first_crossing(mut spectrum: impl FnMut(f64) -> Result<Vec<c64>>, s: &SearchSettings) -> Result<SearchReport> {
    first_crossing_with_slopes(|m| Ok(spectrum(m)?.into_iter().map(|z| (z, None)).collect()), s)
}

/// Find the first Ma in [mach_min, mach_max] where max Re of the
/// eigenvalues `spectrum(Ma)` exceeds the threshold; `spectrum` gives each
/// eigenvalue with its dlambda/dMa when it can (see the module docs).
pub fn first_crossing_with_slopes(
    spectrum: impl FnMut(f64) -> Result<Vec<Eigen>>,
    s: &SearchSettings,
) -> Result<SearchReport> {
    search(
        Evaluator {
            f: spectrum,
            slope_of: None,
            evaluations: 0,
            threshold: s.threshold,
            samples: Vec::new(),
            partners: Default::default(),
        },
        s,
    )
}

/// [`first_crossing`] (slopes from neighbouring samples in the scan) with
/// the exact slope `slope_of(Ma, lambda)` = dlambda/dMa of the crossing
/// branch in the Newton refinement: one slope per refinement sample
/// instead of all of them at every sample.
pub fn first_crossing_newton<'a>(
    mut spectrum: impl FnMut(f64) -> Result<Vec<c64>>,
    slope_of: impl FnMut(f64, c64) -> Option<c64> + 'a,
    s: &SearchSettings,
) -> Result<SearchReport> {
    let f = move |m| Ok(spectrum(m)?.into_iter().map(|z| (z, None)).collect());
    let slope_of: SlopeOf<'a> = Box::new(slope_of);
    search(
        Evaluator {
            f,
            slope_of: Some(slope_of),
            evaluations: 0,
            threshold: s.threshold,
            samples: Vec::new(),
            partners: Default::default(),
        },
        s,
    )
}

fn search<F: FnMut(f64) -> Result<Vec<Eigen>>>(mut ev: Evaluator<'_, F>, s: &SearchSettings) -> Result<SearchReport> {
    let first = ev.sample(s.mach_min)?;
    if ev.unstable(first) {
        return Ok(SearchReport { outcome: Outcome::BelowRange, evaluations: ev.evaluations });
    }
    let tune = &s.tuning;
    let h_min = s.mach_step / tune.min_step_divisor;
    let resolution = s.mach_step / tune.resolution_divisor;
    let mut cap = s.mach_step;
    // The scan's last three samples, oldest first.
    let mut hist: Vec<usize> = vec![first];
    let bracket = 'scan: loop {
        let cur = hist[hist.len() - 1];
        let mc = ev.mach(cur);
        if mc >= s.mach_max {
            return Ok(SearchReport { outcome: Outcome::NoneInRange, evaluations: ev.evaluations });
        }
        let step = predicted_step(&ev, &hist, s).min(cap).max(h_min);
        let next = ev.sample((mc + step).min(s.mach_max))?;
        if ev.unstable(next) {
            break (mc, ev.mach(next));
        }
        let mn = ev.mach(next);
        // Step cap from the first-order prediction error of g.
        if hist.len() >= 2 || ev.exact(cur) {
            let sc = &ev.samples[cur];
            let predicted = (0..sc.values.len())
                .map(|k| sc.values[k].re + ev.slope(cur, k) * (mn - mc))
                .fold(f64::NEG_INFINITY, f64::max);
            let g = ev.samples[next].g;
            let margin = (s.threshold - g).abs().max(f64::MIN_POSITIVE);
            let err = (g - predicted).abs();
            if err > tune.halve_cap_above * margin {
                cap = (cap / 2.0).max(h_min);
            } else if err < tune.double_cap_below * margin {
                cap = (2.0 * cap).min(s.mach_step);
            }
        }
        // Hermite model of the interval just stepped over and, without exact
        // slopes, of the one before it (its right end now has a central slope).
        let mut intervals = vec![(cur, next)];
        if hist.len() >= 2 && !ev.exact(cur) {
            intervals.push((hist[hist.len() - 2], cur));
        }
        for (a, b) in intervals {
            if let Some(br) = guard(&mut ev, a, b, resolution, s)? {
                break 'scan br;
            }
        }
        if hist.len() >= 2 && !ev.exact(cur) {
            // Local-maximum guard around cur.
            let prev = hist[hist.len() - 2];
            let (gp, gc, gn) = (ev.samples[prev].g, ev.samples[cur].g, ev.samples[next].g);
            if gc > gp + s.threshold && gc > gn + s.threshold {
                let mp = ev.mach(prev);
                if let Some(b) = hump(&mut ev, mp, mn, resolution)? {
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

/// The scan step predicted from the newest sample: [`SearchTuning::overshoot`] times the smallest
/// positive root of r + s Delta + c Delta^2 / 2 = threshold over the branches.
fn predicted_step<F: FnMut(f64) -> Result<Vec<Eigen>>>(
    ev: &Evaluator<'_, F>,
    hist: &[usize],
    s: &SearchSettings,
) -> f64 {
    let cur = hist[hist.len() - 1];
    let prev = (hist.len() >= 2).then(|| hist[hist.len() - 2]);
    let sc = &ev.samples[cur];
    let mut best = f64::INFINITY;
    for k in 0..sc.values.len() {
        let r = sc.values[k].re - s.threshold;
        let d = ev.slope(cur, k);
        let c = match prev {
            Some(p) => ev.partner(cur, k, p).map_or(0.0, |j| (d - ev.slope(p, j)) / (sc.mach - ev.mach(p))),
            None => 0.0,
        };
        // Smallest Delta > 0 with r + d Delta + c Delta^2 / 2 = 0 (r < 0).
        let t = if c.abs() < 1e-12 * (d.abs() + 1e-300) {
            if d > 0.0 {
                -r / d
            } else {
                f64::INFINITY
            }
        } else {
            let (qa, qb, qc) = (0.5 * c, d, r);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                f64::INFINITY
            } else {
                let sq = disc.sqrt();
                [(-qb + sq) / (2.0 * qa), (-qb - sq) / (2.0 * qa)]
                    .into_iter()
                    .filter(|t| *t > 0.0)
                    .fold(f64::INFINITY, f64::min)
            }
        };
        best = best.min(t);
    }
    s.tuning.overshoot * best
}

/// Check the interval between samples `a` and `b` (neighbours, a below b)
/// for a predicted hump of any branch (Hermite model), sampling predicted
/// peaks and splitting the interval; the bracket of a crossing found.
fn guard<F: FnMut(f64) -> Result<Vec<Eigen>>>(
    ev: &mut Evaluator<'_, F>,
    a: usize,
    b: usize,
    resolution: f64,
    s: &SearchSettings,
) -> Result<Option<(f64, f64)>> {
    let mut work = vec![(a, b)];
    let mut probes = 0;
    while let Some((a, b)) = work.pop() {
        let (xa, xb) = (ev.mach(a), ev.mach(b));
        if xb - xa < resolution || probes >= s.tuning.max_probes {
            continue;
        }
        let mut peak: Option<(f64, f64)> = None;
        for k in 0..ev.samples[b].values.len() {
            let Some(j) = ev.partner(b, k, a) else { continue };
            let (ya, yb) = (ev.samples[a].values[j].re, ev.samples[b].values[k].re);
            let (da, db) = (ev.slope(a, j), ev.slope(b, k));
            if let Some((t, v)) = hermite_peak(xa, xb, ya, yb, da, db) {
                let bulge = v - ya.max(yb);
                if v > s.threshold - s.tuning.bulge_margin * bulge && peak.is_none_or(|p| v > p.1) {
                    peak = Some((t, v));
                }
            }
        }
        let Some((t, _)) = peak else { continue };
        probes += 1;
        let p = ev.sample(t)?;
        if ev.unstable(p) {
            return Ok(Some((ev.last_stable_below(t, s.mach_min), t)));
        }
        work.push((p, b));
        work.push((a, p));
    }
    Ok(None)
}

fn hump<F: FnMut(f64) -> Result<Vec<Eigen>>>(
    ev: &mut Evaluator<'_, F>,
    lo: f64,
    hi: f64,
    resolution: f64,
) -> Result<Option<(f64, f64)>> {
    let r = 0.618_033_988_749_895;
    let (mut a, mut b) = (lo, hi);
    let (mut x1, mut x2) = (b - r * (b - a), a + r * (b - a));
    let (mut s1, mut s2) = (ev.sample(x1)?, ev.sample(x2)?);
    loop {
        for i in [s1, s2] {
            if ev.unstable(i) {
                return Ok(Some((ev.last_stable_below(ev.mach(i), lo), ev.mach(i))));
            }
        }
        if b - a < resolution {
            return Ok(None);
        }
        if ev.samples[s1].g > ev.samples[s2].g {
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

/// Safeguarded Newton refinement of a [stable, unstable] bracket to the
/// tolerance (see the module docs).
fn refine<F: FnMut(f64) -> Result<Vec<Eigen>>>(
    ev: &mut Evaluator<'_, F>,
    (a, b): (f64, f64),
    s: &SearchSettings,
) -> Result<(f64, f64)> {
    let (mut ia, mut ib) = (ev.sample(a)?, ev.sample(b)?);
    let mut widths: Vec<f64> = Vec::new();
    while ev.mach(ib) - ev.mach(ia) > s.tolerance {
        let (a, b) = (ev.mach(ia), ev.mach(ib));
        widths.push(b - a);
        // The branch unstable at b (the largest real part) and its partner at a.
        let sb = &ev.samples[ib];
        let kb = (0..sb.values.len()).max_by(|&x, &y| sb.values[x].re.total_cmp(&sb.values[y].re));
        let ends = kb.and_then(|kb| Some((kb, ev.partner(ib, kb, ia)?)));
        let newton = ends.and_then(|(kb, ka)| {
            let (ra, rb) = (ev.samples[ia].values[ka].re - s.threshold, ev.samples[ib].values[kb].re - s.threshold);
            let (i0, k0) = if rb.abs() <= ra.abs() { (ib, kb) } else { (ia, ka) };
            let (x0, r0) = if i0 == ib { (b, rb) } else { (a, ra) };
            if ev.samples[i0].slopes[k0].is_none() {
                let (m0, z0) = (ev.mach(i0), ev.samples[i0].values[k0]);
                if let Some(f) = ev.slope_of.as_mut() {
                    let d = f(m0, z0);
                    ev.set_slope(i0, k0, d);
                }
            }
            let d0 = ev.slope(i0, k0);
            let step = -r0 / d0;
            let x = x0 + step + s.tuning.newton_overshoot * s.tolerance * step.signum();
            (step.is_finite() && x > a && x < b).then_some(x)
        });
        // Bisection when Newton leaves the bracket or the last two steps did not halve it.
        let stalled = widths.len() >= 3 && widths[widths.len() - 1] > s.tuning.stall_ratio * widths[widths.len() - 3];
        let x = match newton {
            Some(x) if !stalled => x,
            _ => 0.5 * (a + b),
        };
        if stalled {
            widths.clear();
        }
        let i = ev.sample(x)?;
        if ev.unstable(i) {
            ib = i;
        } else {
            ia = i;
        }
    }
    Ok((ev.mach(ia), ev.mach(ib)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> SearchSettings {
        SearchSettings {
            mach_min: 1.5,
            mach_max: 10.0,
            mach_step: 0.25,
            tolerance: 1e-6,
            threshold: 1e-9,
            tuning: SearchTuning::default(),
        }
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

    #[test]
    fn the_hermite_model_is_exact_on_cubics() {
        // y = 1 - (x - 0.4)^2 on [0, 1]: peak (0.4, 1).
        let (t, v) = hermite_peak(0.0, 1.0, 0.84, 0.64, 0.8, -1.2).unwrap();
        assert!((t - 0.4).abs() < 1e-14 && (v - 1.0).abs() < 1e-14, "{t} {v}");
        // y = x^3 - x on [-1, 1]: interior maximum at -1/sqrt 3.
        let (t, v) = hermite_peak(-1.0, 1.0, 0.0, 0.0, 2.0, 2.0).unwrap();
        let x = -1.0 / 3f64.sqrt();
        assert!((t - x).abs() < 1e-12 && (v - (x * x * x - x)).abs() < 1e-12, "{t} {v}");
        // Monotone: no interior peak.
        assert!(hermite_peak(0.0, 1.0, 0.0, 1.0, 1.0, 1.0).is_none());
    }

    /// A hump of width `width` at `centre` (unstable where
    /// exp(-((m - centre)/width)^2) > 1/2), then the main crossing at 6;
    /// with the exact slopes of every branch when `slopes`.
    fn narrow_hump(centre: f64, width: f64, step: f64, slopes: bool) -> usize {
        let f = move |m: f64| {
            let u = (m - centre) / width;
            let e = (-u * u).exp();
            let v = vec![
                (c64::new(-0.5 + e, 30.0), Some(c64::new(-2.0 * u / width * e, 0.0))),
                (c64::new(0.5 * (m - 6.0), 12.0), Some(c64::new(0.5, 0.0))),
                (c64::new(-2.0, 5.0), Some(c64::new(0.0, 0.0))),
            ];
            Ok(if slopes { v } else { v.into_iter().map(|z| (z.0, None)).collect() })
        };
        let r = first_crossing_with_slopes(f, &SearchSettings { mach_step: step, ..settings() }).unwrap();
        let Outcome::Crossing { lo, hi } = r.outcome else { panic!("{r:?}") };
        let edge = centre - width * (2f64.ln()).sqrt();
        assert!((lo - edge).abs() < 2e-6 && hi - lo <= 1e-6, "centre {centre} width {width}: {lo} vs {edge}");
        r.evaluations
    }

    #[test]
    fn a_hump_narrower_than_the_step_is_found_with_exact_or_neighbour_slopes() {
        // Unstable over 0.17 in Ma (two thirds of the step), at many phases
        // against the samples: the slopes at the samples around it predict it.
        for slopes in [true, false] {
            for k in 0..25 {
                narrow_hump(2.9 + 0.013 * k as f64, 0.1, 0.25, slopes);
            }
            for centre in [2.93, 3.0, 3.07, 3.111, 3.2] {
                narrow_hump(centre, 0.25, 0.25, slopes);
            }
        }
    }

    #[test]
    fn newton_closes_a_smooth_bracket_in_a_few_evaluations() {
        // Linear crossing branch with its slope: the scan lands just past the
        // predicted crossing and Newton needs two points to straddle it.
        let mc = 4.321;
        let f = move |m: f64| {
            Ok(vec![
                (c64::new(-3.0, 10.0), Some(c64::new(0.0, 0.0))),
                (c64::new(0.8 * (m - mc), 15.0), Some(c64::new(0.8, 0.0))),
            ])
        };
        let r = first_crossing_with_slopes(f, &settings()).unwrap();
        let Outcome::Crossing { lo, hi } = r.outcome else { panic!("{r:?}") };
        let exact = mc + 1e-9 / 0.8;
        assert!(hi - lo <= 1e-6 && lo <= exact && hi >= exact, "{lo} {hi}");
        // 12 scan steps of 0.25 to 4.25, one predicted step past 4.321, <= 3 refinement points.
        assert!(r.evaluations <= 17, "{}", r.evaluations);
    }

    #[test]
    fn the_step_follows_the_predicted_crossing_of_a_curving_branch() {
        // Re = 0.05 (m - 1.5)^2 - 1: crossing at 1.5 + sqrt(20) = 5.972; the
        // quadratic prediction from each sample's slope and its change lands
        // just past it, so the bracket handed to Newton is short.
        let mc = 1.5 + 20f64.sqrt();
        let f = move |m: f64| {
            let u = m - 1.5;
            Ok(vec![(c64::new(0.05 * u * u - 1.0, 7.0), Some(c64::new(0.1 * u, 0.0)))])
        };
        let r = first_crossing_with_slopes(f, &settings()).unwrap();
        let Outcome::Crossing { lo, hi } = r.outcome else { panic!("{r:?}") };
        assert!(lo <= mc && hi >= mc - 1e-6 && hi - lo <= 1e-6, "{lo} {hi} {mc}");
        assert!(r.evaluations <= 24, "{}", r.evaluations);
    }

    #[test]
    fn the_tuning_is_what_the_search_runs_on() {
        // The Newton overshoot sets where each refinement point lands past
        // its predicted root: a larger one takes the same bracket in a
        // different number of evaluations.
        let base = first_crossing(smooth(4.321), &settings()).unwrap();
        let wide =
            SearchSettings { tuning: SearchTuning { newton_overshoot: 20.0, ..SearchTuning::default() }, ..settings() };
        let other = first_crossing(smooth(4.321), &wide).unwrap();
        let (Outcome::Crossing { lo, hi }, Outcome::Crossing { lo: l2, hi: h2 }) = (base.outcome, other.outcome) else {
            panic!("{base:?} {other:?}")
        };
        assert!(hi - lo <= 1e-6 && h2 - l2 <= 1e-6 && (lo - l2).abs() <= 1e-6, "{lo} {hi} {l2} {h2}");
        assert_ne!((lo, hi, base.evaluations), (l2, h2, other.evaluations));
    }
}
