//! One ply of a laminate: its material in its principal axes (isotropic or
//! orthotropic), its fibre angle and its place through the thickness, with
//! the reduced stiffness rotated into the plate's axes, Qbar(theta)
//! (MODEL.md section 10).
//!
//! Conventions: the angle theta is measured from the plate's x axis to the
//! ply's 1 axis, counter-clockwise seen from +z; strains are engineering
//! strains (gamma_xy = 2 eps_xy), so Qbar acts on (eps_x, eps_y, gamma_xy)
//! and the expansion vector is (alpha_x, alpha_y, alpha_xy) with
//! alpha_xy = 2 (alpha1 - alpha2) cos sin (an engineering shear expansion).

use crate::model::material::Isotropic;
use nalgebra::{Matrix2, Matrix3, Vector3};

/// An orthotropic ply material in its principal axes 1 (fibre), 2, 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orthotropic {
    /// Young's modulus along the fibre E1 (Pa).
    pub e1: f64,
    /// Young's modulus across the fibre E2 (Pa).
    pub e2: f64,
    /// In-plane shear modulus G12 (Pa).
    pub g12: f64,
    /// Major Poisson ratio nu12 (nu21 = nu12 E2 / E1).
    pub nu12: f64,
    /// Transverse shear modulus G13 (Pa) (Mindlin).
    pub g13: f64,
    /// Transverse shear modulus G23 (Pa) (Mindlin).
    pub g23: f64,
    /// Mass density rho (kg/m^3).
    pub density: f64,
    /// Thermal expansion along the fibre alpha1 (1/K).
    pub alpha1: f64,
    /// Thermal expansion across the fibre alpha2 (1/K).
    pub alpha2: f64,
}

/// The material of a ply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlyMaterial {
    /// An isotropic solid (G13 = G23 = G12 = E / (2 (1 + nu))) with its
    /// thermal expansion alpha (1/K).
    Isotropic(Isotropic, f64),
    /// An orthotropic solid in its principal axes.
    Orthotropic(Orthotropic),
}

impl PlyMaterial {
    /// Mass density rho (kg/m^3).
    pub fn density(&self) -> f64 {
        match self {
            PlyMaterial::Isotropic(m, _) => m.density,
            PlyMaterial::Orthotropic(o) => o.density,
        }
    }

    /// Plane-stress reduced stiffness Q in the principal axes (MODEL.md
    /// section 10): Q11 = E1/(1 - nu12 nu21), Q12 = nu12 E2/(1 - nu12 nu21),
    /// Q22 = E2/(1 - nu12 nu21), Q66 = G12; for an isotropic solid
    /// Q11 = Q22 = E/(1 - nu^2), Q12 = nu Q11, Q66 = E/(2 (1 + nu)) (section 1).
    pub fn reduced_stiffness(&self) -> Matrix3<f64> {
        match self {
            PlyMaterial::Isotropic(m, _) => {
                let q11 = m.youngs_modulus / (1.0 - m.poisson_ratio * m.poisson_ratio);
                let q12 = m.poisson_ratio * q11;
                let q66 = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
                Matrix3::new(q11, q12, 0.0, q12, q11, 0.0, 0.0, 0.0, q66)
            }
            PlyMaterial::Orthotropic(o) => {
                let nu21 = o.nu12 * o.e2 / o.e1;
                let den = 1.0 - o.nu12 * nu21;
                let (q11, q12, q22) = (o.e1 / den, o.nu12 * o.e2 / den, o.e2 / den);
                Matrix3::new(q11, q12, 0.0, q12, q22, 0.0, 0.0, 0.0, o.g12)
            }
        }
    }

    /// Transverse shear moduli (G13, G23) (Pa).
    pub fn transverse_shear(&self) -> (f64, f64) {
        match self {
            PlyMaterial::Isotropic(m, _) => {
                let g = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
                (g, g)
            }
            PlyMaterial::Orthotropic(o) => (o.g13, o.g23),
        }
    }

    /// Thermal expansions (alpha1, alpha2) in the principal axes (1/K).
    pub fn expansion(&self) -> (f64, f64) {
        match self {
            PlyMaterial::Isotropic(_, a) => (*a, *a),
            PlyMaterial::Orthotropic(o) => (o.alpha1, o.alpha2),
        }
    }
}

/// A ply: material, fibre angle and through-thickness extent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ply {
    /// Its material.
    pub material: PlyMaterial,
    /// Fibre angle theta from x (radians).
    pub angle: f64,
    /// Its faces [z_(k-1), z_k] (m), z from the mid-plane, positive up.
    pub z: [f64; 2],
}

/// Qbar(theta): the reduced stiffness `q` (principal axes, engineering
/// shear) rotated by theta from x (MODEL.md section 10; e.g. Jones,
/// *Mechanics of Composite Materials*, eq. 2.85):
///
/// ```text
/// Qbar11 = Q11 c^4 + 2 (Q12 + 2 Q66) s^2 c^2 + Q22 s^4
/// Qbar12 = (Q11 + Q22 - 4 Q66) s^2 c^2 + Q12 (s^4 + c^4)
/// Qbar22 = Q11 s^4 + 2 (Q12 + 2 Q66) s^2 c^2 + Q22 c^4
/// Qbar16 = (Q11 - Q12 - 2 Q66) s c^3 + (Q12 - Q22 + 2 Q66) s^3 c
/// Qbar26 = (Q11 - Q12 - 2 Q66) s^3 c + (Q12 - Q22 + 2 Q66) s c^3
/// Qbar66 = (Q11 + Q22 - 2 Q12 - 2 Q66) s^2 c^2 + Q66 (s^4 + c^4)
/// ```
///
/// At theta = 0 `q` is returned unchanged (bit for bit).
pub fn rotated_stiffness(q: &Matrix3<f64>, theta: f64) -> Matrix3<f64> {
    if theta == 0.0 {
        return *q;
    }
    let (s, c) = theta.sin_cos();
    let (q11, q12, q22, q66) = (q[(0, 0)], q[(0, 1)], q[(1, 1)], q[(2, 2)]);
    let (c2, s2) = (c * c, s * s);
    let (c4, s4, sc2) = (c2 * c2, s2 * s2, s2 * c2);
    let b11 = q11 * c4 + 2.0 * (q12 + 2.0 * q66) * sc2 + q22 * s4;
    let b12 = (q11 + q22 - 4.0 * q66) * sc2 + q12 * (s4 + c4);
    let b22 = q11 * s4 + 2.0 * (q12 + 2.0 * q66) * sc2 + q22 * c4;
    let b16 = (q11 - q12 - 2.0 * q66) * s * c2 * c + (q12 - q22 + 2.0 * q66) * s2 * s * c;
    let b26 = (q11 - q12 - 2.0 * q66) * s2 * s * c + (q12 - q22 + 2.0 * q66) * s * c2 * c;
    let b66 = (q11 + q22 - 2.0 * q12 - 2.0 * q66) * sc2 + q66 * (s4 + c4);
    Matrix3::new(b11, b12, b16, b12, b22, b26, b16, b26, b66)
}

impl Ply {
    /// Qbar of the ply in the plate's axes ([`rotated_stiffness`]).
    pub fn stiffness(&self) -> Matrix3<f64> {
        rotated_stiffness(&self.material.reduced_stiffness(), self.angle)
    }

    /// Transverse shear stiffness of the ply in the plate's axes, acting on
    /// (gamma_xz, gamma_yz): [[G13 c^2 + G23 s^2, (G13 - G23) c s],
    /// [(G13 - G23) c s, G13 s^2 + G23 c^2]] (Pa).
    pub fn shear_stiffness(&self) -> Matrix2<f64> {
        let (g13, g23) = self.material.transverse_shear();
        if self.angle == 0.0 {
            return Matrix2::new(g13, 0.0, 0.0, g23);
        }
        let (s, c) = self.angle.sin_cos();
        let off = (g13 - g23) * c * s;
        Matrix2::new(g13 * c * c + g23 * s * s, off, off, g13 * s * s + g23 * c * c)
    }

    /// Thermal expansion vector (alpha_x, alpha_y, alpha_xy) in the plate's
    /// axes, engineering shear: (a1 c^2 + a2 s^2, a1 s^2 + a2 c^2, 2 (a1 - a2) c s).
    pub fn expansion(&self) -> Vector3<f64> {
        let (a1, a2) = self.material.expansion();
        let (s, c) = self.angle.sin_cos();
        Vector3::new(a1 * c * c + a2 * s * s, a1 * s * s + a2 * c * c, 2.0 * (a1 - a2) * c * s)
    }

    /// Thickness z_k - z_(k-1) (m).
    pub fn thickness(&self) -> f64 {
        self.z[1] - self.z[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn carbon() -> Orthotropic {
        Orthotropic {
            e1: 181e9,
            e2: 10.3e9,
            g12: 7.17e9,
            nu12: 0.28,
            g13: 7.17e9,
            g23: 3.0e9,
            density: 1600.0,
            alpha1: 0.02e-6,
            alpha2: 22.5e-6,
        }
    }

    /// Qbar = T^-1 Q R T R^-1 with the stress transformation T and Reuter's
    /// matrix R = diag(1, 1, 2): the matrix route, independent of the
    /// closed forms.
    fn by_transformation(q: &Matrix3<f64>, theta: f64) -> Matrix3<f64> {
        let (s, c) = theta.sin_cos();
        let t = Matrix3::new(c * c, s * s, 2.0 * s * c, s * s, c * c, -2.0 * s * c, -s * c, s * c, c * c - s * s);
        let r = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 2.0));
        let ri = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 0.5));
        t.try_inverse().unwrap() * q * r * t * ri
    }

    #[test]
    fn rotation_matches_the_transformation_matrices() {
        let q = PlyMaterial::Orthotropic(carbon()).reduced_stiffness();
        for deg in [0.0, 15.0, 30.0, 45.0, -45.0, 60.0, 90.0, 127.0] {
            let th = f64::to_radians(deg);
            let (a, b) = (rotated_stiffness(&q, th), by_transformation(&q, th));
            assert!((a - b).abs().max() < 1e-12 * q[(0, 0)], "{deg}: {a} vs {b}");
        }
        // 90 degrees swaps the axes; 45 gives Qbar16 = Qbar26 = (Q11 - Q22) / 4.
        let q90 = rotated_stiffness(&q, f64::to_radians(90.0));
        assert!((q90[(0, 0)] - q[(1, 1)]).abs() < 1e-9 * q[(0, 0)]);
        let q45 = rotated_stiffness(&q, f64::to_radians(45.0));
        assert!((q45[(0, 2)] - (q[(0, 0)] - q[(1, 1)]) / 4.0).abs() < 1e-9 * q[(0, 0)]);
    }

    #[test]
    fn isotropic_is_invariant_and_orthotropic_reduces_to_it() {
        let m = Isotropic { youngs_modulus: 70e9, density: 2700.0, poisson_ratio: 0.3 };
        let q = PlyMaterial::Isotropic(m, 23e-6).reduced_stiffness();
        for deg in [10.0, 45.0, 77.0] {
            let r = rotated_stiffness(&q, f64::to_radians(deg));
            assert!((r - q).abs().max() < 1e-12 * q[(0, 0)]);
        }
        let g = 70e9 / 2.6;
        let o = Orthotropic {
            e1: 70e9,
            e2: 70e9,
            g12: g,
            nu12: 0.3,
            g13: g,
            g23: g,
            density: 2700.0,
            alpha1: 23e-6,
            alpha2: 23e-6,
        };
        let qo = PlyMaterial::Orthotropic(o).reduced_stiffness();
        assert!((qo - q).abs().max() < 1e-12 * q[(0, 0)]);
    }

    #[test]
    fn expansion_rotates_as_a_strain() {
        // alpha transforms like strain: (alpha_x, alpha_y, alpha_xy / 2) = T^-1 (a1, a2, 0).
        let ply = Ply { material: PlyMaterial::Orthotropic(carbon()), angle: f64::to_radians(30.0), z: [0.0, 1e-3] };
        let (s, c) = ply.angle.sin_cos();
        let t = Matrix3::new(c * c, s * s, 2.0 * s * c, s * s, c * c, -2.0 * s * c, -s * c, s * c, c * c - s * s);
        let tensor = t.try_inverse().unwrap() * Vector3::new(0.02e-6, 22.5e-6, 0.0);
        let e = ply.expansion();
        assert!((e[0] - tensor[0]).abs() < 1e-20 && (e[1] - tensor[1]).abs() < 1e-20);
        assert!((e[2] - 2.0 * tensor[2]).abs() < 1e-20);
        // Shear stiffness: trace (G13 + G23) is invariant.
        let g = ply.shear_stiffness();
        assert!((g.trace() - (7.17e9 + 3.0e9)).abs() < 1e-3);
    }
}
