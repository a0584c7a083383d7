//! Kirchhoff assembly of the Mach-independent matrices in the sine basis
//! (MODEL.md sections 2-5), the patch's included: done once per model; a
//! Mach number only scales Ax by zeta and Ad by mu.

use crate::discretization::matrices::{DominantCoordinate, Matrices};
use crate::discretization::sine::basis::SineBasis;
use crate::discretization::sine::integrals::{
    bending, bending_twist, convection_along, curvature_sum, geometric, gram, load,
};
use crate::linalg::op::Op;
use crate::model::control::{active_damping, active_mass, active_stiffness, sensor_rows};
use crate::model::patch::Patch;
use crate::model::structure::Structure;
use faer::Mat;
use std::sync::Arc;

/// Patch mass matrix rho_p h_p int_patch W W^T dA (MODEL.md section 3).
pub fn patch_mass(p: &Patch, basis: &SineBasis) -> Mat<f64> {
    gram(basis, &p.rect) * (p.density * p.thickness)
}

/// Patch stiffness matrix Z3 int_patch [c11 (W_xx W_xx^T + W_yy W_yy^T)
/// + c12 (W_xx W_yy^T + W_yy W_xx^T) + 4 c66 W_xy W_xy^T] dA.
pub fn patch_stiffness(p: &Patch, basis: &SineBasis, h: f64) -> Mat<f64> {
    let z3 = p.z3(h);
    bending(basis, &p.rect, z3 * p.c11, z3 * p.c12, z3 * p.c11, z3 * p.c66)
}

/// Coupling vector K2 = e31 / h_p * Z2 * int_patch (W_xx + W_yy) dA: the
/// generalised force per volt (the voltage enters as + K2 V0; Z2 < 0 on
/// the bottom face).
pub fn patch_coupling(p: &Patch, basis: &SineBasis, h: f64) -> Vec<f64> {
    let s = p.e31 / p.thickness * p.z2(h);
    curvature_sum(basis, &p.rect).into_iter().map(|v| s * v).collect()
}

/// Assemble every Mach-independent matrix of `s` in the Kirchhoff sine
/// basis, in closed form (MODEL.md sections 2-5; D16, D26 of section 10
/// by [`bending_twist`]; the prestress's geometric stiffness, section 11,
/// and the yawed flow's Ax, section 12).
pub fn assemble(s: &Structure, basis: &SineBasis) -> Matrices {
    let basis = *basis;
    let n = basis.len();
    let lam = &s.laminate;
    let d = &lam.d;
    let ad = gram(&basis, &s.plate);
    let mut m = &ad * lam.i0;
    let mut k = bending(&basis, &s.plate, d[(0, 0)], d[(0, 1)], d[(1, 1)], d[(2, 2)]);
    if d[(0, 2)] != 0.0 || d[(1, 2)] != 0.0 {
        k += bending_twist(&basis, &s.plate, d[(0, 2)], d[(1, 2)]);
    }
    let mut k2 = Vec::new();
    for p in &s.patches {
        m += patch_mass(p, &basis);
        k += patch_stiffness(p, &basis, s.thickness);
        k2.push(patch_coupling(p, &basis, s.thickness));
    }
    let kg = (!s.prestress.is_zero()).then(|| {
        let ps = &s.prestress;
        geometric(&basis, &s.plate, ps.nx, ps.ny, ps.nxy)
    });
    if let Some(kg) = &kg {
        k += kg;
    }
    let (mut mp, mut kp, mut cp, mut sensors) = (Mat::zeros(n, n), Mat::zeros(n, n), None, Vec::new());
    if let Some(c) = &s.control {
        sensors = sensor_rows(c, &k2, |x, y| basis.values_at(x, y));
        mp = active_mass(c, &k2, &sensors);
        kp = active_stiffness(c, &k2, &sensors);
        cp = c.has_damping().then(|| active_damping(c, &k2, &sensors));
    }
    Matrices {
        labels: (0..n).map(|i| basis.label(i)).collect(),
        is_w: vec![true; n],
        mode_labels: Arc::new(DominantCoordinate),
        ax: Op::Dense(convection_along(&basis, &s.plate, s.flow_direction())),
        f: load(&basis, &s.plate),
        m: Op::Dense(m),
        k: Op::Dense(k),
        kg: kg.map(Op::Dense),
        mp: Op::Dense(mp),
        kp: Op::Dense(kp),
        cp: cp.map(Op::Dense),
        ad: Op::Dense(ad),
        k2,
        sensors,
    }
}
