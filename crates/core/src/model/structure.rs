//! The structure a discretization is asked to represent: the plate's
//! extent and laminate, the patches, the feedback law, the plate theory, the
//! in-plane prestress and the direction of the flow over it. Nothing here
//! depends on a basis.

use crate::model::control::Control;
use crate::model::geometry::Rect;
use crate::model::laminate::Laminate;
use crate::model::patch::Patch;
use crate::model::prestress::Prestress;
use crate::model::theory::{InPlane, Theory};

/// The validated structure of a case (MODEL.md sections 1-3, 5, 11 and 12).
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
    /// In-plane prestress resultants (MODEL.md section 11; zero: none).
    pub prestress: Prestress,
    /// Flow angle L from the x axis (degrees; MODEL.md section 12): the
    /// aerodynamic stiffness shape is cos L Ax + sin L Ay.
    pub flow_angle: f64,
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

    /// (cos L, sin L) of the flow angle L (MODEL.md section 12), exact
    /// (0, +-1, -1) at whole multiples of 90 degrees.
    pub fn flow_direction(&self) -> (f64, f64) {
        let q = self.flow_angle / 90.0;
        if q == q.round() {
            match (q as i64).rem_euclid(4) {
                0 => (1.0, 0.0),
                1 => (0.0, 1.0),
                2 => (-1.0, 0.0),
                _ => (0.0, -1.0),
            }
        } else {
            let r = self.flow_angle.to_radians();
            (r.cos(), r.sin())
        }
    }

    /// The in-plane condition when the laminate couples stretching and
    /// bending (B != 0, [`Laminate::is_coupled`]): a basis that can must
    /// then carry the in-plane displacements u, v. `None` for a
    /// symmetric stack (u, v decouple from w and are left out).
    pub fn inplane_fields(&self) -> Option<InPlane> {
        self.laminate.is_coupled().then_some(self.inplane)
    }
}
