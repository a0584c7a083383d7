//! `to_pandas()` / `to_xarray()` of the result classes: the conversion is
//! pure Python (`aeroplate._frames`, pandas and xarray being optional
//! extras); these methods only hand the result to it.

use pyo3::prelude::*;

/// `aeroplate._frames.<function>(obj)`.
pub fn convert<'py>(obj: &Bound<'py, PyAny>, function: &str) -> PyResult<Bound<'py, PyAny>> {
    obj.py().import("aeroplate._frames")?.getattr(function)?.call1((obj,))
}
