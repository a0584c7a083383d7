//! Through-thickness integrals of the layered plate by classical laminate
//! theory: the A, B, D stiffness matrices with Qbar(theta) of every ply, the
//! transverse shear stiffness, the inertias I0, I1, I2 and the thermal
//! resultants (MODEL.md sections 1, 10 and 11).

use crate::model::material::{halpin_tsai, volume_fraction, Gpl, Isotropic, Pattern};
use crate::model::ply::{Ply, PlyMaterial};
use nalgebra::{Matrix2, Matrix3, Vector3};

/// Stiffness and inertia resultants of a laminate.
///
/// `A`, `B`, `D` act on (xx, yy, xy) in the engineering-strain convention:
/// entries (0,0) = 11, (0,1) = 12, (1,1) = 22, (2,2) = 66, (0,2) = 16,
/// (1,2) = 26. z is measured from the mid-plane of the stack, positive up
/// (toward the patch), so B is the coupling about that plane.
#[derive(Debug, Clone, PartialEq)]
pub struct Laminate {
    /// Extensional stiffness A_ij = sum_k int Qbar_ij dz (N/m).
    pub a: Matrix3<f64>,
    /// Coupling stiffness B_ij = sum_k int Qbar_ij z dz (N); zero for symmetric stacks.
    pub b: Matrix3<f64>,
    /// Bending stiffness D_ij = sum_k int Qbar_ij z^2 dz (N m).
    pub d: Matrix3<f64>,
    /// Transverse shear stiffness on (gamma_xz, gamma_yz) before the shear
    /// correction: [[A55, A45], [A45, A44]] = sum_k G_k(theta) t_k (N/m),
    /// A55 = sum G13 t_k and A44 = sum G23 t_k for plies at 0 degrees
    /// (MODEL.md section 10; the Mindlin shear is kappa times this).
    pub shear: Matrix2<f64>,
    /// Mass per unit area I0 = sum_k int rho dz (kg/m^2).
    pub i0: f64,
    /// First mass moment I1 = sum_k int rho z dz (kg/m); zero for a stack
    /// symmetric in density.
    pub i1: f64,
    /// Rotary inertia I2 = sum_k int rho z^2 dz (kg).
    pub i2: f64,
    /// The plies, bottom (k = 1) first.
    pub plies: Vec<Ply>,
}

/// Reduced (plane-stress) stiffness of an isotropic layer:
/// Q11 = Q22 = E/(1-nu^2), Q12 = nu Q11, Q66 = E/(2(1+nu)) (MODEL.md section 1).
pub fn reduced_stiffness(m: &Isotropic) -> Matrix3<f64> {
    PlyMaterial::Isotropic(*m, 0.0).reduced_stiffness()
}

impl Laminate {
    /// Laminate of `n_layers` equal layers over thickness `h`, GPL weight
    /// fraction `g` distributed by `pattern`, each layer by Halpin-Tsai
    /// (MODEL.md section 1); each layer's thermal expansion by the rule of
    /// mixtures alpha = alpha_GPL V + alpha_M (1 - V) from the matrix's
    /// `alpha_matrix` and `gpl.thermal_expansion`.
    pub fn graded(
        matrix: &Isotropic,
        alpha_matrix: f64,
        gpl: &Gpl,
        g: f64,
        pattern: Pattern,
        n_layers: usize,
        h: f64,
    ) -> Self {
        let v_star = volume_fraction(g, gpl.material.density, matrix.density);
        let layers: Vec<PlyMaterial> = (1..=n_layers)
            .map(|k| {
                let v = pattern.layer_fraction(k, n_layers, v_star);
                PlyMaterial::Isotropic(halpin_tsai(matrix, gpl, v), gpl.expansion(alpha_matrix, v))
            })
            .collect();
        Self::equal_layers(layers, h)
    }

    /// Laminate from explicit equal-thickness isotropic layers over total
    /// thickness `h` (no thermal expansion).
    pub fn from_layers(layers: Vec<Isotropic>, h: f64) -> Self {
        Self::equal_layers(layers.into_iter().map(|m| PlyMaterial::Isotropic(m, 0.0)).collect(), h)
    }

    /// Equal layers at 0 degrees over `h`: layer k spans
    /// [-h/2 + k h/n, -h/2 + k h/n + h/n].
    fn equal_layers(layers: Vec<PlyMaterial>, h: f64) -> Self {
        let n = layers.len() as f64;
        let t = h / n;
        let plies = layers
            .into_iter()
            .enumerate()
            .map(|(k, material)| {
                let z0 = -h / 2.0 + k as f64 * t;
                Ply { material, angle: 0.0, z: [z0, z0 + t] }
            })
            .collect();
        Self::from_plies(plies)
    }

    /// Laminate of plies given bottom to top as (material, thickness (m),
    /// angle (radians)), stacked about their common mid-plane.
    pub fn stack(layers: &[(PlyMaterial, f64, f64)]) -> Self {
        let h: f64 = layers.iter().map(|l| l.1).sum();
        let mut z = -h / 2.0;
        let mut plies = Vec::with_capacity(layers.len());
        for (k, &(material, t, angle)) in layers.iter().enumerate() {
            // The top face is exactly h/2.
            let top = if k + 1 == layers.len() { h / 2.0 } else { z + t };
            plies.push(Ply { material, angle, z: [z, top] });
            z = top;
        }
        Self::from_plies(plies)
    }

    /// The resultants of `plies` (each with its own faces):
    /// (A, B, D) = sum_k Qbar_k (z_k - z_(k-1), (z_k^2 - z_(k-1)^2)/2, (z_k^3 - z_(k-1)^3)/3),
    /// likewise the inertias and the transverse shear (MODEL.md section 10).
    pub fn from_plies(plies: Vec<Ply>) -> Self {
        let (mut a, mut b, mut d) = (Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros());
        let mut shear = Matrix2::zeros();
        let (mut i0, mut i1, mut i2) = (0.0, 0.0, 0.0);
        for ply in &plies {
            let [z0, z1] = ply.z;
            let (m0, m1, m2) = (z1 - z0, (z1 * z1 - z0 * z0) / 2.0, (z1.powi(3) - z0.powi(3)) / 3.0);
            let q = ply.stiffness();
            a += q * m0;
            b += q * m1;
            d += q * m2;
            shear += ply.shear_stiffness() * m0;
            let rho = ply.material.density();
            i0 += rho * m0;
            i1 += rho * m1;
            i2 += rho * m2;
        }
        Laminate { a, b, d, shear, i0, i1, i2, plies }
    }

    /// Total thickness h = z_top - z_bottom (m).
    pub fn thickness(&self) -> f64 {
        match (self.plies.first(), self.plies.last()) {
            (Some(f), Some(l)) => l.z[1] - f.z[0],
            _ => 0.0,
        }
    }

    /// Largest |B_ij| relative to sqrt(|A| |D|) scale: zero for symmetric stacks.
    pub fn coupling_measure(&self) -> f64 {
        let h_scale = (self.d[(0, 0)] / self.a[(0, 0)]).sqrt();
        self.b.abs().max() / (self.a[(0, 0)] * h_scale)
    }

    /// Whether the stack couples stretching and bending: B above rounding,
    /// [`Laminate::coupling_measure`] > 1e-12.
    pub fn is_coupled(&self) -> bool {
        self.coupling_measure() > 1e-12
    }

    /// Largest of |D16|, |D26| relative to D11: zero for plies at 0 and 90
    /// degrees only.
    pub fn bending_twist_measure(&self) -> f64 {
        self.d[(0, 2)].abs().max(self.d[(1, 2)].abs()) / self.d[(0, 0)]
    }

    /// Thermal force resultants of a uniform temperature rise `delta_t` (K):
    /// N_T = sum_k Qbar_k alpha_k delta_t t_k (N/m), as (N_Tx, N_Ty, N_Txy),
    /// alpha_k = (alpha1, alpha2, 0) rotated by the ply angle with the
    /// engineering shear alpha_xy = 2 (a1 - a2) cos sin ([`Ply::expansion`];
    /// MODEL.md section 11). Held edges give the prestress N = -N_T.
    pub fn thermal_resultants(&self, delta_t: f64) -> [f64; 3] {
        let n: Vector3<f64> =
            self.plies.iter().map(|p| p.stiffness() * p.expansion() * (delta_t * p.thickness())).sum();
        [n[0], n[1], n[2]]
    }

    /// Thermal moment resultants M_T = sum_k Qbar_k alpha_k delta_t
    /// (z_k^2 - z_(k-1)^2) / 2 (N), as (M_Tx, M_Ty, M_Txy): nonzero for an
    /// unsymmetric stack, which a uniform temperature then bends.
    pub fn thermal_moments(&self, delta_t: f64) -> [f64; 3] {
        let m: Vector3<f64> = self
            .plies
            .iter()
            .map(|p| {
                let [z0, z1] = p.z;
                p.stiffness() * p.expansion() * (delta_t * (z1 * z1 - z0 * z0) / 2.0)
            })
            .sum();
        [m[0], m[1], m[2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iso() -> Isotropic {
        Isotropic { youngs_modulus: 70e9, density: 2700.0, poisson_ratio: 0.3 }
    }

    #[test]
    fn homogeneous_plate_closed_form() {
        let h = 0.01;
        let lam = Laminate::from_layers(vec![iso(); 7], h);
        let d = 70e9 * h.powi(3) / (12.0 * (1.0 - 0.09));
        assert!((lam.d[(0, 0)] / d - 1.0).abs() < 1e-13);
        assert!((lam.d[(0, 1)] / (0.3 * d) - 1.0).abs() < 1e-13);
        assert!((lam.d[(2, 2)] / ((1.0 - 0.3) / 2.0 * d) - 1.0).abs() < 1e-13);
        assert!((lam.i0 / (2700.0 * h) - 1.0).abs() < 1e-14);
        assert!((lam.i2 / (2700.0 * h.powi(3) / 12.0) - 1.0).abs() < 1e-13);
        assert!(lam.coupling_measure() < 1e-14);
    }

    #[test]
    fn symmetric_patterns_do_not_couple_and_a_does() {
        let m = Isotropic { youngs_modulus: 3e9, density: 1200.0, poisson_ratio: 0.34 };
        let gpl = Gpl {
            material: Isotropic { youngs_modulus: 1.01e12, density: 1062.5, poisson_ratio: 0.186 },
            length: 2.5e-6,
            width: 1.5e-6,
            thickness: 1.5e-9,
            thermal_expansion: 0.0,
        };
        for p in [Pattern::U, Pattern::X, Pattern::O] {
            assert!(Laminate::graded(&m, 0.0, &gpl, 0.01, p, 10, 0.045).coupling_measure() < 1e-12);
        }
        assert!(Laminate::graded(&m, 0.0, &gpl, 0.01, Pattern::A, 10, 0.045).coupling_measure() > 1e-2);
        // X puts the stiff layers outside: larger D11 than O at the same content.
        let dx = Laminate::graded(&m, 0.0, &gpl, 0.01, Pattern::X, 10, 0.045).d[(0, 0)];
        let do_ = Laminate::graded(&m, 0.0, &gpl, 0.01, Pattern::O, 10, 0.045).d[(0, 0)];
        assert!(dx > 1.5 * do_);
    }
}
