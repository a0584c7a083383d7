//! The critical-Mach search on the 8 x 4 paper plate: the same Ma_c (to the
//! tolerance) whichever source of eigenvalue slopes it uses, and a bounded
//! number of spectrum evaluations. (Speed is measured in benches/, not here.)

use aeroplate::analysis::flutter::Sensitivities;
use aeroplate::Config;

#[test]
fn both_slope_sources_give_the_same_critical_mach() {
    for (pattern, mach) in [("X", 8.5568763), ("O", 4.2596998)] {
        let mut c = Config::default();
        (c.modes.x, c.modes.y, c.modes.retained) = (Some(8), Some(4), None);
        let c = c.with_value("gpl.pattern", pattern).unwrap().with_value("analysis.tolerance", "1e-6").unwrap();
        let sys = c.validate().unwrap().system().unwrap();
        let p = sys.critical_mach_using(Sensitivities::Perturbation).unwrap();
        let n = sys.critical_mach_using(Sensitivities::Neighbours).unwrap();
        let r = sys.critical_mach_using(Sensitivities::Refinement).unwrap();
        println!("{pattern}: neighbours + Newton slope {:?} in {}", r.critical_mach, r.eigen_solves);
        assert!((r.critical_mach.unwrap() - mach).abs() < 1e-6 && r.eigen_solves <= n.eigen_solves);
        println!(
            "{pattern}: perturbation {:?} in {}, neighbours {:?} in {}",
            p.critical_mach, p.eigen_solves, n.critical_mach, n.eigen_solves
        );
        let (mp, mn) = (p.critical_mach.unwrap(), n.critical_mach.unwrap());
        assert!((mp - mach).abs() < 1e-6 && (mn - mach).abs() < 1e-6, "{pattern}: {mp} {mn} vs {mach}");
        assert!(p.eigen_solves <= 40 && n.eigen_solves <= 40);
    }
}
