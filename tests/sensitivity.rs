//! Eigenvalue sensitivities dlambda/dMa of the aeroelastic system (first-order
//! perturbation of each block's quadratic eigenproblem) against central
//! differences of the eigenvalues themselves.

use aeroplate::system::blocks::Blocks;
use aeroplate::Config;
use faer::c64;

fn nearest(z: c64, set: &[(c64, Option<c64>)]) -> c64 {
    set.iter().map(|p| p.0).min_by(|a, b| (a - z).norm().total_cmp(&(b - z).norm())).unwrap()
}

#[test]
fn slopes_match_central_differences_of_the_eigenvalues() {
    for pattern in ["X", "O"] {
        let mut c = Config::default();
        (c.modes.x, c.modes.y, c.modes.retained) = (Some(8), Some(4), None);
        let c = c.with_value("gpl.pattern", pattern).unwrap();
        let sys = c.validate().unwrap().system().unwrap();
        let blocks = Blocks::find(&sys);
        for mach in [1.7, 3.0, 4.2, 7.5] {
            let h = 1e-5;
            let at = blocks.eigenvalues_with_slopes(&sys, mach).unwrap();
            let (lo, hi) = (
                blocks.eigenvalues_with_slopes(&sys, mach - h).unwrap(),
                blocks.eigenvalues_with_slopes(&sys, mach + h).unwrap(),
            );
            assert_eq!(at.len(), sys.dof());
            for &(z, d) in &at {
                let d = d.expect("a simple eigenvalue has a finite slope");
                let fd = (nearest(z, &hi) - nearest(z, &lo)) / (2.0 * h);
                // Central differences err by O(h^2 lambda''') plus rounding / h.
                assert!((d - fd).norm() < 1e-5 * z.norm() + 1e-4 * d.norm(), "{pattern} Ma {mach}: {z}: {d} vs {fd}");
            }
        }
    }
}
