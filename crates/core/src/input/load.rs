//! The in-plane load against the plate's bending stiffness: a `[load]`
//! whose resultants are many orders above the plate's buckling scale is
//! refused before assembly, naming its key.
//!
//! The prestressed stiffness K = K_e + Kg holds the elastic K_e beside the
//! geometric Kg (MODEL.md section 11). On the lowest modes their ratio is
//! about |N| / N_ref, with N_ref = pi^2 sqrt(D11 D22) / l^2 and l the
//! shorter side of the plate (a simply supported square plate buckles at
//! Nx = -4 N_ref). Past [`MAX_LOAD_RATIO`] rounding in K leaves little of
//! K_e (the buckling path recovers it as K - Kg), and the numbers would
//! be a solver's failure rather than an answer; no panel carries such a
//! load (it has buckled, or its tension makes it a membrane) anyway.

use crate::error::{approx, num, Error, Result};
use crate::model::laminate::Laminate;
use crate::model::prestress::Prestress;

/// Largest accepted |N| / N_ref of a resultant of the load (module docs):
/// at 1e6 the rounding of K = K_e + Kg costs K_e about 1e-10 of its size,
/// well inside the buckling pair's residual limit of 1e-8.
pub const MAX_LOAD_RATIO: f64 = 1e6;

/// N_ref = pi^2 sqrt(D11 D22) / l^2 (N/m) of a plate `a` x `b` (m) with
/// the bending stiffness of `laminate`, l = min(a, b): the scale of its
/// buckling loads.
pub fn reference_load(laminate: &Laminate, a: f64, b: f64) -> f64 {
    let d = (laminate.d[(0, 0)] * laminate.d[(1, 1)]).sqrt();
    let l = a.min(b);
    std::f64::consts::PI.powi(2) * d / (l * l)
}

/// Refuse a load whose resultants exceed [`MAX_LOAD_RATIO`] times the
/// plate's [`reference_load`]: each of the `[load]` resultants `mechanical`
/// (`load.nx`, `load.ny`, `load.nxy`), then the thermal part `thermal`
/// (`load.delta_t`, whose value is `delta_t`).
pub fn check_load_scale(
    laminate: &Laminate,
    (a, b): (f64, f64),
    mechanical: &Prestress,
    thermal: &Prestress,
    delta_t: f64,
) -> Result<()> {
    let n_ref = reference_load(laminate, a, b);
    if !(n_ref.is_finite() && n_ref > 0.0) {
        return Ok(());
    }
    let limit = MAX_LOAD_RATIO * n_ref;
    let why = |n: f64| {
        format!(
            "is {} times the plate's buckling scale N_ref = pi^2 sqrt(D11 D22) / min(length, width)^2 = {} N/m; \
             at most {} N_ref ({} N/m) is accepted (past it rounding in K_e + Kg leaves too little of the plate's \
             own stiffness)",
            approx(n.abs() / n_ref),
            approx(n_ref),
            num(MAX_LOAD_RATIO),
            approx(limit)
        )
    };
    let m = mechanical;
    for (key, n) in [("load.nx", m.nx), ("load.ny", m.ny), ("load.nxy", m.nxy)] {
        if n.abs() > limit {
            return Err(Error::invalid(key, n, why(n)));
        }
    }
    let t = thermal;
    if let Some(n) = [t.nx, t.ny, t.nxy].into_iter().find(|n| n.abs() > limit) {
        return Err(Error::invalid("load.delta_t", delta_t, format!("gives a thermal resultant that {}", why(n))));
    }
    Ok(())
}
