//! The state of a time response at t = 0: given coordinates, one mode from
//! rest, the static deflection under a pressure, or an impulse; and the
//! modal load vector both the initial state and the load enter through.

use crate::error::{Error, Result};
use crate::input::checks::finite;
use crate::system::aeroelastic::AeroelasticSystem;
use faer::prelude::*;
use faer::{Col, Mat};

/// Default initial modal displacement of r_(1,1) (m), from rest.
pub const DEFAULT_AMPLITUDE: f64 = 1e-3;

/// The state at t = 0.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialState {
    /// Generalised coordinates r(0) and velocities r_t(0) in the sine basis
    /// (one entry per coordinate of [`crate::Matrices`], in its order).
    Coordinates {
        /// r(0) (m).
        displacement: Vec<f64>,
        /// r_t(0) (m/s).
        velocity: Vec<f64>,
    },
    /// From rest, with the sine coordinate r_(p,q) = `amplitude` and every
    /// other coordinate zero. The default: (1, 1) and 1 mm.
    Mode {
        /// Half-waves along x (1-based).
        p: usize,
        /// Half-waves along y (1-based).
        q: usize,
        /// r_(p,q)(0) (m).
        amplitude: f64,
    },
    /// From rest, in the static deflection under a uniform pressure P (Pa)
    /// with the flow acting at the analysis Mach number:
    /// (K + Kp + zeta Ax) r = F P (zeta = 0 in vacuo); the pressure is
    /// released at t = 0 (add a step load to keep it).
    StaticPressure {
        /// P (Pa).
        pressure: f64,
    },
    /// From r = 0, with the velocity an impulse I of uniform pressure gives:
    /// (M + Mp) r_t(0) = F I.
    Impulse {
        /// I = int P dt (Pa s).
        impulse: f64,
    },
}

impl Default for InitialState {
    fn default() -> Self {
        InitialState::Mode { p: 1, q: 1, amplitude: DEFAULT_AMPLITUDE }
    }
}

impl AeroelasticSystem {
    /// Modal load vector (I + Phi^T Mp Phi)^-1 Phi^T F: q_tt per unit uniform pressure.
    pub(crate) fn modal_load(&self) -> Col<f64> {
        let n = self.dof();
        let phi = &self.modes().phi;
        let mut mt = self.assembled().project(crate::discretization::matrices::Operator::Mp, phi);
        for i in 0..n {
            mt[(i, i)] += 1.0;
        }
        let f = Col::from_fn(self.assembled().dof(), |i| self.assembled().f[i]);
        mt.partial_piv_lu().solve(phi.transpose() * f)
    }

    /// Scaled initial state y0 = [Omega q0; q_t0].
    pub(crate) fn initial_state(&self, init: &InitialState, zeta: f64, gf: &Col<f64>) -> Result<Col<f64>> {
        let n = self.dof();
        let nb = self.assembled().dof();
        let w = &self.modes().omega;
        let project = |r: &[f64]| -> Col<f64> {
            let mr = self.assembled().mass_times(r);
            self.modes().phi.transpose() * Col::from_fn(nb, |i| mr[i])
        };
        let from = |q: Col<f64>, qt: Col<f64>| Col::from_fn(2 * n, |i| if i < n { w[i] * q[i] } else { qt[i - n] });
        match init {
            InitialState::Coordinates { displacement, velocity } => {
                for (key, v) in [("initial.displacement", displacement), ("initial.velocity", velocity)] {
                    if v.len() != nb {
                        return Err(Error::invalid(
                            key,
                            format!("{} values", v.len()),
                            format!("needs one value per generalised coordinate, {nb}"),
                        ));
                    }
                    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                        return Err(Error::invalid(key, x, "must hold finite numbers"));
                    }
                }
                Ok(from(project(displacement), project(velocity)))
            }
            InitialState::Mode { p, q, amplitude } => {
                finite("initial.amplitude", *amplitude)?;
                if !self.assembled().mode_labels.coordinates_are_modes() {
                    // A basis whose coordinates are not modes: the structural
                    // mode labelled (p, q), mass-normalised, times the amplitude.
                    let Some(k) = self.modes().labels.iter().position(|&l| l == (*p, *q)) else {
                        return Err(Error::invalid(
                            "initial.mode",
                            format!("({p}, {q})"),
                            "no retained structural mode has these half-wave counts",
                        ));
                    };
                    let qv = Col::from_fn(n, |i| if i == k { *amplitude } else { 0.0 });
                    return Ok(from(qv, Col::zeros(n)));
                }
                let Some(idx) = self.assembled().w_coordinate(*p, *q) else {
                    let (mx, my) = self.model().discretization().size();
                    return Err(Error::invalid(
                        "initial.mode",
                        format!("({p}, {q})"),
                        format!("is not in the sine basis (1..={mx} along x, 1..={my} along y)"),
                    ));
                };
                let mut r = vec![0.0; nb];
                r[idx] = *amplitude;
                Ok(from(project(&r), Col::zeros(n)))
            }
            InitialState::StaticPressure { pressure } => {
                finite("initial.pressure", *pressure)?;
                let (gk, ga, _) = self.reduced();
                let stiff = Mat::from_fn(n, n, |i, j| gk[(i, j)] + zeta * ga[(i, j)]);
                let q = stiff.partial_piv_lu().solve(gf * *pressure);
                if q.iter().any(|v| !v.is_finite()) {
                    return Err(Error::Singular {
                        matrix: "static stiffness K + Kp + zeta Ax (divergence)".into(),
                        mach: None,
                    });
                }
                Ok(from(q, Col::zeros(n)))
            }
            InitialState::Impulse { impulse } => {
                finite("initial.impulse", *impulse)?;
                Ok(from(Col::zeros(n), gf * *impulse))
            }
        }
    }
}
