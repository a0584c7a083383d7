//! The measurements behind docs/spline.md's tables, printed (nothing is
//! checked here: the tests in tests/spline.rs check the numbers that matter).
//!
//! ```text
//! cargo run --release -p aeroplate --example spline_measurements -- WHAT
//!     sine SIZE...   the sine basis past the configuration limit (SIZE: 72x24)
//!     convergence    lowest six frequencies of the built-in case vs refinement
//!     timings        Lanczos against the dense solve of the same matrices
//!     mindlin        Mindlin on the built-in case: spline vs sine
//!     flutter        the built-in case's Ma_c on spline spaces
//!     converged      the structural solve of the converged space (48 spans,
//!                    40 modes): Lanczos against the dense solve
//! ```

use aeroplate::discretization::spline::labels::modes;
use aeroplate::discretization::spline::{Edges, SplineBasis, SplineSpace, SplineSpec};
use aeroplate::linalg::lanczos::{dense_modes, lowest_modes, LanczosOptions};
use aeroplate::model::structure::Structure;
use aeroplate::{Config, Discretization, Matrices, Theory};
use std::process::ExitCode;
use std::time::Instant;

/// The spline matrices of `s` (edges `edges`, space of `spec`) and their space.
fn spline_mats(s: &Structure, edges: Edges, spec: SplineSpec) -> (SplineSpace, Matrices) {
    let basis = SplineBasis::new(s, edges, spec).unwrap();
    let mats = basis.assemble(s).unwrap();
    (basis.space, mats)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("sine") if args.len() > 1 => measure_sine(&args[1..]),
        Some("convergence") => measure_convergence(),
        Some("timings") => measure_timings(),
        Some("mindlin") => measure_mindlin(),
        Some("flutter") => measure_flutter(),
        Some("converged") => measure_converged(),
        _ => {
            eprintln!(
                "usage: spline_measurements sine SIZE... | convergence | timings | mindlin | flutter | converged"
            );
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}

/// The sine basis at sizes past the configuration limit (docs/spline.md):
/// `sine 72x24 96x32`.
fn measure_sine(sizes: &[String]) {
    for t in sizes {
        let v: Vec<usize> = t.split('x').map(|s| s.parse().unwrap()).collect();
        let m0 = Config::default().validate().unwrap();
        let basis = aeroplate::SineBasis { a: m0.length(), b: m0.width(), mx: v[0], my: v[1] };
        let model = m0.with_discretization(std::sync::Arc::new(basis), m0.retained());
        let t0 = Instant::now();
        let mats = model.discretization().assemble(model.structure()).unwrap();
        let w = aeroplate::system::structural::StructuralModes::compute(&mats, Some(6)).unwrap().omega;
        println!("sine {}x{}: {w:.5?} ({:.1}s)", v[0], v[1], t0.elapsed().as_secs_f64());
    }
}

/// The table of docs/spline.md: the built-in case's lowest six frequencies
/// vs refinement.
fn measure_convergence() {
    let m = Config::default().validate().unwrap();
    let solve = |s: SplineSpec| {
        let t = Instant::now();
        let (space, mats) = spline_mats(m.structure(), Edges::SSSS, s);
        let modes = modes(&space, &mats, 6, &LanczosOptions::default()).unwrap();
        (mats.dof(), modes.omega, t.elapsed().as_secs_f64(), modes.floors[0])
    };
    let reference = solve(SplineSpec { degree: 6, spans: 48, levels: 2, grading: 0.35 });
    println!("reference p6 s48 l2 g0.35: {:.5?}", reference.1);
    let rows: Vec<(usize, usize, usize, f64)> = vec![
        (4, 6, 0, 0.25),
        (4, 12, 0, 0.25),
        (4, 24, 0, 0.25),
        (4, 48, 0, 0.25),
        (4, 12, 1, 0.25),
        (4, 12, 2, 0.25),
        (4, 12, 3, 0.25),
        (4, 12, 2, 0.5),
        (4, 12, 2, 0.15),
        (3, 12, 2, 0.25),
        (5, 12, 2, 0.25),
        (6, 12, 2, 0.25),
        (4, 24, 2, 0.25),
        (5, 24, 2, 0.25),
        (5, 48, 2, 0.35),
    ];
    println!("| p | spans | levels | sigma | dof | omega_1 | rel. err 1 | max rel. err 1-6 | floor | time (s) |");
    for (p, s, l, g) in rows {
        let (dof, w, t, f) = solve(SplineSpec { degree: p, spans: s, levels: l, grading: g });
        let e1 = w[0] / reference.1[0] - 1.0;
        let e6 = w.iter().zip(&reference.1).map(|(a, b)| (a / b - 1.0).abs()).fold(0.0, f64::max);
        println!("| {p} | {s} | {l} | {g} | {dof} | {:.5} | {e1:.1e} | {e6:.1e} | {f:.0e} | {t:.2} |", w[0]);
    }
}

/// Lanczos against the dense solve of the same matrices (docs/spline.md).
fn measure_timings() {
    let m = Config::default().validate().unwrap();
    println!("| dof | Lanczos (s) | dense (s) | ratio | max rel. diff of 6 |");
    for (p, s) in [(4, 8), (4, 16), (4, 24), (4, 36), (4, 48)] {
        let spec = SplineSpec { degree: p, spans: s, levels: 1, grading: 0.5 };
        lanczos_against_dense(&spline_mats(m.structure(), Edges::SSSS, spec).1, 6);
    }
}

/// The structural solve behind the built-in case's converged Ma_c (the
/// default grading at 48 base spans, the 40 retained modes): Lanczos
/// against the dense solve of the same matrices (RESULTS.md).
fn measure_converged() {
    let m = Config::default().validate().unwrap();
    let spec = SplineSpec { spans: 48, ..SplineSpec::default() };
    lanczos_against_dense(&spline_mats(m.structure(), Edges::SSSS, spec).1, 40);
}

/// One table row: the lowest `k` modes of `mats` by Lanczos and by the
/// dense solve, their times, ratio and largest relative difference.
fn lanczos_against_dense(mats: &Matrices, k: usize) {
    let (k_op, m_op) = (mats.k.as_sparse().unwrap(), mats.m.as_sparse().unwrap());
    let t = Instant::now();
    let a = lowest_modes(k_op, m_op, k, &LanczosOptions::default()).unwrap();
    let tl = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let b = dense_modes(k_op, m_op, k).unwrap();
    let td = t.elapsed().as_secs_f64();
    let d = a.values.iter().zip(&b.values).map(|(x, y)| (x / y - 1.0).abs()).fold(0.0, f64::max);
    println!("| {} | {tl:.3} | {td:.2} | {:.0} | {d:.0e} |", mats.dof(), td / tl);
}

/// Mindlin on the built-in case (a/h = 100): spline vs the sine basis
/// (docs/spline.md).
fn measure_mindlin() {
    let mut c = Config::default();
    c.analysis.theory = Theory::Mindlin;
    let m = c.validate().unwrap();
    for (p, s, l) in [(4, 12, 2), (4, 24, 2), (5, 24, 2), (6, 24, 2), (6, 48, 2)] {
        let t = Instant::now();
        let (space, mats) =
            spline_mats(m.structure(), Edges::SSSS, SplineSpec { degree: p, spans: s, levels: l, grading: 0.25 });
        let modes = modes(&space, &mats, 6, &LanczosOptions::default()).unwrap();
        println!(
            "spline p{p} s{s} l{l}: dof {} {:.4?} ({:.2}s) res {:.0e}",
            mats.dof(),
            modes.omega,
            t.elapsed().as_secs_f64(),
            modes.residuals.iter().fold(0.0f64, |a, &b| a.max(b))
        );
    }
    for (mx, my) in [(24, 8), (48, 16)] {
        let mut c = c.clone();
        c.modes.x = Some(mx);
        c.modes.y = Some(my);
        c.modes.retained = None;
        let w: Vec<f64> =
            c.validate().unwrap().system().unwrap().natural_modes().iter().take(6).map(|n| n.omega).collect();
        println!("sine {mx}x{my}: {w:.4?}");
    }
}

/// The built-in case's critical Mach number on the spline discretization
/// (docs/spline.md).
fn measure_flutter() {
    let m = Config::default().validate().unwrap();
    for (p, s, l, k) in [(4, 12, 2, 20), (4, 12, 2, 40), (4, 12, 2, 80), (4, 24, 2, 40), (5, 24, 2, 40), (4, 12, 0, 40)]
    {
        let t = Instant::now();
        let spec = SplineSpec { degree: p, spans: s, levels: l, grading: 0.25 };
        let basis = aeroplate::discretization::spline::SplineBasis::new(m.structure(), Edges::SSSS, spec).unwrap();
        let dof = aeroplate::Discretization::dof(&basis, m.structure());
        let sys = m.with_discretization(std::sync::Arc::new(basis), Some(k)).system().unwrap();
        let ma = sys.critical_mach().unwrap().critical_mach;
        println!("p{p} s{s} l{l} k{k}: dof {dof} Ma_c {ma:.5?} ({:.2}s)", t.elapsed().as_secs_f64());
    }
    let t = Instant::now();
    let sine = m.system().unwrap().critical_mach().unwrap();
    println!("sine 48x16 (40 retained): {:?} ({:.2}s)", sine.critical_mach, t.elapsed().as_secs_f64());
}
