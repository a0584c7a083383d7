//! Input: the case as read (TOML, serde), its overrides, its validation
//! into a [`crate::Model`], and the paper's cases built in.

pub mod case_file;
pub(crate) mod checks;
pub mod config;
pub(crate) mod config_error;
pub mod discretization;
pub mod load;
pub mod mesh;
pub mod overrides;
pub(crate) mod patches;
pub mod presets;
pub mod schema;
pub(crate) mod stack;
pub(crate) mod validate;
