//! The simply supported sine basis (MODEL.md section 2): closed-form modal
//! integrals, Kirchhoff and Mindlin assembly, and the refinement levels
//! aligned with the patch edges.

pub mod alignment;
pub mod basis;
pub mod integrals;
pub mod kirchhoff;
pub mod mindlin;
pub mod refinement;

use crate::discretization::{Discretization, Level, Matrices, Refinement};
use crate::error::Result;
use crate::model::limits::MAX_MODES;
use crate::model::structure::Structure;
use crate::model::theory::Theory;
use basis::SineBasis;
use std::sync::Arc;

impl Discretization for SineBasis {
    fn name(&self) -> &'static str {
        "sine"
    }

    fn size(&self) -> (usize, usize) {
        (self.mx, self.my)
    }

    /// mx my amplitudes of w (Kirchhoff); 3 mx my with the rotations (Mindlin).
    fn dof(&self, structure: &Structure) -> usize {
        self.len() * if structure.theory == Theory::Mindlin { 3 } else { 1 }
    }

    fn w_values(&self, x: f64, y: f64) -> Vec<f64> {
        self.values_at(x, y)
    }

    /// w = sum c_ij sin(alpha_i x) sin(beta_j y): w_x = CX C SY^T and
    /// w_y = SX C CY^T with the cosine and sine tables of the grid.
    fn w_slopes_on_grid(&self, xs: &[f64], ys: &[f64], w: &[f64]) -> Option<[faer::Mat<f64>; 2]> {
        use faer::Mat;
        let c = Mat::from_fn(self.mx, self.my, |i, j| w[self.index(i + 1, j + 1)]);
        let (al, be) = (|i: usize| self.alpha(i + 1), |j: usize| self.beta(j + 1));
        let cx = Mat::from_fn(xs.len(), self.mx, |p, i| al(i) * (al(i) * xs[p]).cos());
        let sx = Mat::from_fn(xs.len(), self.mx, |p, i| (al(i) * xs[p]).sin());
        let cy = Mat::from_fn(ys.len(), self.my, |q, j| be(j) * (be(j) * ys[q]).cos());
        let sy = Mat::from_fn(ys.len(), self.my, |q, j| (be(j) * ys[q]).sin());
        Some([&cx * &c * sy.transpose(), &sx * &c * cy.transpose()])
    }

    /// A laminate with bending-twist coupling (|D16| or |D26| > 1e-12 D11,
    /// MODEL.md section 10) couples the sine modes of unlike parity, so the
    /// series converges slowly (docs/laminates.md).
    fn w_gradients(&self, x: f64, y: f64) -> Option<[Vec<f64>; 2]> {
        let grad = |n: usize| {
            let (i, j) = self.label(n);
            let (a, b) = (self.alpha(i), self.beta(j));
            [a * (a * x).cos() * (b * y).sin(), b * (a * x).sin() * (b * y).cos()]
        };
        Some([(0..self.len()).map(|n| grad(n)[0]).collect(), (0..self.len()).map(|n| grad(n)[1]).collect()])
    }

    fn notes(&self, structure: &Structure) -> Vec<String> {
        let twist = structure.laminate.bending_twist_measure();
        if twist <= 1e-12 {
            return Vec::new();
        }
        vec![format!(
            "the laminate has bending-twist coupling (max(|D16|, |D26|) / D11 = {twist:.3e}): it couples the sine \
             modes, so the sine basis converges slowly; check the convergence report or use [discretization] \
             kind = \"spline\""
        )]
    }

    /// Kirchhoff ([`kirchhoff::assemble`]) or Mindlin ([`mindlin::assemble`]).
    fn assemble(&self, structure: &Structure) -> Result<Matrices> {
        Ok(match structure.theory {
            Theory::Kirchhoff => kirchhoff::assemble(structure, self),
            Theory::Mindlin => mindlin::assemble(structure, self),
        })
    }

    /// [`refinement::levels`] with the periods of [`alignment::basis_periods`];
    /// the size measure is the number of x half-waves.
    fn refinement(&self, structure: &Structure) -> Refinement {
        let periods = alignment::basis_periods(structure);
        let lv = refinement::levels(self.mx, self.my, periods);
        let levels = lv
            .sizes
            .iter()
            .map(|&(mx, my)| Level {
                size: (mx, my),
                measure: mx as f64,
                discretization: Arc::new(SineBasis { mx, my, ..*self }) as Arc<dyn Discretization>,
            })
            .collect();
        Refinement { levels, periods, aligned: lv.aligned, meshes: false }
    }

    /// [`refinement::grown`]; `None` past [`MAX_MODES`] modes.
    fn grown(&self, structure: &Structure) -> Option<Arc<dyn Discretization>> {
        let (mx, my) = refinement::grown(self.mx, self.my, alignment::basis_periods(structure));
        (mx * my <= MAX_MODES).then(|| Arc::new(SineBasis { mx, my, ..*self }) as Arc<dyn Discretization>)
    }
}
