//! First-order piston theory: Delta p = -(zeta dw/dx + mu dw/dt)
//! (MODEL.md section 4).

use crate::error::{Error, Result};
use crate::model::flow::Flow;

/// Highest Mach number any analysis accepts. First-order piston theory is a
/// high-Mach approximation with no upper validity bound of its own; the cap
/// keeps zeta ~ Ma (and the state matrix's norm) within what the
/// eigen-solvers' tolerances were checked on.
pub const MAX_MACH: f64 = 1000.0;

/// The one Mach rule of every analysis (search range, sweep, eigenvalues,
/// tracking, response): `mach` must be finite, supersonic (Ma > 1: piston
/// theory's zeta = rho U^2 / sqrt(Ma^2 - 1) is not real below) and at most
/// [`MAX_MACH`]. The error names `key` and the value.
pub fn check_mach(key: &str, mach: f64) -> Result<f64> {
    if !mach.is_finite() || mach <= 1.0 || mach > MAX_MACH {
        return Err(Error::invalid(
            key,
            mach,
            format!("piston theory needs a finite supersonic Mach number: Mach > 1 and at most {MAX_MACH}"),
        ));
    }
    Ok(mach)
}

/// Piston-theory coefficients at one Mach number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piston {
    /// Mach number Ma.
    pub mach: f64,
    /// Flow speed U = Ma c_air (m/s).
    pub speed: f64,
    /// Aerodynamic stiffness coefficient zeta = rho U^2 / sqrt(Ma^2 - 1) (Pa).
    pub zeta: f64,
    /// Aerodynamic damping coefficient mu = rho U (Ma^2 - 2) / (Ma^2 - 1)^(3/2)
    /// (Pa s/m); zero when the flow's damping is switched off.
    pub mu: f64,
}

impl Piston {
    /// Coefficients at Mach `mach` (> 1) in the air `flow`.
    pub fn new(flow: &Flow, mach: f64) -> Self {
        let speed = mach * flow.speed_of_sound;
        let beta2 = mach * mach - 1.0;
        let zeta = flow.air_density * speed * speed / beta2.sqrt();
        let mu = if flow.aerodynamic_damping {
            flow.air_density * speed * (mach * mach - 2.0) / beta2.powf(1.5)
        } else {
            0.0
        };
        Piston { mach, speed, zeta, mu }
    }

    /// The Mach number at which zeta equals `zeta` (inverse of the map
    /// Ma -> rho c^2 Ma^2 / sqrt(Ma^2 - 1), on its increasing branch Ma > sqrt 2).
    pub fn mach_for_zeta(flow: &Flow, zeta: f64) -> f64 {
        // zeta / (rho c^2) = M^2 / sqrt(M^2 - 1); with s = M^2 - 1: (s + 1)^2 = k^2 s.
        let k = zeta / (flow.air_density * flow.speed_of_sound * flow.speed_of_sound);
        let k2 = k * k;
        let s = ((k2 - 2.0) + (k2 * k2 - 4.0 * k2).max(0.0).sqrt()) / 2.0;
        (s + 1.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_by_hand() {
        let f = Flow { air_density: 1.2, speed_of_sound: 300.0, aerodynamic_damping: true };
        let p = Piston::new(&f, 2.0);
        assert!((p.zeta - 1.2 * 600.0 * 600.0 / 3f64.sqrt()).abs() < 1e-9);
        assert!((p.mu - 1.2 * 600.0 * 2.0 / 3f64.powf(1.5)).abs() < 1e-12);
        // mu changes sign at sqrt 2.
        assert!(Piston::new(&f, 1.4).mu < 0.0 && Piston::new(&f, 1.42).mu > 0.0);
        let z = Piston::new(&f, 3.3).zeta;
        assert!((Piston::mach_for_zeta(&f, z) - 3.3).abs() < 1e-12);
    }
}
