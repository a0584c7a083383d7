//! The first-order shear deformation (Mindlin) plate: assembly of the
//! Mach-independent matrices in closed form (docs/theory-mindlin.md).
//!
//! Kinematics u = z phi_x, v = z phi_y, w = w (a symmetric laminate, B = 0,
//! so the in-plane stretching decouples and is left out). Three generalised
//! coordinates per half-wave pair (i, j) of the simply supported (SS2)
//! Navier family
//!
//! ```text
//! w     ~ W_ij = sin(alpha_i x) sin(beta_j y)
//! phi_x ~ X_ij = cos(alpha_i x) sin(beta_j y)
//! phi_y ~ Y_ij = sin(alpha_i x) cos(beta_j y)
//! ```
//!
//! laid out in three blocks [w | phi_x | phi_y], each in the order of
//! [`SineBasis::label`] (so [`Matrices::w_row`](crate::Matrices::w_row) works unchanged).
//! Energies over any rectangle R with constant section properties:
//!
//! ```text
//! U = 1/2 int_R [ D11 phx,x^2 + 2 D12 phx,x phy,y + D22 phy,y^2 + D66 (phx,y + phy,x)^2
//!               + S ((w,x + phx)^2 + (w,y + phy)^2) ] dA,   S = kappa sum_k G_k t_k
//! T = 1/2 int_R [ I0 w,t^2 + I2 (phx,t^2 + phy,t^2) ] dA
//! ```
//!
//! Every integral is a product of the 1-D integrals
//! [`crate::discretization::sine::integrals::ss`] and [`crate::discretization::sine::integrals::cc`].
//!
//! The patch (top face, h/2 <= z <= h/2 + h_p, neutral plane not shifted,
//! as in the Kirchhoff model) follows the same kinematics: bending Z3 c_ij on
//! the rotations' curvatures, rotary inertia rho_p Z3, mass rho_p h_p on w,
//! and its own transverse shear kappa c66 h_p on (w,x + phx, w,y + phy), with
//! c66 standing in for the patch's transverse shear modulus (the model's
//! patch is isotropic in its plane; PZT-4's c44 = 25.6 GPa is close to its
//! c66 = 30.6 GPa). The shear is included because a PZT patch is far
//! stiffer in shear than the polymer plate it sits on: leaving it out would
//! make the patched region artificially soft in shear.
//!
//! The piezoelectric moment acts on the rotations: the voltage's virtual work
//! -e31 (V0/h_p) Z2 int_patch (phx,x + phy,y) dA gives
//! K2 = -e31 / h_p Z2 int_patch (X_x, Y_y) on the rotation coordinates, zero
//! on w: with phi = -grad w this is the Kirchhoff K2 of MODEL.md section 3.
//! Piston-theory loads, the pressure load and the sensor act on w only.

use crate::discretization::matrices::{DominantCoordinate, Matrices};
use crate::discretization::sine::basis::SineBasis;
use crate::discretization::sine::integrals::{convection_along, geometric, gram, load, s1, Part, Tables, Trig};
use crate::linalg::op::Op;
use crate::model::control::{active_damping, active_mass, active_stiffness, sensor_rows};
use crate::model::geometry::Rect;
use crate::model::structure::Structure;
use faer::Mat;
use std::sync::Arc;

/// Which field a generalised coordinate belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// Transverse displacement w (W_ij = sin sin).
    W,
    /// Rotation phi_x (X_ij = cos sin).
    PhiX,
    /// Rotation phi_y (Y_ij = sin cos).
    PhiY,
}

/// Section constants of an FSDT plate region, per unit area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Bending stiffnesses (D11, D12, D22, D66) (N m).
    pub d: [f64; 4],
    /// Transverse shear stiffness S = kappa * sum_k G13_k t_k (N/m) on the xz
    /// face (kappa A55).
    pub shear: f64,
    /// Bending-twist and shear-coupling constants (D16, D26, kappa A45),
    /// and kappa A44 on the yz face (MODEL.md section 10); zero, zero,
    /// zero and `shear` for isotropic layers.
    pub twist: [f64; 4],
    /// Mass per unit area I0 (kg/m^2).
    pub i0: f64,
    /// Rotary inertia I2 (kg).
    pub i2: f64,
}

/// Field and basis index of generalised coordinate `c` (3 blocks of N).
pub fn coordinate(basis: &SineBasis, c: usize) -> (Field, usize) {
    let n = basis.len();
    match c / n {
        0 => (Field::W, c),
        1 => (Field::PhiX, c - n),
        _ => (Field::PhiY, c - 2 * n),
    }
}

/// A 3N x 3N matrix from an entry rule on (field, (i, j), field, (k, l)).
fn fill(basis: &SineBasis, entry: impl Fn(Field, (usize, usize), Field, (usize, usize)) -> f64) -> Mat<f64> {
    let n = 3 * basis.len();
    Mat::from_fn(n, n, |p, q| {
        let (fp, np) = coordinate(basis, p);
        let (fq, nq) = coordinate(basis, q);
        entry(fp, basis.label(np), fq, basis.label(nq))
    })
}

/// Mass matrix over rectangle `r`: I0 int W W^T on w, I2 int X X^T and
/// I2 int Y Y^T on the rotations (the second variation of T).
pub fn mass(basis: &SineBasis, r: &Rect, i0: f64, i2: f64) -> Mat<f64> {
    let t = Tables::new(basis, r);
    fill(basis, |fp, (i, j), fq, (k, l)| {
        let (sx, cx, sy, cy) = (t.ssx[i - 1][k - 1], t.ccx[i - 1][k - 1], t.ssy[j - 1][l - 1], t.ccy[j - 1][l - 1]);
        match (fp, fq) {
            (Field::W, Field::W) => i0 * sx * sy,
            (Field::PhiX, Field::PhiX) => i2 * cx * sy,
            (Field::PhiY, Field::PhiY) => i2 * sx * cy,
            _ => 0.0,
        }
    })
}

/// Stiffness matrix over rectangle `r` of a section with bending constants
/// `d` = (D11, D12, D22, D66) and transverse shear stiffness `shear`: the
/// second variation of U (module docs), block by block.
pub fn stiffness(basis: &SineBasis, r: &Rect, d: [f64; 4], shear: f64) -> Mat<f64> {
    let t = Tables::new(basis, r);
    let [d11, d12, d22, d66] = d;
    let s = shear;
    fill(basis, |fp, (i, j), fq, (k, l)| {
        let (ai, bj, ak, bl) = (basis.alpha(i), basis.beta(j), basis.alpha(k), basis.beta(l));
        let (sx, cx, sy, cy) = (t.ssx[i - 1][k - 1], t.ccx[i - 1][k - 1], t.ssy[j - 1][l - 1], t.ccy[j - 1][l - 1]);
        match (fp, fq) {
            // int S (W_x W_x + W_y W_y)
            (Field::W, Field::W) => s * (ai * ak * cx * sy + bj * bl * sx * cy),
            // int S W_x,p X_q and its transpose
            (Field::W, Field::PhiX) => s * ai * cx * sy,
            (Field::PhiX, Field::W) => s * ak * cx * sy,
            // int S W_y,p Y_q and its transpose
            (Field::W, Field::PhiY) => s * bj * sx * cy,
            (Field::PhiY, Field::W) => s * bl * sx * cy,
            // int D11 X_x X_x + D66 X_y X_y + S X X
            (Field::PhiX, Field::PhiX) => d11 * ai * ak * sx * sy + d66 * bj * bl * cx * cy + s * cx * sy,
            // int D22 Y_y Y_y + D66 Y_x Y_x + S Y Y
            (Field::PhiY, Field::PhiY) => d22 * bj * bl * sx * sy + d66 * ai * ak * cx * cy + s * sx * cy,
            // int D12 X_x,p Y_y,q + D66 X_y,p Y_x,q
            (Field::PhiX, Field::PhiY) => d12 * ai * bl * sx * sy + d66 * bj * ak * cx * cy,
            // int D12 Y_y,p X_x,q + D66 Y_x,p X_y,q
            (Field::PhiY, Field::PhiX) => d12 * bj * ak * sx * sy + d66 * ai * bl * cx * cy,
        }
    })
}

/// int_R (phi_x,x + phi_y,y) dA per generalised coordinate: -alpha_i
/// int sin int sin on phi_x, -beta_j int sin int sin on phi_y, zero on w.
pub fn rotation_curvature_sum(basis: &SineBasis, r: &Rect) -> Vec<f64> {
    (0..3 * basis.len())
        .map(|c| {
            let (f, n) = coordinate(basis, c);
            let (i, j) = basis.label(n);
            let s = s1(i, r.x, basis.a) * s1(j, r.y, basis.b);
            match f {
                Field::W => 0.0,
                Field::PhiX => -basis.alpha(i) * s,
                Field::PhiY => -basis.beta(j) * s,
            }
        })
        .collect()
}

/// An N x N matrix on w as the w block of a 3N x 3N matrix (zero elsewhere).
fn on_w(a: &Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    Mat::from_fn(3 * n, 3 * n, |p, q| if p < n && q < n { a[(p, q)] } else { 0.0 })
}

/// The base plate's section: laminate D, S = kappa A55 on xz and kappa A44
/// on yz (A55 = sum_k G13 t_k, A44 = sum_k G23 t_k rotated by the ply
/// angles; for isotropic layers both are A66 = sum_k G_k t_k, bit for bit),
/// I0, I2.
pub fn plate_section(s: &Structure) -> Section {
    let lam = &s.laminate;
    let d = &lam.d;
    let k = s.shear_correction;
    Section {
        d: [d[(0, 0)], d[(0, 1)], d[(1, 1)], d[(2, 2)]],
        shear: k * lam.shear[(0, 0)],
        twist: [d[(0, 2)], d[(1, 2)], k * lam.shear[(0, 1)], k * lam.shear[(1, 1)]],
        i0: lam.i0,
        i2: lam.i2,
    }
}

/// The strain parts of coordinate (field, (i, j)): curvatures
/// (phx_x, phy_y, phx_y + phy_x) and shears (w_x + phx, w_y + phy)
/// (`None` where the field does not enter).
fn strains(basis: &SineBasis, f: Field, (i, j): (usize, usize)) -> [Option<Part>; 5] {
    use Trig::{C, S};
    let (a, b) = (basis.alpha(i), basis.beta(j));
    let part = |coef: f64, x: Trig, y: Trig| Some(Part { coef, x, y });
    match f {
        Field::W => [None, None, None, part(a, C, S), part(b, S, C)],
        Field::PhiX => [part(-a, S, S), None, part(b, C, C), part(1.0, C, S), None],
        Field::PhiY => [None, part(-b, S, S), part(a, C, C), None, part(1.0, S, C)],
    }
}

/// The stiffness over rectangle `r` of the couplings a general laminate
/// adds (MODEL.md section 10): the second variation of
/// 1/2 int [2 D16 k1 k3 + 2 D26 k2 k3 + 2 S45 g_xz g_yz + (S44 - S55) g_yz^2] dA
/// (k the curvatures, g the shears; `shear` = S55 is in [`stiffness`]),
/// closed form with the sin-cos tables. D16, D26 and S45 couple modes of
/// unlike parity: the sine series then converges slowly.
pub fn twist_stiffness(basis: &SineBasis, r: &Rect, twist: [f64; 4], shear: f64) -> Mat<f64> {
    let t = Tables::new(basis, r);
    let [d16, d26, s45, s44] = twist;
    let pairs = [(0, 2, d16), (2, 0, d16), (1, 2, d26), (2, 1, d26), (3, 4, s45), (4, 3, s45), (4, 4, s44 - shear)];
    fill(basis, |fp, p, fq, q| {
        let (sp, sq) = (strains(basis, fp, p), strains(basis, fq, q));
        pairs.iter().filter(|e| e.2 != 0.0).filter_map(|&(a, b, c)| Some(c * t.product(sp[a]?, p, sq[b]?, q))).sum()
    })
}

/// Assemble every Mach-independent matrix of `model` by FSDT, in closed form
/// (with the prestress's geometric stiffness on w, MODEL.md section 11, and
/// the yawed flow's Ax, section 12).
pub fn assemble(model: &Structure, basis: &SineBasis) -> Matrices {
    let basis = *basis;
    let n = basis.len();
    let plate = plate_section(model);
    let mut m = mass(&basis, &model.plate, plate.i0, plate.i2);
    let mut k = stiffness(&basis, &model.plate, plate.d, plate.shear);
    if plate.twist != [0.0, 0.0, 0.0, plate.shear] {
        k += twist_stiffness(&basis, &model.plate, plate.twist, plate.shear);
    }
    let mut k2 = Vec::new();
    for p in &model.patches {
        let h = model.thickness;
        let z3 = p.z3(h);
        m += mass(&basis, &p.rect, p.density * p.thickness, p.density * z3);
        let d = [z3 * p.c11, z3 * p.c12, z3 * p.c11, z3 * p.c66];
        k += stiffness(&basis, &p.rect, d, model.shear_correction * p.c66 * p.thickness);
        let s = -p.e31 / p.thickness * p.z2(h);
        k2.push(rotation_curvature_sum(&basis, &p.rect).into_iter().map(|v| s * v).collect());
    }
    let ad = on_w(&gram(&basis, &model.plate));
    let ax = on_w(&convection_along(&basis, &model.plate, model.flow_direction()));
    // The geometric stiffness of the prestress acts on w (MODEL.md section 11).
    let kg = (!model.prestress.is_zero()).then(|| {
        let ps = &model.prestress;
        on_w(&geometric(&basis, &model.plate, ps.nx, ps.ny, ps.nxy))
    });
    if let Some(kg) = &kg {
        k += kg;
    }
    let mut f = load(&basis, &model.plate);
    f.resize(3 * n, 0.0);
    let labels: Vec<(usize, usize)> = (0..3 * n).map(|c| basis.label(coordinate(&basis, c).1)).collect();
    let is_w: Vec<bool> = (0..3 * n).map(|c| c < n).collect();
    let mut mats = Matrices {
        mp: Op::Dense(Mat::zeros(3 * n, 3 * n)),
        kp: Op::Dense(Mat::zeros(3 * n, 3 * n)),
        m: Op::Dense(m),
        k: Op::Dense(k),
        kg: kg.map(Op::Dense),
        ax: Op::Dense(ax),
        ad: Op::Dense(ad),
        cp: None,
        k2,
        sensors: Vec::new(),
        f,
        labels,
        is_w,
        mode_labels: Arc::new(DominantCoordinate),
    };
    if let Some(c) = &model.control {
        mats.sensors = sensor_rows(c, &mats.k2, |x, y| mats.w_row(&basis.values_at(x, y)));
        mats.mp = Op::Dense(active_mass(c, &mats.k2, &mats.sensors));
        mats.kp = Op::Dense(active_stiffness(c, &mats.k2, &mats.sensors));
        mats.cp = c.has_damping().then(|| Op::Dense(active_damping(c, &mats.k2, &mats.sensors)));
    }
    mats
}
