//! A bonded piezoelectric patch: its footprint, face, section and material
//! (MODEL.md sections 3 and 13). Its matrices in a basis are the
//! discretization's.

use crate::model::geometry::Rect;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The face of the plate a patch is bonded to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Face {
    /// The top face, h/2 <= z <= h/2 + h_p (the paper's).
    #[default]
    Top,
    /// The bottom face, -h/2 - h_p <= z <= -h/2.
    Bottom,
}

/// A piezoelectric patch on one face: h/2 <= z <= h/2 + h_p on the top,
/// -h/2 - h_p <= z <= -h/2 on the bottom.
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
    /// The face it is bonded to.
    pub face: Face,
}

impl Patch {
    /// Z2 = int z dz over the patch, its first moment about the plate's
    /// mid-plane (the neutral plane is not shifted): ((h/2 + h_p)^2 -
    /// (h/2)^2) / 2 on the top face, the same negated on the bottom, so a
    /// bottom patch's coupling vector K2 has the opposite sign.
    pub fn z2(&self, h: f64) -> f64 {
        let top = ((h / 2.0 + self.thickness).powi(2) - (h / 2.0).powi(2)) / 2.0;
        match self.face {
            Face::Top => top,
            Face::Bottom => -top,
        }
    }

    /// Z3 = ((h/2 + h_p)^3 - (h/2)^3) / 3, its second moment (the same on
    /// either face).
    pub fn z3(&self, h: f64) -> f64 {
        ((h / 2.0 + self.thickness).powi(3) - (h / 2.0).powi(3)) / 3.0
    }
}
