//! Reading a case: the file (or the built-in case), then `--set` overrides,
//! then the core's validation. Errors keep the file name beside the core's
//! key, value and reason.

use aeroplate::input::overrides::Override;
use aeroplate::{AeroelasticSystem, Config, Error, Model};
use std::fmt;
use std::path::Path;

/// An error with where it came from.
#[derive(Debug)]
pub struct CliError {
    /// The config file, if the error concerns one.
    pub file: Option<String>,
    /// The core's error.
    pub error: Error,
}

impl CliError {
    /// Whether the user's input is at fault (exit status 2).
    pub fn is_input(&self) -> bool {
        self.error.is_input_error()
    }
}

impl From<Error> for CliError {
    fn from(error: Error) -> Self {
        CliError { file: None, error }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.file {
            Some(file) => write!(f, "{file}: {}", self.error),
            None => write!(f, "{}", self.error),
        }
    }
}

/// Read `path` (or the preset `preset`, or the built-in case) and apply `sets`.
pub fn config(path: Option<&Path>, preset: Option<&str>, sets: &[String]) -> Result<Config, CliError> {
    let file = path.map(|p| p.display().to_string());
    let with_file = |error: Error| CliError { file: file.clone(), error };
    let cfg = match (path, preset) {
        (Some(p), Some(name)) => {
            return Err(CliError::from(Error::invalid(
                "--preset",
                name,
                format!("give a case file ({}) or a preset, not both", p.display()),
            )))
        }
        (None, Some(name)) => aeroplate::input::presets::preset(name)?.config,
        (None, None) => Config::default(),
        (Some(p), None) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| with_file(Error::Parse(format!("cannot read the file: {e}"))))?;
            Config::from_toml_str(&text).map_err(with_file)?
        }
    };
    apply(cfg, sets)
}

/// Apply `--set KEY=VALUE` overrides in order, with the file's checks.
pub fn apply(cfg: Config, sets: &[String]) -> Result<Config, CliError> {
    let overrides = sets.iter().map(|s| Override::parse(s)).collect::<aeroplate::Result<Vec<_>>>()?;
    Ok(aeroplate::input::overrides::apply(&cfg, &overrides)?)
}

/// Read, override and validate (errors keep the file name).
pub fn model(path: Option<&Path>, preset: Option<&str>, sets: &[String]) -> Result<Model, CliError> {
    let cfg = config(path, preset, sets)?;
    let file = path.map(|p| p.display().to_string());
    cfg.validate().map_err(|error| CliError { file, error })
}

/// Read, override, validate and assemble.
pub fn system(path: Option<&Path>, preset: Option<&str>, sets: &[String]) -> Result<AeroelasticSystem, CliError> {
    Ok(model(path, preset, sets)?.system()?)
}
