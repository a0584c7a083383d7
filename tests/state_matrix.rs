//! The scaled first-order state matrix that every analysis solves (and the
//! response propagates) against the physical second-order problem it stands
//! for: each eigenpair (lambda, y) must satisfy
//! (lambda^2 (M + Mp) + lambda mu Ad + K + Kp + zeta Ax) w = 0 with w = Phi q
//! the sine coefficients of its modal part, in physical units.

use aeroplate::c64;
use aeroplate_suite::paper_plate;

#[test]
fn state_eigenpairs_solve_the_physical_quadratic_problem() {
    // Full 6 x 3 basis (no truncation), with the patch and both gains.
    let c = paper_plate(6, 3, None).with_value("control.kd", "2e5").unwrap().with_value("control.ka", "0.1").unwrap();
    let sys = c.validate().unwrap().system().unwrap();
    let phi = &sys.modes().phi;
    for mach in [2.0, 6.0] {
        let (m, cm, k) = sys.matrices(mach).unwrap();
        let norm = |a: &faer::Mat<f64>| a.norm_l2();
        let sp = sys.spectrum(mach, true).unwrap();
        let v = sp.vectors.unwrap();
        for (i, &lam) in sp.values.iter().enumerate() {
            let y: Vec<c64> = (0..v.nrows()).map(|r| v[(r, i)]).collect();
            let q = sys.modal_of_state(&y);
            let n = phi.nrows();
            let w: Vec<c64> = (0..n).map(|r| (0..q.len()).map(|s| q[s] * phi[(r, s)]).sum()).collect();
            let res: f64 = (0..n)
                .map(|r| {
                    (0..n)
                        .map(|s| (lam * lam * m[(r, s)] + lam * cm[(r, s)] + c64::new(k[(r, s)], 0.0)) * w[s])
                        .sum::<c64>()
                        .norm_sqr()
                })
                .sum::<f64>()
                .sqrt();
            let wn = w.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            let scale = (lam.norm_sqr() * norm(&m) + lam.norm() * norm(&cm) + norm(&k)) * wn;
            assert!(res <= 1e-9 * scale, "Ma {mach}, lambda {lam}: residual {res:e} vs {scale:e}");
        }
    }
}
