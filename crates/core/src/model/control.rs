//! Feedback through the patches (MODEL.md sections 5 and 13). Patch k
//! drives the voltage
//!
//! ```text
//! V_k = sum_j [Kd_kj s_j^T r + Kv_kj s_j^T r_t - Ka_kj s_j^T r_tt]
//! ```
//!
//! from the sensor rows s_j, which adds to the equations of motion the
//! active stiffness Kp = sum Kd_kj K2_k s_j^T, the active damping
//! Cp = sum Kv_kj K2_k s_j^T and the active mass Mp = -sum Ka_kj K2_k s_j^T.
//! With one patch and a point sensor this is the paper's law
//! V0 = Kd w(x0, y0) - Ka w_tt(x0, y0) (section 5); the gain matrices are
//! diagonal unless `[control]` gives cross-feedback.
//!
//! Sign convention: with e31 > 0 and a top-bonded patch, K2 of the (1,1)
//! mode is negative and a point sensor's W > 0 there; positive Kd and Ka
//! then both raise the critical Mach number (the paper's conclusions
//! (1)-(4)), while Kd softens the (1,1) mode. A strain sensor (s_k = K2_k,
//! the patch's own strain) makes Kp = Kd K2 K2^T and Cp = Kv K2 K2^T
//! symmetric positive semi-definite for positive gains: they only add
//! stiffness and damping.

use crate::linalg::op::{sparse_from, Op};
use faer::sparse::{SparseColMat, Triplet};
use faer::Mat;

/// What patch k's voltage law reads: the row s_k of MODEL.md section 13.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sensor {
    /// w at a point (x, y) (m): s_k = W(x, y). Not collocated in the
    /// energy sense: Kp, Cp, Mp are not symmetric and can destabilise high
    /// modes (spillover).
    Point([f64; 2]),
    /// The patch's own strain: s_k = K2_k (a self-sensing actuator, the
    /// dual and truly collocated sensor).
    Strain,
}

/// The validated feedback law of every patch: one sensor per patch and the
/// gain matrices `G[k][j]` (patch k's voltage per unit reading of sensor j).
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    /// The sensor of each patch, in the patches' order.
    pub sensors: Vec<Sensor>,
    /// Displacement gains Kd_kj (V/m for a point sensor).
    pub kd: Vec<Vec<f64>>,
    /// Velocity gains Kv_kj (V s/m for a point sensor).
    pub kv: Vec<Vec<f64>>,
    /// Acceleration gains Ka_kj (V s^2/m for a point sensor).
    pub ka: Vec<Vec<f64>>,
    /// With `control.kind = "lqg"`: the LQG design's settings. The static
    /// gains are then all zero, and every patch's voltage comes from the
    /// designed compensator ([`crate::model::compensator::Compensator`]).
    pub lqg: Option<Lqg>,
}

/// The settings of an LQG controller (docs/control.md): LQR state feedback
/// and a Kalman estimator, both designed on the scaled modal state
/// z = [Omega q; q_t] of the lowest `modes` structural modes at the Mach
/// number `mach`,
///
/// ```text
/// LQR:    J = int (z^T Q z + V^T R V) dt,   Q = state_weight I,  R = control_weight I
/// Kalman: z_t = A z + B V + G w,  y = C z + v,   E[w w^T] = process_noise I,  E[v v^T] = sensor_noise I
/// ```
///
/// with G = [0; I] (the disturbance enters as modal forces).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lqg {
    /// Structural modes of the design model (the compensator's order is twice this).
    pub modes: usize,
    /// Design Mach number; `None`: the design model's own open-loop critical Mach number.
    pub mach: Option<f64>,
    /// q of Q = q I.
    pub state_weight: f64,
    /// r of R = r I (per V^2).
    pub control_weight: f64,
    /// w of W = w I.
    pub process_noise: f64,
    /// v of V = v I (per squared sensor unit).
    pub sensor_noise: f64,
}

impl Control {
    /// The paper's law on one patch: V0 = kd w(x0, y0) - ka w_tt(x0, y0).
    pub fn single(kd: f64, ka: f64, sensor: [f64; 2]) -> Self {
        Control {
            sensors: vec![Sensor::Point(sensor)],
            kd: vec![vec![kd]],
            kv: vec![vec![0.0]],
            ka: vec![vec![ka]],
            lqg: None,
        }
    }

    /// Number of patches the law drives.
    pub fn patches(&self) -> usize {
        self.sensors.len()
    }

    /// Whether any gain is nonzero or an LQG controller acts (a closed loop).
    pub fn is_active(&self) -> bool {
        self.lqg.is_some() || [&self.kd, &self.kv, &self.ka].iter().any(|g| nonzero(g))
    }

    /// Whether any velocity gain is nonzero (an active damping matrix).
    pub fn has_damping(&self) -> bool {
        nonzero(&self.kv)
    }

    /// Whether any acceleration gain is nonzero (an active mass matrix).
    pub fn has_mass(&self) -> bool {
        nonzero(&self.ka)
    }

    /// Whether sensor `j` is read by any nonzero gain or by an LQG
    /// controller's estimator (it then enters the equations of motion).
    pub fn sensor_used(&self, j: usize) -> bool {
        self.lqg.is_some() || [&self.kd, &self.kv, &self.ka].iter().any(|g| g.iter().any(|row| row[j] != 0.0))
    }
}

/// The sensor rows s_k of `c` in a discretization: `point(x, y)` gives
/// W(x, y) (MODEL.md section 13), a strain sensor reads K2_k.
pub fn sensor_rows(c: &Control, k2: &[Vec<f64>], point: impl Fn(f64, f64) -> Vec<f64>) -> Vec<Vec<f64>> {
    c.sensors
        .iter()
        .enumerate()
        .map(|(k, s)| match s {
            Sensor::Point(p) => point(p[0], p[1]),
            Sensor::Strain => k2[k].clone(),
        })
        .collect()
}

fn nonzero(g: &[Vec<f64>]) -> bool {
    g.iter().flatten().any(|&v| v != 0.0)
}

/// sum_kj G_kj s K2_k s_j^T (dense): the active matrix of one gain matrix,
/// `sign` = +1 for Kp and Cp, -1 for Mp. Each term is evaluated as
/// `(sign G_kj K2_k[i]) s_j[l]`, so one patch gives s G K2 s^T to the bit.
pub fn active_matrix(sign: f64, gains: &[Vec<f64>], k2: &[Vec<f64>], sensors: &[Vec<f64>]) -> Mat<f64> {
    let n = k2.first().map_or(0, Vec::len);
    let mut out = Mat::<f64>::zeros(n, n);
    for (k, row) in gains.iter().enumerate() {
        for (j, &g) in row.iter().enumerate().filter(|x| *x.1 != 0.0) {
            let (u, v) = (&k2[k], &sensors[j]);
            for c in 0..n {
                if v[c] == 0.0 {
                    continue;
                }
                for r in 0..n {
                    out[(r, c)] += sign * g * u[r] * v[c];
                }
            }
        }
    }
    out
}

/// [`active_matrix`] written sparse: sum_kj sign G_kj K2_k s_j^T with only
/// the nonzero products stored (n x n).
pub fn active_sparse(
    sign: f64,
    gains: &[Vec<f64>],
    k2: &[Vec<f64>],
    sensors: &[Vec<f64>],
    n: usize,
) -> SparseColMat<usize, f64> {
    let mut trip = Vec::new();
    for (k, row) in gains.iter().enumerate() {
        for (j, &g) in row.iter().enumerate().filter(|x| *x.1 != 0.0) {
            for (i, &a) in k2[k].iter().enumerate().filter(|x| *x.1 != 0.0) {
                for (l, &b) in sensors[j].iter().enumerate().filter(|x| *x.1 != 0.0) {
                    trip.push(Triplet::new(i, l, sign * g * a * b));
                }
            }
        }
    }
    sparse_from(n, &trip)
}

/// The active matrix of one gain matrix as an [`Op`] of n coordinates,
/// sparse ([`active_sparse`]) or dense ([`active_matrix`]; zeros when
/// there are no patches).
pub fn active_op(sign: f64, gains: &[Vec<f64>], k2: &[Vec<f64>], sensors: &[Vec<f64>], n: usize, sparse: bool) -> Op {
    if sparse {
        Op::Sparse(active_sparse(sign, gains, k2, sensors, n))
    } else if k2.is_empty() {
        Op::Dense(Mat::zeros(n, n))
    } else {
        Op::Dense(active_matrix(sign, gains, k2, sensors))
    }
}

/// Active stiffness Kp = sum Kd_kj K2_k s_j^T (MODEL.md section 13).
pub fn active_stiffness(c: &Control, k2: &[Vec<f64>], sensors: &[Vec<f64>]) -> Mat<f64> {
    active_matrix(1.0, &c.kd, k2, sensors)
}

/// Active damping Cp = sum Kv_kj K2_k s_j^T (MODEL.md section 13).
pub fn active_damping(c: &Control, k2: &[Vec<f64>], sensors: &[Vec<f64>]) -> Mat<f64> {
    active_matrix(1.0, &c.kv, k2, sensors)
}

/// Active mass Mp = -sum Ka_kj K2_k s_j^T (MODEL.md section 13).
pub fn active_mass(c: &Control, k2: &[Vec<f64>], sensors: &[Vec<f64>]) -> Mat<f64> {
    active_matrix(-1.0, &c.ka, k2, sensors)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_patch_is_the_rank_one_law() {
        let k2 = vec![vec![1.5, -2.0, 0.25]];
        let w0 = vec![vec![0.5, 0.0, -3.0]];
        let c = Control::single(7.0, 0.1, [0.0, 0.0]);
        let kp = active_stiffness(&c, &k2, &w0);
        let mp = active_mass(&c, &k2, &w0);
        for r in 0..3 {
            for s in 0..3 {
                assert_eq!(kp[(r, s)], 7.0 * k2[0][r] * w0[0][s]);
                assert_eq!(mp[(r, s)], -0.1 * k2[0][r] * w0[0][s]);
            }
        }
        assert!(!c.has_damping() && c.has_mass() && c.is_active());
    }

    #[test]
    fn cross_gains_add_their_terms() {
        let k2 = vec![vec![1.0, 0.0], vec![0.0, 2.0]];
        let s = vec![vec![0.0, 1.0], vec![3.0, 0.0]];
        let c = Control {
            sensors: vec![Sensor::Strain; 2],
            kd: vec![vec![0.0, 5.0], vec![0.0, 0.0]],
            kv: vec![vec![0.0; 2]; 2],
            ka: vec![vec![0.0; 2]; 2],
            lqg: None,
        };
        // Only G_12: 5 K2_1 s_2^T = 5 [1, 0]^T [3, 0].
        let kp = active_stiffness(&c, &k2, &s);
        assert_eq!((kp[(0, 0)], kp[(0, 1)], kp[(1, 0)], kp[(1, 1)]), (15.0, 0.0, 0.0, 0.0));
        assert!(c.sensor_used(1) && !c.sensor_used(0));
    }
}
