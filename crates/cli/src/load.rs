//! Reading a case: the file (or the built-in case), then `--set` overrides,
//! then the core's validation. Errors keep the file name beside the core's
//! key, value and reason.

use aeroplate::input::overrides::Override;
use aeroplate::model::limits::Limits;
use aeroplate::{Config, Error, Model};
use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use aeroplate::input::case_file::{case_config, READ_LIMIT};

/// An error with where it came from.
#[derive(Debug)]
pub enum CliError {
    /// The core's error (bad input or a failed analysis).
    Core {
        /// The config file, if the error concerns one.
        file: Option<String>,
        /// The core's error.
        error: Error,
    },
    /// Some points of a study failed (their rows hold the reasons): an input
    /// error (exit status 2) when any failed on its input, else a failed
    /// analysis (1).
    Points {
        /// The config file (and the options that made the case), if any.
        file: Option<String>,
        /// How many points failed.
        failed: usize,
        /// How many points the study has.
        total: usize,
        /// The error of the first failed point.
        first: Error,
        /// Whether any point failed on its input.
        input: bool,
    },
    /// Reading or writing a file (or stdout) failed: exit status 1.
    Io {
        /// The file (`-` for stdout).
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
}

impl CliError {
    /// The core's error `error`, found in the config file `file`.
    pub fn in_file(file: Option<String>, error: Error) -> Self {
        CliError::Core { file, error: flagged(error) }
    }

    /// An I/O failure on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        CliError::Io { path: path.to_path_buf(), source }
    }

    /// This error with `origin` ([`origin`]: the file and the `--set` /
    /// `--vary` that made the case) as its context, when there is one.
    pub fn with_origin(self, origin: Option<String>) -> Self {
        match self {
            CliError::Core { file, error } => CliError::Core { file: origin.or(file), error },
            CliError::Points { file, failed, total, first, input } => {
                CliError::Points { file: origin.or(file), failed, total, first, input }
            }
            other => other,
        }
    }

    /// Whether the user's input is at fault (exit status 2).
    pub fn is_input(&self) -> bool {
        match self {
            CliError::Core { error, .. } => error.is_input_error(),
            CliError::Points { input, .. } => *input,
            CliError::Io { .. } => false,
        }
    }

    /// Whether this is stdout's reader having gone away (`aeroplate ... | head`).
    pub fn is_closed_stdout(&self) -> bool {
        matches!(self, CliError::Io { path, source }
            if path.as_os_str() == "-" && source.kind() == std::io::ErrorKind::BrokenPipe)
    }
}

impl From<Error> for CliError {
    fn from(error: Error) -> Self {
        CliError::Core { file: None, error: flagged(error) }
    }
}

/// The CLI flag that gives the input a core key names when that input is
/// not a case key: `override` (a `KEY=VALUE` text) is `--set`,
/// `study.axis` (a `KEY=VALUES` text) and `study.points` (the product of
/// the axes) are `--vary`.
pub fn flag_of(key: &str) -> Option<&'static str> {
    match key {
        "override" => Some("--set"),
        "study.axis" | "study.points" => Some("--vary"),
        _ => None,
    }
}

/// `error` with a key that names a front-end input ([`flag_of`]) renamed
/// to its CLI flag, as the user typed it.
pub fn flagged(error: Error) -> Error {
    match error {
        Error::InvalidParameter { key, value, reason } => match flag_of(&key) {
            Some(flag) => Error::InvalidParameter { key: flag.to_string(), value, reason },
            None => Error::InvalidParameter { key, value, reason },
        },
        other => other,
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Core { file, error } => f.write_str(&aeroplate::error::in_context(file.as_deref(), error)),
            CliError::Points { file, failed, total, first, .. } => {
                if let Some(file) = file {
                    write!(f, "{}: ", aeroplate::error::escaped(file))?;
                }
                write!(f, "{failed} of {total} points failed (their rows give the reasons); the first: {first}")
            }
            CliError::Io { path, source } if path.as_os_str() == "-" => write!(f, "cannot write to stdout: {source}"),
            CliError::Io { path, source } => write!(f, "cannot write {}: {source}", path.display()),
        }
    }
}

/// Where a case came from, for the context of its errors: the file (or
/// `--preset NAME`, or the built-in case) and the `--set` and `--vary`
/// options that changed it, e.g. `case.toml (--set control.kd=1e5, --vary
/// gpl.pattern=X,O)`; `None` for the built-in case as it is.
pub fn origin(file: Option<&Path>, preset: Option<&str>, sets: &[String], vary: &[String]) -> Option<String> {
    let changes: Vec<String> =
        sets.iter().map(|s| format!("--set {s}")).chain(vary.iter().map(|v| format!("--vary {v}"))).collect();
    let source = match (file, preset) {
        (Some(p), _) => Some(p.display().to_string()),
        (None, Some(name)) => Some(format!("--preset {name}")),
        (None, None) => None,
    };
    match (source, changes.is_empty()) {
        (Some(s), true) => Some(s),
        (Some(s), false) => Some(format!("{s} ({})", changes.join(", "))),
        (None, false) => Some(format!("the built-in case ({})", changes.join(", "))),
        (None, true) => None,
    }
}

/// The case in the file `path`: at most [`READ_LIMIT`] bytes read, then the
/// core's checks of a case file ([`case_config`]: the size cap, UTF-8, TOML).
fn read_case(path: &Path) -> Result<Config, Error> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(READ_LIMIT).read_to_end(&mut bytes))
        .map_err(aeroplate::input::case_file::read_error)?;
    case_config(bytes)
}

/// Read `path` (or the preset `preset`, or the built-in case) and apply `sets`.
pub fn config(path: Option<&Path>, preset: Option<&str>, sets: &[String]) -> Result<Config, CliError> {
    let file = path.map(|p| p.display().to_string());
    let with_file = |error: Error| CliError::in_file(file.clone(), error);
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
        (Some(p), None) => read_case(p).map_err(with_file)?,
    };
    apply(cfg, sets)
}

/// Apply `--set KEY=VALUE` overrides in order, with the file's checks.
pub fn apply(cfg: Config, sets: &[String]) -> Result<Config, CliError> {
    let overrides = sets.iter().map(|s| Override::parse(s)).collect::<aeroplate::Result<Vec<_>>>()?;
    Ok(aeroplate::input::overrides::apply(&cfg, &overrides)?)
}

/// The limits of this run (`--max-memory`, `--max-work`), set once by `main`.
static LIMITS: OnceLock<Limits> = OnceLock::new();

/// Set the limits every model of this run gets (the first call wins).
pub fn set_limits(limits: Limits) {
    let _ = LIMITS.set(limits);
}

/// `model` with this run's limits (the core's defaults when none were set).
pub fn limited(model: Model) -> Model {
    model.with_limits(LIMITS.get().copied().unwrap_or_default())
}

/// Read, override and validate (errors keep the file name).
pub fn model(path: Option<&Path>, preset: Option<&str>, sets: &[String]) -> Result<Model, CliError> {
    let cfg = config(path, preset, sets)?;
    let file = path.map(|p| p.display().to_string());
    cfg.validate().map(limited).map_err(|error| CliError::in_file(file, error))
}
