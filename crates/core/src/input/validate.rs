//! Input checks: every rule on a [`Config`], each failing with the key, the
//! value and the reason. [`Config::validate`] is the only way to a [`Model`].

use crate::discretization::sine::basis::SineBasis;
use crate::discretization::spline::basis::{DEFAULT_RETAINED, MAX_SPLINE_DOF};
use crate::discretization::spline::{Edge, Edges, SplineBasis};
use crate::discretization::Discretization;
use crate::error::{num, Error, Result};
use crate::input::config::{
    Config, InPlane, Theory, DEFAULT_LAYERS, DEFAULT_THICKNESS, MAX_MEMORY_BYTES, MAX_MODES, MAX_SEARCH_SOLVES,
};
use crate::input::discretization::Kind;
use crate::model::control::Control;
use crate::model::geometry::Rect;
use crate::model::patch::Patch;
use crate::model::structure::Structure;
use crate::model::{Flow, Model, Search};
use std::sync::Arc;

/// The physical range of each dimensional input: the bounds (lo, hi) on
/// its magnitude |v| (a signed quantity may also be 0). Wide enough for
/// any real panel, narrow enough that no product of the model's formulas
/// overflows or underflows a double (docs/reliability.md).
pub const PHYSICAL_RANGE: &[(&str, f64, f64)] = &[
    ("plate.length", 1e-3, 1e3),
    ("plate.width", 1e-3, 1e3),
    ("plate.thickness", 1e-9, 1e2),
    ("matrix.youngs_modulus", 1e3, 1e13),
    ("matrix.density", 1e-3, 1e5),
    ("gpl.youngs_modulus", 1e3, 1e13),
    ("gpl.density", 1e-3, 1e5),
    ("gpl.length", 1e-12, 1e-1),
    ("gpl.width", 1e-12, 1e-1),
    ("gpl.thickness", 1e-12, 1e-1),
    ("patch.thickness", 1e-9, 1e2),
    ("patch.c11", 1e3, 1e13),
    ("patch.c12", 1e3, 1e13),
    ("patch.c66", 1e3, 1e13),
    ("patch.density", 1e-3, 1e5),
    ("patch.e31", 0.0, 1e4),
    ("control.kd", 0.0, 1e12),
    ("control.ka", 0.0, 1e6),
    ("flow.air_density", 1e-9, 1e4),
    ("flow.speed_of_sound", 1e-1, 1e5),
];

fn physical_range(key: &str, v: f64) -> Result<f64> {
    let Some(&(_, lo, hi)) = PHYSICAL_RANGE.iter().find(|(k, ..)| *k == key) else { return Ok(v) };
    if v != 0.0 && (v.abs() < lo || v.abs() > hi) {
        let range = if lo == 0.0 { format!("|value| <= {hi:e}") } else { format!("|value| in [{lo:e}, {hi:e}]") };
        return Err(Error::invalid(key, v, format!("is out of the physical range this model accepts: {range}")));
    }
    Ok(v)
}

/// `v` if finite (and inside its [`PHYSICAL_RANGE`]), else an error naming `key`.
pub(crate) fn finite(key: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        physical_range(key, v)
    } else {
        Err(Error::invalid(key, v, "must be a finite number"))
    }
}

/// `v` if finite and positive (and inside its [`PHYSICAL_RANGE`]), else an error naming `key`.
pub(crate) fn positive(key: &str, v: f64) -> Result<f64> {
    finite(key, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(key, v, "must be positive"))
    }
}

pub(crate) fn poisson(key: &str, v: f64) -> Result<f64> {
    finite(key, v)?;
    if v > -1.0 && v < 0.5 {
        Ok(v)
    } else {
        Err(Error::invalid(key, v, "a Poisson ratio of an isotropic solid lies in (-1, 0.5)"))
    }
}

fn interval(key: &str, v: [f64; 2], lo: f64, hi: f64, what: &str) -> Result<[f64; 2]> {
    let shown = format!("[{}, {}]", num(v[0]), num(v[1]));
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
    /// A numerical failure while assembling a validated model (a
    /// non-finite or indefinite matrix) as an input error: the inputs
    /// together are out of the physical range. It names the key of
    /// [`PHYSICAL_RANGE`] whose value is farthest (by orders of magnitude)
    /// from the built-in case's.
    pub fn out_of_range(&self, what: &str) -> Error {
        let here = toml::Value::try_from(self).ok();
        let base = toml::Value::try_from(Config::default()).ok();
        let get = |t: &Option<toml::Value>, key: &str| {
            let (table, field) = key.split_once('.')?;
            t.as_ref()?.get(table)?.get(field)?.as_float()
        };
        let mut worst: Option<(&str, f64, f64)> = None;
        for &(key, ..) in PHYSICAL_RANGE {
            let (Some(v), Some(d)) = (get(&here, key), get(&base, key)) else { continue };
            if v == 0.0 || d == 0.0 {
                continue;
            }
            let distance = (v.abs() / d.abs()).log10().abs();
            if worst.is_none_or(|w| distance > w.2) {
                worst = Some((key, v, distance));
            }
        }
        let reason = format!("the inputs are out of the physical range: {what}");
        match worst {
            Some((key, v, _)) => {
                Error::invalid(key, v, format!("{reason} (this value is the farthest from the built-in case's)"))
            }
            None => Error::invalid("plate.length", self.plate.length, reason),
        }
    }

    /// Check every input and build the [`Model`] the analyses take.
    pub fn validate(&self) -> Result<Model> {
        let p = &self.plate;
        let a = positive("plate.length", p.length)?;
        let b = positive("plate.width", p.width)?;
        let laminate = self.laminate(a, b)?;
        let h = laminate.thickness();
        if self.discretization.kind == Kind::Sine && laminate.is_coupled() {
            let (key, value) = if self.layer.is_empty() {
                ("gpl.pattern", format!("\"{}\"", self.gpl.pattern.as_str()))
            } else {
                ("layer", format!("{} plies", self.layer.len()))
            };
            return Err(Error::invalid(
                key,
                value,
                format!(
                    "the stack is unsymmetric: it couples stretching and bending (B != 0, |B| / (A11 sqrt(D11/A11)) \
                     = {:.3e}), which the sine basis (w only) cannot carry; use [discretization] kind = \"spline\", \
                     which adds the in-plane displacements u, v",
                    laminate.coupling_measure()
                ),
            ));
        }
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
                        let shown = format!("[{}, {}]", num(sensor[0]), num(sensor[1]));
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
        for (key, v) in [("modes.x", md.x), ("modes.y", md.y)] {
            if v > MAX_MODES {
                return Err(Error::invalid(
                    key,
                    v,
                    format!("must not exceed {MAX_MODES} (the limit of modes.x * modes.y)"),
                ));
            }
        }
        if md.x * md.y > MAX_MODES {
            return Err(Error::invalid(
                "modes.x",
                md.x,
                format!("modes.x * modes.y = {} exceeds the limit of {MAX_MODES} modes", md.x * md.y),
            ));
        }

        if let Some(t) = md.target {
            let e = finite("modes.target.relative_error", t.relative_error)?;
            if e <= 0.0 || e >= 0.5 {
                return Err(Error::invalid("modes.target.relative_error", e, "must lie in (0, 0.5)"));
            }
        }
        // (Mindlin has 3 coordinates per sine mode: w, phi_x, phi_y.) The
        // spline basis checks its own size below.
        let sine = self.discretization.kind == Kind::Sine;
        let coordinates = md.x * md.y * if self.analysis.theory == Theory::Mindlin { 3 } else { 1 };
        // A retained count equal to the basis size keeps the whole basis; a
        // larger one is an error (it was once clamped silently).
        if let Some(k) = md.retained {
            if k < 2 {
                return Err(Error::invalid("modes.retained", k, "at least 2 structural modes must be kept"));
            }
            if sine && k > coordinates {
                return Err(Error::invalid(
                    "modes.retained",
                    k,
                    format!(
                        "exceeds the {coordinates} structural modes of the {} x {} basis: give at most \
                         {coordinates} (equal: the whole basis)",
                        md.x, md.y
                    ),
                ));
            }
        }
        let state = 2 * md.retained.unwrap_or(coordinates);
        let bytes = 8.0 * (4.0 * (coordinates as f64).powi(2) + 6.0 * (state as f64).powi(2));
        if sine && bytes > MAX_MEMORY_BYTES as f64 {
            return Err(Error::invalid(
                "modes.x",
                md.x,
                format!(
                    "the dense matrices of a {} x {} basis ({coordinates} coordinates, state {state}) need about \
                     {:.1} GiB, above the limit of {} GiB: use fewer modes (or modes.retained)",
                    md.x,
                    md.y,
                    bytes / (1u64 << 30) as f64,
                    MAX_MEMORY_BYTES >> 30
                ),
            ));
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
        // The scan's steps plus the bisection's halvings bound the eigen-solves of a search.
        let solves = ((mach_max - mach_min) / mach_step).ceil() + 1.0 + (mach_step / tolerance).log2().ceil();
        if solves > MAX_SEARCH_SOLVES as f64 {
            return Err(Error::invalid(
                "analysis.mach_step",
                mach_step,
                format!(
                    "the search from analysis.mach_min = {mach_min} to analysis.mach_max = {mach_max} in steps of \
                     {mach_step} (tolerance {tolerance}) could need {solves:.0} eigen-solves, more than the limit \
                     of {MAX_SEARCH_SOLVES}: use a larger step or a narrower range"
                ),
            ));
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
            inplane: p.inplane,
        };
        let (basis, retained) = self.basis(&structure)?;
        // The printed case shows the shorthand's defaults it used.
        let mut config = self.clone();
        if config.layer.is_empty() {
            config.plate.thickness.get_or_insert(DEFAULT_THICKNESS);
            config.plate.layers.get_or_insert(DEFAULT_LAYERS);
        }
        Ok(Model::new(config, structure, flow, basis, Search { mach_min, mach_max, mach_step, tolerance }, retained))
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
                if structure.inplane_fields() == Some(InPlane::Movable) {
                    // Tangential u held on y = const edges, v on x = const; a
                    // rotation about a corner is held only by two parallel held edges.
                    let held = |e: [Edge; 2]| e.iter().filter(|&&e| e != Edge::F).count();
                    let (hx, hy) = (held(edges.x_ends()), held(edges.y_ends()));
                    if hx == 0 || hy == 0 || (hx < 2 && hy < 2) {
                        return Err(Error::invalid(
                            "plate.inplane",
                            "\"movable\"",
                            format!(
                                "with edges \"{edges_text}\" the in-plane displacements u, v of the unsymmetric stack \
                                 keep a rigid-body motion (a translation or a rotation): hold two opposite edges and \
                                 one more, or use \"immovable\""
                            ),
                        ));
                    }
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
                if let Some(k) = md.retained.filter(|&k| k > dof) {
                    return Err(Error::invalid(
                        "modes.retained",
                        k,
                        format!("exceeds the {dof} coordinates of the spline basis: give at most {dof}"),
                    ));
                }
                let k = md.retained.unwrap_or(DEFAULT_RETAINED);
                Ok((Arc::new(basis), Some(k).filter(|&k| k < dof)))
            }
        }
    }
}
