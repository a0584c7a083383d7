//! The Mach-independent matrices of a discretization (MODEL.md section 6):
//! what every stage from the structural modes up consumes, whichever basis
//! produced them.

use crate::discretization::spline::basis::dense;
use crate::discretization::spline::lanczos::spmv;
use crate::discretization::spline::SplineMatrices;
use crate::model::control::{active_damping, active_mass, active_stiffness, Control};
use faer::sparse::SparseColMat;
use faer::Mat;
use std::sync::Arc;

/// The matrices of (M + Mp) r_tt + (mu Ad + Cp) r_t + (K + Kp + zeta Ax) r = F q
/// in a discretization's generalised coordinates r, with what the
/// analyses need to know of those coordinates: a (p, q) label each, which
/// of them are transverse-displacement (w) amplitudes, and the row that
/// evaluates w(x, y).
#[derive(Debug, Clone)]
pub struct Matrices {
    /// Structural mass M = I0 int_A W W^T dA + patch mass.
    pub m: Mat<f64>,
    /// Structural stiffness K = plate bending + patch bending, plus the
    /// geometric stiffness [`Matrices::kg`] of the prestress when there is
    /// one (MODEL.md section 11): the prestressed stiffness every analysis
    /// uses; the elastic part is K - Kg.
    pub k: Mat<f64>,
    /// Geometric stiffness Kg = int [Nx W_x W_x^T + Ny W_y W_y^T +
    /// Nxy (W_x W_y^T + W_y W_x^T)] dA of the whole prestress at load
    /// factor 1 (MODEL.md section 11); `None` without prestress (then
    /// nothing was added to K). On a sparse discretization above its dense
    /// limit it is in [`SplineMatrices::kg`] only (this is then `None`).
    pub kg: Option<Mat<f64>>,
    /// Active mass Mp = -sum Ka_kj K2_k s_j^T (zero without control;
    /// MODEL.md section 13).
    pub mp: Mat<f64>,
    /// Active stiffness Kp = sum Kd_kj K2_k s_j^T (zero without control).
    pub kp: Mat<f64>,
    /// Active damping Cp = sum Kv_kj K2_k s_j^T, when a velocity gain is
    /// nonzero.
    pub cp: Option<Mat<f64>>,
    /// Aerodynamic stiffness shape of the flow direction L (MODEL.md
    /// sections 4 and 12): cos L Ax + sin L Ay, Ax_pq = int_A W_p dW_q/dx dA,
    /// Ay_pq = int_A W_p dW_q/dy dA (Ax itself for L = 0).
    pub ax: Mat<f64>,
    /// Aerodynamic damping shape Ad_pq = int_A W_p W_q dA.
    pub ad: Mat<f64>,
    /// The electromechanical coupling vector K2_k of each patch (the
    /// generalised force per volt), in the patches' order.
    pub k2: Vec<Vec<f64>>,
    /// The sensor row s_k of each patch (W(x_s, y_s) for a point sensor,
    /// K2_k for the patch's own strain; zero without control).
    pub sensors: Vec<Vec<f64>>,
    /// Uniform-pressure load vector F_p = int_A W_p dA.
    pub f: Vec<f64>,
    /// The label of each generalised coordinate: (p, q) half-wave numbers on
    /// the sine basis, (i, j) function indices (1-based) on the spline basis.
    pub labels: Vec<(usize, usize)>,
    /// Whether each generalised coordinate is a transverse-displacement (w)
    /// amplitude; a theory with rotations (Mindlin) marks those false.
    pub is_w: Vec<bool>,
    /// The sparse matrices of a discretization that provides its own
    /// structural modes and projections (the spline basis): the structural
    /// modes then come from shift-invert Lanczos on them and every
    /// projection Phi^T A Phi from sparse products; the dense fields above
    /// may then be empty (0 x 0) for a large basis. `None` for the dense
    /// path (the sine basis).
    pub sparse: Option<Arc<SplineMatrices>>,
}

/// Which matrix of [`Matrices`] to project.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operator {
    /// M.
    M,
    /// K.
    K,
    /// Mp.
    Mp,
    /// Kp.
    Kp,
    /// Ax.
    Ax,
    /// Ad.
    Ad,
    /// Cp (zero when absent).
    Cp,
}

/// Phi^T A Phi for a sparse A.
fn project_sparse(a: &SparseColMat<usize, f64>, phi: &Mat<f64>) -> Mat<f64> {
    let (n, k) = (phi.nrows(), phi.ncols());
    let mut ap = Mat::<f64>::zeros(n, k);
    let mut y = vec![0.0; n];
    let mut x = vec![0.0; n];
    for c in 0..k {
        for (r, v) in x.iter_mut().enumerate() {
            *v = phi[(r, c)];
        }
        spmv(a, &x, &mut y);
        for (r, v) in y.iter().enumerate() {
            ap[(r, c)] = *v;
        }
    }
    phi.transpose() * ap
}

impl Matrices {
    /// Whether the dense matrices are present (always on the dense path;
    /// up to [`crate::discretization::spline::basis::DENSE_LIMIT`]
    /// coordinates on the sparse one).
    pub fn has_dense(&self) -> bool {
        self.m.nrows() == self.dof()
    }

    /// Phi^T A Phi of the matrix `op`: a dense product, or sparse products
    /// when [`Matrices::sparse`] is present.
    pub fn project(&self, op: Operator, phi: &Mat<f64>) -> Mat<f64> {
        match &self.sparse {
            Some(s) => {
                let a = match op {
                    Operator::M => &s.m,
                    Operator::K => &s.k,
                    Operator::Mp => &s.mp,
                    Operator::Kp => &s.kp,
                    Operator::Ax => &s.ax,
                    Operator::Ad => &s.ad,
                    Operator::Cp => match &s.cp {
                        Some(c) => c,
                        None => return Mat::zeros(phi.ncols(), phi.ncols()),
                    },
                };
                project_sparse(a, phi)
            }
            None => {
                let a = match op {
                    Operator::M => &self.m,
                    Operator::K => &self.k,
                    Operator::Mp => &self.mp,
                    Operator::Kp => &self.kp,
                    Operator::Ax => &self.ax,
                    Operator::Ad => &self.ad,
                    Operator::Cp => match &self.cp {
                        Some(c) => c,
                        None => return Mat::zeros(phi.ncols(), phi.ncols()),
                    },
                };
                phi.transpose() * a * phi
            }
        }
    }

    /// These matrices with the active matrices Mp, Kp, Cp of the feedback
    /// law `c` (MODEL.md section 13) in place of the assembled ones, formed
    /// from the gain-free coupling vectors [`Matrices::k2`] and sensor rows
    /// [`Matrices::sensors`] as every discretization forms them at assembly
    /// (so to the bit what assembling the structure with `c` gives). The
    /// matrices must have been assembled with a law that has `c`'s sensors
    /// (its gains may differ): M, K, Kg, Ax, Ad, K2 and the sensor rows do
    /// not depend on the gains.
    pub fn with_gains(&self, c: &Control) -> Matrices {
        if let Some(s) = &self.sparse {
            let s = s.with_gains(c);
            let small = self.has_dense();
            let d = |a: &SparseColMat<usize, f64>| if small { dense(a) } else { Mat::zeros(0, 0) };
            return Matrices {
                mp: d(&s.mp),
                kp: d(&s.kp),
                cp: s.cp.as_ref().map(d),
                sparse: Some(Arc::new(s)),
                ..self.without_active()
            };
        }
        Matrices {
            mp: active_mass(c, &self.k2, &self.sensors),
            kp: active_stiffness(c, &self.k2, &self.sensors),
            cp: c.has_damping().then(|| active_damping(c, &self.k2, &self.sensors)),
            ..self.without_active()
        }
    }

    /// A copy without the active matrices (empty Mp, Kp, no Cp), to be
    /// filled by [`Matrices::with_gains`].
    fn without_active(&self) -> Matrices {
        Matrices {
            m: self.m.clone(),
            k: self.k.clone(),
            kg: self.kg.clone(),
            mp: Mat::zeros(0, 0),
            kp: Mat::zeros(0, 0),
            cp: None,
            ax: self.ax.clone(),
            ad: self.ad.clone(),
            k2: self.k2.clone(),
            sensors: self.sensors.clone(),
            f: self.f.clone(),
            labels: self.labels.clone(),
            is_w: self.is_w.clone(),
            sparse: self.sparse.clone(),
        }
    }

    /// M r.
    pub fn mass_times(&self, r: &[f64]) -> Vec<f64> {
        match &self.sparse {
            Some(s) => {
                let mut y = vec![0.0; r.len()];
                spmv(&s.m, r, &mut y);
                y
            }
            None => {
                let c = faer::Col::from_fn(r.len(), |i| r[i]);
                let y = &self.m * c;
                (0..r.len()).map(|i| y[i]).collect()
            }
        }
    }

    /// Number of generalised coordinates.
    pub fn dof(&self) -> usize {
        self.labels.len()
    }

    /// The row that maps generalised coordinates to w(x, y), from the
    /// values `w` of the w shape functions at the point
    /// ([`crate::discretization::Discretization::w_values`]): those values
    /// on w coordinates, zero on any others.
    pub fn w_row(&self, w: &[f64]) -> Vec<f64> {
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

    /// The generalised coordinate of the w shape function labelled (p, q), if any.
    pub fn w_coordinate(&self, p: usize, q: usize) -> Option<usize> {
        (0..self.dof()).find(|&i| self.is_w[i] && self.labels[i] == (p, q))
    }
}
