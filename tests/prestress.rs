//! In-plane prestress and linear buckling (MODEL.md section 11) against
//! closed forms for the simply supported isotropic plate, on the sine basis
//! (exact for these cases: its modes are the buckling and vibration modes)
//! and the spline basis (to a stated tolerance at a stated size).
//!
//! With D = E h^3 / (12 (1 - nu^2)) and resultants N (tension positive),
//! the SSSS plate's mode (m, n) has the stiffness
//! pi^4 D (m^2/a^2 + n^2/b^2)^2 + pi^2 (Nx m^2/a^2 + Ny n^2/b^2) per unit
//! modal mass (rho h), so:
//! - uniaxial Nx = -N: N_cr = k pi^2 D / b^2, k = min_m (m b/a + a/(m b))^2
//!   (n = 1);
//! - biaxial Nx = Ny = -N: N_cr(m, n) = pi^2 D (m^2/a^2 + n^2/b^2), least at
//!   (1, 1): N_cr = pi^2 D (1/a^2 + 1/b^2);
//! - omega_mn^2 = [pi^4 D (m^2/a^2 + n^2/b^2)^2 + pi^2 (Nx m^2/a^2 + Ny n^2/b^2)] / (rho h).
#![allow(clippy::unwrap_used)]

use aeroplate::analysis::buckling::{solve_by, Path};
use aeroplate::input::discretization::Kind;
use aeroplate::{Config, Error};
use aeroplate_suite::isotropic_plate;
use std::f64::consts::PI;

const E: f64 = 3.0e9;
const NU: f64 = 0.34;
const RHO: f64 = 1200.0;
const H: f64 = 0.006;

fn d() -> f64 {
    E * H.powi(3) / (12.0 * (1.0 - NU * NU))
}

/// An isotropic a x b plate, `mx` x `my` sine modes, no patch.
fn plate(a: f64, b: f64, mx: usize, my: usize) -> Config {
    let mut c = isotropic_plate(a, H, mx, my, false);
    c.plate.width = b;
    c
}

fn loaded(c: &Config, nx: f64, ny: f64, nxy: f64) -> Config {
    c.with_value("load.nx", &nx.to_string())
        .unwrap()
        .with_value("load.ny", &ny.to_string())
        .unwrap()
        .with_value("load.nxy", &nxy.to_string())
        .unwrap()
}

fn spline(c: &Config, spans: usize) -> Config {
    let mut c = c.clone();
    c.discretization.kind = Kind::Spline;
    (c.modes.x, c.modes.y) = (None, None);
    c.discretization.spans = Some(spans);
    c.modes.retained = Some(12);
    c
}

/// k = min_m (m b/a + a/(m b))^2 and its m.
fn uniaxial_k(ratio: f64) -> (f64, usize) {
    (1..20).map(|m| ((m as f64 / ratio + ratio / m as f64).powi(2), m)).min_by(|x, y| x.0.total_cmp(&y.0)).unwrap()
}

#[test]
fn uniaxial_buckling_of_the_simply_supported_plate() {
    let b = 0.3;
    // k = 4 (m = 1) for a/b = 1, 4 (m = 2) for a/b = 2, 4.340 (m = 2) for a/b = 1.5.
    for (ratio, k_expect, m_expect) in [(1.0, 4.0, 1), (2.0, 4.0, 2), (1.5, (4.0f64 / 3.0 + 0.75).powi(2), 2)] {
        let (k, m) = uniaxial_k(ratio);
        assert!((k - k_expect).abs() < 1e-12 && m == m_expect);
        let n_cr = k * PI * PI * d() / (b * b);
        let c = loaded(&plate(ratio * b, b, 6, 3), -1000.0, 0.0, 0.0);
        let r = c.validate().unwrap().buckling().unwrap();
        assert!((r.critical.nx / -n_cr - 1.0).abs() < 1e-10, "a/b {ratio}: {} vs {n_cr}", r.critical.nx);
        assert!((r.load_factor * 1000.0 / n_cr - 1.0).abs() < 1e-10);
        assert_eq!(r.mode, (m, 1), "a/b {ratio}");
        assert_eq!((r.critical.ny, r.critical.nxy), (0.0, 0.0));
        assert!(r.residual < 1e-12, "residual {}", r.residual);
        assert_eq!(r.modes, (6, 3));
        // The spline basis (degree 4): at 10 base spans within 1e-6
        // (measured 1.4e-8, 5.2e-7, 8.5e-7 for a/b = 1, 2, 1.5), and
        // converging: 14 spans at least 5 times closer (measured 7-8 times).
        let err = |spans| {
            let s = spline(&c, spans).validate().unwrap().buckling().unwrap();
            assert_eq!(s.mode, (m, 1), "spline a/b {ratio}");
            (s.critical.nx / -n_cr - 1.0).abs()
        };
        let (e10, e14) = (err(10), err(14));
        assert!(e10 < 1e-6, "spline a/b {ratio}: error {e10:e}");
        assert!(e14 < e10 / 5.0, "spline a/b {ratio}: {e14:e} vs {e10:e}");
    }
}

#[test]
fn biaxial_buckling_of_the_simply_supported_plate() {
    let (a, b) = (0.45, 0.3);
    let n_cr = PI * PI * d() * (1.0 / (a * a) + 1.0 / (b * b));
    let c = loaded(&plate(a, b, 5, 5), -2000.0, -2000.0, 0.0);
    let r = c.validate().unwrap().buckling().unwrap();
    assert!((r.critical.nx / -n_cr - 1.0).abs() < 1e-10, "{} vs {n_cr}", r.critical.nx);
    assert_eq!(r.critical.nx, r.critical.ny);
    assert_eq!(r.mode, (1, 1));
    let s = spline(&c, 10).validate().unwrap().buckling().unwrap();
    assert!((s.critical.nx / -n_cr - 1.0).abs() < 1e-6, "spline {} vs {n_cr}", s.critical.nx);
    assert_eq!(s.mode, (1, 1));
}

#[test]
fn the_sparse_path_agrees_with_the_dense_one() {
    // Square plate under Nx, spline basis of 40 spans (above the dense
    // limit): the sparse shift-invert path against the closed form k = 4.
    let b = 0.3;
    let n_cr = 4.0 * PI * PI * d() / (b * b);
    let c = spline(&loaded(&plate(b, b, 1, 1), -1000.0, 0.0, 0.0), 40);
    let model = c.validate().unwrap();
    let mats = model.discretization().assemble(model.structure()).unwrap();
    assert!(!mats.has_dense(), "{} coordinates", mats.dof());
    let r = model.buckling().unwrap();
    assert!((r.critical.nx / -n_cr - 1.0).abs() < 1e-8, "{} vs {n_cr}", r.critical.nx);
    assert_eq!(r.mode, (1, 1));
    assert!(r.residual < 1e-8);
    // The same small spline solved both ways.
    let small = spline(&loaded(&plate(1.5 * b, b, 1, 1), -1000.0, -300.0, 200.0), 8).validate().unwrap();
    let mats = small.discretization().assemble(small.structure()).unwrap();
    let dense = solve_by(&mats, &small.structure().prestress, Path::Dense).unwrap();
    let sparse = solve_by(&mats, &small.structure().prestress, Path::Sparse).unwrap();
    assert!((dense.load_factor / sparse.load_factor - 1.0).abs() < 1e-10, "{dense:?} vs {sparse:?}");
    assert_eq!(dense.mode, sparse.mode);
}

#[test]
fn shear_buckling_of_the_square_plate() {
    // Pure shear has no closed form: Stein and Neff (NACA TN 1222, 1947)
    // give k_s = 9.34 for the square SSSS plate (N_cr = k_s pi^2 D / b^2),
    // later series solutions 9.325. Two methods: the sine basis converges
    // from above (measured 9.32835, 9.32511, 9.32467 at 8, 12, 16 modes a
    // side), the spline basis to the same value (9.32455 at 12 spans).
    let b = 0.3;
    let scale = PI * PI * d() / (b * b);
    let ks = |c: &Config| c.validate().unwrap().buckling().unwrap().critical.nxy.abs() / scale;
    let c = loaded(&plate(b, b, 16, 16), 0.0, 0.0, 1000.0);
    let sine = ks(&c);
    let coarse = ks(&loaded(&plate(b, b, 8, 8), 0.0, 0.0, 1000.0));
    let spl = ks(&spline(&c, 12));
    assert!((sine / 9.34 - 1.0).abs() < 2e-3, "sine k_s = {sine}");
    assert!(coarse > sine && sine > spl, "from above: {coarse} > {sine} > {spl}");
    assert!((spl / sine - 1.0).abs() < 5e-5, "spline k_s = {spl} vs sine {sine}");
    // Shear of either sign buckles the plate at the same magnitude.
    let neg = ks(&loaded(&plate(b, b, 16, 16), 0.0, 0.0, -1000.0));
    assert!((neg / sine - 1.0).abs() < 1e-10);
}

#[test]
fn frequencies_under_prestress() {
    let (a, b) = (0.6, 0.4);
    let (nx, ny) = (-300.0, 200.0);
    let c = loaded(&plate(a, b, 5, 4), nx, ny, 0.0);
    let modes = c.validate().unwrap().system().unwrap().natural_modes();
    let mut expect: Vec<(f64, usize, usize)> = (1..=5)
        .flat_map(|m| (1..=4).map(move |n| (m, n)))
        .map(|(m, n)| {
            let (p, q) = ((m * m) as f64 / (a * a), (n * n) as f64 / (b * b));
            let w2 = (PI.powi(4) * d() * (p + q).powi(2) + PI * PI * (nx * p + ny * q)) / (RHO * H);
            (w2.sqrt(), m, n)
        })
        .collect();
    expect.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(modes.len(), 20);
    for (got, (w, m, n)) in modes.iter().zip(&expect) {
        assert!((got.omega / w - 1.0).abs() < 1e-10, "({m},{n}): {} vs {w}", got.omega);
        assert_eq!((got.p, got.q), (*m, *n));
    }
    // The spline basis, SSSS, degree 4: at 10 spans the lowest 6 are within
    // 1e-5 (measured 1.0e-5 worst, the (1,3) mode), at 16 spans within 1e-6.
    let s = spline(&c, 16).validate().unwrap().system().unwrap().natural_modes();
    let errs: Vec<f64> = s.iter().zip(&expect).take(6).map(|(got, (w, ..))| (got.omega / w - 1.0).abs()).collect();
    assert!(errs.iter().all(|&e| e < 1e-6), "spline errors {errs:?}");
    // Mindlin, the same thin plate: the geometric stiffness acts on w, and
    // the fundamental stays within the shear correction (h/b)^2 ~ 2e-4 of Kirchhoff's.
    let mut mc = c.clone();
    mc.analysis.theory = aeroplate::Theory::Mindlin;
    let mm = mc.validate().unwrap().system().unwrap().natural_modes();
    let rel = mm[0].omega / expect[0].0 - 1.0;
    assert!(rel < 0.0 && rel > -1e-3, "Mindlin fundamental {} vs {} ({rel:e})", mm[0].omega, expect[0].0);
}

#[test]
fn mindlin_buckling_has_the_shear_correction() {
    // Mindlin SSSS (w = sin sin, phi_x = cos sin, phi_y = sin cos: exact on
    // the sine basis), mode (m, n): N_cr = N_K / (1 + pi^2 D (m^2/a^2 +
    // n^2/b^2) / (kappa G h)), N_K the Kirchhoff value (Engesser's shear
    // reduction; G = E / (2 (1 + nu)), kappa = 5/6).
    let b = 0.3;
    let n_k = 4.0 * PI * PI * d() / (b * b);
    let kgh = 5.0 / 6.0 * E / (2.0 * (1.0 + NU)) * H;
    let n_m = n_k / (1.0 + PI * PI * d() * 2.0 / (b * b) / kgh);
    let mut c = loaded(&plate(b, b, 4, 4), -1000.0, 0.0, 0.0);
    c.analysis.theory = aeroplate::Theory::Mindlin;
    let r = c.validate().unwrap().buckling().unwrap();
    assert!((r.critical.nx / -n_m - 1.0).abs() < 1e-10, "Mindlin {} vs {n_m}", r.critical.nx);
    assert!(n_m / n_k - 1.0 < -2e-3, "the shear reduction is visible");
    assert_eq!(r.mode, (1, 1));
}

/// lambda_cr of the square panel without aerodynamic damping.
fn lambda(c: &Config) -> f64 {
    let mut c = c.clone();
    c.analysis.mach_max = 60.0;
    c.analysis.tolerance = 1e-9;
    c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_lambda.unwrap()
}

#[test]
fn flutter_falls_under_compression() {
    // Two modes (1,1), (2,1) coalesce when zeta = (k2 - k1) / (2 |A12|):
    // lambda_cr is linear in the stiffness gap, which Nx moves by
    // 3 pi^2 Nx / a^2 of its 21 pi^4 D / a^4, so with R = Nx a^2 / D:
    // lambda_cr = 63 pi^4 / 16 + 9 pi^2 R / 16 (down to buckling at R = -4 pi^2).
    let a = 0.3;
    let base = plate(a, a, 2, 1);
    for r in [0.0, -10.0, -25.0, -38.0, 15.0] {
        let nx = r * d() / (a * a);
        let l = lambda(&loaded(&base, nx, 0.0, 0.0));
        let exact = 63.0 * PI.powi(4) / 16.0 + 9.0 * PI * PI * r / 16.0;
        assert!((l / exact - 1.0).abs() < 1e-6, "R = {r}: {l} vs {exact}");
    }
    // Converged (10 x-modes): monotone fall toward buckling, and a zero load
    // gives the unloaded value exactly.
    let base = plate(a, a, 10, 1);
    let unloaded = lambda(&base);
    assert_eq!(lambda(&loaded(&base, 0.0, 0.0, 0.0)), unloaded);
    let seq: Vec<f64> = [0.0, -0.25, -0.5, -0.75, -0.95]
        .iter()
        .map(|f| lambda(&loaded(&base, f * 4.0 * PI * PI * d() / (a * a), 0.0, 0.0)))
        .collect();
    assert_eq!(seq[0], unloaded);
    assert!(seq.windows(2).all(|w| w[1] < w[0]), "{seq:?}");
}

#[test]
fn a_buckled_plate_is_refused_naming_load() {
    let b = 0.3;
    let n_cr = 4.0 * PI * PI * d() / (b * b);
    for c in [
        loaded(&plate(b, b, 6, 2), -1.2 * n_cr, 0.0, 0.0),
        spline(&loaded(&plate(b, b, 1, 1), -1.2 * n_cr, 0.0, 0.0), 8),
    ] {
        let model = c.validate().unwrap();
        match model.system() {
            Err(Error::InvalidParameter { key, .. }) => assert_eq!(key, "load"),
            other => panic!("expected the buckling error, got {other:?}"),
        }
        // Its buckling analysis still runs: s = 1 / 1.2.
        let r = model.buckling().unwrap();
        assert!((r.load_factor * 1.2 - 1.0).abs() < 1e-6, "{}", r.load_factor);
    }
}

#[test]
fn no_compressive_load_is_an_error_naming_load() {
    let c = plate(0.3, 0.3, 4, 4);
    for c in [c.clone(), loaded(&c, 0.0, 0.0, 0.0), loaded(&c, 500.0, 100.0, 0.0)] {
        match c.validate().unwrap().buckling() {
            Err(Error::InvalidParameter { key, .. }) => assert_eq!(key, "load"),
            other => panic!("expected an error naming load, got {other:?}"),
        }
    }
    // Tension does not buckle a spline plate either.
    let s = spline(&loaded(&c, 500.0, 0.0, 0.0), 8);
    assert!(matches!(s.validate().unwrap().buckling(), Err(Error::InvalidParameter { key, .. }) if key == "load"));
}

/// Held edges, uniform heating (MODEL.md section 11): an isotropic SSSS
/// plate buckles at dT_cr = pi^2 h^2 (1/a^2 + 1/b^2) / (12 (1 + nu) alpha),
/// mode (1,1). `load_factor` is the factor on the whole [load]: with
/// delta_t = 1 K it is dT_cr itself; with a mechanical part too it scales both.
#[test]
fn thermal_buckling_of_a_held_isotropic_plate() {
    let (a, b, h, nu, alpha) = (0.3, 0.2, 0.002, 0.3, 23e-6);
    let text = |load: &str| {
        format!(
            "[plate]\nlength = {a}\nwidth = {b}\n[modes]\nx = 6\ny = 6\n\
             [materials.al]\nkind = \"isotropic\"\nyoungs_modulus = 70e9\npoisson_ratio = {nu}\ndensity = 2700.0\n\
             thermal_expansion = {alpha:e}\n[[layer]]\nthickness = {h}\nmaterial = \"al\"\n[load]\n{load}\n"
        )
    };
    let closed = PI * PI * h * h * (1.0 / (a * a) + 1.0 / (b * b)) / (12.0 * (1.0 + nu) * alpha);
    let r = Config::from_toml_str(&text("delta_t = 1.0")).unwrap().validate().unwrap().buckling().unwrap();
    assert!((r.load_factor / closed - 1.0).abs() < 1e-12, "{} vs {closed}", r.load_factor);
    assert_eq!(r.mode, (1, 1));
    // Heating by half of dT_cr lowers the fundamental frequency as
    // omega^2 (1 - dT/dT_cr) (the (1,1) mode under equal biaxial compression).
    let freq = |load: &str| {
        let m = Config::from_toml_str(&text(load)).unwrap().validate().unwrap();
        m.system().unwrap().natural_modes()[0].omega
    };
    let (w0, w) = (freq("delta_t = 0.0"), freq(&format!("delta_t = {}", 0.5 * closed)));
    assert!((w * w / (w0 * w0) - 0.5).abs() < 1e-10, "{}", w * w / (w0 * w0));
    // Past dT_cr every analysis refuses, naming `load`.
    let past = Config::from_toml_str(&text(&format!("delta_t = {}", 1.1 * closed))).unwrap().validate().unwrap();
    match past.system() {
        Err(Error::InvalidParameter { key, .. }) => assert_eq!(key, "load"),
        other => panic!("{other:?}"),
    }
}

/// The preset `thermal` (the crossply skin at 20 K on held edges): its
/// study's whole range of delta_t lies below the critical temperature
/// dT_cr = 20 s of its own buckling run, and over it Ma_c falls (the
/// compression softens the flutter pair) and stays a flutter point.
#[test]
fn the_thermal_preset_studies_a_heated_panel_below_buckling() {
    use aeroplate::input::presets::{preset, Figure};
    use aeroplate::studies::study::{Axis, Compute, Study};
    let p = preset("thermal").unwrap();
    let model = p.config.validate().unwrap();
    let dt_cr = p.config.load.as_ref().unwrap().delta_t * model.buckling().unwrap().load_factor;
    let Figure::Study { vary, critical_mach: true, limit_cycles: false } = &p.figure else { panic!("a study of Ma_c") };
    let axes: Vec<Axis> = vary.iter().map(|v| Axis::parse(v).unwrap()).collect();
    assert_eq!(axes[0].key, "load.delta_t");
    let top = axes[0].values.iter().map(|v| v.as_float().unwrap()).fold(f64::MIN, f64::max);
    assert!(top < dt_cr, "the study reaches {top} K, the plate buckles at {dt_cr} K");
    // (The trend on a 24 x 8 basis, a quarter of the preset's cost.)
    let small = p.config.with_value("modes.x", "24").unwrap().with_value("modes.y", "8").unwrap();
    let study = Study::new(&small.validate().unwrap(), axes, Compute::CriticalMach, Some(1)).unwrap();
    let mach: Vec<f64> =
        (0..study.len()).map(|i| study.point(i).outcome.unwrap().flutter.unwrap().critical_mach.unwrap()).collect();
    assert!(mach.windows(2).all(|w| w[1] < w[0]), "{mach:?}");
}

#[test]
fn a_load_far_past_the_plates_scale_is_refused_naming_its_key() {
    // N_ref = pi^2 sqrt(D11 D22) / min(a, b)^2 (isotropic: pi^2 D / b^2);
    // at most 1e6 N_ref is accepted (input/load.rs).
    let (a, b) = (0.3, 0.2);
    let n_ref = PI * PI * d() / (b * b);
    let c = plate(a, b, 4, 4);
    for key in ["nx", "ny", "nxy"] {
        let (mut nx, mut ny, mut nxy) = (0.0, 0.0, 0.0);
        *[&mut nx, &mut ny, &mut nxy][["nx", "ny", "nxy"].iter().position(|k| *k == key).unwrap()] = -1e12;
        let e = loaded(&c, nx, ny, nxy).validate().unwrap_err();
        assert_eq!(e.key(), Some(format!("load.{key}").as_str()), "{e}");
        assert!(e.is_input_error());
    }
    // Just inside the limit the case is accepted (it buckles, so only the
    // buckling analysis runs: its factor is the closed form's N_cr / |N|).
    let inside = loaded(&c, -0.9e6 * n_ref, 0.0, 0.0).validate().unwrap();
    assert!(inside.buckling().unwrap().load_factor < 1e-5);
    // A temperature rise whose thermal resultant is past it: named by delta_t.
    // (The GPL shorthand's matrix expands by 60e-6 /K by default.)
    let hot = c.with_value("load.delta_t", "1e9").unwrap();
    assert_eq!(hot.validate().unwrap_err().key(), Some("load.delta_t"));
}
