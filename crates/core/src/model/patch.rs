//! The bonded piezoelectric patch: its footprint, section and material
//! (MODEL.md section 3). Its matrices in a basis are the discretization's.

use crate::model::geometry::Rect;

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
}
