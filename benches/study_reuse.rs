//! The Fig. 8-type gain study (the built-in case, 48 x 16 sine modes, 40
//! retained, `control.kd = 0:3e5:15000`, 21 points, convergence reports
//! on, one worker thread) with the structure shared among its points
//! against the same study building every point and level from scratch.
//! Run: `cargo bench --bench study_reuse`; figures in benches/compare/RESULTS.md.

use aeroplate::studies::study::{Axis, Compute, Study};
use aeroplate::Config;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn kd_study(reuse: bool) -> Study {
    let axes = vec![Axis::parse("control.kd=0:3e5:15000").unwrap()];
    let mut sine = Config::default();
    sine.discretization.kind = aeroplate::input::discretization::Kind::Sine;
    Study::new(&sine.validate().unwrap(), axes, Compute::CriticalMach, Some(1))
        .unwrap()
        .with_convergence(true)
        .with_reuse(reuse)
}

fn run(s: &Study) {
    s.run(|p| {
        black_box(p);
    })
    .unwrap();
}

fn study_reuse(c: &mut Criterion) {
    // faer's own threads off: parallelism belongs to the study, over points.
    faer::set_global_parallelism(faer::Par::Seq);
    let mut g = c.benchmark_group("study/control.kd=0:3e5:15000, 21 points, convergence, 1 thread");
    g.sample_size(10);
    for (name, reuse) in [("structure shared", true), ("every point from scratch", false)] {
        let s = kd_study(reuse);
        g.bench_function(name, |b| b.iter(|| run(&s)));
    }
    g.finish();
}

criterion_group!(benches, study_reuse);
criterion_main!(benches);
