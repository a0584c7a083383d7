//! The Mach-independent matrices of a discretization (MODEL.md section 6):
//! what every stage from the structural modes up consumes, whichever basis
//! produced them.

use crate::linalg::op::Op;
use crate::model::control::{active_op, Control};
use faer::{Mat, MatRef};
use std::fmt::Debug;
use std::sync::Arc;

/// How a discretization names its mode shapes: the (p, q) half-wave
/// numbers of each column of a set of shapes in its coordinates (the
/// structural modes, a buckling mode). Each discretization gives its own
/// rule through [`Matrices::mode_labels`]; [`DominantCoordinate`] is the
/// rule of a basis whose coordinates are themselves labelled modes.
pub trait ModeLabels: Debug + Send + Sync {
    /// The label of each column of `shapes` (N x k, in the coordinates of `mats`).
    fn labels(&self, mats: &Matrices, shapes: MatRef<'_, f64>) -> Vec<(usize, usize)>;
    /// Whether the coordinates are themselves the labelled modes (the
    /// sine basis: coordinate (p, q) is sin(p pi x / a) sin(q pi y / b)),
    /// so that a mode (p, q) is a coordinate; otherwise the labels
    /// [`Matrices::labels`] only index functions.
    fn coordinates_are_modes(&self) -> bool {
        false
    }
}

/// The label of the w coordinate with the largest mass-weighted component
/// |phi_n|^2 M_nn: the rule of the sine basis, whose coordinates are the
/// sine modes (p, q) themselves.
#[derive(Debug, Clone, Copy, Default)]
pub struct DominantCoordinate;

impl ModeLabels for DominantCoordinate {
    fn labels(&self, mats: &Matrices, shapes: MatRef<'_, f64>) -> Vec<(usize, usize)> {
        let diag = mats.m.diagonal();
        (0..shapes.ncols())
            .map(|c| {
                let best = (0..mats.dof())
                    .filter(|&x| mats.is_w[x])
                    .max_by(|&x, &y| {
                        let wx = shapes[(x, c)].powi(2) * diag[x];
                        let wy = shapes[(y, c)].powi(2) * diag[y];
                        wx.total_cmp(&wy)
                    })
                    .unwrap_or(0);
                mats.labels[best]
            })
            .collect()
    }

    fn coordinates_are_modes(&self) -> bool {
        true
    }
}

/// The matrices of (M + Mp) r_tt + (mu Ad + Cp) r_t + (K + Kp + zeta Ax) r = F q
/// in a discretization's generalised coordinates r, with what the
/// analyses need to know of those coordinates: a (p, q) label each, which
/// of them are transverse-displacement (w) amplitudes, and the rule that
/// labels mode shapes. Every operator is an [`Op`], dense or sparse as the
/// discretization stores it (the sine basis dense, the spline basis
/// sparse); the stages above read them only through it.
#[derive(Debug, Clone)]
pub struct Matrices {
    /// Structural mass M = I0 int_A W W^T dA + patch mass.
    pub m: Op,
    /// Structural stiffness K = plate bending + patch bending, plus the
    /// geometric stiffness [`Matrices::kg`] of the prestress when there is
    /// one (MODEL.md section 11): the prestressed stiffness every analysis
    /// uses; the elastic part is K - Kg.
    pub k: Op,
    /// Geometric stiffness Kg = int [Nx W_x W_x^T + Ny W_y W_y^T +
    /// Nxy (W_x W_y^T + W_y W_x^T)] dA of the whole prestress at load
    /// factor 1 (MODEL.md section 11); `None` without prestress (then
    /// nothing was added to K).
    pub kg: Option<Op>,
    /// Active mass Mp = -sum Ka_kj K2_k s_j^T (zero without control;
    /// MODEL.md section 13).
    pub mp: Op,
    /// Active stiffness Kp = sum Kd_kj K2_k s_j^T (zero without control).
    pub kp: Op,
    /// Active damping Cp = sum Kv_kj K2_k s_j^T, when a velocity gain is
    /// nonzero.
    pub cp: Option<Op>,
    /// Aerodynamic stiffness shape of the flow direction L (MODEL.md
    /// sections 4 and 12): cos L Ax + sin L Ay, Ax_pq = int_A W_p dW_q/dx dA,
    /// Ay_pq = int_A W_p dW_q/dy dA (Ax itself for L = 0).
    pub ax: Op,
    /// Aerodynamic damping shape Ad_pq = int_A W_p W_q dA.
    pub ad: Op,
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
    /// The discretization's rule for labelling mode shapes.
    pub mode_labels: Arc<dyn ModeLabels>,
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

/// Largest number of coordinates whose dense matrices are handed out
/// ([`Matrices::dense`]: Python `Model.matrices`, the physical matrices of
/// [`crate::AeroelasticSystem::matrices`]) and below which the buckling
/// and positive-definiteness checks work on dense copies.
pub const DENSE_LIMIT: usize = 1500;

/// Whether the flutter point of a reduction of matrices with `dof`
/// coordinates is refined to the critical point of the whole matrices
/// ([`crate::analysis::refine`], which factors T(s, Ma) in their own
/// storage): always on sparse storage, and on dense storage up to
/// [`DENSE_LIMIT`] coordinates (a dense complex LU per Newton step; the
/// sine basis' default 48 x 16 has 768). Past it a dense reduction keeps
/// its retained-mode truncation, and the report says so.
pub fn whole_space(sparse: bool, dof: usize) -> bool {
    sparse || dof <= DENSE_LIMIT
}

impl Matrices {
    /// Whether the operators are stored sparse (then a flutter search on a
    /// reduction is refined in the whole space with a sparse LU).
    pub fn is_sparse(&self) -> bool {
        self.m.is_sparse()
    }

    /// Whether a flutter point found on a reduction to the lowest structural
    /// modes is refined to the critical point of these whole matrices
    /// ([`whole_space`]).
    pub fn refines_in_whole_space(&self) -> bool {
        whole_space(self.is_sparse(), self.dof())
    }

    /// Whether dense copies may be handed out and dense checks run: dense
    /// storage, or sparse storage up to [`DENSE_LIMIT`] coordinates.
    pub fn has_dense(&self) -> bool {
        !self.is_sparse() || self.dof() <= DENSE_LIMIT
    }

    /// The operator `op` (`None` for an absent Cp).
    pub fn operator(&self, op: Operator) -> Option<&Op> {
        match op {
            Operator::M => Some(&self.m),
            Operator::K => Some(&self.k),
            Operator::Mp => Some(&self.mp),
            Operator::Kp => Some(&self.kp),
            Operator::Ax => Some(&self.ax),
            Operator::Ad => Some(&self.ad),
            Operator::Cp => self.cp.as_ref(),
        }
    }

    /// A dense copy of `op` (zeros for an absent Cp), for small
    /// discretizations ([`Matrices::has_dense`]).
    pub fn dense(&self, op: Operator) -> Mat<f64> {
        match self.operator(op) {
            Some(a) => a.to_dense(),
            None => Mat::zeros(self.dof(), self.dof()),
        }
    }

    /// Phi^T A Phi of the matrix `op` (zero for an absent Cp).
    pub fn project(&self, op: Operator, phi: &Mat<f64>) -> Mat<f64> {
        match self.operator(op) {
            Some(a) => a.project(phi),
            None => Mat::zeros(phi.ncols(), phi.ncols()),
        }
    }

    /// The labels of the columns of `shapes` by the discretization's rule.
    pub fn labels_of(&self, shapes: MatRef<'_, f64>) -> Vec<(usize, usize)> {
        self.mode_labels.labels(self, shapes)
    }

    /// These matrices with the active matrices Mp, Kp, Cp of the feedback
    /// law `c` (MODEL.md section 13) in place of the assembled ones, formed
    /// from the gain-free coupling vectors [`Matrices::k2`] and sensor rows
    /// [`Matrices::sensors`] in the storage of M, as every discretization
    /// forms them at assembly (so to the bit what assembling the structure
    /// with `c` gives). The matrices must have been assembled with a law
    /// that has `c`'s sensors (its gains may differ): M, K, Kg, Ax, Ad, K2
    /// and the sensor rows do not depend on the gains.
    pub fn with_gains(&self, c: &Control) -> Matrices {
        let (n, sparse) = (self.dof(), self.is_sparse());
        let active = |sign: f64, g: &[Vec<f64>]| active_op(sign, g, &self.k2, &self.sensors, n, sparse);
        Matrices {
            mp: active(-1.0, &c.ka),
            kp: active(1.0, &c.kd),
            cp: c.has_damping().then(|| active(1.0, &c.kv)),
            ..self.clone()
        }
    }

    /// M r.
    pub fn mass_times(&self, r: &[f64]) -> Vec<f64> {
        self.m.times(r)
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
