//! Assembly of the Mach-independent matrices in the sine basis
//! (MODEL.md sections 2-5): done once per model; a Mach number only scales
//! Ax by zeta and Ad by mu.

use crate::discretization::sine::basis::SineBasis;
use crate::discretization::sine::integrals::{bending, convection, gram, load};
use crate::input::config::Theory;
use crate::model::control::{active_mass, active_stiffness};
use crate::model::Model;
use faer::Mat;

/// The matrices of (M + Mp) r_tt + mu Ad r_t + (K + Kp + zeta Ax) r = F q,
/// in the sine basis (index n = (i - 1) my + (j - 1)).
#[derive(Debug, Clone)]
pub struct SineMatrices {
    /// The basis they are written in.
    pub basis: SineBasis,
    /// Structural mass M = I0 int_A W W^T dA + patch mass.
    pub m: Mat<f64>,
    /// Structural stiffness K = plate bending + patch bending.
    pub k: Mat<f64>,
    /// Active mass Mp = -Ka K2 W0^T (zero without control).
    pub mp: Mat<f64>,
    /// Active stiffness Kp = Kd K2 W0^T (zero without control).
    pub kp: Mat<f64>,
    /// Aerodynamic stiffness shape Ax_pq = int_A W_p dW_q/dx dA.
    pub ax: Mat<f64>,
    /// Aerodynamic damping shape Ad_pq = int_A W_p W_q dA.
    pub ad: Mat<f64>,
    /// Electromechanical coupling vector K2 (zero without a patch).
    pub k2: Vec<f64>,
    /// Mode values at the sensor, W(x0, y0) (zero without control).
    pub w0: Vec<f64>,
    /// Uniform-pressure load vector F_p = int_A W_p dA.
    pub f: Vec<f64>,
    /// The (p, q) half-wave label of each generalised coordinate.
    pub labels: Vec<(usize, usize)>,
    /// Whether each generalised coordinate is a transverse-displacement (w)
    /// amplitude; a theory with rotations (Mindlin) marks those false.
    pub is_w: Vec<bool>,
}

impl SineMatrices {
    /// Number of generalised coordinates.
    pub fn dof(&self) -> usize {
        self.labels.len()
    }

    /// The row that maps generalised coordinates to w(x, y): the sine modes'
    /// values at the point on w coordinates, zero on any others.
    pub fn w_row(&self, x: f64, y: f64) -> Vec<f64> {
        let w = self.basis.values_at(x, y);
        let mut out = vec![0.0; self.dof()];
        let mut k = 0;
        for (i, o) in out.iter_mut().enumerate() {
            if self.is_w[i] {
                *o = w[k];
                k += 1;
            }
        }
        out
    }

    /// Assemble every Mach-independent matrix of `model` in closed form, by
    /// the model's plate theory (Mindlin: [`crate::discretization::sine::mindlin::assemble`]).
    pub fn assemble(model: &Model) -> Self {
        if model.theory == Theory::Mindlin {
            return crate::discretization::sine::mindlin::assemble(model);
        }
        let basis = model.basis;
        let n = basis.len();
        let lam = &model.laminate;
        let d = &lam.d;
        let ad = gram(&basis, &model.plate);
        let mut m = &ad * lam.i0;
        let mut k = bending(&basis, &model.plate, d[(0, 0)], d[(0, 1)], d[(1, 1)], d[(2, 2)]);
        let mut k2 = vec![0.0; n];
        if let Some(p) = &model.patch {
            m += p.mass(&basis);
            k += p.stiffness(&basis, model.thickness);
            k2 = p.coupling(&basis, model.thickness);
        }
        let (mut mp, mut kp, mut w0) = (Mat::zeros(n, n), Mat::zeros(n, n), vec![0.0; n]);
        if let Some(c) = &model.control {
            w0 = basis.values_at(c.sensor[0], c.sensor[1]);
            mp = active_mass(c.ka, &k2, &w0);
            kp = active_stiffness(c.kd, &k2, &w0);
        }
        SineMatrices {
            labels: (0..n).map(|i| basis.label(i)).collect(),
            is_w: vec![true; n],
            basis,
            ax: convection(&basis, &model.plate),
            f: load(&basis, &model.plate),
            m,
            k,
            mp,
            kp,
            ad,
            k2,
            w0,
        }
    }
}
