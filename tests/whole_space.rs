//! The critical point of a whole spline discretization
//! (`aeroplate::analysis::refine`): the flutter search runs on the lowest
//! structural modes, and Newton's method on the unreduced equations
//! T(i omega, Ma) r = 0 (MODEL.md section 6) moves it to the critical point
//! of every coordinate. Checked against a second method (the search on
//! every structural mode, an exact change of basis), for independence
//! from the retained modes, and through the convergence report on scaled
//! meshes (built-in case, docs/spline.md).
#![allow(clippy::unwrap_used)]

use aeroplate::input::discretization::Kind;
use aeroplate::studies::convergence::critical_mach_converged;
use aeroplate::{c64, Config};
use faer::Mat;

fn spline(spans: usize, retained: usize) -> Config {
    let mut c = Config::default();
    c.discretization.kind = Kind::Spline;
    (c.modes.x, c.modes.y) = (None, None);
    c.discretization.spans = Some(spans);
    c.modes.retained = Some(retained);
    c
}

#[test]
fn the_refined_point_is_the_search_of_every_structural_mode() {
    // 4 base spans, ungraded: under two hundred coordinates. Keeping every structural
    // mode makes the modal system an exact change of basis, so its search
    // (the scan and bisection of the dense spectra, no Newton) is a second
    // method for the critical point of the whole space.
    let mut c = spline(4, 12);
    c.discretization.levels = Some(0);
    c.analysis.tolerance = 1e-10;
    let sys = c.validate().unwrap().system().unwrap();
    let n = sys.assembled().dof();
    assert!(n > 12 && n <= 400, "{n} coordinates");
    let r = sys.critical_mach().unwrap();
    let (mach, modal) = (r.critical_mach.unwrap(), r.modal_mach.expect("refined"));
    c.modes.retained = Some(n);
    let all = c.validate().unwrap().system().unwrap();
    assert_eq!(all.dof(), n);
    let full = all.critical_mach().unwrap();
    assert!(full.modal_mach.is_none(), "nothing left to refine");
    let exact = full.critical_mach.unwrap();
    // The 12-mode reduction is measurably off; the refined point is not.
    assert!((modal - exact).abs() > 1e-5 * exact, "reduced {modal} vs all modes {exact}");
    assert!((mach - exact).abs() < 1e-9 * exact, "refined {mach} vs all modes {exact}");
    let (f, g) = (r.flutter_frequency_hz.unwrap(), full.flutter_frequency_hz.unwrap());
    assert!((f / g - 1.0).abs() < 1e-7, "{f} vs {g} Hz");
    // And T(i omega, Ma) is singular there: its smallest singular value,
    // from the dense physical matrices, is at rounding.
    let omega = r.critical_eigenvalue.unwrap().im;
    let (m, cm, k) = sys.matrices(mach).unwrap();
    let s = c64::new(0.0, omega);
    let t = Mat::from_fn(n, n, |i, j| s * s * m[(i, j)] + s * cm[(i, j)] + c64::new(k[(i, j)], 0.0));
    let sv = t.singular_values().unwrap();
    assert!(sv[n - 1] / sv[0] < 1e-15, "smallest singular value ratio {:e}", sv[n - 1] / sv[0]);
}

#[test]
fn the_refined_point_does_not_depend_on_the_retained_modes() {
    let at = |k: usize| spline(12, k).validate().unwrap().system().unwrap().critical_mach().unwrap();
    let (a, b) = (at(20), at(40));
    let (ma, mb) = (a.critical_mach.unwrap(), b.critical_mach.unwrap());
    // Reduced: 7.88930 (20) and 7.90769 (40), 2.3e-3 apart; refined: equal to rounding.
    assert!((a.modal_mach.unwrap() - b.modal_mach.unwrap()).abs() > 1e-3);
    assert!((ma / mb - 1.0).abs() < 1e-9, "{ma} vs {mb}");
    assert!((a.flutter_frequency_hz.unwrap() / b.flutter_frequency_hz.unwrap() - 1.0).abs() < 1e-9);
}

#[test]
fn scaled_meshes_give_an_error_bar_below_1e5_that_predicts_a_finer_mesh() {
    // 48 base spans: levels 12, 24, 36, 48 divide the patch's pieces (a/3,
    // b/4, b/2) into equal spans, so the meshes are scaled copies.
    let model = spline(48, 40).validate().unwrap();
    let (r, conv) = critical_mach_converged(&model).unwrap();
    assert!(conv.aligned && conv.retained_check.is_none());
    let e = conv.extrapolation.unwrap();
    let p = e.order.expect("an order fitted on scaled meshes");
    assert!(e.error / e.limit <= 1e-5, "{} +- {} ({:e})", e.limit, e.error, e.error / e.limit);
    // The law fitted on 12 ... 48 spans predicts 60 spans, which it never saw.
    let v48 = r.critical_mach.unwrap();
    let v60 = spline(60, 20).validate().unwrap().system().unwrap().critical_mach().unwrap().critical_mach.unwrap();
    let predicted = e.limit + (v48 - e.limit) * (48.0f64 / 60.0).powf(p);
    assert!(
        (predicted - v60).abs() <= 0.1 * (v60 - e.limit).abs(),
        "predicted {predicted}, computed {v60} (limit {})",
        e.limit
    );
}

#[test]
fn unscaled_meshes_claim_no_order_and_cover_the_converged_value() {
    // 12 base spans: levels 6, 8, 10, 12 round differently in each piece.
    let (_, fine) = critical_mach_converged(&spline(48, 40).validate().unwrap()).unwrap();
    let truth = fine.extrapolation.unwrap();
    for spans in [12, 16, 24] {
        let (_, conv) = critical_mach_converged(&spline(spans, 40).validate().unwrap()).unwrap();
        assert!(!conv.aligned);
        let e = conv.extrapolation.unwrap();
        assert!(e.order.is_none());
        assert!(
            (e.limit - truth.limit).abs() + truth.error <= e.error,
            "{spans} spans: {} +- {} vs {} +- {}",
            e.limit,
            e.error,
            truth.limit,
            truth.error
        );
    }
}

#[test]
fn a_refined_point_outside_the_searched_range_is_not_taken() {
    // 20 modes: the reduction crosses at 7.8893, the whole space at 7.9076.
    let mut c = spline(12, 20);
    c.analysis.mach_max = 7.9;
    let r = c.validate().unwrap().system().unwrap().critical_mach().unwrap();
    let m = r.critical_mach.unwrap();
    assert!(r.modal_mach.is_none() && m < 7.9 && (m - 7.8893).abs() < 1e-3, "{m} {:?}", r.modal_mach);
    c.analysis.mach_max = 8.0;
    let r = c.validate().unwrap().system().unwrap().critical_mach().unwrap();
    assert!((r.critical_mach.unwrap() - 7.907648).abs() < 1e-5 && r.modal_mach.is_some());
}

#[test]
fn a_spline_grows_to_a_span_count_with_scaled_levels() {
    let spans = |c: &Config| {
        let m = c.validate().unwrap();
        let r = m.discretization().grown(m.structure()).unwrap().refinement(m.structure());
        (r.levels.iter().map(|l| l.measure as usize).collect::<Vec<_>>(), r.aligned)
    };
    // The built-in patch (a/3, 2a/3; b/4, 3b/4): 12 -> the next multiple of 4 x 12 at or past 18.
    assert_eq!(spans(&spline(12, 40)), (vec![12, 24, 36, 48], true));
    assert_eq!(spans(&spline(48, 40)), (vec![24, 48, 72, 96], true));
    // No patch: every count divides the plate; 12 -> 20.
    let mut plain = spline(12, 40);
    plain.patch = None;
    plain.control = None;
    assert_eq!(spans(&plain), (vec![5, 10, 15, 20], true));
}

#[test]
fn continued_levels_equal_their_own_search_and_refinement() {
    // A convergence report searches only its coarsest level and continues
    // that critical point to the finer ones (Newton from inverse iteration,
    // no structural modes of their own). Each level searched and refined
    // on its own is a second method for the same point.
    let model = spline(16, 40).validate().unwrap();
    let (r, conv) = critical_mach_converged(&model).unwrap();
    let levels = model.discretization().refinement(model.structure()).levels;
    assert_eq!(conv.sequence.len(), levels.len());
    for (level, &(size, continued)) in levels.iter().zip(&conv.sequence) {
        assert_eq!(level.size, size);
        let own = model.with_discretization(level.discretization.clone(), Some(40)).system().unwrap();
        let alone = own.critical_mach().unwrap();
        assert!(alone.modal_mach.is_some(), "refined on its own");
        let m = alone.critical_mach.unwrap();
        assert!((continued - m).abs() < 1e-8 * m, "{size:?}: continued {continued} vs own {m}");
    }
    // The requested level's result is its own point, with the coarsest
    // level's search behind it.
    let finest = levels.last().unwrap();
    let own = model.with_discretization(finest.discretization.clone(), Some(40)).system().unwrap();
    let alone = own.critical_mach().unwrap();
    assert_eq!(r.modes, finest.size);
    assert_eq!(r.coalescing_modes, alone.coalescing_modes);
    let (f, g) = (r.flutter_frequency_hz.unwrap(), alone.flutter_frequency_hz.unwrap());
    assert!((f / g - 1.0).abs() < 1e-8, "{f} vs {g} Hz");
    let (l, l2) = (r.critical_lambda.unwrap(), alone.critical_lambda.unwrap());
    assert!((l / l2 - 1.0).abs() < 1e-8, "lambda {l} vs {l2}");
    let first = levels[0].discretization.clone();
    let coarse = model.with_discretization(first, Some(40)).system().unwrap().critical_mach().unwrap();
    assert_eq!(r.modal_mach, coarse.modal_mach, "the search ran on the coarsest level");
}

#[test]
fn a_refinement_that_is_not_taken_says_why() {
    // The built-in case on 8 x 4 sine modes reduced to 16: the reduction
    // flutters at 8.6166, the whole 32-coordinate basis at 8.5569. With the
    // search starting at Mach 8.58 the reduction's point is found, but its
    // refinement lands below the range: the result stays the reduction's,
    // and says so.
    use aeroplate::analysis::flutter::RefinementFailure;
    let mut c = aeroplate_suite::paper_plate(8, 4, Some(16));
    let whole = c.validate().unwrap().system().unwrap().critical_mach().unwrap();
    assert_eq!(whole.refinement_failure, None);
    let (reduced, refined) = (whole.modal_mach.unwrap(), whole.critical_mach.unwrap());
    assert!(refined < 8.58 && reduced > 8.58, "{reduced} {refined}");
    c.analysis.mach_min = 8.58;
    let r = c.validate().unwrap().system().unwrap().critical_mach().unwrap();
    assert_eq!(r.refinement_failure, Some(RefinementFailure::OutsideRange));
    assert_eq!(r.modal_mach, None);
    assert!((r.critical_mach.unwrap() - reduced).abs() < 2e-6, "{r:?} vs {reduced}");
}
