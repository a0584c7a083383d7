//! The paper's cases by name (the core's [`aeroplate::input::presets`]).

use crate::error::IntoPyResult;
use crate::model::PyModel;
use aeroplate::input::presets;
use pyo3::prelude::*;

/// The model of the paper's case ``name`` (``"default"``, ``"table1"``,
/// ``"fig3"`` ... ``"fig15"``, ``"section42"``; see ``preset_names()``).
/// A figure's curves differ from it by a few keys: see ``preset_info``.
/// An unknown name raises ``ConfigError`` listing the names.
#[pyfunction]
pub fn preset(py: Python<'_>, name: &str) -> PyResult<PyModel> {
    let p = presets::preset(name).py_err(py)?;
    PyModel::build(py, p.config)
}

/// The names of the built-in cases, in the paper's order.
#[pyfunction]
pub fn preset_names() -> Vec<&'static str> {
    presets::NAMES.to_vec()
}

/// What the paper's case ``name`` computes, as a dict: ``name``, ``title``,
/// ``kind`` (``"frequencies"``, ``"study"``, ``"sweep"`` or
/// ``"response"``) and, by kind:
///
/// - frequencies: ``series`` (each ``{"label", "set"}``, ``set`` a dict of
///   overrides for ``Model.with_``) and ``modes`` (the (p, q) listed);
/// - study: ``vary`` (the CLI's ``--vary`` specs), ``grid`` (the same as
///   a dict ``{key: values}`` for ``aeroplate.study``) and ``critical_mach``
///   (True: Ma_c; False: frequencies);
/// - sweep: ``series`` and ``mach`` = (start, stop, step);
/// - response: ``series``, ``mach`` (the paper's Mach numbers) and
///   ``relative_to_critical`` (the same as fractions of the computed Ma_c).
#[pyfunction]
pub fn preset_info<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let info = aeroplate::studies::preset_info::preset_info(name).py_err(py)?;
    Ok(pythonize::pythonize(py, &info)?)
}
