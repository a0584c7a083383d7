//! The validated model: what [`crate::Config::validate`] returns and every
//! analysis takes. Holding a `Model` means every input passed its checks.

pub mod control;
pub mod laminate;
pub mod material;
pub mod patch;
pub mod piston;

use crate::discretization::sine::basis::{Rect, SineBasis};
use crate::input::config::{Config, Theory};
use crate::model::laminate::Laminate;
use crate::model::patch::Patch;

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

/// The air of first-order piston theory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flow {
    /// rho_air (kg/m^3).
    pub air_density: f64,
    /// c_air (m/s).
    pub speed_of_sound: f64,
    /// Whether the damping term mu Ad is kept.
    pub aerodynamic_damping: bool,
}

/// Settings of the critical-Mach search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// Lowest Mach number searched.
    pub mach_min: f64,
    /// Highest Mach number searched.
    pub mach_max: f64,
    /// Largest scan step.
    pub mach_step: f64,
    /// Tolerance on the critical Mach number.
    pub tolerance: f64,
}

/// A validated case: plate, laminate, patch, control, flow and basis.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The configuration it was built from (validated).
    pub config: Config,
    /// The plate's extent [0, a] x [0, b].
    pub plate: Rect,
    /// Plate thickness h (m).
    pub thickness: f64,
    /// Laminate resultants of the base plate.
    pub laminate: Laminate,
    /// The piezoelectric patch, if any.
    pub patch: Option<Patch>,
    /// The feedback law, if a patch carries one.
    pub control: Option<Control>,
    /// The air.
    pub flow: Flow,
    /// The sine basis.
    pub basis: SineBasis,
    /// The flutter-search settings.
    pub search: Search,
    /// Structural modes kept in the aeroelastic analyses (all when `None`).
    pub retained: Option<usize>,
    /// Plate theory of the structural model.
    pub theory: Theory,
    /// Shear correction factor kappa (Mindlin only).
    pub shear_correction: f64,
}

impl Model {
    /// Plate length a along the flow (m).
    pub fn length(&self) -> f64 {
        self.plate.x[1]
    }
    /// Plate width b (m).
    pub fn width(&self) -> f64 {
        self.plate.y[1]
    }
    /// Bending stiffness D11 of the base plate (N m), the scale of lambda = zeta a^3 / D11.
    pub fn d11(&self) -> f64 {
        self.laminate.d[(0, 0)]
    }
    /// omega_bar = omega h sqrt(rho_M / E_M), the paper's dimensionless frequency.
    pub fn omega_bar(&self, omega: f64) -> f64 {
        let m = &self.config.matrix;
        omega * self.thickness * (m.density / m.youngs_modulus).sqrt()
    }
}
