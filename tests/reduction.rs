//! The structural-mode reduction against the full sine-basis model.

use aeroplate_suite::paper_plate;

fn ma(mx: usize, my: usize, k: Option<usize>, pattern: &str) -> f64 {
    let c = paper_plate(mx, my, k).with_value("gpl.pattern", pattern).unwrap();
    c.validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap()
}

#[test]
fn retained_structural_modes_reproduce_the_full_model() {
    // An independent implementation (O-GPL, 24 x 10): 30 retained
    // modes within 0.04 %, 50 within 0.005 % of the full model.
    let full = ma(24, 10, None, "O");
    let e30 = (ma(24, 10, Some(30), "O") / full - 1.0).abs();
    let e50 = (ma(24, 10, Some(50), "O") / full - 1.0).abs();
    assert!(e30 < 5e-4, "30 modes {e30}");
    assert!(e50 < 6.25e-5, "50 modes {e50}");
    assert!(e50 < e30);
}

#[test]
fn all_modes_retained_is_the_full_model() {
    let full = ma(8, 4, None, "O");
    assert!((ma(8, 4, Some(32), "O") - full).abs() < 2e-6);
}

#[test]
fn truncating_an_assembled_system_equals_assembling_with_fewer_modes() {
    // What the convergence report's retained check relies on: one assembly
    // with 2k modes serves the k-mode result too, bit for bit.
    let direct = paper_plate(12, 4, Some(10)).validate().unwrap().system().unwrap();
    let big = paper_plate(12, 4, Some(20)).validate().unwrap().system().unwrap();
    let cut = big.truncated(10).unwrap();
    assert_eq!(cut.dof(), 10);
    assert_eq!(cut.modes().omega, direct.modes().omega);
    assert_eq!(cut.modes().labels, direct.modes().labels);
    assert_eq!(cut.critical_mach().unwrap(), direct.critical_mach().unwrap());
    assert_eq!(cut.eigenvalues(3.0).unwrap(), direct.eigenvalues(3.0).unwrap());
}
