//! Static post-buckling of the reduced von Karman model (MODEL.md
//! sections 11 and 14): the equilibria (Ke + v Kg) q + F(q) = 0 of the plate
//! in vacuo as one in-plane load v (a `[load]` key: `delta_t`, `nx`, `ny`,
//! `nxy`) grows, by pseudo-arclength continuation from the linear
//! buckling point, with the stability of each (the tangent stiffness'
//! eigenvalues).
//!
//! The loads enter the stiffness linearly, so Kg = Phi^T (K(v = 1) - K(v = 0)) Phi
//! on the structural modes Phi of the plate without the varied load. The
//! flat plate is an equilibrium at every load, stable below the first
//! buckling load v_cr; the buckled branches leave it there as a pitchfork,
//! the mirror images +q and -q of one another (branches 1 and 2). A turn of
//! a branch in v (a fold) is a snap-through point, where stability changes.

use crate::error::{Error, Result};
use crate::linalg::eigen::real_eigen;
use crate::model::Model;
use crate::system::nonlinear::NonlinearSystem;
use faer::prelude::*;
use faer::Mat;
use serde::Serialize;

/// The `[load]` keys a post-buckling analysis can vary.
pub const LOAD_KEYS: [&str; 4] = ["load.delta_t", "load.nx", "load.ny", "load.nxy"];

/// One equilibrium at one load.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PostbucklingPoint {
    /// The varied load's value.
    pub value: f64,
    /// w / h at the plate centre.
    pub centre_deflection: f64,
    /// Whether every eigenvalue of the tangent stiffness is positive.
    pub stable: bool,
    /// 0: the flat plate; 1: the buckled branch with w > 0 at the centre's
    /// largest deflection; 2: its mirror image.
    pub branch: usize,
}

/// The equilibria of a case as one load varies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PostbucklingReport {
    /// The varied key.
    pub key: String,
    /// The linear buckling value of the reduced model (where the flat plate
    /// loses stability).
    pub critical: f64,
    /// Structural modes of the reduced model.
    pub modes: usize,
    /// The equilibria at the requested values, in their order.
    pub points: Vec<PostbucklingPoint>,
    /// The traced buckled branch (branch 1) point by point from the
    /// buckling point, its folds included.
    pub branch: Vec<PostbucklingPoint>,
    /// Why the continuation stopped.
    pub stop: String,
}

/// The most load values one post-buckling analysis takes (as many as a study axis).
pub const MAX_VALUES: usize = 1_000_000;

/// The largest centre deflection (thicknesses) a branch is followed to.
pub const MAX_DEFLECTION: f64 = 12.0;

impl Model {
    /// The static equilibria of this case in vacuo as `key` (one of
    /// [`LOAD_KEYS`]) takes `values` (module docs).
    pub fn postbuckling(&self, key: &str, values: &[f64]) -> Result<PostbucklingReport> {
        if !LOAD_KEYS.contains(&key) {
            return Err(Error::invalid(
                "vary",
                key,
                format!("post-buckling varies one in-plane load: one of {}", LOAD_KEYS.join(", ")),
            ));
        }
        if values.is_empty() {
            return Err(Error::invalid(key, "[]", "give at least one value"));
        }
        if values.len() > MAX_VALUES {
            return Err(Error::invalid(
                "vary",
                format!("{} values", values.len()),
                format!("at most {MAX_VALUES} values"),
            ));
        }
        for &v in values {
            crate::input::checks::finite(key, v)?;
        }
        let (sys, kg) = NonlinearSystem::load_stiffness(self, key)?;
        let n = sys.modes();
        let ke = sys.stiffness().clone();
        let h = self.structure().thickness;
        let centre = sys.w_modal_row(0.5 * self.length(), 0.5 * self.structure().width());
        let far = values.iter().copied().max_by(|a, b| a.abs().total_cmp(&b.abs())).unwrap_or(0.0);
        let (critical, mode) = buckling(&ke, &kg, far.signum())?;
        let stable = |v: f64, q: &[f64]| -> Result<bool> {
            let jf = sys.force_jacobian(q);
            let t = Mat::from_fn(n, n, |i, j| ke[(i, j)] + v * kg[(i, j)] + jf[(i, j)]);
            let (ev, _) = real_eigen(t.as_ref(), false)?;
            Ok(ev.iter().all(|l| l.re > 0.0))
        };
        // Scales: q by the amplitude giving one thickness at the centre, v by v_cr.
        let wc: f64 = centre.iter().zip(&mode).map(|(a, b)| a * b).sum();
        let (dom, _) =
            mode.iter().enumerate().fold((0, 0.0), |acc, (i, v)| if v.abs() > acc.1 { (i, v.abs()) } else { acc });
        let sq = if wc.abs() > 1e-300 { h / wc.abs() } else { h };
        let sign = if wc < 0.0 { -1.0 } else { 1.0 };
        let scale = [sq, critical.abs()];
        let eq = Equilibria { sys: &sys, ke: &ke, kg: &kg, scale };
        let guess = |amp: f64| -> Vec<f64> {
            let mut y: Vec<f64> =
                mode.iter().map(|v| sign * amp * v / mode[dom].abs() * mode[dom].signum().abs()).collect();
            y.push(critical / scale[1]);
            y
        };
        let amp_row = |amp: f64| {
            let mut c = vec![0.0; n + 1];
            c[dom] = 1.0;
            (c, guess(amp)[dom])
        };
        let eps = 0.02;
        let y1 = eq.solve(guess(eps), &amp_row(eps))?;
        let y2 = eq.solve(y1.clone(), &amp_row(2.0 * eps))?;
        let mut pts = vec![guess(0.0), y1, y2];
        let vmax = far.abs();
        let mut ds = 0.02f64;
        let stop;
        loop {
            let k = pts.len() - 1;
            let mut t: Vec<f64> = (0..=n).map(|j| pts[k][j] - pts[k - 1][j]).collect();
            let norm = t.iter().map(|v| v * v).sum::<f64>().sqrt();
            t.iter_mut().for_each(|v| *v /= norm);
            let pred: Vec<f64> = (0..=n).map(|j| pts[k][j] + ds * t[j]).collect();
            let d = t.iter().zip(&pred).map(|(a, b)| a * b).sum::<f64>();
            match eq.solve(pred, &(t, d)) {
                Ok(y) => {
                    let v = y[n] * scale[1];
                    let w = eq.centre(&y, &centre) / h;
                    pts.push(y);
                    ds = (ds * 1.3).min(0.1);
                    if v.abs() > vmax * (1.0 + 1e-9) && v.signum() == critical.signum() {
                        stop = format!("the load passed the largest requested, {far}");
                        break;
                    }
                    if w.abs() > MAX_DEFLECTION {
                        stop = format!("the centre deflection passed {MAX_DEFLECTION} thicknesses");
                        break;
                    }
                    if pts.len() > 600 {
                        stop = "600 continuation steps".to_string();
                        break;
                    }
                }
                Err(_) => {
                    ds /= 2.0;
                    if ds < 1e-6 {
                        stop = "the continuation step fell below 1e-6".to_string();
                        break;
                    }
                }
            }
        }
        let to_point = |y: &[f64], branch: usize| -> Result<PostbucklingPoint> {
            let v = y[n] * scale[1];
            let q: Vec<f64> = y[..n].iter().map(|x| x * sq).collect();
            Ok(PostbucklingPoint {
                value: v,
                centre_deflection: eq.centre(y, &centre) / h,
                stable: stable(v, &q)?,
                branch,
            })
        };
        let branch: Vec<PostbucklingPoint> = pts[1..].iter().map(|y| to_point(y, 1)).collect::<Result<_>>()?;
        let mut points = Vec::new();
        for &v in values {
            points.push(PostbucklingPoint {
                value: v,
                centre_deflection: 0.0,
                stable: stable(v, &vec![0.0; n])?,
                branch: 0,
            });
            let vs = v / scale[1];
            let mut c = vec![0.0; n + 1];
            c[n] = 1.0;
            let solve = |g: Vec<f64>| eq.solve(g, &(c.clone(), vs)).ok();
            let found = super::continuation::crossings(&pts, n, n, vs, solve, |_| 1e-7);
            for y in &found {
                let p = to_point(y, 1)?;
                let mirror = PostbucklingPoint { centre_deflection: -p.centre_deflection, branch: 2, ..p.clone() };
                points.push(p);
                points.push(mirror);
            }
        }
        Ok(PostbucklingReport { key: key.to_string(), critical, modes: n, points, branch, stop })
    }
}

/// The first buckling value v (of the sign `sign`) of Ke + v Kg on the
/// modes, and its mode.
fn buckling(ke: &Mat<f64>, kg: &Mat<f64>, sign: f64) -> Result<(f64, Vec<f64>)> {
    let n = ke.nrows();
    // (Ke + v Kg) x = 0  <=>  -Ke^-1 Kg x = (1 / v) x.
    let m = ke.partial_piv_lu().solve(kg) * -1.0;
    let (ev, _) = real_eigen(m.as_ref(), false)?;
    let v = ev
        .iter()
        .filter(|l| l.im.abs() <= 1e-9 * l.norm() && l.re * sign > 0.0)
        .map(|l| 1.0 / l.re)
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
        .ok_or_else(|| {
            Error::invalid(
                "load",
                "the varied load",
                "does not buckle the plate in the requested direction (try the other sign)",
            )
        })?;
    // Its mode: the null vector of Ke + v Kg, by inverse iteration.
    let t =
        Mat::from_fn(n, n, |i, j| ke[(i, j)] + v * kg[(i, j)] + if i == j { 1e-10 * ke[(i, i)].abs() } else { 0.0 });
    let lu = t.partial_piv_lu();
    let mut x = Mat::<f64>::from_fn(n, 1, |i, _| 1.0 / (1.0 + i as f64));
    for _ in 0..20 {
        x = lu.solve(&x);
        let nrm = (0..n).map(|i| x[(i, 0)].powi(2)).sum::<f64>().sqrt();
        x *= 1.0 / nrm;
    }
    Ok((v, (0..n).map(|i| x[(i, 0)]).collect()))
}

/// The equilibrium equations in scaled unknowns y = [q / s_q, v / s_v].
struct Equilibria<'a> {
    sys: &'a NonlinearSystem,
    ke: &'a Mat<f64>,
    kg: &'a Mat<f64>,
    scale: [f64; 2],
}

impl Equilibria<'_> {
    fn centre(&self, y: &[f64], row: &[f64]) -> f64 {
        row.iter().zip(y).map(|(a, b)| a * b * self.scale[0]).sum()
    }

    /// Newton on the equilibrium and one linear side condition c . y = d.
    fn solve(&self, mut y: Vec<f64>, extra: &(Vec<f64>, f64)) -> Result<Vec<f64>> {
        let n = self.ke.nrows();
        let [sq, sv] = self.scale;
        let rs = 1.0 / (sq * self.ke[(0, 0)].abs().max(1e-300));
        for _ in 0..40 {
            let q: Vec<f64> = y[..n].iter().map(|x| x * sq).collect();
            let v = y[n] * sv;
            let f = self.sys.force(&q);
            let jf = self.sys.force_jacobian(&q);
            let mut jac = Mat::<f64>::zeros(n + 1, n + 1);
            let mut rhs = Mat::<f64>::zeros(n + 1, 1);
            for i in 0..n {
                let mut r = f[i];
                let mut dv = 0.0;
                for j in 0..n {
                    r += (self.ke[(i, j)] + v * self.kg[(i, j)]) * q[j];
                    dv += self.kg[(i, j)] * q[j];
                    jac[(i, j)] = (self.ke[(i, j)] + v * self.kg[(i, j)] + jf[(i, j)]) * sq * rs;
                }
                jac[(i, n)] = dv * sv * rs;
                rhs[(i, 0)] = -r * rs;
            }
            for j in 0..=n {
                jac[(n, j)] = extra.0[j];
            }
            rhs[(n, 0)] = extra.1 - extra.0.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>();
            let dy = jac.partial_piv_lu().solve(&rhs);
            let step = (0..=n).map(|j| dy[(j, 0)].abs()).fold(0.0, f64::max);
            for j in 0..=n {
                y[j] += dy[(j, 0)];
            }
            if !step.is_finite() {
                break;
            }
            if step < 1e-12 {
                return Ok(y);
            }
        }
        Err(Error::NoConvergence { what: "post-buckling equilibrium Newton iteration".into(), iterations: Some(40) })
    }
}
