//! Dense linear algebra the solver needs and faer does not give in the
//! form wanted: eigen-decompositions, the vector-free QR of small blocks,
//! the matrix exponential. Depends on nothing else in the crate but
//! [`crate::error`].

pub mod eigen;
pub mod expm;
pub mod hqr;
pub mod partition;
pub mod sensitivity;
