//! The structure a discretization is asked to represent: the plate's
//! extent and laminate, the patch, the feedback law and the plate theory.
//! Nothing here depends on a basis.

use crate::input::config::{InPlane, Theory};
use crate::model::control::Control;
use crate::model::geometry::Rect;
use crate::model::laminate::Laminate;
use crate::model::patch::Patch;

/// The validated structure of a case (MODEL.md sections 1-3 and 5).
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// The plate's extent [0, a] x [0, b].
    pub plate: Rect,
    /// Plate thickness h (m).
    pub thickness: f64,
    /// Laminate resultants of the base plate.
    pub laminate: Laminate,
    /// The piezoelectric patch, if any.
    pub patch: Option<Patch>,
    /// The feedback law, if a patch carries one.
    pub control: Option<Control>,
    /// Plate theory of the structural model.
    pub theory: Theory,
    /// Shear correction factor kappa (Mindlin only).
    pub shear_correction: f64,
    /// In-plane condition of held edges (used when the laminate couples
    /// stretching and bending, on the spline basis).
    pub inplane: InPlane,
}

impl Structure {
    /// Plate length a along the flow (m).
    pub fn length(&self) -> f64 {
        self.plate.x[1]
    }
    /// Plate width b (m).
    pub fn width(&self) -> f64 {
        self.plate.y[1]
    }
    /// The in-plane condition when the laminate couples stretching and
    /// bending (B != 0, [`Laminate::is_coupled`]): a basis that can must
    /// then carry the in-plane displacements u, v. `None` for a
    /// symmetric stack (u, v decouple from w and are left out).
    pub fn inplane_fields(&self) -> Option<InPlane> {
        self.laminate.is_coupled().then_some(self.inplane)
    }
}
