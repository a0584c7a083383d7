//! Sparse assembly of the Mach-independent matrices in the spline space
//! (MODEL.md sections 2-5, 10, 11; Mindlin as discretization/sine/mindlin.rs).
//!
//! Every matrix is a second variation sum_ab C_ab int_R eps_a(W_p) eps_b(W_q) dA
//! of strain components eps that are combinations of derivatives of the
//! fields; over a rectangle R with constant C (the plate, or the patch,
//! whose edges are breakpoints) each product of derivatives of
//! X_i(x) Y_j(y) and X_k(x) Y_l(y) is the product of the 1-D integrals
//! [`Gram`] along x and y. Energies (kappa and gamma per field kinematics):
//!
//! ```text
//! Kirchhoff: kappa = (w_xx, w_yy, 2 w_xy),  U = 1/2 int kappa^T D kappa,  T = 1/2 int I0 w_t^2
//! Mindlin:   kappa = (phx_x, phy_y, phx_y + phy_x), gamma = (w_x + phx, w_y + phy)
//!            U = 1/2 int [kappa^T D kappa + S gamma^T gamma],  T = 1/2 int [I0 w_t^2 + I2 (phx_t^2 + phy_t^2)]
//! ```
//!
//! with the laminate's full D (D16, D26 included) and the shear
//! kappa [[A55, A45], [A45, A44]] on the plate; a coupled laminate (B != 0)
//! adds the in-plane fields u0, v0 with A and B (`membrane_terms`); on the patch (top face, neutral plane not shifted)
//! D_p = Z3 [[c11, c12, 0], [c12, c11, 0], [0, 0, c66]], mass rho_p h_p, and
//! for Mindlin rotary inertia rho_p Z3 and shear kappa c66 h_p.

use super::edges::Edges;
use super::integrals::Gram;
use super::knots::SplineSpec;
use super::labels::HalfWaves;
use super::space::{Field, SplineSpace};
use crate::discretization::Matrices;
use crate::error::{Error, Result};
use crate::linalg::op::Op;
use crate::model::control::{active_sparse, sensor_rows};
use crate::model::structure::Structure;
use crate::model::theory::Theory;
use faer::sparse::{SparseColMat, Triplet};
use std::sync::Arc;

/// Where a term's section constant applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// The whole plate [0, a] x [0, b].
    Plate,
    /// The footprint of patch k (0-based, in the structure's order).
    Patch(usize),
}

/// One term `coef int_R d^(dx[0], dy[0]) X_i Y_j  d^(dx[1], dy[1]) X_k Y_l dA` of
/// the (row field, column field) block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    /// Field of the row (test) function.
    pub row: Field,
    /// Field of the column (trial) function.
    pub col: Field,
    /// Constant factor.
    pub coef: f64,
    /// Region of integration.
    pub region: Region,
    /// x-derivative orders of the row and the column function.
    pub dx: [usize; 2],
    /// y-derivative orders of the row and the column function.
    pub dy: [usize; 2],
}

/// A strain component: sum of coef * d^(dx, dy) field.
pub type Strain = Vec<(f64, Field, usize, usize)>;

/// The terms of `sum_ab c[a][b] int_R eps_a(W_p) eps_b(W_q) dA`.
pub fn quadratic(strains: &[Strain], c: &[Vec<f64>], region: Region) -> Vec<Term> {
    let mut out = Vec::new();
    for (a, ea) in strains.iter().enumerate() {
        for (b, eb) in strains.iter().enumerate() {
            if c[a][b] == 0.0 {
                continue;
            }
            for &(ca, fa, ax, ay) in ea {
                for &(cb, fb, bx, by) in eb {
                    out.push(Term { row: fa, col: fb, coef: c[a][b] * ca * cb, region, dx: [ax, bx], dy: [ay, by] });
                }
            }
        }
    }
    out
}

/// The 1-D integrals along x and y over the plate and over each patch.
#[derive(Debug, Clone)]
pub struct Tables {
    /// Along x: plate, then each patch.
    pub x: Vec<Gram>,
    /// Along y: plate, then each patch.
    pub y: Vec<Gram>,
}

impl Tables {
    /// The integrals of `space`'s axis bases over the plate and each of `patches`.
    pub fn new(space: &SplineSpace, patches: &[crate::model::geometry::Rect]) -> Self {
        let [a, b] = space.size;
        let mut x = vec![Gram::new(&space.bx, 0.0, a)];
        let mut y = vec![Gram::new(&space.by, 0.0, b)];
        for r in patches {
            x.push(Gram::new(&space.bx, r.x[0], r.x[1]));
            y.push(Gram::new(&space.by, r.y[0], r.y[1]));
        }
        Tables { x, y }
    }

    fn region(&self, r: Region) -> usize {
        match r {
            Region::Plate => 0,
            Region::Patch(k) => 1 + k,
        }
    }
}

/// The sparse matrix sum over `terms` (dof x dof), entry by entry over the
/// band |i - k| <= p, |j - l| <= p of each block.
pub fn assemble_terms(space: &SplineSpace, tables: &Tables, terms: &[Term]) -> SparseColMat<usize, f64> {
    let n = space.dof();
    let p = space.spec.degree;
    let mut trip: Vec<Triplet<usize, usize, f64>> = Vec::new();
    for rf in &space.fields {
        for cf in &space.fields {
            let ts: Vec<_> = terms
                .iter()
                .filter(|t| t.row == rf.field && t.col == cf.field)
                .map(|t| {
                    let r = tables.region(t.region);
                    (t.coef, &tables.x[r].g[t.dx[0]][t.dx[1]], &tables.y[r].g[t.dy[0]][t.dy[1]])
                })
                .collect();
            if ts.is_empty() {
                continue;
            }
            let mut cx = vec![0.0; ts.len()];
            for i in rf.x.clone() {
                for k in cf.x.start.max(i.saturating_sub(p))..cf.x.end.min(i + p + 1) {
                    for (c, t) in cx.iter_mut().zip(&ts) {
                        *c = t.0 * t.1[(i, k)];
                    }
                    if cx.iter().all(|&c| c == 0.0) {
                        continue;
                    }
                    for j in rf.y.clone() {
                        for l in cf.y.start.max(j.saturating_sub(p))..cf.y.end.min(j + p + 1) {
                            let v: f64 = cx.iter().zip(&ts).map(|(c, t)| c * t.2[(j, l)]).sum();
                            if v != 0.0 {
                                trip.push(Triplet::new(rf.index(i, j), cf.index(k, l), v));
                            }
                        }
                    }
                }
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &trip).expect("indices in range")
}

/// The terms of the geometric stiffness of uniform (Nx, Ny, Nxy) over the
/// plate (MODEL.md section 11): grad w^T N grad w.
fn geometric_terms(nx: f64, ny: f64, nxy: f64) -> Vec<Term> {
    let grad: Vec<Strain> = vec![vec![w(1.0, 1, 0)], vec![w(1.0, 0, 1)]];
    quadratic(&grad, &[vec![nx, nxy], vec![nxy, ny]], Region::Plate)
}

fn w(c: f64, dx: usize, dy: usize) -> (f64, Field, usize, usize) {
    (c, Field::W, dx, dy)
}

fn scaled(c: &[[f64; 3]; 3], s: f64) -> Vec<Vec<f64>> {
    c.iter().map(|r| r.iter().map(|v| v * s).collect()).collect()
}

/// The terms a coupled laminate (B != 0) adds with the in-plane fields u0,
/// v0 of the mid-plane (MODEL.md section 10): stiffness
/// 1/2 int [eps0^T A eps0 + 2 sign eps0^T B kappa] dA with
/// eps0 = (u_x, v_y, u_y + v_x) and the theory's `kappa` (`sign` = -1 for
/// Kirchhoff's kappa = (w_xx, w_yy, 2 w_xy), whose strain is eps0 - z kappa;
/// +1 for Mindlin's rotations, eps0 + z kappa); mass I0 on u, v, and with
/// `rotations` (Mindlin) the coupling I1 (u_t phx_t + v_t phy_t). The
/// Kirchhoff kinetic energy leaves out I1 (u_t w_xt + v_t w_yt) as it
/// leaves out the rotary inertia I2, both of relative size h^2 / a^2.
fn membrane_terms(
    lam: &crate::model::laminate::Laminate,
    kappa: &[Strain],
    sign: f64,
    rotations: Option<(Field, Field)>,
) -> (Vec<Term>, Vec<Term>) {
    let (u, v) = (Field::U, Field::V);
    let eps: Vec<Strain> = vec![vec![(1.0, u, 1, 0)], vec![(1.0, v, 0, 1)], vec![(1.0, u, 0, 1), (1.0, v, 1, 0)]];
    let a: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| lam.a[(i, j)]));
    let mut kt = quadratic(&eps, &scaled(&a, 1.0), Region::Plate);
    // The cross blocks of [[A, sign B], [sign B, D]] over (eps0, kappa).
    let strains: Vec<Strain> = eps.iter().chain(kappa).cloned().collect();
    let mut c = vec![vec![0.0; 6]; 6];
    for i in 0..3 {
        for j in 0..3 {
            c[i][3 + j] = sign * lam.b[(i, j)];
            c[3 + i][j] = sign * lam.b[(j, i)];
        }
    }
    kt.extend(quadratic(&strains, &c, Region::Plate));
    let mut mt = quadratic(
        &[vec![(1.0, u, 0, 0)], vec![(1.0, v, 0, 0)]],
        &[vec![lam.i0, 0.0], vec![0.0, lam.i0]],
        Region::Plate,
    );
    if let Some((px, py)) = rotations {
        let f: Vec<Strain> =
            vec![vec![(1.0, u, 0, 0)], vec![(1.0, v, 0, 0)], vec![(1.0, px, 0, 0)], vec![(1.0, py, 0, 0)]];
        let i1 = lam.i1;
        let c =
            vec![vec![0.0, 0.0, i1, 0.0], vec![0.0, 0.0, 0.0, i1], vec![i1, 0.0, 0.0, 0.0], vec![0.0, i1, 0.0, 0.0]];
        mt.extend(quadratic(&f, &c, Region::Plate));
    }
    (kt, mt)
}

/// Assemble every Mach-independent matrix of `model` (its plate, laminate,
/// patch, control, theory and shear correction) in the spline space of
/// `spec` with edge conditions `edges`, sparse (coordinate order:
/// [`super::space`]): M (I0 on w, I2 on rotations, + the patch's) and K
/// (plate bending with D16, D26, + patch bending Z3 c on its footprint;
/// Mindlin: + transverse shear; + the geometric stiffness of the prestress
/// on the w block) symmetric; Ax, Ad on the w block; Kp, Mp, Cp of the
/// feedback law (Kp not symmetric for a point sensor). Coordinate labels
/// are the functions' (i, j) indices (1-based); mode shapes are labelled
/// by their half-wave counts ([`super::labels::HalfWaves`]).
pub fn assemble(model: &Structure, edges: Edges, spec: SplineSpec) -> Result<Matrices> {
    let (a, b) = (model.length(), model.width());
    let rects: Vec<_> = model.patches.iter().map(|p| p.rect).collect();
    for r in &rects {
        if r.x[0] < 0.0 || r.x[1] > a || r.y[0] < 0.0 || r.y[1] > b || r.x[0] >= r.x[1] || r.y[0] >= r.y[1] {
            return Err(Error::invalid("patch.x", format!("{:?} x {:?}", r.x, r.y), "the patch must lie on the plate"));
        }
    }
    let space = SplineSpace::new(a, b, &rects, model.theory, edges, spec, model.inplane_fields())?;
    let membrane = space.inplane.is_some();
    let tables = Tables::new(&space, &rects);
    let lam = &model.laminate;
    let d: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| lam.d[(i, j)]));
    let (mut kt, mut mt) = (Vec::new(), Vec::new());
    match model.theory {
        Theory::Kirchhoff => {
            let kappa = kirchhoff_curvatures();
            kt.extend(quadratic(&kappa, &scaled(&d, 1.0), Region::Plate));
            mt.extend(quadratic(&[vec![w(1.0, 0, 0)]], &[vec![lam.i0]], Region::Plate));
            if membrane {
                // u = u0 - z w_x: eps = eps0 - z kappa, so B couples eps0 with -kappa.
                let (kt_m, mt_m) = membrane_terms(lam, &kappa, -1.0, None);
                kt.extend(kt_m);
                mt.extend(mt_m);
            }
        }
        Theory::Mindlin => {
            let (px, py) = (Field::PhiX, Field::PhiY);
            let [kappa, gamma, fields] = mindlin_strains();
            let diag3 = |a: f64, b: f64| vec![vec![a, 0.0, 0.0], vec![0.0, b, 0.0], vec![0.0, 0.0, b]];
            let diag2 = |s: f64| vec![vec![s, 0.0], vec![0.0, s]];
            let k = model.shear_correction;
            let s = k * lam.shear[(0, 0)];
            kt.extend(quadratic(&kappa, &scaled(&d, 1.0), Region::Plate));
            if lam.shear[(0, 1)] == 0.0 && lam.shear[(1, 1)] == lam.shear[(0, 0)] {
                kt.extend(quadratic(&gamma, &diag2(s), Region::Plate));
            } else {
                let g = &lam.shear;
                let c = vec![vec![s, k * g[(0, 1)]], vec![k * g[(1, 0)], k * g[(1, 1)]]];
                kt.extend(quadratic(&gamma, &c, Region::Plate));
            }
            mt.extend(quadratic(&fields, &diag3(lam.i0, lam.i2), Region::Plate));
            if membrane {
                // u = u0 + z phi_x: eps = eps0 + z kappa, B couples eps0 with +kappa;
                // kinetic 1/2 int [I0 (u0_t^2 + v0_t^2) + 2 I1 (u0_t phx_t + v0_t phy_t)].
                let (kt_m, mt_m) = membrane_terms(lam, &kappa, 1.0, Some((px, py)));
                kt.extend(kt_m);
                mt.extend(mt_m);
            }
        }
    }
    for i in 0..model.patches.len() {
        let (k_patch, m_patch) = patch_terms(model, i);
        kt.extend(k_patch);
        mt.extend(m_patch);
    }
    let ps = &model.prestress;
    let kg = (!ps.is_zero()).then(|| {
        let gt = geometric_terms(ps.nx, ps.ny, ps.nxy);
        kt.extend(gt.iter().copied());
        assemble_terms(&space, &tables, &gt)
    });
    let k = assemble_terms(&space, &tables, &kt);
    let m = assemble_terms(&space, &tables, &mt);
    let on_w = |dx: [usize; 2], dy: [usize; 2]| {
        let t = Term { row: Field::W, col: Field::W, coef: 1.0, region: Region::Plate, dx, dy };
        assemble_terms(&space, &tables, &[t])
    };
    let ax = match model.flow_direction() {
        (c, s) if c == 1.0 && s == 0.0 => on_w([0, 1], [0, 0]),
        (c, s) => {
            let t = |coef, dx, dy| Term { row: Field::W, col: Field::W, coef, region: Region::Plate, dx, dy };
            assemble_terms(&space, &tables, &[t(c, [0, 1], [0, 0]), t(s, [0, 0], [0, 1])])
        }
    };
    let ad = on_w([0, 0], [0, 0]);
    let n = space.dof();
    let f = moment(&space, &tables, 0, Field::W, 0, 0);
    let k2: Vec<Vec<f64>> = (0..model.patches.len()).map(|i| coupling(model, &space, &tables, i)).collect();
    let none: Vec<Vec<f64>> = Vec::new();
    let (sensors, kp, mp, cp) = match &model.control {
        Some(c) => {
            let sensors = sensor_rows(c, &k2, |x, y| space.w_row(x, y));
            let kp = active_sparse(1.0, &c.kd, &k2, &sensors, n);
            let mp = active_sparse(-1.0, &c.ka, &k2, &sensors, n);
            let cp = c.has_damping().then(|| active_sparse(1.0, &c.kv, &k2, &sensors, n));
            (sensors, kp, mp, cp)
        }
        None => (none, active_sparse(0.0, &[], &[], &[], n), active_sparse(0.0, &[], &[], &[], n), None),
    };
    let is_w = space.is_w();
    let labels = (0..n)
        .map(|c| {
            let (_, i, j) = space.coordinate(c);
            (i + 1, j + 1)
        })
        .collect();
    Ok(Matrices {
        m: Op::Sparse(m),
        k: Op::Sparse(k),
        kg: kg.map(Op::Sparse),
        mp: Op::Sparse(mp),
        kp: Op::Sparse(kp),
        cp: cp.map(Op::Sparse),
        ax: Op::Sparse(ax),
        ad: Op::Sparse(ad),
        k2,
        sensors,
        f,
        labels,
        is_w,
        mode_labels: Arc::new(HalfWaves { space }),
    })
}

/// The per-coordinate products of the 1-D moments of `field` over table
/// region `region`: int_R d^(ax, ay) N_c dA for every coordinate c.
fn moment(space: &SplineSpace, tables: &Tables, region: usize, field: Field, ax: usize, ay: usize) -> Vec<f64> {
    let mut v = vec![0.0; space.dof()];
    if let Some(fs) = space.field(field) {
        let (gx, gy) = (&tables.x[region], &tables.y[region]);
        for i in fs.x.clone() {
            for j in fs.y.clone() {
                v[fs.index(i, j)] = gx.m[ax][i] * gy.m[ay][j];
            }
        }
    }
    v
}

/// The coupling vector K2 of patch `i` over the tables' region of that
/// patch (MODEL.md section 3).
fn coupling(model: &Structure, space: &SplineSpace, tables: &Tables, i: usize) -> Vec<f64> {
    let p = &model.patches[i];
    let (r, h) = (1 + i, model.thickness);
    match model.theory {
        // K2 = e31 / h_p Z2 int_patch (W_xx + W_yy) dA (MODEL.md section 3).
        Theory::Kirchhoff => {
            let s = p.e31 / p.thickness * p.z2(h);
            let (a, b) = (moment(space, tables, r, Field::W, 2, 0), moment(space, tables, r, Field::W, 0, 2));
            a.iter().zip(&b).map(|(a, b)| s * (a + b)).collect()
        }
        // K2 = -e31 / h_p Z2 int_patch (phx_x + phy_y) dA (mindlin.rs).
        Theory::Mindlin => {
            let s = -p.e31 / p.thickness * p.z2(h);
            let (a, b) = (moment(space, tables, r, Field::PhiX, 1, 0), moment(space, tables, r, Field::PhiY, 0, 1));
            a.iter().zip(&b).map(|(a, b)| s * (a + b)).collect()
        }
    }
}

/// Kirchhoff's curvatures (w_xx, w_yy, 2 w_xy).
fn kirchhoff_curvatures() -> Vec<Strain> {
    vec![vec![w(1.0, 2, 0)], vec![w(1.0, 0, 2)], vec![w(2.0, 1, 1)]]
}

/// Mindlin's curvatures (phx_x, phy_y, phx_y + phy_x), shear strains
/// (w_x + phx, w_y + phy) and the fields of the kinetic energy (w, phx, phy).
fn mindlin_strains() -> [Vec<Strain>; 3] {
    let (px, py) = (Field::PhiX, Field::PhiY);
    [
        vec![vec![(1.0, px, 1, 0)], vec![(1.0, py, 0, 1)], vec![(1.0, px, 0, 1), (1.0, py, 1, 0)]],
        vec![vec![w(1.0, 1, 0), (1.0, px, 0, 0)], vec![w(1.0, 0, 1), (1.0, py, 0, 0)]],
        vec![vec![w(1.0, 0, 0)], vec![(1.0, px, 0, 0)], vec![(1.0, py, 0, 0)]],
    ]
}

/// The stiffness and mass terms of patch `i` on its footprint: bending
/// Z3 c on the theory's curvatures, mass rho_p h_p (and for Mindlin the
/// shear kappa c66 h_p and the rotary inertia rho_p Z3).
fn patch_terms(model: &Structure, i: usize) -> (Vec<Term>, Vec<Term>) {
    let p = &model.patches[i];
    let r = Region::Patch(i);
    let c = [[p.c11, p.c12, 0.0], [p.c12, p.c11, 0.0], [0.0, 0.0, p.c66]];
    let z3 = p.z3(model.thickness);
    match model.theory {
        Theory::Kirchhoff => {
            let kappa = kirchhoff_curvatures();
            let kt = quadratic(&kappa, &scaled(&c, z3), r);
            let mt = quadratic(&[vec![w(1.0, 0, 0)]], &[vec![p.density * p.thickness]], r);
            (kt, mt)
        }
        Theory::Mindlin => {
            let [kappa, gamma, fields] = mindlin_strains();
            let s = model.shear_correction * p.c66 * p.thickness;
            let (m0, m2) = (p.density * p.thickness, p.density * z3);
            let mut kt = quadratic(&kappa, &scaled(&c, z3), r);
            kt.extend(quadratic(&gamma, &[vec![s, 0.0], vec![0.0, s]], r));
            let diag = vec![vec![m0, 0.0, 0.0], vec![0.0, m2, 0.0], vec![0.0, 0.0, m2]];
            (kt, quadratic(&fields, &diag, r))
        }
    }
}

/// Geometric stiffness on the w block of `space` (MODEL.md section 11; N
/// tension positive, uniform over the plate):
/// Kg = int [Nx W_x W_x^T + Ny W_y W_y^T + Nxy (W_x W_y^T + W_y W_x^T)] dA.
pub fn geometric_stiffness(space: &SplineSpace, nx: f64, ny: f64, nxy: f64) -> SparseColMat<usize, f64> {
    assemble_terms(space, &Tables::new(space, &[]), &geometric_terms(nx, ny, nxy))
}
