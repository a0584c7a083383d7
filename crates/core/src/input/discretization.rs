//! The `[discretization]` table: which basis a case is assembled on and
//! the spline basis' settings (docs/spline.md). Every sub-key but `kind`
//! is optional; absent ones take [`crate::discretization::spline::SplineSpec::default`].

use crate::discretization::spline::SplineSpec;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The basis family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// The simply supported sine basis (`[modes] x, y`), SSSS only: the
    /// paper's method.
    Sine,
    /// Tensor-product B-splines for any S/C/F edges (`plate.edges`).
    Spline,
    /// The basis the case needs, converged
    /// ([`DiscretizationConfig::resolved`]): the spline basis, grown to
    /// [`AUTO_TARGET`] unless `modes.target` says otherwise, for a case
    /// with a patch (whose corners limit the sine series to O(1/m),
    /// docs/spline.md), edges other than SSSS, a stack that couples
    /// stretching and bending or a spline key; the sine basis otherwise
    /// (exact modes and fast convergence without a patch). The default.
    #[default]
    Auto,
}

/// The relative error in Ma_c a case on the spline basis chosen by
/// `kind = "auto"` is converged to when it gives no `modes.target`: the
/// spline grows from `spans` until its convergence report's estimated
/// error meets it (docs/spline.md, "Defaults").
pub const AUTO_TARGET: f64 = 1e-5;

/// `[discretization]`: `kind = "sine" | "spline" | "auto"` (default
/// `auto`: [`DiscretizationConfig::resolved`]), and for the spline
/// `degree` (>= 3 Kirchhoff, >= 2 Mindlin; default 4), `spans` (base spans
/// over each side, default 12), `levels` (geometric refinement levels at
/// each patch edge, default 2) and `grading` (ratio of successive graded
/// spans, in (0, 1), default 0.25).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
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
    /// The basis `kind` stands for, for a case with or without a patch,
    /// with SSSS edges or not, with a stack the sine basis cannot carry or
    /// converge on (`coupled`: stretching-bending coupling B != 0, or
    /// bending-twist coupling D16, D26 != 0) or not, and with the sine
    /// basis' size (`modes.x`, `modes.y`) given or not. `auto` is the basis
    /// the keys ask for: the spline basis when a spline key (`degree`,
    /// `spans`, `levels`, `grading`) is given, else the sine basis when
    /// `sine_keys`; with neither, the spline basis when any of `patch`,
    /// `!ssss`, `coupled` holds, else the sine basis.
    /// `sine` and `spline` stand for themselves.
    pub fn resolved(&self, patch: bool, ssss: bool, coupled: bool, sine_keys: bool) -> Kind {
        match self.kind {
            Kind::Auto if self.has_spline_keys() => Kind::Spline,
            Kind::Auto if sine_keys => Kind::Sine,
            Kind::Auto if patch || !ssss || coupled => Kind::Spline,
            Kind::Auto => Kind::Sine,
            k => k,
        }
    }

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
