//! The air over the plate, as first-order piston theory sees it.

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
