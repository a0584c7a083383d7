//! The large-deflection analyses on the built-in case (spline basis, 12
//! modes): one limit-cycle branch with 40 requested Mach numbers, whole
//! process (assembly, condensation, Hopf point, continuation, Floquet), and
//! 1000 periods of the nonlinear time response (DOP853) against the same run
//! on DOPRI5. Run: `cargo bench --bench nonlinear`; figures in docs/nonlinear.md.

use aeroplate::analysis::response::InitialState;
use aeroplate::linalg::ode::{integrate, integrate853, Tolerances};
use aeroplate::system::nonlinear::NonlinearSystem;
use aeroplate::Config;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn nonlinear(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let model = Config::default().validate().unwrap();
    let mut g = c.benchmark_group("nonlinear/built-in case, 12 modes");
    g.sample_size(10);
    let machs: Vec<f64> = (0..40).map(|k| 7.96 * (1.0 + 0.005 * k as f64)).collect();
    g.bench_function("lco branch, 40 Mach numbers, whole process", |b| {
        b.iter(|| black_box(model.lco(&machs, None).unwrap()))
    });
    let sys = NonlinearSystem::new(&model).unwrap();
    let hopf = sys.hopf(model.search().mach_min, model.search().mach_max).unwrap();
    let mach = 1.1 * hopf.mach;
    let period = 2.0 * std::f64::consts::PI / hopf.omega;
    let probe = model.probe_or_default(None).unwrap();
    g.bench_function("response, 1000 periods (DOP853)", |b| {
        b.iter(|| black_box(sys.response(mach, &InitialState::default(), 1000.0 * period, 1000, probe).unwrap()))
    });
    // The same right-hand side on the two pairs, at the response's tolerance.
    let n = sys.modes();
    let mut z0 = vec![0.0; 2 * n];
    z0[0] = 1e-5;
    let tol = Tolerances { rtol: 1e-8, atol: 1e-16, h_max: period, max_steps: 100_000_000 };
    for (name, eighth) in [("1000 periods, DOP853 pair", true), ("1000 periods, DOPRI5 pair", false)] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut d = sys.dynamics(mach);
                let rhs = |_: f64, z: &[f64], out: &mut [f64]| d.eval(z, out);
                let r = if eighth {
                    integrate853(rhs, 0.0, &z0, 1000.0 * period, tol, |_| true)
                } else {
                    integrate(rhs, 0.0, &z0, 1000.0 * period, tol, |_| true)
                };
                black_box(r.unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, nonlinear);
criterion_main!(benches);
