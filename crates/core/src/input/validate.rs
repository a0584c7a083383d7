//! Input checks: every rule on a [`Config`], each failing with the key, the
//! value and the reason. [`Config::validate`] is the only way to a [`Model`].

use crate::discretization::sine::basis::SineBasis;
use crate::discretization::spline::basis::{DEFAULT_RETAINED, MAX_SPLINE_DOF};
use crate::discretization::spline::{Edge, Edges, SplineBasis};
use crate::discretization::Discretization;
use crate::error::{Error, Result};
use crate::input::config::{
    Config, ConvergenceTarget, Theory, DEFAULT_LAYERS, DEFAULT_THICKNESS, MAX_MEMORY_BYTES, MAX_MODES,
    MAX_SEARCH_SOLVES,
};
use crate::input::discretization::{Kind, AUTO_TARGET};
use crate::model::geometry::Rect;
use crate::model::piston::check_mach;
use crate::model::prestress::Prestress;
use crate::model::structure::Structure;
use crate::model::{Flow, Model, Search};
use std::sync::Arc;

pub(crate) use crate::input::checks::{finite, poisson, positive};

impl Config {
    /// Check every input and build the [`Model`] the analyses take.
    pub fn validate(&self) -> Result<Model> {
        let p = &self.plate;
        let a = positive("plate.length", p.length)?;
        let b = positive("plate.width", p.width)?;
        let laminate = self.laminate(a, b)?;
        let h = laminate.thickness();
        let patches = crate::input::patches::patches(self, a, b, h)?;
        let control = crate::input::patches::control(self, &patches, a, b)?;
        let ssss = self.plate.edges.parse::<Edges>().map_or(true, |e| e == Edges([Edge::S; 4]));
        // A stack the sine basis cannot carry (B != 0) or converge on (D16,
        // D26 != 0: its w-only modes cannot meet the free-moment condition
        // M_n = 0 of an S edge with bending-twist coupling).
        let unsuited = laminate.is_coupled() || laminate.bending_twist_measure() > 1e-12;
        let kind = self.discretization.resolved(!patches.is_empty(), ssss, unsuited, self.modes.has_sine_keys());
        if kind == Kind::Sine && laminate.is_coupled() {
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

        let nl = &self.nonlinear;
        if let Some(n) = nl.modes.filter(|n| !(1..=crate::model::limits::MAX_NONLINEAR_MODES).contains(n)) {
            return Err(Error::invalid(
                "nonlinear.modes",
                n,
                format!(
                    "must be between 1 and {}: the membrane's stiffness grows as the fourth power of the modes",
                    crate::model::limits::MAX_NONLINEAR_MODES
                ),
            ));
        }
        if let Some(h) = nl.harmonics.filter(|h| !(1..=41).contains(h)) {
            return Err(Error::invalid("nonlinear.harmonics", h, "must be between 1 and 41"));
        }
        if let Some(m) = nl.mach {
            crate::model::piston::check_mach("nonlinear.mach", m)?;
        }

        let f = &self.flow;
        let flow = Flow {
            air_density: positive("flow.air_density", f.air_density)?,
            speed_of_sound: positive("flow.speed_of_sound", f.speed_of_sound)?,
            aerodynamic_damping: f.aerodynamic_damping,
        };
        let flow_angle = finite("flow.angle", f.angle)?;
        if flow_angle.abs() > 360.0 {
            return Err(Error::invalid("flow.angle", flow_angle, "a flow angle in degrees lies in [-360, 360]"));
        }
        let mechanical = match &self.load {
            None => Prestress::default(),
            Some(l) => Prestress {
                nx: finite("load.nx", l.nx)?,
                ny: finite("load.ny", l.ny)?,
                nxy: finite("load.nxy", l.nxy)?,
            },
        };
        // A uniform temperature rise on held edges: N = -N_T (MODEL.md section 11).
        let delta_t = finite("load.delta_t", self.load.as_ref().map_or(0.0, |l| l.delta_t))?;
        let thermal = if delta_t == 0.0 {
            Prestress::default()
        } else {
            let nt = laminate.thermal_resultants(delta_t);
            Prestress { nx: -nt[0], ny: -nt[1], nxy: -nt[2] }
        };
        crate::input::load::check_load_scale(&laminate, (a, b), &mechanical, &thermal, delta_t)?;
        let prestress = Prestress::total(&[mechanical, thermal]);

        let md = &self.modes;
        if md.mx() == 0 {
            return Err(Error::invalid("modes.x", md.mx(), "at least one mode is needed"));
        }
        if md.my() == 0 {
            return Err(Error::invalid("modes.y", md.my(), "at least one mode is needed"));
        }
        for (key, v) in [("modes.x", md.mx()), ("modes.y", md.my())] {
            if v > MAX_MODES {
                return Err(Error::invalid(
                    key,
                    v,
                    format!("must not exceed {MAX_MODES} (the limit of modes.x * modes.y)"),
                ));
            }
        }
        if md.mx() * md.my() > MAX_MODES {
            return Err(Error::invalid(
                "modes.x",
                md.mx(),
                format!("modes.x * modes.y = {} exceeds the limit of {MAX_MODES} modes", md.mx() * md.my()),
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
        let sine = kind == Kind::Sine;
        let coordinates = md.mx() * md.my() * if self.analysis.theory == Theory::Mindlin { 3 } else { 1 };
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
                        md.mx(),
                        md.my()
                    ),
                ));
            }
        }
        let state = 2 * md.retained.unwrap_or(coordinates);
        let bytes = 8.0 * (4.0 * (coordinates as f64).powi(2) + 6.0 * (state as f64).powi(2));
        if sine && bytes > MAX_MEMORY_BYTES as f64 {
            return Err(Error::invalid(
                "modes.x",
                md.mx(),
                format!(
                    "the dense matrices of a {} x {} basis ({coordinates} coordinates, state {state}) need about \
                     {:.1} GiB, above the limit of {} GiB: use fewer modes (or modes.retained)",
                    md.mx(),
                    md.my(),
                    bytes / (1u64 << 30) as f64,
                    MAX_MEMORY_BYTES >> 30
                ),
            ));
        }

        let an = &self.analysis;
        let mach_min = check_mach("analysis.mach_min", an.mach_min)?;
        let mach_max = check_mach("analysis.mach_max", an.mach_max)?;
        if mach_max <= mach_min {
            return Err(Error::invalid(
                "analysis.mach_max",
                mach_max,
                format!("must exceed analysis.mach_min = {mach_min}"),
            ));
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
        if an.theory == Theory::Mindlin && control.as_ref().is_some_and(|c| c.has_mass()) {
            let n = md.mx() * md.my();
            if md.retained.is_none_or(|k| k > n) {
                let shown = md.retained.map_or("absent (all 3 * modes.x * modes.y)".to_string(), |k| k.to_string());
                return Err(Error::invalid(
                    "modes.retained",
                    shown,
                    format!(
                        "with theory = \"mindlin\" and an acceleration gain (control.ka, patch.N.ka) the feedback \
                         destabilises the thickness-shear modes (~1e5 Hz, outside any controller's bandwidth): keep \
                         only bending modes, modes.retained <= modes.x * modes.y = {n}"
                    ),
                ));
            }
        }

        let structure = Structure {
            plate: Rect::plate(a, b),
            thickness: h,
            laminate,
            patches,
            control,
            theory: an.theory,
            shear_correction,
            prestress,
            flow_angle,
            inplane: p.inplane,
        };
        let (basis, retained) = self.basis(&structure, kind)?;
        // The convergence target: the case's own, or auto's on a patch case's spline.
        let auto_target =
            self.discretization.kind == Kind::Auto && kind == Kind::Spline && !structure.patches.is_empty();
        let target = md.target.or(auto_target.then_some(ConvergenceTarget { relative_error: AUTO_TARGET }));
        // The printed case shows the shorthand's defaults it used.
        let mut config = self.clone();
        if config.layer.is_empty() {
            config.plate.thickness.get_or_insert(DEFAULT_THICKNESS);
            config.plate.layers.get_or_insert(DEFAULT_LAYERS);
        }
        let search = Search { mach_min, mach_max, mach_step, tolerance };
        Ok(Model::new(config, structure, flow, basis, search, retained, target))
    }

    /// The discretization of `[discretization]` and `plate.edges`, with the
    /// structural modes it keeps (`None`: all).
    fn basis(&self, structure: &Structure, kind: Kind) -> Result<(Arc<dyn Discretization>, Option<usize>)> {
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
        match kind {
            Kind::Sine | Kind::Auto => {
                if edges != Edges([Edge::S; 4]) {
                    let (why, fix) = if dc.kind == Kind::Auto {
                        (
                            " (asked for by modes.x / modes.y)",
                            "drop modes.x and modes.y for the spline basis, which takes clamped and free edges",
                        )
                    } else {
                        ("", "use [discretization] kind = \"spline\" for clamped or free edges")
                    };
                    return Err(Error::invalid(
                        "plate.edges",
                        format!("\"{edges_text}\""),
                        format!("the sine basis{why} is simply supported on every edge (\"SSSS\"); {fix}"),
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
                let basis = SineBasis { a, b, mx: md.mx(), my: md.my() };
                let dof = basis.dof(structure);
                Ok((Arc::new(basis), md.retained.filter(|&k| k < dof)))
            }
            Kind::Spline => {
                if let Some((key, v)) =
                    [("modes.x", md.x), ("modes.y", md.y)].into_iter().find_map(|(k, v)| v.map(|v| (k, v)))
                {
                    return Err(Error::invalid(
                        key,
                        v,
                        "sizes the sine basis only (the case is on the spline basis, which discretization.spans, \
                         levels and degree size): drop it, or set [discretization] kind = \"sine\"",
                    ));
                }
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
                if let Some(c) = structure.inplane_fields() {
                    let holds = c.holds(edges.0.map(|e| e == Edge::F));
                    if crate::model::theory::leaves_rigid_motion(holds, structure.length(), structure.width()) {
                        return Err(Error::invalid(
                            "plate.inplane",
                            format!("\"{c}\""),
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
                crate::input::mesh::check(self, structure, &spec)?;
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
