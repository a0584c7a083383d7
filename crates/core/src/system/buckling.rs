//! Linear buckling under the in-plane prestress (MODEL.md section 11): the
//! smallest load factor s > 0 with det(K_e + s Kg) = 0, K_e the elastic
//! stiffness and Kg the geometric stiffness of the whole `[load]` at factor
//! 1 (tension positive, so compression gives s > 0).
//!
//! With K_e positive definite the pencil is solved as Kg v = mu K_e v:
//! s = -1/mu for the most negative mu. Kg = int grad w^T N grad w dA is
//! positive semi-definite exactly when the resultant tensor
//! N = [[Nx, Nxy], [Nxy, Ny]] is (no compression in any direction): then no
//! s > 0 exists, which is known before any solve.
//!
//! - Dense path (up to [`crate::discretization::matrices::DENSE_LIMIT`]
//!   coordinates, dense or sparse storage):
//!   K_e = L L^T, then the symmetric L^-1 Kg L^-T by the QR algorithm.
//! - Sparse path (larger sparse storage): shift-invert Lanczos
//!   ([`lowest_modes`]) on the pencil (Kg, K_e), with the shift -c found by
//!   halving or doubling c until Kg + c K_e is only just positive definite
//!   (a sparse Cholesky each step), so the wanted mu is well separated.
//!
//! Every result carries its residual ||K_e v + s Kg v|| / ||K_e v||.
//!
//! A plate whose prestressed stiffness K_e + Kg is not positive definite
//! (s < 1) has buckled: [`check_not_buckled`] refuses it, once, before the
//! structural modes are computed, with an error naming `load`. The
//! analysis a user calls is [`crate::Model::buckling`]
//! ([`crate::analysis::buckling`]).

use crate::discretization::Matrices;
use crate::error::{approx, num, Error, Result};
use crate::linalg::lanczos::{lowest_modes, shifted, LanczosOptions};
use crate::linalg::op::spmv;
use crate::model::prestress::Prestress;
use crate::model::Model;
use crate::system::cost::Request;
use faer::sparse::SparseColMat;
use faer::{Mat, Side};
use serde::{Deserialize, Serialize};

/// Largest accepted residual ||K_e v + s Kg v|| / ||K_e v|| of a buckling pair.
pub const BUCKLING_RESIDUAL: f64 = 1e-8;

/// Largest load factor the sparse path looks for (the shift search stops there).
pub const MAX_LOAD_FACTOR: f64 = 1e12;

/// The linear buckling point of the `[load]` (serialized with the keys of
/// `aeroplate buckling --json` and Python's `Model.buckling()`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Buckling {
    /// Load factor s: the plate buckles under s times the whole `[load]`
    /// (s < 1: the given load is already past buckling).
    pub load_factor: f64,
    /// Dominant sine half-wave numbers (p along x, q along y) of the
    /// buckling mode, labelled as the natural modes are.
    pub mode: (usize, usize),
    /// The critical resultants s (Nx, Ny, Nxy) (N/m, tension positive).
    pub critical: Prestress,
    /// Size of the discretization used, (x, y) (the sine basis: half-waves).
    pub modes: (usize, usize),
    /// The eigen-solver's relative residual ||K_e v + s Kg v|| / ||K_e v||.
    pub residual: f64,
}

/// The `[load]` as a key's value in an error message.
pub(crate) fn shown(p: &Prestress) -> String {
    format!("nx = {}, ny = {}, nxy = {}", num(p.nx), num(p.ny), num(p.nxy))
}

pub(crate) fn no_compression(p: &Prestress) -> Error {
    Error::invalid(
        "load",
        shown(p),
        "no load factor s > 0 buckles the plate: the load does not compress it (give a negative nx or ny, \
         or a shear nxy)",
    )
}

/// The buckling point of assembled `mats` whose geometric stiffness
/// [`Matrices::kg`] is that of `prestress` at factor 1: the dense or the
/// sparse path of the module docs.
/// `modes` of the result is (0, 0) (the caller knows the discretization).
pub fn solve(mats: &Matrices, prestress: &Prestress) -> Result<Buckling> {
    solve_by(mats, prestress, if mats.has_dense() { Path::Dense } else { Path::Sparse })
}

/// Which eigen-solution of K_e v = -s Kg v finds the buckling point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    /// Cholesky K_e = L L^T and the symmetric eigenproblem of
    /// L^-1 Kg L^-T on dense copies.
    Dense,
    /// Shift-invert Lanczos on the sparse operators, with the shift found
    /// by sparse Cholesky tests of Kg + c K_e.
    Sparse,
}

/// [`solve`] by the path `path`, whatever the storage of `mats` (a
/// dense copy or a sparse view is made as needed).
pub fn solve_by(mats: &Matrices, prestress: &Prestress, path: Path) -> Result<Buckling> {
    let none = || no_compression(prestress);
    // Kg = int grad w^T N grad w dA is positive semi-definite exactly when
    // the resultant tensor N = [[Nx, Nxy], [Nxy, Ny]] is: then no s > 0 exists.
    let p = prestress;
    if p.nx >= 0.0 && p.ny >= 0.0 && p.nx * p.ny >= p.nxy * p.nxy {
        return Err(none());
    }
    let Some(kg) = &mats.kg else { return Err(none()) };
    let path = match path {
        Path::Dense => dense(&mats.k.to_dense(), &kg.to_dense()),
        Path::Sparse => sparse(&mats.k.sparse_view(), &kg.sparse_view()),
    };
    let (factor, v, residual) = path.map_err(|e| e.unwrap_or_else(none))?;
    if residual.is_nan() || residual > BUCKLING_RESIDUAL {
        return Err(Error::Residual { what: "buckling eigenpair".into(), value: residual, limit: BUCKLING_RESIDUAL });
    }
    let n = v.len();
    let mode = mats.labels_of(Mat::from_fn(n, 1, |i, _| v[i]).as_ref())[0];
    Ok(Buckling { load_factor: factor, mode, critical: prestress.scaled(factor), modes: (0, 0), residual })
}

/// ||K_e v + s Kg v|| / ||K_e v|| from the products K_e v and Kg v.
fn relative(kev: &[f64], kgv: &[f64], s: f64) -> f64 {
    let r: f64 = kev.iter().zip(kgv).map(|(a, b)| (a + s * b).powi(2)).sum();
    let d: f64 = kev.iter().map(|a| a * a).sum();
    (r / d).sqrt()
}

/// The failure of a path: `None` when no s > 0 exists (no compression).
type PathResult = std::result::Result<(f64, Vec<f64>, f64), Option<Error>>;

/// Dense path: `k` = K_e + Kg (prestressed), `kg` = Kg.
fn dense(k: &Mat<f64>, kg: &Mat<f64>) -> PathResult {
    let n = k.nrows();
    let ke = k - kg;
    // Kg x = mu K_e x: s = -1 / mu of the most negative mu.
    let (values, vectors) =
        crate::linalg::eigen::pencil_eigen(kg.as_ref(), ke.as_ref(), "elastic stiffness matrix K_e").map_err(Some)?;
    let scale = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mu = values[0];
    if mu.is_nan() || mu >= -1e-12 * scale {
        return Err(None);
    }
    let s = -1.0 / mu;
    let x = vectors.col(0).to_owned();
    let v: Vec<f64> = (0..n).map(|i| x[i]).collect();
    let (kev, kgv) = (&ke * &x, kg * &x);
    let kev: Vec<f64> = (0..n).map(|i| kev[i]).collect();
    let kgv: Vec<f64> = (0..n).map(|i| kgv[i]).collect();
    let residual = relative(&kev, &kgv, s);
    Ok((s, v, residual))
}

/// Whether A is positive definite, by a sparse Cholesky factorisation.
fn positive_definite(a: &SparseColMat<usize, f64>) -> bool {
    a.sp_cholesky(Side::Lower).is_ok()
}

/// Sparse path: `k` = K_e + Kg (prestressed), `kg` = Kg.
fn sparse(k: &SparseColMat<usize, f64>, kg: &SparseColMat<usize, f64>) -> PathResult {
    let ke = shifted(k, kg, 1.0);
    // Kg + c K_e is positive definite exactly when s > 1/c: find c within
    // a factor 2 above 1/s.
    let pd = |c: f64| positive_definite(&shifted(kg, &ke, -c));
    let mut c = 1.0;
    if pd(c) {
        loop {
            if 1.0 / c >= MAX_LOAD_FACTOR {
                return Err(None);
            }
            if !pd(c / 2.0) {
                break;
            }
            c /= 2.0;
        }
    } else {
        loop {
            c *= 2.0;
            if c > 1e12 {
                // No shift makes Kg + c K_e positive definite: K_e is not.
                return Err(Some(Error::NotPositiveDefinite {
                    matrix: "elastic stiffness matrix K_e (no shift c makes Kg + c K_e so)".into(),
                    pivot: None,
                    value: None,
                }));
            }
            if pd(c) {
                break;
            }
        }
    }
    let n = ke.nrows();
    let opts = LanczosOptions { shift: Some(-c), ..LanczosOptions::default() };
    let pairs = lowest_modes(kg, &ke, 3.min(n), &opts).map_err(Some)?;
    let mu = pairs.values[0];
    if mu.is_nan() || mu >= 0.0 {
        return Err(None);
    }
    let factor = -1.0 / mu;
    let v: Vec<f64> = (0..n).map(|i| pairs.vectors[(i, 0)]).collect();
    let (mut kev, mut kgv) = (vec![0.0; n], vec![0.0; n]);
    spmv(&ke, &v, &mut kev);
    spmv(kg, &v, &mut kgv);
    let residual = relative(&kev, &kgv, factor);
    Ok((factor, v, residual))
}

/// Refuse a structure that has buckled under its prestress (MODEL.md
/// section 11): when the prestressed stiffness K = K_e + Kg of `mats` is not
/// positive definite (a Cholesky factorisation fails; nothing is solved
/// when it succeeds or when there is no prestress), the error names `load`
/// and gives the load factor s < 1 and the buckling mode. Every analysis
/// that needs the structural modes passes here first
/// ([`crate::AeroelasticSystem::new`]).
pub fn check_not_buckled(mats: &Matrices, prestress: &Prestress) -> Result<()> {
    if prestress.is_zero() {
        return Ok(());
    }
    let fine = if mats.has_dense() {
        mats.k.to_dense().llt(Side::Lower).is_ok()
    } else {
        positive_definite(&mats.k.sparse_view())
    };
    if fine {
        return Ok(());
    }
    let reason = match solve(mats, prestress) {
        Ok(b) => format!(
            "the plate buckles at load factor s = {} (< 1) in mode ({}, {}) (critical nx = {}, ny = {}, nxy = {} \
             N/m): the prestressed stiffness is not positive definite, so there are no vibration modes to analyse \
             (see `aeroplate buckling`)",
            approx(b.load_factor),
            b.mode.0,
            b.mode.1,
            approx(b.critical.nx),
            approx(b.critical.ny),
            approx(b.critical.nxy)
        ),
        Err(_) => "the plate has buckled under this load: the prestressed stiffness is not positive definite".into(),
    };
    Err(Error::invalid("load", shown(prestress), reason))
}

/// The matrices of `model`'s discretization, refused first when the
/// structure has buckled under its prestress ([`check_not_buckled`]): what
/// every analysis that needs the structural modes starts from. The
/// system's estimated cost is checked against the model's limits before
/// anything is assembled ([`Model::check_cost`]).
pub fn assemble_unbuckled(model: &Model) -> Result<Matrices> {
    model.check_cost(&Request::System)?;
    let matrices = model.discretization().assemble(model.structure())?;
    check_not_buckled(&matrices, &model.structure().prestress)?;
    Ok(matrices)
}
