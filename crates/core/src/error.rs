//! Errors of the core: every check on user input lives here, so the CLI and
//! the Python package report the same field, value and reason.

use thiserror::Error;

/// Everything that can go wrong in aeroplate, as a value.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A configuration key holds a value the model cannot accept.
    #[error("invalid `{}` = {}: {}", capped(key, MAX_SHOWN), capped(value, MAX_SHOWN), text(reason, MAX_MESSAGE))]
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
    #[error("invalid `{}` = {}: {}", capped(key, MAX_SHOWN), capped(value, MAX_SHOWN), text(reason, MAX_MESSAGE))]
    UnknownKey {
        /// The dotted key as given.
        key: String,
        /// The value it was given.
        value: String,
        /// What is unknown (the table or the field), and what exists.
        reason: String,
    },
    /// The configuration text could not be parsed (syntax, unknown key, wrong type).
    #[error("{}", text(.0, MAX_MESSAGE))]
    Parse(String),
    /// A numerical step failed (an eigen-decomposition did not converge, a
    /// matrix that must be invertible is singular).
    #[error("solver failure: {}", text(.0, MAX_MESSAGE))]
    Solver(String),
}

/// Most characters of a key or a value a message shows (then an ellipsis).
pub const MAX_SHOWN: usize = 200;

/// Most characters of a reason or a whole parse message shown (then an ellipsis).
pub const MAX_MESSAGE: usize = 2000;

/// `s` cut to `max` characters, with an ellipsis when cut, its control
/// characters escaped ([`escaped`]).
fn capped(s: &str, max: usize) -> String {
    match s.char_indices().nth(max) {
        None => escaped(s),
        Some((i, _)) => format!("{}…", escaped(&s[..i])),
    }
}

/// A reason or a whole message: as [`capped`], but its line breaks and tabs
/// kept (a TOML syntax error shows the line and a caret below it).
fn text(s: &str, max: usize) -> String {
    let (cut, more) = match s.char_indices().nth(max) {
        None => (s, false),
        Some((i, _)) => (&s[..i], true),
    };
    let kept = |c: char| !c.is_control() || c == '\n' || c == '\t';
    let body: String =
        cut.chars().map(|c| if kept(c) { c.to_string() } else { c.escape_debug().to_string() }).collect();
    if more {
        body + "…"
    } else {
        body
    }
}

/// `s` with every control character (NUL, ESC, a line break, ...) written
/// as its Rust escape (`\0`, `\u{1b}`, `\n`): an echoed value can neither
/// move a terminal's cursor nor split a message. Other characters are kept.
pub fn escaped(s: &str) -> String {
    if !s.chars().any(char::is_control) {
        return s.to_string();
    }
    s.chars().map(|c| if c.is_control() { c.escape_debug().to_string() } else { c.to_string() }).collect()
}

/// A number in its shortest round-trip form, with an exponent when very
/// large or small (`1e308`, not 309 digits; `1.5e-9`, not `0.0000000015`).
pub fn num(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A computed quantity in a message: four significant digits in the form
/// of [`num`] (`1e-9`, `0.05`, `1.465e-4`), not the 17 of a round trip.
pub fn approx(v: f64) -> String {
    match format!("{v:.3e}").parse::<f64>() {
        Ok(r) if v.is_finite() => num(r),
        _ => num(v),
    }
}

/// The result type of the whole crate.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Build an [`Error::InvalidParameter`] from anything displayable.
    /// A value that is a number is kept in its shortest form ([`num`]).
    pub fn invalid(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> Self {
        let mut value = value.to_string();
        if value.len() > 20 {
            if let Ok(v) = value.parse::<f64>() {
                value = num(v);
            }
        }
        Error::InvalidParameter { key: key.to_string(), value, reason: reason.into() }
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
