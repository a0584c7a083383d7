//! The core's errors as Python exceptions: input errors (a bad key, value
//! or file) become `aeroplate.ConfigError` (a `ValueError`), numerical
//! failures (`Error::is_numerical`: a matrix not positive definite or
//! singular, a residual above its limit, no convergence, an overflow)
//! `aeroplate.SolverError` (a `RuntimeError`), and a thread pool that could
//! not start or an internal error a plain `RuntimeError`. The message is
//! the core's, word for word; every exception has the attribute `kind`
//! (`Error::kind`: `invalid_parameter`, `not_positive_definite`, ...), and
//! `InvalidParameter`'s and `UnknownKey`'s key, value and reason are also
//! attributes of a `ConfigError`.

use aeroplate::Error;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    aeroplate,
    ConfigError,
    PyValueError,
    "The input was refused: a key, value, type or file the model cannot accept.\n\n\
     Attributes ``key``, ``value`` and ``reason`` name the offending configuration \
     key, its value and why it is refused (``None`` when the error is not about one key)."
);
pyo3::create_exception!(
    aeroplate,
    SolverError,
    PyRuntimeError,
    "A numerical step of an analysis failed (an eigen-decomposition that did not \
     converge, a non-finite state matrix, a singular matrix, a matrix not positive \
     definite, a residual above its limit).\n\n\
     Attribute ``kind`` names the failure without its message \
     (``not_positive_definite``, ``singular_mass``, ``no_convergence``, ...)."
);

/// Turn a core error into the matching Python exception, with `context`
/// (e.g. a file name) put in front of the message when given.
pub fn to_py_err(py: Python<'_>, e: Error, context: Option<&str>) -> PyErr {
    let msg = aeroplate::error::in_context(context, &e);
    if !e.is_input_error() {
        let err = if e.is_numerical() { SolverError::new_err(msg) } else { PyRuntimeError::new_err(msg) };
        // Setting an attribute on a fresh exception cannot fail in practice.
        let _ = err.value(py).setattr("kind", e.kind());
        return err;
    }
    let err = ConfigError::new_err(msg);
    let (key, value, reason) = match e.parts() {
        Some((key, value, reason)) => (Some(key.to_string()), Some(value.to_string()), Some(reason.to_string())),
        None => (None, None, None),
    };
    let v = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail in
    // practice; if it did, the exception is still raised, without them.
    let _ = v.setattr("key", key);
    let _ = v.setattr("value", value);
    let _ = v.setattr("reason", reason);
    let _ = v.setattr("kind", e.kind());
    err
}

/// Extension: `.py_err(py)` on core results.
pub trait IntoPyResult<T> {
    /// Convert the error side into a Python exception.
    fn py_err(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for aeroplate::Result<T> {
    fn py_err(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py_err(py, e, None))
    }
}
