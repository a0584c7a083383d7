//! The `[discretization]` table: which basis a case is assembled on and
//! the spline basis' settings (docs/spline.md). Every sub-key but `kind`
//! is optional; absent ones take [`crate::discretization::spline::SplineSpec::default`].

use crate::discretization::spline::SplineSpec;
use serde::{Deserialize, Serialize};

/// The basis family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// The simply supported sine basis (`[modes] x, y`), SSSS only.
    #[default]
    Sine,
    /// Tensor-product B-splines for any S/C/F edges (`plate.edges`).
    Spline,
}

/// `[discretization]`: `kind = "sine" | "spline"`, and for the spline
/// `degree` (>= 3 Kirchhoff, >= 2 Mindlin; default 4), `spans` (base spans
/// over each side, default 12), `levels` (geometric refinement levels at
/// each patch edge, default 2) and `grading` (ratio of successive graded
/// spans, in (0, 1), default 0.25).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiscretizationConfig {
    /// The basis family.
    pub kind: Kind,
    /// Spline degree p.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub degree: Option<usize>,
    /// Spline base spans.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spans: Option<usize>,
    /// Spline grading levels at each patch edge.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub levels: Option<usize>,
    /// Spline grading factor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grading: Option<f64>,
}

impl DiscretizationConfig {
    /// The spline spec these keys give (unchecked).
    pub fn spec(&self) -> SplineSpec {
        let d = SplineSpec::default();
        SplineSpec {
            degree: self.degree.unwrap_or(d.degree),
            spans: self.spans.unwrap_or(d.spans),
            levels: self.levels.unwrap_or(d.levels),
            grading: self.grading.unwrap_or(d.grading),
        }
    }

    /// Whether any spline-only key is set.
    pub fn has_spline_keys(&self) -> bool {
        self.degree.is_some() || self.spans.is_some() || self.levels.is_some() || self.grading.is_some()
    }
}

/// The default edge conditions, all simply supported.
pub fn default_edges() -> String {
    "SSSS".to_string()
}
