//! Closed-form integrals of products of sine modes and their derivatives,
//! over the plate or any rectangle of it (MODEL.md sections 2-4). Every 2-D
//! integral is a product of the 1-D integrals below; there is no quadrature
//! in the solver (the tests check each formula against Gauss quadrature).

use crate::discretization::sine::basis::SineBasis;
use crate::model::geometry::Rect;
use faer::Mat;
use std::f64::consts::PI;

/// sin(n pi x / L), exactly 0 at the plate's edges x = 0 and x = L.
fn sin_at(n: i64, x: f64, l: f64) -> f64 {
    if x == 0.0 || x == l {
        0.0
    } else {
        (n as f64 * PI * x / l).sin()
    }
}

/// cos(n pi x / L), exactly 1 and (-1)^n at the plate's edges.
fn cos_at(n: i64, x: f64, l: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else if x == l {
        if n % 2 == 0 {
            1.0
        } else {
            -1.0
        }
    } else {
        (n as f64 * PI * x / l).cos()
    }
}

/// int_{x1}^{x2} cos(n pi x / L) dx.
fn int_cos(n: i64, x: [f64; 2], l: f64) -> f64 {
    if n == 0 {
        x[1] - x[0]
    } else {
        let c = n as f64 * PI / l;
        (sin_at(n, x[1], l) - sin_at(n, x[0], l)) / c
    }
}

/// int_{x1}^{x2} sin(n pi x / L) dx.
fn int_sin(n: i64, x: [f64; 2], l: f64) -> f64 {
    if n == 0 {
        0.0
    } else {
        let c = n as f64 * PI / l;
        (cos_at(n, x[0], l) - cos_at(n, x[1], l)) / c
    }
}

/// int sin(i pi x/L) sin(k pi x/L) dx over [x1, x2].
pub fn ss(i: usize, k: usize, x: [f64; 2], l: f64) -> f64 {
    let (i, k) = (i as i64, k as i64);
    0.5 * (int_cos(i - k, x, l) - int_cos(i + k, x, l))
}

/// int cos(i pi x/L) cos(k pi x/L) dx over [x1, x2].
pub fn cc(i: usize, k: usize, x: [f64; 2], l: f64) -> f64 {
    let (i, k) = (i as i64, k as i64);
    0.5 * (int_cos(i - k, x, l) + int_cos(i + k, x, l))
}

/// int sin(i pi x/L) cos(k pi x/L) dx over [x1, x2].
pub fn sc(i: usize, k: usize, x: [f64; 2], l: f64) -> f64 {
    let (i, k) = (i as i64, k as i64);
    0.5 * (int_sin(i + k, x, l) + int_sin(i - k, x, l))
}

/// int sin(i pi x/L) dx over [x1, x2].
pub fn s1(i: usize, x: [f64; 2], l: f64) -> f64 {
    int_sin(i as i64, x, l)
}

/// Tables of the 1-D integrals of one basis over one rectangle:
/// `t[i-1][k-1]`, for x (length a) and y (length b).
pub(crate) struct Tables {
    pub(crate) ssx: Vec<Vec<f64>>,
    pub(crate) ccx: Vec<Vec<f64>>,
    pub(crate) scx: Vec<Vec<f64>>,
    pub(crate) ssy: Vec<Vec<f64>>,
    pub(crate) ccy: Vec<Vec<f64>>,
    pub(crate) scy: Vec<Vec<f64>>,
}

/// The 1-D factor of a sine-family function along one axis: sin(n pi x / L)
/// or cos(n pi x / L).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Trig {
    /// sin.
    S,
    /// cos.
    C,
}

/// One strain component of a basis function: coef * f_x(i) f_y(j).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Part {
    /// Constant factor (the derivative's alpha, beta powers).
    pub(crate) coef: f64,
    /// Factor along x.
    pub(crate) x: Trig,
    /// Factor along y.
    pub(crate) y: Trig,
}

fn table(m: usize, f: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
    (1..=m).map(|i| (1..=m).map(|k| f(i, k)).collect()).collect()
}

impl Tables {
    /// The 1-D tables of `basis` over `r`.
    pub(crate) fn new(basis: &SineBasis, r: &Rect) -> Self {
        let (a, b) = (basis.a, basis.b);
        Tables {
            ssx: table(basis.mx, |i, k| ss(i, k, r.x, a)),
            ccx: table(basis.mx, |i, k| cc(i, k, r.x, a)),
            scx: table(basis.mx, |i, k| sc(i, k, r.x, a)),
            ssy: table(basis.my, |j, l| ss(j, l, r.y, b)),
            ccy: table(basis.my, |j, l| cc(j, l, r.y, b)),
            scy: table(basis.my, |j, l| sc(j, l, r.y, b)),
        }
    }

    /// int f(i) g(k) along x (a) or y, f and g sin or cos, from the tables.
    fn axis(&self, along_x: bool, f: Trig, i: usize, g: Trig, k: usize) -> f64 {
        let (ss, cc, sc) = if along_x { (&self.ssx, &self.ccx, &self.scx) } else { (&self.ssy, &self.ccy, &self.scy) };
        match (f, g) {
            (Trig::S, Trig::S) => ss[i - 1][k - 1],
            (Trig::C, Trig::C) => cc[i - 1][k - 1],
            (Trig::S, Trig::C) => sc[i - 1][k - 1],
            (Trig::C, Trig::S) => sc[k - 1][i - 1],
        }
    }

    /// int_R p(i, j) q(k, l) dA of two strain parts, a product of 1-D integrals.
    pub(crate) fn product(&self, p: Part, (i, j): (usize, usize), q: Part, (k, l): (usize, usize)) -> f64 {
        p.coef * q.coef * self.axis(true, p.x, i, q.x, k) * self.axis(false, p.y, j, q.y, l)
    }
}

fn fill(basis: &SineBasis, mut entry: impl FnMut(usize, usize, usize, usize) -> f64) -> Mat<f64> {
    let n = basis.len();
    Mat::from_fn(n, n, |p, q| {
        let (i, j) = basis.label(p);
        let (k, l) = basis.label(q);
        entry(i, j, k, l)
    })
}

/// Gram matrix int_R W_p W_q dA: the mass matrix per unit areal mass, and
/// over the whole plate the aerodynamic damping matrix Ad.
pub fn gram(basis: &SineBasis, r: &Rect) -> Mat<f64> {
    let t = Tables::new(basis, r);
    fill(basis, |i, j, k, l| t.ssx[i - 1][k - 1] * t.ssy[j - 1][l - 1])
}

/// Bending stiffness over a rectangle of a plate with constants
/// (d11, d12, d22, d66):
/// `int_R [d11 W_xx W_xx + d12 (W_xx W_yy + W_yy W_xx) + d22 W_yy W_yy + 4 d66 W_xy W_xy] dA`,
/// the second variation of U_b (MODEL.md section 2);
/// with Z3 c_ij, the patch stiffness of section 3.
pub fn bending(basis: &SineBasis, r: &Rect, d11: f64, d12: f64, d22: f64, d66: f64) -> Mat<f64> {
    let t = Tables::new(basis, r);
    fill(basis, |i, j, k, l| {
        let (ai, bj, ak, bl) = (basis.alpha(i), basis.beta(j), basis.alpha(k), basis.beta(l));
        let s = t.ssx[i - 1][k - 1] * t.ssy[j - 1][l - 1];
        let c = t.ccx[i - 1][k - 1] * t.ccy[j - 1][l - 1];
        s * (d11 * ai * ai * ak * ak + d12 * (ai * ai * bl * bl + bj * bj * ak * ak) + d22 * bj * bj * bl * bl)
            + 4.0 * d66 * ai * bj * ak * bl * c
    })
}

/// The bending-twist part of the bending stiffness over a rectangle of a
/// plate with constants D16, D26 (MODEL.md section 10): the second
/// variation of 1/2 int [4 D16 w_xx w_xy + 4 D26 w_yy w_xy] dA,
///
/// ```text
/// int_R [2 D16 (W_xx,p W_xy,q + W_xy,p W_xx,q) + 2 D26 (W_yy,p W_xy,q + W_xy,p W_yy,q)] dA
/// ```
///
/// in closed form with the sin-cos tables (W_xx = -alpha^2 sin sin,
/// W_yy = -beta^2 sin sin, W_xy = alpha beta cos cos). It couples modes of
/// unlike parity, so the sine series converges slowly when D16, D26 != 0.
pub fn bending_twist(basis: &SineBasis, r: &Rect, d16: f64, d26: f64) -> Mat<f64> {
    let t = Tables::new(basis, r);
    fill(basis, |i, j, k, l| {
        let kappa = |i: usize, j: usize| {
            let (a, b) = (basis.alpha(i), basis.beta(j));
            let ss = |c: f64| Part { coef: c, x: Trig::S, y: Trig::S };
            [ss(-a * a), ss(-b * b), Part { coef: 2.0 * a * b, x: Trig::C, y: Trig::C }]
        };
        let (p, q) = (kappa(i, j), kappa(k, l));
        let pr = |a: usize, b: usize| t.product(p[a], (i, j), q[b], (k, l));
        d16 * (pr(0, 2) + pr(2, 0)) + d26 * (pr(1, 2) + pr(2, 1))
    })
}

/// Aerodynamic stiffness Ax_pq = int_R W_p dW_q/dx dA (MODEL.md section 4).
pub fn convection(basis: &SineBasis, r: &Rect) -> Mat<f64> {
    let t = Tables::new(basis, r);
    fill(basis, |i, j, k, l| basis.alpha(k) * t.scx[i - 1][k - 1] * t.ssy[j - 1][l - 1])
}

/// Yawed-flow shape Ay_pq = int_R W_p dW_q/dy dA (MODEL.md section 12):
/// beta_l int sin_i sin_k dx int sin_j cos_l dy.
pub fn convection_y(basis: &SineBasis, r: &Rect) -> Mat<f64> {
    let t = Tables::new(basis, r);
    fill(basis, |i, j, k, l| basis.beta(l) * t.ssx[i - 1][k - 1] * t.scy[j - 1][l - 1])
}

/// The aerodynamic stiffness shape of a flow at direction (cos L, sin L)
/// (MODEL.md section 12): cos L Ax + sin L Ay over `r`; exactly
/// [`convection`] for (1, 0).
pub fn convection_along(basis: &SineBasis, r: &Rect, direction: (f64, f64)) -> Mat<f64> {
    match direction {
        (c, s) if c == 1.0 && s == 0.0 => convection(basis, r),
        (c, s) => convection(basis, r) * c + convection_y(basis, r) * s,
    }
}

/// Geometric stiffness of uniform in-plane resultants (Nx, Ny, Nxy) over
/// `r` (MODEL.md section 11, tension positive):
/// int_R [Nx W_x W_x^T + Ny W_y W_y^T + Nxy (W_x W_y^T + W_y W_x^T)] dA, with
/// W_x = alpha_i cos sin, W_y = beta_j sin cos.
pub fn geometric(basis: &SineBasis, r: &Rect, nx: f64, ny: f64, nxy: f64) -> Mat<f64> {
    let t = Tables::new(basis, r);
    fill(basis, |i, j, k, l| {
        let (ai, bj, ak, bl) = (basis.alpha(i), basis.beta(j), basis.alpha(k), basis.beta(l));
        let xx = ai * ak * t.ccx[i - 1][k - 1] * t.ssy[j - 1][l - 1];
        let yy = bj * bl * t.ssx[i - 1][k - 1] * t.ccy[j - 1][l - 1];
        // int W_x,p W_y,q = alpha_i beta_l int cos_i sin_k int sin_j cos_l, and its mirror.
        let xy =
            ai * bl * t.scx[k - 1][i - 1] * t.scy[j - 1][l - 1] + bj * ak * t.scx[i - 1][k - 1] * t.scy[l - 1][j - 1];
        nx * xx + ny * yy + nxy * xy
    })
}

/// int_R (W_xx + W_yy) dA for every mode: the shape of the patch's
/// electromechanical coupling vector K2 (MODEL.md section 3).
pub fn curvature_sum(basis: &SineBasis, r: &Rect) -> Vec<f64> {
    (0..basis.len())
        .map(|n| {
            let (i, j) = basis.label(n);
            let (ai, bj) = (basis.alpha(i), basis.beta(j));
            -(ai * ai + bj * bj) * s1(i, r.x, basis.a) * s1(j, r.y, basis.b)
        })
        .collect()
}

/// Load vector F_p = int_R W_p dA of a uniform unit pressure (MODEL.md section 7).
pub fn load(basis: &SineBasis, r: &Rect) -> Vec<f64> {
    (0..basis.len())
        .map(|n| {
            let (i, j) = basis.label(n);
            s1(i, r.x, basis.a) * s1(j, r.y, basis.b)
        })
        .collect()
}
