//! Yawed flow (MODEL.md section 12):
//! Delta p = -zeta (cos L w_x + sin L w_y) - mu w_t. No closed form exists for the yawed panel, so the checks are
//! the exact symmetries of the problem:
//! - a square isotropic plate without patch at L = 90 degrees is the plate
//!   at L = 0 turned by 90 degrees: the same lambda_cr = zeta a^3 / D11;
//! - the mirror y -> b - y maps L to -L: lambda_cr(+L) = lambda_cr(-L);
//! - an a x b plate at L = 90 degrees is the b x a plate at L = 0: the same
//!   critical Mach number, and lambda_cr, whose length is the x side a,
//!   scales as lambda_cr(a x b, 90) (b/a)^3 = lambda_cr(b x a, 0).
//!
//! Both bases (the sine basis with swapped mode counts; the spline basis,
//! whose SSSS space is symmetric in x and y without a patch).
#![allow(clippy::unwrap_used)]

use aeroplate::input::discretization::Kind;
use aeroplate::{Config, FlutterResult};
use aeroplate_suite::isotropic_plate;

fn plate(a: f64, b: f64, mx: usize, my: usize) -> Config {
    let mut c = isotropic_plate(a, 0.006, mx, my, true);
    c.plate.width = b;
    c.analysis.mach_max = 60.0;
    c.analysis.tolerance = 1e-10;
    c
}

fn at(c: &Config, angle: f64) -> Config {
    c.with_value("flow.angle", &format!("{angle:?}")).unwrap()
}

fn flutter(c: &Config) -> FlutterResult {
    let r = c.validate().unwrap().system().unwrap().critical_mach().unwrap();
    assert_eq!(r.status, aeroplate::FlutterStatus::Flutter);
    r
}

fn spline(c: &Config) -> Config {
    let mut c = c.clone();
    c.discretization.kind = Kind::Spline;
    (c.modes.x, c.modes.y) = (None, None);
    c.discretization.spans = Some(8);
    c.modes.retained = Some(24);
    c
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn a_square_plate_at_ninety_degrees_is_the_plate_at_zero() {
    for c in [plate(0.3, 0.3, 6, 6), spline(&plate(0.3, 0.3, 1, 1))] {
        let r0 = flutter(&c);
        let r90 = flutter(&at(&c, 90.0));
        let (l0, l90) = (r0.critical_lambda.unwrap(), r90.critical_lambda.unwrap());
        assert!(rel(l90, l0) < 1e-8, "{l90} vs {l0}");
        assert_eq!(r0.flow_angle, None);
        assert_eq!(r90.flow_angle, Some(90.0));
        // The coalescing modes turn with the flow: (1,1)-(2,1) becomes (1,1)-(1,2).
        let [a, b] = r0.coalescing_modes.unwrap();
        assert_eq!(r90.coalescing_modes.unwrap(), [(a.1, a.0), (b.1, b.0)]);
        // And 270 (flow along -y) is 90 mirrored: the same again.
        assert!(rel(flutter(&at(&c, 270.0)).critical_lambda.unwrap(), l0) < 1e-8);
        // The diagonal x <-> y maps L to 90 - L: 60 degrees equals 30.
        let (l30, l60) =
            (flutter(&at(&c, 30.0)).critical_lambda.unwrap(), flutter(&at(&c, 60.0)).critical_lambda.unwrap());
        assert!(rel(l60, l30) < 1e-8, "{l60} vs {l30}");
    }
}

#[test]
fn lambda_is_even_in_the_angle() {
    for c in [plate(0.4, 0.3, 6, 5), spline(&plate(0.4, 0.3, 1, 1))] {
        let (p, m) = (flutter(&at(&c, 30.0)), flutter(&at(&c, -30.0)));
        let (lp, lm) = (p.critical_lambda.unwrap(), m.critical_lambda.unwrap());
        assert!(rel(lp, lm) < 1e-8, "{lp} vs {lm}");
        // A yawed flow is a different problem from the flow along x.
        let l0 = flutter(&c).critical_lambda.unwrap();
        assert!(rel(lp, l0) > 1e-3, "{lp} vs {l0}");
    }
}

#[test]
fn a_plate_at_ninety_degrees_is_the_swapped_plate_at_zero() {
    let (a, b) = (0.45, 0.3);
    let yawed = flutter(&at(&plate(a, b, 4, 6), 90.0));
    let swapped = flutter(&plate(b, a, 6, 4));
    let (m90, m0) = (yawed.critical_mach.unwrap(), swapped.critical_mach.unwrap());
    assert!(rel(m90, m0) < 1e-8, "{m90} vs {m0}");
    let scaled = yawed.critical_lambda.unwrap() * (b / a).powi(3);
    assert!(rel(scaled, swapped.critical_lambda.unwrap()) < 1e-8);
    // The spline basis: the same spans along each side, swapped.
    let yawed = flutter(&spline(&at(&plate(a, b, 1, 1), 90.0)));
    let swapped = flutter(&spline(&plate(b, a, 1, 1)));
    assert!(rel(yawed.critical_mach.unwrap(), swapped.critical_mach.unwrap()) < 1e-8);
}
