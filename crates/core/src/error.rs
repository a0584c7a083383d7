//! Errors of the core: every check on user input lives here, so the CLI and
//! the Python package report the same field, value and reason.

use thiserror::Error;

/// Everything that can go wrong in aeroplate, as a value.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A configuration key holds a value the model cannot accept.
    #[error("invalid `{key}` = {value}: {reason}")]
    InvalidParameter {
        /// The dotted configuration key, e.g. `gpl.weight_fraction`.
        key: String,
        /// The offending value, as the user wrote it (or as parsed).
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// A configuration key that no table of the case has (an override or a
    /// study axis naming `table.field` that does not exist).
    #[error("invalid `{key}` = {value}: {reason}")]
    UnknownKey {
        /// The dotted key as given.
        key: String,
        /// The value it was given.
        value: String,
        /// What is unknown (the table or the field), and what exists.
        reason: String,
    },
    /// The configuration text could not be parsed (syntax, unknown key, wrong type).
    #[error("{0}")]
    Parse(String),
    /// A numerical step failed (an eigen-decomposition did not converge, a
    /// matrix that must be invertible is singular).
    #[error("solver failure: {0}")]
    Solver(String),
}

/// The result type of the whole crate.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Build an [`Error::InvalidParameter`] from anything displayable.
    pub fn invalid(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        Error::InvalidParameter { key: key.to_string(), value: value.to_string(), reason: reason.into() }
    }

    /// The configuration key this error names, if any.
    pub fn key(&self) -> Option<&str> {
        self.parts().map(|p| p.0)
    }

    /// (key, value, reason) of an error that names a key.
    pub fn parts(&self) -> Option<(&str, &str, &str)> {
        match self {
            Error::InvalidParameter { key, value, reason } | Error::UnknownKey { key, value, reason } => {
                Some((key, value, reason))
            }
            _ => None,
        }
    }

    /// True for errors caused by the input (bad configuration), false for
    /// numerical failures of an analysis.
    pub fn is_input_error(&self) -> bool {
        matches!(self, Error::InvalidParameter { .. } | Error::UnknownKey { .. } | Error::Parse(_))
    }
}
