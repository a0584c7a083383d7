//! The checks of one input value: finite, positive, inside its physical
//! range, a Poisson ratio, an interval on the plate. Each fails with the
//! key, the value and the reason; the rules on a whole case
//! ([`crate::Config::validate`]) and on its parts are built from them.

use crate::error::{num, Error, Result};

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
    ("control.lqg.state_weight", 1e-30, 1e30),
    ("control.lqg.control_weight", 1e-30, 1e30),
    ("control.lqg.process_noise", 1e-30, 1e30),
    ("control.lqg.sensor_noise", 1e-30, 1e30),
    ("patch.c11", 1e3, 1e13),
    ("patch.c12", 1e3, 1e13),
    ("patch.c66", 1e3, 1e13),
    ("patch.density", 1e-3, 1e5),
    ("patch.e31", 0.0, 1e4),
    ("control.kd", 0.0, 1e12),
    ("control.kv", 0.0, 1e9),
    ("control.ka", 0.0, 1e6),
    ("control.kd_matrix", 0.0, 1e12),
    ("control.kv_matrix", 0.0, 1e9),
    ("control.ka_matrix", 0.0, 1e6),
    ("patch.kd", 0.0, 1e12),
    ("patch.kv", 0.0, 1e9),
    ("patch.ka", 0.0, 1e6),
    ("flow.air_density", 1e-9, 1e4),
    ("flow.speed_of_sound", 1e-1, 1e5),
    ("load.nx", 1e-6, 1e12),
    ("load.ny", 1e-6, 1e12),
    ("load.nxy", 1e-6, 1e12),
    ("load.delta_t", 1e-6, 1e4),
];

fn physical_range(key: &str, v: f64) -> Result<f64> {
    // An entry's key `patch.2.c11` has the range of `patch.c11`.
    let table_key: String = key.split('.').filter(|s| s.parse::<usize>().is_err()).collect::<Vec<_>>().join(".");
    let Some(&(_, lo, hi)) = PHYSICAL_RANGE.iter().find(|(k, ..)| *k == table_key) else { return Ok(v) };
    if v != 0.0 && (v.abs() < lo || v.abs() > hi) {
        let range = if lo == 0.0 { format!("|value| <= {hi:e}") } else { format!("|value| in [{lo:e}, {hi:e}]") };
        // A load below its bound is zero to the model's precision: give 0.
        let range = if key.starts_with("load.") { format!("{range}, or 0") } else { range };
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

pub(crate) fn interval(key: &str, v: [f64; 2], lo: f64, hi: f64, what: &str) -> Result<[f64; 2]> {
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
