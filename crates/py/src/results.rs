//! Result objects: plain, immutable, picklable records of the core's
//! results, with numpy arrays for the columns.

use crate::convert::vec_f64;
use aeroplate::studies::convergence::{Extrapolation, FlutterConvergence, RetainedCheck};
use aeroplate::{FlutterResult, FlutterStatus, NaturalMode};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// The structure's natural modes (plate + patch, no flow, no control),
/// ascending in frequency: one entry per retained structural mode.
///
/// Columns (numpy arrays of equal length): ``p``, ``q`` (the dominant sine
/// half-wave numbers along x and y), ``omega`` (rad/s), ``frequency_hz``
/// and ``omega_bar`` (the paper's omega h sqrt(rho_M / E_M)).
#[pyclass(frozen, module = "aeroplate", name = "NaturalModes")]
#[derive(Debug, Clone)]
pub struct PyNaturalModes {
    p: Vec<i64>,
    q: Vec<i64>,
    omega: Vec<f64>,
    frequency_hz: Vec<f64>,
    omega_bar: Vec<f64>,
}

impl PyNaturalModes {
    /// From the core's list of modes.
    pub fn from_core(modes: &[NaturalMode]) -> Self {
        PyNaturalModes {
            p: modes.iter().map(|m| m.p as i64).collect(),
            q: modes.iter().map(|m| m.q as i64).collect(),
            omega: modes.iter().map(|m| m.omega).collect(),
            frequency_hz: modes.iter().map(|m| m.frequency_hz).collect(),
            omega_bar: modes.iter().map(|m| m.omega_bar).collect(),
        }
    }
}

#[pymethods]
impl PyNaturalModes {
    /// Build from the five columns (what unpickling calls).
    #[new]
    fn new(p: Vec<i64>, q: Vec<i64>, omega: Vec<f64>, frequency_hz: Vec<f64>, omega_bar: Vec<f64>) -> PyResult<Self> {
        let n = p.len();
        if [q.len(), omega.len(), frequency_hz.len(), omega_bar.len()].iter().any(|&l| l != n) {
            return Err(pyo3::exceptions::PyValueError::new_err("NaturalModes: the columns differ in length"));
        }
        Ok(PyNaturalModes { p, q, omega, frequency_hz, omega_bar })
    }

    /// Dominant half-wave number along x (flow direction) of each mode.
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_slice(py, &self.p)
    }
    /// Dominant half-wave number along y of each mode.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_slice(py, &self.q)
    }
    /// Circular frequency omega (rad/s).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.omega)
    }
    /// Frequency omega / 2 pi (Hz).
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.frequency_hz)
    }
    /// Dimensionless frequency omega h sqrt(rho_M / E_M).
    #[getter]
    fn omega_bar<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.omega_bar)
    }

    /// Number of modes.
    fn __len__(&self) -> usize {
        self.p.len()
    }

    fn __repr__(&self) -> String {
        let first = self.omega_bar.first().map(|w| format!(", omega_bar[0]={w:.5}")).unwrap_or_default();
        format!("NaturalModes({} modes{first})", self.p.len())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<PyNaturalModes>() {
            Ok(o) => {
                let o = o.get();
                self.p == o.p
                    && self.q == o.q
                    && self.omega == o.omega
                    && self.frequency_hz == o.frequency_hz
                    && self.omega_bar == o.omega_bar
            }
            Err(_) => false,
        }
    }

    /// The modes as a list of dicts with keys p, q, omega, frequency_hz,
    /// omega_bar (the shape of the CLI's ``frequencies --format json``).
    fn to_list<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        (0..self.p.len())
            .map(|i| {
                let d = PyDict::new(py);
                d.set_item("p", self.p[i])?;
                d.set_item("q", self.q[i])?;
                d.set_item("omega", self.omega[i])?;
                d.set_item("frequency_hz", self.frequency_hz[i])?;
                d.set_item("omega_bar", self.omega_bar[i])?;
                Ok(d)
            })
            .collect()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let s = slf.get();
        let args = (s.p.clone(), s.q.clone(), s.omega.clone(), s.frequency_hz.clone(), s.omega_bar.clone());
        Ok((py.get_type::<PyNaturalModes>().into_any(), args.into_pyobject(py)?))
    }
}

type ModePair = ((usize, usize), (usize, usize));

/// The critical flutter point of a model, as found by the core's search
/// over ``[analysis.mach_min, analysis.mach_max]``.
///
/// ``status`` is ``"flutter"`` (a crossing in the range; ``critical_mach``
/// is set), ``"below_range"`` (already unstable at ``mach_min``; the paper
/// plots this as Ma_c = mach_min) or ``"none_in_range"`` (stable up to
/// ``mach_max``). The other fields are ``None`` unless ``status`` is
/// ``"flutter"``.
#[pyclass(frozen, module = "aeroplate", name = "FlutterResult")]
#[derive(Debug, Clone, PartialEq)]
pub struct PyFlutterResult {
    status: String,
    critical_mach: Option<f64>,
    flutter_frequency_hz: Option<f64>,
    critical_lambda: Option<f64>,
    critical_eigenvalue: Option<numpy::Complex64>,
    coalescing_modes: Option<ModePair>,
    modes: (usize, usize),
    eigen_solves: usize,
    convergence: Option<FlutterConvergence>,
}

impl PyFlutterResult {
    /// From the core's result and, when computed, its convergence report.
    pub fn with_report(r: &FlutterResult, c: Option<&FlutterConvergence>) -> Self {
        PyFlutterResult { convergence: c.cloned(), ..Self::from_core(r) }
    }
    /// From the core's result.
    pub fn from_core(r: &FlutterResult) -> Self {
        PyFlutterResult {
            status: r.status.as_str().to_string(),
            critical_mach: r.critical_mach,
            flutter_frequency_hz: r.flutter_frequency_hz,
            critical_lambda: r.critical_lambda,
            critical_eigenvalue: r.critical_eigenvalue.map(|z| numpy::Complex64::new(z.re, z.im)),
            coalescing_modes: r.coalescing_modes.map(|m| (m[0], m[1])),
            modes: r.modes,
            eigen_solves: r.eigen_solves,
            convergence: None,
        }
    }
    /// The extrapolated Ma_c and its estimated error, when a report is attached.
    pub fn extrapolation(&self) -> Option<Extrapolation> {
        self.convergence.as_ref().and_then(|c| c.extrapolation)
    }
    /// Ma_c, if any.
    pub fn critical_mach_value(&self) -> Option<f64> {
        self.critical_mach
    }
    /// The flutter frequency (Hz), if any.
    pub fn flutter_frequency_value(&self) -> Option<f64> {
        self.flutter_frequency_hz
    }
    /// The status as written in JSON.
    pub fn status_str(&self) -> &str {
        &self.status
    }
}

fn status_names() -> [&'static str; 3] {
    [FlutterStatus::Flutter.as_str(), FlutterStatus::BelowRange.as_str(), FlutterStatus::NoneInRange.as_str()]
}

#[pymethods]
impl PyFlutterResult {
    /// Build a result from its fields (what unpickling calls).
    #[new]
    #[pyo3(signature = (status, critical_mach=None, flutter_frequency_hz=None, critical_lambda=None,
                        critical_eigenvalue=None, coalescing_modes=None, modes=(0, 0), eigen_solves=0,
                        convergence=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        status: String,
        critical_mach: Option<f64>,
        flutter_frequency_hz: Option<f64>,
        critical_lambda: Option<f64>,
        critical_eigenvalue: Option<numpy::Complex64>,
        coalescing_modes: Option<ModePair>,
        modes: (usize, usize),
        eigen_solves: usize,
        convergence: Option<PyRef<'_, PyConvergence>>,
    ) -> PyResult<Self> {
        if !status_names().contains(&status.as_str()) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "FlutterResult: status must be one of {:?}, not {status:?}",
                status_names()
            )));
        }
        Ok(PyFlutterResult {
            status,
            critical_mach,
            flutter_frequency_hz,
            critical_lambda,
            critical_eigenvalue,
            coalescing_modes,
            modes,
            eigen_solves,
            convergence: convergence.map(|c| c.conv.clone()),
        })
    }

    /// ``"flutter"``, ``"below_range"`` or ``"none_in_range"``.
    #[getter]
    fn status(&self) -> &str {
        &self.status
    }
    /// Critical Mach number Ma_c (within ``analysis.tolerance``), or None.
    #[getter]
    fn critical_mach(&self) -> Option<f64> {
        self.critical_mach
    }
    /// Flutter frequency Im(lambda_c) / 2 pi (Hz), or None.
    #[getter]
    fn flutter_frequency_hz(&self) -> Option<f64> {
        self.flutter_frequency_hz
    }
    /// Dimensionless dynamic pressure lambda_cr = zeta_cr a^3 / D11, or None.
    #[getter]
    fn critical_lambda(&self) -> Option<f64> {
        self.critical_lambda
    }
    /// The critical eigenvalue lambda_c (1/s, Im >= 0), or None.
    #[getter]
    fn critical_eigenvalue(&self) -> Option<numpy::Complex64> {
        self.critical_eigenvalue
    }
    /// The two structural modes ((p, q), (p, q)) carrying most of the
    /// flutter mode's energy, lower-frequency first, or None.
    #[getter]
    fn coalescing_modes(&self) -> Option<ModePair> {
        self.coalescing_modes
    }
    /// Sine modes of the basis, (x, y).
    #[getter]
    fn modes(&self) -> (usize, usize) {
        self.modes
    }
    /// Number of eigenvalue solves the search spent.
    #[getter]
    fn eigen_solves(&self) -> usize {
        self.eigen_solves
    }
    /// True when the search found a crossing in the range.
    #[getter]
    fn is_flutter(&self) -> bool {
        self.status == FlutterStatus::Flutter.as_str()
    }
    /// How converged ``critical_mach`` is in the size of the sine basis (the
    /// coarser levels, the extrapolated value, its estimated error, the
    /// fitted order, the ``retained`` check), or None when not computed
    /// (``critical_mach(convergence=False)``).
    #[getter]
    fn convergence(&self) -> Option<PyConvergence> {
        let c = self.convergence.as_ref()?;
        Some(PyConvergence { result: PyFlutterResult { convergence: None, ..self.clone() }, conv: c.clone() })
    }
    /// The extrapolated critical Mach number (the converged estimate), or None.
    #[getter]
    fn extrapolated_mach(&self) -> Option<f64> {
        self.extrapolation().map(|e| e.limit)
    }
    /// Estimated error of ``extrapolated_mach``, or None.
    #[getter]
    fn estimated_error(&self) -> Option<f64> {
        self.extrapolation().map(|e| e.error)
    }

    /// The result as a dict with the keys of the CLI's ``flutter --format
    /// json`` (without its ``mach_range``); ``coalescing_modes`` as lists.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("critical_mach", self.critical_mach)?;
        d.set_item("flutter_frequency_hz", self.flutter_frequency_hz)?;
        d.set_item("critical_lambda", self.critical_lambda)?;
        d.set_item("coalescing_modes", self.coalescing_modes.map(|(a, b)| vec![vec![a.0, a.1], vec![b.0, b.1]]))?;
        d.set_item("status", &self.status)?;
        d.set_item("modes", vec![self.modes.0, self.modes.1])?;
        d.set_item("eigen_solves", self.eigen_solves)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let mut s = format!("FlutterResult(status={:?}", self.status);
        if let Some(m) = self.critical_mach {
            s += &format!(", critical_mach={m:.6}");
        }
        if let Some(f) = self.flutter_frequency_hz {
            s += &format!(", flutter_frequency_hz={f:.3}");
        }
        if let Some(((a, b), (c, d))) = self.coalescing_modes {
            s += &format!(", coalescing_modes=(({a}, {b}), ({c}, {d}))");
        }
        if let Some(e) = self.extrapolation() {
            s += &format!(", extrapolated_mach={:.6} +- {:.2e}", e.limit, e.error);
        }
        s + ")"
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<PyFlutterResult>() {
            Ok(o) => self == o.get(),
            Err(_) => false,
        }
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let s = slf.get();
        let args = (
            s.status.clone(),
            s.critical_mach,
            s.flutter_frequency_hz,
            s.critical_lambda,
            s.critical_eigenvalue,
            s.coalescing_modes,
            s.modes,
            s.eigen_solves,
            s.convergence(),
        );
        Ok((py.get_type::<PyFlutterResult>().into_any(), args.into_pyobject(py)?))
    }
}

/// Eigenvalue branches tracked over a Mach sweep (the paper's Figs. 5, 8,
/// 11, 14): one branch per retained structural mode, each followed from
/// one Mach number to the next by eigenvector correlation (the core's
/// tracking), so a branch is one physical mode, not the k-th eigenvalue.
///
/// ``values`` is a complex array of shape ``(len(mach), n_branches)``
/// (Im >= 0 member of each pair), so ``plt.plot(s.mach, s.values.imag)``
/// draws every branch; ``labels`` gives the (p, q) of the structural mode
/// each branch starts as, ``start_mode`` its index.
#[pyclass(frozen, module = "aeroplate", name = "Sweep")]
#[derive(Debug, Clone, PartialEq)]
pub struct PySweep {
    mach: Vec<f64>,
    /// Branch-major: values[b][k] at mach[k].
    values: Vec<Vec<numpy::Complex64>>,
    labels: Vec<(usize, usize)>,
    start_mode: Vec<usize>,
    crossing: Option<(f64, usize)>,
}

impl PySweep {
    /// From the core's tracked sweep.
    pub fn from_core(s: &aeroplate::analysis::tracking::BranchSweep) -> Self {
        PySweep {
            mach: s.mach.clone(),
            values: s
                .branches
                .iter()
                .map(|b| b.values.iter().map(|z| numpy::Complex64::new(z.re, z.im)).collect())
                .collect(),
            labels: s.branches.iter().map(|b| b.label).collect(),
            start_mode: s.branches.iter().map(|b| b.start_mode).collect(),
            crossing: s.first_crossing(),
        }
    }
}

#[pymethods]
impl PySweep {
    /// Build from its fields (what unpickling calls): ``values`` as a list
    /// of branches, each a list of complex numbers over ``mach``.
    #[new]
    #[pyo3(signature = (mach, values, labels, start_mode, crossing=None))]
    fn new(
        mach: Vec<f64>,
        values: Vec<Vec<numpy::Complex64>>,
        labels: Vec<(usize, usize)>,
        start_mode: Vec<usize>,
        crossing: Option<(f64, usize)>,
    ) -> PyResult<Self> {
        if values.iter().any(|b| b.len() != mach.len())
            || labels.len() != values.len()
            || start_mode.len() != values.len()
        {
            return Err(pyo3::exceptions::PyValueError::new_err("Sweep: the fields differ in length"));
        }
        Ok(PySweep { mach, values, labels, start_mode, crossing })
    }

    /// The Mach numbers, in the order given.
    #[getter]
    fn mach<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_f64(py, &self.mach)
    }

    /// lambda (1/s), shape ``(len(mach), n_branches)``.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<numpy::Complex64>> {
        let nb = self.values.len();
        let nm = self.mach.len();
        numpy::IntoPyArray::into_pyarray(
            numpy::ndarray::Array2::from_shape_fn((nm, nb), |(k, b)| self.values[b][k]),
            py,
        )
    }

    /// Frequency Im(lambda) / 2 pi (Hz), shape ``(len(mach), n_branches)``.
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let nb = self.values.len();
        let nm = self.mach.len();
        numpy::IntoPyArray::into_pyarray(
            numpy::ndarray::Array2::from_shape_fn((nm, nb), |(k, b)| {
                self.values[b][k].im / (2.0 * std::f64::consts::PI)
            }),
            py,
        )
    }

    /// (p, q) of the structural mode each branch starts as.
    #[getter]
    fn labels(&self) -> Vec<(usize, usize)> {
        self.labels.clone()
    }

    /// Index (0 = lowest) of the structural mode each branch starts as.
    #[getter]
    fn start_mode(&self) -> Vec<usize> {
        self.start_mode.clone()
    }

    /// The first sampled Mach number at which a branch turns unstable,
    /// linearly interpolated between samples, with that branch's index;
    /// None if no branch crosses within the sweep. (``Model.critical_mach``
    /// gives the crossing to tolerance.)
    fn first_crossing(&self) -> Option<(f64, usize)> {
        self.crossing
    }

    /// Number of branches.
    fn __len__(&self) -> usize {
        self.values.len()
    }

    fn __repr__(&self) -> String {
        let range = match (self.mach.first(), self.mach.last()) {
            (Some(a), Some(b)) => format!(", Mach {a}..{b}"),
            _ => String::new(),
        };
        format!("Sweep({} branches x {} Mach numbers{range})", self.values.len(), self.mach.len())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<PySweep>() {
            Ok(o) => self == o.get(),
            Err(_) => false,
        }
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let s = slf.get();
        let args = (s.mach.clone(), s.values.clone(), s.labels.clone(), s.start_mode.clone(), s.crossing);
        Ok((py.get_type::<PySweep>().into_any(), args.into_pyobject(py)?))
    }
}

type Level = ((usize, usize), f64);

/// A critical Mach number with its convergence report in the size of the
/// sine basis (the core's ``convergence`` module): Ma_c on coarser bases
/// at the same x:y ratio, the fitted order p of v(m) = L + C m^-p and the
/// extrapolated limit L with an error estimate.
///
/// ``result`` is the ``FlutterResult`` on the requested basis (grown to
/// ``modes.target`` when the case sets one); ``sequence`` lists
/// ``((x, y), Ma_c)`` per level, coarsest first; ``extrapolated``,
/// ``estimated_error`` and ``order`` are None when the sequence allows no
/// extrapolation.
#[pyclass(frozen, module = "aeroplate", name = "Convergence")]
#[derive(Debug, Clone, PartialEq)]
pub struct PyConvergence {
    result: PyFlutterResult,
    conv: FlutterConvergence,
}

type RetainedTuple = (usize, usize, f64);

impl PyConvergence {
    /// From the core's pair.
    pub fn from_core(r: &FlutterResult, c: &FlutterConvergence) -> Self {
        PyConvergence { result: PyFlutterResult::from_core(r), conv: c.clone() }
    }
}

#[pymethods]
impl PyConvergence {
    /// Build from its fields (what unpickling calls).
    #[new]
    #[pyo3(signature = (result, sequence, extrapolated=None, estimated_error=None, order=None, periods=None, aligned=false, retained_check=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        result: &Bound<'_, PyFlutterResult>,
        sequence: Vec<Level>,
        extrapolated: Option<f64>,
        estimated_error: Option<f64>,
        order: Option<f64>,
        periods: Option<(usize, usize)>,
        aligned: bool,
        retained_check: Option<RetainedTuple>,
    ) -> Self {
        let extrapolation = match (extrapolated, estimated_error) {
            (Some(limit), Some(error)) => Some(Extrapolation { limit, order, error }),
            _ => None,
        };
        let retained_check =
            retained_check.map(|(retained, doubled, critical_mach)| RetainedCheck { retained, doubled, critical_mach });
        PyConvergence {
            result: result.get().clone(),
            conv: FlutterConvergence { sequence, extrapolation, periods, aligned, retained_check },
        }
    }

    /// The flutter result on the requested (or target-grown) basis.
    #[getter]
    fn result(&self) -> PyFlutterResult {
        self.result.clone()
    }
    /// ``((x, y), Ma_c)`` of each basis level, coarsest first.
    #[getter]
    fn sequence(&self) -> Vec<Level> {
        self.conv.sequence.clone()
    }
    /// The extrapolated limit of Ma_c as the basis grows, or None.
    #[getter]
    fn extrapolated(&self) -> Option<f64> {
        self.conv.extrapolation.map(|e| e.limit)
    }
    /// Estimated error of ``extrapolated``, or None.
    #[getter]
    fn estimated_error(&self) -> Option<f64> {
        self.conv.extrapolation.map(|e| e.error)
    }
    /// Fitted convergence order p, or None.
    #[getter]
    fn order(&self) -> Option<f64> {
        self.conv.extrapolation.and_then(|e| e.order)
    }
    /// ``(x, y)`` periods of the basis in the patch edges' sine phase, or None.
    #[getter]
    fn periods(&self) -> Option<(usize, usize)> {
        self.conv.periods
    }
    /// Whether every level is a whole multiple of ``periods`` (a smooth sequence).
    #[getter]
    fn aligned(&self) -> bool {
        self.conv.aligned
    }
    /// ``(retained, doubled, Ma_c with doubled)``: the truncation check of
    /// ``modes.retained``, or None without a reduction.
    #[getter]
    fn retained_check(&self) -> Option<RetainedTuple> {
        self.conv.retained_check.map(|c| (c.retained, c.doubled, c.critical_mach))
    }
    /// Relative change |Ma(2k) - Ma(k)| / Ma(k) when the retained modes are doubled, or None.
    #[getter]
    fn retained_effect(&self) -> Option<f64> {
        self.conv.retained_effect()
    }
    /// ``((x, y), Ma_c)`` at the next smaller basis, or None.
    #[getter]
    fn previous(&self) -> Option<Level> {
        self.conv.previous()
    }
    /// Estimated relative error |v - L| / L of the requested basis's value, or None.
    #[getter]
    fn relative_error_of_value(&self) -> Option<f64> {
        self.conv.relative_error_of_value()
    }

    fn __repr__(&self) -> String {
        let e = match self.conv.extrapolation {
            Some(x) => format!(", extrapolated={:.6} +- {:.2e}", x.limit, x.error),
            None => String::new(),
        };
        format!("Convergence({} levels{e}; {})", self.conv.sequence.len(), self.result.__repr__())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<PyConvergence>() {
            Ok(o) => self == o.get(),
            Err(_) => false,
        }
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let s = slf.get();
        let r = Bound::new(py, s.result.clone())?;
        let args = (
            r,
            s.sequence(),
            s.extrapolated(),
            s.estimated_error(),
            s.order(),
            s.periods(),
            s.aligned(),
            s.retained_check(),
        );
        Ok((py.get_type::<PyConvergence>().into_any(), args.into_pyobject(py)?))
    }
}
