//! The convergence report's error bar covers every truncation: the basis
//! (the refinement sequence), the retained structural modes
//! (`modes.retained`, measured by the retained check; on the spline basis
//! refined away in the whole space) and the search tolerance. A plain aluminium plate converges in the sine basis far
//! below the retained-mode truncation, so every level of 48 x 16 -> 40
//! freezes at the truncated value; the report used to say +- 0 there.
#![allow(clippy::unwrap_used)]

use aeroplate::input::config::MatrixConfig;
use aeroplate::studies::convergence::critical_mach_converged;
use aeroplate::{Config, Piston};

fn aluminium(length: f64, width: f64) -> Config {
    let mut c = Config { patch: None, control: None, ..Config::default() };
    c.plate.length = length;
    c.plate.width = width;
    c.plate.thickness = Some(0.002);
    c.matrix = MatrixConfig { youngs_modulus: 70e9, density: 2700.0, poisson_ratio: 0.3, thermal_expansion: None };
    c.gpl.weight_fraction = 0.0;
    c.flow.aerodynamic_damping = false;
    c
}

/// Ma_c on a full (unreduced) sine basis of mx x my modes.
fn full_basis(c: &Config, mx: usize, my: usize) -> f64 {
    let mut c = c.clone();
    c.modes.x = Some(mx);
    c.modes.y = Some(my);
    c.modes.retained = None;
    c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap()
}

/// (L, error) of the report of `c` as configured.
fn bar(c: &Config) -> (f64, f64) {
    let (_, conv) = critical_mach_converged(&c.validate().unwrap()).unwrap();
    let e = conv.extrapolation.expect("an extrapolation");
    (e.limit, e.error)
}

#[test]
fn retained_mode_truncation_is_inside_the_error_bar() {
    for (a, b) in [(0.3, 0.3), (0.3, 0.6)] {
        let c = aluminium(a, b);
        let truth = full_basis(&c, 40, 4);
        if b == 0.3 {
            assert!((truth - 6.801166).abs() < 2e-6, "converged a/b = 1: {truth}");
        }
        let (l, e) = bar(&c);
        assert!(e > 0.0, "a/b = {}: {l} +- {e}", a / b);
        assert!((l - truth).abs() <= e, "a/b = {}: {l} +- {e} misses {truth}", a / b);
    }
}

#[test]
fn section42_error_bar_covers_the_converged_lambda() {
    let c = aeroplate::input::presets::preset("section42").unwrap().config;
    let m = c.validate().unwrap();
    let (l, e) = bar(&c);
    let lambda = |mach: f64| Piston::new(m.flow(), mach).zeta * m.length().powi(3) / m.d11();
    let (lo, hi) = (lambda(l - e), lambda(l + e));
    assert!(lo <= 752.8936 && 752.8936 <= hi, "lambda in [{lo}, {hi}] (Ma_c {l} +- {e})");
}

#[test]
fn spline_report_covers_the_converged_value() {
    // 12 retained modes of 8 spans: the search's reduction is refined in
    // the whole space, so the bar is the levels' (no retained-mode check).
    let mut c = aluminium(0.3, 0.3);
    c.discretization.kind = aeroplate::input::discretization::Kind::Spline;
    (c.modes.x, c.modes.y) = (None, None);
    c.discretization.spans = Some(8);
    c.modes.retained = Some(12);
    let truth = full_basis(&aluminium(0.3, 0.3), 40, 4);
    let (l, e) = bar(&c);
    assert!((l - truth).abs() <= e, "spline {l} +- {e} misses {truth}");
}
