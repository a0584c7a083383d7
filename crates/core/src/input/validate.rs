//! Input checks: every rule on a [`Config`], each failing with the key, the
//! value and the reason. [`Config::validate`] is the only way to a [`Model`].

use crate::discretization::sine::basis::SineBasis;
use crate::discretization::spline::basis::{DEFAULT_RETAINED, MAX_SPLINE_DOF};
use crate::discretization::spline::{Edge, Edges, SplineBasis};
use crate::discretization::Discretization;
use crate::error::{Error, Result};
use crate::input::config::{Config, Theory, MAX_MODES};
use crate::input::discretization::Kind;
use crate::model::control::Control;
use crate::model::geometry::Rect;
use crate::model::laminate::Laminate;
use crate::model::material::{Gpl, Isotropic, Pattern};
use crate::model::patch::Patch;
use crate::model::structure::Structure;
use crate::model::{Flow, Model, Search};
use std::sync::Arc;

/// `v` if finite, else an error naming `key`.
pub(crate) fn finite(key: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(key, v, "must be a finite number"))
    }
}

/// `v` if finite and positive, else an error naming `key`.
pub(crate) fn positive(key: &str, v: f64) -> Result<f64> {
    finite(key, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(key, v, "must be positive"))
    }
}

fn poisson(key: &str, v: f64) -> Result<f64> {
    finite(key, v)?;
    if v > -1.0 && v < 0.5 {
        Ok(v)
    } else {
        Err(Error::invalid(key, v, "a Poisson ratio of an isotropic solid lies in (-1, 0.5)"))
    }
}

fn interval(key: &str, v: [f64; 2], lo: f64, hi: f64, what: &str) -> Result<[f64; 2]> {
    let shown = format!("[{}, {}]", v[0], v[1]);
    if !v[0].is_finite() || !v[1].is_finite() {
        return Err(Error::invalid(key, shown, "must be finite numbers"));
    }
    if v[0] >= v[1] {
        return Err(Error::invalid(key, shown, "the lower bound must be below the upper bound"));
    }
    if v[0] < lo || v[1] > hi {
        return Err(Error::invalid(key, shown, format!("must lie inside the plate, {what} in [{lo}, {hi}]")));
    }
    Ok(v)
}

impl Config {
    /// Check every input and build the [`Model`] the analyses take.
    pub fn validate(&self) -> Result<Model> {
        let p = &self.plate;
        let a = positive("plate.length", p.length)?;
        let b = positive("plate.width", p.width)?;
        let h = positive("plate.thickness", p.thickness)?;
        if h >= a.min(b) {
            return Err(Error::invalid("plate.thickness", h, "must be smaller than the plate's length and width"));
        }
        if p.layers == 0 || p.layers > 1000 {
            return Err(Error::invalid("plate.layers", p.layers, "must be between 1 and 1000"));
        }

        let m = &self.matrix;
        let matrix = Isotropic {
            youngs_modulus: positive("matrix.youngs_modulus", m.youngs_modulus)?,
            density: positive("matrix.density", m.density)?,
            poisson_ratio: poisson("matrix.poisson_ratio", m.poisson_ratio)?,
        };
        let g = &self.gpl;
        let gpl = Gpl {
            material: Isotropic {
                youngs_modulus: positive("gpl.youngs_modulus", g.youngs_modulus)?,
                density: positive("gpl.density", g.density)?,
                poisson_ratio: poisson("gpl.poisson_ratio", g.poisson_ratio)?,
            },
            length: positive("gpl.length", g.length)?,
            width: positive("gpl.width", g.width)?,
            thickness: positive("gpl.thickness", g.thickness)?,
        };
        let wf = finite("gpl.weight_fraction", g.weight_fraction)?;
        if !(0.0..1.0).contains(&wf) {
            return Err(Error::invalid("gpl.weight_fraction", wf, "must satisfy 0 <= weight_fraction < 1"));
        }
        if g.pattern == Pattern::A {
            return Err(Error::invalid(
                "gpl.pattern",
                "\"A\"",
                "the asymmetric pattern couples stretching and bending (B != 0), which the \
                 transverse-only Kirchhoff model cannot carry; use \"U\", \"X\" or \"O\"",
            ));
        }
        let laminate = Laminate::graded(&matrix, &gpl, wf, g.pattern, p.layers, h);

        let patch = match &self.patch {
            None => None,
            Some(pc) => {
                let x = interval("patch.x", pc.x, 0.0, a, "x")?;
                let y = interval("patch.y", pc.y, 0.0, b, "y")?;
                let c11 = positive("patch.c11", pc.c11)?;
                let c12 = finite("patch.c12", pc.c12)?;
                if c12.abs() >= c11 {
                    return Err(Error::invalid(
                        "patch.c12",
                        c12,
                        "|c12| must be below c11 for a positive-definite patch",
                    ));
                }
                Some(Patch {
                    rect: Rect { x, y },
                    thickness: positive("patch.thickness", pc.thickness)?,
                    c11,
                    c12,
                    c66: positive("patch.c66", pc.c66)?,
                    density: positive("patch.density", pc.density)?,
                    e31: finite("patch.e31", pc.e31)?,
                })
            }
        };

        let control = match (&self.control, &patch) {
            (None, _) => None,
            (Some(c), patch) => {
                let kd = finite("control.kd", c.kd)?;
                let ka = finite("control.ka", c.ka)?;
                match patch {
                    None if kd != 0.0 || ka != 0.0 => {
                        let (key, v) = if kd != 0.0 { ("control.kd", kd) } else { ("control.ka", ka) };
                        return Err(Error::invalid(key, v, "a control gain needs a [patch] to act through"));
                    }
                    None => None,
                    Some(pt) => {
                        let sensor = c.sensor.unwrap_or_else(|| pt.rect.centre());
                        let shown = format!("[{}, {}]", sensor[0], sensor[1]);
                        if !sensor[0].is_finite() || !sensor[1].is_finite() {
                            return Err(Error::invalid("control.sensor", shown, "must be finite numbers"));
                        }
                        if sensor[0] < 0.0 || sensor[0] > a || sensor[1] < 0.0 || sensor[1] > b {
                            return Err(Error::invalid(
                                "control.sensor",
                                shown,
                                format!("must lie inside the plate [0, {a}] x [0, {b}]"),
                            ));
                        }
                        Some(Control { kd, ka, sensor })
                    }
                }
            }
        };

        let f = &self.flow;
        let flow = Flow {
            air_density: positive("flow.air_density", f.air_density)?,
            speed_of_sound: positive("flow.speed_of_sound", f.speed_of_sound)?,
            aerodynamic_damping: f.aerodynamic_damping,
        };

        let md = &self.modes;
        if md.x == 0 {
            return Err(Error::invalid("modes.x", md.x, "at least one mode is needed"));
        }
        if md.y == 0 {
            return Err(Error::invalid("modes.y", md.y, "at least one mode is needed"));
        }
        if md.x.saturating_mul(md.y) > MAX_MODES {
            return Err(Error::invalid(
                "modes.x",
                md.x,
                format!("modes.x * modes.y = {} exceeds the limit of {MAX_MODES} modes", md.x.saturating_mul(md.y)),
            ));
        }

        if let Some(t) = md.target {
            let e = finite("modes.target.relative_error", t.relative_error)?;
            if e <= 0.0 || e >= 0.5 {
                return Err(Error::invalid("modes.target.relative_error", e, "must lie in (0, 0.5)"));
            }
        }
        // A retained count at or above the basis size keeps the whole basis
        // (so that `--set modes.x=8 --set modes.y=4` on the built-in case,
        // which retains 40, simply runs the full 8 x 4 model).
        if let Some(k) = md.retained {
            if k < 2 {
                return Err(Error::invalid("modes.retained", k, "at least 2 structural modes must be kept"));
            }
        }

        let an = &self.analysis;
        let mach_min = finite("analysis.mach_min", an.mach_min)?;
        if mach_min <= 1.0 {
            return Err(Error::invalid("analysis.mach_min", mach_min, "piston theory needs supersonic flow, Mach > 1"));
        }
        let mach_max = finite("analysis.mach_max", an.mach_max)?;
        if mach_max <= mach_min {
            return Err(Error::invalid(
                "analysis.mach_max",
                mach_max,
                format!("must exceed analysis.mach_min = {mach_min}"),
            ));
        }
        if mach_max > 1000.0 {
            return Err(Error::invalid("analysis.mach_max", mach_max, "must not exceed 1000"));
        }
        let mach_step = positive("analysis.mach_step", an.mach_step)?;
        let tolerance = positive("analysis.tolerance", an.tolerance)?;
        if tolerance >= mach_step {
            return Err(Error::invalid(
                "analysis.tolerance",
                tolerance,
                format!("must be below analysis.mach_step = {mach_step}"),
            ));
        }
        if tolerance < 1e-12 * mach_max {
            return Err(Error::invalid("analysis.tolerance", tolerance, "is below the precision of a double"));
        }
        let shear_correction = positive("analysis.shear_correction", an.shear_correction)?;
        if shear_correction > 1.0 {
            return Err(Error::invalid(
                "analysis.shear_correction",
                shear_correction,
                "a shear correction factor lies in (0, 1] (5/6 for a homogeneous section)",
            ));
        }
        // Mindlin with acceleration feedback: the ideal law spills over into
        // the thickness-shear modes (docs/theory-mindlin.md).
        if an.theory == Theory::Mindlin && control.is_some_and(|c| c.ka != 0.0) {
            let n = md.x * md.y;
            if md.retained.is_none_or(|k| k > n) {
                let shown = md.retained.map_or("absent (all 3 * modes.x * modes.y)".to_string(), |k| k.to_string());
                return Err(Error::invalid(
                    "modes.retained",
                    shown,
                    format!(
                        "with theory = \"mindlin\" and control.ka != 0 the acceleration feedback destabilises the \
                         thickness-shear modes (~1e5 Hz, outside any controller's bandwidth): keep only bending \
                         modes, modes.retained <= modes.x * modes.y = {n}"
                    ),
                ));
            }
        }

        let structure = Structure {
            plate: Rect::plate(a, b),
            thickness: h,
            laminate,
            patch,
            control,
            theory: an.theory,
            shear_correction,
        };
        let (basis, retained) = self.basis(&structure)?;
        Ok(Model::new(
            self.clone(),
            structure,
            flow,
            basis,
            Search { mach_min, mach_max, mach_step, tolerance },
            retained,
        ))
    }

    /// The discretization of `[discretization]` and `plate.edges`, with the
    /// structural modes it keeps (`None`: all).
    fn basis(&self, structure: &Structure) -> Result<(Arc<dyn Discretization>, Option<usize>)> {
        let dc = &self.discretization;
        let edges_text = &self.plate.edges;
        let edges: Edges = edges_text.parse().map_err(|_| {
            Error::invalid(
                "plate.edges",
                format!("\"{edges_text}\""),
                "four letters S (simply supported), C (clamped) or F (free) for the edges x = 0, y = 0, x = a, y = b",
            )
        })?;
        let md = &self.modes;
        match dc.kind {
            Kind::Sine => {
                if edges != Edges([Edge::S; 4]) {
                    return Err(Error::invalid(
                        "plate.edges",
                        format!("\"{edges_text}\""),
                        "the sine basis is simply supported on every edge (\"SSSS\"); use [discretization] \
                         kind = \"spline\" for clamped or free edges",
                    ));
                }
                if dc.has_spline_keys() {
                    let key = if dc.degree.is_some() {
                        "discretization.degree"
                    } else if dc.spans.is_some() {
                        "discretization.spans"
                    } else if dc.levels.is_some() {
                        "discretization.levels"
                    } else {
                        "discretization.grading"
                    };
                    return Err(Error::invalid(key, "set", "applies to kind = \"spline\" only (kind is \"sine\")"));
                }
                let (a, b) = (structure.length(), structure.width());
                let basis = SineBasis { a, b, mx: md.x, my: md.y };
                let dof = basis.dof(structure);
                Ok((Arc::new(basis), md.retained.filter(|&k| k < dof)))
            }
            Kind::Spline => {
                // w = c0 + c1 x + c2 y vanishes only where held: without a
                // clamped edge, two simply supported edges are needed.
                let held = edges.0.iter().filter(|&&e| e == Edge::S).count();
                if !edges.0.contains(&Edge::C) && held < 2 {
                    return Err(Error::invalid(
                        "plate.edges",
                        format!("\"{edges_text}\""),
                        "leaves the plate a rigid-body motion (zero frequency): clamp one edge or simply support two",
                    ));
                }
                let spec = dc.spec();
                let min_degree = if structure.theory == Theory::Kirchhoff { 3 } else { 2 };
                if spec.degree < min_degree || spec.degree > 10 {
                    return Err(Error::invalid(
                        "discretization.degree",
                        spec.degree,
                        format!("must lie in {min_degree}..=10 ({min_degree} or more: the plate theory's continuity)"),
                    ));
                }
                if spec.spans < 2 || spec.spans > 400 {
                    return Err(Error::invalid("discretization.spans", spec.spans, "must lie in 2..=400"));
                }
                if spec.levels > 12 {
                    return Err(Error::invalid("discretization.levels", spec.levels, "must lie in 0..=12"));
                }
                let g = finite("discretization.grading", spec.grading)?;
                if !(g > 0.0 && g < 1.0) {
                    return Err(Error::invalid("discretization.grading", g, "must lie in (0, 1)"));
                }
                let basis = SplineBasis::new(structure, edges, spec).map_err(|e| match e {
                    Error::InvalidParameter { value, reason, .. } => {
                        Error::invalid("discretization.spans", value, reason)
                    }
                    e => e,
                })?;
                let dof = basis.dof(structure);
                if dof > MAX_SPLINE_DOF {
                    return Err(Error::invalid(
                        "discretization.spans",
                        spec.spans,
                        format!("gives {dof} coordinates, above the limit of {MAX_SPLINE_DOF}"),
                    ));
                }
                // Lanczos finds a few modes, never all: absent, modes.retained
                // is DEFAULT_RETAINED on a spline basis.
                let k = md.retained.unwrap_or(DEFAULT_RETAINED);
                Ok((Arc::new(basis), Some(k).filter(|&k| k < dof)))
            }
        }
    }
}
