//! `[discretization] kind = "auto"`: the basis a case needs, converged.
//! A case with a patch goes to the spline basis, grown until its reported
//! relative error in Ma_c is at most 1e-5 (`AUTO_TARGET`); a plain SSSS
//! plate stays on the sine basis, whose modes are exact there.
//!
//! Reference for the built-in case: Ma_c = 7.907000 +- 0.000001, the limit
//! of the whole-space spline values on scaled meshes of 12 ... 96 spans
//! (7.9076480, 7.9072532, 7.9071417, 7.9070938, 7.9070682, 7.9070527,
//! 7.9070349; triples from 24 spans up fit orders 1.41-1.45 and limits
//! 7.906999-7.907001; docs/spline.md, "Convergence of the critical Mach
//! number"), inside both sine extrapolations (7.9124 +- 0.0152 on 48 x 16,
//! 7.9102 +- 0.0078 on 72 x 24).
#![allow(clippy::unwrap_used)]

use aeroplate::input::discretization::{Kind, AUTO_TARGET};
use aeroplate::studies::convergence::critical_mach_to_target;
use aeroplate::{Config, FlutterStatus};

const CONVERGED: f64 = 7.907000;
const CONVERGED_ERROR: f64 = 1e-6;

fn auto() -> Config {
    let mut c = Config::default();
    c.discretization.kind = Kind::Auto;
    c
}

#[test]
fn a_patch_case_runs_on_the_spline_basis_to_a_relative_error_of_1e5() {
    let model = auto().validate().unwrap();
    assert_eq!(model.discretization().name(), "spline");
    let cfg = model.config();
    assert_eq!(cfg.discretization.kind, Kind::Spline, "the printed case shows the basis auto chose");
    assert_eq!(cfg.modes.target.map(|t| t.relative_error), Some(AUTO_TARGET));
    let (r, conv) = critical_mach_to_target(&model).unwrap();
    assert_eq!(r.status, FlutterStatus::Flutter);
    let e = conv.extrapolation.unwrap();
    assert!(e.error <= AUTO_TARGET * e.limit, "reported {} +- {}", e.limit, e.error);
    assert!(conv.aligned, "grown to scaled meshes");
    assert!(e.order.is_some());
    // The bar covers the converged value, and the value is not far inside
    // it by luck: the requested level itself is within 2e-5 of it.
    assert!((e.limit - CONVERGED).abs() <= e.error + CONVERGED_ERROR, "{} +- {} vs {CONVERGED}", e.limit, e.error);
    let v = r.critical_mach.unwrap();
    assert!((v - CONVERGED).abs() < 2e-5 * CONVERGED, "{v}");
    assert!(r.modal_mach.is_some(), "refined in the whole space");
}

#[test]
fn a_plain_plate_stays_on_the_sine_basis_and_other_cases_go_to_the_spline() {
    let mut c = auto();
    c.patch = None;
    c.control = None;
    let m = c.validate().unwrap();
    assert_eq!(m.discretization().name(), "sine");
    assert_eq!(m.config().discretization.kind, Kind::Sine);
    assert!(m.config().modes.target.is_none(), "no target is implied without a patch");
    // Clamped edges: the sine basis cannot carry them.
    c.plate.edges = "CCCC".into();
    let m = c.validate().unwrap();
    assert_eq!(m.discretization().name(), "spline");
    assert!(m.config().modes.target.is_none());
    // A spline key says which basis is meant.
    let mut c = auto();
    c.patch = None;
    c.control = None;
    c.discretization.spans = Some(8);
    assert_eq!(c.validate().unwrap().discretization().name(), "spline");
    // The user's own target wins.
    let mut c = auto();
    c.modes.target = Some(aeroplate::input::config::ConvergenceTarget { relative_error: 1e-3 });
    assert_eq!(c.validate().unwrap().config().modes.target.unwrap().relative_error, 1e-3);
    // Without auto, nothing changes: the default is the paper's sine basis.
    assert_eq!(Config::default().validate().unwrap().discretization().name(), "sine");
}
