//! The tensor-product B-spline discretization (crates/core/src/spline,
//! docs/spline.md) against closed forms, the classical tables, the sine
//! basis and a dense eigen-solve.

use aeroplate::discretization::spline::assembly::geometric_stiffness;
use aeroplate::discretization::spline::labels::modes as spline_modes;
use aeroplate::discretization::spline::{Edges, SplineBasis, SplineSpace, SplineSpec};
use aeroplate::linalg::lanczos::{dense_modes, lowest_modes, LanczosOptions};
use aeroplate::linalg::op::Op;
use aeroplate::model::structure::Structure;
use aeroplate::{Config, Discretization, Matrices, Model, Pattern, Theory};
use aeroplate_suite::{isotropic_plate, table1};
use std::f64::consts::PI;
use std::time::Instant;

/// The spline matrices of `s` with edges `edges` on the space of `spec`,
/// and that space.
fn spline_mats(s: &Structure, edges: Edges, spec: SplineSpec) -> (SplineSpace, Matrices) {
    let basis = SplineBasis::new(s, edges, spec).unwrap();
    let mats = basis.assemble(s).unwrap();
    (basis.space, mats)
}

/// The sparse storage of a spline operator.
fn sparse(a: &Op) -> &faer::sparse::SparseColMat<usize, f64> {
    a.as_sparse().expect("spline operators are sparse")
}

/// An isotropic square plate a = 1 m, h = 0.01 m, nu given, no patch.
fn iso_square(nu: f64) -> Model {
    let mut c = isotropic_plate(1.0, 0.01, 4, 4, true);
    c.matrix.poisson_ratio = nu;
    c.validate().unwrap()
}

/// sqrt(D / (rho h)) of a homogeneous model.
fn plate_speed(m: &Model) -> f64 {
    (m.laminate().d[(0, 0)] / m.laminate().i0).sqrt()
}

fn spec(degree: usize, spans: usize) -> SplineSpec {
    SplineSpec { degree, spans, levels: 0, grading: 0.25 }
}

/// Omega = omega a^2 sqrt(rho h / D) of the lowest `k` modes.
fn leissa(edges: &str, k: usize, s: SplineSpec) -> Vec<f64> {
    let m = iso_square(0.3);
    let (space, mats) = spline_mats(m.structure(), edges.parse().unwrap(), s);
    let modes = spline_modes(&space, &mats, k, &LanczosOptions::default()).unwrap();
    modes.omega.iter().map(|w| w / plate_speed(&m)).collect()
}

/// Closed form of the SSSS isotropic plate: omega_mn = pi^2 ((m/a)^2 + (n/b)^2)
/// sqrt(D / (rho h)) (Leissa 1969, eq. 4.20), the lowest `k` with their (m, n).
fn navier(a: f64, b: f64, k: usize) -> Vec<(f64, (usize, usize))> {
    let mut v: Vec<(f64, (usize, usize))> = (1..12)
        .flat_map(|m| (1..12).map(move |n| (m, n)))
        .map(|(m, n)| (PI * PI * ((m as f64 / a).powi(2) + (n as f64 / b).powi(2)), (m, n)))
        .collect();
    v.sort_by(|x, y| x.0.total_cmp(&y.0));
    v.truncate(k);
    v
}

#[test]
fn ssss_isotropic_plate_equals_the_closed_form() {
    // The paper's 0.6 x 0.4 plate, isotropic epoxy, no patch (MODEL.md section 2).
    let mut c = isotropic_plate(0.6, 0.006, 4, 4, true);
    c.plate.width = 0.4;
    let m = c.validate().unwrap();
    let (space, mats) = spline_mats(m.structure(), Edges::SSSS, spec(5, 40));
    let modes = spline_modes(&space, &mats, 8, &LanczosOptions::default()).unwrap();
    let exact = navier(0.6, 0.4, 8);
    for (i, (w, (ex, pq))) in modes.omega.iter().zip(&exact).enumerate() {
        let rel = w / (ex * plate_speed(&m)) - 1.0;
        assert!(rel.abs() < 1e-10, "mode {i} {pq:?}: relative error {rel:e}");
        assert_eq!(modes.labels[i], *pq, "mode {i}");
        assert!(modes.residuals[i] < 1e-8, "mode {i}: residual {:e}", modes.residuals[i]);
    }
}

/// |ours - printed| within half a unit of the printed last digit (`slack`
/// units where a table's Ritz value is known to sit above the converged one).
fn to_printed_digits(name: &str, ours: &[f64], printed: &[f64], slack: &[f64]) {
    for (i, ((o, p), s)) in ours.iter().zip(printed).zip(slack).enumerate() {
        assert!((o - p).abs() <= s * 0.5e-3, "{name} mode {}: {o:.5} vs printed {p}", i + 1);
    }
}

#[test]
fn leissa_square_plates_to_the_printed_digits() {
    // Omega = omega a^2 sqrt(rho h / D), nu = 0.3 (Leissa 1969, NASA SP-160,
    // Tables 4.23, 4.35, 4.50; the converged digits as in Bardell 1992, J.
    // Sound Vib. 151(2)). Edges x = 0, y = 0, x = a, y = b.
    to_printed_digits("CCCC", &leissa("CCCC", 4, spec(5, 24)), &[35.985, 73.394, 73.394, 108.217], &[1.0; 4]);
    // C on the two adjacent edges x = 0 and y = 0. Mode 2 converges to
    // 60.53848 (unchanged from 24 to 64 spans): the table's 60.539 is a Ritz
    // upper bound 5.2e-4 above it, just outside half a unit.
    to_printed_digits("CCSS", &leissa("CCSS", 2, spec(5, 24)), &[27.054, 60.539], &[1.0, 1.1]);
    to_printed_digits("SFSF", &leissa("SFSF", 4, spec(5, 24)), &[9.631, 16.135, 36.726, 38.945], &[1.0; 4]);
    // The cantilever's clamped-free corners are singular: 48 spans.
    to_printed_digits("CFFF", &leissa("CFFF", 4, spec(5, 48)), &[3.471, 8.506, 21.284, 27.199], &[1.0; 4]);
    // FFFF: three rigid-body modes (omega = 0 up to rounding; the negative
    // shift keeps K - sigma M positive definite), then Leissa's 13.468, 19.596, 24.270.
    let f = leissa("FFFF", 6, spec(5, 24));
    assert!(f[..3].iter().all(|w| w.abs() < 1e-3), "{f:?}");
    to_printed_digits("FFFF", &f[3..], &[13.468, 19.596, 24.270], &[1.0; 3]);
    // The same plates turned over give the same numbers.
    let a = leissa("SSCC", 2, spec(5, 24));
    let b = leissa("CCSS", 2, spec(5, 24));
    assert!(a.iter().zip(&b).all(|(x, y)| (x / y - 1.0).abs() < 1e-10));
}

#[test]
fn mindlin_splines_reproduce_song_and_the_thick_plate() {
    // Song, Kitipornchai, Yang 2017 (Compos. Struct. 159), Table 1 pure epoxy
    // row, FSDT, kappa = 5/6, rotary inertia (tests/mindlin.rs, data/table1.csv).
    let m = table1(Theory::Mindlin, Pattern::X, 0.0).validate().unwrap();
    let (space, mats) = spline_mats(m.structure(), Edges::SSSS, spec(4, 12));
    let modes = spline_modes(&space, &mats, 8, &LanczosOptions::default()).unwrap();
    let song = [((1, 1), 0.0584), ((2, 1), 0.1391), ((2, 2), 0.2132), ((3, 1), 0.2595), ((3, 2), 0.3251)];
    for (pq, s) in song {
        let i = modes.labels.iter().position(|&l| l == pq).expect("mode present");
        let o = m.omega_bar(modes.omega[i]);
        assert_eq!(format!("{o:.4}"), format!("{s:.4}"), "mode {pq:?}: {o:.6}");
    }
    // Mindlin's thick isotropic SS square, a/h = 10, nu = 0.3, kappa = 5/6:
    // omega a^2 sqrt(rho h / D) / pi^2 = 1.9317 (Mindlin, Schacknow, Deresiewicz 1956).
    let mut c = isotropic_plate(1.0, 0.1, 4, 4, true);
    c.matrix.poisson_ratio = 0.3;
    c.analysis.theory = Theory::Mindlin;
    let m = c.validate().unwrap();
    let (space, mats) = spline_mats(m.structure(), Edges::SSSS, spec(4, 12));
    let modes = spline_modes(&space, &mats, 1, &LanczosOptions::default()).unwrap();
    let lam = modes.omega[0] / plate_speed(&m) / (PI * PI);
    assert!((lam - 1.9317).abs() < 0.5e-4, "frequency parameter {lam:.6} vs 1.9317");
}

#[test]
fn lanczos_equals_the_dense_solve() {
    // The built-in case (patch, Kirchhoff) and its Mindlin twin on small
    // graded spaces: the lowest 12 by both solvers, to 1e-10.
    for theory in [Theory::Kirchhoff, Theory::Mindlin] {
        let mut c = Config::default();
        c.analysis.theory = theory;
        c.control = None;
        let m = c.validate().unwrap();
        let s = SplineSpec { degree: 4, spans: 6, levels: 1, grading: 0.5 };
        let (_, mats) = spline_mats(m.structure(), "CFSS".parse().unwrap(), s);
        let k = 12;
        let dense = dense_modes(sparse(&mats.k), sparse(&mats.m), k).unwrap();
        let pairs = lowest_modes(sparse(&mats.k), sparse(&mats.m), k, &LanczosOptions::default()).unwrap();
        assert!(pairs.dimension < mats.dof(), "{} of {}", pairs.dimension, mats.dof());
        // Phi^T M Phi = I.
        let cols: Vec<Vec<f64>> = (0..k).map(|c| (0..mats.dof()).map(|r| pairs.vectors[(r, c)]).collect()).collect();
        for a in 0..k {
            for b in 0..k {
                let g = form(&mats.m, &cols[a], &cols[b]);
                assert!(
                    (g - if a == b { 1.0 } else { 0.0 }).abs() < 1e-12,
                    "{theory:?} (Phi^T M Phi)[{a},{b}] = {g:e}"
                );
            }
        }
        for i in 0..k {
            let (a, b) = (pairs.values[i], dense.values[i]);
            assert!((a / b - 1.0).abs() < 1e-10, "{theory:?} mode {i}: {a} vs {b}");
            assert!(pairs.residuals[i] < 1e-8, "{theory:?} mode {i}: residual {:e}", pairs.residuals[i]);
            // Same shapes up to sign (simple eigenvalues here): |phi_s^T M phi_d| = 1.
            let (x, y): (Vec<f64>, Vec<f64>) =
                (0..mats.dof()).map(|r| (pairs.vectors[(r, i)], dense.vectors[(r, i)])).unzip();
            let mut my = vec![0.0; y.len()];
            mats.m.apply(&y, &mut my);
            let c: f64 = x.iter().zip(&my).map(|(a, b)| a * b).sum();
            assert!((c.abs() - 1.0).abs() < 1e-8, "{theory:?} mode {i}: overlap {c}");
        }
    }
}

#[test]
fn lanczos_on_ten_thousand_coordinates() {
    // About 10^4 coordinates, lowest 20 modes, against Navier's closed forms.
    // Kirchhoff, 9604 coordinates (degree 4, 96 spans). (A residual cannot go
    // below its rounding floor eps || |K| |phi| || / ||K phi||, ~4e-10 here and
    // growing like spans^3: the solver's polishing step reaches a few floors.)
    let mut c = isotropic_plate(0.6, 0.006, 4, 4, true);
    c.plate.width = 0.4;
    let m = c.validate().unwrap();
    let t = Instant::now();
    let (space, mats) = spline_mats(m.structure(), Edges::SSSS, spec(4, 96));
    assert_eq!(mats.dof(), 98 * 98);
    let modes = spline_modes(&space, &mats, 20, &LanczosOptions::default()).unwrap();
    let exact = navier(0.6, 0.4, 20);
    for (i, (w, (ex, pq))) in modes.omega.iter().zip(&exact).enumerate() {
        let (r, f) = (modes.residuals[i], modes.floors[i]);
        assert!(r < 1e-8, "mode {i}: residual {r:e}, floor {f:e}");
        assert!((w / (ex * plate_speed(&m)) - 1.0).abs() < 1e-7, "mode {i}");
        assert_eq!(modes.labels[i], *pq);
    }
    eprintln!(
        "Kirchhoff 9604: {:.1}s, max residual {:.1e}",
        t.elapsed().as_secs_f64(),
        modes.residuals.iter().fold(0.0f64, |a, &b| a.max(b))
    );
    // Mindlin (a second-order system: a lower floor), 10324 coordinates, a/h = 10:
    // every residual below 1e-8.
    let mut c = isotropic_plate(1.0, 0.1, 4, 4, true);
    c.matrix.poisson_ratio = 0.3;
    c.analysis.theory = Theory::Mindlin;
    let m = c.validate().unwrap();
    let t = Instant::now();
    let (space, mats) = spline_mats(m.structure(), Edges::SSSS, spec(4, 56));
    assert_eq!(mats.dof(), 58 * 58 + 2 * 60 * 58);
    let modes = spline_modes(&space, &mats, 20, &LanczosOptions::default()).unwrap();
    for (i, r) in modes.residuals.iter().enumerate() {
        assert!(*r < 1e-8, "Mindlin mode {i}: residual {r:e}");
    }
    let lam = modes.omega[0] / plate_speed(&m) / (PI * PI);
    assert!((lam - 1.9317).abs() < 0.5e-4, "frequency parameter {lam:.6} vs 1.9317");
    eprintln!(
        "Mindlin 10324: {:.1}s, max residual {:.1e}",
        t.elapsed().as_secs_f64(),
        modes.residuals.iter().fold(0.0f64, |a, &b| a.max(b))
    );
}

#[test]
fn geometric_stiffness_buckles_at_the_classical_load() {
    // SSSS isotropic plate under uniform compression Nx: N_cr = k pi^2 D / b^2,
    // k = min_m (m b/a + a/(m b))^2 (MODEL.md section 11; Timoshenko & Gere
    // 1961, section 9.2). K phi = s (-Kg) phi with Kg(Nx = -1).
    for (a, b) in [(0.4, 0.4), (0.6, 0.4), (1.0, 0.4)] {
        let mut c = isotropic_plate(a, 0.006, 4, 4, true);
        c.plate.width = b;
        let m = c.validate().unwrap();
        let (space, mats) = spline_mats(m.structure(), Edges::SSSS, spec(5, 24));
        let kg = geometric_stiffness(&space, 1.0, 0.0, 0.0);
        let s = lowest_modes(sparse(&mats.k), &kg, 1, &LanczosOptions::default()).unwrap().values[0];
        let k = (1..6).map(|m| (m as f64 * b / a + a / (m as f64 * b)).powi(2)).fold(f64::INFINITY, f64::min);
        let exact = k * PI * PI * m.laminate().d[(0, 0)] / (b * b);
        assert!((s / exact - 1.0).abs() < 1e-8, "a/b = {}: {s} vs {exact}", a / b);
    }
}

#[test]
fn patch_case_converges_below_the_sine_basis() {
    // The built-in case (Config::default(): the paper's Section 4.3 plate and
    // PZT patch, MODEL.md section 8). Its limit omega_1 = 597.5049 +- 0.0005
    // rad/s is the Richardson extrapolation of docs/spline.md's sequences.
    let limit = 597.5049;
    let m = Config::default().validate().unwrap();
    let solve = |s: SplineSpec| {
        let (space, mats) = spline_mats(m.structure(), Edges::SSSS, s);
        spline_modes(&space, &mats, 6, &LanczosOptions::default()).unwrap()
    };
    let def = solve(SplineSpec::default());
    assert!((def.omega[0] / limit - 1.0).abs() < 3e-5, "default: {}", def.omega[0]);
    assert_eq!(def.labels, vec![(1, 1), (2, 1), (1, 2), (3, 1), (2, 2), (3, 2)]);
    // Uniform spans: the patch corners' singularity caps the order near 1.45 in h.
    let e: Vec<f64> = [12, 24, 48].iter().map(|&n| solve(spec(4, n)).omega[0] / limit - 1.0).collect();
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 1.3 && order < 1.6, "uniform order {order:.3} ({e:?})");
    }
    // Geometric grading toward the patch edges: each of the first two levels
    // divides the error by more than 3.
    let g: Vec<f64> = (0..3)
        .map(|l| solve(SplineSpec { degree: 4, spans: 12, levels: l, grading: 0.25 }).omega[0] / limit - 1.0)
        .collect();
    assert!(g[0] / g[1] > 3.0 && g[1] / g[2] > 3.0, "levels: {g:?}");
    // The sine basis: Rayleigh-Ritz upper bounds of the same functional
    // (spline_and_sine_bases_share_the_physics), above the spline values, with
    // the same labels, and errors against the spline limit that fall like
    // a power of the modes (order ~1, a series whose w_xx jumps).
    let mut es = Vec::new();
    for (mx, my) in [(24, 8), (48, 16)] {
        let mut c = Config::default();
        c.modes.x = Some(mx);
        c.modes.y = Some(my);
        c.modes.retained = None;
        let modes = c.validate().unwrap().system().unwrap().natural_modes();
        for (i, n) in modes.iter().take(6).enumerate() {
            assert!(n.omega > def.omega[i], "sine {mx}x{my} mode {i}");
            assert_eq!((n.p, n.q), def.labels[i], "sine {mx}x{my} mode {i}");
        }
        es.push(modes[0].omega / limit - 1.0);
    }
    let order = (es[0] / es[1]).log2();
    assert!(order > 0.9 && order < 1.3, "sine order {order:.3} ({es:?})");
}

#[test]
fn flutter_on_splines_meets_the_extrapolated_sine_value() {
    // The built-in case's critical Mach number: the sine basis gives 8.0066 on
    // 48 x 16 modes and extrapolates to 7.912 +- 0.015 (crates/core/src/config.rs,
    // DEFAULT_MODES; 72 x 24 extrapolates to 7.910 +- 0.008). The default
    // spline space reduced to the same 40 structural modes lands inside
    // that band without any extrapolation.
    // Through the real path: `[discretization] kind = "spline"` behind the
    // Discretization trait (Lanczos modes, sparse projections).
    let mut cfg = Config::default();
    cfg.discretization.kind = aeroplate::input::discretization::Kind::Spline;
    let sys = cfg.validate().unwrap().system().unwrap();
    assert_eq!(sys.dof(), 40);
    let ma = sys.critical_mach().unwrap().critical_mach.expect("flutter in range");
    assert!((ma - 7.912).abs() < 0.015, "spline Ma_c = {ma}");
    assert!((ma - 7.910).abs() < 0.008, "spline Ma_c = {ma}");
    // Stable just below, unstable just above (max Re(lambda) changes sign).
    let g = |mach: f64| sys.eigenvalues(mach).unwrap().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    assert!(g(ma - 0.01) <= 1e-9 * sys.modes().omega[0] && g(ma + 0.01) > 0.0);
}

#[test]
fn stiffness_and_mass_are_the_energies_with_d16_d26() {
    // c^T K c = int kappa^T D kappa dA (+ patch Z3 c on its footprint) and
    // c^T M c = int (I0 + rho_p h_p on the patch) w^2 dA for a random c, with
    // D16, D26 != 0 (MODEL.md section 10) and CFSC edges; the integrals by
    // Gauss quadrature per knot span from the B-spline values alone.
    let mut m = Config::default().validate().unwrap().structure().clone();
    let d = m.laminate.d;
    m.laminate.d[(0, 2)] = 0.3 * d[(0, 0)];
    m.laminate.d[(2, 0)] = 0.3 * d[(0, 0)];
    m.laminate.d[(1, 2)] = -0.2 * d[(1, 1)];
    m.laminate.d[(2, 1)] = -0.2 * d[(1, 1)];
    let (space, mats) =
        spline_mats(&m, "CFSC".parse().unwrap(), SplineSpec { degree: 4, spans: 5, levels: 1, grading: 0.4 });
    let sp = &space;
    let n = mats.dof();
    let mut state = 7u64;
    let c: Vec<f64> = (0..n)
        .map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    let patch = m.patches[0];
    let z3 = patch.z3(m.thickness);
    let cp = [[patch.c11, patch.c12, 0.0], [patch.c12, patch.c11, 0.0], [0.0, 0.0, patch.c66]];
    let (mut u, mut t) = (0.0, 0.0);
    let w = &sp.fields[0];
    for (_, x0, x1) in sp.bx.spans() {
        for (_, y0, y1) in sp.by.spans() {
            let on_patch = {
                let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
                xm > patch.rect.x[0] && xm < patch.rect.x[1] && ym > patch.rect.y[0] && ym < patch.rect.y[1]
            };
            for (x, wx) in aeroplate_suite::rule(x0, x1, 1, 6) {
                let (vx, dx, ddx) = (sp.bx.all(x, 0), sp.bx.all(x, 1), sp.bx.all(x, 2));
                for (y, wy) in aeroplate_suite::rule(y0, y1, 1, 6) {
                    let (vy, dy, ddy) = (sp.by.all(y, 0), sp.by.all(y, 1), sp.by.all(y, 2));
                    let (mut f, mut fxx, mut fyy, mut fxy) = (0.0, 0.0, 0.0, 0.0);
                    for i in w.x.clone() {
                        for j in w.y.clone() {
                            let a = c[w.index(i, j)];
                            f += a * vx[i] * vy[j];
                            fxx += a * ddx[i] * vy[j];
                            fyy += a * vx[i] * ddy[j];
                            fxy += a * dx[i] * dy[j];
                        }
                    }
                    let kappa = [fxx, fyy, 2.0 * fxy];
                    let mut e = 0.0;
                    for a in 0..3 {
                        for b in 0..3 {
                            let mut cab = m.laminate.d[(a, b)];
                            if on_patch {
                                cab += z3 * cp[a][b];
                            }
                            e += kappa[a] * cab * kappa[b];
                        }
                    }
                    let rho = m.laminate.i0 + if on_patch { patch.density * patch.thickness } else { 0.0 };
                    u += wx * wy * e;
                    t += wx * wy * rho * f * f;
                }
            }
        }
    }
    let (ku, mt) = (form(&mats.k, &c, &c), form(&mats.m, &c, &c));
    assert!((ku / u - 1.0).abs() < 1e-12, "c^T K c = {ku:e}, energy {u:e}");
    assert!((mt / t - 1.0).abs() < 1e-12, "c^T M c = {mt:e}, {t:e}");
    // K stays symmetric with D16, D26.
    let kd = mats.k.to_dense();
    let asym = (0..n)
        .flat_map(|r| (0..n).map(move |q| (r, q)))
        .map(|(r, q)| (kd[(r, q)] - kd[(q, r)]).abs())
        .fold(0.0, f64::max);
    let big = (0..n).map(|r| kd[(r, r)].abs()).fold(0.0, f64::max);
    assert!(asym <= 1e-13 * big);
}

/// x^T A y.
fn form(a: &Op, x: &[f64], y: &[f64]) -> f64 {
    let mut ay = vec![0.0; y.len()];
    a.apply(y, &mut ay);
    x.iter().zip(&ay).map(|(a, b)| a * b).sum()
}

#[test]
fn spline_and_sine_bases_share_the_physics() {
    // The L2 projections c_n of the sine modes W_n = sin(i pi x/a) sin(j pi y/b)
    // into a fine spline space carry the sine basis' matrices: c_m^T K c_n =
    // K_mn (plate and patch bending, MODEL.md sections 2-3), M, Ax, Ad, K2, F and
    // the sensor row, for Kirchhoff and Mindlin, with the built-in patch
    // (off-centre here, and a sensor off the symmetry lines, so nothing
    // vanishes by symmetry).
    use aeroplate::discretization::spline::integrals::sine_moments;
    for theory in [Theory::Kirchhoff, Theory::Mindlin] {
        let mut c = Config::default();
        c.analysis.theory = theory;
        c.patch.as_mut().unwrap().first_mut().x = [0.13, 0.29];
        c.patch.as_mut().unwrap().first_mut().y = [0.05, 0.21];
        c.control = Some(aeroplate::input::config::ControlConfig {
            kd: 2.0e5,
            ka: 0.0,
            sensor: Some(aeroplate::input::config::SensorConfig::Point([0.17, 0.11])),
            ..Default::default()
        });
        c.modes.x = Some(3);
        c.modes.y = Some(3);
        c.modes.retained = None;
        let m = c.validate().unwrap();
        let sine = m.discretization().assemble(m.structure()).unwrap();
        let (sine_m, sine_k, sine_ad, sine_ax, sine_kp) =
            (sine.m.to_dense(), sine.k.to_dense(), sine.ad.to_dense(), sine.ax.to_dense(), sine.kp.to_dense());
        let s = SplineSpec { degree: 5, spans: 24, levels: 1, grading: 0.5 };
        let (space, sp) = spline_mats(m.structure(), Edges::SSSS, s);
        let space = &space;
        // Ay is the aerodynamic shape of flow along y (a 90 degree flow angle).
        let mut along_y = m.structure().clone();
        along_y.flow_angle = 90.0;
        let ay_op = spline_mats(&along_y, Edges::SSSS, s).1.ax;
        let (sx, sy) = (sine_moments(&space.bx, 0.6, 3), sine_moments(&space.by, 0.4, 3));
        // Project each field of each sine coordinate: w ~ sin sin, phi_x ~ cos sin,
        // phi_y ~ sin cos (mindlin.rs). The cosines' moments by quadrature here.
        let gram = |f: aeroplate::discretization::spline::Field| {
            let fs = space.field(f).unwrap();
            let t = aeroplate::discretization::spline::assembly::Term {
                row: f,
                col: f,
                coef: 1.0,
                region: aeroplate::discretization::spline::assembly::Region::Plate,
                dx: [0, 0],
                dy: [0, 0],
            };
            (
                fs.clone(),
                aeroplate::discretization::spline::assembly::assemble_terms(
                    space,
                    &aeroplate::discretization::spline::assembly::Tables::new(space, &[]),
                    &[t],
                ),
            )
        };
        let cos_moments = |basis: &aeroplate::discretization::spline::bspline::BSplineBasis, len: f64, k: usize| {
            // Gauss per knot span (the functions are polynomials there).
            let mut out = vec![0.0; basis.len()];
            for (_, u0, u1) in basis.spans() {
                for (x, w) in aeroplate_suite::rule(u0, u1, 1, 16) {
                    let v = basis.all(x, 0);
                    out.iter_mut().zip(&v).for_each(|(o, v)| *o += w * v * (k as f64 * PI * x / len).cos());
                }
            }
            out
        };
        let n = sine.labels.len();
        let mut proj = vec![vec![0.0; sp.dof()]; n];
        for (cidx, p) in proj.iter_mut().enumerate() {
            let (i, j) = sine.labels[cidx];
            let field = if theory == Theory::Kirchhoff {
                aeroplate::discretization::spline::Field::W
            } else {
                [
                    aeroplate::discretization::spline::Field::W,
                    aeroplate::discretization::spline::Field::PhiX,
                    aeroplate::discretization::spline::Field::PhiY,
                ][cidx / 9]
            };
            let (fs, g) = gram(field);
            let (mx, my): (Vec<f64>, Vec<f64>) = match field {
                aeroplate::discretization::spline::Field::W => (
                    (0..space.bx.len()).map(|r| sx[(i - 1, r)]).collect(),
                    (0..space.by.len()).map(|r| sy[(j - 1, r)]).collect(),
                ),
                aeroplate::discretization::spline::Field::PhiX => {
                    (cos_moments(&space.bx, 0.6, i), (0..space.by.len()).map(|r| sy[(j - 1, r)]).collect())
                }
                aeroplate::discretization::spline::Field::PhiY => {
                    ((0..space.bx.len()).map(|r| sx[(i - 1, r)]).collect(), cos_moments(&space.by, 0.4, j))
                }
                f => unreachable!("a symmetric plate has no {f:?} field"),
            };
            let mut rhs = faer::Mat::<f64>::zeros(sp.dof(), 1);
            for a in fs.x.clone() {
                for b in fs.y.clone() {
                    rhs[(fs.index(a, b), 0)] = mx[a] * my[b];
                }
            }
            // The Gram of the block is singular outside it: add the identity there.
            let mut trip = Vec::new();
            for t in g.triplet_iter() {
                trip.push(faer::sparse::Triplet::new(t.row, t.col, *t.val));
            }
            for r in (0..sp.dof()).filter(|&r| r < fs.offset || r >= fs.offset + fs.len()) {
                trip.push(faer::sparse::Triplet::new(r, r, 1.0));
            }
            let g = faer::sparse::SparseColMat::<usize, f64>::try_new_from_triplets(sp.dof(), sp.dof(), &trip).unwrap();
            use faer::linalg::solvers::Solve;
            g.sp_cholesky(faer::Side::Lower).unwrap().solve_in_place(rhs.as_mut());
            *p = (0..sp.dof()).map(|r| rhs[(r, 0)]).collect();
        }
        let check = |name: &str, a: &Op, b: &faer::Mat<f64>, tol: f64| {
            for r in 0..n {
                for c in 0..n {
                    let scale = (b[(r, r)].abs() * b[(c, c)].abs()).sqrt().max(1e-300);
                    let (x, y) = (form(a, &proj[r], &proj[c]), b[(r, c)]);
                    assert!((x - y).abs() <= tol * scale, "{theory:?} {name}[{r},{c}]: spline {x:e} sine {y:e}");
                }
            }
        };
        check("M", &sp.m, &sine_m, 1e-9);
        check("K", &sp.k, &sine_k, 1e-6);
        check("Ad", &sp.ad, &sine_ad, 1e-9);
        // Kp = Kd K2 W0^T is rank one: scale by its largest entry.
        let kpmax =
            (0..n).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| sine_kp[(r, c)].abs()).fold(0.0, f64::max);
        for r in 0..n {
            for c in 0..n {
                let (x, y) = (form(&sp.kp, &proj[r], &proj[c]), sine_kp[(r, c)]);
                assert!((x - y).abs() <= 1e-6 * kpmax, "{theory:?} Kp[{r},{c}]: {x:e} vs {y:e}");
            }
        }
        // Ax is zero on its diagonal: scale by the M-sized sqrt(Ad_rr Ad_cc) pi / a.
        for r in 0..n {
            for c in 0..n {
                if sine.is_w[r] && sine.is_w[c] {
                    let scale = (sine_ad[(r, r)] * sine_ad[(c, c)]).sqrt() * PI / 0.6;
                    let (x, y) = (form(&sp.ax, &proj[r], &proj[c]), sine_ax[(r, c)]);
                    assert!((x - y).abs() <= 1e-8 * scale, "{theory:?} Ax[{r},{c}]: {x:e} vs {y:e}");
                    // Ay_rc = int W_r dW_c/dy dA (MODEL.md section 12), by quadrature.
                    let ((i, j), (k, l)) = (sine.labels[r], sine.labels[c]);
                    let (ai, bj, ak, bl) =
                        (i as f64 * PI / 0.6, j as f64 * PI / 0.4, k as f64 * PI / 0.6, l as f64 * PI / 0.4);
                    let ay = aeroplate_suite::integrate2([0.0, 0.6], [0.0, 0.4], |x, y| {
                        (ai * x).sin() * (bj * y).sin() * (ak * x).sin() * bl * (bl * y).cos()
                    });
                    let x = form(&ay_op, &proj[r], &proj[c]);
                    assert!((x - ay).abs() <= 1e-8 * scale * 1.5, "{theory:?} Ay[{r},{c}]: {x:e} vs {ay:e}");
                }
            }
        }
        let dotv = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
        let k2max = sine.k2[0].iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for (r, pr) in proj.iter().enumerate() {
            let (x, y) = (dotv(&sp.k2[0], pr), sine.k2[0][r]);
            assert!((x - y).abs() <= 1e-6 * k2max, "{theory:?} K2[{r}]: {x:e} vs {y:e}");
            assert!((dotv(&sp.f, pr) - sine.f[r]).abs() <= 1e-9 * 0.24, "{theory:?} F[{r}]");
            let w = dotv(&sp.sensors[0], pr);
            assert!((w - sine.sensors[0][r]).abs() <= 1e-7, "{theory:?} W0[{r}]: {w} vs {}", sine.sensors[0][r]);
        }
    }
}
