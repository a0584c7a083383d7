//! `Model.response`: the time response at a fixed Mach number (the core's
//! exact propagator, [`aeroplate::analysis::response`]).

use crate::convert::{to_toml, vec_f64};
use crate::error::to_py_err;
use aeroplate::{Error, InitialState, Load, LoadShape, Response, ResponseSpec};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// A dict of options as (name, TOML value) pairs; `table` prefixes the
/// key in errors (`initial.amplitude`).
fn fields(table: &str, d: &Bound<'_, PyDict>) -> Result<Vec<(String, toml::Value)>, Error> {
    let mut out = Vec::new();
    for (k, v) in d.iter() {
        let name: String = k.extract().map_err(|_| Error::invalid(table, "", "option names are str"))?;
        out.push((name.clone(), to_toml(&format!("{table}.{name}"), &v)?));
    }
    Ok(out)
}

fn num(table: &str, name: &str, v: &toml::Value) -> Result<f64, Error> {
    match v {
        toml::Value::Float(f) => Ok(*f),
        toml::Value::Integer(i) => Ok(*i as f64),
        other => Err(Error::invalid(&format!("{table}.{name}"), other, "must be a number")),
    }
}

fn unknown(table: &str, name: &str, v: &toml::Value, expected: &str) -> Error {
    Error::invalid(&format!("{table}.{name}"), v, format!("unknown option `{name}`, expected one of {expected}"))
}

/// Read `initial=` (None: 1 mm of r_(1,1) from rest).
pub fn initial_of(d: Option<&Bound<'_, PyDict>>) -> Result<InitialState, Error> {
    let Some(d) = d else { return Ok(InitialState::default()) };
    let f = fields("initial", d)?;
    let get = |n: &str| f.iter().find(|(k, _)| k == n).map(|(_, v)| v);
    for (k, v) in &f {
        if !["mode", "amplitude", "static_pressure", "impulse", "displacement", "velocity"].contains(&k.as_str()) {
            return Err(unknown(
                "initial",
                k,
                v,
                "`mode` + `amplitude`, `static_pressure`, `impulse`, `displacement` + `velocity`",
            ));
        }
    }
    let vector = |n: &str| -> Result<Vec<f64>, Error> {
        match get(n) {
            None => Ok(Vec::new()),
            Some(toml::Value::Array(a)) => a.iter().map(|x| num("initial", n, x)).collect(),
            Some(other) => Err(Error::invalid(&format!("initial.{n}"), other, "must be a list of numbers")),
        }
    };
    if let Some(p) = get("static_pressure") {
        return Ok(InitialState::StaticPressure { pressure: num("initial", "static_pressure", p)? });
    }
    if let Some(i) = get("impulse") {
        return Ok(InitialState::Impulse { impulse: num("initial", "impulse", i)? });
    }
    if get("displacement").is_some() || get("velocity").is_some() {
        return Ok(InitialState::Coordinates { displacement: vector("displacement")?, velocity: vector("velocity")? });
    }
    let (mut p, mut q) = (1, 1);
    if let Some(m) = get("mode") {
        let pq = match m {
            toml::Value::Array(a) if a.len() == 2 => a.iter().map(|x| x.as_integer()).collect::<Option<Vec<i64>>>(),
            _ => None,
        };
        match pq.as_deref() {
            Some(&[a, b]) if a >= 0 && b >= 0 => (p, q) = (a as usize, b as usize),
            _ => return Err(Error::invalid("initial.mode", m, "must be a pair of half-wave numbers (p, q)")),
        }
    }
    let amplitude = get("amplitude").map(|a| num("initial", "amplitude", a)).transpose()?;
    Ok(InitialState::Mode { p, q, amplitude: amplitude.unwrap_or(aeroplate::analysis::response::DEFAULT_AMPLITUDE) })
}

/// Read `load=` (None: no load).
pub fn load_of(d: Option<&Bound<'_, PyDict>>) -> Result<Option<Load>, Error> {
    let Some(d) = d else { return Ok(None) };
    let f = fields("load", d)?;
    let get = |n: &str| f.iter().find(|(k, _)| k == n).map(|(_, v)| v);
    for (k, v) in &f {
        if !["shape", "pressure", "start", "duration", "frequency_hz", "phase"].contains(&k.as_str()) {
            return Err(unknown("load", k, v, "shape, pressure, start, duration, frequency_hz, phase"));
        }
    }
    let n = |name: &str, default: Option<f64>| -> Result<f64, Error> {
        match (get(name), default) {
            (Some(v), _) => num("load", name, v),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(Error::invalid(&format!("load.{name}"), "(missing)", "is required for this shape")),
        }
    };
    let shape = match get("shape").and_then(|s| s.as_str()).unwrap_or("step") {
        "step" => LoadShape::Step,
        "pulse" => LoadShape::Pulse { duration: n("duration", None)? },
        "harmonic" => LoadShape::Harmonic { frequency_hz: n("frequency_hz", None)?, phase: n("phase", Some(0.0))? },
        other => return Err(Error::invalid("load.shape", other, "expected step, pulse or harmonic")),
    };
    Ok(Some(Load { shape, pressure: n("pressure", None)?, start: n("start", Some(0.0))? }))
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

fn rows(v: &[Vec<f64>]) -> Array2<f64> {
    let n = v.len();
    let m = v.first().map(|r| r.len()).unwrap_or(0);
    Array2::from_shape_fn((n, m), |(i, j)| v[i][j])
}

/// A time response: samples of the transverse displacement w at the probe
/// points, the load and the control voltage (and, when asked for, the
/// generalised coordinates).
///
/// ``time`` (s), ``pressure`` (Pa) and ``voltage`` (V; None without a
/// patch) have one entry per sample; ``w`` has shape ``(len(probes),
/// len(time))`` (m); ``coordinates`` and ``velocities`` (when asked for)
/// have shape ``(n_coordinates, len(time))``, rows labelled by ``labels``.
#[pyclass(frozen, module = "aeroplate", name = "Response")]
#[derive(Debug, Clone, PartialEq)]
pub struct PyResponse {
    mach: Option<f64>,
    time: Vec<f64>,
    probes: Vec<(f64, f64)>,
    w: Vec<Vec<f64>>,
    pressure: Vec<f64>,
    voltage: Option<Vec<f64>>,
    peak_voltage: Option<f64>,
    labels: Vec<(usize, usize)>,
    coordinates: Option<Vec<Vec<f64>>>,
    velocities: Option<Vec<Vec<f64>>>,
}

impl PyResponse {
    /// From the core's response.
    pub fn from_core(r: Response) -> Self {
        PyResponse {
            mach: r.mach,
            time: r.time,
            probes: r.probes.iter().map(|p| (p.x, p.y)).collect(),
            w: r.probes.into_iter().map(|p| p.w).collect(),
            pressure: r.pressure,
            voltage: r.voltage,
            peak_voltage: r.peak_voltage,
            labels: r.labels,
            coordinates: r.coordinates,
            velocities: r.velocities,
        }
    }
}

type ResponseArgs = (
    Option<f64>,
    Vec<f64>,
    Vec<(f64, f64)>,
    Vec<Vec<f64>>,
    Vec<f64>,
    Option<Vec<f64>>,
    Option<f64>,
    Vec<(usize, usize)>,
    Option<Vec<Vec<f64>>>,
    Option<Vec<Vec<f64>>>,
);

#[pymethods]
impl PyResponse {
    /// Build from its fields (what unpickling calls).
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        mach: Option<f64>,
        time: Vec<f64>,
        probes: Vec<(f64, f64)>,
        w: Vec<Vec<f64>>,
        pressure: Vec<f64>,
        voltage: Option<Vec<f64>>,
        peak_voltage: Option<f64>,
        labels: Vec<(usize, usize)>,
        coordinates: Option<Vec<Vec<f64>>>,
        velocities: Option<Vec<Vec<f64>>>,
    ) -> PyResult<Self> {
        let n = time.len();
        let bad = w.len() != probes.len()
            || w.iter().any(|r| r.len() != n)
            || pressure.len() != n
            || voltage.as_ref().is_some_and(|v| v.len() != n)
            || [&coordinates, &velocities].iter().any(|c| c.as_ref().is_some_and(|c| c.iter().any(|r| r.len() != n)));
        if bad {
            return Err(pyo3::exceptions::PyValueError::new_err("Response: the fields differ in length"));
        }
        Ok(PyResponse { mach, time, probes, w, pressure, voltage, peak_voltage, labels, coordinates, velocities })
    }

    /// The Mach number used (None in vacuo).
    #[getter]
    fn mach(&self) -> Option<f64> {
        self.mach
    }
    /// Sample times (s).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.time)
    }
    /// The probe points (x, y) (m).
    #[getter]
    fn probes(&self) -> Vec<(f64, f64)> {
        self.probes.clone()
    }
    /// w (m) at each probe and sample, shape ``(len(probes), len(time))``.
    #[getter]
    fn w<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(&self.w).into_pyarray(py)
    }
    /// The applied pressure q(t) (Pa).
    #[getter]
    fn pressure<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.pressure)
    }
    /// Control voltage V0(t) = Kd w(x0, y0) - Ka w_tt(x0, y0) (V); None without a patch.
    #[getter]
    fn voltage<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.voltage.as_ref().map(|v| vec_f64(py, v))
    }
    /// max |V0| (V); None without a patch.
    #[getter]
    fn peak_voltage(&self) -> Option<f64> {
        self.peak_voltage
    }
    /// (p, q) label of each generalised coordinate.
    #[getter]
    fn labels(&self) -> Vec<(usize, usize)> {
        self.labels.clone()
    }
    /// r(t) (m), shape ``(n_coordinates, len(time))``, when asked for.
    #[getter]
    fn coordinates<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.coordinates.as_ref().map(|c| rows(c).into_pyarray(py))
    }
    /// r_t(t) (m/s), shape ``(n_coordinates, len(time))``, when asked for.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.velocities.as_ref().map(|c| rows(c).into_pyarray(py))
    }

    fn __len__(&self) -> usize {
        self.time.len()
    }

    fn __repr__(&self) -> String {
        let t = self.time.last().copied().unwrap_or(0.0);
        let at = self.mach.map(|m| format!("Mach {m}")).unwrap_or_else(|| "in vacuo".into());
        format!("Response({at}, {} samples over {t} s, {} probes)", self.time.len(), self.probes.len())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<PyResponse>() {
            Ok(o) => self == o.get(),
            Err(_) => false,
        }
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let s = slf.get().clone();
        let args: ResponseArgs = (
            s.mach,
            s.time,
            s.probes,
            s.w,
            s.pressure,
            s.voltage,
            s.peak_voltage,
            s.labels,
            s.coordinates,
            s.velocities,
        );
        Ok((py.get_type::<PyResponse>().into_any(), args.into_pyobject(py)?))
    }
}
