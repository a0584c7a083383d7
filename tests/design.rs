//! Control design (`aeroplate::studies::design`): the optimiser's optimum
//! against a brute-force grid over a gain and the patch position on a
//! coarse basis, the returned design re-checked, and the `[design]` errors.
#![allow(clippy::unwrap_used)]

use aeroplate::input::config::DesignConfig;
use aeroplate::studies::design::design;
use aeroplate::{Config, Error};

/// The built-in case on the 8 x 4 sine basis (whole space, 32 coordinates).
fn coarse() -> Config {
    let mut c = Config::default();
    (c.modes.x, c.modes.y, c.modes.retained) = (Some(8), Some(4), None);
    c.analysis.mach_max = 20.0;
    c
}

fn with_design(c: Config, free: &[(&str, [f64; 2])]) -> Config {
    let free = free.iter().map(|(k, b)| (k.to_string(), *b)).collect();
    Config { design: Some(DesignConfig::new(free)), ..c }
}

fn mach(c: &Config, kd: f64, xc: f64) -> f64 {
    let c = c.with_value("control.kd", &kd.to_string()).unwrap();
    let c = c.with_value("patch.x", &format!("[{}, {}]", xc - 0.1, xc + 0.1)).unwrap();
    c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap_or(f64::NAN)
}

#[test]
fn the_optimum_matches_a_brute_force_grid_over_gain_and_position() {
    // Kd in [0, 3e5] and the patch centre x in [0.15, 0.45] (a 0.2 m wide patch).
    let base = coarse().with_value("patch.x", "[0.1, 0.3]").unwrap();
    let c = with_design(base.clone(), &[("control.kd", [0.0, 3e5]), ("patch.x", [0.15, 0.45])]);
    let r = design(&c.validate().unwrap()).unwrap();
    assert_eq!(r.status, "optimal");
    let (kd, x) = (r.free[0].value, r.free[1].value);
    let best = r.critical_mach.unwrap();
    assert!(best > r.start_mach.unwrap());
    // The grid: 4 gains x 13 positions (0.025 m).
    let (mut grid_best, mut at) = (f64::NEG_INFINITY, (0.0, 0.0));
    for i in 0..4 {
        for j in 0..13 {
            let (g, xc) = (1e5 * i as f64, 0.15 + 0.025 * j as f64);
            let m = mach(&base, g, xc);
            if m > grid_best {
                (grid_best, at) = (m, (g, xc));
            }
        }
    }
    // Same optimum to the grid's resolution: the gain at the same (upper)
    // bound, the position within one grid step, Ma_c within the grid's
    // variation there (the two neighbouring grid values differ by 0.11).
    assert_eq!(kd, 3e5);
    assert_eq!(at.0, 3e5);
    assert_eq!(r.free[0].active.as_deref(), Some("upper"));
    assert!((x - at.1).abs() <= 0.025, "optimiser x {x}, grid x {}", at.1);
    assert!((best - grid_best).abs() < 0.01, "optimiser {best}, grid {grid_best}");
    // A local optimum: no point 2 mm or 5 mm to either side is higher.
    for dx in [-5e-3, -2e-3, 2e-3, 5e-3] {
        let m = mach(&base, 3e5, x + dx);
        assert!(m <= best + 1e-9, "x {}: {m} above the optimum {best}", x + dx);
    }
    // The returned design, re-run converged, meets its constraint.
    assert_eq!(r.check_feasible, Some(true));
    let check = r.check.as_ref().unwrap().critical_mach.unwrap();
    assert!((check - best).abs() < 1e-3 * best, "{check} vs {best}");
    assert!(r.evaluations < 100, "{} evaluations", r.evaluations);
}

#[test]
fn bad_designs_are_named() {
    let key = |c: Config| match design(&c.validate().unwrap()) {
        Err(Error::InvalidParameter { key, .. }) => key,
        other => panic!("{other:?}"),
    };
    // A free parameter that does not exist.
    assert_eq!(key(with_design(coarse(), &[("control.kx", [0.0, 1.0])])), "design.free.control.kx");
    assert_eq!(key(with_design(coarse(), &[("patch.2.kd", [0.0, 1.0])])), "design.free.patch.2.kd");
    // Bounds that exclude the start (Kd = 0).
    assert_eq!(key(with_design(coarse(), &[("control.kd", [1e3, 1e5])])), "design.free.control.kd");
    // Bounds that push the patch off the plate (x in [0.2, 0.4] on a 0.6 m plate).
    assert_eq!(key(with_design(coarse(), &[("patch.x", [0.05, 0.3])])), "design.free.patch.x");
    assert_eq!(key(with_design(coarse(), &[("patch.x[1]", [0.1, 0.5])])), "design.free.patch.x[1]");
    // No [design] at all.
    assert!(matches!(design(&coarse().validate().unwrap()), Err(Error::InvalidParameter { .. })));
}

#[test]
fn an_infeasible_start_is_reported_as_infeasible() {
    // Acceleration feedback from the centre's point sensor drives a kHz
    // mode unstable without flow (spillover; the 16 x 8 basis has the
    // mode): not a design to improve.
    let mut c = coarse();
    (c.modes.x, c.modes.y) = (Some(16), Some(8));
    let c = c.with_value("control.kd", "2e5").unwrap().with_value("control.ka", "0.5").unwrap();
    let r = design(&with_design(c, &[("control.kd", [0.0, 3e5])]).validate().unwrap()).unwrap();
    assert_eq!(r.status, "infeasible");
    assert!(r.growth_rate.value > 0.0, "{:?}", r.growth_rate);
    assert!(r.check.is_none());
}

#[test]
fn a_voltage_limit_binds_the_gain_where_the_disturbance_reaches_it() {
    // Ma_c rises with Kd; the peak voltage of the disturbance (1 mm of the
    // first mode at Mach 7.7) rises with it too, so the optimum is the gain
    // at which the peak is the limit. The independent figure: that gain by
    // bisection on direct response runs.
    let mut c = with_design(coarse(), &[("control.kd", [0.0, 3e5])]);
    let d = c.design.as_mut().unwrap();
    (d.max_voltage, d.voltage_mach) = (Some(200.0), Some(7.7));
    let r = design(&c.validate().unwrap()).unwrap();
    assert_eq!(r.status, "optimal");
    let v = r.voltage.unwrap();
    assert!(v.active && v.value <= 200.0 && v.value > 199.0, "{v:?}");
    let peak = |kd: f64| {
        let c = coarse().with_value("control.kd", &kd.to_string()).unwrap();
        let spec = aeroplate::ResponseSpec::new(7.7, 0.05, 2001);
        c.validate().unwrap().system().unwrap().response(&spec).unwrap().peak_voltage.unwrap()
    };
    let (mut lo, mut hi) = (0.0, 3e5);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if peak(mid) <= 200.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let kd = r.free[0].value;
    assert!((kd - lo).abs() <= 5e-3 * lo, "optimiser Kd {kd}, bisection {lo}");
}
