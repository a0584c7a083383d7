//! `aeroplate._reproduce`: the core's reproduction of the paper's tables
//! and figures ([`aeroplate::studies::reproduce`]) as a dict. The Python
//! function `aeroplate.reproduce` (python/aeroplate/_reproduce.py) writes
//! its files and draws its plots.

use crate::error::IntoPyResult;
use aeroplate::studies::reproduce::{reproduce, Plan};
use pyo3::prelude::*;
use pythonize::pythonize;

/// The core's report of every table and figure of the paper (the quick
/// plan's small bases with ``quick=True``), ``set`` (``"KEY=VALUE"``
/// strings) applied to every case, studies on ``threads`` workers: a dict
/// with ``plan``, ``table1``, ``fig3_fig4``, ``eigen_cases``,
/// ``eigen_figures``, ``responses`` and ``outputs`` (each file in order:
/// ``{"kind": "text", "name", "text"}`` or ``{"kind": "figure", "name",
/// "panels"}``).
#[pyfunction]
#[pyo3(signature = (quick=false, threads=None, set=None))]
pub fn _reproduce(
    py: Python<'_>,
    quick: bool,
    threads: Option<usize>,
    set: Option<Vec<String>>,
) -> PyResult<Bound<'_, PyAny>> {
    let mut plan = if quick { Plan::quick() } else { Plan::full() };
    plan.sets = set.unwrap_or_default();
    plan.limits = crate::limits::current();
    let report = py.detach(move || reproduce(&plan, threads)).py_err(py)?;
    Ok(pythonize(py, &report)?)
}
