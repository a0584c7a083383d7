//! GPL-reinforced polymer: the modified Halpin-Tsai law and the rule of
//! mixtures, layer by layer (MODEL.md section 1).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Distribution of the GPL volume fraction through the thickness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub enum Pattern {
    /// U-GPL: the same fraction V* in every layer.
    U,
    /// X-GPL: richest at the faces, poorest at the mid-plane,
    /// `V_k = 2 V* |2k - N_L - 1| / N_L`.
    X,
    /// O-GPL: richest at the mid-plane, `V_k = 2 V* (1 - |2k - N_L - 1| / N_L)`.
    O,
    /// A-GPL: increasing from bottom to top, `V_k = V* (2k - 1) / N_L`
    /// (asymmetric: couples stretching and bending).
    A,
}

impl Pattern {
    /// The pattern's letter, as in the configuration.
    pub fn as_str(self) -> &'static str {
        match self {
            Pattern::U => "U",
            Pattern::X => "X",
            Pattern::O => "O",
            Pattern::A => "A",
        }
    }

    /// Volume fraction of layer `k` (1-based, from the bottom) of `n_layers`,
    /// given the total volume fraction `v_star` (MODEL.md section 1 table).
    pub fn layer_fraction(self, k: usize, n_layers: usize, v_star: f64) -> f64 {
        let n = n_layers as f64;
        let s = (2.0 * k as f64 - n - 1.0).abs() / n;
        match self {
            Pattern::U => v_star,
            Pattern::X => 2.0 * v_star * s,
            Pattern::O => 2.0 * v_star * (1.0 - s),
            Pattern::A => v_star * (2.0 * k as f64 - 1.0) / n,
        }
    }
}

/// Elastic and inertial constants of an isotropic constituent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Isotropic {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Mass density rho (kg/m^3).
    pub density: f64,
    /// Poisson ratio nu.
    pub poisson_ratio: f64,
}

/// GPL nanofiller: its constants and platelet geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gpl {
    /// Elastic and inertial constants of the platelets.
    pub material: Isotropic,
    /// Platelet length l_GPL (m).
    pub length: f64,
    /// Platelet width w_GPL (m).
    pub width: f64,
    /// Platelet thickness t_GPL (m) (1.5 nm, not the paper's misprinted 1.5 um).
    pub thickness: f64,
    /// Thermal expansion of the platelets alpha_GPL (1/K).
    pub thermal_expansion: f64,
}

/// Default thermal expansion of the epoxy matrix, alpha_M = 60e-6 /K, and
/// of the platelets, alpha_GPL = 5e-6 /K: the values of Wu, Kitipornchai
/// and Yang (Thermal buckling and postbuckling of functionally graded
/// graphene nanocomposite plates, Materials & Design 132, 2017), who also
/// combine them by the rule of mixtures ([`Gpl::expansion`]).
pub const DEFAULT_EXPANSION: (f64, f64) = (60e-6, 5e-6);

impl Gpl {
    /// Thermal expansion of the composite at GPL volume fraction `v` with a
    /// matrix of expansion `alpha_matrix`, by the rule of mixtures
    /// alpha = alpha_GPL V + alpha_M (1 - V) (as Wu, Kitipornchai and Yang
    /// 2017, [`DEFAULT_EXPANSION`]).
    pub fn expansion(&self, alpha_matrix: f64, v: f64) -> f64 {
        self.thermal_expansion * v + alpha_matrix * (1.0 - v)
    }
}

/// Total GPL volume fraction from the weight fraction g:
/// `V* = g / (g + (rho_GPL / rho_M) (1 - g))`.
pub fn volume_fraction(weight_fraction: f64, rho_gpl: f64, rho_matrix: f64) -> f64 {
    let g = weight_fraction;
    if g == 0.0 {
        return 0.0;
    }
    g / (g + (rho_gpl / rho_matrix) * (1.0 - g))
}

/// Effective isotropic constants of the composite at GPL volume fraction `v`:
/// modified Halpin-Tsai for E (3/8 longitudinal + 5/8 transverse), rule of
/// mixtures for nu and rho (MODEL.md section 1).
pub fn halpin_tsai(matrix: &Isotropic, gpl: &Gpl, v: f64) -> Isotropic {
    let xi_l = 2.0 * gpl.length / gpl.thickness;
    let xi_w = 2.0 * gpl.width / gpl.thickness;
    let ratio = gpl.material.youngs_modulus / matrix.youngs_modulus;
    let eta_l = (ratio - 1.0) / (ratio + xi_l);
    let eta_w = (ratio - 1.0) / (ratio + xi_w);
    let em = matrix.youngs_modulus;
    let e = 0.375 * (1.0 + xi_l * eta_l * v) / (1.0 - eta_l * v) * em
        + 0.625 * (1.0 + xi_w * eta_w * v) / (1.0 - eta_w * v) * em;
    Isotropic {
        youngs_modulus: e,
        density: gpl.material.density * v + matrix.density * (1.0 - v),
        poisson_ratio: gpl.material.poisson_ratio * v + matrix.poisson_ratio * (1.0 - v),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn epoxy() -> Isotropic {
        Isotropic { youngs_modulus: 3.0e9, density: 1200.0, poisson_ratio: 0.34 }
    }
    fn gpl() -> Gpl {
        Gpl {
            material: Isotropic { youngs_modulus: 1.01e12, density: 1062.5, poisson_ratio: 0.186 },
            length: 2.5e-6,
            width: 1.5e-6,
            thickness: 1.5e-9,
            thermal_expansion: 5e-6,
        }
    }

    #[test]
    fn zero_fraction_is_the_matrix() {
        let c = halpin_tsai(&epoxy(), &gpl(), 0.0);
        assert_eq!(c, epoxy());
    }

    #[test]
    fn patterns_conserve_the_total_fraction() {
        // The mean over the layers of every pattern is V* (equal thickness layers).
        for p in [Pattern::U, Pattern::X, Pattern::O, Pattern::A] {
            for n in [2usize, 4, 10, 20] {
                let mean: f64 = (1..=n).map(|k| p.layer_fraction(k, n, 0.01)).sum::<f64>() / n as f64;
                assert!((mean - 0.01).abs() < 1e-15, "{p:?} n={n}: {mean}");
            }
        }
    }

    #[test]
    fn halpin_tsai_by_hand() {
        // V = 0.01 worked out independently: xi_L = 3333.33, xi_W = 2000.
        let v = 0.01;
        let r = 1.01e12 / 3.0e9;
        let (xl, xw) = (2.0 * 2.5e-6 / 1.5e-9, 2.0 * 1.5e-6 / 1.5e-9);
        let (el, ew) = ((r - 1.0) / (r + xl), (r - 1.0) / (r + xw));
        let expect =
            3.0e9 * (0.375 * (1.0 + xl * el * v) / (1.0 - el * v) + 0.625 * (1.0 + xw * ew * v) / (1.0 - ew * v));
        let c = halpin_tsai(&epoxy(), &gpl(), v);
        assert!((c.youngs_modulus / expect - 1.0).abs() < 1e-14);
        // About 3.2 times the matrix at 1 vol-%: the order Song et al. report.
        assert!(c.youngs_modulus > 2.5 * 3.0e9 && c.youngs_modulus < 4.0 * 3.0e9);
        assert!((c.density - (1062.5 * v + 1200.0 * (1.0 - v))).abs() < 1e-12);
    }

    #[test]
    fn volume_fraction_inverts_weight_fraction() {
        let v = volume_fraction(0.01, 1062.5, 1200.0);
        let g_back = v * 1062.5 / (v * 1062.5 + (1.0 - v) * 1200.0);
        assert!((g_back - 0.01).abs() < 1e-15);
    }
}
