//! The bonded piezoelectric patch: its mass, its bending stiffness about the
//! plate's mid-plane and its electromechanical coupling vector K2
//! (MODEL.md section 3, the paper's Appendix A without its stray 1/2).

use crate::discretization::sine::basis::{Rect, SineBasis};
use crate::discretization::sine::integrals::{bending, curvature_sum, gram};
use faer::Mat;

/// A piezoelectric patch on the top face, h/2 <= z <= h/2 + h_p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patch {
    /// Its footprint [x1, x2] x [y1, y2] (m).
    pub rect: Rect,
    /// h_p (m).
    pub thickness: f64,
    /// c11 (Pa).
    pub c11: f64,
    /// c12 (Pa).
    pub c12: f64,
    /// c66 (Pa).
    pub c66: f64,
    /// rho_p (kg/m^3).
    pub density: f64,
    /// e31 (C/m^2).
    pub e31: f64,
}

impl Patch {
    /// Z2 = ((h/2 + h_p)^2 - (h/2)^2) / 2, the first moment of the patch
    /// about the plate's mid-plane (the neutral plane is not shifted).
    pub fn z2(&self, h: f64) -> f64 {
        ((h / 2.0 + self.thickness).powi(2) - (h / 2.0).powi(2)) / 2.0
    }

    /// Z3 = ((h/2 + h_p)^3 - (h/2)^3) / 3, its second moment.
    pub fn z3(&self, h: f64) -> f64 {
        ((h / 2.0 + self.thickness).powi(3) - (h / 2.0).powi(3)) / 3.0
    }

    /// Mass matrix rho_p h_p int_patch W W^T dA.
    pub fn mass(&self, basis: &SineBasis) -> Mat<f64> {
        gram(basis, &self.rect) * (self.density * self.thickness)
    }

    /// Stiffness matrix Z3 int_patch [c11 (W_xx W_xx^T + W_yy W_yy^T)
    /// + c12 (W_xx W_yy^T + W_yy W_xx^T) + 4 c66 W_xy W_xy^T] dA.
    pub fn stiffness(&self, basis: &SineBasis, h: f64) -> Mat<f64> {
        let z3 = self.z3(h);
        bending(basis, &self.rect, z3 * self.c11, z3 * self.c12, z3 * self.c11, z3 * self.c66)
    }

    /// Coupling vector K2 = e31 / h_p * Z2 * int_patch (W_xx + W_yy) dA: the
    /// generalised force per volt (the voltage enters as + K2 V0).
    pub fn coupling(&self, basis: &SineBasis, h: f64) -> Vec<f64> {
        let s = self.e31 / self.thickness * self.z2(h);
        curvature_sum(basis, &self.rect).into_iter().map(|v| s * v).collect()
    }
}
