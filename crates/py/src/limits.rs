//! `aeroplate.set_limits`, `aeroplate.limits`: the memory and work limits
//! of the models built after the call (the core's [`Limits`]; each request
//! estimated above them is refused before any work, naming the key that
//! drives its cost).

use crate::error::to_py_err;
use aeroplate::model::limits::{parse_bytes, parse_work, Limits};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::RwLock;

/// The limits models get when built (the core's defaults until set).
static LIMITS: RwLock<Option<Limits>> = RwLock::new(None);

/// The limits a model built now gets.
pub fn current() -> Limits {
    LIMITS.read().map(|l| l.unwrap_or_default()).unwrap_or_default()
}

/// A limit given as a number or as text (`"4GiB"`, `"1e12"`).
fn text_of(v: &Bound<'_, PyAny>) -> String {
    v.str().map(|s| s.to_string()).unwrap_or_default()
}

/// Set the memory and work limits of the models built from now on.
///
/// ``max_memory`` is a byte count, an ``int`` or a string with a suffix
/// (``"8GiB"``, ``"512MiB"``, ``"2e9"``; default 4 GiB): the largest
/// estimated memory of one request, all threads of a study together.
/// ``max_work`` is an operation count (default 1e12, about a minute on one
/// core): the largest estimated work of one request (each study point).
/// A limit not given keeps its current value; ``reset=True`` restores
/// the defaults first. Models already built keep the limits they were
/// built with. Raises ``ConfigError`` naming ``max_memory`` or
/// ``max_work`` for a value that is not a positive amount.
#[pyfunction]
#[pyo3(signature = (*, max_memory=None, max_work=None, reset=false))]
pub fn set_limits(
    py: Python<'_>,
    max_memory: Option<Bound<'_, PyAny>>,
    max_work: Option<Bound<'_, PyAny>>,
    reset: bool,
) -> PyResult<()> {
    let mut l = if reset { Limits::default() } else { current() };
    if let Some(m) = max_memory {
        l.max_memory = parse_bytes("max_memory", &text_of(&m)).map_err(|e| to_py_err(py, e, None))?;
    }
    if let Some(w) = max_work {
        l.max_work = parse_work("max_work", &text_of(&w)).map_err(|e| to_py_err(py, e, None))?;
    }
    if let Ok(mut g) = LIMITS.write() {
        *g = Some(l);
    }
    Ok(())
}

/// The current limits: ``{"max_memory": bytes, "max_work": operations}``.
#[pyfunction]
pub fn limits(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let l = current();
    let d = PyDict::new(py);
    d.set_item("max_memory", l.max_memory)?;
    d.set_item("max_work", l.max_work)?;
    Ok(d)
}
