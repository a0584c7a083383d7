//! The structure a discretization is asked to represent: the plate's
//! extent and laminate, the patches, the feedback law and the plate theory.
//! Nothing here depends on a basis.

use crate::input::config::Theory;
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
    /// The piezoelectric patches, in the case's order (none, one, or several).
    pub patches: Vec<Patch>,
    /// The feedback law of the patches, if any (one sensor per patch).
    pub control: Option<Control>,
    /// Plate theory of the structural model.
    pub theory: Theory,
    /// Shear correction factor kappa (Mindlin only).
    pub shear_correction: f64,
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
}
