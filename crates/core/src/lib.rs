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
//! cfg.modes.x = 6;
//! cfg.modes.y = 2;
//! let system = cfg.validate()?.system()?;
//! let fundamental = &system.natural_modes()[0];
//! assert_eq!((fundamental.p, fundamental.q), (1, 1));
//! let flutter = system.critical_mach()?;
//! assert_eq!(flutter.status, FlutterStatus::Flutter);
//! let ma_c = flutter.critical_mach.unwrap();
//! assert!(ma_c > 1.5 && ma_c < 10.0);
//! # Ok::<(), aeroplate::Error>(())
//! ```

pub mod aero;
pub mod alignment;
pub mod assembly;
pub mod basis;
pub mod blocks;
pub mod config;
pub mod control;
pub mod convergence;
pub mod eigen;
pub mod error;
pub mod flutter;
pub mod hqr;
pub mod integrals;
pub mod laminate;
pub mod material;
pub mod mindlin;
pub mod model;
pub mod patch;
pub mod presets;
pub mod propagator;
pub mod response;
pub mod search;
#[doc(hidden)]
pub mod spline;
pub mod structural;
pub mod study;
pub mod system;
pub mod tracking;
mod validate;

pub use aero::Piston;
pub use assembly::SineMatrices;
pub use basis::{Rect, SineBasis};
pub use config::{Config, Theory};
pub use eigen::{NaturalMode, Spectrum};
pub use error::{Error, Result};
pub use faer::c64;
pub use flutter::{FlutterResult, FlutterStatus};
pub use laminate::Laminate;
pub use material::Pattern;
pub use model::Model;
pub use response::{InitialState, Load, LoadShape, ProbeResponse, Response, ResponseSpec};
pub use system::AeroelasticSystem;

impl Model {
    /// Assemble this model's aeroelastic system (once; any Mach number after).
    pub fn system(&self) -> Result<AeroelasticSystem> {
        AeroelasticSystem::new(self)
    }
}
