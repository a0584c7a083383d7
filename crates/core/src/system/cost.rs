//! The cost of a request, estimated before any assembly: its peak memory
//! (bytes) and its work (an operation count, roughly floating-point
//! operations), from what determines them: the coordinates N of each
//! discretization (sine: modes.x modes.y, times 3 for Mindlin; spline: the
//! functions of each axis, times the fields), the nonzeros of the sparse
//! matrices and a banded bound on their factors' fill, the retained
//! structural modes k and the 2k x 2k state matrix, the levels of a
//! convergence report, the eigen-solves of the flutter search, the Mach
//! numbers of a sweep, the samples and outputs of a response and the
//! patches' vectors. [`Model::check_cost`] refuses a request whose
//! estimate exceeds the model's [`Limits`], naming the key that drives the
//! cost; every user-sized dense or sparse allocation of an analysis is
//! thereby bounded before it is made (docs/reliability.md compares the
//! estimate with measured peak memory).

use crate::discretization::{Discretization, Shape};
use crate::error::{num, Error, Result};
use crate::input::config::{AnalysisConfig, Config, Theory};
use crate::model::limits::{show_bytes, Limits};
use crate::model::Model;

/// Bytes of a double.
const F64: f64 = 8.0;
/// Bytes of a complex double.
const C64: f64 = 16.0;
/// Bytes of one stored sparse entry: its value and its row index.
const SPARSE_ENTRY: f64 = 16.0;
/// Sparse N x N matrices a spline assembly holds (M, K, Kg, Mp, Kp, Cp, Ax, Ad).
const SPARSE_MATRICES: f64 = 8.0;
/// Dense N x N matrices a dense assembly and its structural solve hold at
/// once (M, K, Kg, Mp, Kp, Cp, Ax, Ad, then M^-1/2 K M^-1/2, its
/// eigenvectors and the shapes).
const DENSE_MATRICES: f64 = 12.0;
/// Operations of a dense symmetric eigen-decomposition with vectors, per N^3
/// (Cholesky, triangular inverse, two products, tridiagonal QR, back-transform).
const SYMMETRIC_EIGEN: f64 = 15.0;
/// Operations of a dense nonsymmetric eigen-decomposition (Hessenberg and
/// QR, with vectors), per n^3 of the state matrix.
const GENERAL_EIGEN: f64 = 25.0;
/// Weight of an operation bound by memory traffic (sparse products and
/// solves, Gram-Schmidt against a tall basis) against one of a dense
/// factorization: measured, they run about 10 times slower per operation
/// (docs/reliability.md), so the work counts them 10 times.
const MEMORY_BOUND: f64 = 10.0;
/// Largest spline basis whose dense copies are also kept
/// ([`crate::discretization::matrices::DENSE_LIMIT`]).
const DENSE_COPIES: usize = crate::discretization::matrices::DENSE_LIMIT;

/// What is asked of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Request {
    /// The assembled system: natural frequencies, eigenvalues at one Mach
    /// number, the matrices.
    System,
    /// Linear buckling under the prestress.
    Buckling,
    /// The critical Mach number, with the convergence report over the
    /// discretization's refinement levels or on the basis as given.
    Flutter {
        /// Whether the convergence report is computed.
        convergence: bool,
    },
    /// Tracked eigenvalues at `points` Mach numbers.
    Sweep {
        /// Mach numbers of the sweep.
        points: usize,
    },
    /// A time response of `samples` samples with `outputs` values each.
    Response {
        /// Samples of the record.
        samples: usize,
        /// Values per sample (time, pressure, voltages, probes, coordinates).
        outputs: usize,
        /// Probe points.
        probes: usize,
        /// Whether the coordinates are kept at every sample.
        coordinates: bool,
    },
}

impl Request {
    fn name(&self) -> &'static str {
        match self {
            Request::System => "the assembled system",
            Request::Buckling => "the buckling analysis",
            Request::Flutter { convergence: true } => "the flutter search with its convergence report",
            Request::Flutter { convergence: false } => "the flutter search",
            Request::Sweep { .. } => "the sweep",
            Request::Response { .. } => "the time response",
        }
    }
}

/// One part of a cost estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// What it is (e.g. "sparse factors", "flutter search").
    pub what: &'static str,
    /// Peak bytes it holds.
    pub memory: f64,
    /// Operations it takes.
    pub work: f64,
}

/// The estimate of one request: peak memory, work and their parts.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Cost {
    /// Peak bytes (the parts that are held at once, summed).
    pub memory: f64,
    /// Operations.
    pub work: f64,
    /// The parts, for the message of a refusal.
    pub parts: Vec<Part>,
}

impl Cost {
    fn add(&mut self, what: &'static str, memory: f64, work: f64) {
        self.memory += memory;
        self.work += work;
        self.parts.push(Part { what, memory, work });
    }

    /// The sum of two estimates (two things held at once, both done).
    pub fn plus(mut self, other: Cost) -> Cost {
        self.memory += other.memory;
        self.work += other.work;
        self.parts.extend(other.parts);
        self
    }

    /// The part that holds the most memory (`by_memory`) or takes the most work.
    fn largest(&self, by_memory: bool) -> Option<&Part> {
        let m = |p: &&Part| if by_memory { p.memory } else { p.work };
        self.parts.iter().max_by(|a, b| m(a).total_cmp(&m(b)))
    }
}

/// The eigen-solves a search over `s` can take: the scan's steps plus the
/// bisection's halvings (the bound the validation checks).
pub fn search_solves(s: &crate::model::Search) -> f64 {
    ((s.mach_max - s.mach_min) / s.mach_step).ceil() + 1.0 + (s.mach_step / s.tolerance).log2().ceil().max(0.0)
}

/// The cost of assembling `disc` for `model`'s structure, its structural
/// modes (k retained, all when `None`), their projections and one state
/// matrix.
pub fn system_cost(model: &Model, disc: &dyn Discretization, retained: Option<usize>) -> Cost {
    let structure = model.structure();
    let shape = disc.shape(structure);
    let n = shape.dof as f64;
    let k = retained.unwrap_or(shape.dof).min(shape.dof) as f64;
    let patches = structure.patches.len() as f64;
    let mut c = Cost::default();
    if shape.sparse {
        let z = shape.nonzeros;
        let per_row = z / n.max(1.0);
        // Kp, Cp of a cross-feedback law couple every patch's strain with
        // every sensor: up to P rows' worth more per patch.
        let gains = if structure.control.is_some() { 2.0 * (z * patches).min(n * n) } else { 0.0 };
        c.add("sparse matrices", SPARSE_ENTRY * (SPARSE_MATRICES * z + gains), 2.0 * SPARSE_MATRICES * z * per_row);
        if shape.dof <= DENSE_COPIES {
            c.add("dense copies of the matrices", F64 * SPARSE_MATRICES * n * n, 0.0);
        }
        // Shift-invert block Lanczos: the Cholesky factor of K - sigma M,
        // the Krylov basis Q, MQ, KQ (cap columns) and its Gram matrix.
        let cap = (8.0 * k + 80.0).min(n);
        let factor = shape.factor_nonzeros();
        c.add("sparse Cholesky factor", SPARSE_ENTRY * factor, shape.factor_work());
        c.add(
            "Lanczos basis",
            F64 * (3.0 * n * cap + cap * cap),
            MEMORY_BOUND * (4.0 * n * cap * cap + 4.0 * cap * factor + 6.0 * cap * z) + 10.0 * cap.powi(3),
        );
    } else {
        c.add("dense matrices", F64 * DENSE_MATRICES * n * n, SYMMETRIC_EIGEN * n.powi(3));
    }
    // Modes (N x k), the patches' strain and sensor rows (N each), the
    // projections Phi^T A Phi of six matrices and the state matrix.
    let s = 2.0 * k;
    c.add(
        "modes and projections",
        F64 * (n * k + 3.0 * patches * n + 6.0 * k * k),
        6.0 * (2.0 * shape.nonzeros.min(n * n) * k + 2.0 * n * k * k),
    );
    c.add("state matrix", F64 * 6.0 * s * s, GENERAL_EIGEN * s.powi(3));
    c
}

/// The cost of a flutter search on `disc` with k retained modes: the
/// eigen-solves of the search and the complex LU factors of T(i omega, Ma)
/// of the whole-space refinement (sparse, or dense up to its limit).
fn search_cost(model: &Model, shape: &Shape, retained: Option<usize>) -> Cost {
    let k = retained.unwrap_or(shape.dof).min(shape.dof) as f64;
    let s = 2.0 * k;
    let mut c = Cost::default();
    c.add("flutter search", F64 * 4.0 * s * s, search_solves(&model.search()) * GENERAL_EIGEN * s.powi(3));
    if shape.sparse {
        // L and U (complex), the union pattern, a few factorizations (4x
        // the real work each, twice Cholesky's) and Newton's solves.
        let factor = shape.factor_nonzeros();
        c.add(
            "complex sparse LU of the refinement",
            2.0 * (C64 + 8.0) * factor + (C64 + 8.0) * shape.nonzeros,
            3.0 * 8.0 * shape.factor_work() + MEMORY_BOUND * 20.0 * 8.0 * factor,
        );
    } else if crate::discretization::matrices::whole_space(false, shape.dof) {
        // Dense: T(s, Ma) and its LU (complex), a few factorizations of
        // (8/3) n^3 real operations each, four per complex one.
        let n = shape.dof as f64;
        c.add("complex dense LU of the refinement", 3.0 * C64 * n * n, 8.0 * 4.0 * (8.0 / 3.0) * n.powi(3));
    }
    c
}

/// The first discretization a flutter request is computed on (the growth
/// to a convergence target may start one step grown,
/// [`crate::studies::convergence`]).
fn first_attempt(model: &Model) -> std::sync::Arc<dyn Discretization> {
    if model.starts_grown() {
        if let Some(d) = model.discretization().grown(model.structure()) {
            return d;
        }
    }
    model.discretization_arc()
}

/// The cost of one flutter attempt on `disc`: with the report, every level
/// of its refinement (they run in parallel, so their memory adds up), each
/// assembled, solved and searched, and on a dense basis the doubled
/// retained-mode check; without, the search on `disc` alone.
pub fn flutter_cost(model: &Model, disc: &dyn Discretization, convergence: bool) -> Cost {
    let structure = model.structure();
    let retained_at = |d: &dyn Discretization| model.retained().filter(|&k| k < d.dof(structure));
    let one = |d: &dyn Discretization, k: Option<usize>| {
        system_cost(model, d, k).plus(search_cost(model, &d.shape(structure), k))
    };
    if !convergence {
        return one(disc, retained_at(disc));
    }
    let mut total = Cost::default();
    for level in disc.refinement(structure).levels {
        total = total.plus(one(level.discretization.as_ref(), retained_at(level.discretization.as_ref())));
    }
    let dof = disc.dof(structure);
    if let Some(k) = retained_at(disc).filter(|_| !crate::discretization::refines_in_whole_space(disc, structure)) {
        let doubled = Some((2 * k).min(dof));
        total = total.plus(one(disc, doubled));
    }
    total
}

/// The estimate of `request` on `model`.
pub fn estimate(model: &Model, request: &Request) -> Cost {
    let disc = model.discretization();
    let k = model.retained();
    match *request {
        Request::System | Request::Buckling => system_cost(model, disc, k),
        Request::Flutter { convergence } => flutter_cost(model, first_attempt(model).as_ref(), convergence),
        Request::Sweep { points } => {
            let mut c = system_cost(model, disc, k);
            let s = 2.0 * k.unwrap_or(disc.dof(model.structure())) as f64;
            // One eigen-solve with vectors per point; the branches keep
            // s / 2 values per point.
            c.add("sweep", C64 * points as f64 * s, points as f64 * GENERAL_EIGEN * s.powi(3));
            c
        }
        Request::Response { samples, outputs, probes: _, coordinates } => {
            let mut c = system_cost(model, disc, k);
            let n = disc.dof(model.structure()) as f64;
            let s = 2.0 * k.unwrap_or(disc.dof(model.structure())) as f64;
            let ns = samples as f64;
            // The propagator (a matrix exponential of the augmented
            // system) once, then per sample a state step, the probes' and
            // voltages' rows and, when kept, the N coordinates and their
            // rates from the k modal ones (memory-bound).
            let per_sample = 4.0 * (s + 2.0).powi(2)
                + 2.0 * outputs as f64 * (s + 2.0)
                + if coordinates { MEMORY_BOUND * 2.0 * n * s } else { 0.0 };
            c.add(
                "response samples",
                F64 * (ns * outputs as f64 + 4.0 * (s + 2.0).powi(2)),
                40.0 * (s + 2.0).powi(3) + ns * per_sample,
            );
            c
        }
    }
}

/// The key that drives the cost of `request` on `model` when it exceeds a
/// limit (by memory or by work): of the keys the case sets away from their
/// defaults (the plate theory, an unsymmetric `gpl.pattern`, the spline's
/// `discretization.*`, `modes.*`, the search's step and tolerance, the
/// request's samples or points), the one whose default lowers the estimate
/// most; when none does, the key that sizes the largest part.
fn driver(model: &Model, request: &Request, by_memory: bool, cost: &Cost) -> (String, String) {
    let measure = |c: &Cost| if by_memory { c.memory } else { c.work };
    let here = measure(cost);
    let cfg = model.config();
    let d = Config::default();
    let da = AnalysisConfig::default();
    let mut candidates: Vec<(String, String, Config)> = Vec::new();
    let mut edit = |key: &str, shown: String, f: &dyn Fn(&mut Config)| {
        let mut c = cfg.clone();
        f(&mut c);
        if &c != cfg {
            candidates.push((key.to_string(), shown, c));
        }
    };
    edit("analysis.theory", format!("\"{}\"", theory_name(cfg.analysis.theory)), &|c| {
        c.analysis.theory = Theory::Kirchhoff
    });
    if cfg.layer.is_empty() && model.laminate().is_coupled() {
        edit("gpl.pattern", format!("\"{}\"", cfg.gpl.pattern.as_str()), &|c| c.gpl.pattern = d.gpl.pattern);
    }
    let dc = &cfg.discretization;
    let show = |v: Option<usize>| v.map_or("absent".to_string(), |v| v.to_string());
    edit("discretization.degree", show(dc.degree), &|c| c.discretization.degree = None);
    edit("discretization.spans", show(dc.spans), &|c| c.discretization.spans = None);
    edit("discretization.levels", show(dc.levels), &|c| c.discretization.levels = None);
    edit("modes.x", show(cfg.modes.x), &|c| c.modes.x = d.modes.x.filter(|_| c.modes.x.is_some()));
    edit("modes.y", show(cfg.modes.y), &|c| c.modes.y = d.modes.y.filter(|_| c.modes.y.is_some()));
    edit("modes.retained", show(cfg.modes.retained), &|c| c.modes.retained = d.modes.retained);
    edit("analysis.mach_step", num(cfg.analysis.mach_step), &|c| c.analysis.mach_step = da.mach_step);
    edit("analysis.tolerance", num(cfg.analysis.tolerance), &|c| c.analysis.tolerance = da.tolerance);
    let mut best: Option<(String, String, f64)> = None;
    for (key, shown, c) in candidates {
        let Ok(m) = c.validate() else { continue };
        let lowered = here / measure(&estimate(&m, request)).max(1.0);
        if lowered > 1.05 && best.as_ref().is_none_or(|b| lowered > b.2) {
            best = Some((key, shown, lowered));
        }
    }
    // The request's own size, as a candidate of its own.
    let own = match *request {
        Request::Sweep { points } if points > 1 => {
            Some(("mach", points.to_string(), Request::Sweep { points: 1 }, "Mach numbers"))
        }
        Request::Response { samples, outputs, probes, coordinates } if samples > 2 => {
            let smaller = Request::Response { samples: 2, outputs, probes, coordinates };
            Some(("samples", samples.to_string(), smaller, ""))
        }
        _ => None,
    };
    if let Some((key, shown, smaller, unit)) = own {
        let lowered = here / measure(&estimate(model, &smaller)).max(1.0);
        if lowered > 1.05 && best.as_ref().is_none_or(|b| lowered > b.2) {
            let shown = if unit.is_empty() { shown } else { format!("{shown} {unit}") };
            best = Some((key.to_string(), shown, lowered));
        }
    }
    if let Some((key, shown, _)) = best {
        return (key, shown);
    }
    // Nothing set away from its default: the key that sizes the largest part.
    let sparse = model.discretization().shape(model.structure()).sparse;
    match cost.largest(by_memory).map(|p| p.what) {
        Some("flutter search") => ("analysis.mach_step".into(), num(cfg.analysis.mach_step)),
        Some("response samples") => ("samples".into(), "(as given)".into()),
        Some("sweep") => ("mach".into(), "(as given)".into()),
        _ if sparse => ("discretization.spans".into(), dc.spec().spans.to_string()),
        _ => ("modes.x".into(), model.discretization().size().0.to_string()),
    }
}

fn theory_name(t: Theory) -> &'static str {
    match t {
        Theory::Kirchhoff => "kirchhoff",
        Theory::Mindlin => "mindlin",
    }
}

/// An error unless `cost` (of `request` on `model`) fits `limits`: it names
/// the key that drives the cost, the estimate, its largest part and the limit.
pub fn check_against(model: &Model, request: &Request, cost: &Cost, limits: &Limits) -> Result<()> {
    let over_memory = cost.memory > limits.max_memory as f64;
    let over_work = cost.work > limits.max_work;
    if !over_memory && !over_work {
        return Ok(());
    }
    let (key, value) = driver(model, request, over_memory, cost);
    let largest = cost.largest(over_memory).map_or(String::new(), |p| {
        if over_memory {
            format!(", most of it for the {} ({})", p.what, show_bytes(p.memory))
        } else {
            format!(", most of it for the {} ({:.1e})", p.what, p.work)
        }
    });
    let what = if over_memory {
        format!(
            "needs an estimated {} of memory{largest}, above the limit of {} (max_memory)",
            show_bytes(cost.memory),
            show_bytes(limits.max_memory as f64)
        )
    } else {
        format!(
            "needs an estimated {:.1e} operations{largest}, above the limit of {:.1e} (max_work)",
            cost.work, limits.max_work
        )
    };
    Err(Error::invalid(
        &key,
        value,
        format!(
            "{} {what}; this key drives the cost: lower it, or raise the limit (max_memory / max_work \
             of the Limits)",
            request.name()
        ),
    ))
}

impl Model {
    /// The estimated memory and work of `request` on this model ([`estimate`]).
    pub fn cost(&self, request: &Request) -> Cost {
        estimate(self, request)
    }

    /// The estimate of `request`, or an input error naming the key that
    /// drives it when it exceeds [`Model::limits`] ([`check_against`]).
    pub fn check_cost(&self, request: &Request) -> Result<Cost> {
        let cost = estimate(self, request);
        check_against(self, request, &cost, &self.limits())?;
        Ok(cost)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(mx: usize, my: usize, retained: Option<usize>) -> Model {
        let mut c = Config { patch: None, control: None, ..Config::default() };
        c.modes.x = Some(mx);
        c.modes.y = Some(my);
        c.modes.retained = retained;
        c.validate().unwrap()
    }

    #[test]
    fn dense_system_cost_in_closed_form() {
        // 10 x 10 sine modes, 8 retained, no patch: N = 100, k = 8, s = 16.
        let m = sine(10, 10, Some(8));
        let c = m.cost(&Request::System);
        let (n, k, s) = (100.0f64, 8.0f64, 16.0f64);
        let memory = 8.0 * (12.0 * n * n) + 8.0 * (n * k + 6.0 * k * k) + 8.0 * 6.0 * s * s;
        let work = 15.0 * n.powi(3) + 6.0 * (2.0 * n * n * k + 2.0 * n * k * k) + 25.0 * s.powi(3);
        assert_eq!(c.memory, memory);
        assert_eq!(c.work, work);
    }

    #[test]
    fn a_search_adds_its_solves_times_one_state_eigen_decomposition() {
        let m = sine(10, 10, Some(8));
        let s = m.search();
        // Default range 1.5..10, step 0.25, tolerance 1e-6: 34 + 1 + 18 solves.
        assert_eq!(search_solves(&s), ((s.mach_max - s.mach_min) / s.mach_step).ceil() + 1.0 + 18.0);
        let plain = m.cost(&Request::System);
        let search = m.cost(&Request::Flutter { convergence: false });
        // The 100 dense coordinates are then refined in the whole space:
        // T and its complex LU, 8 factorizations of 4 (8/3) n^3.
        let refine = (3.0 * C64 * 100.0 * 100.0, 8.0 * 4.0 * (8.0 / 3.0) * 100f64.powi(3));
        assert_eq!(search.work - plain.work, search_solves(&s) * 25.0 * 16f64.powi(3) + refine.1);
        assert_eq!(search.memory - plain.memory, 8.0 * 4.0 * 16.0 * 16.0 + refine.0);
    }

    #[test]
    fn the_refusal_names_the_key_and_the_limit() {
        let limits = Limits { max_memory: 512 << 20, max_work: 1e15 };
        // N = 1600, all modes kept: 12 N^2 + 6 (2N)^2 doubles, 0.8 GiB,
        // most of it the 3200 x 3200 state matrix: the default modes.y (16)
        // lowers it most (to 640 coordinates), more than the default
        // modes.retained (40).
        let e = sine(40, 40, None).with_limits(limits).check_cost(&Request::System).unwrap_err();
        let (key, value, reason) = e.parts().unwrap();
        assert_eq!((key, value), ("modes.y", "40"), "{e}");
        assert!(reason.contains("512 MiB") && reason.contains("max_memory"), "{reason}");
        assert!(sine(40, 40, Some(40)).with_limits(limits).check_cost(&Request::System).is_ok());
        // 50 x 50 modes, 40 retained: 12 N^2 doubles = 572 MiB of dense
        // matrices, driven by the modes (modes.y's default, 16, lowers it most).
        let e = sine(50, 50, Some(40)).with_limits(limits).check_cost(&Request::System).unwrap_err();
        assert_eq!(e.key(), Some("modes.y"), "{e}");
        assert!(e.to_string().contains("dense matrices (572.2 MiB)"), "{e}");
    }

    #[test]
    fn a_response_is_driven_by_its_samples() {
        let m = sine(10, 10, Some(8)).with_limits(Limits { max_memory: 1 << 40, max_work: 1e9 });
        let r = Request::Response { samples: 10_000_000, outputs: 4, probes: 1, coordinates: false };
        let e = m.check_cost(&r).unwrap_err();
        assert_eq!(e.key(), Some("samples"), "{e}");
    }

    #[test]
    fn spline_shape_counts() {
        // The built-in case's spline: Kirchhoff, one field, degree 4.
        let m = Config::default().validate().unwrap();
        let sh = m.discretization().shape(m.structure());
        assert!(sh.sparse);
        let n = sh.dof as f64;
        assert_eq!(sh.nonzeros, n * 81.0);
        let (nx, ny) = m.discretization().size();
        // w functions: all but the held edges' ones; the axis bases have
        // 2 more (SS edges drop one function each end).
        assert_eq!(sh.bandwidth, 4.0 * (nx.min(ny) + 2) as f64 + 5.0);
    }

    #[test]
    fn every_preset_fits_the_default_limits() {
        for p in crate::input::presets::all() {
            let m = p.config.validate().unwrap();
            for r in [Request::System, Request::Flutter { convergence: true }] {
                assert!(m.check_cost(&r).is_ok(), "{}: {:?}", p.name, m.check_cost(&r));
            }
        }
    }

    #[test]
    fn a_study_runs_on_the_threads_its_memory_allows() {
        use crate::studies::study::{Axis, Compute, Study};
        let m = sine(10, 10, Some(8));
        let per_point = m.cost(&Request::Flutter { convergence: false }).memory;
        let limits = Limits { max_memory: (3.5 * per_point) as u64, max_work: 1e12 };
        let axes = vec![Axis::parse("control.kd=0:199:1").unwrap()];
        let study = Study::new(&m.with_limits(limits), axes.clone(), Compute::CriticalMach, Some(200)).unwrap();
        let (threads, note) = study.thread_plan().unwrap();
        assert_eq!(threads, 3);
        assert!(note.unwrap().contains("running 3 threads instead of 200"));
        let tiny = Limits { max_memory: (0.5 * per_point) as u64, max_work: 1e12 };
        let study = Study::new(&m.with_limits(tiny), axes, Compute::CriticalMach, Some(2)).unwrap();
        assert!(study.thread_plan().unwrap_err().key().is_some());
    }
}
