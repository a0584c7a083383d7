//! A dynamic output-feedback compensator: the designed LQG controller in
//! physical units, ready to join any discretization of the structure.
//!
//! ```text
//! x_t = A x + B y,    V = C x
//! ```
//!
//! with y the patches' sensor readings (m for a point sensor, the
//! patch's K2 reading for a strain sensor; MODEL.md section 13), V their
//! voltages (V) and t in seconds. It talks to the plate only through y and
//! V, so the same compensator is joined to the design model, to a
//! model of more modes and to the whole discretization (docs/control.md).

use faer::Mat;

/// A compensator of order n_c with p sensors and p patches.
#[derive(Debug, Clone, PartialEq)]
pub struct Compensator {
    /// A (n_c x n_c, 1/s).
    pub a: Mat<f64>,
    /// B (n_c x p, per sensor unit per second).
    pub b: Mat<f64>,
    /// C (p x n_c, V).
    pub c: Mat<f64>,
    /// The Mach number it was designed at.
    pub design_mach: f64,
    /// The structural modes of its design model.
    pub design_modes: usize,
}

impl Compensator {
    /// Its order n_c (states).
    pub fn order(&self) -> usize {
        self.a.nrows()
    }
}
