//! The simply supported sine basis W_ij = sin(i pi x / a) sin(j pi y / b)
//! (MODEL.md section 2).

use std::f64::consts::PI;

/// The sine modes of a simply supported a x b plate, `mx` along x (the flow)
/// and `my` along y. Mode index `n = (i - 1) * my + (j - 1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineBasis {
    /// Plate length a along the flow (m).
    pub a: f64,
    /// Plate width b (m).
    pub b: f64,
    /// Number of half-waves kept along x.
    pub mx: usize,
    /// Number of half-waves kept along y.
    pub my: usize,
}

impl SineBasis {
    /// Number of modes N = mx * my.
    pub fn len(&self) -> usize {
        self.mx * self.my
    }
    /// True when the basis holds no mode.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The (i, j) half-wave numbers of mode `n` (both 1-based).
    pub fn label(&self, n: usize) -> (usize, usize) {
        (n / self.my + 1, n % self.my + 1)
    }
    /// Mode index of half-wave numbers (i, j).
    pub fn index(&self, i: usize, j: usize) -> usize {
        (i - 1) * self.my + (j - 1)
    }
    /// Wave number alpha_i = i pi / a.
    pub fn alpha(&self, i: usize) -> f64 {
        i as f64 * PI / self.a
    }
    /// Wave number beta_j = j pi / b.
    pub fn beta(&self, j: usize) -> f64 {
        j as f64 * PI / self.b
    }
    /// Values W_n(x, y) of every mode at one point (the sensor row W(x0, y0)^T).
    pub fn values_at(&self, x: f64, y: f64) -> Vec<f64> {
        (0..self.len())
            .map(|n| {
                let (i, j) = self.label(n);
                (self.alpha(i) * x).sin() * (self.beta(j) * y).sin()
            })
            .collect()
    }
}
