//! The plate's kinematic assumptions: the plate theory of the structural
//! model and the in-plane condition of its held edges. The schema
//! (`[analysis] theory`, `plate.inplane`) reads them as they are here.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The plate theory of the structural model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Theory {
    /// Classical (Kirchhoff) plate, w only, no rotary inertia (MODEL.md section 2).
    #[default]
    Kirchhoff,
    /// First-order shear deformation (Mindlin) plate: w, phi_x, phi_y, shear
    /// correction factor and rotary inertia I2 (docs/theory-mindlin.md).
    Mindlin,
}

/// The in-plane condition of held (S, C) edges (docs/laminates.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum InPlane {
    /// u = v = 0 on every S or C edge.
    #[default]
    Immovable,
    /// The normal displacement is free, the tangential one held (u free and
    /// v = 0 on x = const; v free and u = 0 on y = const).
    Movable,
}

impl InPlane {
    /// True for the default, [`InPlane::Immovable`] (not printed).
    pub fn is_default(&self) -> bool {
        *self == InPlane::Immovable
    }
}
