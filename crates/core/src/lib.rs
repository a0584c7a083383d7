//! # aeroplate
//!
//! Supersonic panel flutter of simply supported, functionally graded,
//! multilayer GPL-reinforced polymer plates with a bonded piezoelectric
//! patch, first-order piston theory and displacement/acceleration feedback
//! (Chen, Han, Liu, Zhang, Appl. Sci. 2022, 12, 1244; the equations as
//! restored in the project's `MODEL.md`).
//!
//! Data flows one way: [`Config`] (serde, TOML) -> [`Config::validate`] ->
//! [`Model`] -> [`AeroelasticSystem::new`] (assembled once) -> analyses
//! ([`AeroelasticSystem::natural_modes`], [`AeroelasticSystem::eigenvalues`],
//! [`AeroelasticSystem::critical_mach`]). Errors are values ([`Error`]); the
//! crate prints nothing and keeps no global state.
//!
//! ```
//! use aeroplate::{Config, FlutterStatus};
//!
//! // The paper's Section 4.3 plate, built from code, with O-GPL instead of X.
//! let mut cfg = Config::default();
//! cfg.gpl.pattern = aeroplate::Pattern::O;
//! cfg.modes.x = Some(6);
//! cfg.modes.y = Some(2);
//! cfg.modes.retained = None; // the whole 6 x 2 basis
//! let system = cfg.validate()?.system()?;
//! let fundamental = &system.natural_modes()[0];
//! assert_eq!((fundamental.p, fundamental.q), (1, 1));
//! let flutter = system.critical_mach()?;
//! assert_eq!(flutter.status, FlutterStatus::Flutter);
//! let ma_c = flutter.critical_mach.unwrap();
//! assert!(ma_c > 1.5 && ma_c < 10.0);
//! # Ok::<(), aeroplate::Error>(())
//! ```

// The core does no I/O: results and errors are returned, never printed.
#![deny(clippy::print_stdout, clippy::print_stderr)]

pub mod analysis;
pub mod discretization;
pub mod error;
pub mod input;
pub mod linalg;
pub mod model;
pub mod studies;
pub mod system;

pub use analysis::buckling::Buckling;
pub use analysis::excitation::{InitialOptions, LoadOptions};
pub use analysis::flutter::{FlutterResult, FlutterStatus};
pub use analysis::response::{InitialState, Load, LoadShape, ProbeResponse, Response, ResponseSpec};
pub use analysis::spectrum::{NaturalMode, Spectrum};
pub use discretization::sine::basis::SineBasis;
pub use discretization::{Discretization, Matrices};
pub use error::{Error, Result};
pub use faer::c64;
pub use input::config::{Config, Theory};
pub use model::geometry::Rect;
pub use model::laminate::Laminate;
pub use model::material::Pattern;
pub use model::piston::Piston;
pub use model::prestress::Prestress;
pub use model::Model;
pub use system::aeroelastic::AeroelasticSystem;

impl Model {
    /// Assemble this model's aeroelastic system (once; any Mach number after).
    /// A numerical failure of the assembly is a numerical error
    /// ([`Error::is_numerical`]) whose variant says what failed; the inputs known to cause one (a sliver patch, a graded
    /// mesh finer than rounding allows) are refused by [`Config::validate`]
    /// first, naming their key.
    pub fn system(&self) -> Result<AeroelasticSystem> {
        AeroelasticSystem::new(self)
    }
}
