//! Convergence reports on real sequences: the paper plate (slow, ~1/m, the
//! patch's doing) and the isotropic plate (fast).

use aeroplate::studies::convergence::critical_mach_converged;
use aeroplate_suite::{isotropic_plate, paper_plate};

#[test]
fn paper_plate_converges_at_first_order_and_extrapolates() {
    // O-GPL, 40 x 16 reduced to 40 modes: levels 10x4, 20x8, 30x12, 40x16.
    let c = paper_plate(40, 16, Some(40)).with_value("gpl.pattern", "O").unwrap();
    let (r, conv) = critical_mach_converged(&c.validate().unwrap()).unwrap();
    assert_eq!(conv.sequence.len(), 4);
    let e = conv.extrapolation.unwrap();
    let p = e.order.unwrap();
    // The observed order is about 1 (an independent study: error ~ 1/m).
    assert!(p > 0.6 && p < 2.0, "order {p}");
    // Independent 1/m extrapolations, 3.877-3.886: agreement
    // within the 0.5 % convergence target; the band is informative.
    assert!((e.limit / 3.88 - 1.0).abs() < 0.005, "{e:?}");
    assert!(e.limit < conv.sequence.last().unwrap().1);
    assert!(e.error / e.limit < 0.015, "{e:?}");
    // The 40 x 16 value itself is about 1 % high, and the report says so.
    let rel = conv.relative_error_of_value().unwrap();
    assert!(rel > 0.005 && rel < 0.05, "{rel}");
    assert_eq!(conv.sequence.last().unwrap().1, r.critical_mach.unwrap());
}

#[test]
fn isotropic_plate_reports_a_high_order_and_a_tiny_error() {
    let mut c = isotropic_plate(0.3, 0.006, 20, 1, false);
    c.analysis.mach_max = 60.0;
    c.analysis.tolerance = 1e-9;
    let (_, conv) = critical_mach_converged(&c.validate().unwrap()).unwrap();
    let e = conv.extrapolation.unwrap();
    assert!(e.order.is_none_or(|p| p > 3.0), "{e:?}");
    assert!(e.error / e.limit < 2e-4, "{e:?}");
    assert!(conv.relative_error_of_value().unwrap() < 2e-4);
}

#[test]
fn a_target_grows_the_basis_until_met() {
    use aeroplate::studies::convergence::critical_mach_to_target;
    // O-GPL from 20 x 8 (retained 40): the 4-level estimate at 20 x 8 is
    // looser than 1 %, so the basis grows; the final estimate meets it.
    let c = paper_plate(20, 8, Some(40))
        .with_value("gpl.pattern", "O")
        .unwrap()
        .with_value("modes.target", "{ relative_error = 0.01 }")
        .unwrap();
    let (r, conv) = critical_mach_to_target(&c.validate().unwrap()).unwrap();
    let e = conv.extrapolation.unwrap();
    assert!(e.error <= 0.01 * e.limit, "{conv:?}");
    assert!(r.modes.0 > 20, "{:?}", r.modes);
    let bad = paper_plate(8, 4, None).with_value("modes.target", "{ relative_error = -1.0 }").unwrap();
    assert!(bad.validate().is_err());
}

#[test]
fn the_built_in_case_runs_converged_on_phase_aligned_levels() {
    // 48 x 16 -> 40 is four units of the patch edges' periods (6, 4): the
    // levels 12x4, 24x8, 36x12, 48x16 keep the edges' sine phase.
    let mut c = aeroplate::Config::default();
    c.discretization.kind = aeroplate::input::discretization::Kind::Sine;
    let (r, conv) = critical_mach_converged(&c.validate().unwrap()).unwrap();
    assert!(conv.aligned, "{conv:?}");
    assert_eq!(conv.periods, Some((6, 4)));
    assert_eq!(conv.sequence.iter().map(|s| s.0).collect::<Vec<_>>(), vec![(12, 4), (24, 8), (36, 12), (48, 16)]);
    let e = conv.extrapolation.unwrap();
    // The default's estimate within 0.5 %.
    assert!(e.error < 0.005 * e.limit, "{e:?}");
    let p = e.order.unwrap();
    assert!(p > 0.8 && p < 1.6, "order {p}");
    // An independent check the fit never saw: the law L + C m^-p fitted on
    // 12x4 ... 48x16 must predict the 84 x 28 basis (computed directly, 1.75
    // times finer) to a tenth of that basis's own distance from L.
    let v48 = r.critical_mach.unwrap();
    let c_coef = (v48 - e.limit) * 48f64.powf(p);
    let predicted = e.limit + c_coef * 84f64.powf(-p);
    let v84 = paper_plate(84, 28, Some(40)).validate().unwrap().system().unwrap().critical_mach().unwrap();
    let v84 = v84.critical_mach.unwrap();
    assert!(
        (predicted - v84).abs() < 0.1 * (v84 - e.limit).abs(),
        "predicted {predicted}, computed {v84}, L {}",
        e.limit
    );
    // ... and 84 x 28 lies between the limit (minus its error) and 48 x 16.
    assert!(v84 < v48 && v84 > e.limit - e.error, "{v84} {e:?}");
    // The 40 retained modes' reduction is refined in all 768 coordinates,
    // so no retained-mode check is made. The refined point is the limit of
    // growing reductions (measured: 40 modes 8.006609, 80 8.006706, 160
    // 8.0071068, 320 8.0070974; refined 8.0071085 from each): 160 modes'
    // reduction lies within 1 % of 40 modes' distance from it, and refining
    // either gives the same point.
    assert_eq!(conv.retained_check, None);
    // (The report's own modal_mach is its coarsest level's reduction.)
    let r40 = c.validate().unwrap().system().unwrap().critical_mach().unwrap();
    let (m40, refined) = (r40.modal_mach.unwrap(), r.critical_mach.unwrap());
    assert!((r40.critical_mach.unwrap() / refined - 1.0).abs() < 1e-9, "{r40:?} vs {refined}");
    let r160 = c.with_value("modes.retained", "160").unwrap().validate().unwrap().system().unwrap();
    let r160 = r160.critical_mach().unwrap();
    let m160 = r160.modal_mach.unwrap();
    println!("reductions: 40 modes {m40}, 160 modes {m160}; refined {refined}");
    assert!((m160 - refined).abs() <= 0.01 * (m40 - refined).abs(), "40: {m40}, 160: {m160}, refined {refined}");
    assert!((r160.critical_mach.unwrap() / refined - 1.0).abs() < 1e-9, "{r160:?} vs {refined}");
}

#[test]
fn unaligned_levels_are_flagged_and_a_full_basis_has_no_retained_check() {
    let (r, conv) = critical_mach_converged(&(paper_plate(40, 16, Some(40))).validate().unwrap()).unwrap();
    assert!(!conv.aligned);
    // The reduction to 40 modes is refined in the whole basis: no truncation to check.
    assert!(r.modal_mach.is_some() && conv.retained_check.is_none());
    let (_, conv) = critical_mach_converged(&(paper_plate(12, 4, None)).validate().unwrap()).unwrap();
    assert_eq!(conv.retained_check, None);
    assert_eq!(conv.retained_effect(), None);
}
