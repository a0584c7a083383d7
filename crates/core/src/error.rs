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
    /// A matrix that must be symmetric positive definite is not: a Cholesky
    /// factorisation met a pivot that is not positive, or an eigenvalue that
    /// must be positive (omega^2 of a free vibration mode) is not.
    #[error("the {} is not positive definite{}", text(matrix, MAX_SHOWN), definiteness(*pivot, *value))]
    NotPositiveDefinite {
        /// Which matrix, in the field's words (`mass matrix M`,
        /// `stiffness matrix K + Kp`, `elastic stiffness K_e`).
        matrix: String,
        /// The index of the first pivot that is not positive, when known.
        pivot: Option<usize>,
        /// The eigenvalue (or pivot value) that is not positive, when known.
        value: Option<f64>,
    },
    /// The closed-loop mass M + Mp is singular: the acceleration gains'
    /// added mass Mp cancels the plate's inertia, det(M + Mp) / det(M) = `ratio`
    /// (not finite, or not above the threshold of the check).
    #[error("the closed-loop mass M + Mp is singular: det(M + Mp) / det(M) = {}", approx(*ratio))]
    SingularMass {
        /// det(M + Mp) / det(M) in the retained modes.
        ratio: f64,
    },
    /// A matrix that must be invertible is singular (a linear solve gave a
    /// non-finite answer, an LU pivot is zero).
    #[error("the {} is singular{}", text(matrix, MAX_SHOWN), at_mach(*mach))]
    Singular {
        /// Which matrix, in the field's words (`static stiffness K + Kp + zeta Ax`).
        matrix: String,
        /// The Mach number at which it is singular, when it depends on one.
        mach: Option<f64>,
    },
    /// A computed eigenpair or solve does not satisfy its equation to the
    /// accuracy promised: its relative residual is above its limit.
    #[error("the {} has relative residual {}, above its limit {}", text(what, MAX_SHOWN), approx(*value), num(*limit))]
    Residual {
        /// What was computed (`buckling eigenpair`).
        what: String,
        /// The relative residual ||A x - lambda B x|| / ||A x|| found.
        value: f64,
        /// The largest residual accepted.
        limit: f64,
    },
    /// An iteration (QR, Lanczos, Newton) did not converge.
    #[error("the {} did not converge{}", text(what, MAX_SHOWN), iterations.map(|n| format!(" in {n} iterations")).unwrap_or_default())]
    NoConvergence {
        /// Which iteration (`symmetric eigen-decomposition`, `Lanczos iteration`).
        what: String,
        /// How many iterations were spent, when known.
        iterations: Option<usize>,
    },
    /// A matrix or vector that must be finite holds a NaN or an infinity.
    #[error("the {} holds a non-finite entry (NaN or infinity)", text(what, MAX_SHOWN))]
    NonFinite {
        /// Which quantity (`state matrix A`, `eigenvector at Mach 3`).
        what: String,
    },
    /// A computed quantity grows beyond the range of a double.
    #[error("{} overflows ({} = {}): it grows beyond the range of a double", text(what, MAX_SHOWN), text(quantity, MAX_SHOWN), num(*value))]
    Overflow {
        /// What overflows (`the response`, `the matrix exponential`).
        what: String,
        /// The quantity at which it does (`t [s]`, `1-norm of the argument`).
        quantity: String,
        /// That quantity's value.
        value: f64,
    },
    /// A set of vectors that must be independent is not.
    #[error("the {} is rank deficient (column {column})", text(what, MAX_SHOWN))]
    RankDeficient {
        /// Which set (`polished Ritz block`).
        what: String,
        /// The first column that depends on the ones before it.
        column: usize,
    },
    /// More modes (or none) asked of an eigen-solver than the problem has
    /// coordinates.
    #[error("{requested} modes asked of a problem of {coordinates} coordinates (1 to {coordinates} can be)")]
    ModeCount {
        /// The number of modes asked.
        requested: usize,
        /// The number of coordinates of the problem.
        coordinates: usize,
    },
    /// A matrix that must be square is not.
    #[error("the {} is not square ({rows} x {cols})", text(what, MAX_SHOWN))]
    NotSquare {
        /// Which matrix (`argument of the matrix exponential`).
        what: String,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// An analysis that needs a flutter point found none in the Mach range
    /// it searched.
    #[error("no flutter point: {}", text(.0, MAX_MESSAGE))]
    NoFlutter(String),
    /// A pool of worker threads could not be started (what the system said).
    #[error("cannot start the worker threads: {}", text(.0, MAX_MESSAGE))]
    ThreadPool(String),
    /// A condition the code guarantees did not hold (a worker thread
    /// panicked, a result it computed is missing): a bug, to be reported.
    #[error("internal error (please report it): {}", text(.0, MAX_MESSAGE))]
    Internal(String),
}

/// The detail of [`Error::NotPositiveDefinite`]: the pivot and the value.
fn definiteness(pivot: Option<usize>, value: Option<f64>) -> String {
    match (pivot, value) {
        (Some(p), Some(v)) => format!(" (pivot {p} is {})", approx(v)),
        (Some(p), None) => format!(" (pivot {p} is not positive)"),
        (None, Some(v)) => format!(" (an eigenvalue is {})", approx(v)),
        (None, None) => String::new(),
    }
}

/// " at Mach M" when a Mach number is known.
fn at_mach(mach: Option<f64>) -> String {
    mach.map(|m| format!(" at Mach {}", num(m))).unwrap_or_default()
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

/// The message of `e` with `origin` (where the case came from: its file,
/// and the overrides that made it) in front, escaped as every echoed value
/// ([`escaped`]): `case.toml: invalid ...`. What both front-ends show for
/// an error of a case read from a file.
pub fn in_context(origin: Option<&str>, e: &Error) -> String {
    match origin {
        Some(o) => format!("{}: {e}", escaped(o)),
        None => e.to_string(),
    }
}

/// The result type of the whole crate.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// This error with the key `from` of an [`Error::InvalidParameter`]
    /// named `to` (a front-end's name for it: a CLI flag, a Python
    /// argument); any other error unchanged.
    pub fn renamed(self, from: &str, to: &str) -> Self {
        match self {
            Error::InvalidParameter { key, value, reason } if key == from => {
                Error::InvalidParameter { key: to.to_string(), value, reason }
            }
            e => e,
        }
    }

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

    /// True for the failures of a numerical step of an analysis (a matrix
    /// not positive definite or singular, a residual above its limit, an
    /// iteration that did not converge, an overflow, no flutter point where
    /// one is needed); false for input errors, a thread pool that could not
    /// start and internal errors.
    pub fn is_numerical(&self) -> bool {
        matches!(
            self,
            Error::NotPositiveDefinite { .. }
                | Error::SingularMass { .. }
                | Error::Singular { .. }
                | Error::Residual { .. }
                | Error::NoConvergence { .. }
                | Error::NonFinite { .. }
                | Error::Overflow { .. }
                | Error::RankDeficient { .. }
                | Error::ModeCount { .. }
                | Error::NotSquare { .. }
                | Error::NoFlutter(_)
        )
    }

    /// The variant's name in snake case (`invalid_parameter`,
    /// `not_positive_definite`, `no_convergence`, ...): the kind of the
    /// failure for a caller that must not read the message (Python's
    /// exceptions carry it as `kind`).
    pub fn kind(&self) -> &'static str {
        match self {
            Error::InvalidParameter { .. } => "invalid_parameter",
            Error::UnknownKey { .. } => "unknown_key",
            Error::Parse(_) => "parse",
            Error::NotPositiveDefinite { .. } => "not_positive_definite",
            Error::SingularMass { .. } => "singular_mass",
            Error::Singular { .. } => "singular",
            Error::Residual { .. } => "residual",
            Error::NoConvergence { .. } => "no_convergence",
            Error::NonFinite { .. } => "non_finite",
            Error::Overflow { .. } => "overflow",
            Error::RankDeficient { .. } => "rank_deficient",
            Error::ModeCount { .. } => "mode_count",
            Error::NotSquare { .. } => "not_square",
            Error::NoFlutter(_) => "no_flutter",
            Error::ThreadPool(_) => "thread_pool",
            Error::Internal(_) => "internal",
        }
    }

    /// [`Error::NotPositiveDefinite`] of `matrix` from a failed dense
    /// Cholesky factorisation (its pivot).
    pub fn from_llt(matrix: &str, e: faer::linalg::cholesky::llt::factor::LltError) -> Self {
        let faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } = e;
        Error::NotPositiveDefinite { matrix: matrix.to_string(), pivot: Some(index), value: None }
    }

    /// [`Error::NotPositiveDefinite`] of `matrix` from a failed sparse
    /// Cholesky factorisation (its pivot, when the failure is numerical).
    pub fn from_sparse_llt(matrix: &str, e: faer::sparse::linalg::LltError) -> Self {
        let pivot = match e {
            faer::sparse::linalg::LltError::Numeric(
                faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index },
            ) => Some(index),
            faer::sparse::linalg::LltError::Generic(_) => None,
        };
        Error::NotPositiveDefinite { matrix: matrix.to_string(), pivot, value: None }
    }

    /// [`Error::NotPositiveDefinite`] of `matrix` for an eigenvalue `value`
    /// that is not positive.
    pub fn not_positive(matrix: &str, value: f64) -> Self {
        Error::NotPositiveDefinite { matrix: matrix.to_string(), pivot: None, value: Some(value) }
    }
}
