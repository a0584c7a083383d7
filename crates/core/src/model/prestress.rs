//! In-plane prestress: the membrane resultants Nx, Ny, Nxy (N/m, tension
//! positive) that the plate carries before it vibrates or flutters
//! (MODEL.md section 11). Their geometric stiffness
//! Kg = int [Nx W_x W_x^T + Ny W_y W_y^T + Nxy (W_x W_y^T + W_y W_x^T)] dA
//! is added to the elastic stiffness by every discretization.
//!
//! The resultants are the sum of their parts, computed once in the
//! validation ([`Prestress::total`]): the mechanical `[load]` resultants
//! and the thermal part -N_T of a uniform temperature rise `delta_t` on
//! held edges (section 11; [`crate::Laminate::thermal_resultants`]).

use serde::{Deserialize, Serialize};

/// Uniform in-plane resultants (N/m, tension positive).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Prestress {
    /// Nx (N/m), normal resultant along x.
    pub nx: f64,
    /// Ny (N/m), normal resultant along y.
    pub ny: f64,
    /// Nxy (N/m), in-plane shear resultant.
    pub nxy: f64,
}

impl Prestress {
    /// The sum of the parts of the prestress (MODEL.md section 11): the
    /// mechanical resultants of `[load]` and the thermal -N_T.
    pub fn total(parts: &[Prestress]) -> Prestress {
        parts.iter().fold(Prestress::default(), |acc, p| Prestress {
            nx: acc.nx + p.nx,
            ny: acc.ny + p.ny,
            nxy: acc.nxy + p.nxy,
        })
    }

    /// Whether every resultant is zero (no geometric stiffness is added then).
    pub fn is_zero(&self) -> bool {
        self.nx == 0.0 && self.ny == 0.0 && self.nxy == 0.0
    }

    /// The resultants times the load factor `s`.
    pub fn scaled(&self, s: f64) -> Prestress {
        Prestress { nx: s * self.nx, ny: s * self.ny, nxy: s * self.nxy }
    }
}
