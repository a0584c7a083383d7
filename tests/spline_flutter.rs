//! Flutter on the spline basis through the real path (`[discretization]
//! kind = "spline"`, `plate.edges`): Dowell's simply supported square plate,
//! the clamped leading and trailing edges of a long plate against the
//! 2-D clamped-clamped panel, and the patch cases against the sine basis'
//! extrapolation.
#![allow(clippy::unwrap_used)]

use aeroplate::input::discretization::Kind;
use aeroplate::{Config, Pattern};
use aeroplate_suite::isotropic_plate;

fn spline(mut c: Config, edges: &str, spans: usize, retained: usize) -> Config {
    c.discretization.kind = Kind::Spline;
    (c.modes.x, c.modes.y) = (None, None);
    c.discretization.spans = Some(spans);
    c.modes.retained = Some(retained);
    c.plate.edges = edges.to_string();
    c
}

fn lambda_cr(c: &Config) -> f64 {
    let mut c = c.clone();
    c.analysis.mach_max = 200.0;
    c.analysis.tolerance = 1e-7;
    c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_lambda.unwrap()
}

fn plate(b: f64) -> Config {
    let mut c = isotropic_plate(0.3, 0.006, 12, 1, false);
    c.plate.width = b;
    c
}

#[test]
fn ssss_square_plate_meets_dowell() {
    // Sine basis, 10 x-modes: 512.602 (tests/dowell.rs); Dowell 512.6.
    let l = lambda_cr(&spline(plate(0.3), "SSSS", 12, 20));
    assert!((l / 512.6 - 1.0).abs() < 2.5e-3, "spline lambda_cr = {l}");
}

#[test]
fn clamped_leading_and_trailing_edges_approach_the_clamped_clamped_panel() {
    // C at x = 0 and x = a, S on the long sides: lambda_cr falls toward the
    // 2-D clamped-clamped panel's 636.6 (Dowell) like (a/b)^2, as the
    // simply supported plate falls toward the 2-D 343.3.
    let cc: Vec<f64> = [0.6, 1.2].iter().map(|&b| lambda_cr(&spline(plate(b), "CSCS", 10, 60))).collect();
    assert!(cc[0] > cc[1] && cc[1] > 636.6, "{cc:?}");
    let limit = (4.0 * cc[1] - cc[0]) / 3.0;
    assert!((limit / 636.6 - 1.0).abs() < 5e-3, "a/b -> 0: {limit} ({cc:?})");
    // The same spline space with S edges reproduces the sine basis.
    let ss = lambda_cr(&spline(plate(1.2), "SSSS", 10, 60));
    let sine = lambda_cr(&plate(1.2));
    assert!((ss / sine - 1.0).abs() < 2e-3, "SSSS spline {ss} vs sine {sine}");
}

fn patch_case_mach(pattern: Pattern) -> f64 {
    let mut c = Config::default();
    c.gpl.pattern = pattern;
    c.discretization.kind = Kind::Spline;
    (c.modes.x, c.modes.y) = (None, None);
    c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap()
}

#[test]
fn patch_cases_agree_with_the_sine_extrapolation() {
    // The sine basis extrapolates the built-in X case to 7.912 +- 0.015 and
    // the O-GPL case to 3.892 +- 0.011 (48 x 16 -> 40).
    let x = patch_case_mach(Pattern::X);
    assert!((x - 7.912).abs() <= 0.015, "X: {x}");
    let o = patch_case_mach(Pattern::O);
    assert!((o - 3.892).abs() <= 0.011, "O: {o}");
}

#[test]
fn dense_matrices_only_below_the_limit() {
    let mut c = spline(Config::default(), "CCCC", 6, 12);
    c.analysis.mach_max = 40.0;
    let small = c.validate().unwrap().system().unwrap();
    let (m, _, k) = small.matrices(3.0).unwrap();
    assert_eq!(m.nrows(), small.assembled().dof());
    assert!(k.nrows() <= aeroplate::discretization::matrices::DENSE_LIMIT);
    c.discretization.spans = Some(40);
    let big = c.validate().unwrap().system().unwrap();
    assert!(big.assembled().dof() > aeroplate::discretization::matrices::DENSE_LIMIT);
    assert!(big.assembled().m.is_sparse() && !big.assembled().has_dense(), "no dense N x N matrix is kept");
    let err = big.matrices(3.0).unwrap_err();
    assert_eq!(err.key(), Some("discretization.spans"), "{err}");
    // The analyses still run on it.
    assert!(big.critical_mach().unwrap().critical_mach.is_some());
}
