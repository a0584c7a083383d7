//! `Model.response`: the time response at a fixed Mach number (the core's
//! exact propagator, [`aeroplate::analysis::response`]).

use crate::convert::vec_f64;
use crate::error::to_py_err;
use crate::frames::convert;
use crate::results::reduce;
use aeroplate::analysis::response::ProbeResponse;
use aeroplate::{Error, InitialOptions, InitialState, Load, LoadOptions, Response, ResponseSpec};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::{depythonize, Depythonizer};
use serde::de::DeserializeOwned;

/// Deserialize a dict of options; an error names its key as `table.key`.
fn from_dict<T: DeserializeOwned>(table: &str, d: &Bound<'_, PyDict>) -> Result<T, Error> {
    serde_path_to_error::deserialize(&mut Depythonizer::from_object(d.as_any())).map_err(|e| {
        let reason = e.inner().to_string();
        let path = e.path().to_string();
        // serde names an unknown key in its message, a bad value's key in the path.
        let name = match reason.strip_prefix("unknown field `") {
            Some(rest) => rest.split('`').next().unwrap_or_default(),
            None => path.split('[').next().unwrap_or_default(),
        };
        let value = d.get_item(name).ok().flatten().and_then(|v| v.repr().ok()).map(|r| r.to_string());
        Error::invalid(&format!("{table}.{name}"), value.unwrap_or_default(), reason)
    })
}

/// Read `initial=` (None: 1 mm of r_(1,1) from rest).
pub fn initial_of(d: Option<&Bound<'_, PyDict>>) -> Result<InitialState, Error> {
    d.map_or(Ok(InitialState::default()), |d| from_dict::<InitialOptions>("initial", d)?.state())
}

/// Read `load=` (None: no load).
pub fn load_of(d: Option<&Bound<'_, PyDict>>) -> Result<Option<Load>, Error> {
    d.map(|d| from_dict::<LoadOptions>("load", d)?.load()).transpose()
}

/// Build the core's spec from the Python arguments.
#[allow(clippy::too_many_arguments)]
pub fn spec_of(
    py: Python<'_>,
    mach: f64,
    duration: f64,
    samples: usize,
    probes: Option<Vec<(f64, f64)>>,
    initial: Option<&Bound<'_, PyDict>>,
    load: Option<&Bound<'_, PyDict>>,
    aerodynamics: bool,
    coordinates: bool,
) -> PyResult<ResponseSpec> {
    let mut spec = ResponseSpec::new(mach, duration, samples);
    spec.probes = probes.unwrap_or_default().into_iter().map(|(x, y)| [x, y]).collect();
    spec.initial = initial_of(initial).map_err(|e| to_py_err(py, e, None))?;
    spec.load = load_of(load).map_err(|e| to_py_err(py, e, None))?;
    spec.aerodynamics = aerodynamics;
    spec.coordinates = coordinates;
    Ok(spec)
}

pub(crate) fn rows<'py>(py: Python<'py>, v: &[Vec<f64>]) -> Bound<'py, PyArray2<f64>> {
    let m = v.first().map(|r| r.len()).unwrap_or(0);
    Array2::from_shape_fn((v.len(), m), |(i, j)| v[i][j]).into_pyarray(py)
}

type Rows = Option<Vec<Vec<f64>>>;
// Every field of the core's record (its serde form is the CLI's JSON,
// which drops the labels without coordinates).
type ResponseState = (
    Option<f64>,
    Vec<f64>,
    Vec<ProbeResponse>,
    Vec<f64>,
    Option<Vec<f64>>,
    Option<f64>,
    Rows,
    Option<Vec<f64>>,
    Vec<(usize, usize)>,
    Rows,
    Rows,
);

/// A time response: samples of the transverse displacement w at the probe
/// points, the load and the control voltage (and, when asked for, the
/// generalised coordinates).
///
/// ``time`` (s), ``pressure`` (Pa) and ``voltage`` (V; None without a
/// patch) have one entry per sample; ``w`` has shape ``(len(probes),
/// len(time))`` (m); ``coordinates`` and ``velocities`` (when asked for)
/// have shape ``(n_coordinates, len(time))``, rows labelled by ``labels``.
#[pyclass(frozen, eq, module = "aeroplate", name = "Response")]
#[derive(Debug, Clone, PartialEq)]
pub struct PyResponse(pub Response);

impl PyResponse {
    fn from_state(
        (mach, time, probes, pressure, voltage, peak_voltage, voltages, peak_voltages, labels, coordinates, velocities): ResponseState,
    ) -> PyResult<Self> {
        let n = time.len();
        let bad = probes.iter().any(|p| p.w.len() != n)
            || pressure.len() != n
            || voltage.as_ref().is_some_and(|v| v.len() != n)
            || voltages.as_ref().is_some_and(|v| v.iter().any(|r| r.len() != n))
            || [&coordinates, &velocities].iter().any(|c| c.as_ref().is_some_and(|c| c.iter().any(|r| r.len() != n)));
        if bad {
            return Err(pyo3::exceptions::PyValueError::new_err("Response: the fields differ in length"));
        }
        let r = Response {
            mach,
            time,
            probes,
            pressure,
            voltage,
            peak_voltage,
            voltages,
            peak_voltages,
            labels,
            coordinates,
            velocities,
        };
        Ok(PyResponse(r))
    }
}

#[pymethods]
impl PyResponse {
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::from_state(depythonize(state)?)
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        let r = &slf.get().0;
        let state = (
            r.mach,
            &r.time,
            &r.probes,
            &r.pressure,
            &r.voltage,
            r.peak_voltage,
            &r.voltages,
            &r.peak_voltages,
            &r.labels,
            &r.coordinates,
            &r.velocities,
        );
        reduce(slf, &state)
    }

    /// The Mach number used (None in vacuo).
    #[getter]
    fn mach(&self) -> Option<f64> {
        self.0.mach
    }
    /// Sample times (s).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.0.time)
    }
    /// The probe points (x, y) (m).
    #[getter]
    fn probes(&self) -> Vec<(f64, f64)> {
        self.0.probes.iter().map(|p| (p.x, p.y)).collect()
    }
    /// w (m) at each probe and sample, shape ``(len(probes), len(time))``.
    #[getter]
    fn w<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let w: Vec<Vec<f64>> = self.0.probes.iter().map(|p| p.w.clone()).collect();
        rows(py, &w)
    }
    /// The applied pressure q(t) (Pa).
    #[getter]
    fn pressure<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.0.pressure)
    }
    /// Control voltage V0(t) = Kd w(x0, y0) + Kv w_t(x0, y0) - Ka w_tt(x0, y0)
    /// (V) of the one patch; None without a patch or with several (see
    /// ``voltages``).
    #[getter]
    fn voltage<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.0.voltage.as_ref().map(|v| vec_f64(py, v))
    }
    /// max |V0| (V) of the one patch; None without a patch or with several.
    #[getter]
    fn peak_voltage(&self) -> Option<f64> {
        self.0.peak_voltage
    }
    /// Every patch's voltage V_k(t) (V), shape ``(n_patches, len(time))``
    /// (one row with one patch); None without a patch.
    #[getter]
    fn voltages<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        match (&self.0.voltages, &self.0.voltage) {
            (Some(v), _) => Some(rows(py, v)),
            (None, Some(v)) => Some(rows(py, std::slice::from_ref(v))),
            _ => None,
        }
    }
    /// max_t |V_k(t)| (V) of every patch; None without a patch.
    #[getter]
    fn peak_voltages(&self) -> Option<Vec<f64>> {
        self.0.peak_voltages.clone().or_else(|| self.0.peak_voltage.map(|p| vec![p]))
    }
    /// (p, q) label of each generalised coordinate.
    #[getter]
    fn labels(&self) -> Vec<(usize, usize)> {
        self.0.labels.clone()
    }
    /// r(t) (m), shape ``(n_coordinates, len(time))``, when asked for.
    #[getter]
    fn coordinates<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.0.coordinates.as_ref().map(|c| rows(py, c))
    }
    /// r_t(t) (m/s), shape ``(n_coordinates, len(time))``, when asked for.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.0.velocities.as_ref().map(|c| rows(py, c))
    }

    /// The response as a pandas DataFrame indexed by ``time`` (s), one row
    /// per sample (the CLI's ``response --format csv``): ``w_X_Y`` (m) per
    /// probe, ``pressure`` (Pa), ``voltage`` or ``voltage_1``, ... (V), and
    /// ``r_P_Q``, ``r_t_P_Q`` when the coordinates were asked for. Needs
    /// pandas (``pip install 'aeroplate[pandas]'``).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        convert(slf.as_any(), "response_to_pandas")
    }
    /// The response as an xarray Dataset on dimensions ``(time, probe)``:
    /// ``w`` (m) on both, ``pressure`` and ``voltage`` on ``time``
    /// (``voltages`` on ``(time, patch)`` with several patches), the probes'
    /// ``x`` and ``y`` (m) as coordinates, units in attrs; it writes to
    /// netCDF. Needs xarray (``pip install 'aeroplate[xarray]'``).
    fn to_xarray<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        convert(slf.as_any(), "response_to_xarray")
    }

    fn __len__(&self) -> usize {
        self.0.time.len()
    }

    fn __repr__(&self) -> String {
        let t = self.0.time.last().copied().unwrap_or(0.0);
        let at = self.0.mach.map(|m| format!("Mach {m}")).unwrap_or_else(|| "in vacuo".into());
        format!("Response({at}, {} samples over {t} s, {} probes)", self.0.time.len(), self.0.probes.len())
    }
}

/// A response preset's curves (``aeroplate response --preset NAME``): every
/// series (gain set) of the paper's figure ``name`` (``"fig6"``, ``"fig7"``,
/// ``"fig9"``, ...) at each of its Mach numbers, the paper's or, with
/// ``relative=True``, the same fractions of the computed Ma_c of its first
/// (uncontrolled) series. ``set`` (a dict of dotted keys, as
/// ``Model.with_``) applies to every series after its own keys; ``probes``,
/// ``initial``, ``load`` and ``coordinates`` as ``Model.response``. Returns
/// ``[(series label, Mach choice, Response), ...]``, Mach numbers in the
/// outer loop, as the CLI's JSON ``series``. A preset that is not a
/// response figure raises ``ConfigError`` naming ``preset``.
#[pyfunction]
#[pyo3(signature = (name, duration=0.2, samples=2001, *, relative=false, set=None, probes=None,
                    initial=None, load=None, coordinates=false))]
#[allow(clippy::too_many_arguments)]
pub fn response_preset(
    py: Python<'_>,
    name: &str,
    duration: f64,
    samples: usize,
    relative: bool,
    set: Option<&Bound<'_, PyDict>>,
    probes: Option<Vec<(f64, f64)>>,
    initial: Option<&Bound<'_, PyDict>>,
    load: Option<&Bound<'_, PyDict>>,
    coordinates: bool,
) -> PyResult<Vec<(String, String, PyResponse)>> {
    use aeroplate::analysis::series::{response_series, ResponseRun};
    use aeroplate::input::overrides::{apply, Override};
    use aeroplate::input::presets::{self, Figure};
    use aeroplate::AeroelasticSystem;
    let p = presets::preset(name).map_err(|e| to_py_err(py, e, None))?;
    let overrides: Vec<Override> = set
        .map(crate::model::read_overrides)
        .transpose()?
        .unwrap_or_default()
        .into_iter()
        .map(|(k, v)| Override::new(&k, v))
        .collect();
    let base = apply(&p.config, &overrides).map_err(|e| to_py_err(py, e, None))?;
    let runs = aeroplate::studies::preset_response::preset_runs(&p, &base, &overrides)
        .map_err(|e| to_py_err(py, e, None))?
        .ok_or_else(|| {
            let names: Vec<&str> = presets::all()
                .into_iter()
                .filter(|p| matches!(p.figure, Figure::Response { .. }))
                .map(|p| p.name)
                .collect();
            let reason = format!("is not a response preset; the response presets are {}", names.join(", "));
            to_py_err(py, Error::invalid("preset", name, reason), None)
        })?;
    let machs = if relative { runs.relative } else { runs.paper };
    let spec = spec_of(py, 0.0, duration, samples, probes, initial, load, true, coordinates)?;
    for choice in &machs {
        choice.check(&spec).map_err(|e| to_py_err(py, e, None))?;
    }
    let cases = runs.cases;
    let out: Vec<ResponseRun> = py
        .detach(move || {
            let systems = cases
                .into_iter()
                .map(|(l, c)| Ok((l, c.validate()?.system()?)))
                .collect::<aeroplate::Result<Vec<(String, AeroelasticSystem)>>>()?;
            let refs: Vec<(String, &AeroelasticSystem)> = systems.iter().map(|(l, s)| (l.clone(), s)).collect();
            response_series(&refs, &machs, &spec)
        })
        .map_err(|e| to_py_err(py, e, None))?;
    Ok(out.into_iter().map(|r| (r.label, r.mach_label, PyResponse(r.response))).collect())
}
