//! Exact sensitivities dMa_c/dp of the critical flutter Mach number to the
//! design parameters of the control: each patch's gains, the edges of its
//! footprint and the position of its point sensor.
//!
//! At the critical point of the whole discretization ([`crate::analysis::refine`])
//! T(s, Ma, p) r = 0 with s = i omega and Re s = 0 (MODEL.md section 6):
//!
//! ```text
//! T(s, Ma, p) = s^2 (M + Mp) + s (mu Ad + Cp) + K + Kp + zeta Ax
//! ```
//!
//! With l the left null vector (l^H T = 0), the eigenvalue's derivatives
//! are ds/dp = -l^H T_p r / l^H T_s r and ds/dMa = -l^H T_Ma r / l^H T_s r,
//! T_s = 2 s (M + Mp) + mu Ad + Cp, T_Ma = s mu'(Ma) Ad + zeta'(Ma) Ax.
//! The stability boundary Re s(Ma, p) = 0 moves, by the implicit function
//! theorem, by
//!
//! ```text
//! dMa_c/dp = -Re(ds/dp) / Re(ds/dMa).
//! ```
//!
//! The parameters enter T through the active matrices of MODEL.md section 13
//! (Kp = sum Kd_kj K2_k s_j^T, Cp with Kv, Mp = -sum Ka_kj K2_k s_j^T) and
//! through the patch's own mass and stiffness:
//! - a gain G_kk of patch k: T_p = w K2_k s_k^T with w = 1 (Kd), s (Kv),
//!   -s^2 (Ka);
//! - an edge coordinate e of patch k's footprint: T_p = dT/de of the whole
//!   assembly, the mesh moving with the edge as the spline basis grades it
//!   (and a point sensor that defaults to the patch centre moving with the
//!   patch). l^H (dT/de) r is formed from entry-wise differences of the
//!   matrices assembled with e moved by +-h and +-2h (h = 2e-4 of the
//!   shorter side), Richardson-extrapolated: the implicit function theorem
//!   is exact, the derivative of the assembly is a difference. Measured
//!   against differences of whole-space runs: 7e-8 to 2.4e-7 on the default
//!   12-span mesh, 3e-10 to 3.5e-8 on the sine basis, 9e-5 on a 62-span mesh, whose finest
//!   spans (6e-4 m) make T ill-conditioned enough that the rounding of
//!   the assemblies limits the difference. Where the mesh changes its layout within 2h
//!   (a span count of a piece flips, so the matrices change size or jump)
//!   Ma_c is not differentiable in e and no number is given;
//! - a coordinate of patch j's point sensor: T_p = sum_k W_kj K2_k
//!   (d s_j/dx)^T, the gradient row of the w functions at the sensor
//!   ([`crate::discretization::Discretization::w_gradients`]).
//!
//! Each is one bilinear form l^H A r: the whole set costs one complex LU of
//! T at the critical point (the null vectors) and, per patch edge, four
//! assemblies.

use crate::analysis::buckling::assemble_unbuckled;
use crate::analysis::flutter::{FlutterResult, FlutterStatus};
use crate::analysis::refine::{terms, NullVectors, Pencil};
use crate::discretization::Matrices;
use crate::error::{Error, Result};
use crate::input::config::{ControlConfig, Patches};
use crate::linalg::op::Op;
use crate::model::control::Sensor;
use crate::model::piston::Piston;
use crate::model::structure::Structure;
use crate::model::{Flow, Model};
use crate::system::blocks::piston_rates;
use faer::c64;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;

/// The largest relative residual of the null vectors of T at the point
/// ([`NullVectors::residual`]) at which it is taken as a critical point of
/// the whole discretization: a refined point's is about its relative error
/// (1e-7 and below); a point of a modal reduction that was not refined, 1e-4
/// and above.
pub const MAX_RESIDUAL: f64 = 1e-5;

/// dMa_c/dp for every design parameter of the case, keyed by the parameter
/// as the case file names it (`control.kd`, `patch.x[1]`, `patch.2.kv`,
/// `control.sensor[0]`, ...).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FlutterSensitivities {
    /// Parameter -> dMa_c/dp, in the parameter's units to the -1 (1/m for
    /// an edge or a sensor coordinate, m/V for Kd of a point sensor).
    /// `None` where the critical Mach number is not differentiable in it
    /// (a patch edge on a knot across which the integrand jumps).
    pub values: BTreeMap<String, Option<f64>>,
    /// What was left out and why (a basis without edge derivatives, a
    /// derivative that is not smooth).
    pub notes: Vec<String>,
    /// The relative residual of the null vectors at the critical point
    /// ([`NullVectors::residual`]).
    pub residual: f64,
    /// Re(ds/dMa) at the critical point (1/s per unit Mach): the rate at
    /// which the critical eigenvalue crosses into the right half-plane.
    pub crossing_rate: f64,
}

/// The sensitivities of `r`, a flutter result of `model` at a critical
/// point of its whole discretization (module docs). Errors: `r` is not a
/// flutter point (`NoFlutter`), or not a critical point of the whole
/// discretization (a reduction's point whose refinement failed), or its
/// eigenvalue is defective (coalesced: the derivative is infinite).
pub fn flutter_sensitivities(model: &Model, r: &FlutterResult) -> Result<FlutterSensitivities> {
    if r.status != FlutterStatus::Flutter {
        return Err(no_flutter(r));
    }
    flutter_sensitivities_on(model, Arc::new(assemble_unbuckled(model)?), r)
}

/// [`flutter_sensitivities`] on `mats`, the matrices of `model` already
/// assembled (an [`crate::AeroelasticSystem`]'s, say): no assembly of its own.
pub fn flutter_sensitivities_on(model: &Model, mats: Arc<Matrices>, r: &FlutterResult) -> Result<FlutterSensitivities> {
    let (Some(mach), Some(lam), FlutterStatus::Flutter) = (r.critical_mach, r.critical_eigenvalue, r.status) else {
        return Err(no_flutter(r));
    };
    let omega = lam.im;
    let mut pencil = Pencil::new(mats.clone(), *model.flow());
    let nv = pencil
        .null_vectors(mach, omega)
        .ok_or_else(|| Error::NoConvergence { what: "null vectors of T(i omega, Ma)".into(), iterations: None })?;
    if nv.residual.is_nan() || nv.residual > MAX_RESIDUAL {
        return Err(Error::Residual {
            what: format!(
                "critical point's null vector (the result is not a critical point of the whole discretization{})",
                r.refinement_failure.map(|f| format!(": its refinement failed, {f:?}")).unwrap_or_default()
            ),
            value: nv.residual,
            limit: MAX_RESIDUAL,
        });
    }
    let at = Point::new(model, &mats, &nv, mach, omega);
    let denominator = at.form(&at.t_s());
    let ds_dmach = -at.form(&at.t_mach()) / denominator;
    if !(ds_dmach.re.is_finite() && ds_dmach.re > 0.0 && denominator.norm() > DEFECTIVE * at.scale()) {
        return Err(Error::NoConvergence {
            what: format!(
                "sensitivity of the critical eigenvalue (l^H T_s r = {:.3e}, Re ds/dMa = {:.3e}: a coalesced, \
                 defective eigenvalue or a tangential crossing)",
                denominator.norm(),
                ds_dmach.re
            ),
            iterations: None,
        });
    }
    // dMa_c/dp = -Re(ds/dp) / Re(ds/dMa), ds/dp = -l^H T_p r / l^H T_s r.
    let slope = |g: c64| (g / denominator).re / ds_dmach.re;
    let mut out = FlutterSensitivities { residual: nv.residual, crossing_rate: ds_dmach.re, ..Default::default() };
    let Some(control) = &model.structure().control else {
        out.notes.push("the case has no [control]: the flutter point has no design parameters".into());
        return Ok(out);
    };
    let names = Names::of(model);
    let s = at.s;
    let (a, b) = (at.actuation(), at.readings());
    let law = |k: usize, j: usize| control.kd[k][j] + s * control.kv[k][j] - s * s * control.ka[k][j];
    let np = control.patches();
    for k in 0..np {
        for (gain, w) in [("kd", c64::new(1.0, 0.0)), ("kv", s), ("ka", -s * s)] {
            out.values.insert(names.gain(k, gain), Some(slope(w * a[k] * b[k])));
        }
    }
    // Sensor coordinates of point sensors, and the rows of those at a patch centre.
    let grads: Vec<Option<[c64; 2]>> = control
        .sensors
        .iter()
        .map(|sensor| match sensor {
            Sensor::Point(p) => {
                model.discretization().w_gradients(p[0], p[1]).map(|g| g.map(|row| at.reading(&mats.w_row(&row))))
            }
            Sensor::Strain => None,
        })
        .collect();
    for (j, (sensor, grad)) in control.sensors.iter().zip(&grads).enumerate() {
        let Sensor::Point(_) = sensor else { continue };
        let Some(g) = grad else {
            out.notes.push(format!("{}: the basis gives no gradient of its functions", names.sensor(j, 0)));
            continue;
        };
        for (axis, dread) in g.iter().enumerate() {
            let sum: c64 = (0..np).map(|k| law(k, j) * a[k] * dread).sum();
            out.values.insert(names.sensor(j, axis), Some(slope(sum)));
        }
    }
    let side = model.length().min(model.width());
    for k in 0..np {
        for edge in PatchEdge::ALL {
            let key = names.edge(k, edge);
            let h = EDGE_STEP * side;
            // The matrices of the structure with the edge moved by d: Err(true)
            // off the plate, Err(false) on a mesh of another size (its span
            // count changes: a layout change between the two sides).
            let moved = |d: f64| -> std::result::Result<Matrices, bool> {
                let structure = moved_edge(model, k, edge, d, names.centred[k]);
                let m = model.discretization().assemble(&structure).map_err(|_| true)?;
                if m.dof() == mats.dof() {
                    Ok(m)
                } else {
                    Err(false)
                }
            };
            // Central differences of l^H T r at h and 2h (one-sided where
            // the edge cannot move outward), over entry-wise differences.
            let central = |h: f64| match (moved(h), moved(-h)) {
                (Ok(hi), Ok(lo)) => Ok((at.form_difference(&hi, &lo) / (2.0 * h), true)),
                (Ok(hi), Err(true)) => Ok((at.form_difference(&hi, &mats) / h, false)),
                (Err(true), Ok(lo)) => Ok((at.form_difference(&mats, &lo) / h, false)),
                (Err(off), _) | (_, Err(off)) => Err(off),
            };
            let layout = |out: &mut FlutterSensitivities| {
                out.notes.push(format!(
                    "{key}: the mesh changes its layout within {:.1e} m of this edge position, so Ma_c is not \
                     differentiable there",
                    2.0 * h
                ))
            };
            let value = match (central(h), central(2.0 * h)) {
                (Ok((g1, true)), Ok((g2, true))) if (g1 - g2).norm() <= SMOOTH * g1.norm() => {
                    // Richardson: the h^2 terms cancel.
                    Some((4.0 * g1 - g2) / 3.0)
                }
                (Ok((g1, false)), Ok((g2, false))) if (g1 - g2).norm() <= SMOOTH * g1.norm() => {
                    out.notes.push(format!("{key}: one-sided (the edge is on the plate's edge)"));
                    Some(2.0 * g1 - g2)
                }
                (Err(true), _) | (_, Err(true)) => {
                    out.notes.push(format!("{key}: the structure cannot be assembled with the edge moved"));
                    None
                }
                _ => {
                    layout(&mut out);
                    None
                }
            };
            out.values.insert(key, value.map(slope));
        }
    }
    Ok(out)
}

/// The step h of a patch edge, relative to the shorter plate side, in the
/// central differences of l^H T r over the assembled matrices (at h and
/// 2h, Richardson-extrapolated). The matrices are smooth in the edge (the
/// spline mesh moves with it), but T is ill-conditioned on a graded mesh
/// and the rounding of two assemblies does not cancel: on a 62-span mesh
/// (finest spans 6e-4 m) against differences of whole-space runs, steps of
/// 1e-6, 1e-5, 1e-4 and 2e-4 of the side were 2e-3, 1.2e-3, 1.1e-4 and
/// 9e-5 off (rounding falls as 1/h; Richardson removes the h^2
/// truncation); on the default 12-span mesh every one of them within 1e-6.
const EDGE_STEP: f64 = 2e-4;

/// Largest relative difference of the central differences at h and 2h of
/// l^H T r in a patch edge at which the edge is a smooth parameter: they
/// differ by 3 C h^2 (below 1e-3 here); a change of the mesh layout within
/// 2h makes them differ by order one.
const SMOOTH: f64 = 1e-2;

/// `model`'s structure with edge `edge` of patch `k` moved by `d`, and
/// the patch's sensor with it when it sits at the patch centre by default.
fn moved_edge(model: &Model, k: usize, edge: PatchEdge, d: f64, centred: bool) -> Structure {
    let mut s = model.structure().clone();
    let r = &mut s.patches[k].rect;
    if edge.along_x() {
        r.x[edge.index()] += d;
    } else {
        r.y[edge.index()] += d;
    }
    let centre = r.centre();
    if let (true, Some(c)) = (centred, s.control.as_mut()) {
        if let Some(Sensor::Point(p)) = c.sensors.get_mut(k) {
            *p = centre;
        }
    }
    s
}

/// One edge coordinate of a patch rectangle [x1, x2] x [y1, y2].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PatchEdge {
    X1,
    X2,
    Y1,
    Y2,
}

impl PatchEdge {
    const ALL: [PatchEdge; 4] = [PatchEdge::X1, PatchEdge::X2, PatchEdge::Y1, PatchEdge::Y2];

    fn along_x(self) -> bool {
        matches!(self, PatchEdge::X1 | PatchEdge::X2)
    }

    /// The index of the bound in its pair ([x1, x2] or [y1, y2]).
    fn index(self) -> usize {
        match self {
            PatchEdge::X1 | PatchEdge::Y1 => 0,
            PatchEdge::X2 | PatchEdge::Y2 => 1,
        }
    }
}

/// The refusal of a result that is not a flutter point.
fn no_flutter(r: &FlutterResult) -> Error {
    Error::NoFlutter(format!(
        "the search found {} in the range, so there is no flutter point to differentiate",
        r.status.as_str()
    ))
}

/// |l^H T_s r| relative to [`Point::scale`] below which the eigenvalue is
/// taken as defective (at a coalescence l^H T_s r = 0).
const DEFECTIVE: f64 = 1e-10;

/// The critical point and its null vectors, with the forms l^H A r.
struct Point<'a> {
    mats: &'a Matrices,
    right: Vec<c64>,
    left: Vec<c64>,
    s: c64,
    mach: f64,
    flow: Flow,
    piston: Piston,
    rates: (f64, f64),
}

impl<'a> Point<'a> {
    fn new(model: &Model, mats: &'a Matrices, nv: &NullVectors, mach: f64, omega: f64) -> Self {
        Point {
            mats,
            right: nv.right.clone(),
            left: nv.left.clone(),
            s: c64::new(0.0, omega),
            mach,
            flow: *model.flow(),
            piston: Piston::new(model.flow(), mach),
            rates: piston_rates(model.flow(), mach),
        }
    }

    /// l^H A r for a sum of weighted operators.
    fn form(&self, terms: &[(c64, &Op)]) -> c64 {
        let mut v = vec![c64::new(0.0, 0.0); self.right.len()];
        for (w, a) in terms {
            for (x, y) in v.iter_mut().zip(a.apply_complex(&self.right)) {
                *x += *w * y;
            }
        }
        self.left.iter().zip(&v).map(|(l, x)| l.conj() * x).sum()
    }

    /// T = s^2 (M + Mp) + s (mu Ad + Cp) + K + Kp + zeta Ax of the matrices `m`.
    fn t<'m>(&self, m: &'m Matrices) -> Vec<(c64, &'m Op)> {
        terms(m, &self.flow, self.s.im, self.mach)
    }

    /// l^H (T(a) - T(b)) r of two sets of matrices of one size, the
    /// operators subtracted entry by entry ([`Op::minus`]).
    fn form_difference(&self, a: &Matrices, b: &Matrices) -> c64 {
        let diffs: Vec<(c64, Op)> =
            self.t(a).into_iter().zip(self.t(b)).map(|((w, x), (_, y))| (w, x.minus(y))).collect();
        let terms: Vec<(c64, &Op)> = diffs.iter().map(|(w, d)| (*w, d)).collect();
        self.form(&terms)
    }

    /// T_s = 2 s (M + Mp) + mu Ad + Cp.
    fn t_s(&self) -> Vec<(c64, &Op)> {
        let two_s = 2.0 * self.s;
        let one = c64::new(1.0, 0.0);
        let mut t = vec![(two_s, &self.mats.m), (two_s, &self.mats.mp), (c64::new(self.piston.mu, 0.0), &self.mats.ad)];
        t.extend(self.mats.cp.as_ref().map(|cp| (one, cp)));
        t
    }

    /// T_Ma = s mu'(Ma) Ad + zeta'(Ma) Ax.
    fn t_mach(&self) -> Vec<(c64, &Op)> {
        let (dzeta, dmu) = self.rates;
        vec![(self.s * dmu, &self.mats.ad), (c64::new(dzeta, 0.0), &self.mats.ax)]
    }

    /// |s|^2 |l^H M r| + |l^H K r|: the size of T's terms, for the defect test.
    fn scale(&self) -> f64 {
        let one = c64::new(1.0, 0.0);
        self.s.norm_sqr() * self.form(&[(one, &self.mats.m)]).norm() + self.form(&[(one, &self.mats.k)]).norm()
    }

    /// l^H v of a real vector v.
    fn actuation_of(&self, v: &[f64]) -> c64 {
        self.left.iter().zip(v).map(|(l, x)| l.conj() * *x).sum()
    }

    /// v^T r of a real row v.
    fn reading(&self, v: &[f64]) -> c64 {
        self.right.iter().zip(v).map(|(r, x)| r * *x).sum()
    }

    /// l^H K2_k of every patch.
    fn actuation(&self) -> Vec<c64> {
        self.mats.k2.iter().map(|k2| self.actuation_of(k2)).collect()
    }

    /// s_j^T r of every sensor.
    fn readings(&self) -> Vec<c64> {
        self.mats.sensors.iter().map(|s| self.reading(s)).collect()
    }
}

/// How the case names each patch's parameters: `control.kd`, `patch.x[0]`
/// for the one `[patch]`; `patch.N.kd`, `patch.N.x[0]` (N from 1) for
/// `[[patch]]` entries.
struct Names {
    one: bool,
    /// Whether patch k's sensor defaults to its centre (no sensor given).
    centred: Vec<bool>,
    /// Whether the one patch's sensor is written in `[patch]` (else `[control]`).
    sensor_in_patch: bool,
}

impl Names {
    fn of(model: &Model) -> Self {
        let cfg = model.config();
        let control: Option<&ControlConfig> = cfg.control.as_ref();
        match &cfg.patch {
            Some(Patches::One(p)) => Names {
                one: true,
                centred: vec![p.sensor.is_none() && control.is_none_or(|c| c.sensor.is_none())],
                sensor_in_patch: p.sensor.is_some(),
            },
            Some(Patches::Many(ps)) => {
                Names { one: false, centred: ps.iter().map(|p| p.sensor.is_none()).collect(), sensor_in_patch: true }
            }
            None => Names { one: true, centred: Vec::new(), sensor_in_patch: false },
        }
    }

    fn gain(&self, k: usize, gain: &str) -> String {
        if self.one {
            format!("control.{gain}")
        } else {
            format!("patch.{}.{gain}", k + 1)
        }
    }

    fn edge(&self, k: usize, edge: PatchEdge) -> String {
        let axis = if edge.along_x() { "x" } else { "y" };
        if self.one {
            format!("patch.{axis}[{}]", edge.index())
        } else {
            format!("patch.{}.{axis}[{}]", k + 1, edge.index())
        }
    }

    fn sensor(&self, k: usize, axis: usize) -> String {
        match (self.one, self.sensor_in_patch) {
            (true, false) => format!("control.sensor[{axis}]"),
            (true, true) => format!("patch.sensor[{axis}]"),
            (false, _) => format!("patch.{}.sensor[{axis}]", k + 1),
        }
    }
}

impl FlutterResult {
    /// This result with its sensitivities ([`flutter_sensitivities`] on
    /// `model`, the model whose discretization it was computed on) in
    /// [`FlutterResult::sensitivities`] and their notes.
    pub fn with_sensitivities(mut self, model: &Model) -> Result<Self> {
        if model.lqg().is_some() {
            self.sensitivities = Some(Default::default());
            self.sensitivity_notes =
                vec!["control.kind = \"lqg\": the compensator is designed from weights, not given by gains; its \
                 sensitivities are not computed"
                    .to_string()];
            return Ok(self);
        }
        let s = flutter_sensitivities(model, &self)?;
        self.sensitivities = Some(s.values);
        self.sensitivity_notes = s.notes;
        Ok(self)
    }
}
