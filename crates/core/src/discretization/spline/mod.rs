//! A tensor-product B-spline discretization of the plate (Kirchhoff or
//! Mindlin), for any S/C/F edge conditions and with the patch edges as
//! breakpoints (docs/spline.md).
//!
//! Self-contained beside the sine basis: [`SplineMatrices::assemble`]
//! builds sparse M, K, Ax, Ay, Ad, K2, F (and Kp, Mp with control) from a
//! [`crate::Model`] with the same energies, patch model (top face, Z2, Z3,
//! neutral plane not shifted) and Mindlin kinematics as
//! crates/core/src/assembly.rs, patch.rs and mindlin.rs, so an SSSS plate
//! has the sine basis' physics; [`SplineMatrices::modes`] finds the lowest
//! modes by shift-invert block Lanczos on a sparse Cholesky factorisation.
//!
//! - [`knots`]: breakpoints graded toward patch edges, open knot vectors.
//! - [`bspline`]: Cox-de Boor values and derivatives.
//! - [`quadrature`]: Gauss-Legendre per knot span.
//! - [`edges`]: S/C/F conditions and the functions they remove.
//! - [`space`]: the tensor-product space and the coordinate ordering.
//! - [`integrals`]: 1-D integrals whose products are all plate integrals.
//! - [`assembly`]: the sparse matrices.
//! - [`lanczos`]: the sparse eigen-solver (and a dense reference).
//! - [`labels`]: (p, q) labels by sine projection, [`SplineModes`].
//! - [`basis`]: [`SplineBasis`], the spline behind [`crate::Discretization`].

pub mod assembly;
pub mod basis;
pub mod bspline;
pub mod edges;
pub mod integrals;
pub mod knots;
pub mod labels;
pub mod lanczos;
pub mod quadrature;
pub mod space;

pub use assembly::SplineMatrices;
pub use basis::SplineBasis;
pub use edges::{Edge, Edges};
pub use knots::SplineSpec;
pub use labels::SplineModes;
pub use lanczos::{dense_modes, lowest_modes, Eigenpairs, LanczosOptions};
pub use space::{Field, SplineSpace};
