//! Control design: the gains and patch placement that maximise the critical
//! flutter Mach number within bounds, subject to the closed loop's
//! stability without flow (`aeroplate design`, `[design]`, docs/control.md).
//!
//! The optimiser is projected coordinate ascent on the box of the bounds,
//! driven by the exact sensitivities dMa_c/dp
//! ([`crate::analysis::sensitivity`]), in coordinates scaled to [0, 1] by
//! each parameter's bounds (g = dMa_c/dp (upper - lower)). Each cycle
//! moves every parameter in turn, largest |g_i| first, along the sign of
//! its g_i, clipped to its bounds, with the step halved (Armijo
//! backtracking) until the trial raises Ma_c by at least 1e-4 |g_i| |du|
//! and is feasible: it flutters inside the range and its closed loop
//! without flow meets `design.max_growth_rate` (the spillover of MODEL.md
//! section 13, not differentiable where the least stable mode changes, so
//! a feasibility test of each trial rather than a linearised constraint).
//! Each parameter keeps its own trust step: doubled after a full step,
//! the accepted step otherwise. One parameter at a time is the robust
//! choice here: Ma_c has kinks where the crossing branch changes (a patch
//! position's optimum is usually one), and a joint gradient step stalls at
//! a kink in one parameter while the others could still rise. It stops
//! when the projected gradient is below 1e-6 Ma_c per bound range, when a
//! cycle moves no parameter by 1e-5 of its range, or after
//! `design.max_iterations` cycles; the sensitivities are computed at the
//! accepted points only.
//!
//! argmin 0.11 has no bound-constrained gradient method (its L-BFGS and
//! steepest descent are unconstrained, and a transform of the bounds never
//! reaches a bound, where a gain's optimum usually is), so the projection
//! is written here: a dozen lines on top of the sensitivities.

use crate::analysis::flutter::{FlutterResult, FlutterStatus};
use crate::analysis::response::ResponseSpec;
use crate::analysis::sensitivity::flutter_sensitivities_on;
use crate::analysis::spillover::Spillover;
use crate::error::{Error, Result};
use crate::input::config::{Bounds, Config, DesignConfig, PatchConfig, Patches};
use crate::model::Model;
use crate::studies::convergence::{grown_to_target_with, Fresh};
use serde::{Deserialize, Serialize};

/// The relative margin of the voltage limit: a design whose peak voltage
/// is the limit computed on another run of the same case (a budget taken
/// from it) differs from it in the tenth digit (measured 8e-11 on the
/// default spline basis), which is not a violation.
const VOLTAGE_ROUNDING: f64 = 1e-9;

/// The disturbance's duration (s) when `design.voltage_duration` is absent.
pub(crate) const DEFAULT_VOLTAGE_DURATION: f64 = 0.05;

/// Smallest accepted step (largest |du| in the scaled coordinates) below
/// which the optimiser stops.
const MIN_STEP: f64 = 1e-6;

/// An accepted step (|du|) below which a cycle counts as not having moved:
/// a cycle that moves no parameter by more ends the optimisation (1e-5 of
/// the bound range: finer than any design needs).
const CONVERGED_STEP: f64 = 1e-5;

/// The rise (relative to Ma_c) a step of a parameter without a derivative
/// at the point must give to be taken (its search has no slope for Armijo).
const SIMPLE_RISE: f64 = 1e-9;

/// The first trust step in the scaled coordinates.
const FIRST_STEP: f64 = 0.25;

/// Armijo's sufficient-increase fraction.
const ARMIJO: f64 = 1e-4;

/// Halvings of the step before an iteration gives up.
const HALVINGS: usize = 14;

/// One free parameter: its key, bounds, start and optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignVariable {
    /// The key as `[design] free` names it.
    pub key: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Its value in the case.
    pub start: f64,
    /// Its value at the returned design.
    pub value: f64,
    /// dMa_c/dp at the returned design (`None` where Ma_c is not
    /// differentiable in it there: a patch edge where the mesh changes).
    pub gradient: Option<f64>,
    /// `"lower"` or `"upper"` when the design sits on that bound with the
    /// gradient pointing out of the box (an active bound), else `None`.
    pub active: Option<String>,
}

/// The closed loop's stability without flow at the returned design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GrowthConstraint {
    /// max Re(lambda) of the closed loop without flow (1/s).
    pub value: f64,
    /// `design.max_growth_rate`.
    pub limit: f64,
    /// Whether it stopped the optimiser: the last iteration's trial steps
    /// were refused for it.
    pub active: bool,
}

/// The peak-voltage limit at the returned design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VoltageConstraint {
    /// The largest peak |V_k(t)| over the patches for the disturbance (V).
    pub value: f64,
    /// `design.max_voltage`.
    pub limit: f64,
    /// The disturbance's Mach number.
    pub mach: f64,
    /// The disturbance's duration (s).
    pub duration: f64,
    /// Whether it stopped the optimiser: the last cycle's trial steps were
    /// refused for it.
    pub active: bool,
}

/// One accepted iterate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignIterate {
    /// Ma_c at the iterate (on the case's basis, whole space).
    pub critical_mach: f64,
    /// The free parameters' values, in `free`'s order.
    pub values: Vec<f64>,
    /// The accepted step, largest |du| in the scaled coordinates (0 for the start).
    pub step: f64,
}

/// The result of `aeroplate design`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignReport {
    /// `optimal` (projected gradient or accepted step below its
    /// tolerance), `max_iterations`, or `infeasible` (the start is not
    /// feasible; the design returned is the least violating one seen).
    pub status: String,
    /// Ma_c of the case as given.
    pub start_mach: Option<f64>,
    /// Ma_c of the returned design (the case's basis, whole space).
    pub critical_mach: Option<f64>,
    /// The free parameters.
    pub free: Vec<DesignVariable>,
    /// The stability constraint without flow.
    pub growth_rate: GrowthConstraint,
    /// The peak-voltage constraint, when `design.max_voltage` sets one.
    pub voltage: Option<VoltageConstraint>,
    /// Accepted iterates, the start first.
    pub iterations: Vec<DesignIterate>,
    /// Flutter runs spent (each with its sensitivities when feasible).
    pub evaluations: usize,
    /// The returned design checked by a fresh converged `flutter` (its
    /// convergence report's extrapolated Ma_c and its spillover).
    pub check: Option<FlutterResult>,
    /// The check's extrapolated Ma_c, when its convergence report has one.
    pub check_extrapolated: Option<f64>,
    /// With a voltage limit: the returned design's peak voltage for the
    /// same disturbance on the basis the converged check ended on (its
    /// finest level), the re-check of the voltage constraint on a finer
    /// basis than the design's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub check_voltage: Option<f64>,
    /// Whether the check meets the constraints: it flutters, its closed
    /// loop without flow meets the growth limit and, with a voltage limit,
    /// `check_voltage` is within it.
    pub check_feasible: Option<bool>,
    /// The returned design as a case (`[design]` removed), for `flutter`.
    pub case: Config,
    /// What the reader should know (parameters whose derivative was not
    /// available at some iterate, and so on).
    pub notes: Vec<String>,
}

/// What a free key changes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// A gain of the patch's own sensor: 0 Kd, 1 Kv, 2 Ka.
    Gain(usize),
    /// An edge: (axis 0 x / 1 y, index 0 lower / 1 upper).
    Edge(usize, usize),
    /// The centre along an axis, the size kept.
    Centre(usize),
}

#[derive(Debug, Clone)]
struct Free {
    key: String,
    patch: usize,
    kind: Kind,
    lower: f64,
    upper: f64,
}

/// One evaluated design.
struct Point {
    config: Config,
    values: Vec<f64>,
    mach: Option<f64>,
    /// dMa_c/dp of each free parameter; `None` where Ma_c is not
    /// differentiable in it there.
    gradient: Vec<Option<f64>>,
    growth: f64,
    /// The largest peak voltage of the disturbance (when limited and computed).
    voltage: Option<f64>,
    /// Whether it meets the growth limit without flow.
    stable: bool,
    feasible: bool,
}

/// The voltage limit of a design: the case's limit, the limit the
/// optimiser holds to (the case's, or tightened after a converged check
/// found it exceeded), the disturbance's Mach and duration.
#[derive(Debug, Clone, Copy)]
struct VoltageLimit {
    limit: f64,
    held: f64,
    mach: f64,
    duration: f64,
}

/// Maximise Ma_c of `model`'s case over its `[design]` (module docs).
/// Errors name the `[design]` key at fault: a free parameter that does not
/// exist, bounds that are not ordered or exclude the start, bounds that
/// push a patch off the plate.
///
/// A design whose peak voltage binds on the case's basis can exceed the
/// limit on the finer basis of its converged check (the voltage's own
/// discretization error: 8e-4 on the design study's Kv design). The design
/// is then run once more against the limit tightened by twice that
/// measured excess, (v_design / v_check)^2, so that the check meets it;
/// a note says so.
pub fn design(model: &Model) -> Result<DesignReport> {
    let spec =
        model.config().design.as_ref().ok_or_else(|| {
            Error::invalid("design", "absent", "the case has no [design] table: give `free` parameters")
        })?;
    if model.lqg().is_some() {
        return Err(Error::invalid(
            "control.kind",
            "lqg",
            "design optimises a static law's gains, sensor and patch; an LQG controller is designed by its \
             weights ([control.lqg])",
        ));
    }
    let free = parse(model.config(), spec)?;
    if free.is_empty() {
        return Err(Error::invalid("design.free", "{}", "no free parameter: give at least one key with its bounds"));
    }
    for f in &free {
        let v = value(model.config(), f);
        if v < f.lower || v > f.upper {
            return Err(Error::invalid(
                &format!("design.free.{}", f.key),
                format!("[{}, {}]", f.lower, f.upper),
                format!("the bounds exclude the start value {v}"),
            ));
        }
    }
    let volts = voltage_limit(model, spec)?;
    let first = design_within(model, spec, &free, volts)?;
    let excess = match (&first.voltage, first.check_voltage) {
        (Some(v), Some(check)) if check > v.limit * (1.0 + VOLTAGE_ROUNDING) && v.value > 0.0 => check / v.value,
        _ => return Ok(first),
    };
    let factor = (1.0 / excess).powi(2);
    let mut second = design_within(model, spec, &free, volts.map(|v| VoltageLimit { held: v.limit * factor, ..v }))?;
    second.evaluations += first.evaluations;
    second.notes.push(format!(
        "the peak voltage bound on the case's basis and was {:.4e} higher on the converged check's finer basis: \
         the design was run again against the limit times {factor:.6} ({:.6} V)",
        excess - 1.0,
        first.voltage.as_ref().map_or(f64::NAN, |v| v.limit * factor)
    ));
    Ok(second)
}

/// The voltage limit of `spec`, checked, its disturbance's Mach number
/// 0.9 Ma_c of `model` when `design.voltage_mach` is absent; `None`
/// without `design.max_voltage`.
fn voltage_limit(model: &Model, spec: &DesignConfig) -> Result<Option<VoltageLimit>> {
    let Some(v) = spec.max_voltage else { return Ok(None) };
    if !(v.is_finite() && v > 0.0) {
        return Err(Error::invalid("design.max_voltage", v, "the voltage limit must be a positive number (V)"));
    }
    let duration = spec.voltage_duration.unwrap_or(DEFAULT_VOLTAGE_DURATION);
    if !(duration.is_finite() && duration > 0.0) {
        return Err(Error::invalid("design.voltage_duration", duration, "the duration must be positive (s)"));
    }
    let mach = match spec.voltage_mach {
        Some(m) => m,
        None => {
            let r = model.system()?.critical_mach()?;
            0.9 * r.critical_mach.ok_or_else(|| {
                Error::NoFlutter("the case as given has no Ma_c to set design.voltage_mach from: give it".into())
            })?
        }
    };
    crate::model::piston::check_mach("design.voltage_mach", mach)?;
    Ok(Some(VoltageLimit { limit: v, held: v, mach, duration }))
}

/// [`design`] of `spec` over its parsed `free` parameters with the voltage limit
/// `volts` (the optimiser holds to its `held` value; the report and the
/// check keep the case's `limit`).
fn design_within(
    model: &Model,
    spec: &DesignConfig,
    free: &[Free],
    volts: Option<VoltageLimit>,
) -> Result<DesignReport> {
    let cfg = model.config().clone();
    let start: Vec<f64> = free.iter().map(|f| value(&cfg, f)).collect();
    let limit = spec.max_growth_rate;
    let mut notes = Vec::new();
    let mut evaluations = 0;
    let mut eval = |values: &[f64], gradient: bool, notes: &mut Vec<String>| -> Result<Point> {
        evaluations += 1;
        evaluate(&cfg, free, values, limit, volts, gradient, notes)
    };
    let mut at = eval(&start, true, &mut notes)?;
    let start_mach = at.mach;
    let mut iterations =
        vec![DesignIterate { critical_mach: at.mach.unwrap_or(f64::NAN), values: at.values.clone(), step: 0.0 }];
    let scale: Vec<f64> = free.iter().map(|f| f.upper - f.lower).collect();
    let to_u =
        |x: &[f64]| -> Vec<f64> { x.iter().zip(free).map(|(x, f)| (x - f.lower) / (f.upper - f.lower)).collect() };
    let to_x = |u: &[f64]| -> Vec<f64> { u.iter().zip(free).map(|(u, f)| f.lower + u * (f.upper - f.lower)).collect() };
    let mut status = "max_iterations";
    let mut growth_active = false;
    let mut voltage_active = false;
    if !at.feasible {
        status = "infeasible";
        notes.push(match at.mach {
            None => format!(
                "the case as given has no flutter point in [{}, {}] (or validation refuses it), so there is no \
                 Ma_c to raise: widen [analysis] mach_min/mach_max",
                cfg.analysis.mach_min, cfg.analysis.mach_max
            ),
            Some(_) if !at.stable => format!(
                "the case as given is unstable without flow (max Re lambda {:.3e} 1/s above design.max_growth_rate \
                 {limit}): lower the gains that spill over",
                at.growth
            ),
            Some(_) => format!(
                "the case as given exceeds design.max_voltage: its peak voltage is {:.6e} V",
                at.voltage.unwrap_or(f64::NAN)
            ),
        });
    } else {
        // Each parameter's own trust step (largest |du| tried first).
        let mut trust = vec![FIRST_STEP; free.len()];
        for _ in 0..spec.max_iterations {
            let g: Vec<Option<f64>> = at.gradient.iter().zip(&scale).map(|(g, s)| g.map(|g| g * s)).collect();
            let u = to_u(&at.values);
            let mach = at.mach.unwrap_or(f64::NAN);
            let known: Vec<f64> = g.iter().map(|g| g.unwrap_or(0.0)).collect();
            if g.iter().all(Option::is_some) && projected_gradient(&u, &known) <= 1e-6 * mach.abs() {
                status = "optimal";
                break;
            }
            growth_active = false;
            voltage_active = false;
            let mut moved = false;
            // One cycle: each parameter along its projected gradient, in the order of |g_i|
            // (a parameter without a derivative there last, tried both ways).
            let mut order: Vec<usize> = (0..g.len()).collect();
            order.sort_by(|&a, &b| known[b].abs().total_cmp(&known[a].abs()));
            for i in order {
                let u = to_u(&at.values);
                let mach = at.mach.unwrap_or(f64::NAN);
                let gi = at.gradient[i].map(|g| g * scale[i]);
                let signs: Vec<f64> = match gi {
                    Some(g) if g == 0.0 || (u[i] <= 0.0 && g < 0.0) || (u[i] >= 1.0 && g > 0.0) => continue,
                    Some(g) => vec![g.signum()],
                    None => vec![1.0, -1.0],
                };
                let mut accepted = None;
                for sign in signs {
                    let mut du = trust[i];
                    for _ in 0..HALVINGS {
                        let mut trial = u.clone();
                        trial[i] = (u[i] + du * sign).clamp(0.0, 1.0);
                        let step = (trial[i] - u[i]).abs();
                        if step < MIN_STEP {
                            break;
                        }
                        let p = eval(&to_x(&trial), false, &mut notes)?;
                        // Armijo on the slope where there is one; a strict rise without.
                        let needed = gi.map_or(SIMPLE_RISE * mach.abs(), |g| ARMIJO * g.abs() * step);
                        match p.mach {
                            Some(m) if p.feasible && m >= mach + needed => {
                                accepted = Some((p, step));
                                break;
                            }
                            _ => {
                                growth_active |= p.mach.is_some() && !p.stable;
                                voltage_active |= p.mach.is_some() && p.stable && !p.feasible;
                                du *= 0.5;
                            }
                        }
                    }
                    if accepted.is_some() {
                        break;
                    }
                }
                match accepted {
                    Some((p, step)) => {
                        trust[i] = if step >= 0.99 * trust[i] { (2.0 * trust[i]).min(1.0) } else { step };
                        at = eval(&p.values, true, &mut notes)?;
                        iterations.push(DesignIterate {
                            critical_mach: at.mach.unwrap_or(f64::NAN),
                            values: at.values.clone(),
                            step,
                        });
                        moved |= step >= CONVERGED_STEP;
                    }
                    None => trust[i] = MIN_STEP.max(0.5 * trust[i]),
                }
            }
            if !moved {
                status = "optimal";
                break;
            }
        }
    }
    let u = to_u(&at.values);
    let variables = free
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let g = at.gradient.get(i).copied().flatten();
            let active = if u[i] <= 1e-9 && g.is_some_and(|g| g < 0.0) {
                Some("lower".to_string())
            } else if u[i] >= 1.0 - 1e-9 && g.is_some_and(|g| g > 0.0) {
                Some("upper".to_string())
            } else {
                None
            };
            DesignVariable {
                key: f.key.clone(),
                lower: f.lower,
                upper: f.upper,
                start: start[i],
                value: at.values[i],
                gradient: g,
                active,
            }
        })
        .collect();
    let mut case = at.config.clone();
    case.design = None;
    let (check, check_extrapolated, check_voltage, check_feasible) = if at.feasible {
        let m = case.validate()?;
        let (fine, r, conv) = grown_to_target_with(&m, &Fresh)?;
        let check_voltage = match volts {
            Some(v) => Some(peak_voltage(&fine.system()?, v.mach, v.duration)?),
            None => None,
        };
        let ok = r.status == FlutterStatus::Flutter
            && r.spillover.as_ref().is_none_or(|s| meets(s, limit))
            && volts.is_none_or(|v| check_voltage.is_some_and(|p| p <= v.limit * (1.0 + VOLTAGE_ROUNDING)));
        (Some(r), conv.extrapolation.map(|e| e.limit), check_voltage, Some(ok))
    } else {
        (None, None, None, None)
    };
    notes.sort();
    notes.dedup();
    Ok(DesignReport {
        status: status.to_string(),
        start_mach,
        critical_mach: at.mach,
        free: variables,
        growth_rate: GrowthConstraint { value: at.growth, limit, active: growth_active && status == "optimal" },
        voltage: volts.map(|v| VoltageConstraint {
            value: at.voltage.unwrap_or(f64::NAN),
            limit: v.limit,
            mach: v.mach,
            duration: v.duration,
            active: voltage_active && status == "optimal",
        }),
        iterations,
        evaluations,
        check,
        check_extrapolated,
        check_voltage,
        check_feasible,
        case,
        notes,
    })
}

/// Whether the closed loop without flow `s` meets the growth limit: its
/// growth rate is at most `limit`, or, for a limit of 0 or above, the loop
/// is stable by the spillover check (a growth rate within the flutter
/// search's threshold or the eigenvalues' accuracy is rounding).
fn meets(s: &Spillover, limit: f64) -> bool {
    s.max_growth_rate <= limit || (limit >= 0.0 && s.stable)
}

/// The largest |component| of the gradient `g` projected on the box at `u`
/// (components pointing out of an active bound dropped).
fn projected_gradient(u: &[f64], g: &[f64]) -> f64 {
    u.iter()
        .zip(g)
        .map(|(&u, &g)| if (u <= 0.0 && g < 0.0) || (u >= 1.0 && g > 0.0) { 0.0 } else { g.abs() })
        .fold(0.0, f64::max)
}

/// The case with the free parameters at `values`, its Ma_c, gradient and
/// feasibility. A design that validation refuses (overlapping patches, a
/// patch off the plate) is infeasible, not an error.
fn evaluate(
    cfg: &Config,
    free: &[Free],
    values: &[f64],
    limit: f64,
    volts: Option<VoltageLimit>,
    with_gradient: bool,
    notes: &mut Vec<String>,
) -> Result<Point> {
    let mut c = cfg.clone();
    for (f, &v) in free.iter().zip(values) {
        set(&mut c, f, v);
    }
    let refused = |c: Config| Point {
        config: c,
        values: values.to_vec(),
        mach: None,
        gradient: vec![Some(0.0); free.len()],
        growth: f64::INFINITY,
        voltage: None,
        stable: false,
        feasible: false,
    };
    let Ok(model) = c.validate() else { return Ok(refused(c)) };
    let sys = model.system()?;
    let r = sys.critical_mach()?;
    let growth = r.spillover.as_ref().map_or(f64::NEG_INFINITY, |s| s.max_growth_rate);
    if r.status != FlutterStatus::Flutter {
        return Ok(Point { growth, ..refused(c) });
    }
    let stable = r.spillover.as_ref().is_none_or(|s| meets(s, limit));
    // The disturbance's peak voltage, on a loop stable without flow.
    let voltage = match volts {
        Some(v) if stable => Some(peak_voltage(&sys, v.mach, v.duration)?),
        _ => None,
    };
    let feasible = stable && volts.is_none_or(|v| voltage.is_some_and(|p| p <= v.held * (1.0 + VOLTAGE_ROUNDING)));
    let gradient = if feasible && with_gradient {
        // On the system's own matrices: no second assembly.
        let sens = flutter_sensitivities_on(&model, sys.assembled_arc(), &r)?;
        let s = sens.values;
        notes.extend(sens.notes);
        free.iter()
            .map(|f| {
                let keys = sensitivity_keys(cfg, f);
                let g = keys.iter().map(|k| s.get(k).copied().flatten()).sum::<Option<f64>>();
                if g.is_none() {
                    notes.push(format!(
                        "{}: its derivative was not available at some iterate (there it was searched both ways)",
                        f.key
                    ));
                }
                g
            })
            .collect()
    } else {
        vec![Some(0.0); free.len()]
    };
    Ok(Point { config: c, values: values.to_vec(), mach: r.critical_mach, gradient, growth, voltage, stable, feasible })
}

/// The largest peak |V_k(t)| over the patches of the response from the
/// default initial state at `mach` over `duration` (2001 samples): the
/// disturbance of the voltage limit.
pub(crate) fn peak_voltage(sys: &crate::AeroelasticSystem, mach: f64, duration: f64) -> Result<f64> {
    let spec = ResponseSpec { coordinates: false, ..ResponseSpec::new(mach, duration, 2001) };
    let r = sys.response(&spec)?;
    Ok(r.peak_voltage.into_iter().chain(r.peak_voltages.into_iter().flatten()).fold(0.0, f64::max))
}

/// The sensitivity keys whose sum is dMa_c/dp of `f`.
fn sensitivity_keys(cfg: &Config, f: &Free) -> Vec<String> {
    let one = matches!(cfg.patch, Some(Patches::One(_)));
    let prefix = if one { "patch".to_string() } else { format!("patch.{}", f.patch + 1) };
    let axis = |a: usize| if a == 0 { "x" } else { "y" };
    match f.kind {
        Kind::Gain(_) => vec![f.key.clone()],
        Kind::Edge(a, i) => vec![format!("{prefix}.{}[{i}]", axis(a))],
        Kind::Centre(a) => (0..2).map(|i| format!("{prefix}.{}[{i}]", axis(a))).collect(),
    }
}

/// Patch `k` of the case (`parse` refuses a patch key the case lacks).
fn patch(cfg: &Config, k: usize) -> Option<&PatchConfig> {
    match cfg.patch.as_ref()? {
        Patches::One(p) => Some(p),
        Patches::Many(ps) => ps.get(k),
    }
}

fn patch_mut(cfg: &mut Config, k: usize) -> Option<&mut PatchConfig> {
    match cfg.patch.as_mut()? {
        Patches::One(p) => Some(p),
        Patches::Many(ps) => ps.get_mut(k),
    }
}

fn side(p: &PatchConfig, axis: usize) -> [f64; 2] {
    if axis == 0 {
        p.x
    } else {
        p.y
    }
}

/// The value of `f` in `cfg`.
fn value(cfg: &Config, f: &Free) -> f64 {
    match f.kind {
        Kind::Gain(g) => match (&cfg.patch, &cfg.control) {
            (Some(Patches::One(_)), Some(c)) => [c.kd, c.kv, c.ka][g],
            _ => patch(cfg, f.patch).map_or(f64::NAN, |p| [p.kd, p.kv, p.ka][g].unwrap_or(0.0)),
        },
        Kind::Edge(a, i) => patch(cfg, f.patch).map_or(f64::NAN, |p| side(p, a)[i]),
        Kind::Centre(a) => patch(cfg, f.patch).map_or(f64::NAN, |p| {
            let s = side(p, a);
            0.5 * (s[0] + s[1])
        }),
    }
}

/// `cfg` with `f` set to `v`.
fn set(cfg: &mut Config, f: &Free, v: f64) {
    if let Kind::Gain(g) = f.kind {
        if let (Some(Patches::One(_)), Some(c)) = (&cfg.patch, cfg.control.as_mut()) {
            *[&mut c.kd, &mut c.kv, &mut c.ka][g] = v;
            return;
        }
        if let Some(p) = patch_mut(cfg, f.patch) {
            *[&mut p.kd, &mut p.kv, &mut p.ka][g] = Some(v);
        }
        return;
    }
    let Some(p) = patch_mut(cfg, f.patch) else { return };
    let s = match f.kind {
        Kind::Edge(0, _) | Kind::Centre(0) => &mut p.x,
        _ => &mut p.y,
    };
    match f.kind {
        Kind::Edge(_, i) => s[i] = v,
        Kind::Centre(_) => {
            let half = 0.5 * (s[1] - s[0]);
            *s = [v - half, v + half];
        }
        Kind::Gain(_) => {}
    }
}

/// The free parameters of `spec` in `cfg`, each checked: the key exists,
/// its bounds are ordered and finite, and keep the patch on the plate.
fn parse(cfg: &Config, spec: &DesignConfig) -> Result<Vec<Free>> {
    let count = match &cfg.patch {
        Some(Patches::One(_)) => 1,
        Some(Patches::Many(ps)) => ps.len(),
        None => 0,
    };
    let plate = [cfg.plate.length, cfg.plate.width];
    let mut out = Vec::new();
    for (key, &Bounds([lower, upper])) in &spec.free {
        let name = format!("design.free.{key}");
        let unknown = || {
            let why = match (count, &cfg.control) {
                (0, _) => "the case has no patch ([patch] or [[patch]]), so it has no design parameters".to_string(),
                (1, None) if key.starts_with("control.") => {
                    "the case has no [control] table: give one (its gains may be 0) to design them".to_string()
                }
                _ => "not a design parameter of this case: the free keys are a patch's gains (control.kd, \
                      control.kv, control.ka; patch.N.kd, ...), its edges (patch.x[0], patch.N.y[1], ...) or its \
                      position (patch.x, patch.N.y)"
                    .to_string(),
            };
            Error::invalid(&name, format!("[{lower}, {upper}]"), why)
        };
        let (patch_index, rest): (usize, &str) = match (count, key.split_once('.')) {
            (1, Some(("control", g))) if cfg.control.is_some() => (0, g),
            (1, Some(("patch", r))) => (0, r),
            (n, Some(("patch", r))) if n > 1 => match r.split_once('.') {
                Some((num, rest)) => match num.parse::<usize>() {
                    Ok(k) if (1..=n).contains(&k) => (k - 1, rest),
                    _ => return Err(unknown()),
                },
                None => return Err(unknown()),
            },
            _ => return Err(unknown()),
        };
        let gain_key = key.starts_with("control.") || (count > 1 && !rest.starts_with(['x', 'y']));
        let kind = match rest {
            "kd" if gain_key => Kind::Gain(0),
            "kv" if gain_key => Kind::Gain(1),
            "ka" if gain_key => Kind::Gain(2),
            "x" if !key.starts_with("control.") => Kind::Centre(0),
            "y" if !key.starts_with("control.") => Kind::Centre(1),
            "x[0]" | "x[1]" | "y[0]" | "y[1]" if !key.starts_with("control.") => {
                Kind::Edge(usize::from(rest.starts_with('y')), usize::from(rest.ends_with("1]")))
            }
            _ => return Err(unknown()),
        };
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(Error::invalid(
                &name,
                format!("[{lower}, {upper}]"),
                "the bounds must be finite with lower < upper",
            ));
        }
        let f = Free { key: key.clone(), patch: patch_index, kind, lower, upper };
        // A patch pushed off the plate, or turned inside out, at a bound.
        if let Kind::Edge(a, _) | Kind::Centre(a) = kind {
            for v in [lower, upper] {
                let mut c = cfg.clone();
                set(&mut c, &f, v);
                let s = patch(&c, patch_index).map_or([f64::NAN; 2], |p| side(p, a));
                if !(s[0] >= 0.0 && s[1] <= plate[a] && s[0] < s[1]) || s[0] < 0.0 || s[1] > plate[a] || s[0] >= s[1] {
                    return Err(Error::invalid(
                        &name,
                        format!("[{lower}, {upper}]"),
                        format!(
                            "at {v} the patch spans [{}, {}] along {}, off the plate [0, {}] or empty",
                            s[0],
                            s[1],
                            if a == 0 { "x" } else { "y" },
                            plate[a]
                        ),
                    ));
                }
            }
        }
        out.push(f);
    }
    Ok(out)
}
