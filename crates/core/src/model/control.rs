//! Collocated displacement and acceleration feedback through the patch
//! (MODEL.md section 5): V0 = Kd w(x0, y0) - Ka w_tt(x0, y0), which adds the
//! rank-one active stiffness Kp = Kd K2 W0^T and active mass Mp = -Ka K2 W0^T.
//!
//! Sign convention: with e31 > 0 and a top-bonded patch, K2 of the (1,1)
//! mode is negative; positive Kd and Ka then both raise the critical Mach
//! number (the paper's conclusions (1)-(4)).

use faer::Mat;

/// Feedback law V0 = kd w(x0, y0) - ka w_tt(x0, y0) (MODEL.md section 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// Displacement gain Kd (V/m).
    pub kd: f64,
    /// Acceleration gain Ka (V s^2/m).
    pub ka: f64,
    /// Collocated sensor/actuator point (x0, y0) (m).
    pub sensor: [f64; 2],
}

/// Outer product u v^T scaled by s.
fn rank_one(s: f64, u: &[f64], v: &[f64]) -> Mat<f64> {
    Mat::from_fn(u.len(), v.len(), |i, j| s * u[i] * v[j])
}

/// Active stiffness Kp = Kd K2 W(x0, y0)^T.
pub fn active_stiffness(kd: f64, k2: &[f64], w0: &[f64]) -> Mat<f64> {
    rank_one(kd, k2, w0)
}

/// Active mass Mp = -Ka K2 W(x0, y0)^T.
pub fn active_mass(ka: f64, k2: &[f64], w0: &[f64]) -> Mat<f64> {
    rank_one(-ka, k2, w0)
}
