//! Block decoupling found from the coupling pattern, checked against the
//! full dense solve.

use aeroplate::system::blocks::Blocks;
use aeroplate_suite::paper_plate;

fn sorted(mut v: Vec<aeroplate::c64>) -> Vec<aeroplate::c64> {
    v.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    v
}

#[test]
fn centred_patch_splits_even_and_odd_j_and_keeps_the_spectrum() {
    let sys = paper_plate(8, 4, None).validate().unwrap().system().unwrap();
    let blocks = Blocks::find(&sys);
    // The patch and sensor are centred in y: odd-j and even-j modes never couple.
    assert_eq!(blocks.members.len(), 2, "{:?}", blocks.members);
    for b in &blocks.members {
        let parity = sys.modes().labels[b[0]].1 % 2;
        assert!(b.iter().all(|&i| sys.modes().labels[i].1 % 2 == parity));
        assert_eq!(b.len(), 16);
    }
    for mach in [2.0, 5.0, 8.6] {
        // The blocks go through crate::hqr (eigenvalues only); the reference
        // is faer's full 64 x 64 solve (the path with eigenvectors).
        let full = sorted(sys.spectrum(mach, true).unwrap().values);
        let split = sorted(blocks.eigenvalues(&sys, mach).unwrap());
        assert_eq!(full.len(), split.len());
        for (a, b) in full.iter().zip(&split) {
            assert!((a - b).norm() < 1e-9 * a.norm().max(1.0), "Ma {mach}: {a} vs {b}");
        }
    }
}

#[test]
fn an_off_centre_patch_couples_everything() {
    let c = paper_plate(6, 3, None).with_value("patch.y", "[0.05, 0.25]").unwrap();
    let sys = c.validate().unwrap().system().unwrap();
    assert_eq!(Blocks::find(&sys).members.len(), 1);
}

#[test]
fn small_matrix_eigenvalues_agree_between_the_two_solvers() {
    // Eigenvalues alone of small matrices come from nalgebra's Schur form,
    // with vectors from faer's solver: both must give the same spectrum.
    use aeroplate::linalg::eigen::real_eigen;
    for (mx, my) in [(4, 2), (8, 4), (10, 5)] {
        let sys = paper_plate(mx, my, None).validate().unwrap().system().unwrap();
        for mach in [1.6, 4.0, 8.6] {
            let a = sys.state_matrix(mach);
            let (small, _) = real_eigen(a.as_ref(), false).unwrap();
            let (faer, _) = real_eigen(a.as_ref(), true).unwrap();
            let (small, faer) = (sorted(small), sorted(faer));
            for (x, y) in small.iter().zip(&faer) {
                assert!((x - y).norm() < 1e-10 * x.norm().max(1.0), "{mx}x{my} Ma {mach}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn the_critical_mode_of_one_block_is_the_full_solves() {
    // The flutter-mode description solves only the block holding the least
    // stable eigenvalue; against the full 64 x 64 solve with eigenvectors.
    let sys = paper_plate(8, 4, None).validate().unwrap().system().unwrap();
    let blocks = Blocks::find(&sys);
    for mach in [3.0, 8.6] {
        let (lam, q) = blocks.critical_mode(&sys, mach).unwrap().unwrap();
        let sp = sys.spectrum(mach, true).unwrap();
        let i = (0..sp.values.len())
            .filter(|&i| sp.values[i].im >= 0.0)
            .max_by(|&a, &b| sp.values[a].re.total_cmp(&sp.values[b].re))
            .unwrap();
        assert!((sp.values[i] - lam).norm() < 1e-9 * lam.norm(), "Ma {mach}: {} vs {lam}", sp.values[i]);
        let v = sp.vectors.unwrap();
        let y: Vec<aeroplate::c64> = (0..v.nrows()).map(|k| v[(k, i)]).collect();
        let full = sys.modal_of_state(&y);
        // Parallel: |<q, full>| = |q| |full|.
        let dot: aeroplate::c64 = q.iter().zip(&full).map(|(a, b)| a.conj() * b).sum();
        let n = |x: &[aeroplate::c64]| x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        assert!((dot.norm() / (n(&q) * n(&full)) - 1.0).abs() < 1e-9, "Ma {mach}");
    }
}
