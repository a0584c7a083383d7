//! The critical point of a whole discretization (its matrices dense or
//! sparse, [`crate::linalg::op::Op`]), from that of its modal reduction.
//!
//! The flutter search runs on the lowest k structural modes (a 2k-state
//! system). That reduction truncates, and not monotonically: on the
//! built-in case's default spline space 20, 40 and 80 modes give Ma_c
//! 7.889296, 7.907690 and 7.907490 around the whole space's 7.907648, so
//! doubling k bounds nothing at the 1e-5 level. The
//! reduced critical point is, however, an excellent starting guess for the
//! critical point of the unreduced equations (MODEL.md section 6)
//!
//! ```text
//! T(s, Ma) r = [s^2 (M + Mp) + s (mu(Ma) Ad + Cp) + K + Kp + zeta(Ma) Ax] r = 0,   s = i omega,
//! ```
//!
//! a nonlinear eigenproblem in the N coordinates of the discretization
//! with two real unknowns beside the mode r: the flutter frequency omega
//! and the critical Mach number (Re s = 0 is the stability boundary).
//! Newton's method on (r, omega, Ma) with the normalisation c^H r = 1
//! (c the starting mode) needs per step one complex LU of T and two
//! solves: with z1 = T^-1 (i T_s r), z2 = T^-1 (T_Ma r), the 2 x 2 real
//! system (c^H z1) d_omega + (c^H z2) d_Ma = -1 gives the steps and the new
//! mode r = -(z1 d_omega + z2 d_Ma) (inverse iteration in the
//! bordered-Newton form of Ruhe 1973, "Algorithms for the nonlinear
//! algebraic eigenvalue problem", SIAM J. Numer. Anal. 10).
//!
//! The first step factors T at the start; the steps after it are chord
//! steps on that same factorization, with the residual T(i omega, Ma) r at
//! the current point on the right-hand side (r - T0^-1 (T r + i T_s r
//! d_omega + T_Ma r d_Ma), the same 2 x 2 system for the steps): they
//! converge linearly, at a rate of 4e-4 per step on the built-in case from
//! a start 1e-4 off, so one LU and 2-3 chord steps replace 2-4 LUs. A chord
//! step that contracts less than `CHORD_CONTRACTION` (0.1) factors T anew.
//! Without damping the solution set is not isolated (below), and every step
//! is a full Newton step, quadratic from the reduced point (2-4 steps); the
//! point it lands on, on a neutral curve near the coalescence, is then moved
//! along that curve to the coalescence itself (`fold`), so that the flutter
//! frequency is as exact as Ma_c.
//! What it converges to does not depend on k: the retained-mode truncation is
//! gone from the result (tests/whole_space.rs: against the search on every
//! structural mode, an exact change of basis, and the smallest singular
//! value of the dense T).

use crate::discretization::Matrices;
use crate::linalg::op::{Analysis, Factored, LinearCombination, Op};
use crate::model::piston::Piston;
use crate::model::Flow;
use crate::system::blocks::piston_rates;
use faer::{c64, Mat};
use std::sync::Arc;

/// Newton steps allowed before the refinement gives up.
const MAX_STEPS: usize = 25;

/// Relative size of the last Newton step in omega and Ma at which the
/// refinement may stop, and the bound it claims on the refined point's
/// error. Full Newton steps stop at it; chord steps go on while they
/// contract by `CHORD_CONTRACTION` (0.1) and stop at it once they no longer do
/// (the rounding of the residual) or fall below `CHORD_FLOOR` (1e-13). The
/// built-in case's default grading, 48 spans: relative steps 7e-5 (the
/// LU), then chord steps 3e-8, 2.6e-9, 2.2e-9 (stalled), the points
/// spread over 2e-9. Deeper grading makes T ill-conditioned and the
/// iterates then wander at the rounding of its residual: 3 grading levels
/// at 36 spans, chord steps stall at 1e-8 to 4e-8, full Newton steps
/// wander over 2.5e-7 (its 48 x 49-function level); the chord's
/// point there is 1.1e-7 from the first full-Newton iterate. A convergence
/// report adds this bound (times Ma_c) to its bar.
pub const STEP_TOLERANCE: f64 = 1e-7;

/// The relative bound on a refined critical point of an undamped system
/// (no aerodynamic damping, no velocity feedback). There T(i omega, Ma) r
/// = 0 holds along the neutral curves below the coalescence, so Newton
/// lands on such a curve near, not exactly at, the coalescence, by more
/// than its step tolerance. Measured against a converged Bardell-function
/// code (docs/convergence.md, `tests/auto_basis.rs`): 4e-8 to 4e-7 on
/// five plain plates on the sine basis' default 48 x 16, 3.4e-6 on a
/// [45/-45]2s skin on the default spline space. A convergence report adds
/// this bound (times Ma_c) to its bar in place of [`STEP_TOLERANCE`].
pub const NEUTRAL_TOLERANCE: f64 = 5e-6;

/// Whether the aeroelastic operator of `flow` and `mats` has damping
/// (aerodynamic damping, or the velocity feedback's Cp): then its critical
/// point is an isolated solution of T(i omega, Ma) r = 0.
pub fn is_damped(flow: &Flow, mats: &Matrices) -> bool {
    flow.aerodynamic_damping || mats.cp.is_some()
}

/// The terms of T(i omega, Ma) of the matrices `s` in the flow `flow`,
/// each operator with its weight, in one fixed order (Cp last, when
/// present):
///
/// ```text
/// T(i omega, Ma) = -omega^2 (M + Mp) + i omega (mu Ad + Cp) + K + Kp + zeta Ax
/// ```
pub fn terms<'m>(s: &'m Matrices, flow: &Flow, omega: f64, mach: f64) -> Vec<(c64, &'m Op)> {
    let p = Piston::new(flow, mach);
    let sv = c64::new(0.0, omega);
    let one = c64::new(1.0, 0.0);
    let mut t = vec![
        (sv * sv, &s.m),
        (sv * sv, &s.mp),
        (sv * p.mu, &s.ad),
        (one, &s.k),
        (one, &s.kp),
        (c64::new(p.zeta, 0.0), &s.ax),
    ];
    t.extend(s.cp.as_ref().map(|cp| (sv, cp)));
    t
}

/// A critical point of the whole discretization.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalPoint {
    /// Critical Mach number.
    pub mach: f64,
    /// Flutter frequency omega = Im(s) (rad/s).
    pub omega: f64,
    /// Newton steps taken.
    pub steps: usize,
}

/// T(i omega, Ma) of one discretization, factored at the points Newton
/// visits: the pattern of T is the same at every point, so its union
/// pattern and symbolic analysis (the fill-reducing ordering) are made
/// once ([`Pencil::analyse`], which needs no point: a convergence report
/// makes it while the coarsest level is searched).
#[derive(Debug)]
pub struct Pencil {
    s: Arc<Matrices>,
    flow: Flow,
    t: LinearCombination,
}

impl Pencil {
    /// The pencil of the matrices `s` (dense or sparse) in the flow `flow`.
    pub fn new(s: Arc<Matrices>, flow: Flow) -> Self {
        let t = LinearCombination::new(&Self::matrices(&s, &flow));
        Pencil { s, flow, t }
    }

    /// The matrices of T in the order of [`terms`].
    fn matrices<'m>(s: &'m Matrices, flow: &Flow) -> Vec<&'m Op> {
        // The order does not depend on the point: any (omega, Ma > 1).
        terms(s, flow, 0.0, 2.0).into_iter().map(|(_, a)| a).collect()
    }

    /// The weight of each of [`Pencil::matrices`] at (`omega`, `mach`) ([`terms`]).
    fn weights(&self, omega: f64, mach: f64) -> Vec<c64> {
        terms(&self.s, &self.flow, omega, mach).into_iter().map(|(w, _)| w).collect()
    }

    /// The union pattern of T and its symbolic LU analysis (sparse
    /// storage; nothing for dense); `None` when the analysis fails.
    pub fn analyse(&mut self) -> Option<()> {
        self.t.analyse()
    }

    /// The symbolic analysis made by [`Pencil::analyse`], to share.
    pub fn analysis(&self) -> Option<Arc<Analysis>> {
        self.t.analysis()
    }

    /// [`Pencil::analyse`], taking `other` when its pattern is this
    /// pencil's ([`LinearCombination::analyse_like`]).
    pub fn analyse_like(&mut self, other: &Arc<Analysis>) -> Option<()> {
        self.t.analyse_like(other)
    }

    /// Take `other` when its pattern is this pencil's
    /// ([`LinearCombination::adopt`]); whether it was taken.
    pub fn adopt(&mut self, other: &Arc<Analysis>) -> bool {
        self.t.adopt(other)
    }

    /// The LU of T(i omega, Ma).
    fn factor(&mut self, omega: f64, mach: f64) -> Option<Factored> {
        let w = self.weights(omega, mach);
        self.t.factor(&w)
    }

    /// The critical point of this discretization near (`mach0`, `omega0`),
    /// a critical point of another discretization of the same structure (a
    /// coarser level of a convergence sequence), with no mode to start
    /// from: inverse iteration with T(i omega0, Ma0) from a generic vector
    /// finds the mode (three iterations), and Newton
    /// ([`refine_critical_point`]) starts from it, reusing that
    /// factorization for its first step and its chord steps. No structural
    /// modes are needed: a level costs one symbolic analysis and usually one
    /// numeric LU. `None` as
    /// for [`refine_critical_point`].
    pub fn continue_from(&mut self, mach0: f64, omega0: f64) -> Option<CriticalPoint> {
        self.continue_from_keeping(mach0, omega0).map(|(p, _)| p)
    }

    /// [`Pencil::continue_from`], with the [`Seed`] a neighbouring point
    /// continues from.
    pub fn continue_from_keeping(&mut self, mach0: f64, omega0: f64) -> Option<(CriticalPoint, Seed)> {
        if !is_start(mach0, omega0) {
            return None;
        }
        let n = self.s.dof();
        let lu = self.factor(omega0, mach0)?;
        // A generic start: no symmetry of the plate makes it orthogonal to a mode.
        let mut x: Vec<c64> = (0..n).map(|k| c64::new(1.0 + 0.5 * (1.7 * k as f64).sin(), 0.0)).collect();
        for _ in 0..INVERSE_ITERATIONS {
            let mx = self.s.m.apply_complex(&x);
            let z = lu.solve_once(&Mat::from_fn(n, 1, |r, _| mx[r]));
            let norm = (0..n).map(|k| z[(k, 0)].norm_sqr()).sum::<f64>().sqrt();
            if !(norm > 0.0 && norm.is_finite()) {
                return None;
            }
            x = (0..n).map(|k| z[(k, 0)] / norm).collect();
        }
        newton(self, mach0, omega0, x, Some(lu)).map(Converged::seed)
    }

    /// The critical point of this pencil near a neighbouring pencil's
    /// critical point `seed` (the same discretization, another value of a
    /// study's parameter), from (`mach0`, `omega0`) (the seed's point moved
    /// by the change its study point's coarsest level saw) and the seed's
    /// mode: Newton as in [`Pencil::continue_from`], with no inverse
    /// iterations, from a start that is usually within 1e-7 of the point
    /// (3e-8 to 4e-8, the first Newton step, on the built-in case's kd
    /// steps of 15000, against 5e-5 to 7e-5 from the coarsest level), so
    /// that the chord steps after its one LU reach the rounding sooner. `None` as for
    /// [`refine_critical_point`], and for a seed of another size.
    pub fn continue_from_seed(&mut self, seed: &Seed, mach0: f64, omega0: f64) -> Option<(CriticalPoint, Seed)> {
        if seed.mode.len() != self.s.dof() || !is_start(mach0, omega0) {
            return None;
        }
        newton(self, mach0, omega0, seed.mode.to_vec(), None).map(Converged::seed)
    }
}

/// Whether (`mach0`, `omega0`) can start Newton: supersonic, and a
/// finite positive flutter frequency.
fn is_start(mach0: f64, omega0: f64) -> bool {
    mach0 > 1.0 && omega0.is_finite() && omega0 > 0.0
}

/// A level's critical point kept for a neighbouring study point to
/// continue from ([`Pencil::continue_from_seed`]): the point and its mode r.
#[derive(Debug, Clone)]
pub struct Seed {
    /// The critical point.
    pub point: CriticalPoint,
    mode: Arc<[c64]>,
}

/// What Newton converged to: the point and its mode.
struct Converged {
    point: CriticalPoint,
    mode: Vec<c64>,
}

impl Converged {
    fn seed(self) -> (CriticalPoint, Seed) {
        (self.point, Seed { point: self.point, mode: self.mode.into() })
    }
}

/// The right and left null vectors of T(i omega, Ma) at a critical point
/// of the whole discretization: T r = 0 and l^H T = 0 ([`Pencil::null_vectors`]).
#[derive(Debug, Clone)]
pub struct NullVectors {
    /// r, unit 2-norm.
    pub right: Vec<c64>,
    /// l, unit 2-norm.
    pub left: Vec<c64>,
    /// The larger of ||T r|| and ||T^H l|| relative to
    /// omega^2 ||(M + Mp) v|| + ||(K + Kp) v|| of the same vector: how
    /// nearly singular T is at the point (about the point's own relative
    /// error; 1 far from a critical point).
    pub residual: f64,
}

impl Pencil {
    /// The null vectors of T(i `omega`, `mach`) by inverse iteration
    /// (three solves with T for r, three with T^H for l, from generic
    /// starts); `None` when T cannot be factored or an iterate is not
    /// finite.
    pub fn null_vectors(&mut self, mach: f64, omega: f64) -> Option<NullVectors> {
        let n = self.s.dof();
        let lu = self.factor(omega, mach)?;
        let unit = |z: Mat<c64>| -> Option<Mat<c64>> {
            let norm = z.norm_l2();
            (norm > 0.0 && norm.is_finite()).then(|| z * faer::Scale(c64::new(1.0 / norm, 0.0)))
        };
        let start = |phase: f64| Mat::from_fn(n, 1, |k, _| c64::new(1.0 + 0.5 * (1.7 * k as f64 + phase).sin(), 0.0));
        let (mut r, mut l) = (start(0.0), start(0.9));
        for _ in 0..INVERSE_ITERATIONS {
            r = unit(lu.solve(&r))?;
            l = unit(lu.solve_adjoint(&l))?;
        }
        let sv2 = omega * omega;
        let scale = |v: &[c64]| {
            let norm = |x: Vec<c64>| x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            let (m, mp) = (self.s.m.apply_complex(v), self.s.mp.apply_complex(v));
            let (k, kp) = (self.s.k.apply_complex(v), self.s.kp.apply_complex(v));
            sv2 * norm(m.iter().zip(&mp).map(|(a, b)| a + b).collect())
                + norm(k.iter().zip(&kp).map(|(a, b)| a + b).collect())
        };
        let (rv, lv): (Vec<c64>, Vec<c64>) = ((0..n).map(|k| r[(k, 0)]).collect(), (0..n).map(|k| l[(k, 0)]).collect());
        let residual = (lu.times(&r).norm_l2() / scale(&rv)).max(lu.adjoint_times(&l).norm_l2() / scale(&lv));
        residual.is_finite().then_some(NullVectors { right: rv, left: lv, residual })
    }
}

/// Refine the critical point (`mach0`, `omega0`, mode `r0` in the
/// discretization's coordinates) of a modal reduction of `s` to the
/// critical point of the whole discretization, by Newton's method on
/// T(i omega, Ma) r = 0 (module docs). `None` when Newton does not
/// converge, leaves Ma > 1, or the matrix cannot be factored: the caller
/// keeps the reduced point.
pub fn refine_critical_point(
    s: &Arc<Matrices>,
    flow: &Flow,
    mach0: f64,
    omega0: f64,
    r0: &[c64],
) -> Option<CriticalPoint> {
    if r0.len() != s.dof() || !(mach0 > 1.0 && omega0.is_finite()) {
        return None;
    }
    newton(&mut Pencil::new(s.clone(), *flow), mach0, omega0, r0.to_vec(), None).map(|c| c.point)
}

/// Inverse iterations that turn a generic start into the mode of the
/// eigenvalue nearest i omega0 before Newton starts: each divides the other
/// modes' share by |s - i omega0| / |s' - i omega0| (the critical
/// eigenvalue against its nearest neighbour, at least 1e-2 from a critical
/// point within 1e-3 of the target's).
const INVERSE_ITERATIONS: usize = 3;

/// The vector c of the normalisation c^H r = 1 that holds at `r0`:
/// r0 / |r0|^2; `None` for a zero or non-finite `r0`.
fn normalisation(r0: &[c64]) -> Option<Vec<c64>> {
    let norm2: f64 = r0.iter().map(|z| z.norm_sqr()).sum();
    (norm2 > 0.0 && norm2.is_finite()).then(|| r0.iter().map(|z| z / norm2).collect())
}

/// Newton's method on (r, omega, Ma) from (`mach0`, `omega0`, `r0`);
/// `first` is T's LU at the start when the caller has it.
fn newton(pencil: &mut Pencil, mach0: f64, omega0: f64, r0: Vec<c64>, first: Option<Factored>) -> Option<Converged> {
    let s = pencil.s.clone();
    let n = s.dof();
    let c = normalisation(&r0)?;
    let dot = |u: &[c64]| -> c64 { c.iter().zip(u).map(|(a, b)| a.conj() * b).sum() };
    let (mut r, mut omega, mut mach) = (r0, omega0, mach0);
    let zero = c64::new(0.0, 0.0);
    // The factorization in use, and whether it is T at the current point.
    let mut lu = first;
    let mut current = lu.is_some();
    // Without damping (no aerodynamic damping, no velocity feedback) every
    // Mach number below the coalescence has neutral modes, so T(i omega,
    // Ma) r = 0 holds along curves and its solution is not isolated: chord
    // steps, which converge only linearly, drift along them (measured: 4e-4
    // in Ma_c on an undamped aluminium plate); full Newton steps are kept there.
    let damped = is_damped(&pencil.flow, &s);
    let mut last = f64::INFINITY;
    for step in 1..=MAX_STEPS {
        let p = Piston::new(&pencil.flow, mach);
        let (dzeta, dmu) = piston_rates(&pencil.flow, mach);
        let sv = c64::new(0.0, omega);
        if lu.is_none() {
            lu = Some(pencil.factor(omega, mach)?);
            current = true;
        }
        let f = lu.as_ref()?;
        // i T_s r = i (2 s (M + Mp) + mu Ad + Cp) r and T_Ma r = (s dmu Ad + dzeta Ax) r.
        let (mr, mpr, adr, axr) =
            (s.m.apply_complex(&r), s.mp.apply_complex(&r), s.ad.apply_complex(&r), s.ax.apply_complex(&r));
        let cpr = s.cp.as_ref().map(|cp| cp.apply_complex(&r));
        let i = c64::new(0.0, 1.0);
        // On a factorization of another point (a chord step), the residual
        // T(i omega, Ma) r too.
        let residual = (!current).then(|| {
            let (kr, kpr) = (s.k.apply_complex(&r), s.kp.apply_complex(&r));
            (0..n)
                .map(|row| {
                    let cv = cpr.as_ref().map_or(zero, |v| v[row]);
                    sv * sv * (mr[row] + mpr[row])
                        + sv * (p.mu * adr[row] + cv)
                        + kr[row]
                        + kpr[row]
                        + p.zeta * axr[row]
                })
                .collect::<Vec<c64>>()
        });
        let rhs = Mat::from_fn(n, if residual.is_some() { 3 } else { 2 }, |row, col| match col {
            0 => {
                let cv = cpr.as_ref().map_or(zero, |v| v[row]);
                i * ((2.0 * sv) * (mr[row] + mpr[row]) + p.mu * adr[row] + cv)
            }
            1 => sv * dmu * adr[row] + dzeta * axr[row],
            _ => residual.as_ref().map_or(zero, |v| v[row]),
        });
        // A chord step carries its own residual, so its solves need no
        // iterative refinement: their error only slows the contraction.
        let z = if current { f.solve(&rhs) } else { f.solve_once(&rhs) };
        let z1: Vec<c64> = (0..n).map(|k| z[(k, 0)]).collect();
        let z2: Vec<c64> = (0..n).map(|k| z[(k, 1)]).collect();
        let (alpha, beta) = (dot(&z1), dot(&z2));
        let det = alpha.re * beta.im - beta.re * alpha.im;
        if !(det.is_finite() && det != 0.0) {
            return None;
        }
        // z0 = T0^-1 T r (r itself on T here). The new mode
        // r - z0 - z1 d_omega - z2 d_Ma keeps c^H r = 1:
        // [Re a, Re b; Im a, Im b] [d_omega; d_Ma] = [Re g; Im g],
        // g = c^H r - 1 - c^H z0, which is -1 on T here (set exactly).
        let (z0, g) = match residual {
            Some(_) => {
                let z0: Vec<c64> = (0..n).map(|k| z[(k, 2)]).collect();
                let g = dot(&r) - 1.0 - dot(&z0);
                (z0, g)
            }
            None => (r.clone(), c64::new(-1.0, 0.0)),
        };
        let d_omega = (g.re * beta.im - beta.re * g.im) / det;
        let d_mach = (alpha.re * g.im - g.re * alpha.im) / det;
        r = (0..n).map(|k| r[k] - z0[k] - (z1[k] * d_omega + z2[k] * d_mach)).collect();
        omega += d_omega;
        mach += d_mach;
        if !(mach.is_finite() && omega.is_finite() && mach > 1.0) {
            return None;
        }
        // The relative step.
        let size = (d_mach.abs() / mach).max(d_omega.abs() / omega.abs().max(1.0));
        // A chord step contracts when it is at most CHORD_CONTRACTION times the last.
        let contracted = current || size <= CHORD_CONTRACTION * last;
        if !damped {
            if size <= STEP_TOLERANCE {
                // On a neutral curve near the coalescence: move along it to
                // the coalescence itself (the fold), or keep this point.
                let near = CriticalPoint { mach, omega, steps: step };
                let point = fold(pencil, near, r.clone()).unwrap_or(near);
                return Some(Converged { point, mode: r });
            }
            lu = None;
        } else if size <= STEP_TOLERANCE && (size <= CHORD_FLOOR || !contracted) {
            // Within the tolerance, and at the floor or no longer
            // contracting (the solves' rounding): done. Chord steps are
            // cheap, so they run on past the tolerance while they contract.
            return Some(Converged { point: CriticalPoint { mach, omega, steps: step }, mode: r });
        } else if !contracted {
            // Factor T at the new point.
            lu = None;
        }
        current = false;
        last = size;
    }
    None
}

/// The contraction a chord step (Newton on a factorization of an earlier
/// point) must reach against the step before it to keep that
/// factorization; a slower one factors T at the new point.
const CHORD_CONTRACTION: f64 = 0.1;

/// The relative step below which chord steps stop even while they
/// contract: the point is then at the rounding of its equations.
const CHORD_FLOOR: f64 = 1e-13;

/// Rounds of [`fold`]'s vertex estimate.
const FOLD_ROUNDS: usize = 8;

/// The first half-spacing in omega^2, relative, of [`fold`]'s three points.
const FOLD_SPACING: f64 = 3e-4;

/// The narrowest half-spacing of [`fold`]: there the parabola's height C
/// h^2 (about 1e-10 of Ma) stands far above the rounding of Ma.
const FOLD_NARROWEST: f64 = 1e-5;

/// The relative move of omega^2 below which [`fold`] stops, and the last
/// move it must have reached to be taken.
const FOLD_ACCEPT: f64 = 1e-7;

/// The coalescence of an undamped system from a point `near` (mode `r`)
/// on one of its neutral curves. Without damping T(i omega, Ma) =
/// K + Kp + zeta Ax - omega^2 (M + Mp) is real, and its singular points
/// form curves Ma(mu), mu = omega^2; the two real eigenvalues meet where
/// the curve turns (the fold, dMa/dmu = 0: the double eigenvalue of the
/// extended system), and about it Ma(mu) = Ma_c - C (mu - mu_c)^2. Each
/// round solves T(i omega, Ma) r = 0 for Ma at three fixed mu = mu_0 (1 -
/// h), mu_0, mu_0 (1 + h) (Newton in Ma and r, which stays regular through
/// the fold), and moves mu_0 to the vertex of their parabola: first with
/// h = 3e-4 (kept while the vertex lies outside the three points), then
/// with h = 1e-5, where the parabola's cubic remainder no longer moves the
/// vertex (measured on the aluminium square: the 3e-4 round's vertex is
/// 6e-8 off in mu, and a second 1e-5 round moves it by less than 1e-9).
/// Ma_c is the parabola's top. Five solves of about two LUs each. `None` when a
/// solve fails or the last move is above [`FOLD_ACCEPT`]: the caller keeps
/// `near`.
fn fold(pencil: &mut Pencil, near: CriticalPoint, r: Vec<c64>) -> Option<CriticalPoint> {
    let mut solves = 0;
    let mut at = |pencil: &mut Pencil, mu: f64, mach: f64, r: &[c64]| {
        solves += 1;
        on_neutral_curve(pencil, mu.sqrt(), mach, r.to_vec())
    };
    // The first centre is `near` itself, on the curve already.
    let (mut mu, mut mach, mut r) = (near.omega * near.omega, near.mach, r);
    let mut h = FOLD_SPACING;
    let mut last = f64::INFINITY;
    for round in 0..FOLD_ROUNDS {
        let (m0, r0) = if round == 0 { (mach, r.clone()) } else { at(pencil, mu, mach, &r)? };
        let (ml, _) = at(pencil, mu * (1.0 - h), m0, &r0)?;
        let (mr, _) = at(pencil, mu * (1.0 + h), m0, &r0)?;
        let curvature = ml - 2.0 * m0 + mr;
        if curvature.is_nan() || curvature >= 0.0 {
            return None;
        }
        // The vertex of the parabola through the three points, kept
        // within them, and the parabola's Ma there.
        let shift = (0.5 * h * (ml - mr) / curvature).clamp(-h, h);
        last = shift.abs();
        let x = shift / h;
        let top = m0 + 0.5 * (mr - ml) * x + 0.5 * curvature * x * x;
        (mu, mach, r) = (mu * (1.0 + shift), top, r0);
        if h <= FOLD_NARROWEST && last <= FOLD_ACCEPT {
            break;
        }
        // Narrower about the new vertex (a clamped move keeps h).
        h = if last < h { FOLD_NARROWEST } else { h };
    }
    let m = mach;
    (last <= FOLD_ACCEPT && m > 1.0).then_some(CriticalPoint { mach: m, omega: mu.sqrt(), steps: near.steps + solves })
}

/// The Ma and mode r of a neutral curve at the fixed frequency `omega`, from
/// (`mach0`, `r0`): full Newton steps T r_new = -T_Ma r d_Ma with
/// c^H r_new = 1, T factored at every step (near the fold T has a second
/// small singular value, about the distance to the fold, so the
/// factorization of another point does not contract). `None` when it does
/// not converge.
fn on_neutral_curve(pencil: &mut Pencil, omega: f64, mach0: f64, r0: Vec<c64>) -> Option<(f64, Vec<c64>)> {
    let s = pencil.s.clone();
    let n = s.dof();
    let c = normalisation(&r0)?;
    let dot = |u: &[c64]| -> c64 { c.iter().zip(u).map(|(a, b)| a.conj() * b).sum() };
    let (mut r, mut mach) = (r0, mach0);
    let sv = c64::new(0.0, omega);
    for _ in 0..MAX_STEPS {
        let (dzeta, dmu) = piston_rates(&pencil.flow, mach);
        let lu = pencil.factor(omega, mach)?;
        let (adr, axr) = (s.ad.apply_complex(&r), s.ax.apply_complex(&r));
        let z = lu.solve(&Mat::from_fn(n, 1, |row, _| sv * dmu * adr[row] + dzeta * axr[row]));
        let z: Vec<c64> = (0..n).map(|k| z[(k, 0)]).collect();
        // T r_new = -T_Ma r d_Ma, so r_new = -z d_Ma, with c^H r_new = 1
        // (least squares in the real d_Ma).
        let beta = dot(&z);
        let d_mach = -beta.re / beta.norm_sqr();
        if !d_mach.is_finite() {
            return None;
        }
        r = z.iter().map(|v| -v * d_mach).collect();
        mach += d_mach;
        let size = d_mach.abs() / mach;
        if mach.is_nan() || mach <= 1.0 {
            return None;
        }
        if size <= NEUTRAL_STEP {
            return Some((mach, r));
        }
    }
    None
}

/// The relative Newton step in Ma at which [`on_neutral_curve`] stops
/// (the step after it would be at the rounding: convergence is quadratic).
const NEUTRAL_STEP: f64 = 1e-9;
