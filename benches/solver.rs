//! Criterion benchmarks of the hot paths: assembly, one dense eigenvalue
//! solve of the state matrix, one critical-Mach search (both sources of
//! eigenvalue slopes), a tracked Mach sweep against its eigen-solves alone,
//! a Fig. 4 study, the spline basis beside the sine basis, and the
//! converged critical Mach number on each.
//! Each benchmark's name says what it measures. Run: `cargo bench --bench solver`.

use aeroplate::analysis::flutter::Sensitivities;
use aeroplate::linalg::eigen::{faer_eigen, real_eigen};
use aeroplate::system::blocks::Blocks;
use aeroplate::Config;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;

/// The built-in case on the sine basis (48 x 16 -> 40), the paper's method.
fn sine() -> Config {
    let mut c = Config::default();
    c.discretization.kind = aeroplate::input::discretization::Kind::Sine;
    c
}

fn paper(mx: usize, my: usize) -> Config {
    let mut c = Config::default();
    c.modes.x = Some(mx);
    c.modes.y = Some(my);
    c.modes.retained = None;
    c
}

fn assembly(c: &mut Criterion) {
    // faer's own threads off: parallelism belongs to the study, over points.
    faer::set_global_parallelism(faer::Par::Seq);
    let model = paper(8, 4).validate().unwrap();
    c.bench_function("assembly/paper plate 8x4: matrices + structural modes + projection", |b| {
        b.iter(|| black_box(model.system().unwrap()))
    });
}

fn eigen_solve(c: &mut Criterion) {
    let mut g = c.benchmark_group("eigen solve/dense state matrix 2N x 2N, eigenvalues only");
    for (mx, my) in [(8, 4), (10, 10), (20, 20)] {
        let sys = paper(mx, my).validate().unwrap().system().unwrap();
        let a = sys.state_matrix(3.0);
        // aeroplate's solver (hqr up to a 100 x 100 matrix, faer above) and faer's alone.
        g.bench_with_input(BenchmarkId::new("aeroplate real_eigen, N", mx * my), &a, |b, a| {
            b.iter(|| black_box(real_eigen(a.as_ref(), false).unwrap()))
        });
        g.bench_with_input(BenchmarkId::new("faer evd_real, N", mx * my), &a, |b, a| {
            b.iter(|| black_box(faer_eigen(a.as_ref(), false).unwrap()))
        });
    }
    g.finish();
    let sys = paper(8, 4).validate().unwrap().system().unwrap();
    let blocks = Blocks::find(&sys);
    c.bench_function("eigen solve/paper plate 8x4 by independent blocks", |b| {
        b.iter(|| black_box(blocks.eigenvalues(&sys, 3.0).unwrap()))
    });
    // The same eigenvalues (upper half) with dlambda/dMa of every one of them
    // (first-order perturbation, one complex LU per eigenvalue).
    c.bench_function("eigen solve/paper plate 8x4 by independent blocks, with dlambda/dMa", |b| {
        b.iter(|| black_box(blocks.eigenvalues_with_slopes(&sys, 3.0).unwrap()))
    });
}

fn search(c: &mut Criterion) {
    let mut g = c.benchmark_group("critical Mach search/paper plate X-GPL, tolerance 1e-6");
    g.sample_size(10);
    for (mx, my) in [(8, 4), (12, 6), (20, 10)] {
        let sys = paper(mx, my).validate().unwrap().system().unwrap();
        g.bench_function(BenchmarkId::new("modes", format!("{mx}x{my}")), |b| {
            b.iter(|| black_box(sys.critical_mach().unwrap()))
        });
    }
    g.finish();
    // The 8 x 4 plate, both patterns, with the branches' slopes from
    // neighbouring samples (the default) or by first-order perturbation.
    let mut g = c.benchmark_group("critical Mach search/paper plate 8x4, slopes from");
    g.sample_size(20);
    for pattern in ["X", "O"] {
        let sys = paper(8, 4).with_value("gpl.pattern", pattern).unwrap().validate().unwrap().system().unwrap();
        for (name, how) in [
            ("neighbours", Sensitivities::Neighbours),
            ("neighbours + Newton slope (default)", Sensitivities::Refinement),
            ("perturbation", Sensitivities::Perturbation),
        ] {
            g.bench_function(BenchmarkId::new(name, pattern), |b| {
                b.iter(|| black_box(sys.critical_mach_using(how).unwrap()))
            });
        }
    }
    g.finish();
}

fn sweep(c: &mut Criterion) {
    // `aeroplate sweep --mach 1.5:6:0.01` on the built-in case (48 x 16 sine
    // modes, 40 retained): the tracked sweep against the 451 eigen-solves
    // with eigenvectors it needs, on an assembled system.
    let sys = sine().validate().unwrap().system().unwrap();
    let machs: Vec<f64> = (0..=450).map(|i| 1.5 + 0.01 * i as f64).collect();
    let mut g = c.benchmark_group("sweep/built-in case, 451 Mach numbers 1.5:6:0.01");
    g.sample_size(10);
    g.bench_function("eigen-solves with eigenvectors alone", |b| {
        b.iter(|| {
            for &m in &machs {
                black_box(sys.spectrum(m, true).unwrap());
            }
        })
    });
    g.bench_function("tracked branches (track_branches)", |b| {
        b.iter(|| black_box(sys.track_branches(&machs).unwrap()))
    });
    g.finish();
}

fn fig4_study(c: &mut Criterion) {
    // The paper's Fig. 4: 2 patterns x 26 weight fractions (0..1 %), the
    // critical Mach number of each, on the 8 x 4 plate; 1 thread vs 2.
    use aeroplate::studies::study::{Axis, Compute, Study};
    let mut g = c.benchmark_group("Fig. 4 study/2 patterns x 26 weight fractions, 8x4 modes");
    g.sample_size(10);
    for threads in [1usize, 2] {
        let axes =
            vec![Axis::parse("gpl.weight_fraction=0.0:0.01:0.0004").unwrap(), Axis::parse("gpl.pattern=X,O").unwrap()];
        let study = Study::new(&paper(8, 4).validate().unwrap(), axes, Compute::CriticalMach, Some(threads)).unwrap();
        g.bench_function(BenchmarkId::new("threads", threads), |b| {
            b.iter(|| study.run(|p| drop(black_box(p))).unwrap())
        });
    }
    g.finish();
}

/// The spline basis on the built-in case (40 retained modes): assembly +
/// Lanczos + sparse projections, and one critical-Mach search (refined in
/// the whole space); beside the
/// sine basis' 48 x 16 -> 40 (its 0.2 % extrapolation's top level).
fn spline(c: &mut Criterion) {
    let mut g = c.benchmark_group("spline basis/built-in case, 40 retained modes");
    g.sample_size(10);
    let mut cfg = Config::default();
    cfg.discretization.kind = aeroplate::input::discretization::Kind::Spline;
    let model = cfg.validate().unwrap();
    g.bench_function("system: sparse assembly + Lanczos + projections", |b| {
        b.iter(|| black_box(model.system().unwrap()))
    });
    let sys = model.system().unwrap();
    g.bench_function("critical Mach search", |b| b.iter(|| black_box(sys.critical_mach().unwrap())));
    let sine = sine().validate().unwrap();
    g.bench_function("sine 48x16 -> 40 system (dense eigen-solve of 768 x 768)", |b| {
        b.iter(|| black_box(sine.system().unwrap()))
    });
    g.finish();
}

/// The built-in case's converged Ma_c with its report: the spline basis at
/// 48 base spans (levels 12, 24, 36, 48 on scaled meshes, each refined in
/// the whole space; reported relative error 6.2e-6), the same reached by
/// the default `kind = "auto"` (grown to 48 spans without the 12-span report),
/// beside the sine basis' default report (48 x 16 -> 40, extrapolated to
/// 0.19 %).
fn converged(c: &mut Criterion) {
    use aeroplate::studies::convergence::{critical_mach_converged, critical_mach_to_target};
    let mut g = c.benchmark_group("converged critical Mach, built-in case");
    g.sample_size(10);
    let mut cfg = Config::default();
    cfg.discretization.kind = aeroplate::input::discretization::Kind::Spline;
    cfg.discretization.spans = Some(48);
    let spline = cfg.validate().unwrap();
    g.bench_function("spline 48 spans (report 6.2e-6)", |b| {
        b.iter(|| black_box(critical_mach_converged(&spline).unwrap()))
    });
    let auto = Config::default().validate().unwrap();
    g.bench_function("auto: spline grown to 48 spans (report 6.2e-6)", |b| {
        b.iter(|| black_box(critical_mach_to_target(&auto).unwrap()))
    });
    let sine = sine().validate().unwrap();
    g.bench_function("sine 48x16 -> 40 (report 0.19 %)", |b| {
        b.iter(|| black_box(critical_mach_converged(&sine).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, assembly, eigen_solve, search, sweep, fig4_study, spline, converged);
criterion_main!(benches);
