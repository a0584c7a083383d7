//! Mindlin (first-order shear, FSDT) plate theory beside Kirchhoff
//! (docs/theory-mindlin.md): Song et al.'s pure-epoxy row of Table 1, the
//! classical thick isotropic plate, the thin-plate limit, every closed form
//! against quadrature, and the flutter search with theory = "mindlin".

use aeroplate::discretization::sine::mindlin::{coordinate, mass, rotation_curvature_sum, stiffness, Field};
use aeroplate::{Config, Error, FlutterStatus, Pattern, Theory};
use aeroplate::{Rect, SineBasis};
use aeroplate_suite::{integrate2, omega_bar, table1, table1_row, PQ};
use std::f64::consts::PI;

/// An isotropic single-layer square plate (g = 0) of side 1 m, a/h given.
fn isotropic(theory: Theory, a_over_h: f64) -> Config {
    let mut c = table1(theory, Pattern::U, 0.0);
    c.plate.length = 1.0;
    c.plate.width = 1.0;
    c.plate.thickness = Some(1.0 / a_over_h);
    c.plate.layers = Some(1);
    c.matrix.youngs_modulus = 70e9;
    c.matrix.density = 2700.0;
    c.matrix.poisson_ratio = 0.3;
    c
}

#[test]
fn song_pure_epoxy_row_to_four_digits() {
    let song = table1_row("epoxy", "Song et al. (FSDT)");
    let ours = omega_bar(&table1(Theory::Mindlin, Pattern::X, 0.0), &PQ);
    for ((&(p, q), s), o) in PQ.iter().zip(&song).zip(&ours) {
        // Four digits: the printed value is ours rounded to 4 decimals.
        assert_eq!(format!("{o:.4}"), format!("{s:.4}"), "mode ({p},{q}): FSDT {o:.6} vs Song {s}");
    }
    // Kirchhoff on the same plate: 0.0606 for (1,1) (MODEL.md section 8).
    let k = omega_bar(&table1(Theory::Kirchhoff, Pattern::X, 0.0), &PQ[..1]);
    assert_eq!(format!("{:.4}", k[0]), "0.0606");
}

#[test]
fn thick_isotropic_plate_a_over_h_10() {
    // Mindlin's classical value for the SS square plate, a/h = 10, nu = 0.3,
    // kappa = 5/6 with rotary inertia: omega a^2 sqrt(rho h / D) / pi^2 = 1.9317.
    let c = isotropic(Theory::Mindlin, 10.0);
    let m = c.validate().unwrap();
    let sys = m.system().unwrap();
    let w = sys.natural_modes()[0];
    assert_eq!((w.p, w.q), (1, 1));
    let (h, e, rho, nu): (f64, f64, f64, f64) = (0.1, 70e9, 2700.0, 0.3);
    let d = e * h * h * h / (12.0 * (1.0 - nu * nu));
    let lam = w.omega * (rho * h / d).sqrt() / (PI * PI);
    assert!((lam - 1.9317).abs() < 0.5e-4, "frequency parameter {lam:.6} vs 1.9317");
    // Kirchhoff gives exactly 2 on the same plate.
    let k = isotropic(Theory::Kirchhoff, 10.0).validate().unwrap().system().unwrap().natural_modes()[0];
    assert!((k.omega * (rho * h / d).sqrt() / (PI * PI) - 2.0).abs() < 1e-12);
}

#[test]
fn mindlin_tends_to_kirchhoff_as_the_plate_thins() {
    let mut last = f64::INFINITY;
    for a_over_h in [10.0, 100.0, 1000.0] {
        let m = omega_bar(&isotropic(Theory::Mindlin, a_over_h), &PQ);
        let k = omega_bar(&isotropic(Theory::Kirchhoff, a_over_h), &PQ);
        let worst = m.iter().zip(&k).map(|(m, k)| (1.0 - m / k).abs()).fold(0.0, f64::max);
        // Shear and rotary inertia only soften: Mindlin below Kirchhoff.
        assert!(m.iter().zip(&k).all(|(m, k)| m < k));
        assert!(worst < last, "the gap must shrink with h/a");
        last = worst;
    }
    assert!(last < 1e-3, "a/h = 1000: worst relative gap {last:e}");
}

// ---- closed forms against quadrature -------------------------------------

const A: f64 = 0.6;
const B: f64 = 0.4;

fn small_basis() -> SineBasis {
    SineBasis { a: A, b: B, mx: 3, my: 3 }
}

/// Field values of generalised coordinate `c` at (x, y):
/// [w, phi_x, phi_y, w_x, w_y, phx_x, phx_y, phy_x, phy_y].
fn field(basis: &SineBasis, c: usize, x: f64, y: f64) -> [f64; 9] {
    let (f, n) = coordinate(basis, c);
    let (i, j) = basis.label(n);
    let (al, be) = (i as f64 * PI / A, j as f64 * PI / B);
    let (sx, cx, sy, cy) = ((al * x).sin(), (al * x).cos(), (be * y).sin(), (be * y).cos());
    let mut v = [0.0; 9];
    match f {
        Field::W => {
            v[0] = sx * sy;
            v[3] = al * cx * sy;
            v[4] = be * sx * cy;
        }
        Field::PhiX => {
            v[1] = cx * sy;
            v[5] = -al * sx * sy;
            v[6] = be * cx * cy;
        }
        Field::PhiY => {
            v[2] = sx * cy;
            v[7] = al * cx * cy;
            v[8] = -be * sx * sy;
        }
    }
    v
}

fn rects() -> [Rect; 2] {
    [Rect::plate(A, B), Rect { x: [0.07, 0.31], y: [0.23, 0.39] }]
}

#[test]
fn fsdt_mass_and_stiffness_against_quadrature() {
    let basis = small_basis();
    let (d, s, i0, i2) = ([3.1, 0.9, 2.3, 1.1], 7.7, 1.3, 0.4);
    for r in rects() {
        let m = mass(&basis, &r, i0, i2);
        let k = stiffness(&basis, &r, d, s);
        let n = 3 * basis.len();
        for p in 0..n {
            for q in 0..n {
                let mq = integrate2(r.x, r.y, |x, y| {
                    let (u, v) = (field(&basis, p, x, y), field(&basis, q, x, y));
                    i0 * u[0] * v[0] + i2 * (u[1] * v[1] + u[2] * v[2])
                });
                let kq = integrate2(r.x, r.y, |x, y| {
                    let (u, v) = (field(&basis, p, x, y), field(&basis, q, x, y));
                    let (kxx_u, kyy_u, kxy_u) = (u[5], u[8], u[6] + u[7]);
                    let (kxx_v, kyy_v, kxy_v) = (v[5], v[8], v[6] + v[7]);
                    d[0] * kxx_u * kxx_v
                        + d[1] * (kxx_u * kyy_v + kyy_u * kxx_v)
                        + d[2] * kyy_u * kyy_v
                        + d[3] * kxy_u * kxy_v
                        + s * ((u[3] + u[1]) * (v[3] + v[1]) + (u[4] + u[2]) * (v[4] + v[2]))
                });
                assert!((m[(p, q)] - mq).abs() < 1e-11 * i0.max(i2) * A * B, "M[{p},{q}] {} vs {mq}", m[(p, q)]);
                let scale = s * A * B + d[0] * A * B * (3.0 * PI / B).powi(2);
                assert!((k[(p, q)] - kq).abs() < 1e-11 * scale, "K[{p},{q}] {} vs {kq}", k[(p, q)]);
            }
        }
        let cs = rotation_curvature_sum(&basis, &r);
        for (c, v) in cs.iter().enumerate() {
            let vq = integrate2(r.x, r.y, |x, y| {
                let u = field(&basis, c, x, y);
                u[5] + u[8]
            });
            assert!((v - vq).abs() < 1e-12 * A * B * 10.0, "curvature sum [{c}] {v} vs {vq}");
        }
    }
}

/// A plate with the section-4.3 patch and control, by theory, small basis.
fn patched(theory: Theory) -> Config {
    let mut c = Config::default();
    c.modes.x = Some(6);
    c.modes.y = Some(3);
    c.modes.retained = None;
    c.control = Some(aeroplate::input::config::ControlConfig { kd: 1.5e5, ka: 0.3, ..Default::default() });
    c.analysis.theory = theory;
    c
}

#[test]
fn kirchhoff_constraint_recovers_the_kirchhoff_matrices() {
    // With phi = -grad w (R maps each w mode W_ij to (1, -alpha_i, -beta_j))
    // the shear strains vanish and the Mindlin bending energy, the patch
    // coupling and the w-only terms are exactly Kirchhoff's: R^T K R = K_K
    // (plate and patch), K2^T R = K2_K, R^T Ax R = Ax_K, w0 R = w0_K.
    let mut cm = patched(Theory::Mindlin);
    cm.modes.retained = Some(cm.modes.mx() * cm.modes.my());
    let (mm, kk, b) = {
        let (m, k) = (cm.validate().unwrap(), patched(Theory::Kirchhoff).validate().unwrap());
        let b = SineBasis { a: m.length(), b: m.width(), mx: cm.modes.mx(), my: cm.modes.my() };
        (m.discretization().assemble(m.structure()).unwrap(), k.discretization().assemble(k.structure()).unwrap(), b)
    };
    let n = b.len();
    let (mk, max, mkp) = (mm.k.to_dense(), mm.ax.to_dense(), mm.kp.to_dense());
    let (kk_k, kk_ax, kk_kp) = (kk.k.to_dense(), kk.ax.to_dense(), kk.kp.to_dense());
    let r = |c: usize, col: usize| -> f64 {
        let (f, m) = coordinate(&b, c);
        if m != col {
            return 0.0;
        }
        let (i, j) = b.label(m);
        match f {
            Field::W => 1.0,
            Field::PhiX => -b.alpha(i),
            Field::PhiY => -b.beta(j),
        }
    };
    let rmat = faer::Mat::from_fn(3 * n, n, r);
    let kr = rmat.transpose() * &mk * &rmat;
    let axr = rmat.transpose() * &max * &rmat;
    let kpr = rmat.transpose() * &mkp * &rmat;
    // The shear stiffness does not enter (gamma = 0): compare to the scale of K_K.
    let scale = (0..n).map(|i| kk_k[(i, i)].abs()).fold(0.0, f64::max);
    let kps = (0..n).map(|i| kk_kp[(i, i)].abs()).fold(0.0, f64::max);
    for p in 0..n {
        for q in 0..n {
            assert!((kr[(p, q)] - kk_k[(p, q)]).abs() < 1e-10 * scale, "K[{p},{q}]");
            assert!((axr[(p, q)] - kk_ax[(p, q)]).abs() < 1e-12 * A, "Ax[{p},{q}]");
            assert!((kpr[(p, q)] - kk_kp[(p, q)]).abs() < 1e-10 * kps, "Kp[{p},{q}]");
        }
        let k2r: f64 = (0..3 * n).map(|c| mm.k2[0][c] * rmat[(c, p)]).sum();
        let k2s = kk.k2[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((k2r - kk.k2[0][p]).abs() < 1e-12 * k2s, "K2[{p}] {k2r} vs {}", kk.k2[0][p]);
        assert_eq!(mm.f[p], kk.f[p]);
    }
    assert!(mm.f[n..].iter().all(|&v| v == 0.0) && mm.sensors[0][n..].iter().all(|&v| v == 0.0));
    assert!(mm.k2[0][..n].iter().all(|&v| v == 0.0));
}

#[test]
fn labels_of_mindlin_modes_come_from_w() {
    // A thick plate (a/h = 10) whose high rotation content would mislabel
    // modes if rotations were counted: each of the 10 lowest modes of the
    // uncoupled isotropic plate must carry the (p, q) of its Kirchhoff twin.
    let sm = isotropic(Theory::Mindlin, 10.0).validate().unwrap().system().unwrap().natural_modes();
    let sk = isotropic(Theory::Kirchhoff, 10.0).validate().unwrap().system().unwrap().natural_modes();
    for (m, k) in sm.iter().zip(&sk).take(10) {
        assert_eq!((m.p.min(m.q), m.p.max(m.q)), (k.p.min(k.q), k.p.max(k.q)));
        assert!(m.omega < k.omega);
    }
}

#[test]
fn fundamental_of_a_large_mindlin_basis_against_inverse_iteration() {
    // Section 4.3's plate with its patch on a 30 x 12 basis (1080
    // coordinates, a spectrum from 6e2 to 1e6 rad/s with the thickness-shear
    // modes clustered at the top). Independent check of the structural
    // solver: inverse iteration x <- K^-1 M x converges to the lowest mode.
    // (faer's divide-and-conquer solver gave 578.7 rad/s here, 6 % low.)
    let mut c = Config::default();
    c.modes.x = Some(30);
    c.modes.y = Some(12);
    c.modes.retained = Some(4);
    c.control = None;
    c.analysis.theory = Theory::Mindlin;
    let sys = c.validate().unwrap().system().unwrap();
    let (k, m) = (&sys.assembled().k.to_dense(), &sys.assembled().m.to_dense());
    let n = k.nrows();
    let lu = k.partial_piv_lu();
    let mut x = faer::Mat::from_fn(n, 1, |i, _| if sys.assembled().is_w[i] { 1.0 / (1.0 + i as f64) } else { 0.0 });
    let mut omega = 0.0;
    for _ in 0..100 {
        let y = faer::prelude::Solve::solve(&lu, m * &x);
        let norm = (0..n).map(|i| y[(i, 0)].powi(2)).sum::<f64>().sqrt();
        x = y * (1.0 / norm);
        omega = ((x.transpose() * k * &x)[(0, 0)] / (x.transpose() * m * &x)[(0, 0)]).sqrt();
    }
    let solver = sys.natural_modes()[0].omega;
    assert!((solver / omega - 1.0).abs() < 1e-9, "structural solver {solver} vs inverse iteration {omega}");
    // Below Kirchhoff on the same basis, by the thin plate's small margin.
    c.analysis.theory = Theory::Kirchhoff;
    let kirchhoff = c.validate().unwrap().system().unwrap().natural_modes()[0].omega;
    assert!(solver < kirchhoff && solver > 0.99 * kirchhoff, "Mindlin {solver} vs Kirchhoff {kirchhoff}");
}

// ---- flutter with theory = "mindlin" -------------------------------------

#[test]
fn flutter_search_runs_with_mindlin_and_matches_kirchhoff_on_a_thin_plate() {
    // Section 4.3's plate (a/h = 100) with its patch, 6 x 3 sine modes,
    // without and with both gains. Mindlin keeps its lowest N = 18
    // structural modes (the bending family; the 2N thickness-shear modes
    // start at 6.3e5 rad/s, see `acceleration_feedback_spills_over_...`).
    // On a thin plate the theories differ by the shear softening of the
    // coalescing modes: the critical dynamic pressure scales like their
    // stiffness, i.e. like omega^2, so the gap in Ma_c (Ma_c ~ lambda for
    // Ma >> 1) is bounded by twice the largest relative frequency drop
    // among the lowest four modes.
    for gains in [None, Some((1.5e5, 0.3))] {
        let with = |theory| {
            let mut c = patched(theory);
            c.control = gains.map(|(kd, ka)| aeroplate::input::config::ControlConfig { kd, ka, ..Default::default() });
            if theory == Theory::Mindlin {
                c.modes.retained = Some(c.modes.mx() * c.modes.my());
            }
            c.validate().unwrap().system().unwrap()
        };
        let (sk, sm) = (with(Theory::Kirchhoff), with(Theory::Mindlin));
        let (fk, fm) = (sk.critical_mach().unwrap(), sm.critical_mach().unwrap());
        assert_eq!(fk.status, FlutterStatus::Flutter);
        assert_eq!(fm.status, FlutterStatus::Flutter);
        let (mk, mm) = (fk.critical_mach.unwrap(), fm.critical_mach.unwrap());
        let drop = sk
            .natural_modes()
            .iter()
            .zip(sm.natural_modes())
            .take(4)
            .map(|(k, m)| 1.0 - m.omega / k.omega)
            .fold(0.0, f64::max);
        assert!(drop > 0.0 && drop < 0.01, "frequency drop {drop:e}");
        assert!(mm <= mk, "shear only softens: Mindlin {mm} vs Kirchhoff {mk}");
        assert!((1.0 - mm / mk) < 2.0 * drop, "{gains:?}: Ma_c Mindlin {mm} vs Kirchhoff {mk}, drop {drop:e}");
    }
}

#[test]
fn acceleration_feedback_spills_over_into_thickness_shear_modes() {
    // The paper's ideal law V0 = -Ka w_tt(x0, y0) applied through a moment
    // on the rotations destabilises a thickness-shear mode (omega near
    // sqrt(kappa A66 / I2) = 8.8e5 rad/s) which the Kirchhoff model does not
    // have: with every mode kept, the plate is unstable from Ma_min on.
    // Validation therefore refuses Mindlin + Ka without a bending-only
    // reduction; the model is built here with the reduction, then widened.
    let mut c = patched(Theory::Mindlin);
    c.control = Some(aeroplate::input::config::ControlConfig { kd: 0.0, ka: 0.3, ..Default::default() });
    assert_eq!(c.validate().err().and_then(|e| e.key().map(str::to_string)).as_deref(), Some("modes.retained"));
    c.modes.retained = Some(c.modes.mx() * c.modes.my());
    let m = c.validate().unwrap();
    assert_eq!(m.system().unwrap().critical_mach().unwrap().status, FlutterStatus::Flutter);
    let sys = m.with_discretization(m.discretization_arc(), None).system().unwrap();
    assert_eq!(sys.critical_mach().unwrap().status, FlutterStatus::BelowRange);
    let ev = sys.eigenvalues(1.5).unwrap();
    let worst = ev.iter().max_by(|a, b| a.re.total_cmp(&b.re)).unwrap();
    let lam = m.laminate();
    let shear = (m.structure().shear_correction * lam.a[(2, 2)] / lam.i2).sqrt();
    assert!(worst.re > 0.0 && worst.im.abs() > 0.5 * shear, "unstable at {worst:?}, shear scale {shear:e}");
    // Without the acceleration gain the same full model is stable at Ma_min.
    c.control = Some(aeroplate::input::config::ControlConfig { kd: 1.5e5, ka: 0.0, ..Default::default() });
    c.modes.retained = None;
    let sys = c.validate().unwrap().system().unwrap();
    assert_eq!(sys.critical_mach().unwrap().status, FlutterStatus::Flutter);
}

#[test]
fn static_deflection_of_a_thick_plate_matches_navier() {
    // Uniform pressure P on the isotropic square plate (a = 1 m, a/h = 10),
    // in vacuo: the response's t = 0 state is the static deflection
    // (K r = F P). Navier's FSDT solution term by term (odd m, n):
    // w_mn = 16 P / (pi^2 m n) [1 / (D k^4) + 1 / (S k^2)], k^2 = alpha^2 + beta^2,
    // S = kappa G h; Kirchhoff drops the second term.
    let p0 = 1.0e5;
    let (h, e, nu): (f64, f64, f64) = (0.1, 70e9, 0.3);
    let d = e * h.powi(3) / (12.0 * (1.0 - nu * nu));
    let s = 5.0 / 6.0 * e / (2.0 * (1.0 + nu)) * h;
    let centre = |theory: Theory| {
        let mut c = isotropic(theory, 10.0);
        c.modes.x = Some(7);
        c.modes.y = Some(7);
        let sys = c.validate().unwrap().system().unwrap();
        let mut spec = aeroplate::ResponseSpec::new(2.0, 1e-6, 2);
        spec.aerodynamics = false;
        spec.initial = aeroplate::InitialState::StaticPressure { pressure: p0 };
        sys.response(&spec).unwrap().probes[0].w[0]
    };
    let navier = |shear: bool| {
        let mut w = 0.0;
        for m in (1..=7).step_by(2) {
            for n in (1..=7).step_by(2) {
                let k2 = (m as f64 * PI).powi(2) + (n as f64 * PI).powi(2);
                let sign = (m as f64 * PI / 2.0).sin() * (n as f64 * PI / 2.0).sin();
                let flex = 1.0 / (d * k2 * k2) + if shear { 1.0 / (s * k2) } else { 0.0 };
                w += 16.0 * p0 / (PI * PI * (m * n) as f64) * flex * sign;
            }
        }
        w
    };
    let (wm, wk) = (centre(Theory::Mindlin), centre(Theory::Kirchhoff));
    assert!((wm / navier(true) - 1.0).abs() < 1e-9, "Mindlin {wm:e} vs Navier {:e}", navier(true));
    assert!((wk / navier(false) - 1.0).abs() < 1e-9, "Kirchhoff {wk:e} vs Navier {:e}", navier(false));
    assert!(wm > wk);
}

// ---- inputs --------------------------------------------------------------

#[test]
fn theory_and_shear_correction_are_inputs() {
    let c = Config::from_toml_str("[analysis]\ntheory = \"mindlin\"\nshear_correction = 0.8\n").unwrap();
    assert_eq!(c.analysis.theory, Theory::Mindlin);
    let m = c.validate().unwrap();
    assert_eq!((m.theory(), m.structure().shear_correction), (Theory::Mindlin, 0.8));
    assert_eq!(Config::default().analysis.theory, Theory::Kirchhoff);
    assert!((Config::default().analysis.shear_correction - 5.0 / 6.0).abs() < 1e-15);
    assert!(Config::from_toml_str("[analysis]\ntheory = \"reissner\"\n").is_err());
    for bad in ["0.0", "-0.5", "1.2", "nan"] {
        let c = Config::default().with_value("analysis.shear_correction", bad).unwrap();
        let e = c.validate().err().map(|e: Error| e.key().map(str::to_string));
        assert_eq!(e, Some(Some("analysis.shear_correction".to_string())), "shear_correction = {bad}");
    }
    // Round trip through TOML keeps the theory.
    let t = Config::default().with_value("analysis.theory", "mindlin").unwrap();
    assert_eq!(Config::from_toml_str(&t.to_toml_string().unwrap()).unwrap(), t);
}

// ---- Table 1's X and O rows, both theories (the report in the docs) --------

#[test]
fn table1_graded_rows_by_both_theories() {
    // Not a reproduction (docs/theory-mindlin.md): with the stated
    // parameters FSDT is 1.5-2.1 % above Song's X row and 3.8-4.4 % below
    // its O row. Pin the measured gaps so that a change shows up here.
    for (pat, lo, hi) in [(Pattern::X, 0.014, 0.022), (Pattern::O, -0.045, -0.037)] {
        let song = table1_row(pat.as_str(), "Song et al. (FSDT)");
        let ours = omega_bar(&table1(Theory::Mindlin, pat, 0.01), &PQ);
        for (o, s) in ours.iter().zip(&song) {
            let e = o / s - 1.0;
            assert!(e > lo && e < hi, "{pat:?}: FSDT {o:.4} vs Song {s} ({:+.2} %)", 100.0 * e);
        }
    }
    // Song's O row lies above even the shear-rigid (Kirchhoff) value for
    // (2,1) and up: no shear model can reach it from the stated laminate.
    let k = omega_bar(&table1(Theory::Kirchhoff, Pattern::O, 0.01), &PQ);
    let song = table1_row("O", "Song et al. (FSDT)");
    assert!(k[0] < song[0]);
}
