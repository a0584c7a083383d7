//! The analyses consume a discretization only through its interface
//! ([`aeroplate::Discretization`] and [`aeroplate::Matrices`]): a second,
//! tiny implementation written here, the sine modes of an unpatched plate
//! rescaled by arbitrary factors, stored in reverse order and integrated by
//! Gauss-Legendre quadrature instead of in closed form, gives the same
//! frequencies, flutter point, branches, response and convergence report as
//! the built-in sine basis. A rescaling and a permutation of the
//! coordinates are an exact change of basis, so only quadrature rounding
//! separates the two.

use aeroplate::discretization::matrices::DominantCoordinate;
use aeroplate::discretization::{Discretization, Level, Matrices, Refinement};
use aeroplate::linalg::op::Op;
use aeroplate::model::structure::Structure;
use aeroplate::{AeroelasticSystem, InitialState, ResponseSpec};
use aeroplate_suite::{integrate2, isotropic_plate};
use faer::Mat;
use std::f64::consts::PI;
use std::sync::Arc;

/// Scaled, reversed sine modes W_n = s_n sin(i pi x/a) sin(j pi y/b) of an
/// unpatched Kirchhoff plate, n running from the last (i, j) to the first;
/// its operators stored sparse when `sparse`.
#[derive(Debug, PartialEq)]
struct ScaledSine {
    a: f64,
    b: f64,
    mx: usize,
    my: usize,
    sparse: bool,
}

impl ScaledSine {
    /// (i, j) and the scale of coordinate n.
    fn mode(&self, n: usize) -> (usize, usize, f64) {
        let k = self.mx * self.my - 1 - n;
        let (i, j) = (k / self.my + 1, k % self.my + 1);
        (i, j, 1.0 + 0.37 * i as f64 - 0.11 * j as f64)
    }
    /// W, W_x, W_y, W_xx, W_yy, W_xy of coordinate n at (x, y).
    fn eval(&self, n: usize, x: f64, y: f64) -> [f64; 6] {
        let (i, j, s) = self.mode(n);
        let (al, be) = (i as f64 * PI / self.a, j as f64 * PI / self.b);
        let (sx, cx, sy, cy) = ((al * x).sin(), (al * x).cos(), (be * y).sin(), (be * y).cos());
        [
            s * sx * sy,
            s * al * cx * sy,
            s * be * sx * cy,
            -s * al * al * sx * sy,
            -s * be * be * sx * sy,
            s * al * be * cx * cy,
        ]
    }
}

impl Discretization for ScaledSine {
    fn name(&self) -> &'static str {
        "scaled-sine"
    }
    fn size(&self) -> (usize, usize) {
        (self.mx, self.my)
    }
    fn dof(&self, _: &Structure) -> usize {
        self.mx * self.my
    }
    fn w_values(&self, x: f64, y: f64) -> Vec<f64> {
        (0..self.mx * self.my).map(|n| self.eval(n, x, y)[0]).collect()
    }
    fn assemble(&self, s: &Structure) -> aeroplate::Result<Matrices> {
        assert!(s.patches.is_empty() && s.control.is_none(), "this test basis carries no patch");
        let n = self.mx * self.my;
        let d = &s.laminate.d;
        let (d11, d12, d22, d66) = (d[(0, 0)], d[(0, 1)], d[(1, 1)], d[(2, 2)]);
        let (x, y) = ([0.0, self.a], [0.0, self.b]);
        let pair = |f: &dyn Fn([f64; 6], [f64; 6]) -> f64| {
            Mat::from_fn(n, n, |p, q| integrate2(x, y, |u, v| f(self.eval(p, u, v), self.eval(q, u, v))))
        };
        let ad = pair(&|p, q| p[0] * q[0]);
        let m = &ad * s.laminate.i0;
        let k = pair(&|p, q| {
            d11 * p[3] * q[3] + d22 * p[4] * q[4] + d12 * (p[3] * q[4] + p[4] * q[3]) + 4.0 * d66 * p[5] * q[5]
        });
        let ax = pair(&|p, q| p[0] * q[1]);
        let f = (0..n).map(|p| integrate2(x, y, |u, v| self.eval(p, u, v)[0])).collect();
        let op = |a: Mat<f64>| if self.sparse { Op::Sparse(Op::Dense(a).to_sparse()) } else { Op::Dense(a) };
        Ok(Matrices {
            m: op(m),
            k: op(k),
            kg: None,
            mp: op(Mat::zeros(n, n)),
            kp: op(Mat::zeros(n, n)),
            cp: None,
            ax: op(ax),
            ad: op(ad),
            k2: Vec::new(),
            sensors: Vec::new(),
            f,
            labels: (0..n).map(|c| (self.mode(c).0, self.mode(c).1)).collect(),
            is_w: vec![true; n],
            mode_labels: Arc::new(DominantCoordinate),
        })
    }
    fn refinement(&self, _: &Structure) -> Refinement {
        let levels = [2, 4, 6, 8]
            .into_iter()
            .filter(|&m| m <= self.mx)
            .map(|mx| Level {
                size: (mx, self.my),
                measure: mx as f64,
                discretization: Arc::new(ScaledSine { mx, ..*self }) as Arc<dyn Discretization>,
            })
            .collect();
        Refinement { levels, periods: None, aligned: false, meshes: false }
    }
    fn grown(&self, _: &Structure) -> Option<Arc<dyn Discretization>> {
        None
    }
}

/// The same model on the built-in sine basis and on the test's basis.
fn twins() -> (AeroelasticSystem, AeroelasticSystem) {
    let mut c = isotropic_plate(0.3, 0.006, 8, 2, true);
    c.analysis.mach_max = 40.0;
    let model = c.validate().unwrap();
    let other = Arc::new(ScaledSine { a: 0.3, b: 0.3, mx: 8, my: 2, sparse: false });
    let theirs = model.with_discretization(other, None).system().unwrap();
    (model.system().unwrap(), theirs)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-300)
}

#[test]
fn frequencies_and_labels_do_not_depend_on_the_implementation() {
    let (ours, theirs) = twins();
    let (f1, f2) = (ours.natural_modes(), theirs.natural_modes());
    assert_eq!(f1.len(), f2.len());
    for (a, b) in f1.iter().zip(&f2) {
        assert!(close(a.omega, b.omega, 1e-10), "{a:?} vs {b:?}");
        assert_eq!((a.p, a.q), (b.p, b.q));
    }
}

#[test]
fn flutter_branches_and_response_do_not_depend_on_the_implementation() {
    let (ours, theirs) = twins();
    let (r1, r2) = (ours.critical_mach().unwrap(), theirs.critical_mach().unwrap());
    assert_eq!(r1.status, r2.status);
    assert!(close(r1.critical_mach.unwrap(), r2.critical_mach.unwrap(), 1e-6), "{r1:?} vs {r2:?}");
    assert_eq!(r1.coalescing_modes, r2.coalescing_modes);
    let machs = [2.0, 3.0, 4.0];
    let (s1, s2) = (ours.track_branches(&machs).unwrap(), theirs.track_branches(&machs).unwrap());
    for (b1, b2) in s1.branches.iter().zip(&s2.branches) {
        assert_eq!(b1.label, b2.label);
        for (v1, v2) in b1.values.iter().zip(&b2.values) {
            assert!((v1 - v2).norm() <= 1e-8 * v1.norm(), "{v1} vs {v2}");
        }
    }
    // A physically defined initial state (the static deflection under 1 kPa;
    // `Mode` is defined in coordinates, so it differs between bases).
    let mut spec = ResponseSpec::new(3.0, 0.01, 11);
    spec.initial = InitialState::StaticPressure { pressure: 1e3 };
    let (w1, w2) = (ours.response(&spec).unwrap(), theirs.response(&spec).unwrap());
    let scale = w1.probes[0].w[0].abs();
    assert!(scale > 1e-6);
    for (a, b) in w1.probes[0].w.iter().zip(&w2.probes[0].w) {
        assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
    }
}

#[test]
fn the_convergence_report_runs_on_the_discretizations_own_sequence() {
    let (ours, theirs) = twins();
    let (_, conv) = aeroplate::studies::convergence::critical_mach_converged(theirs.model()).unwrap();
    let sizes: Vec<_> = conv.sequence.iter().map(|s| s.0).collect();
    assert_eq!(sizes, vec![(2, 2), (4, 2), (6, 2), (8, 2)]);
    // Each level equals the built-in basis of the same size.
    for &((mx, my), v) in &conv.sequence {
        let m = ours.model().with_discretization(Arc::new(aeroplate::SineBasis { a: 0.3, b: 0.3, mx, my }), None);
        let direct = m.system().unwrap().critical_mach().unwrap().critical_mach.unwrap();
        assert!(close(v, direct, 1e-6), "{mx}x{my}: {v} vs {direct}");
    }
}

#[test]
fn a_sparse_basis_runs_every_analysis_and_refines_in_the_whole_space() {
    // The same basis stored sparse: the structural modes come from
    // shift-invert Lanczos, and the flutter point found on 8 of the 16
    // modes is refined by Newton in the whole 16-coordinate space, so it
    // must equal the dense system that keeps all 16 (the whole space) and
    // not the dense system truncated to 8.
    let (ours, _) = twins();
    let basis = Arc::new(ScaledSine { a: 0.3, b: 0.3, mx: 8, my: 2, sparse: true });
    let sparse = ours.model().with_discretization(basis, Some(8)).system().unwrap();
    assert!(sparse.assembled().is_sparse() && sparse.assembled().refines_in_whole_space());
    let (f1, f2) = (ours.natural_modes(), sparse.natural_modes());
    assert_eq!(f2.len(), 8);
    for (a, b) in f1.iter().zip(&f2) {
        assert!(close(a.omega, b.omega, 1e-10), "{a:?} vs {b:?}");
        assert_eq!((a.p, a.q), (b.p, b.q));
    }
    let whole = ours.critical_mach().unwrap().critical_mach.unwrap();
    let (dense8, sparse8) = (ours.truncated(8).unwrap().critical_mach().unwrap(), sparse.critical_mach().unwrap());
    let (truncated, refined) = (sparse8.modal_mach.unwrap(), sparse8.critical_mach.unwrap());
    println!("Ma_c whole {whole}, on 8 modes {truncated}, sparse refined {refined}, dense refined {dense8:?}");
    assert!(close(refined, whole, 1e-8), "refined {refined} vs whole {whole}");
    assert!(!close(truncated, whole, 1e-6), "the truncation must matter for this test to see the refinement");
    // The dense storage refines the same reduction to the same point.
    assert!(close(dense8.modal_mach.unwrap(), truncated, 1e-10));
    assert!(close(dense8.critical_mach.unwrap(), refined, 1e-9), "dense {dense8:?} vs sparse {refined}");
    // The response on the 8 retained modes equals the dense truncation's.
    let mut spec = ResponseSpec::new(3.0, 0.01, 11);
    spec.initial = InitialState::StaticPressure { pressure: 1e3 };
    let (w1, w2) = (ours.truncated(8).unwrap().response(&spec).unwrap(), sparse.response(&spec).unwrap());
    let scale = w1.probes[0].w[0].abs();
    assert!(scale > 1e-6);
    for (a, b) in w1.probes[0].w.iter().zip(&w2.probes[0].w) {
        assert!((a - b).abs() <= 1e-9 * scale, "{a} vs {b}");
    }
}
