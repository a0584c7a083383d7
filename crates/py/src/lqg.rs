//! `aeroplate.lqg_design`: the LQG design of a model (the core's
//! [`aeroplate::system::lqg::design`]), its parts as numpy arrays.

use crate::convert::mat;
use crate::model::PyModel;
use aeroplate::system::lqg::design;
use aeroplate::Error;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The LQG design of ``model`` (``control.kind = "lqg"``; docs/control.md):
/// the design model's scaled plant ``A``, ``B``, ``C`` (its lowest
/// ``control.lqg.modes`` structural modes at the design Mach number, in the
/// state z = [Omega q; q_t] and time omega_1 t), the weights ``Q``, ``R``,
/// ``W`` (= G W G^T) and ``V``, the regulator's Riccati solution ``X`` and
/// gain ``K`` = R^-1 B^T X, the estimator's ``P`` and gain ``L`` =
/// P C^T V^-1, the compensator ``Ac``, ``Bc``, ``Cc`` in seconds (x_t = Ac x
/// + Bc y, V = Cc x), ``design_mach``, ``time_scale`` (omega_1, rad/s) and
/// ``residuals`` (the regulator's and the estimator's relative Riccati
/// residuals). The compensator is the one every analysis of ``model``
/// joins.
#[pyfunction]
pub fn lqg_design<'py>(py: Python<'py>, model: &PyModel) -> PyResult<Bound<'py, PyDict>> {
    let sys = model.sys(py)?.clone();
    let Some(lqg) = sys.model().lqg().copied() else {
        let e =
            Error::invalid("control.kind", "\"static\"", "the case has no LQG controller: set control.kind = \"lqg\"");
        return Err(model.error(py, e));
    };
    let d = py.detach(move || design(&sys, &lqg)).map_err(|e| model.error(py, e))?;
    let out = PyDict::new(py);
    for (name, m) in [
        ("A", &d.a),
        ("B", &d.b),
        ("C", &d.c),
        ("Q", &d.q),
        ("R", &d.r),
        ("W", &d.w),
        ("V", &d.v),
        ("X", &d.regulator.x),
        ("K", &d.regulator.gain),
        ("P", &d.estimator.x),
        ("L", &d.estimator_gain),
        ("Ac", &d.compensator.a),
        ("Bc", &d.compensator.b),
        ("Cc", &d.compensator.c),
    ] {
        out.set_item(name, mat(py, m))?;
    }
    out.set_item("design_mach", d.compensator.design_mach)?;
    out.set_item("time_scale", d.time_scale)?;
    out.set_item("residuals", (d.regulator.residual, d.estimator.residual))?;
    Ok(out)
}
