//! A tensor-product B-spline discretization of the plate (Kirchhoff or
//! Mindlin), for any S/C/F edge conditions and with the patch edges as
//! breakpoints (docs/spline.md).
//!
//! Self-contained beside the sine basis: [`assembly::assemble`] builds
//! sparse M, K, Ax, Ad, K2, F (and Kp, Mp, Cp with control) of a
//! [`crate::model::structure::Structure`] with the same energies, patch
//! model (top face, Z2, Z3, neutral plane not shifted) and Mindlin
//! kinematics as the sine basis (crates/core/src/discretization/sine/), so
//! an SSSS plate has the sine basis' physics; the analyses find the lowest
//! modes by shift-invert block Lanczos on a sparse Cholesky factorisation
//! ([`crate::linalg::lanczos`]).
//!
//! - [`knots`]: breakpoints graded toward patch edges, open knot vectors.
//! - [`bspline`]: Cox-de Boor values and derivatives.
//! - [`quadrature`]: Gauss-Legendre per knot span.
//! - [`edges`]: S/C/F conditions and the functions they remove.
//! - [`space`]: the tensor-product space and the coordinate ordering.
//! - [`integrals`]: 1-D integrals whose products are all plate integrals.
//! - [`assembly`]: the sparse matrices.
//! - [`labels`]: (p, q) labels by sine projection ([`labels::HalfWaves`]), [`SplineModes`].
//! - [`basis`]: [`SplineBasis`], the spline behind [`crate::Discretization`].

pub mod assembly;
pub mod basis;
pub mod bspline;
pub mod edges;
pub mod integrals;
pub mod knots;
pub mod labels;
pub mod quadrature;
pub mod space;

pub use basis::SplineBasis;
pub use edges::{Edge, Edges};
pub use knots::SplineSpec;
pub use labels::SplineModes;
pub use space::{Field, SplineSpace};
