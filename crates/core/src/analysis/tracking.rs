//! Branch tracking: the eigenvalues lambda = eta + i omega of the
//! aeroelastic system (MODEL.md section 6) followed from one Mach number to
//! the next, so that one branch is one physical mode (the curves of the
//! paper's Figs. 5, 8, 11, 14), not the k-th eigenvalue in sorted order.
//!
//! # The rule
//! Of each conjugate pair only the member with Im(lambda) >= 0 is kept (the
//! N eigenvalues of largest imaginary part). Each is described by its
//! modal coordinates q (the structural-mode amplitudes,
//! [`AeroelasticSystem::modal_of_state`]), normalised. At the first Mach
//! number the branches are matched to the structural modes (the unit
//! vectors e_k of the modal coordinates), so branch k *starts as*
//! structural mode k and carries its (p, q) label. From one Mach number to
//! the next, branch i and eigenvalue j are paired by an optimal assignment
//! (Hungarian algorithm) minimising
//!
//! ```text
//! cost_ij = (1 - MAC_ij) + |lambda_pred,i - lambda_j| / (|lambda_pred,i| + omega_1)
//! ```
//!
//! with MAC_ij = |q_i^H q_j|^2 / (|q_i|^2 |q_j|^2) the modal assurance
//! criterion (eigenvector correlation) and lambda_pred the linear
//! extrapolation of the branch from its last two points. The correlation
//! decides wherever the modes differ in shape (a crossing of frequencies of
//! modes that do not interact); the eigenvalue term decides between modes
//! of nearly the same shape (at a coalescence, where the two eigenvectors
//! merge).
//!
//! With an LQG compensator of order n_c the closed loop has N + n_c / 2
//! eigenvalues of Im >= 0 to choose from (the compensator's own among
//! them): the N structural branches are tracked by the same rule over all
//! of them (the assignment is rectangular; the candidates no branch takes
//! are left out), so a sweep follows the structural modes of the closed
//! loop.
//!
//! The assignment is computed cheaply when it is unambiguous: since
//! 1 - MAC >= 0, the eigenvalue term bounds cost_ij from below, so each
//! branch's least-cost eigenvalue is found by correlating only the candidates
//! whose eigenvalue term is below the best cost so far; when those least-cost
//! eigenvalues are all different (and strict minima) they are the optimal
//! assignment, and the Hungarian algorithm runs only when they clash.

use crate::error::{Error, Result};
use crate::system::aeroelastic::AeroelasticSystem;
use faer::c64;

/// One tracked branch: the eigenvalue of one physical mode along the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Index of the structural mode it starts as (0 = lowest).
    pub start_mode: usize,
    /// Dominant sine half-wave numbers (p, q) of that structural mode.
    pub label: (usize, usize),
    /// lambda (1/s) at each Mach number of the sweep, Im >= 0.
    pub values: Vec<c64>,
}

/// The JSON form of a branch: `branch` (its structural mode's index),
/// `p`, `q`, and per Mach number `real`, `imag` (1/s) and `frequency_hz`.
impl serde::Serialize for Branch {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let part = |f: fn(&c64) -> f64| self.values.iter().map(f).collect::<Vec<f64>>();
        let mut map = ser.serialize_map(Some(6))?;
        map.serialize_entry("branch", &self.start_mode)?;
        map.serialize_entry("p", &self.label.0)?;
        map.serialize_entry("q", &self.label.1)?;
        map.serialize_entry("real", &part(|v| v.re))?;
        map.serialize_entry("imag", &part(|v| v.im))?;
        map.serialize_entry("frequency_hz", &part(|v| v.im / (2.0 * std::f64::consts::PI)))?;
        map.end()
    }
}

/// The tracked eigenvalues over a Mach sweep (serialized as `mach` and
/// `branches`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BranchSweep {
    /// The Mach numbers, in the order given.
    pub mach: Vec<f64>,
    /// One branch per structural mode kept, ordered by `start_mode`.
    pub branches: Vec<Branch>,
}

impl BranchSweep {
    /// The first Mach number of the sweep at which some branch has
    /// Re(lambda) > 0, linearly interpolated between the last stable and the
    /// first unstable sample, with that branch's index. `None` when every
    /// sample is stable (or the first already is not).
    pub fn first_crossing(&self) -> Option<(f64, usize)> {
        for k in 1..self.mach.len() {
            let hit = self
                .branches
                .iter()
                .enumerate()
                .filter(|(_, b)| b.values[k].re > 0.0 && b.values[k - 1].re <= 0.0)
                .map(|(i, b)| {
                    let (g0, g1) = (b.values[k - 1].re, b.values[k].re);
                    let t = if g1 > g0 { -g0 / (g1 - g0) } else { 0.0 };
                    (self.mach[k - 1] + t * (self.mach[k] - self.mach[k - 1]), i)
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if hit.is_some() {
                return hit;
            }
        }
        None
    }
}

/// One Mach number's eigenvalues (Im >= 0 member of each pair) and their
/// normalised modal coordinates: the N of largest imaginary part, or with
/// an LQG compensator of order n_c (the closed loop's 2N + n_c
/// eigenvalues) the N + n_c / 2 of largest imaginary part, each with the
/// modal part of its eigenvector.
fn upper_half(sys: &AeroelasticSystem, mach: f64) -> Result<(Vec<c64>, Vec<Vec<c64>>)> {
    let sp = sys.spectrum(mach, true)?;
    let vecs = sp.vectors.ok_or_else(|| Error::Internal("the eigen-solver returned no eigenvectors".into()))?;
    let n = sys.dof() + sys.model().compensator().map_or(0, |c| c.order() / 2);
    let mut idx: Vec<usize> = (0..sp.values.len()).collect();
    idx.sort_by(|&a, &b| sp.values[b].im.total_cmp(&sp.values[a].im).then(sp.values[b].re.total_cmp(&sp.values[a].re)));
    idx.truncate(n);
    let mut values = Vec::with_capacity(n);
    let mut modal = Vec::with_capacity(n);
    for &j in &idx {
        let y: Vec<c64> = (0..vecs.nrows()).map(|r| vecs[(r, j)]).collect();
        let mut q = sys.modal_of_state(&y);
        let norm = q.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if !norm.is_finite() {
            return Err(Error::NonFinite { what: format!("eigenvector at Mach {}", crate::error::num(mach)) });
        }
        if norm <= 0.0 {
            let what = format!("eigenvector at Mach {} (its modal part is zero)", crate::error::num(mach));
            return Err(Error::RankDeficient { what, column: j });
        }
        q.iter_mut().for_each(|z| *z /= norm);
        values.push(sp.values[j]);
        modal.push(q);
    }
    Ok((values, modal))
}

/// MAC of two normalised vectors.
fn mac(a: &[c64], b: &[c64]) -> f64 {
    let dot: c64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    dot.norm_sqr()
}

impl AeroelasticSystem {
    /// Track the eigenvalue branches over the Mach numbers `machs` (in the
    /// order given; a sweep is normally ascending with a small step). See
    /// the module docs for the rule. One eigen-solve with eigenvectors per
    /// Mach number.
    /// Every Mach number must pass [`AeroelasticSystem::check_mach`];
    /// otherwise an input error naming `mach`.
    pub fn track_branches(&self, machs: &[f64]) -> Result<BranchSweep> {
        if machs.is_empty() {
            return Err(Error::invalid("mach", "[]", "no Mach numbers to sweep"));
        }
        for &m in machs {
            Self::check_mach(m)?;
        }
        self.model().check_cost(&crate::system::cost::Request::Sweep { points: machs.len() })?;
        let n = self.dof();
        let omega_1 = self.time_scale();
        let mut branches: Vec<Branch> = (0..n)
            .map(|k| Branch { start_mode: k, label: self.modes().labels[k], values: Vec::with_capacity(machs.len()) })
            .collect();
        // Reference shapes: the structural modes themselves.
        let mut shapes: Vec<Vec<c64>> =
            (0..n).map(|k| (0..n).map(|i| c64::new(if i == k { 1.0 } else { 0.0 }, 0.0)).collect()).collect();
        for (step, &mach) in machs.iter().enumerate() {
            // With an LQG compensator there are more candidates than
            // branches (the compensator's own eigenvalues): the N structural
            // branches take their best N of them.
            let (values, modal) = upper_half(self, mach)?;
            let m = values.len();
            // The eigenvalue term of every pair (cheap) bounds its cost from below.
            let near: Vec<Vec<f64>> = (0..n)
                .map(|i| {
                    let b = &branches[i].values;
                    let pred = match step {
                        0 => c64::new(0.0, self.modes().omega[i]),
                        1 => b[0],
                        _ => b[step - 1] * 2.0 - b[step - 2],
                    };
                    let scale = pred.norm() + omega_1;
                    (0..m).map(|j| (pred - values[j]).norm() / scale).collect()
                })
                .collect();
            let cost_of = |i: usize, j: usize| (1.0 - mac(&shapes[i], &modal[j])) + near[i][j];
            let assign = match row_minima(&near, cost_of) {
                Some(a) => a,
                // Rows past N (the candidates no branch takes) cost nothing.
                None => hungarian(
                    &(0..m)
                        .map(|i| (0..m).map(|j| if i < n { cost_of(i, j) } else { 0.0 }).collect())
                        .collect::<Vec<_>>(),
                )
                .into_iter()
                .take(n)
                .collect(),
            };
            for (i, &j) in assign.iter().enumerate() {
                branches[i].values.push(values[j]);
                shapes[i] = modal[j].clone();
            }
        }
        Ok(BranchSweep { mach: machs.to_vec(), branches })
    }
}

/// The assignment of each row to its column of least cost, when those
/// columns are all different and each row's least cost is strictly below
/// its others: then it is the optimal assignment ([`hungarian`] would return
/// it), found without the O(n^3) algorithm. `cost(i, j)` is evaluated only
/// for candidate pairs: those whose lower bound `bound[i][j]` (here the
/// eigenvalue term, since 1 - MAC >= 0) is below the row's best cost so far.
/// `None` when two rows want the same column or a row has a tie.
fn row_minima(bound: &[Vec<f64>], cost: impl Fn(usize, usize) -> f64) -> Option<Vec<usize>> {
    let columns = bound.first().map_or(0, Vec::len);
    let mut taken = vec![false; columns];
    let mut out = Vec::with_capacity(bound.len());
    for row in bound {
        let i = out.len();
        let mut order: Vec<usize> = (0..columns).collect();
        order.sort_by(|&a, &b| row[a].total_cmp(&row[b]));
        let (mut best, mut best_j, mut second) = (f64::INFINITY, usize::MAX, f64::INFINITY);
        for &j in &order {
            if row[j] >= second {
                break;
            }
            let c = cost(i, j);
            if c < best {
                second = best;
                (best, best_j) = (c, j);
            } else if c < second {
                second = c;
            }
        }
        if best_j == usize::MAX || best >= second || taken[best_j] {
            return None;
        }
        taken[best_j] = true;
        out.push(best_j);
    }
    Some(out)
}

/// Optimal assignment for a square cost matrix: `out[row] = column`,
/// minimising the total cost (Hungarian algorithm with potentials, O(n^3)).
pub fn hungarian(cost: &[Vec<f64>]) -> Vec<usize> {
    let n = cost.len();
    let inf = f64::INFINITY;
    // 1-based arrays as in the classical formulation; p[j] = row matched to column j.
    let (mut u, mut v) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    let (mut p, mut way) = (vec![0usize; n + 1], vec![0usize; n + 1]);
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![inf; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let (mut delta, mut j1) = (inf, 0);
            for j in 1..=n {
                if !used[j] {
                    let cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![0; n];
    for j in 1..=n {
        if p[j] > 0 {
            out[p[j] - 1] = j - 1;
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::Config;

    #[test]
    fn hungarian_finds_the_optimum() {
        // Greedy would take (0,0)=1 then (1,1)=10: total 11; the optimum is 2 + 3 = 5.
        let c = vec![vec![1.0, 2.0], vec![3.0, 10.0]];
        assert_eq!(hungarian(&c), vec![1, 0]);
        let c = vec![vec![4.0, 1.0, 3.0], vec![2.0, 0.0, 5.0], vec![3.0, 2.0, 2.0]];
        let a = hungarian(&c);
        let total: f64 = a.iter().enumerate().map(|(i, &j)| c[i][j]).sum();
        assert_eq!(total, 5.0);
    }

    /// A plate without a patch: the sine modes with different q (half-waves
    /// across the flow) do not interact (Ax couples only equal q), so every
    /// eigenvector lies in one q-family. A tracked branch must stay in the
    /// family it starts in, even where its frequency crosses another family's.
    #[test]
    fn branches_stay_in_their_family_across_a_frequency_crossing() {
        let mut c = Config { patch: None, control: None, ..Config::default() };
        (c.modes.x, c.modes.y, c.modes.retained) = (Some(6), Some(3), None);
        let sys = c.validate().unwrap().system().unwrap();
        // (1,2) rises and (3,1) falls until they cross near Mach 10.1;
        // (3,2) and (4,1) cross near 9.8; (1,1) and (2,1) flutter at 5.8.
        let machs: Vec<f64> = (0..=100).map(|i| 1.5 + 0.1 * i as f64).collect();
        let sweep = sys.track_branches(&machs).unwrap();
        let fam = |k: usize| sys.modes().labels[k].1;
        let mut crossings = 0;
        for (a, ba) in sweep.branches.iter().enumerate() {
            for bb in &sweep.branches[a + 1..] {
                if ba.label.1 == bb.label.1 {
                    continue;
                }
                let d: Vec<f64> = ba.values.iter().zip(&bb.values).map(|(x, y)| x.im - y.im).collect();
                crossings += d.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
            }
        }
        assert!(crossings > 0, "the test case must contain a crossing of frequencies of different families");
        for (m, &mach) in machs.iter().enumerate() {
            let (values, modal) = upper_half(&sys, mach).unwrap();
            for b in &sweep.branches {
                let j = values.iter().position(|v| *v == b.values[m]).unwrap();
                let inside: f64 =
                    modal[j].iter().enumerate().filter(|(k, _)| fam(*k) == b.label.1).map(|(_, z)| z.norm_sqr()).sum();
                assert!(inside > 1.0 - 1e-9, "branch {:?} left its family at Mach {mach}: {inside}", b.label);
            }
        }
        // The tracked values are the spectrum: same set as eigenvalues()
        // (which, without vectors, comes from the other solver: to rounding).
        let all = sys.eigenvalues(machs[90]).unwrap();
        for b in &sweep.branches {
            assert!(all.iter().any(|v| (v - b.values[90]).norm() < 1e-9 * v.norm().max(1.0)));
        }
    }

    /// A weak coupling turns the crossings above into near-crossings (a
    /// tiny patch off the centre lines couples every family): a tracked
    /// branch must go on along its mode's shape, i.e. stay close to the
    /// uncoupled branch of the same label all the way, not jump to the
    /// neighbour whose frequency it nearly meets.
    #[test]
    fn branches_stay_continuous_across_a_near_crossing() {
        let plain = Config { patch: None, control: None, ..Config::default() };
        let mut coupled = plain.clone();
        coupled.patch = Some(
            crate::input::config::PatchConfig {
                x: [0.1, 0.25],
                y: [0.05, 0.17],
                thickness: 1e-7,
                ..Default::default()
            }
            .into(),
        );
        let machs: Vec<f64> = (0..=100).map(|i| 1.5 + 0.1 * i as f64).collect();
        let track = |mut c: Config| {
            (c.modes.x, c.modes.y, c.modes.retained) = (Some(6), Some(3), None);
            let sys = c.validate().unwrap().system().unwrap();
            sys.track_branches(&machs).unwrap()
        };
        let (a, b) = (track(plain), track(coupled));
        let mut worst: f64 = 0.0;
        for (ba, bb) in a.branches.iter().zip(&b.branches) {
            assert_eq!(ba.label, bb.label);
            for (x, y) in ba.values.iter().zip(&bb.values) {
                worst = worst.max((x - y).norm() / x.norm());
            }
        }
        assert!(worst < 1e-3, "a branch left its uncoupled path by {worst}");
        // The coupling is real: the spectra differ, and the frequencies do nearly meet.
        assert!(worst > 1e-9);
        let gap = |m: usize| (b.branches[2].values[m].im - b.branches[3].values[m].im).abs();
        let near = (0..machs.len()).map(gap).fold(f64::INFINITY, f64::min);
        assert!(near < 0.005 * b.branches[2].values[0].im, "closest approach {near}");
    }

    #[test]
    fn branches_start_as_structural_modes_and_the_crossing_matches_the_search() {
        let mut c = Config::default();
        (c.modes.x, c.modes.y, c.modes.retained) = (Some(6), Some(2), None);
        let sys = c.validate().unwrap().system().unwrap();
        let machs: Vec<f64> = (0..=90).map(|i| 1.5 + 0.1 * i as f64).collect();
        let sweep = sys.track_branches(&machs).unwrap();
        assert_eq!(sweep.branches[0].label, (1, 1));
        for b in &sweep.branches {
            let w = sys.modes().omega[b.start_mode];
            // At Mach 1.5 the flow shifts frequencies by under 10 %.
            assert!((b.values[0].im - w).abs() < 0.1 * w, "{:?}", b.label);
        }
        let flutter = sys.critical_mach().unwrap();
        let (m, _) = sweep.first_crossing().unwrap();
        assert!((m - flutter.critical_mach.unwrap()).abs() < 0.1, "{m} vs {:?}", flutter.critical_mach);
        let e = sys.track_branches(&[1.5, 0.9]).unwrap_err();
        assert_eq!(e.parts().map(|p| (p.0, p.1)), Some(("mach", "0.9")), "{e}");
    }

    #[test]
    fn row_minima_agree_with_the_hungarian_algorithm_when_they_apply() {
        // Costs = bound + extra (extra >= 0): where the row minima form a
        // permutation they are the optimum; where two rows want one column, None.
        let bound = vec![vec![0.1, 0.5, 0.9], vec![0.6, 0.0, 0.4], vec![0.3, 0.3, 0.1]];
        let extra = [[0.0, 0.2, 0.0], [0.1, 0.05, 0.0], [0.0, 0.0, 0.05]];
        let cost = |i: usize, j: usize| bound[i][j] + extra[i][j];
        let full: Vec<Vec<f64>> = (0..3).map(|i| (0..3).map(|j| cost(i, j)).collect()).collect();
        assert_eq!(row_minima(&bound, cost), Some(hungarian(&full)));
        let clash = vec![vec![0.0, 1.0], vec![0.1, 1.0]];
        assert_eq!(row_minima(&clash, |i, j| clash[i][j]), None);
    }
}
