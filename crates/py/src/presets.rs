//! The paper's cases by name (the core's [`aeroplate::input::presets`]).

use crate::convert::from_toml;
use crate::error::IntoPyResult;
use crate::model::PyModel;
use aeroplate::input::overrides::parse_value;
use aeroplate::input::presets::{self, Figure, Series};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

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

fn series_list<'py>(py: Python<'py>, series: &[Series]) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for s in series {
        let d = PyDict::new(py);
        d.set_item("label", &s.label)?;
        let set = PyDict::new(py);
        for (k, v) in &s.set {
            set.set_item(k, from_toml(py, &parse_value(v))?)?;
        }
        d.set_item("set", set)?;
        out.append(d)?;
    }
    Ok(out)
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
pub fn preset_info<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    let p = presets::preset(name).py_err(py)?;
    let d = PyDict::new(py);
    d.set_item("name", p.name)?;
    d.set_item("title", p.title)?;
    match &p.figure {
        Figure::Frequencies { series, modes } => {
            d.set_item("kind", "frequencies")?;
            d.set_item("series", series_list(py, series)?)?;
            d.set_item("modes", modes.clone())?;
        }
        Figure::Study { vary, critical_mach } => {
            d.set_item("kind", "study")?;
            d.set_item("vary", vary.clone())?;
            let grid = PyDict::new(py);
            for spec in vary {
                let axis = aeroplate::studies::study::Axis::parse(spec).py_err(py)?;
                let values = PyList::empty(py);
                for v in &axis.values {
                    values.append(from_toml(py, v)?)?;
                }
                grid.set_item(axis.key, values)?;
            }
            d.set_item("grid", grid)?;
            d.set_item("critical_mach", *critical_mach)?;
        }
        Figure::Sweep { mach, series } => {
            d.set_item("kind", "sweep")?;
            d.set_item("series", series_list(py, series)?)?;
            d.set_item("mach", *mach)?;
        }
        Figure::Response { mach, relative_to_critical, series } => {
            d.set_item("kind", "response")?;
            d.set_item("series", series_list(py, series)?)?;
            d.set_item("mach", mach.clone())?;
            d.set_item("relative_to_critical", relative_to_critical.clone())?;
        }
    }
    Ok(d)
}
