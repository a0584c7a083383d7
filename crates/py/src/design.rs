//! `aeroplate.design`: control design on a model (the core's
//! [`aeroplate::studies::design::design`], the CLI's `aeroplate design`),
//! its report as a dict.

use crate::model::PyModel;
use aeroplate::input::config::DesignConfig;
use aeroplate::Error;
use pyo3::prelude::*;
use pythonize::pythonize;
use std::collections::BTreeMap;

/// Maximise the critical Mach number of ``model`` over ``free`` (key ->
/// ``(lower, upper)``: a gain ``"control.kd"``, ``"patch.2.kv"``, an edge
/// ``"patch.x[0]"`` or a position ``"patch.x"``), subject to
/// ``constraints`` (``"max_growth_rate"``: the largest growth rate in 1/s
/// of the closed loop without flow, default 0; ``"max_voltage"``: the
/// largest peak voltage of any patch for 1 mm of the first mode at rest at
/// Mach ``"voltage_mach"`` (default 0.9 Ma_c of the model) over
/// ``"voltage_duration"`` s (default 0.05)), by projected
/// coordinate ascent on the exact sensitivities (docs/control.md). Returns
/// the report as a dict: ``status`` (``"optimal"``, ``"max_iterations"``,
/// ``"infeasible"``), ``start_mach``, ``critical_mach``, ``free`` (each
/// ``key``, ``lower``, ``upper``, ``start``, ``value``, ``gradient``,
/// ``active``), ``growth_rate``, ``voltage``, ``iterations``, ``evaluations``,
/// ``check`` (a converged flutter run of the optimum), ``check_extrapolated``,
/// ``check_feasible``, ``case`` (the optimum as a case dict) and ``notes``;
/// the same keys as ``aeroplate design --format json``.
#[pyfunction]
#[pyo3(signature = (model, free, constraints=None, max_iterations=30))]
pub fn design<'py>(
    py: Python<'py>,
    model: &PyModel,
    free: BTreeMap<String, (f64, f64)>,
    constraints: Option<BTreeMap<String, f64>>,
    max_iterations: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let mut cfg = model.config().clone();
    let mut spec = DesignConfig::new(free.into_iter().map(|(k, (lo, hi))| (k, [lo, hi])).collect());
    spec.max_iterations = max_iterations;
    for (key, value) in constraints.unwrap_or_default() {
        match key.as_str() {
            "max_growth_rate" => spec.max_growth_rate = value,
            "max_voltage" => spec.max_voltage = Some(value),
            "voltage_mach" => spec.voltage_mach = Some(value),
            "voltage_duration" => spec.voltage_duration = Some(value),
            _ => {
                return Err(model.error(
                    py,
                    Error::invalid(
                        &format!("constraints.{key}"),
                        value,
                        "not a constraint of the design: the constraints are max_growth_rate, max_voltage (with \
                         voltage_mach, voltage_duration)",
                    ),
                ))
            }
        }
    }
    cfg.design = Some(spec);
    let limits = model.model().limits();
    let m = cfg.validate().map(|m| m.with_limits(limits)).map_err(|e| model.error(py, e))?;
    let report = py.detach(move || aeroplate::studies::design::design(&m)).map_err(|e| model.error(py, e))?;
    Ok(pythonize(py, &report)?)
}

/// The design study of the paper's plate (``aeroplate design-study``):
/// the best patch position for Kd alone and for Kv alone (strain sensor)
/// within the paper design's peak voltage, LQG controllers, and Ma_c over the patch
/// position, as a dict (``basis``, ``paper_mach``, ``paper_voltage``,
/// ``voltage_mach``, ``designs`` (each ``name``, ``report``, ``gained``,
/// ``binding``), ``lqg`` (the LQG controllers: each ``name``, ``modes``,
/// ``sensor_noise``, ``x``, ``design_mach``, ``critical_mach``, ``status``,
/// ``gained``, ``peak_voltage``, ``spillover_stable``,
/// ``spillover_growth_rate``, ``spillover_frequency_hz``), ``scan`` (each
/// ``x``, ``critical_mach``), ``notes``) and
/// its Markdown table under ``"table"``. ``quick=True``: the 8 x 4 sine basis.
#[pyfunction]
#[pyo3(signature = (quick=false))]
pub fn design_study(py: Python<'_>, quick: bool) -> PyResult<Bound<'_, PyAny>> {
    use crate::error::IntoPyResult;
    let s = py.detach(move || aeroplate::studies::design_study::design_study(quick)).py_err(py)?;
    let d = pythonize(py, &s)?;
    d.set_item("table", s.table())?;
    Ok(d)
}
