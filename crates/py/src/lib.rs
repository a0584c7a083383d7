//! `aeroplate._aeroplate`: the Python extension module of aeroplate
//! (pyo3). It only converts: every computation, check and message is the
//! core library's; heavy calls release the GIL. The Python package
//! `aeroplate` (python/aeroplate) re-exports everything here.

mod convert;
mod design;
mod error;
mod frames;
mod limits;
mod lqg;
mod model;
mod nonlinear;
mod presets;
mod reproduce;
mod response;
mod results;
mod study;

use pyo3::prelude::*;

/// Supersonic panel flutter of FG-GPL plates with a piezoelectric patch
/// (the compiled core of the ``aeroplate`` package).
#[pymodule]
mod _aeroplate {
    #[pymodule_export]
    use super::design::design;
    #[pymodule_export]
    use super::design::design_study;
    #[pymodule_export]
    use super::error::ConfigError;
    #[pymodule_export]
    use super::error::SolverError;
    #[pymodule_export]
    use super::limits::{limits, set_limits};
    #[pymodule_export]
    use super::lqg::lqg_design;
    #[pymodule_export]
    use super::model::PyModel;
    #[pymodule_export]
    use super::presets::{preset, preset_info, preset_names};
    #[pymodule_export]
    use super::reproduce::_reproduce;
    #[pymodule_export]
    use super::response::response_preset;
    #[pymodule_export]
    use super::response::PyResponse;
    #[pymodule_export]
    use super::results::PyBuckling;
    #[pymodule_export]
    use super::results::PyConvergence;
    #[pymodule_export]
    use super::results::PyFlutterResult;
    #[pymodule_export]
    use super::results::PyNaturalModes;
    #[pymodule_export]
    use super::results::PySweep;
    #[pymodule_export]
    use super::study::study;
    #[pymodule_export]
    use super::study::study_preset;
    #[pymodule_export]
    use super::study::PyStudyResult;

    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        // As in the CLI: each solve runs on one core (faer sequential);
        // parallelism is over points (study, Python threads, processes).
        // The setting is this extension module's own: its faer is compiled
        // into it, so another extension using faer in the same process
        // keeps its own global setting.
        faer::set_global_parallelism(faer::Par::Seq);
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        Ok(())
    }
}

#[allow(unused_imports)]
use _aeroplate as _;
