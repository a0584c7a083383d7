//! Spectra of an assembled system: the natural frequencies of the
//! structure and the complex eigenvalues lambda = eta + i omega of the
//! 2N-state aeroelastic system (MODEL.md section 6).

use crate::error::Result;
use crate::linalg::eigen::real_eigen;
use crate::system::aeroelastic::AeroelasticSystem;
use faer::{c64, Mat};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One natural mode of the structure (serialized with the keys of
/// `aeroplate frequencies --format json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NaturalMode {
    /// Dominant sine half-wave numbers (p along x, q along y).
    pub p: usize,
    /// See `p`.
    pub q: usize,
    /// Circular frequency omega (rad/s).
    pub omega: f64,
    /// omega / 2 pi (Hz).
    pub frequency_hz: f64,
    /// omega h sqrt(rho_M / E_M).
    pub omega_bar: f64,
}

/// Eigenvalues at one Mach number with their state eigenvectors.
#[derive(Debug, Clone)]
pub struct Spectrum {
    /// Mach number.
    pub mach: f64,
    /// lambda = eta + i omega (1/s), all 2N of them (conjugate pairs).
    pub values: Vec<c64>,
    /// State eigenvectors (columns, scaled coordinates), when asked for.
    pub vectors: Option<Mat<c64>>,
}

impl AeroelasticSystem {
    /// Natural modes of the structure (plate + patch; no flow, no control),
    /// ascending in frequency, each with its dominant (p, q) and omega_bar.
    pub fn natural_modes(&self) -> Vec<NaturalMode> {
        self.modes()
            .omega
            .iter()
            .zip(&self.modes().labels)
            .map(|(&w, &(p, q))| NaturalMode {
                p,
                q,
                omega: w,
                frequency_hz: w / (2.0 * PI),
                omega_bar: self.model().omega_bar(w),
            })
            .collect()
    }

    /// The 2N complex eigenvalues lambda (1/s) at `mach` (2N + n_c with an
    /// LQG compensator: the closed loop's, [`Self::closed_loop_matrix`]), sorted by
    /// imaginary part then real part.
    pub fn eigenvalues(&self, mach: f64) -> Result<Vec<c64>> {
        Self::check_mach(mach)?;
        let (mut v, _) = real_eigen(self.closed_loop_matrix(mach).as_ref(), false)?;
        let s = self.time_scale();
        v.iter_mut().for_each(|z| *z *= s);
        v.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
        Ok(v)
    }

    /// Eigenvalues and state eigenvectors at `mach`, in the solver's order.
    pub fn spectrum(&self, mach: f64, vectors: bool) -> Result<Spectrum> {
        Self::check_mach(mach)?;
        let (mut values, vectors) = real_eigen(self.closed_loop_matrix(mach).as_ref(), vectors)?;
        let s = self.time_scale();
        values.iter_mut().for_each(|z| *z *= s);
        Ok(Spectrum { mach, values, vectors })
    }

    /// Largest real part max Re(lambda) (1/s) at `mach`: negative when stable.
    pub fn max_real_part(&self, mach: f64) -> Result<f64> {
        Self::check_mach(mach)?;
        let (v, _) = real_eigen(self.closed_loop_matrix(mach).as_ref(), false)?;
        Ok(v.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max) * self.time_scale())
    }
}
