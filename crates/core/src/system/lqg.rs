//! LQG control of the aeroelastic system (docs/control.md): the design on
//! a reduced modal model, and the closed loop of any system with the
//! designed compensator.
//!
//! In the scaled state z = [Omega q; q_t] and time tau = omega_1 t of
//! [`AeroelasticSystem::state_matrix`], the patches' voltages V and the
//! sensors' readings y enter as
//!
//! ```text
//! z_tau = A(Ma) z + B V,   B = [0; -Phi^T K2] / omega_1,
//! y     = C z,             C = S^T Phi Omega^-1 [I 0]
//! ```
//!
//! (the plate feels + K2 V in M r_tt + ... + K r + K2 V = 0, MODEL.md
//! section 13; S holds the sensor rows). The design model is the lowest
//! `control.lqg.modes` = r structural modes at the design Mach number:
//! A_r, B_r, C_r, the rows and columns of those modes. Then
//!
//! ```text
//! LQR:          K = R^-1 B_r^T X,  A_r^T X + X A_r - X B_r R^-1 B_r^T X + Q = 0
//! Kalman:       L = P C_r^T V^-1,  A_r P + P A_r^T - P C_r^T V^-1 C_r P + G W G^T = 0,  G = [0; I]
//! compensator:  x_tau = (A_r - B_r K - L C_r) x + L y,   V = -K x
//! ```
//!
//! written in seconds ([`Compensator`]), joins any system of the same
//! structure:
//!
//! ```text
//! d/dtau [z; x] = [A(Ma), B C_c; L C, A_c / omega_1] [z; x]
//! ```
//!
//! On the design model at the design Mach number its eigenvalues are those
//! of A_r - B_r K and A_r - L C_r (the separation principle).

use crate::discretization::Matrices;
use crate::error::{Error, Result};
use crate::linalg::op::Op;
use crate::linalg::riccati::{care, Riccati};
use crate::model::compensator::Compensator;
use crate::model::control::Lqg;
use crate::system::aeroelastic::AeroelasticSystem;
use faer::sparse::Triplet;
use faer::Mat;

/// An LQG design and the parts that check it.
#[derive(Debug, Clone)]
pub struct LqgDesign {
    /// The compensator in seconds.
    pub compensator: Compensator,
    /// A_r: the design model's scaled state matrix at the design Mach number (2r x 2r).
    pub a: Mat<f64>,
    /// B_r (2r x p).
    pub b: Mat<f64>,
    /// C_r (p x 2r).
    pub c: Mat<f64>,
    /// Q = state_weight I.
    pub q: Mat<f64>,
    /// R = control_weight I.
    pub r: Mat<f64>,
    /// G W G^T = process_noise [0 0; 0 I].
    pub w: Mat<f64>,
    /// V = sensor_noise I.
    pub v: Mat<f64>,
    /// The regulator's Riccati solution X and gain K = R^-1 B_r^T X.
    pub regulator: Riccati,
    /// The estimator's Riccati solution P (its `gain` is L^T).
    pub estimator: Riccati,
    /// L = P C_r^T V^-1 (2r x p).
    pub estimator_gain: Mat<f64>,
    /// The time scale omega_1 (rad/s) of the scaled coordinates.
    pub time_scale: f64,
}

impl AeroelasticSystem {
    /// B of the scaled state (2N x p, module docs): patch k's voltage as a
    /// modal force, -Phi^T K2_k / omega_1 on the velocity rows.
    pub fn input_matrix(&self) -> Mat<f64> {
        let n = self.dof();
        let k2 = &self.assembled().k2;
        let columns = Mat::from_fn(self.assembled().dof(), k2.len(), |c, k| k2[k][c]);
        let modal = self.modes().phi.transpose() * columns * faer::Scale(-1.0 / self.time_scale());
        Mat::from_fn(2 * n, k2.len(), |row, k| if row < n { 0.0 } else { modal[(row - n, k)] })
    }

    /// C of the scaled state (p x 2N, module docs): sensor j's reading
    /// s_j^T Phi q = sum_i (s_j^T Phi)_i z_i / Omega_i.
    pub fn output_matrix(&self) -> Mat<f64> {
        let n = self.dof();
        let sensors = &self.assembled().sensors;
        let rows = Mat::from_fn(sensors.len(), self.assembled().dof(), |j, c| sensors[j][c]);
        let modal = rows * &self.modes().phi;
        let w = &self.modes().omega;
        Mat::from_fn(sensors.len(), 2 * n, |j, col| if col < n { modal[(j, col)] / w[col] } else { 0.0 })
    }

    /// This system joined with `comp` ([`Joined`]): its Mach-independent
    /// couplings formed once for every Mach number a search asks.
    pub(crate) fn joined<'a>(&'a self, comp: &Compensator) -> Joined<'a> {
        let s = 1.0 / self.time_scale();
        Joined {
            sys: self,
            bc: self.input_matrix() * &comp.c,
            lc: &comp.b * self.output_matrix() * faer::Scale(s),
            ac: &comp.a * faer::Scale(s),
        }
    }

    /// The closed loop's scaled state matrix at `mach` with the model's
    /// compensator (module docs: 2N + n_c states); the open loop's
    /// [`Self::state_matrix`] without one.
    pub fn closed_loop_matrix(&self, mach: f64) -> Mat<f64> {
        let p = self.piston(mach);
        match self.model().compensator() {
            Some(comp) => self.joined(comp).state(p.zeta, p.mu),
            None => self.state_matrix(mach),
        }
    }

    /// This system with its model's LQG compensator designed
    /// ([`design`]) when the case asks for one and it is not designed yet.
    pub(crate) fn with_designed_compensator(self) -> Result<Self> {
        match (self.model().lqg(), self.model().compensator()) {
            (Some(l), None) => {
                let d = design(&self, l)?;
                let model = self.model().with_compensator(std::sync::Arc::new(d.compensator));
                Ok(self.with_model(model))
            }
            _ => Ok(self),
        }
    }
}

/// The LQG design of `lqg` on the lowest `lqg.modes` structural modes of
/// `sys` (module docs), at `lqg.mach` or, without it, at the open-loop
/// critical Mach number of those modes. Errors name the key: too many
/// design modes for the system, a design model that does not flutter in
/// the searched range (give `control.lqg.mach`), a Riccati equation
/// without a stabilising solution (an unstable mode the patches cannot
/// move or the sensors cannot see).
pub fn design(sys: &AeroelasticSystem, lqg: &Lqg) -> Result<LqgDesign> {
    let n = sys.dof();
    let r = lqg.modes;
    if r > n {
        return Err(Error::invalid(
            "control.lqg.modes",
            r,
            format!("is more than the {n} structural modes the analysis keeps (modes.retained)"),
        ));
    }
    let mach = match lqg.mach {
        Some(m) => m,
        None => {
            // The open loop of the design model, whatever compensator `sys` carries.
            let open = sys.clone().with_model(sys.model().without_compensator());
            let small = if r < n { open.truncated(r)? } else { open };
            let f = small.critical_mach_search_only()?;
            match (f.status.is_crossing(), f.modal_mach.or(f.critical_mach)) {
                (true, Some(m)) => m,
                _ => {
                    return Err(Error::invalid(
                        "control.lqg.mach",
                        "unset",
                        format!(
                            "the design model ({r} modes) has no open-loop critical Mach number in the searched \
                             range (status {}); give the design Mach number",
                            f.status.as_str()
                        ),
                    ))
                }
            }
        }
    };
    AeroelasticSystem::check_mach(mach).map_err(|_| Error::invalid("control.lqg.mach", mach, "must be above 1"))?;
    let p = sys.piston(mach);
    let idx: Vec<usize> = (0..r).collect();
    let a = sys.scaled_state(&idx, p.zeta, p.mu);
    let (bn, cn) = (sys.input_matrix(), sys.output_matrix());
    let np = bn.ncols();
    // The rows (columns) of the design modes: z_i and z_{N+i}, i < r.
    let full = |i: usize| if i < r { i } else { n + i - r };
    let b = Mat::from_fn(2 * r, np, |i, k| bn[(full(i), k)]);
    let c = Mat::from_fn(np, 2 * r, |j, i| cn[(j, full(i))]);
    let q = Mat::from_fn(2 * r, 2 * r, |i, j| if i == j { lqg.state_weight } else { 0.0 });
    let rw = Mat::from_fn(np, np, |i, j| if i == j { lqg.control_weight } else { 0.0 });
    let w = Mat::from_fn(2 * r, 2 * r, |i, j| if i == j && i >= r { lqg.process_noise } else { 0.0 });
    let v = Mat::from_fn(np, np, |i, j| if i == j { lqg.sensor_noise } else { 0.0 });
    let named = |what: &str, e: Error| {
        Error::invalid("control.lqg", format!("{r} modes at Ma {mach}"), format!("the {what} Riccati equation: {e}"))
    };
    let regulator = care(&a, &b, &q, &rw).map_err(|e| named("regulator's", e))?;
    let estimator =
        care(&a.transpose().to_owned(), &c.transpose().to_owned(), &w, &v).map_err(|e| named("estimator's", e))?;
    let gain = &regulator.gain;
    let estimator_gain = estimator.gain.transpose().to_owned();
    let ac = &a - &b * gain - &estimator_gain * &c;
    let ts = sys.time_scale();
    let compensator = Compensator {
        a: ac * faer::Scale(ts),
        b: &estimator_gain * faer::Scale(ts),
        c: gain * faer::Scale(-1.0),
        design_mach: mach,
        design_modes: r,
    };
    Ok(LqgDesign { compensator, a, b, c, q, r: rw, w, v, regulator, estimator, estimator_gain, time_scale: ts })
}

/// The whole discretization's operators joined with `comp` (physical
/// time): the unknowns [r; x] of T(s) = s^2 M' + s C' + K' with
///
/// ```text
/// M' = [M 0; 0 0],  C' = [mu Ad + Cp, 0; 0, I],
/// K' = [K + Kp + zeta Ax, K2 C_c; -B_c S^T, -A_c]
/// ```
///
/// so that T(s) [r; x] = 0 holds the plate's equations with V = C_c x
/// and the compensator's s x = A_c x + B_c S^T r. The border sits in Kp
/// and Cp (the terms of weight 1 and s in
/// [`crate::analysis::refine::terms`]), so the whole-space Newton of
/// [`crate::analysis::refine::Pencil`] runs on it unchanged. The
/// coordinates past N are marked as not w, labelled (0, 0).
pub fn joined_matrices(m: &Matrices, comp: &Compensator) -> Matrices {
    let (n, nc) = (m.dof(), comp.order());
    let none: Vec<Triplet<usize, usize, f64>> = Vec::new();
    let mut kp = Vec::new();
    for (k, k2) in m.k2.iter().enumerate() {
        for (i, &u) in k2.iter().enumerate().filter(|x| *x.1 != 0.0) {
            for j in 0..nc {
                kp.push(Triplet::new(i, n + j, u * comp.c[(k, j)]));
            }
        }
    }
    for (k, s) in m.sensors.iter().enumerate() {
        for (col, &v) in s.iter().enumerate().filter(|x| *x.1 != 0.0) {
            for j in 0..nc {
                kp.push(Triplet::new(n + j, col, -comp.b[(j, k)] * v));
            }
        }
    }
    for i in 0..nc {
        for j in 0..nc {
            kp.push(Triplet::new(n + i, n + j, -comp.a[(i, j)]));
        }
    }
    let identity: Vec<_> = (0..nc).map(|j| Triplet::new(n + j, n + j, 1.0)).collect();
    let pad = |v: &Vec<f64>| v.iter().copied().chain(std::iter::repeat_n(0.0, nc)).collect::<Vec<f64>>();
    let zero = || {
        if m.is_sparse() {
            Op::Sparse(crate::linalg::op::sparse_from(n, &none))
        } else {
            Op::Dense(Mat::zeros(n, n))
        }
    };
    Matrices {
        m: m.m.bordered(nc, &none),
        k: m.k.bordered(nc, &none),
        kg: m.kg.as_ref().map(|g| g.bordered(nc, &none)),
        mp: m.mp.bordered(nc, &none),
        kp: m.kp.bordered(nc, &kp),
        cp: Some(m.cp.clone().unwrap_or_else(zero).bordered(nc, &identity)),
        ax: m.ax.bordered(nc, &none),
        ad: m.ad.bordered(nc, &none),
        k2: m.k2.iter().map(pad).collect(),
        sensors: m.sensors.iter().map(pad).collect(),
        f: pad(&m.f),
        labels: m.labels.iter().copied().chain(std::iter::repeat_n((0, 0), nc)).collect(),
        is_w: m.is_w.iter().copied().chain(std::iter::repeat_n(false, nc)).collect(),
        mode_labels: m.mode_labels.clone(),
    }
}

/// The eigenvalues (1/s) of a joined system and, when asked for, the modal
/// part of each eigenvector.
pub(crate) type JoinedModes = (Vec<faer::c64>, Option<Vec<Vec<faer::c64>>>);

/// A system joined with a compensator (module docs), its couplings formed
/// once: B C_c, L C / omega_1 and A_c / omega_1 in the scaled time.
pub(crate) struct Joined<'a> {
    sys: &'a AeroelasticSystem,
    bc: Mat<f64>,
    lc: Mat<f64>,
    ac: Mat<f64>,
}

impl Joined<'_> {
    /// The joined scaled state matrix at piston coefficients zeta (Pa) and
    /// mu (Pa s/m): (2N + n_c) square, eigenvalues lambda / omega_1.
    pub(crate) fn state(&self, zeta: f64, mu: f64) -> Mat<f64> {
        let n2 = 2 * self.sys.dof();
        let a = self.sys.scaled_state(&(0..self.sys.dof()).collect::<Vec<_>>(), zeta, mu);
        let nc = self.ac.nrows();
        Mat::from_fn(n2 + nc, n2 + nc, |r, c| match (r < n2, c < n2) {
            (true, true) => a[(r, c)],
            (true, false) => self.bc[(r, c - n2)],
            (false, true) => self.lc[(r - n2, c)],
            (false, false) => self.ac[(r - n2, c - n2)],
        })
    }

    /// The eigenvalues lambda (1/s, all of them) of [`Self::state`] and,
    /// with `vectors`, the modal part q of each eigenvector (q_i = z_i /
    /// Omega_i, i < N; entry k for eigenvalue k), with the state matrix
    /// they are of.
    pub(crate) fn modes(&self, zeta: f64, mu: f64, vectors: bool) -> Result<(JoinedModes, Mat<f64>)> {
        let a = self.state(zeta, mu);
        let (values, vecs) = crate::linalg::eigen::real_eigen(a.as_ref(), vectors)?;
        let ts = self.sys.time_scale();
        let w = &self.sys.modes().omega;
        let q = vecs.map(|v| {
            (0..v.ncols())
                .map(|k| (0..self.sys.dof()).map(|i| v[(i, k)] / w[i]).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        });
        Ok(((values.into_iter().map(|z| z * ts).collect(), q), a))
    }
}
