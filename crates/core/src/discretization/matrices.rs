//! The Mach-independent matrices of a discretization (MODEL.md section 6):
//! what every stage from the structural modes up consumes, whichever basis
//! produced them.

use faer::Mat;

/// The matrices of (M + Mp) r_tt + mu Ad r_t + (K + Kp + zeta Ax) r = F q
/// in a discretization's generalised coordinates r, with what the
/// analyses need to know of those coordinates: a (p, q) label each, which
/// of them are transverse-displacement (w) amplitudes, and the row that
/// evaluates w(x, y).
#[derive(Debug, Clone)]
pub struct Matrices {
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
    /// The sensor row W(x0, y0) (zero without control).
    pub w0: Vec<f64>,
    /// Uniform-pressure load vector F_p = int_A W_p dA.
    pub f: Vec<f64>,
    /// The (p, q) half-wave label of each generalised coordinate.
    pub labels: Vec<(usize, usize)>,
    /// Whether each generalised coordinate is a transverse-displacement (w)
    /// amplitude; a theory with rotations (Mindlin) marks those false.
    pub is_w: Vec<bool>,
}

impl Matrices {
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
