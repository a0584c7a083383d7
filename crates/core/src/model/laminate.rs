//! Through-thickness integrals of the layered plate: the A, B, D stiffness
//! matrices and the inertias I0, I2 (MODEL.md section 1).

use crate::model::material::{halpin_tsai, volume_fraction, Gpl, Isotropic, Pattern};
use nalgebra::Matrix3;

/// Stiffness and inertia resultants of a laminate of isotropic layers.
///
/// `A`, `B`, `D` act on (xx, yy, xy) in the engineering-strain convention:
/// entries (0,0) = 11, (0,1) = 12, (1,1) = 22, (2,2) = 66.
#[derive(Debug, Clone, PartialEq)]
pub struct Laminate {
    /// Extensional stiffness A_ij = sum_k int Q_ij dz (N/m).
    pub a: Matrix3<f64>,
    /// Coupling stiffness B_ij = sum_k int Q_ij z dz (N); zero for symmetric stacks.
    pub b: Matrix3<f64>,
    /// Bending stiffness D_ij = sum_k int Q_ij z^2 dz (N m).
    pub d: Matrix3<f64>,
    /// Mass per unit area I0 = sum_k int rho dz (kg/m^2).
    pub i0: f64,
    /// Rotary inertia I2 = sum_k int rho z^2 dz (kg).
    pub i2: f64,
    /// Effective constants of each layer, bottom (k = 1) first.
    pub layers: Vec<Isotropic>,
}

/// Reduced (plane-stress) stiffness of an isotropic layer:
/// Q11 = Q22 = E/(1-nu^2), Q12 = nu Q11, Q66 = E/(2(1+nu)).
pub fn reduced_stiffness(m: &Isotropic) -> Matrix3<f64> {
    let q11 = m.youngs_modulus / (1.0 - m.poisson_ratio * m.poisson_ratio);
    let q12 = m.poisson_ratio * q11;
    let q66 = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
    Matrix3::new(q11, q12, 0.0, q12, q11, 0.0, 0.0, 0.0, q66)
}

impl Laminate {
    /// Laminate of `n_layers` equal layers over thickness `h`, GPL weight
    /// fraction `g` distributed by `pattern`, each layer by Halpin-Tsai.
    pub fn graded(matrix: &Isotropic, gpl: &Gpl, g: f64, pattern: Pattern, n_layers: usize, h: f64) -> Self {
        let v_star = volume_fraction(g, gpl.material.density, matrix.density);
        let layers: Vec<Isotropic> =
            (1..=n_layers).map(|k| halpin_tsai(matrix, gpl, pattern.layer_fraction(k, n_layers, v_star))).collect();
        Self::from_layers(layers, h)
    }

    /// Laminate from explicit equal-thickness layers over total thickness `h`.
    pub fn from_layers(layers: Vec<Isotropic>, h: f64) -> Self {
        let n = layers.len() as f64;
        let t = h / n;
        let (mut a, mut b, mut d) = (Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros());
        let (mut i0, mut i2) = (0.0, 0.0);
        for (k, layer) in layers.iter().enumerate() {
            let z0 = -h / 2.0 + k as f64 * t;
            let z1 = z0 + t;
            let (m0, m1, m2) = (z1 - z0, (z1 * z1 - z0 * z0) / 2.0, (z1.powi(3) - z0.powi(3)) / 3.0);
            let q = reduced_stiffness(layer);
            a += q * m0;
            b += q * m1;
            d += q * m2;
            i0 += layer.density * m0;
            i2 += layer.density * m2;
        }
        Laminate { a, b, d, i0, i2, layers }
    }

    /// Largest |B_ij| relative to sqrt(|A| |D|) scale: zero for symmetric stacks.
    pub fn coupling_measure(&self) -> f64 {
        let h_scale = (self.d[(0, 0)] / self.a[(0, 0)]).sqrt();
        self.b.abs().max() / (self.a[(0, 0)] * h_scale)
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
        };
        for p in [Pattern::U, Pattern::X, Pattern::O] {
            assert!(Laminate::graded(&m, &gpl, 0.01, p, 10, 0.045).coupling_measure() < 1e-12);
        }
        assert!(Laminate::graded(&m, &gpl, 0.01, Pattern::A, 10, 0.045).coupling_measure() > 1e-2);
        // X puts the stiff layers outside: larger D11 than O at the same content.
        let dx = Laminate::graded(&m, &gpl, 0.01, Pattern::X, 10, 0.045).d[(0, 0)];
        let do_ = Laminate::graded(&m, &gpl, 0.01, Pattern::O, 10, 0.045).d[(0, 0)];
        assert!(dx > 1.5 * do_);
    }
}
